// mu(I), phi(I), chi(kappa) and near-yield fits on top of the Levenberg-Marquardt of profile_fits.
#include "rheology_fits.hpp"

#include <cmath>
#include <stdexcept>
#include <functional>
#include <vector>

#include <Eigen/Dense>

#include "profile_fits.hpp"

namespace dem2d {

namespace {

// Rejects what no fit can use, with the fit's name and the offending point in the message.
void checkPoints(const MeasuredPoints& p, const std::string& fit, std::size_t parameters) {
    if (p.x.size() != p.y.size() || (!p.sigma.empty() && p.sigma.size() != p.x.size()))
        throw std::invalid_argument(fit + ": x, y and sigma must have the same length");
    if (p.x.size() <= parameters)
        throw std::invalid_argument(fit + ": " + std::to_string(p.x.size()) + " points for " +
                                    std::to_string(parameters) + " parameters (need at least " +
                                    std::to_string(parameters + 1) + ")");
    for (std::size_t k = 0; k < p.x.size(); ++k) {
        if (!std::isfinite(p.x[k]) || !std::isfinite(p.y[k]))
            throw std::invalid_argument(fit + ": point " + std::to_string(k) + " is not finite");
        if (!p.sigma.empty() && !(std::isfinite(p.sigma[k]) && p.sigma[k] > 0))
            throw std::invalid_argument(fit + ": point " + std::to_string(k) + " has a non-positive or non-finite error");
    }
}

FitQuality qualityOf(const FitResult& r) {
    return {r.degreesOfFreedom > 0 ? r.chi2 / r.degreesOfFreedom : 0.0,
            r.degreesOfFreedom + static_cast<int>(r.parameters.size())};
}

}  // namespace

double MuOfIFit::operator()(double inertialNumber) const {
    return muC + (mu2 - muC) / (1 + i0 / inertialNumber);
}

MuOfIFit fitMuOfI(const MeasuredPoints& p) {
    checkPoints(p, "mu(I) fit", 3);
    for (std::size_t k = 0; k < p.x.size(); ++k)
        if (!(p.x[k] > 0)) throw std::invalid_argument("mu(I) fit: I must be positive (point " + std::to_string(k) + ")");
    // p = (mu_c, mu_2, log I_0): the logarithm keeps I_0 positive and well scaled
    auto model = [](const Eigen::VectorXd& q, double inertial) {
        return q[0] + (q[1] - q[0]) / (1 + std::exp(q[2]) / inertial);
    };
    double yMin = p.y[0], yMax = p.y[0], xMin = p.x[0], xMax = p.x[0];
    for (std::size_t k = 0; k < p.x.size(); ++k) {
        yMin = std::min(yMin, p.y[k]), yMax = std::max(yMax, p.y[k]);
        xMin = std::min(xMin, p.x[k]), xMax = std::max(xMax, p.x[k]);
    }
    FitResult best;
    best.chi2 = INFINITY;
    // a few starting I_0 across the data's range: the fit is not convex in I_0
    for (double logI0 : {std::log(xMin), 0.5 * (std::log(xMin) + std::log(xMax)), std::log(xMax), std::log(10 * xMax)}) {
        Eigen::VectorXd start(3);
        start << yMin - 0.01, yMax + 0.1 * (yMax - yMin) + 0.01, logI0;
        const FitResult fit = fitLevenbergMarquardt(model, p.x, p.y, p.sigma, start);
        if (fit.converged && fit.chi2 < best.chi2) best = fit;
    }
    if (!best.converged) throw std::runtime_error("mu(I) fit did not converge");
    MuOfIFit out;
    out.muC = best.parameters[0], out.muCError = best.errors[0];
    out.mu2 = best.parameters[1], out.mu2Error = best.errors[1];
    out.i0 = std::exp(best.parameters[2]), out.i0Error = out.i0 * best.errors[2];
    out.quality = qualityOf(best);
    return out;
}

PhiOfIFit fitPhiOfI(const MeasuredPoints& p) {
    checkPoints(p, "phi(I) fit", 2);
    for (std::size_t k = 0; k < p.x.size(); ++k)
        if (!(p.x[k] >= 0)) throw std::invalid_argument("phi(I) fit: I must be non-negative (point " + std::to_string(k) + ")");
    // phi = phi_c - a I: a linear combination of 1 and -I
    const std::function<double(double)> basis[] = {[](double) { return 1.0; }, [](double i) { return -i; }};
    const LinearCombinationFit fit = fitLinearCombination(basis, p.x, p.y, p.sigma, -INFINITY, INFINITY);
    if (!fit.converged) throw std::runtime_error("phi(I) fit failed: " + fit.message);
    PhiOfIFit out;
    out.phiC = fit.coefficients[0], out.phiCError = std::sqrt(fit.covariance(0, 0));
    out.slope = fit.coefficients[1], out.slopeError = std::sqrt(fit.covariance(1, 1));
    out.quality = {fit.chi2PerDof, fit.points};
    return out;
}

ChiPoint chiPointFromEll(double ell, double ellError, double yieldBulk, double yieldBulkError) {
    if (!(ell > 0) || !std::isfinite(ell)) throw std::invalid_argument("chi point: ell must be positive and finite");
    if (!(std::abs(yieldBulk) < 1)) throw std::invalid_argument("chi point: |Y_b| must be below 1 (a creeping bulk)");
    // kappa = 1 / ell^2 (ell in d), so sigma_kappa = 2 sigma_ell / ell^3
    return {1 / (ell * ell), 2 * ellError / (ell * ell * ell), 1 - std::abs(yieldBulk), yieldBulkError};
}

NuFit fitNuFromChi(std::span<const ChiPoint> points, double kappaMax) {
    std::vector<ChiPoint> used;
    for (const auto& q : points) {
        if (!std::isfinite(q.kappa) || !std::isfinite(q.chi) || !(q.kappa > 0))
            throw std::invalid_argument("chi(kappa) fit: every point needs a finite kappa > 0 and a finite chi");
        if (q.kappa <= kappaMax) used.push_back(q);
    }
    if (used.size() < 2)
        throw std::invalid_argument("chi(kappa) fit: " + std::to_string(used.size()) +
                                    " point(s) with kappa <= kappaMax; need at least 2");
    // chi = nu kappa through the origin, weighted by the effective variance
    // sigma_chi^2 + nu^2 sigma_kappa^2, iterated to a fixed point in nu (a few passes)
    std::vector<double> kappa, chi, sigma(used.size());
    for (const auto& q : used) kappa.push_back(q.kappa), chi.push_back(q.chi);
    const std::function<double(double)> basis[] = {[](double k) { return k; }};
    auto solve = [&](double nuGuess) {
        for (std::size_t k = 0; k < used.size(); ++k)
            sigma[k] = std::hypot(used[k].chiError, nuGuess * used[k].kappaError);
        return fitLinearCombination(basis, kappa, chi, sigma, -INFINITY, INFINITY);
    };
    double nu = 0;
    for (const auto& q : used) nu += q.chi / q.kappa / static_cast<double>(used.size());
    for (int pass = 0; pass < 50; ++pass) {
        const double next = solve(nu).coefficients[0];
        const bool settled = std::abs(next - nu) <= 1e-12 * std::abs(next);
        nu = next;
        if (settled) break;
    }
    const LinearCombinationFit fit = solve(nu);
    NuFit out;
    out.nu = fit.coefficients[0];
    out.nuError = std::sqrt(fit.covariance(0, 0));
    out.quality = {fit.chi2PerDof, fit.points};
    return out;
}

NearYieldFit fitNearYieldLaw(const MeasuredPoints& p) {
    checkPoints(p, "near-yield fit", 2);
    std::vector<double> distance(p.x.size());
    for (std::size_t k = 0; k < p.x.size(); ++k) {
        if (!(std::abs(p.x[k]) < 1))
            throw std::invalid_argument("near-yield fit: |Y| must be below 1 (point " + std::to_string(k) + ")");
        if (!(p.y[k] > 0)) throw std::invalid_argument("near-yield fit: ell must be positive (point " + std::to_string(k) + ")");
        distance[k] = 1 - std::abs(p.x[k]);
    }
    // ell = exp(q0) (1 - |Y|)^(-q1); start from the log-log line through the extreme points
    auto model = [](const Eigen::VectorXd& q, double oneMinusY) { return std::exp(q[0]) * std::pow(oneMinusY, -q[1]); };
    std::size_t lo = 0, hi = 0;
    for (std::size_t k = 0; k < distance.size(); ++k) {
        if (distance[k] < distance[lo]) lo = k;
        if (distance[k] > distance[hi]) hi = k;
    }
    Eigen::VectorXd start(2);
    const double n0 = distance[lo] != distance[hi]
                          ? -(std::log(p.y[hi]) - std::log(p.y[lo])) / (std::log(distance[hi]) - std::log(distance[lo]))
                          : 0.5;
    start << std::log(p.y[lo]) + n0 * std::log(distance[lo]), n0;
    const FitResult fit = fitLevenbergMarquardt(model, distance, p.y, p.sigma, start);
    if (!fit.converged) throw std::runtime_error("near-yield fit did not converge: " + fit.message);
    NearYieldFit out;
    out.amplitude = std::exp(fit.parameters[0]);
    out.amplitudeError = out.amplitude * fit.errors[0];
    out.exponent = fit.parameters[1];
    out.exponentError = fit.errors[1];
    out.quality = qualityOf(fit);
    return out;
}

}  // namespace dem2d
