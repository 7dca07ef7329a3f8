// One cell against the models.
#include "shear_cell_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <span>
#include <stdexcept>
#include <tuple>

#include "fit_windows.hpp"
#include "model_estimators.hpp"
#include "nonlocal_solver.hpp"
#include "profile_fits.hpp"

namespace dem2d {

namespace {

constexpr double c_nan = std::numeric_limits<double>::quiet_NaN();

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", v);
    return text;
}

// Y(z) = (tau / P)(z) / mu_c (NaN where P <= 0).
std::vector<double> yieldProfile(const CellProfiles& p, double muC) {
    std::vector<double> y(p.tau.size());
    for (std::size_t k = 0; k < y.size(); ++k) y[k] = p.pressure[k] > 0 ? p.tau[k] / p.pressure[k] / muC : c_nan;
    return y;
}

// The sinh fit of a uniform bulk over |z| <= H_b + H_m - 1 (the run's own summary's window).
void fitBulkEll(const CellProfiles& p, const CellSetup& s, CellAnalysis& a) {
    a.ellFitWindow = bulkFitHalfWidth(s.hB, s.hM);
    const SinhProfileFit fit = fitSinhProfile(p.z, p.ux, p.uxError, -a.ellFitWindow, a.ellFitWindow);
    if (!fit.converged) return;
    a.ell = MeasuredValue{fit.ell, fit.ellError};
    a.ellFitChi2PerDof = fit.chi2PerDof;
}

// Each side's model fit of the measured shear rate (block errors of gammadot itself, which a common
// drift of u_x does not inflate): in the band gammadot = c cosh(z/ell_m); in the bulk
// gammadot = a e^{s} + b e^{-s}, s = (|z| - H_m)/ell, with the calibrated ell(Y) (linear least
// squares); without nu, constants (ell -> infinity).
void analyseBand(const CellProfiles& p, const CellSetup& s, const Calibration& cal, CellAnalysis& a) {
    using Basis = std::function<double(double)>;
    const double edge = 0.5 * s.lineWidth;
    const double ellM = cal.nu ? ellOfYield(*cal.nu, a.yieldBand) : INFINITY;
    const double ellB = cal.nu ? ellOfYield(*cal.nu, a.yieldBulk) : INFINITY;
    auto bandShape = [ellM](double x) { return std::isfinite(ellM) ? std::cosh(x / ellM) : 1.0; };
    const std::vector<Basis> bandBasis{bandShape};
    const LinearCombinationFit band = fitLinearCombination(bandBasis, p.z, p.gammadot, p.gammadotError, -s.hM + edge, s.hM - edge);
    auto bandRate = [&](double x) {
        return MeasuredValue{band.coefficients[0] * bandShape(x), std::sqrt(band.covariance(0, 0)) * bandShape(x)};
    };
    auto bulkRateAtEdge = [&](double sign, double zFar) -> std::optional<MeasuredValue> {
        const std::vector<Basis> basis{
            [&](double x) { return std::isfinite(ellB) ? std::exp((std::abs(x) - s.hM) / ellB) : 1.0; },
            [&](double x) { return std::exp(-(std::abs(x) - s.hM) / ellB); }};
        const std::span<const Basis> used(basis.data(), std::isfinite(ellB) ? 2 : 1);
        const double lo = sign > 0 ? s.hM + edge : zFar, hi = sign > 0 ? zFar : -s.hM - edge;
        const LinearCombinationFit fit = fitLinearCombination(used, p.z, p.gammadot, p.gammadotError, lo, hi);
        if (!fit.converged) return std::nullopt;
        if (!std::isfinite(ellB)) return MeasuredValue{fit.coefficients[0], std::sqrt(fit.covariance(0, 0))};
        // gammadot at |z| = H_m: a + b
        return MeasuredValue{fit.coefficients[0] + fit.coefficients[1],
                             std::sqrt(std::max(0.0, fit.covariance(0, 0) + fit.covariance(1, 1) + 2 * fit.covariance(0, 1)))};
    };
    if (band.converged) a.gammadotM = bandRate(0.0);
    a.gammadotMResolved = a.gammadotM && std::abs(a.gammadotM->value) > 2 * a.gammadotM->error;
    a.gammadotMMethod = "band fit of gammadot at z = 0 (" +
                        (std::isfinite(ellM) ? "cosh with ell_m = " + number(ellM) + " d" : std::string("straight line, no nu")) +
                        ")";
    const auto outerTop = bulkRateAtEdge(+1, a.bulkBoundaryTop), outerBottom = bulkRateAtEdge(-1, a.bulkBoundaryBottom);
    if (!band.converged || !outerTop || !outerBottom || !std::isfinite(outerTop->value) || !std::isfinite(outerBottom->value)) {
        a.rConvention = "R not measured: a side's model fit failed (too few points in a zone)";
        return;
    }
    const MeasuredValue inner = bandRate(s.hM);
    auto ratio = [&](const MeasuredValue& outer) {
        const double r = std::abs(outer.value / inner.value);
        return MeasuredValue{r, r * std::hypot(outer.error / outer.value, inner.error / inner.value)};
    };
    a.rConvention = "R = |gammadot|(H_m+) / |gammadot|(H_m-): outer (bulk) side over inner (band) side, each from its "
                    "side's fit (the paper quotes the reciprocal)";
    a.rTop = ratio(*outerTop);
    a.rBottom = ratio(*outerBottom);
}

void linearPredictions(const CellSetup& s, const Calibration& cal, CellAnalysis& a) {
    if (!cal.nu) return;
    if (!s.hasBand) {
        if (std::abs(a.yieldBulk) < 1) a.linearEll = ellOfYield(*cal.nu, a.yieldBulk);
        else a.linearNote = "|Y_b| >= 1: the bulk flows (ell diverges at yield)";
        return;
    }
    if (!(std::abs(a.yieldBulk) < 1 && std::abs(a.yieldBand) < 1)) {
        a.linearNote = "|Y_b| or |Y_m| >= 1: outside the creeping regime";
        return;
    }
    a.geometry = MicroRheometerGeometry{s.hM, a.hBMeasured, ellOfYield(*cal.nu, a.yieldBand), ellOfYield(*cal.nu, a.yieldBulk),
                                        a.yieldBand, a.yieldBulk};
}

// R_edge and r of the linear model through the data's slabs and windows (PROTOCOL-2 B.2), at
// ell_m = ell(Y_m) and at the fixed ell_m of c_linearNullEllM, for both joins.
void linearNulls(const CellProfiles& p, const CellSetup& s, CellAnalysis& a) {
    if (!a.geometry) return;
    const double width = p.z.size() > 1 ? p.z[1] - p.z[0] : 0.5;
    const BandWindows windows = bandWindows(s.hM, s.lineWidth);
    auto through = [&](const MicroRheometerGeometry& g, JoinCondition join) {
        const LinearProfile lin = linearVelocityProfile(g, join);
        const BandEstimates e = bandEstimates(p.z, slabMeans(lin.z, lin.ux, p.z, width), windows);
        // gammadot at the bulk boundary over the core's slope: |gammadot(H_m + H_b)| / |slope|
        const double edge = std::abs(linearShearRate(g, join, 1.0, g.hM + g.hB));
        return std::pair{e.rEdge, edge / std::abs(e.gammadotM)};
    };
    CellAnalysis::LinearNulls& n = a.linearNulls;
    std::tie(n.rEdgeGe, n.ratioCoreGe) = through(*a.geometry, JoinCondition::GradientExpansion);
    std::tie(n.rEdgeFluidity, n.ratioCoreFluidity) = through(*a.geometry, JoinCondition::Fluidity);
    for (const double ellM : c_linearNullEllM) {
        MicroRheometerGeometry g = *a.geometry;
        g.ellBand = ellM;
        n.ellM.push_back(ellM);
        n.rEdgeGeAtEllM.push_back(through(g, JoinCondition::GradientExpansion).first);
        n.rEdgeFluidityAtEllM.push_back(through(g, JoinCondition::Fluidity).first);
    }
}

// The contiguous free-grain region around the middle (phi > 0.5, Y and P measured): [lo, hi].
std::pair<std::size_t, std::size_t> freeRegion(const CellProfiles& p, const std::vector<double>& y) {
    std::size_t mid = 0;
    for (std::size_t k = 0; k < p.z.size(); ++k)
        if (std::abs(p.z[k]) < std::abs(p.z[mid])) mid = k;
    auto usable = [&](std::size_t k) { return p.phi[k] > 0.5 && std::isfinite(y[k]) && p.pressure[k] > 0; };
    std::size_t lo = mid, hi = mid;
    while (lo > 0 && usable(lo - 1)) --lo;
    while (hi + 1 < p.z.size() && usable(hi + 1)) ++hi;
    return {lo, hi};
}

NonlocalProblem modelProblem(const CellProfiles& p, const CellSetup& s, const std::vector<double>& y, std::size_t lo,
                             std::size_t hi, const Calibration& cal, WallBoundary wall, std::string& boundaries) {
    auto slice = [&](const std::vector<double>& v) {
        return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(lo), v.begin() + static_cast<std::ptrdiff_t>(hi + 1));
    };
    NonlocalProblem problem;
    const std::vector<double> zs = slice(p.z);
    problem.zBottom = zs.front(), problem.zTop = zs.back();
    problem.yieldAt = interpolatedProfile(zs, slice(y), "Y(z)");
    problem.pressureAt = interpolatedProfile(zs, slice(p.pressure), "P(z)");
    problem.mu = *cal.mu;
    problem.nu = cal.nu->nu;
    for (auto [end, k] : {std::pair{&problem.bottom, lo}, std::pair{&problem.top, hi}}) {
        double fixedI = 0;
        if (wall == WallBoundary::Local) fixedI = localInertialNumber(*cal.mu, y[k]);
        else if (wall == WallBoundary::Measured) fixedI = p.inertialNumber[k];
        if (std::isfinite(fixedI) && fixedI > 0) {
            *end = {true, fixedI};
            boundaries += "I(" + number(p.z[k]) + ") = " + number(fixedI) + "; ";
        } else {
            boundaries += "dI/dz = 0 at " + number(p.z[k]) + "; ";
        }
    }
    problem.density = s.grainDensity;
    problem.zVelocityReference = 0;
    problem.velocityReference = valueAt(p.z, p.ux, 0.0);
    if (!std::isfinite(problem.velocityReference)) problem.velocityReference = 0;
    return problem;
}

