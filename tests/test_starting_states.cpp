// Any state continues in any scene where that makes sense: every scene restarts from its own
// final.config, final.data and checkpoint; states cross scenes (periodic <-> Lees-Edwards, shear
// cell -> micro-rheometer); mismatched states are refused with nothing written; forces after loading
// a sheared state equal a brute-force all-pairs computation.
#include <doctest/doctest.h>

#include <map>

#include <cmath>
#include <filesystem>
#include <string>

#include "all_pairs_forces.hpp"
#include "profile/profile_loader.hpp"
#include "run_fixtures.hpp"
#include "scenes/scene.hpp"
#include "test_profiles.hpp"

using namespace dem2d;

namespace {

// the same cell with its band (the micro-rheometer), same gap as test::profiles::startShearCell
std::filesystem::path runDir(const std::string& name) { return test::scratchDir(name) / "run"; }

double number(const toml::table& t, const char* key) { return t[key].value_or(std::nan("")); }

// Measured values agree within their errors: 4 combined standard errors (block errors over 10
// blocks of 4 t0 each; 4 sigma keeps the chance that one of this file's comparisons fails by
// chance below 1e-3), and `floor` for what the state file cannot carry (stated where used).
void checkAgree(const toml::table& a, const toml::table& b, const char* key, double floor = 0) {
    CAPTURE(key);
    const double va = number(a, key), vb = number(b, key);
    const double ea = number(a, (std::string(key) + "_err").c_str()), eb = number(b, (std::string(key) + "_err").c_str());
    REQUIRE(std::isfinite(va));
    REQUIRE(std::isfinite(vb));
    CAPTURE(va);
    CAPTURE(vb);
    CAPTURE(ea);
    CAPTURE(eb);
    CHECK(std::abs(va - vb) <= 4 * std::hypot(ea, eb) + floor);
}

// Runs `profile` uninterrupted (its transient lengthened to `wholeTransient` so that it measures a
// steady state), then continues it from its final.config, final.data and checkpoint (each >= 20000
// steps: transient + duration of the profile); every continuation completes with no guard stop and
// agrees with the uninterrupted run on `keys`.
void checkContinuations(const std::string& name, const char* profile, const std::vector<const char*>& keys,
                        double wholeTransient, double dataFloor = 0) {
    REQUIRE(test::runText(name, profile,
                          {"output.checkpoint_interval=1000000000", "measure.transient=" + std::to_string(wholeTransient)}) == 0);
    const toml::table whole = test::readSummary(name);
    for (const char* file : {"final.config", "final.data", "checkpoint.dem2d"}) {
        CAPTURE(file);
        const std::string next = name + "-from-" + std::string(file).substr(std::string(file).find('.') + 1);
        REQUIRE(test::runText(next, profile, {"scene.initial_configuration=" + (runDir(name) / file).string()}) == 0);
        const toml::table continued = test::readSummary(next);
        CHECK(number(continued, "steps") >= 20000);
        CHECK(continued["status"].value_or(std::string()) == "completed");
        CHECK(continued["started_from"].value_or(std::string()).ends_with(file));
        // a LAMMPS data file holds no contact springs: the state re-balances its tangential forces
        const double floor = std::string(file) == "final.data" ? dataFloor : 0.0;
        for (const char* key : keys) checkAgree(whole, continued, key, floor);
    }
}

// The error message of a run that must be refused.
std::string refusal(const std::string& name, const char* profile, const std::vector<std::string>& overrides) {
    try {
        test::runText(name, profile, overrides);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

// Every file of a directory (name -> contents): what a refusal must leave as it was.
std::map<std::string, std::string> directoryContents(const std::filesystem::path& dir) {
    std::map<std::string, std::string> files;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir))
        if (entry.is_regular_file()) files[entry.path().lexically_relative(dir).string()] = test::readText(entry.path());
    return files;
}

}  // namespace

