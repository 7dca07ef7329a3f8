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

// A shear cell without band whose bulk profile is an exact u_x = u_H sinh(z/ell) / sinh(H/ell) on
// |z| <= H = 20 d (slabs of 0.5 d, error 1e-4 d/t0), Y = Y_b in the bulk and rising to 2 beyond, so
// that the analysis finds the bulk boundary; P = 1.5, tau = Y mu_c P with the run's mu_c = 0.28.
fs::path syntheticCell(const fs::path& parent, const std::string& name, double yb, double ell) {
    const fs::path dir = parent / name;
    fs::create_directories(dir);
    write(dir / "profile.toml", "[scene]\ntype = \"shear_cell\"\n[shear_cell]\nh_b = 20.5\nmu_c = 0.28\n");
    write(dir / "summary.toml", fmt::format("scene = \"shear_cell\"\nyield_bulk_measured = {}\nyield_bulk_measured_err = 0.002\n", yb));
    std::string csv = "z_d,phi,ux_d_per_t0,ux_d_per_t0_err,gammadot_per_t0,gammadot_per_t0_err,P_Pw,tau_Pw,I,Y\n";
    const double h = 20.0, uH = 0.3;
    for (int k = -52; k <= 52; ++k) {
        const double z = 0.5 * k;
        const double inside = std::abs(z) <= h;
        const double u = inside ? uH * std::sinh(z / ell) / std::sinh(h / ell) : (z > 0 ? 1 : -1) * (uH + 0.05 * (std::abs(z) - h));
        const double g = inside ? uH * std::cosh(z / ell) / (ell * std::sinh(h / ell)) : 0.05;
        const double y = inside ? yb : std::min(2.0, yb + 0.2 * (std::abs(z) - h));
        csv += fmt::format("{},0.81,{},1e-4,{},1e-5,1.5,{},{},{}\n", z, u, g, y * 0.28 * 1.5, g / std::sqrt(1.5 / 1.2732), y);
    }
    write(dir / "profiles.csv", csv);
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
            const std::string parameter = key;  // CAPTURE cannot take a structured binding (clang 14)
            CAPTURE(parameter);
            CHECK(std::abs(tomlNumber(cal, key) - value) < 3 * tomlNumber(cal, std::string(key) + "_err"));
        }
        CHECK(tomlNumber(cal, "phi_of_I.phi_c") == doctest::Approx(0.81).epsilon(1e-3));
        CHECK(tomlNumber(cal, "phi_of_I.a") == doctest::Approx(0.25).epsilon(1e-2));
        CHECK(fs::exists(root / "out" / "mu_phi_points.csv"));
        CHECK(fs::exists(root / "out" / "mu_phi_model.csv"));
    }

    TEST_CASE("a run path that needs quoting is quoted in analyze's tables (RFC 4180)") {
        const fs::path root = freshDirectory("quoted") / "runs, \"the first\"";
        fs::create_directories(root);
        MuOfIFit truth;
        truth.muC = 0.27, truth.mu2 = 0.65, truth.i0 = 0.3;
        AnalyzeOptions options;
        int index = 0;
        for (double inertial : {0.001, 0.003, 0.01, 0.03, 0.1, 0.3, 1.0})
            options.runDirectories.push_back(fakeLeesEdwardsRun(root, index++, inertial, truth(inertial), 0.81).string());
        options.outDirectory = (root.parent_path() / "out").string();
        options.plots = false;
        options.quiet = true;
        REQUIRE(analyzeRuns(options) == 0);
        std::ifstream in(root.parent_path() / "out" / "mu_phi_points.csv");
        std::string line, text;
        while (std::getline(in, line)) text += line + "\n";
        // by hand: the field in quotes, each quote doubled, the comma inside kept in the field
        std::string expected = "\"";
        for (const char c : (root / "le0").string()) expected += c == '"' ? std::string("\"\"") : std::string(1, c);
        expected += "\",0.001,";
        CAPTURE(text);
        CHECK(text.find(expected) != std::string::npos);
    }

    TEST_CASE("analyze recovers nu and each ell from cells whose profiles are exact sinh profiles") {
        // ell(Y_b) = sqrt(nu / (1 - Y_b)) with nu = 5 at Y_b = 0.6, 0.75, 0.9 (ell = 3.5, 4.5, 7.1 d);
        // mu_c = 0.27 re-expresses each Y_b as 0.28 / 0.27 of it, which the fit must use. An exact
        // profile fits to round-off: ell within 1e-6, and nu (a weighted fit of chi = 1 - Y against
        // kappa = 1/ell^2) equals its least-squares value computed here independently, to 1e-6.
        const fs::path root = freshDirectory("synthetic-cells");
        AnalyzeOptions options;
        const double nuTrue = 5.0;
        std::vector<double> kappa, chi;
        for (const double yb : {0.6, 0.75, 0.9}) {
            const double rescaled = yb * 0.28 / 0.27;
            const double ell = std::sqrt(nuTrue / (1 - yb));
            options.runDirectories.push_back(syntheticCell(root, fmt::format("cell{}", yb), yb, ell).string());
            kappa.push_back(1 / (ell * ell));
            chi.push_back(1 - rescaled);
        }
        options.muC = 0.27, options.mu2 = 0.65, options.i0 = 0.3;
        options.outDirectory = (root / "out").string();
        options.plots = false;
        options.quiet = true;
        REQUIRE(analyzeRuns(options) == 0);
        std::vector<double> kappaErr;
        for (std::size_t k = 0; k < 3; ++k) {
            const fs::path a = fs::path(options.runDirectories[k]) / "analysis.toml";
            const double ell = tomlNumber(a, "measured.ell_d");
            CHECK(ell == doctest::Approx(1 / std::sqrt(kappa[k])).epsilon(1e-6));
            kappaErr.push_back(2 * kappa[k] * tomlNumber(a, "measured.ell_d_err") / ell);
        }
        // chi = nu kappa through the origin, weighted by the effective variance s_chi^2 + nu^2 s_kappa^2
        // (s_chi = 2e-3 x 0.28/0.27, s_kappa from each fit's ell error), solved by iteration here
        const double sChi = 0.002 * 0.28 / 0.27;
        double nuExpected = 1;
        for (int iteration = 0; iteration < 100; ++iteration) {
            double skc = 0, skk = 0;
            for (std::size_t k = 0; k < 3; ++k) {
                const double w = 1 / (sChi * sChi + nuExpected * nuExpected * kappaErr[k] * kappaErr[k]);
                skc += w * kappa[k] * chi[k], skk += w * kappa[k] * kappa[k];
            }
            nuExpected = skc / skk;
        }
        // calibration.toml writes nu to 6 significant digits
        CHECK(tomlNumber(root / "out" / "calibration.toml", "chi_of_kappa.nu") == doctest::Approx(nuExpected).epsilon(2e-5));
        CHECK(std::abs(nuExpected - nuTrue) > 0.1);  // the mu_c re-expression moved it: a real check of the rescale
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
        // (nu from ell points: the synthetic cells above; one point would only be its own inverse)
        const double yb = tomlNumber(bulk, "measured.yield_bulk");
        // Y re-expressed with mu_c = 0.27 instead of the run's 0.28
        CHECK(yb == doctest::Approx(tomlNumber(root / "shear_cell_Yb0.9" / "summary.toml", "yield_bulk_measured") *
                                    0.28 / 0.27).epsilon(1e-5));
        const toml::table bulkTable = toml::parse_file(bulk.string());
        CHECK(bulkTable.at_path("nonlocal_solver.converged").value<bool>() == true);
        CHECK(fs::exists(root / "shear_cell_Yb0.9" / "model_profiles.csv"));
        // (the solver's numbers are checked against exact solutions in test_rheology_analysis.cpp; here
        // only that analyze ran it on the measured profiles and reports it)
        CHECK(tomlNumber(bulk, "nonlocal_solver.gammadot_b_per_t0") > 0);

        // the micro-rheometer: Eq. 5 and the exact ratio close (H_b / ell ~ 2), fluidity's R = Y_b/|Y_m|
        const fs::path micro = root / "microrheometer" / "analysis.toml";
        const double eq5 = tomlNumber(micro, "linear_prediction.shear_rate_ratio_eq5");
        const double exact = tomlNumber(micro, "linear_prediction.shear_rate_ratio_exact");
        CHECK(std::abs(exact / eq5 - 1) < 0.02);
        // the fluidity's R = Y_b / |Y_m| (outer over inner) from the run's own summary, re-expressed by
        // hand with mu_c = 0.27: a convention (outer / inner, not the paper's inverse) that can be wrong
        const fs::path microSummary = root / "microrheometer" / "summary.toml";
        const double ybHand = tomlNumber(microSummary, "yield_bulk_measured") * 0.28 / 0.27;
        const double ymHand = tomlNumber(microSummary, "yield_band_measured") * 0.28 / 0.27;
        CHECK(tomlNumber(micro, "linear_prediction.R_fluidity") == doctest::Approx(ybHand / std::abs(ymHand)).epsilon(1e-5));
        CHECK(tomlNumber(micro, "linear_prediction.R_fluidity") > 1);  // |Y_m| < Y_b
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
