// The readers of untrusted input as the fuzz targets call them, shared with the regression test
// of the doctest suite (tests/test_fuzz_regressions.cpp), which replays the corpus and every kept
// crashing input through the same calls in the ordinary build.
//
// The rule they check: a reader refuses bad input only with a std::runtime_error (the readers'
// message type: file, line and reason). Any other exception, a crash, a sanitizer report, a hang
// or a memory blow-up is a finding.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <unistd.h>
#include <vector>

#include "analysis/profile_table.hpp"
#include "campaign/campaign_plan.hpp"
#include "io/checkpoint_file.hpp"
#include "io/configuration_file.hpp"
#include "io/lammps_data_file.hpp"
#include "io/simulation_checkpoint.hpp"
#include "profile_loader.hpp"
#include "run_session.hpp"

namespace dem2d::fuzz {

inline void readProfile(const std::string& input) { loadProfileFromString(input, "fuzz.toml"); }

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
