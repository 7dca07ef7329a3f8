// The rheology analysis library: fits recover known parameters within their reported errors
// over many seeds, the linear model's limits, the non-local solver against the linear analytic
// solution and a manufactured nonlinear one (with its convergence order), and bad inputs.
#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/model_estimators.hpp"
#include "analysis/nonlocal_linear.hpp"
#include "analysis/nonlocal_solver.hpp"
#include "analysis/profile_fits.hpp"
#include "analysis/profile_table.hpp"
#include "analysis/rheology_fits.hpp"
#include "core/random.hpp"

using namespace dem2d;

namespace {

double gaussian(Random& r) {  // Box-Muller
    const double u = 1 - r.uniform(), v = r.uniform();
    return std::sqrt(-2 * std::log(u)) * std::cos(2 * std::numbers::pi * v);
}

// Pulls (fit - truth) / reported error over many synthetic data sets. If the reported
// errors are right, the pulls are standard normal: |mean| small, spread ~ 1, ~68 % within 1.
// With 200 seeds the sampling errors are 0.07 (mean), 0.05 (spread), 0.033 (fraction):
// the bounds below are about 3-4 of those, wide enough not to flicker, narrow enough to
// catch errors off by 30 % or a bias of a third of an error bar.
struct Pulls {
    std::vector<double> values;
    void add(double fit, double truth, double error) { values.push_back((fit - truth) / error); }
    void check(const char* what) const {
        const double n = static_cast<double>(values.size());
        const double mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
        double var = 0, inside = 0;
        for (double p : values) var += (p - mean) * (p - mean), inside += std::abs(p) < 1;
        const double spread = std::sqrt(var / (n - 1));
        CAPTURE(what);
        CAPTURE(mean);
        CAPTURE(spread);
        CAPTURE(inside / n);
        MESSAGE(std::string(what) << ": pull mean " << mean << ", spread " << spread << ", within 1 error " << inside / n);
        CHECK(std::abs(mean) < 0.3);
        CHECK(spread > 0.8);
        CHECK(spread < 1.25);
        CHECK(inside / n > 0.56);
        CHECK(inside / n < 0.80);
    }
};

constexpr int c_seeds = 200;

MuOfIFit paperLikeMu() {
    MuOfIFit mu;
    mu.muC = 0.27, mu.mu2 = 0.65, mu.i0 = 0.3;
    return mu;
}

}  // namespace