TEST_SUITE("physics") {
    TEST_CASE("a periodic packing continues from its final.config -- final.data and checkpoint") {
        // a frictional packing at rest: springs from .config and checkpoints keep it as it was; without
        // them (.data) its tangential forces are released and it settles to another state of rest,
        // measured 4.5 % lower in P (0.852 against 0.892 P_w): the .data floor is 0.1 P_w
        checkContinuations("cont-packing", test::profiles::startPacking, {"pressure_box_Pw", "packing_fraction"}, 1.0, 0.1);
    }

    TEST_CASE("a Lees-Edwards box continues from its final.config -- final.data and checkpoint") {
        checkContinuations("cont-le", test::profiles::startShearBox, {"pressure_box_Pw", "shear_stress_box_Pw", "mu", "packing_fraction"},
                           20.0);
    }

    TEST_CASE("a shear cell continues from its final.config -- final.data and checkpoint") {
        checkContinuations("cont-cell", test::profiles::startShearCell, {"wall_normal_stress_Pw", "wall_shear_stress_Pw", "gap_d"}, 40.0);
    }

    TEST_CASE("a micro-rheometer continues from its final.config -- final.data and checkpoint") {
        checkContinuations("cont-micro", test::profiles::startMicrorheometer, {"wall_normal_stress_Pw", "wall_shear_stress_Pw", "gap_d"}, 40.0);
    }

    TEST_CASE("states cross scenes: Lees-Edwards to periodic packing and back -- shear cell to micro-rheometer") {
        REQUIRE(test::runText("cross-le", test::profiles::startShearBox, {"measure.duration=5.0"}) == 0);
        const std::string le = (runDir("cross-le") / "final.config").string();
        REQUIRE(test::runText("cross-packing", test::profiles::startPacking, {"scene.initial_configuration=" + le}) == 0);
        CHECK(test::readSummary("cross-packing")["status"].value_or(std::string()) == "completed");
        REQUIRE(test::runText("cross-le-again", test::profiles::startShearBox,
                              {"scene.initial_configuration=" + (runDir("cross-packing") / "final.data").string()}) == 0);
        CHECK(test::readSummary("cross-le-again")["status"].value_or(std::string()) == "completed");

        REQUIRE(test::runText("cross-cell", test::profiles::startShearCell, {"measure.duration=5.0"}) == 0);
        const std::string cell = (runDir("cross-cell") / "final.config").string();
        REQUIRE(test::runText("cross-micro", test::profiles::startMicrorheometer, {"scene.initial_configuration=" + cell}) == 0);
        const toml::table micro = test::readSummary("cross-micro");
        CHECK(micro["status"].value_or(std::string()) == "completed");
        CHECK(micro["scene"].value_or(std::string()) == "microrheometer");
        // the controller started from the cell's averaged wall shear stress, not from P_b = P_w
        const Configuration start = readConfiguration(cell);
        REQUIRE(start.sceneState.count("shear_cell.wall_shear_stress_average_Pw") == 1);
        CHECK(start.sceneState.at("shear_cell.wall_shear_stress_average_Pw") > 0.1);
    }
}

