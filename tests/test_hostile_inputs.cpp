// Issue 39: what a hostile or clumsy user types never deletes data, crashes the program or ends in
// a wrong result called complete. One case per finding of the issue (numbered as there); each failed
// on the code before its fix (the sweep's data-loss cases are tests/sweep_safety.sh).
#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <limits>

#include "analyze_command.hpp"
#include "campaign/campaign_plan.hpp"
#include "checkpoint_surgery.hpp"
#include "core/random.hpp"
#include "engine/stop_request.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/configuration_file.hpp"
#include "io/io_error.hpp"
#include "io/lammps_data_file.hpp"
#include "profile/profile_loader.hpp"
#include "run_fixtures.hpp"
#include "core/cell_grid.hpp"
#include "scenes/packing_preparation.hpp"
#include "scenes/scene.hpp"
#include "scenes/starting_state.hpp"
#include "test_profiles.hpp"

using namespace dem2d;
namespace fs = std::filesystem;

namespace {

std::string refusalOf(const std::string& profileText, const std::vector<std::string>& overrides = {}) {
    try {
        loadProfileFromString(profileText, "hostile.toml", overrides);
    } catch (const ProfileError& e) {
        return e.what();
    }
    return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A checkpoint file around a payload (magic, version, length, payload, FNV-1a), as writeCheckpointFile writes it.
std::string checkpointFile(const std::string& payload) {
    std::string out = "DEM2DCHK";
    const std::uint32_t version = c_checkpointVersion;
    const std::uint64_t length = payload.size(), hash = fnv1a64(payload.data(), payload.size());
    out.append(reinterpret_cast<const char*>(&version), 4);
    out.append(reinterpret_cast<const char*>(&length), 8);
    out += payload;
    out.append(reinterpret_cast<const char*>(&hash), 8);
    return out;
}

// A run paused in its measurement (profiles and samples present), its checkpoint's payload.
test::CheckpointPayload pausedPayload(const std::string& name, const char* profile, std::uint64_t pauseAt) {
    REQUIRE(test::runText(name, profile, {}, pauseAt) == 0);
    const fs::path checkpoint = test::scratchDir(name) / "run" / "checkpoint.dem2d";
    return test::CheckpointPayload::ofFile(test::readText(checkpoint));
}

// Resumes a crafted checkpoint (in a directory of its own); returns the refusal, "" when it resumed.
std::string resumeRefusal(const std::string& name, const test::CheckpointPayload& crafted) {
    const fs::path dir = test::scratchDir(name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string bytes = checkpointFile(crafted.encoded());
    std::ofstream(dir / "checkpoint.dem2d", std::ios::binary) << bytes;
    std::string refusal;
    try {
        resumeRun(dir.string(), true);
    } catch (const CheckpointError& e) {
        refusal = e.what();
    }
    if (!refusal.empty()) {
        CHECK(test::readText(dir / "checkpoint.dem2d") == bytes);  // a refused checkpoint is kept as it was
        CHECK_FALSE(fs::exists(dir / "summary.toml"));             // and nothing was written beside it
    }
    return refusal;
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("issue 39 (1): group and point names that would leave --out are refused -- naming each") {
        const fs::path dir = test::scratchDir("hostile-names");
        fs::create_directories(dir);
        fs::copy_file(fs::path(DEM2D_SOURCE_DIR) / "tests/campaigns/le.toml", dir / "le.toml", fs::copy_options::overwrite_existing);
        for (const std::string name : {"../../x", "", "/abs", "..", "a/b", ".dem2d-superseded", "a b"}) {
            CAPTURE(name);
            std::ofstream(dir / "c.toml") << "[campaign]\nname = \"c\"\n[[group]]\nname = \"" << name << "\"\nbase = \"le.toml\"\n";
            std::string why;
            try {
                loadCampaign(dir / "c.toml");
            } catch (const CampaignError& e) {
                why = e.what();
            }
            CHECK(contains(why, "name '" + name + "'"));
        }
        CHECK(directoryNameProblem("yield_bulk0.9_seed1").empty());
        CHECK(directoryNameProblem("Hm14.5").empty());
        CHECK_FALSE(directoryNameProblem("..").empty());
    }

    TEST_CASE("issue 39 (5): a checkpoint whose blocks_done wraps the size check is refused -- no write past the buffer") {
        // slabs of 0.734 d lay an even number of slabs here: blocks_done = 2^(64 - a), with 2^a dividing the
        // slab grid's size, makes blocks_done * size wrap to 0, the size of an empty block array
        REQUIRE(test::runText("hostile-blocks", test::profiles::restartMicrorheometer,
                              {"measure.slab_width=0.734", "shear_cell.mu_c=0.28"}, 12000) == 0);
        test::CheckpointPayload p =
            test::CheckpointPayload::ofFile(test::readText(test::scratchDir("hostile-blocks") / "run" / "checkpoint.dem2d"));
        const std::uint64_t sums = p.field("profiles.sums").count;
        const int a = std::countr_zero(sums);
        REQUIRE(a >= 1);
        p.set<std::uint64_t>("profiles.blocks_done", std::uint64_t{1} << (64 - a));
        p.shorten("profiles.blocks", p.field("profiles.blocks").count);
        CHECK(contains(resumeRefusal("hostile-blocks-crafted", p), "profile arrays do not match the slab grid"));
    }

    TEST_CASE("issue 39 (6): the cell search under Lees-Edwards shear visits a bounded number of cells -- any width") {
        // 3000 x 6 d: one row of 2 500 cells across the sheared boundary; each cell must see a few of them
        const PeriodicBox wide{3000, 6, true, 1234.567, 0.5};
        const CellGrid grid(wide, 1.2, 0, 6);
        std::vector<std::uint32_t> cells;
        std::size_t most = 0;
        for (std::uint32_t r = 0; r < grid.cellCount(); ++r) {
            grid.neighbourCells(r, cells);
            most = std::max(most, cells.size());
        }
        CAPTURE(grid.cellsX());
        CHECK(grid.cellsX() > 2000);
        CHECK(most <= 15);  // two rows of 3, the shifted row's 6 and its unshifted 3: was 2 506 (the whole row)
        // a box 1e12 d wide is refused before any work (it hung in one rebuild, deaf to SIGINT)
        CHECK(contains(refusalOf(test::profiles::restartShearBox, {"scene.lx=1e12"}), "scene.lx"));
    }

    TEST_CASE("issue 39 (7): step counts beyond any integer are refused -- naming the key -- before anything runs") {
        const char* profile = test::profiles::restartShearBox;
        CHECK(contains(refusalOf(profile, {"measure.duration=1e300"}), "measure.duration"));
        CHECK(contains(refusalOf(profile, {"measure.transient=1e20"}), "measure.transient"));
        CHECK(contains(refusalOf(profile, {"preparation.max_time=1e300"}), "preparation.max_time"));
        const std::string stiff = refusalOf(profile, {"contact.kn=1e300"});
        CHECK(contains(stiff, "limits.max_steps"));
        CHECK(contains(stiff, "contact.kn"));  // the time step it comes from is named
        CHECK(contains(refusalOf(profile, {"numerics.n_c=1e18"}), "numerics.n_c"));
        // the limit is the profile's: raised, the same duration is accepted
        const std::vector<std::string> longRun{"measure.duration=1e7", "measure.sample_interval=1000000",
                                               "output.thermo_interval=10000000"};
        CHECK(contains(refusalOf(profile, longRun), "limits.max_steps = 1e+10"));
        std::vector<std::string> raised = longRun;
        raised.push_back("limits.max_steps=1e12");
        CHECK(refusalOf(profile, raised).empty());
    }

    TEST_CASE("issue 39 (smaller): memory and cost are estimated and refused before work -- naming the key") {
        const char* profile = test::profiles::restartShearBox;
        CHECK(contains(refusalOf(profile, {"measure.slab_width=1e-9"}), "measure.slab_width"));
        CHECK(contains(refusalOf(profile, {"measure.slab_width=1e-9"}), "GiB"));
        CHECK(contains(refusalOf(profile, {"limits.max_memory_gib=1e-6"}), "limits.max_memory_gib"));
        CHECK(contains(refusalOf(profile, {"limits.max_core_hours=1e-9"}), "limits.max_core_hours"));
        // a shear cell's grains come from its geometry: a cell a million wide is refused by its memory
        CHECK(contains(refusalOf(test::profiles::restartMicrorheometer, {"shear_cell.lx=1e7"}), "shear_cell.lx"));
        // a profile that fits is accepted and its estimate says what it costs
        const RunProfile fits = loadProfileFromString(profile, "fits.toml");
        CHECK(fits.limits.maxSteps == 1e10);
    }

    TEST_CASE("issue 39 (8): restored bookkeeping is judged whole -- each crafted counter is refused by name") {
        test::CheckpointPayload le = pausedPayload("hostile-le", test::profiles::restartShearBox, 15000);
        test::CheckpointPayload cell = pausedPayload("hostile-cell", test::profiles::restartMicrorheometer, 12000);
        // the untouched checkpoints resume: the checks refuse what is wrong, not what is real
        CHECK(resumeRefusal("hostile-le-as-is", le).empty());
        CHECK(resumeRefusal("hostile-cell-as-is", cell).empty());
        struct Craft {
            const char* what;
            test::CheckpointPayload* payload;
            std::function<void(test::CheckpointPayload&)> edit;
            const char* named;
        };
        const double nan = std::numeric_limits<double>::quiet_NaN();
        const std::vector<Craft> crafts{
            {"a transient that ends after it could have begun", &le, [](auto& p) {
                 const std::uint64_t later = p.template get<std::uint64_t>("simulation.steps") + 100000;
                 const std::uint64_t shift = later - p.template get<std::uint64_t>("run.transient_end");
                 p.template set<std::uint64_t>("run.transient_end", later);
                 p.template set<std::uint64_t>("run.measure_end", p.template get<std::uint64_t>("run.measure_end") + shift);
             }, "run.transient_end"},
            {"half the measurement", &le, [](auto& p) { p.template set<std::uint64_t>("run.measure_end", p.template get<std::uint64_t>("run.measure_end") - 2000); }, "run.measure_end"},
            {"a measurement not a whole block longer", &le, [](auto& p) { p.template set<std::uint64_t>("run.measure_end", p.template get<std::uint64_t>("run.measure_end") + 7); }, "run.measure_end"},
            {"a NaN sample", &le, [nan](auto& p) { p.template set<double>("samples.mu", nan, 1); }, "samples.mu"},
            {"a series one sample short", &le, [](auto& p) { p.shorten("samples.mu", 1); }, "samples.mu"},
            {"every series half as long", &le, [](auto& p) {
                 for (const char* s : {"samples.mu", "samples.overlap_max", "samples.overlap_mean", "samples.packing_fraction",
                                       "samples.pressure_box_Pw", "samples.shear_stress_box_Pw"})
                     p.shorten(s, p.field(s).count / 2);
             }, "samples."},
            {"samples counted in the block", &le, [](auto& p) { p.template set<std::uint64_t>("profiles.samples_in_block", 1000000); }, "profiles.blocks_done/samples_in_block"},
            {"another block length", &le, [](auto& p) { p.template set<std::uint64_t>("profiles.samples_per_block", p.template get<std::uint64_t>("profiles.samples_per_block") + 1); }, "profiles.samples_per_block"},
            {"slabs twice as wide", &le, [](auto& p) { p.template set<double>("profiles.slab_width", 2 * p.template get<double>("profiles.slab_width")); }, "profiles.slab_width"},
            {"a shifted slab grid", &le, [](auto& p) { p.template set<double>("profiles.z_min", p.template get<double>("profiles.z_min") + 1); }, "profiles.z_min"},
            {"a Lees-Edwards box made walled", &le, [](auto& p) { p.template set<bool>("box.periodic_z", false); }, "box.periodic_z"},
            {"images at another shear rate", &le, [](auto& p) { p.template set<double>("box.shear_velocity", 2 * p.template get<double>("box.shear_velocity")); }, "box.shear_velocity"},
            {"a negative cost", &le, [](auto& p) { p.template set<double>("run.timed_seconds", -1.0); }, "run.wall_seconds/run.timed_"},
            {"steps past the end", &le, [](auto& p) { p.template set<std::uint64_t>("simulation.steps", p.template get<std::uint64_t>("run.measure_end") + 10); }, "simulation.steps"},
            {"a grain of mass 1e-300", &le, [](auto& p) { p.template set<double>("store.inv_mass", 1e300, 3); }, "mass"},
            {"no profiles after samples", &le, [](auto& p) { p.template set<bool>("profiles.present", false); }, "profiles."},
            {"a free grain made a wall grain", &cell, [](auto& p) {
                 const auto n = p.field("store.kind").count;
                 for (std::uint64_t k = 0; k < n; ++k)
                     if (p.field("store.kind").bytes[k] == 0) {
                         p.field("store.kind").bytes[k] = 1;
                         p.template set<double>("store.inv_mass", 0.0, k);
                         break;
                     }
             }, "grains.kind"},
            {"bands elsewhere", &cell, [](auto& p) { p.template set<double>("bands.layer_thickness", 1.5 * p.template get<double>("bands.layer_thickness")); }, "bands."},
            {"a walled cell made periodic", &cell, [](auto& p) { p.template set<bool>("box.periodic_z", true); }, "periodic"},
        };
        for (const Craft& c : crafts) {
            const std::string what = c.what;
            CAPTURE(what);
            test::CheckpointPayload crafted = *c.payload;
            c.edit(crafted);
            const std::string why = resumeRefusal("hostile-crafted", crafted);
            CAPTURE(why);
            CHECK(contains(why, c.named));
        }
    }

    TEST_CASE("issue 39 (10): every shipped profile generates its packing for 50 seeds") {
        // lees_edwards.toml (1000 grains at packing fraction 0.497) jammed for 10 of 40 seeds
        for (const char* name : {"lees_edwards", "default", "frictionless_packing", "shear_cell", "microrheometer"}) {
            CAPTURE(name);
            const RunProfile profile = loadProfile((fs::path(DEM2D_SOURCE_DIR) / "profiles" / (std::string(name) + ".toml")).string());
            for (std::uint64_t seed = 1; seed <= 50; ++seed) {
                CAPTURE(seed);
                Random random(seed);
                const auto sim = makeScene(profile)->generate(random);
                CHECK(sim->store().size() >= static_cast<std::size_t>(std::min<std::int64_t>(profile.scene.grains, 1000)));
            }
        }
    }

    TEST_CASE("issue 39 (11): a shipped cell's Y is the calibrated Y -- mu_c from the committed calibration or refused") {
        const RunProfile cell = loadProfile(DEM2D_SOURCE_DIR "/profiles/shear_cell.toml");
        CHECK(cell.shearCell.muC == 0.2627);  // profiles/calibration/mu_c.toml, f = 0.4 (was 0.28 whatever the friction)
        REQUIRE_FALSE(cell.notes.empty());
        CHECK(contains(cell.notes.front(), "from the committed calibration"));
        CHECK(contains(cell.resolvedToml, "mu_c = 0.2627"));  // the run's profile.toml records the number
        CHECK(loadProfile(DEM2D_SOURCE_DIR "/profiles/microrheometer.toml", {"contact.friction=0"}).shearCell.muC == 0.0893);
        // a friction the calibration lacks: refused, naming the key, unless the profile sets mu_c
        CHECK(contains(refusalOf("[scene]\ntype = \"shear_cell\"\n[contact]\nfriction = 0.3\n"), "shear_cell.mu_c"));
        CHECK(refusalOf("[scene]\ntype = \"shear_cell\"\n[contact]\nfriction = 0.3\n[shear_cell]\nmu_c = 0.25\n").empty());
        // a Lees-Edwards box does not need one (its profiles' Y column is then empty)
        CHECK(refusalOf("[scene]\ntype = \"lees_edwards\"\n[contact]\nfriction = 0.3\n").empty());
        // a tier's stiffness differs from the calibration's: used, with a warning that says so
        const RunProfile stiff = loadProfile(DEM2D_SOURCE_DIR "/profiles/shear_cell.toml", {"contact.kn=1e5"});
        CHECK(stiff.shearCell.muC == 0.2627);
        CHECK(std::any_of(stiff.warnings.begin(), stiff.warnings.end(), [](const std::string& w) { return contains(w, "kn / scene.pressure"); }));
    }

    TEST_CASE("issue 39 (smaller): state readers refuse extra columns -- 3D z -- duplicate contacts -- non-physical masses") {
        const std::string config =
            "dem2d-configuration 2\nbox 10 10 1 0 0\ngrains 2\n0 0 1 1 0 0 0 0.5 1\n1 0 3 3 0 0 0 0.5 1\ncontacts 1\n0 1 0.01\nstate 0\n";
        CHECK_NOTHROW(parseConfiguration(config, "ok.config"));
        auto refusal = [](auto parse, std::string text, const std::string& from, const std::string& to) {
            text.replace(text.find(from), from.size(), to);
            try {
                parse(text, "bad");
            } catch (const std::runtime_error& e) {
                return std::string(e.what());
            }
            return std::string();
        };
        const auto readConfig = [](const std::string& t, const std::string& s) { return parseConfiguration(t, s); };
        CHECK(contains(refusal(readConfig, config, "0.5 1\n1 0", "0.5 1 7\n1 0"), "unexpected '7'"));
        CHECK(contains(refusal(readConfig, config, "contacts 1\n0 1 0.01\n", "contacts 2\n0 1 0.01\n0 1 0.02\n"), "appears twice"));
        CHECK(contains(refusal(readConfig, config, "0.5 1\n1 0", "0.5 0\n1 0"), "mass"));
        CHECK(contains(refusal(readConfig, config, "0.5 1\n1 0", "0.5 1e-300\n1 0"), "mass"));
        CHECK(contains(refusal(readConfig, config, "box 10 10", "box 1e12 10"), "1e8"));
        const std::string data = "LAMMPS data\n\n2 atoms\n0 10 xlo xhi\n0 10 ylo yhi\n-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n"
                                 "1 1 1.0 1.909859 1 1 0\n2 1 1.0 1.909859 3 3 0\n";
        const auto readData = [](const std::string& t, const std::string& s) { return parseLammpsData(t, s); };
        CHECK_NOTHROW(parseLammpsData(data, "ok.data"));
        CHECK_NOTHROW(parseLammpsData(std::string(data).replace(data.find("3 3 0"), 5, "3 3 0 0 0 0"), "flags.data"));
        CHECK(contains(refusal(readData, data, "3 3 0\n", "3 3 0.7\n"), "z = 0"));
        CHECK(contains(refusal(readData, data, "3 3 0\n", "3 3 0 extra\n"), "unexpected 'extra'"));
        CHECK(contains(refusal(readData, data, "2 1 1.0 1.909859", "2 1 1.0 1e-300"), "mass"));
    }

    TEST_CASE("issue 39 (4): a state the time step cannot integrate is refused -- naming scene.initial_configuration") {
        // a grain 1e-6 m light in a profile stepped for grains of 1 m: the state that segfaulted in the cell grid
        const fs::path dir = test::scratchDir("hostile-light");
        fs::create_directories(dir);
        std::ofstream(dir / "light.config")
            << "dem2d-configuration 2\nbox 10 10 1 0 0\ngrains 2\n0 0 1 1 0 0 0 0.5 1e-6\n1 0 3 3 0 0 0 0.5 1\ncontacts 0\nstate 0\n";
        std::string why;
        try {
            test::runText("hostile-light-run", test::profiles::restartShearBox,
                          {"scene.initial_configuration=" + (dir / "light.config").string()});
        } catch (const SceneStateError& e) {
            why = e.what();
        }
        CHECK(contains(why, "scene.initial_configuration"));
        CHECK(contains(why, "numerics.n_c"));
        CHECK_FALSE(fs::exists(test::scratchDir("hostile-light-run") / "run" / "profile.toml"));  // nothing written
    }

    TEST_CASE("issue 39 (smaller): a disk that refuses a write says why (strerror) -- an IoError -- not bad input") {
        const fs::path dir = test::scratchDir("hostile-io");
        fs::create_directories(dir);
        std::ofstream(dir / "a-file") << "x";
        std::string why;
        try {
            writeFileAtomically((dir / "a-file" / "summary.toml").string(), "x");
        } catch (const IoError& e) {
            why = e.what();
        }
        CHECK(contains(why, "Not a directory"));
        // a checkpoint that is not there is a refused checkpoint, not an I/O failure
        CHECK_THROWS_AS(readCheckpointFile((dir / "none.dem2d").string()), CheckpointError);
    }

    TEST_CASE("issue 39 (smaller): a campaign's size is checked before it is expanded") {
        const fs::path dir = test::scratchDir("hostile-huge");
        fs::create_directories(dir);
        fs::copy_file(fs::path(DEM2D_SOURCE_DIR) / "tests/campaigns/le.toml", dir / "le.toml", fs::copy_options::overwrite_existing);
        // 1000 x 1000 points: refused at once (it grew past 2 GB in a dry run)
        std::string axis = "[";
        for (int k = 0; k < 1000; ++k) axis += std::to_string(0.001 * (k + 1)) + (k < 999 ? "," : "]");
        std::ofstream(dir / "c.toml") << "[campaign]\nname = \"huge\"\n[[group]]\nname = \"g\"\nbase = \"le.toml\"\n[group.axes]\n"
                                      << "\"lees_edwards.inertial_number\" = " << axis << "\n\"measure.duration\" = " << axis << "\n";
        std::string why;
        try {
            loadCampaign(dir / "c.toml");
        } catch (const CampaignError& e) {
            why = e.what();
        }
        CHECK(contains(why, "max_points"));
    }

    TEST_CASE("a stop request interrupts the loops that run before a checkpoint exists") {
        const RunProfile profile = loadProfileFromString(test::profiles::restartShearBox, "stop.toml");
        PeriodicBox box{profile.scene.lx, profile.scene.lz, true};
        Random random(1);
        {
            const StopSignals signals;
            std::raise(SIGTERM);
            CHECK(stopSignal() == SIGTERM);
            CHECK_THROWS_AS(throwIfStopRequested(), StopRequested);
            // the insertion of a packing stops at its next grain
            CHECK_THROWS_AS(insertRandomGrains(profile.scene, box, random), StopRequested);
        }
        CHECK(stopSignal() == 0);  // the request ends with the signals' guard
        CHECK(insertRandomGrains(profile.scene, box, random).size() == 60);
    }
}

TEST_SUITE("physics") {
    TEST_CASE("issue 39 (9): analyze leaves an unsteady run out of every fit -- says so -- or uses it on request and names it") {
        // a 2 t0 shear cell (its walls not closed: steady_state = false) and a copy of a committed steady
        // cell marked unsteady, beside the committed cell itself
        REQUIRE(test::runText("hostile-unsteady", test::profiles::smallShearCell, {"measure.transient=0.5", "measure.duration=1.5"}) == 0);
        const fs::path unsteady = test::scratchDir("hostile-unsteady") / "run";
        REQUIRE_FALSE(test::readSummary("hostile-unsteady")["steady_state"].value_or(true));
        const fs::path root = test::scratchDir("hostile-analyze");
        fs::remove_all(root);
        fs::create_directories(root);
        const fs::path committed = fs::path(DEM2D_SOURCE_DIR) / "docs/results/shear_cell_Yb0.9";
        fs::copy(committed, root / "steady", fs::copy_options::recursive);
        fs::copy(committed, root / "marked", fs::copy_options::recursive);
        for (const char* d : {"steady", "marked"}) fs::remove(root / d / "analysis.toml");  // what analyze writes
        std::string summary = test::readText(root / "marked" / "summary.toml");
        summary.replace(summary.find("steady_state = true"), 19, "steady_state = false");
        std::ofstream(root / "marked" / "summary.toml") << summary;
        AnalyzeOptions o;
        o.runDirectories = {(root / "steady").string(), (root / "marked").string(), unsteady.string()};
        o.outDirectory = (root / "out").string();
        o.muC = 0.27, o.mu2 = 0.65, o.i0 = 0.3;
        o.plots = false;
        o.quiet = true;
        REQUIRE(analyzeRuns(o) == 0);
        const toml::table left = toml::parse_file((root / "out" / "calibration.toml").string());
        REQUIRE(left["runs_left_out_not_steady"].as_array());
        CHECK(left["runs_left_out_not_steady"].as_array()->size() == 2);
        CHECK_FALSE(fs::exists(unsteady / "analysis.toml"));  // nothing fitted through them
        CHECK_FALSE(fs::exists(root / "marked" / "analysis.toml"));
        const std::string ells = test::readText(root / "out" / "ell_points.csv");
        CHECK(ells.find("steady") != std::string::npos);
        CHECK(ells.find("marked") == std::string::npos);
        // asked for, the marked run is used and named as used
        o.includeUnsteady = true;
        o.runDirectories = {(root / "steady").string(), (root / "marked").string()};
        REQUIRE(analyzeRuns(o) == 0);
        const toml::table used = toml::parse_file((root / "out" / "calibration.toml").string());
        CHECK(used["unsteady_runs_used"].as_array()->size() == 1);
        CHECK(fs::exists(root / "marked" / "analysis.toml"));
        CHECK(test::readText(root / "out" / "ell_points.csv").find("marked") != std::string::npos);
        // only unsteady runs: refused, saying how to use them
        o.includeUnsteady = false;
        o.runDirectories = {unsteady.string()};
        CHECK_THROWS_WITH_AS(analyzeRuns(o), doctest::Contains("--include-unsteady"), std::runtime_error);
    }

    TEST_CASE("issue 39 (11): measure.transient = 0 freezes the yield controller from the first step") {
        // measurement_controller_time = 0: the bands must stay as the transient (none) left them
        REQUIRE(test::runText("hostile-no-transient", test::profiles::restartMicrorheometer,
                              {"measure.transient=0", "shear_cell.measurement_controller_time=0"}, 2000) == 0);
        test::CheckpointPayload p =
            test::CheckpointPayload::ofFile(test::readText(test::scratchDir("hostile-no-transient") / "run" / "checkpoint.dem2d"));
        CHECK(p.get<bool>("controller.frozen"));  // was false: no step ever ended the transient
    }

    TEST_CASE("issue 39 (12): resume is bitwise for every output -- and a finished run resumed keeps its cost") {
        // slabs of 0.734 d: the width at which the checkpoint's recomputed z_min was 1 ulp off (profiles.csv 1e-12)
        const std::vector<std::string> slabs{"measure.slab_width=0.734", "shear_cell.mu_c=0.28"};
        REQUIRE(test::runText("hostile-resume-whole", test::profiles::restartMicrorheometer, slabs) == 0);
        REQUIRE(test::runText("hostile-resume-split", test::profiles::restartMicrorheometer, slabs, 12000) == 0);
        const fs::path split = test::scratchDir("hostile-resume-split") / "run";
        test::CheckpointPayload p = test::CheckpointPayload::ofFile(test::readText(split / "checkpoint.dem2d"));
        CHECK(p.get<double>("profiles.z_min") ==
              -0.5 * p.get<double>("profiles.slab_width") * static_cast<double>(p.get<std::uint64_t>("profiles.slab_count")));
        REQUIRE(resumeRun(split.string(), true) == 0);
        const fs::path whole = test::scratchDir("hostile-resume-whole") / "run";
        for (const char* file : {"profiles.csv", "profiles_blocks.csv", "final.config", "timeseries.csv"}) {
            CAPTURE(file);
            CHECK(test::readText(whole / file) == test::readText(split / file));
        }
        // a finished run with its final checkpoint, resumed: nothing to step, the cost of its steps still reported
        std::vector<std::string> final = slabs;
        final.push_back("output.checkpoint_interval=100000");
        REQUIRE(test::runText("hostile-resume-finished", test::profiles::restartMicrorheometer, final) == 0);
        const double cost = test::readSummary("hostile-resume-finished")["ns_per_particle_step"].value_or(0.0);
        CHECK(cost > 0);
        REQUIRE(resumeRun((test::scratchDir("hostile-resume-finished") / "run").string(), true) == 0);
        CHECK(test::readSummary("hostile-resume-finished")["ns_per_particle_step"].value_or(0.0) == doctest::Approx(cost).epsilon(0.5));  // was 0
    }
}
