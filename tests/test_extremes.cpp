// Stability at the extremes of the parameter space: each case runs stably, or is refused or
// stopped with its documented message; never a silent NaN.
#include <doctest/doctest.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "io/configuration_file.hpp"
#include "profile/profile_loader.hpp"
#include "run_command.hpp"
#include "run_fixtures.hpp"
#include "test_profiles.hpp"

using namespace dem2d;

namespace {

// 64 grains compressed toward P = 1 then run, with guards checked every step.
enum class Outcome { Completed, Refused, Stopped };

struct Result {
    Outcome outcome;
    std::string message;
};

using test::readText;
using test::scratchDir;

Result runCase(const std::string& name, const std::vector<std::string>& overrides) {
    const auto dir = scratchDir(name);
    std::filesystem::create_directories(dir);
    const auto profile = dir / "profile-in.toml";
    std::ofstream(profile) << test::profiles::packing64;
    RunOptions options;
    options.profilePath = profile.string();
    options.overrides = overrides;
    options.outDirectory = (dir / "run").string();
    options.quiet = true;
    try {
        const int code = runProfile(options);
        const std::string summary = readText(dir / "run" / "summary.toml");
        if (code == 3) return {Outcome::Stopped, toml::parse(summary)["status"].value_or(std::string())};
        // a completed run must have left a finite state
        const Configuration final = readConfiguration((dir / "run" / "final.config").string());
        for (std::size_t k = 0; k < final.store.size(); ++k) {
            REQUIRE(std::isfinite(final.store.x[k]));
            REQUIRE(std::isfinite(final.store.vx[k]));
            REQUIRE(std::isfinite(final.store.spinOf(k)));
        }
        return {Outcome::Completed, summary};
    } catch (const ProfileError& e) {
        return {Outcome::Refused, e.what()};
    }
}

}  // namespace

TEST_SUITE("physics") {
    TEST_CASE("stiffness k_n / P from 1e2 to 1e7 runs stably") {
        CHECK(runCase("kn-1e2", {"contact.kn=1e2"}).outcome == Outcome::Completed);
        // the stiff case costs sqrt(1e3) more steps per unit time: shorter
        CHECK(runCase("kn-1e7", {"contact.kn=1e7", "preparation.max_time=3.0", "measure.duration=0.5"}).outcome ==
              Outcome::Completed);
    }

    TEST_CASE("restitution from 0.01 to 1 runs or is refused with the time-step bound") {
        CHECK(runCase("e-1", {"contact.restitution=1.0"}).outcome == Outcome::Completed);
        CHECK(runCase("e-0.5", {"contact.restitution=0.5"}).outcome == Outcome::Completed);
        // e = 0.01 needs an overdamped dashpot (zeta ~ 15): at n_c = 50 the step
        // would exceed the damped stability limit, so the profile is refused ...
        const Result refused = runCase("e-0.01-nc50", {"contact.restitution=0.01"});
        CHECK(refused.outcome == Outcome::Refused);
        CHECK(refused.message.find("numerics.n_c = 50: below the stability bound") != std::string::npos);
        // ... and with enough steps per collision it runs
        CHECK(runCase("e-0.01-nc200", {"contact.restitution=0.01", "numerics.n_c=200"}).outcome == Outcome::Completed);
    }

    TEST_CASE("friction from 0 to 10 runs stably") {
        CHECK(runCase("f-0", {"contact.friction=0.0"}).outcome == Outcome::Completed);
        CHECK(runCase("f-10", {"contact.friction=10.0"}).outcome == Outcome::Completed);
    }

    TEST_CASE("steps per collision from 5 to 500 run and below the bound are refused") {
        CHECK(runCase("nc-5", {"numerics.n_c=5"}).outcome == Outcome::Completed);
        CHECK(runCase("nc-500", {"numerics.n_c=500", "preparation.max_time=5.0", "measure.duration=1.0"}).outcome ==
              Outcome::Completed);
        const Result refused = runCase("nc-3", {"numerics.n_c=3"});
        CHECK(refused.outcome == Outcome::Refused);
        CHECK(refused.message.find("below the stability bound n_c >= 4") != std::string::npos);
    }

    TEST_CASE("a run pushed past the overlap guard stops naming the step and grains and quantity") {
        // soft grains under a pressure 20x their stiffness scale overlap by ~20 % of d
        const Result stopped = runCase("overlap", {"contact.kn=1e2", "scene.pressure=20.0"});
        REQUIRE(stopped.outcome == Outcome::Stopped);
        CHECK(stopped.message.starts_with("stopped: instability at step"));
        CHECK(stopped.message.find("overlap of grains") != std::string::npos);
        CHECK(std::filesystem::exists(scratchDir("overlap") / "run" / "crash.config"));
        // the summary names the guard and the step, for campaigns and the stability map
        const toml::table summary = toml::parse(readText(scratchDir("overlap") / "run" / "summary.toml"));
        CHECK(summary["stopped_by"].value_or(std::string()) == "overlap");
        CHECK(summary["stopped_at_step"].value_or(std::int64_t{0}) > 0);
    }
}