TEST_SUITE("analysis") {
    TEST_CASE("mu(I) fit recovers mu_c mu_2 and I_0 within its errors over 200 seeds") {
        const MuOfIFit truth = paperLikeMu();
        Pulls muC, mu2, i0;
        for (int seed = 0; seed < c_seeds; ++seed) {
            Random r(static_cast<std::uint64_t>(1000 + seed));
            std::vector<double> x, y, e;
            for (int k = 0; k < 12; ++k) {
                const double inertial = 1e-3 * std::pow(1000.0, k / 11.0);  // 1e-3 .. 1
                x.push_back(inertial);
                e.push_back(0.004);
                y.push_back(truth(inertial) + 0.004 * gaussian(r));
            }
            const MuOfIFit fit = fitMuOfI({x, y, e});
            muC.add(fit.muC, truth.muC, fit.muCError);
            mu2.add(fit.mu2, truth.mu2, fit.mu2Error);
            i0.add(fit.i0, truth.i0, fit.i0Error);
        }
        muC.check("mu_c");
        mu2.check("mu_2");
        i0.check("I_0");
    }

    TEST_CASE("phi(I) fit recovers phi_c and its slope within its errors over 200 seeds") {
        Pulls phiC, slope;
        for (int seed = 0; seed < c_seeds; ++seed) {
            Random r(static_cast<std::uint64_t>(2000 + seed));
            std::vector<double> x, y, e;
            for (int k = 0; k < 10; ++k) {
                const double inertial = 0.005 + 0.03 * k;
                x.push_back(inertial);
                e.push_back(5e-4);
                y.push_back(0.81 - 0.25 * inertial + 5e-4 * gaussian(r));
            }
            const PhiOfIFit fit = fitPhiOfI({x, y, e});
            phiC.add(fit.phiC, 0.81, fit.phiCError);
            slope.add(fit.slope, 0.25, fit.slopeError);
        }
        phiC.check("phi_c");
        slope.check("a");
    }

    TEST_CASE("sinh bulk-profile fit recovers ell within its error over 200 seeds") {
        Pulls ell;
        for (int seed = 0; seed < c_seeds; ++seed) {
            Random r(static_cast<std::uint64_t>(3000 + seed));
            std::vector<double> z, u, e;
            for (int k = 0; k <= 40; ++k) {
                z.push_back(-20 + k);
                e.push_back(2e-3);
                u.push_back(0.05 * std::sinh(z.back() / 8.0) + 2e-3 * gaussian(r));
            }
            const SinhProfileFit fit = fitSinhProfile(z, u, e, -20, 20);
            REQUIRE(fit.converged);
            ell.add(fit.ell, 8.0, fit.ellError);
        }
        ell.check("ell");
    }

    TEST_CASE("nu from chi(kappa) recovers nu within its error over 200 seeds") {
        Pulls nu;
        const double trueNu = 8;
        for (int seed = 0; seed < c_seeds; ++seed) {
            Random r(static_cast<std::uint64_t>(4000 + seed));
            std::vector<ChiPoint> points;
            for (double y : {0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95}) {
                const double ell = std::sqrt(trueNu / (1 - y));
                const double ellError = 0.05 * ell, yError = 0.003;
                points.push_back(
                    chiPointFromEll(ell + ellError * gaussian(r), ellError, y + yError * gaussian(r), yError));
            }
            const NuFit fit = fitNuFromChi(points, 1.0);
            nu.add(fit.nu, trueNu, fit.nuError);
        }
        nu.check("nu");
    }

    TEST_CASE("near-yield law recovers the exponent 1/2 and sqrt(nu) within its errors over 200 seeds") {
        Pulls amplitude, exponent;
        for (int seed = 0; seed < c_seeds; ++seed) {
            Random r(static_cast<std::uint64_t>(5000 + seed));
            std::vector<double> x, y, e;
            for (double yb : {0.5, 0.6, 0.7, 0.8, 0.85, 0.9, 0.95, 0.97}) {
                const double ell = std::sqrt(8.0) / std::sqrt(1 - yb);
                x.push_back(yb);
                e.push_back(0.04 * ell);
                y.push_back(ell + 0.04 * ell * gaussian(r));
            }
            const NearYieldFit fit = fitNearYieldLaw({x, y, e});
            amplitude.add(fit.amplitude, std::sqrt(8.0), fit.amplitudeError);
            exponent.add(fit.exponent, 0.5, fit.exponentError);
        }
        amplitude.check("A");
        exponent.check("n");
    }

    TEST_CASE("fits refuse bad inputs with clear errors") {
        const std::vector<double> two{0.01, 0.1}, twoY{0.3, 0.35};
        CHECK_THROWS_WITH_AS(fitMuOfI({two, twoY, {}}), doctest::Contains("2 points for 3 parameters"),
                             std::invalid_argument);
        const std::vector<double> x{0.01, 0.02, 0.05, 0.1}, yNaN{0.3, NAN, 0.33, 0.35};
        CHECK_THROWS_WITH_AS(fitMuOfI({x, yNaN, {}}), doctest::Contains("point 1 is not finite"), std::invalid_argument);
        const std::vector<double> xNeg{-0.01, 0.02, 0.05, 0.1}, y{0.3, 0.31, 0.33, 0.35};
        CHECK_THROWS_WITH_AS(fitMuOfI({xNeg, y, {}}), doctest::Contains("I must be positive"), std::invalid_argument);
        const std::vector<double> badSigma{0.01, 0.0, 0.01, 0.01};
        CHECK_THROWS_WITH_AS(fitPhiOfI({x, y, badSigma}), doctest::Contains("non-positive"), std::invalid_argument);
        const std::vector<double> yAbove{0.5, 0.8, 1.2};
        const std::vector<double> ells{3, 5, 9};
        CHECK_THROWS_WITH_AS(fitNearYieldLaw({yAbove, ells, {}}), doctest::Contains("|Y| must be below 1"),
                             std::invalid_argument);
        CHECK_THROWS_AS(chiPointFromEll(5, 0.1, 1.0, 0.01), std::invalid_argument);
        const std::vector<ChiPoint> one{chiPointFromEll(5, 0.1, 0.7, 0.01)};
        CHECK_THROWS_WITH_AS(fitNuFromChi(one, 1.0), doctest::Contains("need at least 2"), std::invalid_argument);
    }

    TEST_CASE("Eq. 5 and the exact finite-H_b ratio agree as H_b/ell grows and differ as predicted at H_b ~ ell") {
        MicroRheometerGeometry g;
        g.hM = 2.5, g.ellBand = 3.0, g.ellBulk = 8.0, g.yieldBand = 0.6, g.yieldBulk = 0.9;
        const double c = std::cosh(g.hM / g.ellBand), s = g.ellBulk / g.ellBand * std::sinh(g.hM / g.ellBand);
        double previous = INFINITY;
        for (double ratio : {0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 12.0}) {
            g.hB = ratio * g.ellBulk;
            const double eq5 = shearRateRatioEq5(g), exact = shearRateRatioExact(g);
            // exact - Eq.5 = 1/2 exp(-H_b/ell) (cosh - (ell/ell_m) sinh), written out independently
            const double expected = 0.5 * std::exp(-ratio) * (c - s);
            CHECK(exact - eq5 == doctest::Approx(expected).epsilon(1e-9).scale(eq5));
            const double gap = std::abs(exact / eq5 - 1);
            CHECK(gap < previous);  // monotone approach
            previous = gap;
        }
        CHECK(previous < 1e-10);  // H_b = 12 ell: e^-24 relative
        // H_b = ell, no band: exact cosh(1) against Eq. 5's e/2, 13.5 % apart
        g.hM = 0, g.hB = g.ellBulk;
        CHECK(shearRateRatioExact(g) / shearRateRatioEq5(g) == doctest::Approx(std::cosh(1.0) / (std::exp(1.0) / 2)));
        CHECK(shearRateRatioExact(g) / shearRateRatioEq5(g) > 1.13);
    }

    TEST_CASE("linear profiles join I and dI/dz (gradient expansion) or the fluidity (Kamrin-Koval) at the band edge") {
        MicroRheometerGeometry g;
        g.hM = 2.5, g.hB = 7, g.ellBand = 4.0, g.ellBulk = 8.9, g.yieldBand = -0.5, g.yieldBulk = 0.9;
        const double eps = 1e-7;
        for (JoinCondition join : {JoinCondition::GradientExpansion, JoinCondition::Fluidity}) {
            CAPTURE(joinConditionName(join));
            const double inner = linearShearRate(g, join, 1.0, g.hM - eps), outer = linearShearRate(g, join, 1.0, g.hM + eps);
            CHECK(inner < 0);  // Y_m < 0: the band is sheared against the bulk
            CHECK(outer > 0);
            CHECK(std::abs(outer) / std::abs(inner) == doctest::Approx(discontinuityRatio(g, join)).epsilon(1e-6));
            // the joined quantity's slope is continuous: d|gammadot|/dz jumps by the same ratio
            const double slopeIn = linearShearRateSlope(g, join, 1.0, g.hM - eps);
            const double slopeOut = linearShearRateSlope(g, join, 1.0, g.hM + eps);
            CHECK(slopeOut / slopeIn == doctest::Approx(discontinuityRatio(g, join)).epsilon(1e-5));
            // each zone solves I'' = I / ell^2 (central differences, h = 1e-3: error ~1e-7)
            for (double z : {1.0, 6.0, 9.0}) {
                const double h = 1e-3, ell = z < g.hM ? g.ellBand : g.ellBulk;
                const double f0 = std::abs(linearShearRate(g, join, 1.0, z));
                const double f2 = (std::abs(linearShearRate(g, join, 1.0, z + h)) - 2 * f0 +
                                   std::abs(linearShearRate(g, join, 1.0, z - h))) / (h * h);
                CHECK(f2 == doctest::Approx(f0 / (ell * ell)).epsilon(1e-5));
            }
            CHECK(std::abs(linearShearRate(g, join, 1.0, g.hM + g.hB)) ==
                  doctest::Approx(shearRateRatioExact(g, join)).epsilon(1e-12));
        }
        CHECK(discontinuityRatio(g, JoinCondition::GradientExpansion) == 1.0);
        CHECK(discontinuityRatio(g, JoinCondition::Fluidity) == doctest::Approx(0.9 / 0.5));
        CHECK_THROWS_AS(linearShearRate(g, JoinCondition::GradientExpansion, 1.0, 20.0), std::invalid_argument);
    }

    TEST_CASE("non-local solver matches the linear cosh solution in the creeping regime") {
        NonlocalProblem p;
        p.zBottom = 0, p.zTop = 40;
        p.yieldAt = [](double) { return 0.9; };
        p.pressureAt = [](double) { return 1.0; };
        p.mu = paperLikeMu();
        p.nu = 8;
        p.density = 4 / std::numbers::pi;
        const double edge = 1e-7;
        p.bottom = {true, edge};
        p.top = {true, edge};
        NonlocalSolverOptions o;
        o.points = 801;
        const NonlocalSolution sol = solveNonlocal(p, o);
        REQUIRE(sol.converged);
        const double ell = std::sqrt(8 / 0.1);
        double worst = 0;
        for (std::size_t k = 0; k < sol.z.size(); ++k) {
            const double exact = edge * std::cosh((sol.z[k] - 20) / ell) / std::cosh(20 / ell);
            worst = std::max(worst, std::abs(sol.inertialNumber[k] / exact - 1));
        }
        // discretisation (h/ell)^2 L^2/(8 ell^2) ~ 2e-5, nonlinearity b I ~ 5e-7: bound 1e-4
        CHECK(worst < 1e-4);
        MESSAGE("linear regime: worst relative error " << worst);
    }

    TEST_CASE("non-local solver reproduces the exact linear micro-rheometer ratio with a negative Y_m") {
        MicroRheometerGeometry g;
        g.hM = 2.5, g.hB = 7, g.yieldBand = -0.5, g.yieldBulk = 0.9;
        g.ellBand = std::sqrt(8 / 0.5), g.ellBulk = std::sqrt(8 / 0.1);
        NonlocalProblem p;
        p.zBottom = -(g.hM + g.hB), p.zTop = g.hM + g.hB;
        p.yieldAt = [&](double z) { return std::abs(z) < g.hM ? g.yieldBand : g.yieldBulk; };
        p.pressureAt = [](double) { return 1.0; };
        p.mu = paperLikeMu();
        p.nu = 8;
        p.density = 1;
        p.bottom = {true, 1e-8};
        p.top = {true, 1e-8};
        double previousError = INFINITY;
        for (std::size_t points : {381, 761, 1521}) {
            NonlocalSolverOptions o;
            o.points = points;
            const NonlocalSolution sol = solveNonlocal(p, o);
            REQUIRE(sol.converged);
            const std::size_t middle = points / 2;
            CHECK(sol.shearRate[middle] < 0);  // sheared against the bulk
            const double ratio = sol.inertialNumber.back() / sol.inertialNumber[middle];
            const double error = std::abs(ratio / shearRateRatioExact(g) - 1);
            MESSAGE(points << " points: gammadot_b/|gammadot_m| = " << ratio << ", exact " << shearRateRatioExact(g)
                           << ", relative error " << error);
            CHECK(error < previousError);  // converges to the analytic value
            previousError = error;
        }
        CHECK(previousError < 2e-3);  // the step in Y sits between grid points: first order at the jump
    }

    TEST_CASE("the nonlinear model's linear limit reproduces the exact finite-H_b ratio to 1e-6 -- in I and in the fluidity") {
        // issue 40 (PROTOCOL-2 B): at vanishing rates (I <= 1e-12: mu(I) - mu_c ~ 1e-12) the nonlinear
        // equation is the linear one. Y jumps at |z| = H_m, which lies on a grid node carrying the mean of
        // the two sides' |Y| (the scheme is then second order across the jump); two grids extrapolated
        // (Richardson, order 2) must match the exact ratio (nonlocal_linear.hpp) to 1e-6, for both joins.
        for (const double ym : {-0.5, 0.5}) {
            MicroRheometerGeometry g;
            g.hM = 2.5, g.hB = 8, g.yieldBand = ym, g.yieldBulk = 0.9;
            g.ellBand = std::sqrt(4.8 / (1 - std::abs(ym))), g.ellBulk = std::sqrt(4.8 / 0.1);
            for (const NonlocalVariable variable : {NonlocalVariable::InertialNumber, NonlocalVariable::Fluidity}) {
                CAPTURE(ym);
                CAPTURE(static_cast<int>(variable));
                NonlocalProblem p;
                p.zBottom = -(g.hM + g.hB), p.zTop = g.hM + g.hB;
                p.yieldAt = [&](double z) {
                    const double a = std::abs(z);
                    if (std::abs(a - g.hM) < 1e-12) return std::copysign(0.5 * (std::abs(g.yieldBand) + g.yieldBulk), g.yieldBulk);
                    return a < g.hM ? g.yieldBand : g.yieldBulk;
                };
                p.pressureAt = [](double) { return 1.0; };
                p.mu = paperLikeMu();
                p.nu = 4.8;
                p.density = 1;
                p.bottom = {true, 1e-12};
                p.top = {true, 1e-12};
                p.variable = variable;
                const JoinCondition join =
                    variable == NonlocalVariable::Fluidity ? JoinCondition::Fluidity : JoinCondition::GradientExpansion;
                const double exact = shearRateRatioExact(g, join);
                std::vector<double> ratios;
                for (std::size_t intervals : {2100, 4200}) {  // H_m and H_b on grid nodes
                    NonlocalSolverOptions o;
                    o.points = intervals + 1;
                    const NonlocalSolution sol = solveNonlocal(p, o);
                    CAPTURE(sol.message);
                    REQUIRE(sol.converged);
                    ratios.push_back(sol.inertialNumber.back() / sol.inertialNumber[intervals / 2]);
                }
                const double extrapolated = (4 * ratios[1] - ratios[0]) / 3;
                const std::string name = variable == NonlocalVariable::Fluidity ? "fluidity" : "I";
                MESSAGE("Y_m = " << ym << ", in " << name << ": r = "
                                 << ratios[0] << ", " << ratios[1] << ", extrapolated " << extrapolated << ", exact " << exact);
                CHECK(std::abs(ratios[1] / exact - 1) < 1e-6);       // 4.6e-7 on the finer grid alone
                CHECK(std::abs(extrapolated / exact - 1) < 1e-6);  // 2e-10
            }
        }
    }

    TEST_CASE("the band's window estimators on a known profile give the analytic window slopes") {
        // u = A sinh(z / ell) sampled at slab centres: the window slope is the least-squares slope over the
        // window's points, computed here from its definition in long double (one line through a window
        // that straddles 0; beside the band an intercept per side and a common slope)
        std::vector<double> z, u;
        for (int k = -40; k < 40; ++k) z.push_back(0.25 + 0.5 * k), u.push_back(0.3 * std::sinh(z.back() / 3.7));
        auto slope = [&](double lo, double hi) {
            long double num = 0, den = 0;
            for (const int side : {1, -1}) {
                long double n = 0, sz = 0, su = 0;
                for (std::size_t k = 0; k < z.size(); ++k)
                    if (std::abs(z[k]) >= lo && std::abs(z[k]) < hi && (lo <= 0 || (side > 0) == (z[k] > 0))) n += 1, sz += z[k], su += u[k];
                if (lo <= 0 && side < 0) break;
                for (std::size_t k = 0; k < z.size(); ++k)
                    if (std::abs(z[k]) >= lo && std::abs(z[k]) < hi && (lo <= 0 || (side > 0) == (z[k] > 0)))
                        num += (z[k] - sz / n) * (u[k] - su / n), den += (z[k] - sz / n) * (z[k] - sz / n);
            }
            return static_cast<double>(num / den);
        };
        const BandWindows w = bandWindows(2.5, 1.0);
        CHECK(w.core == 2.0);
        CHECK(w.besideLow == 3.0);
        CHECK(w.besideHigh == 5.0);
        const BandEstimates e = bandEstimates(z, u, w);
        CHECK(e.gammadotM == doctest::Approx(slope(0, 2)).epsilon(1e-12));
        CHECK(e.gammadotBeside == doctest::Approx(slope(3, 5)).epsilon(1e-12));
        CHECK(e.rEdge == doctest::Approx(slope(3, 5) / slope(0, 2)).epsilon(1e-12));
        // the slab means of a profile: exact for a piecewise-linear one, second order for a smooth one
        std::vector<double> zf, lin, sh;
        for (int k = 0; k <= 4000; ++k) zf.push_back(-20 + 0.01 * k), lin.push_back(2 * zf.back() + 1), sh.push_back(std::sinh(zf.back() / 3.7));
        const std::vector<double> centres{-3.25, 0.25, 7.75};
        const std::vector<double> linMeans = slabMeans(zf, lin, centres, 0.5), shMeans = slabMeans(zf, sh, centres, 0.5);
        for (std::size_t k = 0; k < centres.size(); ++k) {
            CHECK(linMeans[k] == doctest::Approx(2 * centres[k] + 1).epsilon(1e-12));
            const double a = centres[k] - 0.25, b = centres[k] + 0.25;
            const double exact = 3.7 * (std::cosh(b / 3.7) - std::cosh(a / 3.7)) / 0.5;  // the slab's mean of sinh
            CHECK(std::abs(shMeans[k] - exact) < 1e-6 * std::max(1.0, std::abs(exact)));  // h^2 / 12 |u''| ~ 1e-6
        }
        CHECK(std::isnan(slabMeans(zf, lin, std::vector<double>{19.9}, 0.5)[0]));  // beyond the grid
    }

    TEST_CASE("the linear nulls through the windows equal the closed-form profile's window slopes -- for both joins") {
        // the linear profile integrated numerically (linearVelocityProfile) against its antiderivative in closed
        // form: band u = G ell_m sinh(z / ell_m); bulk u(H_m) + the integral of a e^s + b e^-s (joined values)
        MicroRheometerGeometry g;
        g.hM = 2.5, g.hB = 19, g.yieldBand = -0.5, g.yieldBulk = 0.9;
        g.ellBand = std::sqrt(4.83 / 0.5), g.ellBulk = std::sqrt(4.83 / 0.1);
        for (const JoinCondition join : {JoinCondition::GradientExpansion, JoinCondition::Fluidity}) {
            const LinearProfile lin = linearVelocityProfile(g, join);
            std::vector<double> centres;
            for (int k = -40; k < 40; ++k) centres.push_back(0.25 + 0.5 * k);
            const BandEstimates numeric = bandEstimates(centres, slabMeans(lin.z, lin.ux, centres, 0.5), bandWindows(g.hM, 1.0));
            // closed form: u(z) from the rate's antiderivative, slab means from u's antiderivative by Simpson on
            // 200 points per slab (a smooth function: exact to 1e-12)
            auto rate = [&](double z) { return linearShearRate(g, join, 1.0, z); };
            auto simpson = [&](double a, double b) {  // the rate's integral over a smooth piece [a, b]
                const int n = 2000;
                const double in = 1e-12 * (b > a ? 1 : -1);  // the piece's own side of the edge
                double sum = rate(a + in) + rate(b - in);
                for (int k = 1; k < n; ++k) sum += (k % 2 ? 4 : 2) * rate(a + (b - a) * k / n);
                return sum * (b - a) / (3 * n);
            };
            auto u = [&](double z) {  // from 0 to z, split at the band's edge where the fluidity's rate jumps
                const double edge = std::copysign(g.hM, z);
                return std::abs(z) <= g.hM ? simpson(0, z) : simpson(0, edge) + simpson(edge, z);
            };
            std::vector<double> exactMeans;
            for (const double c : centres) {
                const int n = 20;
                double sum = u(c - 0.25) + u(c + 0.25);
                for (int k = 1; k < n; ++k) sum += (k % 2 ? 4 : 2) * u(c - 0.25 + 0.5 * k / n);
                exactMeans.push_back(sum * 0.5 / (3 * n) / 0.5);
            }
            const BandEstimates exact = bandEstimates(centres, exactMeans, bandWindows(g.hM, 1.0));
            CHECK(numeric.rEdge == doctest::Approx(exact.rEdge).epsilon(1e-6));  // the trapezoid at 200 points per d
            CHECK(numeric.gammadotM == doctest::Approx(exact.gammadotM).epsilon(1e-6));
            const std::string name = join == JoinCondition::Fluidity ? "fluidity" : "gradient expansion";
            MESSAGE("R_edge through the windows, " << name << ": " << numeric.rEdge << " (the interface's R: "
                                                   << discontinuityRatio(g, join) << ")");
        }
    }

    TEST_CASE("non-local solver converges at second order to a manufactured nonlinear solution") {
        // I*(z) = 0.05 exp(-1.5 (1 - cos(pi z / L))): dI/dz = 0 at both ends, I from 0.05 to 0.0025
        // (mu(I) clearly nonlinear), and |Y*| = mu(I*)/mu_c (1 - nu kappa*) crosses 1.
        const double L = 20, nu = 8;
        const MuOfIFit mu = paperLikeMu();
        auto sStar = [&](double z) { return std::log(0.05) - 1.5 * (1 - std::cos(std::numbers::pi * z / L)); };
        auto kappaStar = [&](double z) {
            const double k = std::numbers::pi / L;
            const double s1 = -1.5 * k * std::sin(k * z), s2 = -1.5 * k * k * std::cos(k * z);
            return s2 + s1 * s1;
        };
        NonlocalProblem p;
        p.zBottom = 0, p.zTop = L;
        p.yieldAt = [&](double z) { return mu(std::exp(sStar(z))) / mu.muC * (1 - nu * kappaStar(z)); };
        p.pressureAt = [](double) { return 1.0; };
        p.mu = mu;
        p.nu = nu;
        p.density = 1;
        double yMin = INFINITY, yMax = 0;
        for (double z = 0; z <= L; z += 0.1) yMin = std::min(yMin, p.yieldAt(z)), yMax = std::max(yMax, p.yieldAt(z));
        REQUIRE(yMin < 1);
        REQUIRE(yMax > 1);
        std::vector<double> errors;
        for (std::size_t points : {41, 81, 161, 321}) {
            NonlocalSolverOptions o;
            o.points = points;
            const NonlocalSolution sol = solveNonlocal(p, o);
            REQUIRE(sol.converged);
            double worst = 0;
            for (std::size_t k = 0; k < points; ++k)
                worst = std::max(worst, std::abs(std::log(sol.inertialNumber[k]) - sStar(sol.z[k])));
            errors.push_back(worst);
        }
        for (std::size_t k = 1; k < errors.size(); ++k) {
            const double order = std::log2(errors[k - 1] / errors[k]);
            MESSAGE("max |ln I - ln I*| " << errors[k] << ", observed order " << order);
            CHECK(order > 1.8);  // central differences: 2
            CHECK(order < 2.2);
        }
    }

    TEST_CASE("non-local solver handles a whole cell with Y crossing 1 and reports failure honestly") {
        // the paper's shape: flowing boundary layers (Y up to 1.6), a creeping bulk at 0.9 and a
        // band at Y_m = -0.5
        NonlocalProblem p;
        p.zBottom = -27.5, p.zTop = 27.5;
        p.yieldAt = [](double z) {
            const double a = std::abs(z);
            if (a > 22.5) return 0.9 + 0.7 * (a - 22.5) / 5;
            return a < 2.5 ? -0.5 : 0.9;
        };
        p.pressureAt = [](double z) { return 1.0 + 0.37 * std::min(1.0, (27.5 - std::abs(z)) / 5); };
        p.mu = paperLikeMu();
        p.nu = 8;
        p.density = 4 / std::numbers::pi;
        const NonlocalSolution sol = solveNonlocal(p);
        REQUIRE(sol.converged);
        CHECK(sol.residual < 1e-10);
        CHECK(sol.shearRate[sol.z.size() / 2] < 0);
        CHECK(sol.shearRate.back() > 0);
        // the layers are only ~ ell thick, so non-local smoothing keeps I below the local value of
        // the largest Y (a maximum principle) but above zero; and the wall value is grid-converged
        const double iLocal = localInertialNumber(p.mu, 1.6);
        CHECK(sol.inertialNumber.back() < iLocal);
        CHECK(sol.inertialNumber.back() > 1e-3 * iLocal);
        NonlocalSolverOptions fine;
        fine.points = 2 * (sol.z.size() - 1) + 1;
        const NonlocalSolution refined = solveNonlocal(p, fine);
        REQUIRE(refined.converged);
        // the kinks of Y at |z| = 22.5 and its steps at 2.5 make the scheme first order there
        CHECK(refined.inertialNumber.back() == doctest::Approx(sol.inertialNumber.back()).epsilon(1e-2));
        CHECK(refined.inertialNumber[fine.points / 2] == doctest::Approx(sol.inertialNumber[sol.z.size() / 2]).epsilon(2e-2));
        // u_x(0) = 0 by the default reference and antisymmetric profiles
        CHECK(std::abs(sol.velocity.front() + sol.velocity.back()) < 1e-9 * std::abs(sol.velocity.back()));

        // beyond the local law's reach: no solution, and it says so
        NonlocalProblem tooMuch = p;
        tooMuch.yieldAt = [](double) { return 3.0; };  // 3 mu_c = 0.81 > mu_2 = 0.65
        const NonlocalSolution none = solveNonlocal(tooMuch);
        CHECK_FALSE(none.converged);
        CHECK(none.message.find("has no solution") != std::string::npos);
        CHECK(none.inertialNumber.empty());
        // too few iterations: not converged, not a profile
        NonlocalSolverOptions one;
        one.maxIterations = 1;
        const NonlocalSolution stopped = solveNonlocal(p, one);
        CHECK_FALSE(stopped.converged);
        CHECK(stopped.message.find("no convergence") != std::string::npos);
        CHECK(stopped.inertialNumber.empty());
        // nothing flows and nothing drives: I = 0, said in the message
        NonlocalProblem still = p;
        still.yieldAt = [](double) { return 0.5; };
        const NonlocalSolution zero = solveNonlocal(still);
        CHECK(zero.converged);
        CHECK(zero.inertialNumber[10] == 0.0);
        CHECK(zero.message.find("I = 0") != std::string::npos);
    }

    TEST_CASE("measured profiles and tables refuse bad inputs with clear errors") {
        CHECK_THROWS_WITH_AS(interpolatedProfile({}, {}, "Y(z)"), doctest::Contains("fewer than 2 points"),
                             std::invalid_argument);
        CHECK_THROWS_WITH_AS(interpolatedProfile({0, 2, 1}, {1, 1, 1}, "Y(z)"), doctest::Contains("not strictly increasing"),
                             std::invalid_argument);
        CHECK_THROWS_WITH_AS(interpolatedProfile({0, 1, 2}, {1, NAN, 1}, "P(z)"), doctest::Contains("NaN"),
                             std::invalid_argument);
        const auto y = interpolatedProfile({0, 1, 2}, {0, 10, 20}, "Y(z)");
        CHECK(y(0.25) == doctest::Approx(2.5));
        CHECK(y(-1) == 0.0);  // clamped

        NonlocalProblem p;
        p.zBottom = 0, p.zTop = 1;
        p.yieldAt = y;
        p.pressureAt = y;
        p.mu = paperLikeMu();
        p.nu = 0;
        p.density = 1;
        CHECK_THROWS_WITH_AS(solveNonlocal(p), doctest::Contains("nu must be positive"), std::invalid_argument);

        CHECK_THROWS_WITH_AS(ProfileTable::parse("", "empty.csv"), doctest::Contains("empty table"), std::runtime_error);
        CHECK_THROWS_WITH_AS(ProfileTable::parse("a,b\n1,2\n3\n", "t.csv"), doctest::Contains("t.csv:3: 1 cells"),
                             std::runtime_error);
        CHECK_THROWS_WITH_AS(ProfileTable::parse("a,b\n1,x\n", "t.csv"), doctest::Contains("'x' is not a number"),
                             std::runtime_error);
        const ProfileTable t = ProfileTable::parse("# comment\nz_d,u\n0,nan\n1,2.5\n", "t.csv");
        CHECK(t.rows() == 2);
        CHECK(std::isnan(t.column("u")[0]));
        CHECK(t.column("u")[1] == 2.5);
        CHECK_THROWS_WITH_AS(t.column("v"), doctest::Contains("columns: z_d, u"), std::invalid_argument);
    }
}
