// Campaigns: expansion (crossed, zipped, seeds, continuation chains, per-point overrides), bad
// campaigns refused whole with file and line, the adaptive stopping rule on short runs, a tiny
// sweep end to end with a damaged point redone and a refused foreign directory.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "campaign/campaign_plan.hpp"
#include "campaign/campaign_progress.hpp"
#include "campaign/sweep_command.hpp"
#include "profile/profile_loader.hpp"
#include "profile/tier_profile.hpp"
#include "run_fixtures.hpp"
#include "version.hpp"

using namespace dem2d;
namespace fs = std::filesystem;

namespace {

const fs::path c_campaigns = fs::path(DEM2D_SOURCE_DIR) / "tests" / "campaigns";

// A campaign file in a scratch directory next to copies of the test base profiles.
fs::path campaignFile(const std::string& name, const std::string& text) {
    const fs::path dir = test::scratchDir(name);
    fs::create_directories(dir);
    for (const char* base : {"le.toml", "cell.toml"}) fs::copy_file(c_campaigns / base, dir / base, fs::copy_options::overwrite_existing);
    std::ofstream(dir / "campaign.toml") << text;
    return dir / "campaign.toml";
}

std::string refusal(const fs::path& file) {
    try {
        loadCampaign(file);
    } catch (const CampaignError& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("a campaign expands crossed and zipped axes -- seeds -- chains and per-point overrides") {
        const fs::path file = campaignFile("expand", R"(
[campaign]
name = "expand"
set = { "measure.blocks" = 5 }
[[group]]
name = "crossed"
base = "le.toml"
seeds = [3, 4]
continue_along = "lees_edwards.inertial_number"
[group.axes]
"lees_edwards.inertial_number" = [0.2, 0.1, 0.05]
"contact.friction" = [0.4, 0.0]
[[group.point]]
where = { "lees_edwards.inertial_number" = 0.05 }
set = { "measure.duration" = 20.0 }
[[group]]
name = "zipped"
base = "cell.toml"
mode = "zipped"
[group.axes]
"shear_cell.yield_bulk" = [0.7, 0.8]
"shear_cell.h_b" = [3.0, 4.0]
)");
        const CampaignPlan plan = loadCampaign(file);
        REQUIRE(plan.points.size() == 3 * 2 * 2 + 2);
        // chains along I: one per (friction, seed), the I values consecutive
        REQUIRE(plan.tasks.size() == 4 + 2);
        const CampaignTask& chain = plan.tasks.front();
        REQUIRE(chain.points.size() == 3);
        const CampaignPoint& first = plan.points[chain.points[0]];
        const CampaignPoint& second = plan.points[chain.points[1]];
        CHECK(first.previous.empty());
        CHECK(second.previous == first.path());
        CHECK(second.profile.scene.initialConfiguration == first.path() + "/final.config");
        CHECK(first.name == "inertial_number0.2_friction0.4_seed3");
        CHECK(first.profile.numerics.seed == 3);
        CHECK(first.profile.measure.blocks == 5);  // the campaign's set
        CHECK(plan.points[chain.points[2]].profile.measure.duration == 20.0);  // the point rule
        CHECK(first.profile.measure.duration == 8.0);
        // zipped: the k-th values together, each point its own task
        const CampaignPoint& z = plan.points[plan.tasks.back().points[0]];
        CHECK(z.group == "zipped");
        CHECK(z.name == "yield_bulk0.8_h_b4.0");
        CHECK(z.profile.shearCell.hB == 4.0);
        CHECK(z.profile.shearCell.yieldBulk == 0.8);
        CHECK(plan.fingerprint.size() == 16);
        CHECK(loadCampaign(file).fingerprint == plan.fingerprint);  // the same plan every time
    }

    TEST_CASE("a start_from group starts each of its points from an earlier point's state -- after it in its task") {
        const fs::path file = campaignFile("start-from", R"(
[campaign]
name = "start-from"
[[group]]
name = "base"
base = "cell.toml"
[group.axes]
"shear_cell.yield_bulk" = [0.7, 0.8]
[[group]]
name = "switch"
base = "cell.toml"
start_from = "base/yield_bulk0.8"
[group.axes]
"shear_cell.yield_band" = [-0.5, 0.5]
)");
        const CampaignPlan plan = loadCampaign(file);
        REQUIRE(plan.points.size() == 4);
        REQUIRE(plan.tasks.size() == 2);  // no task of its own: the switch points follow their source
        const CampaignTask& task = plan.tasks[1];
        REQUIRE(task.points.size() == 3);
        CHECK(plan.points[task.points[0]].path() == "base/yield_bulk0.8");
        for (const std::size_t k : {task.points[1], task.points[2]}) {
            CHECK(plan.points[k].group == "switch");
            CHECK(plan.points[k].previous == "base/yield_bulk0.8");
            CHECK(plan.points[k].profile.scene.initialConfiguration == "base/yield_bulk0.8/final.config");
        }
        const fs::path bad = campaignFile("start-from-bad", R"(
[campaign]
name = "start-from-bad"
[[group]]
name = "switch"
base = "cell.toml"
start_from = "base/nowhere"
)");
        CHECK(refusal(bad).find("start_from = 'base/nowhere' is not a point of an earlier group") != std::string::npos);
    }

    TEST_CASE("bad campaigns are refused whole -- every problem with the file and line") {
        const std::string message = refusal(campaignFile("bad", R"(
[campaign]
name = "bad"
colour = "red"
[[group]]
name = "a"
base = "le.toml"
mode = "zipped"
continue_along = "contact.kn"
[group.axes]
"lees_edwards.inertial_number" = [0.2, 0.1]
"contact.friction" = [0.4]
"measure.duration" = []
[[group]]
name = "b"
base = "le.toml"
[group.axes]
"contact.kn" = [1e4, -1.0]
[[group]]
name = "c"
base = "le.toml"
[group.axes]
"contact.frction" = [0.4]
)"));
        CAPTURE(message);
        CHECK(message.find("campaign.toml:4: unknown key 'colour' in [campaign]") != std::string::npos);
        CHECK(message.find("axis 'measure.duration' must be a non-empty array") != std::string::npos);
        CHECK(message.find("zipped axes must have equal lengths") != std::string::npos);
        CHECK(message.find("continue_along = 'contact.kn' is not one of the group's axes") != std::string::npos);
        CHECK(message.find("point b/kn-1.0 has an invalid profile") != std::string::npos);
        CHECK(message.find("contact.kn = -1: must be in (0, inf)") != std::string::npos);
        CHECK(message.find("unknown key 'contact.frction' (did you mean 'friction'?)") != std::string::npos);
        CHECK(refusal(campaignFile("nogroup", "[campaign]\nname = \"x\"\n")).find("no [[group]]") != std::string::npos);
        CHECK(refusal(campaignFile("syntax", "[campaign\n")).find("TOML syntax error") != std::string::npos);
    }
}

TEST_SUITE("physics") {
    TEST_CASE("the adaptive stopping rule stops when the error target is met -- or at max_duration") {
        const std::string le = test::readText(c_campaigns / "le.toml");
        // a loose target is met after the first window (8 t0): the run stops there
        REQUIRE(test::runText("adaptive-met", le,
                              {"measure.target_observable=mu", "measure.target_relative_error=0.5",
                               "measure.max_duration=40.0", "output.plots=false"}) == 0);
        const toml::table met = test::readSummary("adaptive-met");
        CHECK(met["adaptive"]["met"].value_or(false));
        CHECK(met["adaptive"]["measured_time_t0"].value_or(0.0) == doctest::Approx(8.0).epsilon(0.01));
        // a target it cannot reach: block after block up to max_duration, then reported as not met
        REQUIRE(test::runText("adaptive-unmet", le,
                              {"measure.target_observable=mu", "measure.target_relative_error=1e-6",
                               "measure.max_duration=16.0", "output.plots=false"}) == 0);
        const toml::table unmet = test::readSummary("adaptive-unmet");
        CHECK_FALSE(unmet["adaptive"]["met"].value_or(true));
        CHECK(unmet["adaptive"]["verdict"].value_or(std::string()).find("relative error") != std::string::npos);
        CHECK(unmet["adaptive"]["measured_time_t0"].value_or(0.0) == doctest::Approx(16.0).epsilon(0.01));
        // a minimum strain the box has not reached by the first window keeps it going
        REQUIRE(test::runText("adaptive-strain", le,
                              {"measure.target_observable=mu", "measure.target_relative_error=0.5",
                               "measure.min_strain=2.5", "measure.max_duration=40.0", "output.plots=false"}) == 0);
        const toml::table strained = test::readSummary("adaptive-strain");
        const double strain = strained["adaptive"]["region_strain"].value_or(0.0);
        CHECK(strain >= 2.5);
        CHECK(strain < 2.5 + 0.2 * 8.0 * 0.177 + 1e-9);  // stopped within one block (2 t0 at gammadot 0.177)
        // a target that drifts: the walls of a fresh cell still closing during the measurement (no
        // transient); its halves differ and it has a trend, so the target is not met and both say so
        const std::string cell = test::readText(c_campaigns / "cell.toml");
        REQUIRE(test::runText("adaptive-drift", cell,
                              {"measure.target_observable=gap_d", "measure.target_relative_error=0.5", "measure.transient=0.0",
                               "measure.duration=6.0", "measure.max_duration=6.0", "output.plots=false"}) == 0);
        const toml::table drift = test::readSummary("adaptive-drift");
        const std::string verdict = drift["adaptive"]["verdict"].value_or(std::string());
        CAPTURE(verdict);
        CHECK_FALSE(drift["adaptive"]["met"].value_or(true));
        CHECK(verdict.find("halves differ") != std::string::npos);
        CHECK(verdict.find("drifts by") != std::string::npos);
        CHECK_FALSE(drift["steady_state"].value_or(true));
        CHECK(drift["trend"]["gap_d_slope_per_t0"].value_or(0.0) < 0);  // closing
        CHECK_THROWS_WITH_AS(test::runText("adaptive-bad", le,
                                           {"measure.target_observable=ell", "measure.max_duration=16.0"}),
                             doctest::Contains("has no such observable (it has: mu, packing_fraction"), std::invalid_argument);
    }

    TEST_CASE("a tiny sweep runs every point -- continues chains -- redoes a damaged point -- refuses a foreign directory") {
        ::setenv("DEM2D_EXECUTABLE", DEM2D_BINARY, 1);
        const fs::path out = test::scratchDir("sweep-tiny");
        fs::remove_all(out);
        SweepOptions o;
        o.campaignFile = (c_campaigns / "tiny.toml").string();
        o.outDirectory = out.string();
        o.jobs = 2;
        o.quiet = true;
        REQUIRE(sweepCampaign(o) == 0);
        const std::string table = test::readText(out / "campaign.csv");
        CHECK(table.find("le,inertial_number0.05,0.05,,1,done") != std::string::npos);
        CHECK(std::count(table.begin(), table.end(), '\n') == 1 + 3 + 2);
        // the chain: the second point started from the first one's final state
        CHECK(test::readText(out / "le" / "inertial_number0.1" / "run.log").find("le/inertial_number0.2/final.config") !=
              std::string::npos);
        // a damaged point (its summary lost, no checkpoint) is redone; finished ones are not touched
        const fs::path damaged = out / "cell" / "yield_bulk0.8_seed2";
        fs::remove(damaged / "summary.toml");
        fs::remove(damaged / "checkpoint.dem2d");
        const auto before = fs::last_write_time(out / "le" / "inertial_number0.2" / "summary.toml");
        REQUIRE(sweepCampaign(o) == 0);
        CHECK(fs::exists(damaged / "summary.toml"));
        CHECK(fs::last_write_time(out / "le" / "inertial_number0.2" / "summary.toml") == before);
        // aggregation is idempotent: the same table again (but for the redone point's timings)
        const std::string again = test::readText(out / "campaign.csv");
        CHECK(again.substr(0, again.find("\ncell,")) == table.substr(0, table.find("\ncell,")));
        // another campaign into the same directory is refused, nothing changed
        SweepOptions other = o;
        other.overrides = {"measure.duration=9.0"};
        CHECK_THROWS_WITH_AS(sweepCampaign(other), doctest::Contains("holds another campaign"), std::runtime_error);
        CHECK(test::readText(out / "campaign.csv") == again);
        // a point written by another dem2d version is neither continued nor overwritten
        const fs::path foreign = out / "le" / "inertial_number0.2" / "summary.toml";
        std::string text = test::readText(foreign);
        text.replace(text.find("version = '"), std::string("version = '0.1.0'").size(), "version = '0.0.9'");
        std::ofstream(foreign) << text;
        fs::remove(out / "le" / "inertial_number0.1" / "summary.toml");  // something left to do
        CHECK_THROWS_WITH_AS(sweepCampaign(o), doctest::Contains("was written by dem2d 0.0.9"), std::runtime_error);
        CHECK(test::readText(foreign) == text);
        // --status reads the directory whatever ran it
        SweepOptions status;
        status.statusDirectory = out.string();
        CHECK(sweepCampaign(status) == 0);
    }
}

TEST_SUITE("unit") {
    TEST_CASE("a tier lays its numerics under the campaign's and the group's sets -- and may set nothing else") {
        const fs::path file = campaignFile("tier", R"(
[campaign]
name = "tiered"
tier = "fast.toml"
[[group]]
name = "plain"
base = "le.toml"
[[group]]
name = "overridden"
base = "le.toml"
tier = "reference.toml"
set = { "numerics.n_c" = 77 }
)");
        std::ofstream(file.parent_path() / "fast.toml") << "[numerics]\nn_c = 12\n[contact]\nkn = 2e3\n";
        std::ofstream(file.parent_path() / "reference.toml") << "[numerics]\nn_c = 150\n[contact]\nkn = 1e5\n";
        const CampaignPlan plan = loadCampaign(file);
        REQUIRE(plan.points.size() == 2);
        CHECK(plan.points[0].profile.numerics.stepsPerCollision == 12);
        CHECK(plan.points[0].profile.contact.kn == 2e3);
        // the group's tier over the campaign's, the group's set over both
        CHECK(plan.points[1].profile.contact.kn == 1e5);
        CHECK(plan.points[1].profile.numerics.stepsPerCollision == 77);
        // a tier that reaches beyond the numerics is refused, naming the key and the line
        std::ofstream(file.parent_path() / "fast.toml") << "[numerics]\nn_c = 12\n[scene]\ngrains = 10\n";
        const std::string why = refusal(file);
        CHECK(why.find("a tier may not set scene.grains") != std::string::npos);
        CAPTURE(why);
        CHECK(why.find("fast.toml:4") != std::string::npos);
    }

    TEST_CASE("the committed tiers load over every scene profile and change only the numerics") {
        const fs::path root(DEM2D_SOURCE_DIR);
        for (const char* tier : {"fast", "default", "reference"}) {
            CAPTURE(tier);
            const std::vector<std::string> overrides = tierOverrides(root / "profiles" / "tiers" / (std::string(tier) + ".toml"));
            CHECK_FALSE(overrides.empty());
            for (const char* profile : {"lees_edwards", "shear_cell", "microrheometer", "default"}) {
                CAPTURE(profile);
                const RunProfile plain = loadProfile((root / "profiles" / (std::string(profile) + ".toml")).string());
                const RunProfile tiered = loadProfile((root / "profiles" / (std::string(profile) + ".toml")).string(), overrides);
                CHECK(tiered.scene.type == plain.scene.type);
                CHECK(tiered.measure.duration == plain.measure.duration);
                CHECK(tiered.contact.restitution == plain.contact.restitution);
            }
        }
    }
}

TEST_SUITE("unit") {
    TEST_CASE("a sweep starts the costliest tasks first -- a finished point costs nothing -- ties keep the plan's order") {
        const fs::path file = campaignFile("costliest", R"(
[campaign]
name = "costliest"
[[group]]
name = "short"
base = "le.toml"
set = { "measure.duration" = 2.0 }
[[group]]
name = "long"
base = "le.toml"
set = { "measure.duration" = 40.0 }
[[group]]
name = "chain"
base = "le.toml"
continue_along = "lees_edwards.inertial_number"
set = { "measure.duration" = 15.0 }
[group.axes]
"lees_edwards.inertial_number" = [0.2, 0.1, 0.05]
[[group]]
name = "short_again"
base = "le.toml"
set = { "measure.duration" = 2.0 }
)");
        const CampaignPlan plan = loadCampaign(file);
        REQUIRE(plan.tasks.size() == 4);  // short, long, the chain of three, short_again
        const fs::path out = file.parent_path() / "out";
        std::vector<std::size_t> all{0, 1, 2, 3};
        auto taskOf = [&](const std::string& group) {
            for (std::size_t t = 0; t < plan.tasks.size(); ++t)
                if (plan.points[plan.tasks[t].points[0]].path().starts_with(group + "/")) return t;
            return plan.tasks.size();
        };
        const std::size_t shortTask = taskOf("short"), longTask = taskOf("long"), chain = taskOf("chain"),
                          shortAgain = taskOf("short_again");
        // the chain's three points (45 t0) outweigh the long point (40 t0); the two short ones tie
        CHECK(costliestFirst(plan, out, all) == std::vector<std::size_t>{chain, longTask, shortTask, shortAgain});
        // the long point finished: it costs nothing and goes last
        const fs::path done = out / plan.points[plan.tasks[longTask].points[0]].path();
        fs::create_directories(done);
        std::ofstream(done / "summary.toml") << "version = \"" << c_version << "\"\nstatus = \"completed\"\n";
        CHECK(costliestFirst(plan, out, all) == std::vector<std::size_t>{chain, shortTask, shortAgain, longTask});
        CHECK(remainingGrainSteps(plan, out, plan.tasks[longTask].points[0]) == 0.0);
    }
}
