// `dem2d analyze` end to end: calibration from synthetic Lees-Edwards run directories, the
// committed shear-cell and micro-rheometer results through the linear and non-local models,
// and clear refusals of what is not a run.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "analysis/rheology_fits.hpp"
#include "analyze_command.hpp"
#include "core/random.hpp"

using namespace dem2d;
namespace fs = std::filesystem;

namespace {

fs::path freshDirectory(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("dem2d-test-analyze-" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

void write(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

// A Lees-Edwards run directory holding only what analyze reads.
fs::path fakeLeesEdwardsRun(const fs::path& parent, int index, double inertial, double mu, double phi) {
    const fs::path dir = parent / fmt::format("le{}", index);
    fs::create_directories(dir);
    write(dir / "profile.toml", "[scene]\ntype = \"lees_edwards\"\n");
    write(dir / "summary.toml", fmt::format("scene = \"lees_edwards\"\ninertial_number = {}\nmu = {}\nmu_err = 0.003\n"
                                            "packing_fraction = {}\npacking_fraction_err = 0.0005\n",
                                            inertial, mu, phi));
    write(dir / "profiles.csv", "z_d,phi\n0,0.8\n");
    return dir;
}

double tomlNumber(const fs::path& file, const std::string& path) {
    const toml::table t = toml::parse_file(file.string());
    const auto v = t.at_path(path).value<double>();
    REQUIRE_MESSAGE(v.has_value(), file.string() << " has no " << path);
    return *v;
}

}  // namespace

TEST_SUITE("analysis") {
    TEST_CASE("analyze fits mu(I) and phi(I) from Lees-Edwards run directories") {
        const fs::path root = freshDirectory("le");
        MuOfIFit truth;
        truth.muC = 0.27, truth.mu2 = 0.65, truth.i0 = 0.3;
        AnalyzeOptions options;
        Random random(7);
        int index = 0;
        for (double inertial : {0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0}) {
            const double noise = 0.003 * (2 * random.uniform() - 1);  // within one error bar
            options.runDirectories.push_back(
                fakeLeesEdwardsRun(root, index++, inertial, truth(inertial) + noise, 0.81 - 0.25 * inertial).string());
        }
        options.outDirectory = (root / "out").string();
        options.plots = false;
        options.quiet = true;
        REQUIRE(analyzeRuns(options) == 0);
        const fs::path cal = root / "out" / "calibration.toml";
        // uniform noise of half-width 0.003 against errors of 0.003: each parameter within 3 of its errors
        for (auto [key, value] : {std::pair{"mu_of_I.mu_c", truth.muC}, {"mu_of_I.mu_2", truth.mu2}, {"mu_of_I.I_0", truth.i0}}) {
            CAPTURE(key);
            CHECK(std::abs(tomlNumber(cal, key) - value) < 3 * tomlNumber(cal, std::string(key) + "_err"));
        }
        CHECK(tomlNumber(cal, "phi_of_I.phi_c") == doctest::Approx(0.81).epsilon(1e-3));
        CHECK(tomlNumber(cal, "phi_of_I.a") == doctest::Approx(0.25).epsilon(1e-2));
        CHECK(fs::exists(root / "out" / "mu_phi_points.csv"));
        CHECK(fs::exists(root / "out" / "mu_phi_model.csv"));
    }

    TEST_CASE("analyze compares the committed shear cells with the linear and non-local models") {
        const fs::path root = freshDirectory("cells");
        for (const char* run : {"shear_cell_Yb0.9", "microrheometer"})
            fs::copy(fs::path(DEM2D_SOURCE_DIR) / "docs" / "results" / run, root / run, fs::copy_options::recursive);
        AnalyzeOptions options;
        options.runDirectories = {(root / "shear_cell_Yb0.9").string(), (root / "microrheometer").string()};
        options.muC = 0.27, options.mu2 = 0.65, options.i0 = 0.3;
        options.plots = false;
        options.quiet = true;
        REQUIRE(analyzeRuns(options) == 0);

        // the bulk cell: the same sinh fit and window as the run's own summary
        const fs::path bulk = root / "shear_cell_Yb0.9" / "analysis.toml";
        CHECK(tomlNumber(bulk, "measured.ell_d") ==
              doctest::Approx(tomlNumber(root / "shear_cell_Yb0.9" / "summary.toml", "ell_d")).epsilon(1e-5));
        // one ell point: nu = chi / kappa = (1 - Y_b) ell^2, and the linear ell reproduces it
        const double yb = tomlNumber(bulk, "measured.yield_bulk"), ell = tomlNumber(bulk, "measured.ell_d");
        CHECK(tomlNumber(root / "analysis" / "calibration.toml", "chi_of_kappa.nu") ==
              doctest::Approx((1 - yb) * ell * ell).epsilon(1e-4));
        CHECK(tomlNumber(bulk, "linear_prediction.ell_d") == doctest::Approx(ell).epsilon(1e-4));
        // Y re-expressed with mu_c = 0.27 instead of the run's 0.28
        CHECK(yb == doctest::Approx(tomlNumber(root / "shear_cell_Yb0.9" / "summary.toml", "yield_bulk_measured") *
                                    0.28 / 0.27).epsilon(1e-5));
        const toml::table bulkTable = toml::parse_file(bulk.string());
        CHECK(bulkTable.at_path("nonlocal_solver.converged").value<bool>() == true);
        CHECK(fs::exists(root / "shear_cell_Yb0.9" / "model_profiles.csv"));
        // no adjustable parameter, yet the model's gammadot_b is within a factor 2 of the DEM's
        const double gbModel = tomlNumber(bulk, "nonlocal_solver.gammadot_b_per_t0");
        const double gbMeasured = tomlNumber(bulk, "measured.gammadot_b_per_t0");
        CHECK(gbModel / gbMeasured > 0.5);
        CHECK(gbModel / gbMeasured < 2.0);

        // the micro-rheometer: Eq. 5 and the exact ratio close (H_b / ell ~ 2), fluidity's R = Y_b/|Y_m|
        const fs::path micro = root / "microrheometer" / "analysis.toml";
        const double eq5 = tomlNumber(micro, "linear_prediction.shear_rate_ratio_eq5");
        const double exact = tomlNumber(micro, "linear_prediction.shear_rate_ratio_exact");
        CHECK(std::abs(exact / eq5 - 1) < 0.02);
        CHECK(tomlNumber(micro, "linear_prediction.R_gradient_expansion") == 1.0);
        CHECK(tomlNumber(micro, "linear_prediction.R_fluidity") ==
              doctest::Approx(tomlNumber(micro, "measured.yield_bulk") / std::abs(tomlNumber(micro, "measured.yield_band"))));
        CHECK(tomlNumber(micro, "measured.gammadot_m_per_t0") < 0);  // the band is sheared against the bulk
        CHECK(tomlNumber(micro, "nonlocal_solver.gammadot_m_per_t0") < 0);
    }

    TEST_CASE("analyze refuses what is not a run and unknown options with clear errors") {
        const fs::path root = freshDirectory("bad");
        AnalyzeOptions options;
        options.runDirectories = {root.string()};
        options.quiet = true;
        CHECK_THROWS_WITH_AS(analyzeRuns(options), doctest::Contains("no profile.toml"), std::runtime_error);
        options.runDirectories = {};
        CHECK_THROWS_WITH_AS(analyzeRuns(options), doctest::Contains("no run directory"), std::runtime_error);
        const fs::path run = fakeLeesEdwardsRun(root, 0, 0.1, 0.38, 0.79);
        options.runDirectories = {run.string()};
        options.wallBoundary = "sticky";
        CHECK_THROWS_WITH_AS(analyzeRuns(options), doctest::Contains("unknown wall boundary 'sticky'"), std::runtime_error);
        options.wallBoundary = "local";
        write(run / "summary.toml", "scene = \"lees_edwards\"\nmu = 0.38\n");  // no inertial_number
        CHECK_THROWS_WITH_AS(analyzeRuns(options), doctest::Contains("no number 'inertial_number'"), std::runtime_error);
    }
}
