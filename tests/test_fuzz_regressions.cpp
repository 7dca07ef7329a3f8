// The fuzz targets' inputs replayed in the ordinary build: every seed of tests/fuzz/corpus and
// every kept crashing input of tests/fuzz/regressions goes through the same reader call as its
// fuzz target, and may only be accepted or refused with a std::runtime_error.
#include <doctest/doctest.h>

#include <filesystem>
#include <functional>
#include <map>

#include "fuzz/fuzz_readers.hpp"
#include "run_fixtures.hpp"

using namespace dem2d;

TEST_SUITE("unit") {
    TEST_CASE("every fuzz seed and kept crashing input is read or refused with a clear error -- never crashes") {
        const std::map<std::string, std::function<void(const std::string&)>> readers{
            {"profile", fuzz::readProfile},       {"profile_schema", fuzz::readProfileBySchema},
            {"campaign", fuzz::readCampaign},
            {"configuration", fuzz::readConfiguration}, {"lammps_data", fuzz::readLammpsData},
            {"checkpoint", fuzz::readCheckpointPayload}, {"resume", fuzz::resumeCheckpointPayload},
            {"profiles_csv", fuzz::readTable}};
        std::size_t inputs = 0, regressions = 0;
        for (const auto& [target, read] : readers) {
            for (const char* kind : {"corpus", "regressions"}) {
                const std::filesystem::path dir = std::filesystem::path(DEM2D_SOURCE_DIR) / "tests/fuzz" / kind / target;
                REQUIRE(std::filesystem::is_directory(dir));
                for (const auto& entry : std::filesystem::directory_iterator(dir)) {
                    CAPTURE(entry.path().string());
                    const std::string input = test::readText(entry.path());
                    CHECK_NOTHROW(fuzz::refuseOrAccept(read, input));
                    ++inputs;
                    if (std::string(kind) == "regressions") ++regressions;
                }
            }
        }
        CHECK(inputs >= 35);  // 38 when written: the corpus cannot silently vanish
        CHECK(regressions >= 8);  // an empty input per target and the crashes kept so far
    }

    TEST_CASE("the checkpoint payloads of the corpus are accepted: the seeds are real -- not refused at once") {
        // a seed the reader refuses would leave the fuzzer mutating garbage; each one reads back
        for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(DEM2D_SOURCE_DIR) / "tests/fuzz/corpus/checkpoint")) {
            CAPTURE(entry.path().string());
            CHECK_NOTHROW(fuzz::readCheckpointPayload(test::readText(entry.path())));
        }
        for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(DEM2D_SOURCE_DIR) / "tests/fuzz/corpus/resume")) {
            CAPTURE(entry.path().string());
            CHECK_NOTHROW(fuzz::resumeCheckpointPayload(test::readText(entry.path())));
        }
        for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(DEM2D_SOURCE_DIR) / "tests/fuzz/corpus/configuration")) {
            CAPTURE(entry.path().string());
            CHECK_NOTHROW(fuzz::readConfiguration(test::readText(entry.path())));
        }
    }

    TEST_CASE("every crafted checkpoint of issue 39 is refused -- none runs to a result") {
        // tests/fuzz/tools/craft_resume_regressions.py: the seeds with one counter, grid or flag altered
        std::size_t crafted = 0;
        for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(DEM2D_SOURCE_DIR) / "tests/fuzz/regressions/resume")) {
            if (!entry.path().filename().string().starts_with("crafted-")) continue;
            CAPTURE(entry.path().string());
            CHECK_THROWS_AS(fuzz::resumeCheckpointPayload(test::readText(entry.path())), std::runtime_error);
            ++crafted;
        }
        CHECK(crafted >= 28);
    }
}
