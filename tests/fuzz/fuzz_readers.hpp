// The readers of untrusted input as the fuzz targets call them, shared with the regression test
// of the doctest suite (tests/test_fuzz_regressions.cpp), which replays the corpus and every kept
// crashing input through the same calls in the ordinary build.
//
// The rule they check: a reader refuses bad input only with a std::runtime_error (the readers'
// message type: file, line and reason). Any other exception, a crash, a sanitizer report, a hang
// or a memory blow-up is a finding.
#pragma once

#include <cstddef>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "analysis/profile_table.hpp"
#include "campaign/campaign_plan.hpp"
#include "io/checkpoint_file.hpp"
#include "io/configuration_file.hpp"
#include "io/lammps_data_file.hpp"
#include "io/simulation_checkpoint.hpp"
#include "profile/profile_loader.hpp"
#include "profile/profile_schema.hpp"
#include "run/run_session.hpp"

namespace dem2d::fuzz {

inline void readProfile(const std::string& input) { loadProfileFromString(input, "fuzz.toml"); }

// A value for a number of the schema from 8 bytes: on a bound, just past one, not finite, or raw.
inline double schemaNumber(const ProfileField& f, std::uint64_t bits) {
    const FieldRange& r = *f.range;
    const bool integer = f.typeName() == "integer";
    const double step = integer ? 1.0 : 1e-6 * std::max(1.0, std::abs(std::isfinite(r.lo) ? r.lo : r.hi));
    auto finiteOr = [](double bound, double other) { return std::isfinite(bound) ? bound : other; };
    double raw;
    std::memcpy(&raw, &bits, sizeof raw);
    switch (bits % 8) {
        case 0: return finiteOr(r.lo, 0.0);
        case 1: return finiteOr(r.lo, 0.0) - step;
        case 2: return finiteOr(r.hi, 1e6);
        case 3: return finiteOr(r.hi, 1e6) + step;
        case 4: return (bits & 16) ? std::numeric_limits<double>::quiet_NaN() : -std::numeric_limits<double>::infinity();
        case 5: return static_cast<double>(static_cast<std::int32_t>(bits >> 32));
        default: return integer ? static_cast<double>(static_cast<std::int32_t>(bits >> 16)) : raw;
    }
}

// Schema-guided: each 9-byte record picks a numeric key of the schema (profile_schema.hpp) and a
// value for it. The loader must refuse every value outside the key's declared range (or not
// finite) with a ProfileError naming the key, and keep every value it accepts exactly.
// A broken promise is a std::logic_error: not a refusal, a finding.
inline void readProfileBySchema(const std::string& input) {
    std::vector<const ProfileField*> numbers;
    for (const ProfileField& f : profileSchema())
        if (f.range) numbers.push_back(&f);
    std::map<std::string, double> values;  // the last value set per key: it is the one that counts
    std::vector<std::string> sets;
    for (std::size_t at = 0; at + 9 <= input.size() && sets.size() < 8; at += 9) {
        const ProfileField& f = *numbers[static_cast<std::uint8_t>(input[at]) % numbers.size()];
        std::uint64_t bits;
        std::memcpy(&bits, input.data() + at + 1, sizeof bits);
        const double v = schemaNumber(f, bits);
        const bool integer = f.typeName() == "integer" && std::isfinite(v);
        sets.push_back(f.dotted() + "=" + (integer ? std::to_string(static_cast<long long>(v)) : fmt::format("{}", v)));
        values[f.dotted()] = v;
    }
    std::vector<std::string> outside;
    for (const auto& [key, v] : values)
        if (!std::isfinite(v) || !findProfileField(key)->range->contains(v)) outside.push_back(key);
    RunProfile p;
    try {
        p = loadProfileFromString("", "fuzz.toml", sets);
    } catch (const ProfileError& e) {
        for (const std::string& key : outside)
            if (std::string(e.what()).find(key) == std::string::npos)
                throw std::logic_error("refused without naming " + key + " (outside its range): " + e.what());
        throw;
    }
    if (!outside.empty()) throw std::logic_error("accepted " + outside.front() + " outside its range");
    const toml::table back = toml::parse(p.resolvedToml);
    for (const auto& [key, v] : values) {
        // shear_cell.mu_c = 0 asks for the committed calibration's value, which the resolved profile records
        if (key == "shear_cell.mu_c" && v == 0) continue;
        if (back.at_path(key).value<double>() != v) throw std::logic_error("accepted " + key + " but did not keep its value");
    }
}

inline void readConfiguration(const std::string& input) { parseConfiguration(input, "fuzz.config"); }

inline void readLammpsData(const std::string& input) { parseLammpsData(input, "fuzz.data"); }

// A checkpoint's payload: the named-field directory, then the grains, box and contacts. The
// file's header and checksum come before it and would reject almost every mutation.
inline void readCheckpointPayload(const std::string& input) {
    FieldReader reader(std::vector<char>(input.begin(), input.end()), "fuzz.dem2d");
    readConfigurationFields(reader);
}

// The resume path: a whole checkpoint payload (profile, scene, simulation, measurements) restored
// in memory, then two steps as a run takes them (scene before and after each step, sampling).
inline void resumeCheckpointPayload(const std::string& input) {
    RunSession::restoreAndStep(FieldReader(std::vector<char>(input.begin(), input.end()), "fuzz.dem2d"), 2);
}

inline void readTable(const std::string& input) {
    const ProfileTable table = ProfileTable::parse(input, "fuzz.csv");
    if (table.has("z_d")) (void)table.column("z_d");
}

// A campaign names its base profiles relative to its own file: the input is written as
// <scratch>/profiles/campaigns/fuzz.toml next to copies of the shipped profiles.
inline void readCampaign(const std::string& input) {
    namespace fs = std::filesystem;
    static const fs::path file = [] {
        const fs::path root = fs::temp_directory_path() / ("dem2d-fuzz-campaign-" + std::to_string(::getpid()));
        fs::create_directories(root);
        fs::copy(DEM2D_SOURCE_DIR "/profiles", root / "profiles",
                 fs::copy_options::recursive | fs::copy_options::overwrite_existing);
        return root / "profiles" / "campaigns" / "fuzz.toml";
    }();
    {
        std::ofstream out(file, std::ios::binary | std::ios::trunc);
        out.write(input.data(), static_cast<std::streamsize>(input.size()));
    }
    loadCampaign(file);
}

// Runs a reader on an input: a refusal is a std::runtime_error; anything else propagates.
template <class Reader>
void refuseOrAccept(Reader read, const std::string& input) {
    try {
        read(input);
    } catch (const std::runtime_error&) {
    }
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
    return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace dem2d::fuzz

// One libFuzzer entry point per target: DEM2D_FUZZ_TARGET(readProfile).
#define DEM2D_FUZZ_TARGET(reader)                                                      \
    extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) { \
        dem2d::fuzz::refuseOrAccept(dem2d::fuzz::reader, dem2d::fuzz::text(data, size)); \
        return 0;                                                                      \
    }