// The model's u_x as the data see it (slab means at the data's centres), through the band's
// estimators, and the sinh fit of a uniform bulk weighted by the data's errors.
void modelThroughEstimators(const CellProfiles& p, const CellSetup& s, const NonlocalSolution& sol, const CellAnalysis& a,
                            CellAnalysis::Solver& out) {
    const double width = p.z.size() > 1 ? p.z[1] - p.z[0] : 0.5;
    const std::vector<double> means = slabMeans(sol.z, sol.velocity, p.z, width);
    if (s.hasBand) {
        const BandEstimates e = bandEstimates(p.z, means, bandWindows(s.hM, s.lineWidth));
        out.gammadotMCore = e.gammadotM, out.gammadotBeside = e.gammadotBeside, out.rEdge = e.rEdge;
        if (out.gammadotB) out.ratioCore = *out.gammadotB / std::abs(e.gammadotM);
    }
    if (s.uniformBulk) {
        const SinhProfileFit fit = fitSinhProfile(p.z, means, p.uxError, -a.ellFitWindow, a.ellFitWindow);
        if (fit.converged) out.ell = fit.ell;  // sinh fit of the model u_x, the data's window and weights
    }
}

void solveModel(const CellProfiles& p, const CellSetup& s, const std::vector<double>& y, const Calibration& cal,
                WallBoundary wall, NonlocalVariable variable, CellAnalysis& a) {
    CellAnalysis::Solver& out = variable == NonlocalVariable::Fluidity ? a.solverFluidity : a.solver;
    if (!cal.mu || !cal.nu) {
        out.status = "not run: needs mu(I) and nu (Lees-Edwards and bulk shear-cell runs, --calibration or "
                     "--mu-c/--mu-2/--i0/--nu)";
        return;
    }
    const auto [lo, hi] = freeRegion(p, y);
    if (hi - lo < 4) throw std::runtime_error("fewer than 5 usable slabs for the non-local model");
    NonlocalProblem problem = modelProblem(p, s, y, lo, hi, cal, wall, out.boundaries);
    problem.variable = variable;
    NonlocalSolverOptions options;
    options.points = 4 * (hi - lo) + 1;  // 4 grid points per slab
    const NonlocalSolution sol = solveNonlocal(problem, options);
    out.run = true;
    out.converged = sol.converged, out.iterations = sol.iterations, out.maxResidual = sol.residual, out.message = sol.message;
    out.domainBottom = problem.zBottom, out.domainTop = problem.zTop, out.gridPoints = options.points;
    if (!sol.converged) return;
    auto rateAtBoundaries = [&](const NonlocalSolution& n) {
        return 0.5 * (std::abs(valueAt(n.z, n.shearRate, a.bulkBoundaryTop)) + std::abs(valueAt(n.z, n.shearRate, a.bulkBoundaryBottom)));
    };
    out.gammadotB = rateAtBoundaries(sol);
    // grid check: the same problem on a grid twice as fine
    NonlocalSolverOptions fine = options;
    fine.points = 2 * (options.points - 1) + 1;
    const NonlocalSolution refined = solveNonlocal(problem, fine);
    if (refined.converged) {
        double worst = 0;
        for (std::size_t k = 0; k < sol.z.size(); ++k)
            if (sol.inertialNumber[k] > 0) worst = std::max(worst, std::abs(refined.inertialNumber[2 * k] / sol.inertialNumber[k] - 1));
        out.gridCheckGammadotB = std::abs(rateAtBoundaries(refined) / *out.gammadotB - 1);
        out.gridCheckMaxI = worst;
    } else {
        out.gridCheckNote = "the finer grid did not converge: " + refined.message;
    }
    if (s.hasBand) out.gammadotM = valueAt(sol.z, sol.shearRate, 0.0);
    modelThroughEstimators(p, s, sol, a, out);
    for (std::size_t k = 0; k < sol.z.size(); ++k) {
        double ge = c_nan, fl = c_nan;
        if (a.geometry && a.gammadotM && std::abs(sol.z[k]) <= a.geometry->hM + a.geometry->hB) {
            ge = linearShearRate(*a.geometry, JoinCondition::GradientExpansion, a.gammadotM->value, sol.z[k]);
            fl = linearShearRate(*a.geometry, JoinCondition::Fluidity, a.gammadotM->value, sol.z[k]);
        }
        out.z.push_back(sol.z[k]);
        out.yieldInput.push_back(problem.yieldAt(sol.z[k]));
        out.pressureInput.push_back(problem.pressureAt(sol.z[k]));
        out.inertialNumber.push_back(sol.inertialNumber[k]);
        out.gammadot.push_back(sol.shearRate[k]);
        out.ux.push_back(sol.velocity[k]);
        out.linearGe.push_back(ge);
        out.linearFluidity.push_back(fl);
    }
}

}  // namespace

