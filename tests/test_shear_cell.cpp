// The shear cell: momentum balance of the measured stresses, wall pressure, the micro-rheometer's
// stress jump, and what a frictionless scene skips.
#include <doctest/doctest.h>

#include <cmath>

#include "kernels/body_forces.hpp"
#include "run_fixtures.hpp"
#include "test_profiles.hpp"

using namespace dem2d;

namespace {

// A small cell (L_x = 12, Delta = 3, H_b = 5: about 190 grains) sheared for 60 t0.
const std::map<std::string, std::vector<double>>& smallCellProfiles() {
    static const auto profiles = [] {
        REQUIRE(test::runText("cell", test::profiles::smallShearCell) == 0);
        return test::readProfiles("cell");
    }();
    return profiles;
}

}  // namespace

TEST_SUITE("physics") {
    TEST_CASE("the time-averaged wall normal stress equals P_w within 2 percent") {
        smallCellProfiles();
        const toml::table summary = test::readSummary("cell");
        const double stress = *summary["wall_normal_stress_Pw"].value<double>();
        const double error = *summary["wall_normal_stress_Pw_err"].value<double>();
        CAPTURE(stress);
        CAPTURE(error);
        CHECK(std::abs(stress - 1.0) < 0.02);
        CHECK(error < 0.02);  // the measurement resolves the 2 % bound
    }

    TEST_CASE("momentum balance: measured stress differences equal the integrated body forces") {
        // Integral form of dP/dz = f_z and dtau/dz = -f_x (Cauchy sigma, P = -sigma_zz,
        // tau = sigma_xz): between any two slabs a < b of the filled gap,
        // P_b - P_a = sum of body-force density * slab width over (a, b], and tau is
        // uniform (no x forces). Tolerance: 3 combined standard errors plus half a
        // slab of body force (where in a slab the force acts is not resolved). The pairs of
        // slabs share blocks and overlap, so with ~90 comparisons a few at 3 errors are expected
        // by chance: at most 5 % may exceed it, none 5 errors.
        const auto& p = smallCellProfiles();
        const auto& z = p.at("z_d");
        const auto& P = p.at("P_Pw");
        const auto& Perr = p.at("P_Pw_err");
        const auto& tau = p.at("tau_Pw");
        const auto& tauErr = p.at("tau_Pw_err");
        const auto& bz = p.at("body_fz_Pw_per_d");
        const auto& phi = p.at("phi");
        std::vector<std::size_t> filled;
        for (std::size_t k = 0; k < z.size(); ++k)
            if (phi[k] > 0.6 && std::isfinite(P[k])) filled.push_back(k);
        REQUIRE(filled.size() > 10);
        // stay a grain away from the walls, where branch vectors end on wall grains
        const std::size_t first = filled[1], last = filled[filled.size() - 2];
        const double width = z[1] - z[0];
        int checked = 0;
        double bodyMax = 0;
        for (double b : bz) bodyMax = std::max(bodyMax, std::abs(b));
        int beyond3 = 0;
        for (std::size_t a = first; a < last; ++a) {
            double integral = 0;
            for (std::size_t b = a + 1; b <= last; ++b) {
                integral += bz[b] * width;
                const double slack = 0.5 * width * bodyMax;
                const double errorP = std::hypot(Perr[a], Perr[b]), errorTau = std::hypot(tauErr[a], tauErr[b]);
                const double missP = std::abs((P[b] - P[a]) - integral), missTau = std::abs(tau[b] - tau[a]);
                CAPTURE(z[a]);
                CAPTURE(z[b]);
                CHECK(missP < 5 * errorP + slack);
                CHECK(missTau < 5 * errorTau + 0.01);
                beyond3 += (missP >= 3 * errorP + slack) + (missTau >= 3 * errorTau + 0.01);
                ++checked;
            }
        }
        CHECK(checked > 50);
        CAPTURE(beyond3);
        CHECK(beyond3 <= 0.05 * 2 * checked);
        // the layers do raise the pressure: bulk above the wall value
        const toml::table summary = test::readSummary("cell");
        CHECK(*summary["bulk_pressure_measured_Pw"].value<double>() > 1.05);
    }

    TEST_CASE("the shear-stress jump across each micro-rheometer line equals its line force per length") {
        // Band of half width H_m = 3 with target Y_m = -0.5 (sheared against the bulk):
        // tau inside the band must differ from tau outside by F_line / L_x.
        const std::string cell = std::string(test::profiles::smallShearCell) + "";
        REQUIRE(test::runText("band", cell, {"scene.type=microrheometer", "shear_cell.h_m=3.0", "shear_cell.h_b=4.0", "shear_cell.yield_band=-0.5",
                                             "shear_cell.line_width=1.0"}) == 0);
        const auto p = test::readProfiles("band");
        const toml::table summary = test::readSummary("band");
        const double jump = *summary["line_force_Pw_d"].value<double>() / 12.0;
        const auto& z = p.at("z_d");
        const auto& tau = p.at("tau_Pw");
        const auto& tauErr = p.at("tau_Pw_err");
        double inside = 0, insideVar = 0, outside = 0, outsideVar = 0;
        int nIn = 0, nOut = 0;
        for (std::size_t k = 0; k < z.size(); ++k) {
            const double a = std::abs(z[k]);
            if (a < 2.0) inside += tau[k], insideVar += tauErr[k] * tauErr[k], ++nIn;
            else if (a > 4.0 && a < 6.5) outside += tau[k], outsideVar += tauErr[k] * tauErr[k], ++nOut;
        }
        REQUIRE(nIn > 0);
        REQUIRE(nOut > 0);
        const double measured = outside / nOut - inside / nIn;
        const double error = std::hypot(std::sqrt(outsideVar) / nOut, std::sqrt(insideVar) / nIn);
        CAPTURE(measured);
        CAPTURE(jump);
        CAPTURE(error);
        CHECK(jump > 0.1);  // the band is really driven
        CHECK(std::abs(measured - jump) < 3 * error + 0.02);
    }

    TEST_CASE("in stress drive the measured wall shear stress equals the imposed one") {
        // The walls' x motion is integrated under the imposed force; in steady flow the
        // contact force on each wall balances it on average. Imposed tau = 0.4 P_w is
        // above mu_c P_w, so the cell flows. Tolerance: 3 standard errors + 0.01.
        REQUIRE(test::runText("stress-drive", test::profiles::smallShearCell,
                              {"shear_cell.drive=stress", "shear_cell.shear_stress=0.4"}) == 0);
        const toml::table summary = test::readSummary("stress-drive");
        const double tau = *summary["wall_shear_stress_Pw"].value<double>();
        const double error = *summary["wall_shear_stress_Pw_err"].value<double>();
        CAPTURE(tau);
        CAPTURE(error);
        CHECK(std::abs(tau - 0.4) < 3 * error + 0.01);
        CHECK(error < 0.05);
    }

    TEST_CASE("a frictionless shear cell runs the frictionless kernel and never spins a grain") {
        REQUIRE(test::runText("frictionless", test::profiles::smallShearCell, {"contact.friction=0.0", "measure.transient=2.0",
                                                           "measure.duration=2.0"}) == 0);
        const toml::table summary = test::readSummary("frictionless");
        CHECK(summary["kernel"].value_or(std::string()).starts_with("hooke.frictionless."));
        const std::string final = test::readText(test::scratchDir("frictionless") / "run" / "final.config");
        CHECK(final.find("contacts 0\n") != std::string::npos);  // no tangential history kept
    }
}

