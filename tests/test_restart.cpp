// Checkpoint and restart: a resumed run continues bitwise; damaged checkpoints are refused and
// nothing is overwritten.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "io/checkpoint_file.hpp"
#include "run_fixtures.hpp"
#include "test_profiles.hpp"

using namespace dem2d;

namespace {

std::filesystem::path runDir(const std::string& name) { return test::scratchDir(name) / "run"; }

void checkBitwiseContinuation(const std::string& name, const char* profile, std::uint64_t pauseAt) {
    REQUIRE(test::runText(name + "-whole", profile) == 0);
    REQUIRE(test::runText(name + "-split", profile, {}, pauseAt) == 0);
    REQUIRE(std::filesystem::exists(runDir(name + "-split") / "checkpoint.dem2d"));
    REQUIRE(resumeRun(runDir(name + "-split").string(), true) == 0);
    for (const char* file : {"final.config", "timeseries.csv", "profiles.csv", "final.data"}) {
        CAPTURE(file);
        const std::string whole = test::readText(runDir(name + "-whole") / file);
        CHECK(whole.size() > 100);
        CHECK(whole == test::readText(runDir(name + "-split") / file));
    }
}

}  // namespace

TEST_SUITE("physics") {
    TEST_CASE("a shear cell resumed from a checkpoint continues bitwise identically") {
        // paused inside the transient, while the controller still adapts the bands
        checkBitwiseContinuation("restart-cell", test::profiles::restartMicrorheometer, 3000);
    }

    TEST_CASE("a Lees-Edwards cell resumed from a checkpoint continues bitwise identically") {
        // the preparation takes 9000 steps; pause in the measurement
        checkBitwiseContinuation("restart-le", test::profiles::restartShearBox, 15000);
    }

    TEST_CASE("a shear cell without band and a periodic packing resumed from a checkpoint continue bitwise") {
        auto replaced = [](std::string text, const std::string& from, const std::string& to) {
            return text.replace(text.find(from), from.size(), to);
        };
        const std::string plainCell =
            replaced(replaced(test::profiles::restartMicrorheometer, "\"microrheometer\"", "\"shear_cell\""), "h_m = 1.5", "h_m = 0.0");
        checkBitwiseContinuation("restart-plain-cell", plainCell.c_str(), 3000);
        const std::string packing = replaced(test::profiles::restartShearBox, "\"lees_edwards\"", "\"periodic_packing\"");
        checkBitwiseContinuation("restart-packing", packing.c_str(), 12000);
    }

    TEST_CASE("a frictionless shear cell -- which stores no spin -- resumed from a checkpoint continues bitwise") {
        // its checkpoint saves the spin fields empty, and the resumed store holds none either
        const std::string frictionless = std::string(test::profiles::restartMicrorheometer) + "[contact]\nfriction = 0.0\n";
        checkBitwiseContinuation("restart-frictionless-cell", frictionless.c_str(), 3000);
    }
}

TEST_SUITE("unit") {
    TEST_CASE("damaged checkpoints are refused with a clear message and nothing is overwritten") {
        REQUIRE(test::runText("damaged", test::profiles::restartMicrorheometer, {}, 2000) == 0);
        const auto dir = runDir("damaged");
        const auto checkpoint = dir / "checkpoint.dem2d";
        const std::string good = test::readText(checkpoint);
        const std::string finalBefore = test::readText(dir / "final.config");

        auto refusal = [&](const std::string& content) {
            std::ofstream(checkpoint, std::ios::binary | std::ios::trunc) << content;
            try {
                resumeRun(dir.string(), true);
            } catch (const CheckpointError& e) {
                return std::string(e.what());
            }
            return std::string();
        };
        CHECK(refusal(good.substr(0, good.size() - 100)).find("truncated") != std::string::npos);
        std::string flipped = good;
        flipped[good.size() / 2] = static_cast<char>(flipped[good.size() / 2] ^ 0x10);
        CHECK(refusal(flipped).find("checksum mismatch") != std::string::npos);
        std::string otherVersion = good;
        otherVersion[8] = 7;  // the version field follows the 8-byte magic
        CHECK(refusal(otherVersion).find("format version 7") != std::string::npos);
        CHECK(refusal("hello").find("not a dem2d checkpoint") != std::string::npos);

        // a build with another field layout: a renamed field, a field of another type, an extra field
        auto withPayload = [&](const std::function<void(std::string&)>& edit) {
            // container: 8-byte magic, u32 version, u64 length, payload, u64 FNV-1a checksum
            std::string payload = good.substr(20, good.size() - 28);
            edit(payload);
            std::string file = good.substr(0, 12);
            const auto length = static_cast<std::uint64_t>(payload.size());
            const std::uint64_t sum = fnv1a64(payload.data(), payload.size());
            file.append(reinterpret_cast<const char*>(&length), 8).append(payload).append(reinterpret_cast<const char*>(&sum), 8);
            return refusal(file);
        };
        CHECK(withPayload([](std::string& p) { p.replace(p.find("walls.bottom.mass"), 17, "walls.bottom.masS"); })
                  .find("checkpoint field 'walls.bottom.mass' is missing") != std::string::npos);
        CHECK(withPayload([](std::string& p) { p[p.find("list.cutoff") + 11] = 'f'; })
                  .find("checkpoint field 'list.cutoff' has type 'f' of 8 bytes, expected 'd' of 8") != std::string::npos);
        CHECK(withPayload([](std::string& p) {
                  FieldWriter extra;
                  extra.put("walls.bottom.spring", 1.0);
                  p.append(extra.bytes().begin(), extra.bytes().end());
              }).find("checkpoint field 'walls.bottom.spring' is unknown to this build") != std::string::npos);
        CHECK(test::readText(dir / "final.config") == finalBefore);  // nothing overwritten
    }

    TEST_CASE("states written by dem2d 25a23ec: its configuration starts a run -- its checkpoint is refused naming writer and key") {
        // tests/golden/legacy_25a23ec: a Lees-Edwards cell of 60 grains run by the build of 25a23ec
        // (before this session's format and profile changes) and stopped by SIGTERM
        const std::filesystem::path legacy = std::filesystem::path(DEM2D_SOURCE_DIR) / "tests/golden/legacy_25a23ec";
        const std::string start = "[scene]\ntype = \"lees_edwards\"\ninitial_configuration = \"" +
                                  (legacy / "final.config").string() +
                                  "\"\n[measure]\ntransient = 0.5\nduration = 0.5\n[output]\nplots = false\n";
        REQUIRE(test::runText("legacy-config", start) == 0);
        CHECK(test::readSummary("legacy-config")["status"].value_or(std::string()) == "completed");

        const auto dir = test::scratchDir("legacy-checkpoint");
        std::filesystem::create_directories(dir);
        std::filesystem::copy_file(legacy / "checkpoint.dem2d", dir / "checkpoint.dem2d",
                                   std::filesystem::copy_options::overwrite_existing);
        std::string message;
        try {
            resumeRun(dir.string(), true);
        } catch (const CheckpointError& e) {
            message = e.what();
        }
        CAPTURE(message);
        CHECK(message.find("written by a dem2d older than 1d525aa, read by dem2d") != std::string::npos);
        CHECK(message.find("lees_edwards.height_servo_interval was retired at 23b94f2") != std::string::npos);
        CHECK_FALSE(std::filesystem::exists(dir / "summary.toml"));  // nothing written
    }
}