WallBoundary wallBoundaryByName(const std::string& name) {
    if (name == "local") return WallBoundary::Local;
    if (name == "measured") return WallBoundary::Measured;
    if (name == "no-flux") return WallBoundary::NoFlux;
    throw std::invalid_argument("unknown wall boundary '" + name + "' (available: local, measured, no-flux)");
}

CellAnalysis analyseCell(const CellProfiles& p, const CellSetup& s, const Calibration& cal, WallBoundary wall) {
    CellAnalysis a;
    a.muC = cal.mu ? cal.mu->muC : s.runMuC;
    if (cal.nu) a.nu = cal.nu->nu;
    const std::vector<double> y = yieldProfile(p, a.muC);
    // where Y crosses 1 coming from each wall, gammadot there, the bulk's (and band's) Y
    const double top = p.z.back(), bottom = p.z.front();
    a.bulkBoundaryTop = valueWhereCrossing(p.z, p.z, y, 1.0, top - 1.0, 0.0);
    a.bulkBoundaryBottom = valueWhereCrossing(p.z, p.z, y, 1.0, bottom + 1.0, 0.0);
    a.gammadotB = 0.5 * (std::abs(valueWhereCrossing(p.z, p.gammadot, y, 1.0, top - 1.0, 0.0)) +
                         std::abs(valueWhereCrossing(p.z, p.gammadot, y, 1.0, bottom + 1.0, 0.0)));
    const double scale = s.runMuC / a.muC;  // the run's Y used its profile's mu_c
    a.yieldBulk = s.yieldBulkMeasured * scale;
    a.yieldBand = s.yieldBandMeasured * scale;
    a.hBMeasured = 0.5 * (std::abs(a.bulkBoundaryTop) + std::abs(a.bulkBoundaryBottom)) - s.hM;
    a.ellFitWindow = bulkFitHalfWidth(s.hB, s.hM);
    if (s.uniformBulk) fitBulkEll(p, s, a);
    if (s.hasBand) analyseBand(p, s, cal, a);
    linearPredictions(s, cal, a);
    linearNulls(p, s, a);
    solveModel(p, s, y, cal, wall, NonlocalVariable::InertialNumber, a);
    if (s.hasBand) solveModel(p, s, y, cal, wall, NonlocalVariable::Fluidity, a);
    return a;
}

}  // namespace dem2d