TEST_SUITE("physics") {
    TEST_CASE("a cell whose walls have not closed is not steady -- and says which criterion failed") {
        // 1 t0 of transient and 1 of measurement: the walls of a fresh insertion (~55 % dilated here)
        // are still far apart; the old rule (the wall shear stress's halves) called this steady
        REQUIRE(test::runText("unsettled-cell", test::profiles::smallShearCell, {"measure.transient=1.0", "measure.duration=1.0"}) == 0);
        const toml::table s = test::readSummary("unsettled-cell");
        CHECK(s["steady_state"].value_or(true) == false);
        CHECK_FALSE(s["settled"]["gap"].value_or(true));
        const std::string why = s["steady_state_failed"].value_or(std::string());
        CAPTURE(why);
        CHECK(why.find("walls") != std::string::npos);
        CHECK(why.find("apart against the geometry's 2 Delta + 2 (H_b + H_m) = 16 d") != std::string::npos);
        // the 60 t0 run of the same cell settles its walls and its pressure
        REQUIRE(test::runText("settled-cell", test::profiles::smallShearCell, {"measure.set_point_tolerance=1.0"}) == 0);
        const toml::table settled = test::readSummary("settled-cell");
        CHECK(settled["settled"]["gap"].value_or(false));
        CHECK(settled["settled"]["wall_pressure"].value_or(false));
        CHECK(settled["settled"]["yield_bulk"].value_or(false));
    }
}

TEST_SUITE("unit") {
    TEST_CASE("band body forces equal a plain count-then-share over the free grains of each band") {
        // Independent of the branch-free loops: each band counts its free grains in [zLow, zHigh) and
        // adds total / count to each of them, skipping the others; bands overlap and a wall grain
        // sits inside one. Exact (==): the loops add 0 where the plain loop skips, which changes at
        // most the sign of a zero.
        ParticleStore s;
        for (int k = 0; k < 37; ++k) {
            GrainState g;
            g.z = -9.0 + 0.5 * k;  // 0.5 apart: band edges fall on grains (zLow in, zHigh out)
            g.x = 0.1 * k;
            g.radius = 0.5;
            g.kind = k == 20 ? GrainKind::Wall : GrainKind::Free;
            s.add(g);
            s.fx.back() = 0.01 * k;
            s.fz.back() = -0.02 * k;
        }
        const std::vector<ForceBand> bands = {{-9.0, 0.0, 0.3, 0.0}, {-1.0, 2.5, -1.1, 0.25}, {1.0, 9.5, 0.7, -0.4}};
        std::vector<double> fx(s.fx.begin(), s.fx.begin() + 37), fz(s.fz.begin(), s.fz.begin() + 37);
        std::vector<std::size_t> expectedCounts;
        for (const ForceBand& b : bands) {
            std::vector<std::size_t> members;
            for (std::size_t k = 0; k < s.size(); ++k)
                if (s.kind[k] == GrainKind::Free && s.z[k] >= b.zLow && s.z[k] < b.zHigh) members.push_back(k);
            for (const std::size_t k : members) {
                fx[k] += b.totalFx / static_cast<double>(members.size());
                fz[k] += b.totalFz / static_cast<double>(members.size());
            }
            expectedCounts.push_back(members.size());
        }
        std::vector<std::size_t> counts(bands.size());
        applyBandForces(s, bands, counts);
        CHECK(counts == expectedCounts);
        CHECK(expectedCounts == std::vector<std::size_t>{18, 6, 16});  // by hand: k = 0-17, 16-22 and 20-36, less the wall grain 20
        for (std::size_t k = 0; k < s.size(); ++k) {
            CHECK(s.fx[k] == fx[k]);
            CHECK(s.fz[k] == fz[k]);
        }
    }
}
