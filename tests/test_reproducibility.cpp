// A profile and a seed determine a run: identical outputs for the same seed, different for another.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "run_command.hpp"

using namespace dem2d;

namespace {

std::string finalState(const std::string& name, const std::vector<std::string>& overrides) {
    const auto dir = std::filesystem::temp_directory_path() / ("dem2d-test-" + std::to_string(::getpid())) / name;
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "p.toml") << "[scene]\ngrains = 40\nlx = 10.0\nlz = 10.0\n"
                                     "[preparation]\nmax_time = 5.0\n[measure]\ntransient = 0.0\nduration = 1.0\n";
    RunOptions options;
    options.profilePath = (dir / "p.toml").string();
    options.overrides = overrides;
    options.outDirectory = (dir / "run").string();
    options.quiet = true;
    REQUIRE(runProfile(options) == 0);
    std::ifstream in(dir / "run" / "final.config");
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

}  // namespace

TEST_SUITE("determinism") {
    TEST_CASE("same profile and seed give bitwise the same final state and another seed does not") {
        const std::string a = finalState("seed1a", {"numerics.seed=1"});
        const std::string b = finalState("seed1b", {"numerics.seed=1"});
        const std::string c = finalState("seed2", {"numerics.seed=2"});
        CHECK(a.size() > 1000);
        CHECK(a == b);
        CHECK(a != c);
    }
}