TEST_SUITE("unit") {
    TEST_CASE("states that do not fit a scene are refused with a clear message and nothing is written") {
        REQUIRE(test::runText("refuse-cell", test::profiles::startShearCell, {"measure.duration=1.0"}) == 0);
        REQUIRE(test::runText("refuse-packing", test::profiles::startPacking, {"measure.duration=1.0"}) == 0);
        const std::string cell = (runDir("refuse-cell") / "final.config").string();
        const std::string packing = (runDir("refuse-packing") / "final.data").string();
        const std::string profileBefore = test::readText(runDir("refuse-packing") / "profile.toml");
        const std::string summaryBefore = test::readText(runDir("refuse-packing") / "summary.toml");

        // into the existing run directory "refuse-packing": a refusal must leave it as it was
        CHECK(refusal("refuse-packing", test::profiles::startPacking, {"scene.initial_configuration=" + cell})
                  .find("needs a doubly periodic state without walls") != std::string::npos);
        CHECK(refusal("refuse-packing", test::profiles::startShearBox, {"scene.initial_configuration=" + cell})
                  .find("needs a doubly periodic state without walls") != std::string::npos);
        CHECK(test::readText(runDir("refuse-packing") / "profile.toml") == profileBefore);
        CHECK(test::readText(runDir("refuse-packing") / "summary.toml") == summaryBefore);

        CHECK(refusal("refuse-2", test::profiles::startShearCell, {"scene.initial_configuration=" + packing})
                  .find("starts from a state with walls") != std::string::npos);
        CHECK(refusal("refuse-3", test::profiles::startShearCell, {"scene.initial_configuration=" + cell, "shear_cell.lx=12.0"})
                  .find("differs from shear_cell.lx") != std::string::npos);
        CHECK(refusal("refuse-4", test::profiles::startShearCell, {"scene.initial_configuration=" + cell, "shear_cell.h_b=6.0"})
                  .find("gap between the wall surfaces") != std::string::npos);
        CHECK(refusal("refuse-5", test::profiles::startShearCell, {"scene.initial_configuration=/nonexistent.config"})
                  .find("cannot open") != std::string::npos);
        CHECK(refusal("refuse-6", test::profiles::startShearCell, {"scene.initial_configuration=state.xyz"}).find("unknown state file") !=
              std::string::npos);
        CHECK_FALSE(std::filesystem::exists(runDir("refuse-2")));
    }

    TEST_CASE("a refused profile runs nothing and leaves an existing run directory as it was") {
        REQUIRE(test::runText("refuse-profile", test::profiles::startPacking, {"measure.duration=1.0"}) == 0);
        const auto before = directoryContents(runDir("refuse-profile"));
        REQUIRE(before.count("summary.toml") == 1);
        REQUIRE(before.size() >= 5);
        // a non-finite value, a value out of its range, an unknown key: each refused before anything is written
        struct Bad {
            std::vector<std::string> overrides;
            std::string expected;
        };
        for (const Bad& bad : {Bad{{"contact.kn=inf"}, "must be a finite number"},
                               Bad{{"guards.max_overlap_fraction=1.5"}, "must be in (0, 1)"},
                               Bad{{"numerics.seed=-1", "contact.frction=0.1"}, "unknown key 'contact.frction'"}}) {
            CAPTURE(bad.expected);
            CHECK(refusal("refuse-profile", test::profiles::startPacking, bad.overrides).find(bad.expected) != std::string::npos);
            CHECK(directoryContents(runDir("refuse-profile")) == before);
        }
    }
}

TEST_SUITE("variant") {
    TEST_CASE("forces after loading a sheared state into each periodic scene equal an all-pairs computation") {
        // a Lees-Edwards state whose images are shifted by several d: pairs across the sheared
        // boundary must be found and placed by the cell search and the minimum image
        REQUIRE(test::runText("oracle-le", test::profiles::startShearBox,
                              {"measure.duration=10.0", "lees_edwards.inertial_number=0.01",
                               "output.checkpoint_interval=1000000000"}) == 0);
        for (const char* file : {"final.config", "final.data", "checkpoint.dem2d"}) {
            const StartingState state = readStartingState((runDir("oracle-le") / file).string());
            const double offset = state.configuration.box.shearOffset;
            REQUIRE(offset > 1.0);
            REQUIRE(offset < state.configuration.box.lx - 1.0);
            for (const char* type : {"periodic_packing", "lees_edwards"}) {
                CAPTURE(file);
                CAPTURE(type);
                const RunProfile profile =
                    loadProfileFromString(test::profiles::startShearBox, "oracle", {std::string("scene.type=") + type});
                auto scene = makeScene(profile);
                std::unique_ptr<Simulation> sim = scene->fromState(state);
                scene->begin(*sim);
                const auto oracle = test::allPairsForces(sim->store(), sim->box(), sim->contact(),
                                                         sim->neighborList().history(sim->store()));
                CHECK(oracle.contacts == sim->forces().contacts);
                CHECK(oracle.contacts > sim->store().size());  // a dense state
                CHECK(test::worstRelativeForceError(sim->store(), oracle) < 1e-12);
                // the springs are the file's (none in a LAMMPS data file); a slipping contact that the
                // new velocities unload may lose its spring, by the law
                const auto springs = sim->neighborList().history(sim->store());
                if (std::string(file) == "final.data") CHECK(springs.empty());
                else CHECK(springs.size() >= state.configuration.contacts.size() * 9 / 10);
            }
        }
    }
}
