// Weighted least squares on Eigen's Levenberg-Marquardt; the sinh bulk-profile fit; crossings.
#include "profile_fits.hpp"

#include <unsupported/Eigen/LevenbergMarquardt>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace dem2d {

namespace {

// The weighted residuals (y - model) / sigma as Eigen's LevenbergMarquardt wants them, with a
// central-difference Jacobian (step 1e-6 of the parameter, at least 1e-6) that the covariance
// below uses too.
struct WeightedResiduals : Eigen::DenseFunctor<double> {
    WeightedResiduals(const ModelFunction& m, std::span<const double> xs, std::span<const double> ys,
                      const Eigen::VectorXd& w, int parameters)
        : Eigen::DenseFunctor<double>(parameters, static_cast<int>(xs.size())), model(m), x(xs), y(ys), weight(w) {}
    int operator()(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
        for (Eigen::Index i = 0; i < values(); ++i)
            r[i] = (y[static_cast<std::size_t>(i)] - model(p, x[static_cast<std::size_t>(i)])) * weight[i];
        return 0;
    }
    int df(const Eigen::VectorXd& p, Eigen::MatrixXd& j) const {
        Eigen::VectorXd up(values()), down(values());
        for (Eigen::Index k = 0; k < inputs(); ++k) {
            const double h = 1e-6 * std::max(1.0, std::abs(p[k]));
            Eigen::VectorXd pu = p, pd = p;
            pu[k] += h;
            pd[k] -= h;
            (*this)(pu, up);
            (*this)(pd, down);
            j.col(k) = (up - down) / (2 * h);
        }
        return 0;
    }
    const ModelFunction& model;
    std::span<const double> x, y;
    Eigen::VectorXd weight;
};

}  // namespace

FitResult fitLevenbergMarquardt(const ModelFunction& model, std::span<const double> x, std::span<const double> y,
                                std::span<const double> sigma, const Eigen::VectorXd& start, int maxIterations) {
    FitResult result;
    const Eigen::Index np = start.size();
    const auto n = static_cast<Eigen::Index>(x.size());
    result.parameters = start;
    result.errors = Eigen::VectorXd::Constant(np, std::numeric_limits<double>::quiet_NaN());
    if (n <= np) {
        result.message = "too few points (" + std::to_string(n) + ") for " + std::to_string(np) + " parameters";
        return result;
    }
    Eigen::VectorXd weight(n);
    bool measuredErrors = false;  // without any, the scatter itself sets the errors
    for (Eigen::Index i = 0; i < n; ++i) {
        const double s = sigma.empty() ? 0 : sigma[static_cast<std::size_t>(i)];
        measuredErrors = measuredErrors || (std::isfinite(s) && s > 0);
        weight[i] = std::isfinite(s) && s > 0 ? 1 / s : 1;
    }
    WeightedResiduals residuals(model, x, y, weight, static_cast<int>(np));
    Eigen::VectorXd r(n);
    residuals(start, r);
    if (!std::isfinite(r.squaredNorm())) {
        result.message = "model is not finite at the start point";
        return result;
    }
    // Eigen's Levenberg-Marquardt (MINPACK's lmder): tolerances at round-off, a budget of evaluations
    Eigen::LevenbergMarquardt<WeightedResiduals> lm(residuals);
    lm.setXtol(1e-14);
    lm.setFtol(1e-14);
    lm.setGtol(0);
    lm.setMaxfev(maxIterations * static_cast<int>(np + 1) * 5);
    Eigen::VectorXd p = start;
    const Eigen::LevenbergMarquardtSpace::Status status = lm.minimize(p);
    residuals(p, r);
    const double cost = r.squaredNorm();
    if (status == Eigen::LevenbergMarquardtSpace::ImproperInputParameters || !std::isfinite(cost)) {
        result.message = "the minimiser failed (improper input or a model that is not finite near the start)";
        return result;
    }
    result.parameters = p;
    result.chi2 = cost;
    result.degreesOfFreedom = static_cast<int>(n - np);
    Eigen::MatrixXd j(n, np);
    residuals.df(p, j);
    const Eigen::MatrixXd normal = j.transpose() * j;
    Eigen::FullPivLU<Eigen::MatrixXd> lu(normal);
    if (!lu.isInvertible()) {
        result.message = "singular normal matrix: parameters not determined by the data";
        return result;
    }
    Eigen::MatrixXd covariance = lu.inverse();
    const double reduced = cost / result.degreesOfFreedom;
    if (reduced > 1 || !measuredErrors) covariance *= reduced;
    result.errors = covariance.diagonal().cwiseSqrt();
    result.converged = result.parameters.allFinite() && result.errors.allFinite();
    if (!result.converged) result.message = "fit did not converge to finite values";
    return result;
}

SinhProfileFit fitSinhProfile(std::span<const double> z, std::span<const double> u, std::span<const double> uError,
                              double zLow, double zHigh) {
    std::vector<double> zs, us, es;
    for (std::size_t k = 0; k < z.size(); ++k)
        if (z[k] >= zLow && z[k] <= zHigh && std::isfinite(u[k])) {
            zs.push_back(z[k]);
            us.push_back(u[k]);
            es.push_back(uError.empty() ? 0 : uError[k]);
        }
    SinhProfileFit out;
    out.points = static_cast<int>(zs.size());
    if (zs.size() < 6) {
        out.message = "too few profile points in the fit window";
        return out;
    }
    // p = (u0, A, z0, ell); start from a linear profile with ell ~ window size
    const double half = 0.5 * (zHigh - zLow);
    const double slope = (us.back() - us.front()) / (zs.back() - zs.front());
    auto model = [](const Eigen::VectorXd& p, double x) { return p[0] + p[1] * std::sinh((x - p[2]) / p[3]); };
    FitResult best;
    double bestChi2 = std::numeric_limits<double>::infinity();
    for (double ellStart : {0.25 * half, 0.5 * half, half, 2 * half, 8 * half}) {
        Eigen::VectorXd start(4);
        start << 0.5 * (us.front() + us.back()), slope * ellStart, 0.5 * (zLow + zHigh), ellStart;
        const FitResult fit = fitLevenbergMarquardt(model, zs, us, es, start);
        if (fit.converged && fit.chi2 < bestChi2) {
            bestChi2 = fit.chi2;
            best = fit;
        }
    }
    if (!best.converged) {
        out.message = "sinh fit did not converge";
        return out;
    }
    out.offset = best.parameters[0];
    // A sinh((z - z0) / ell) with ell < 0 is -A sinh((z - z0) / |ell|): report ell > 0
    out.amplitude = best.parameters[3] < 0 ? -best.parameters[1] : best.parameters[1];
    out.centre = best.parameters[2];
    out.ell = std::abs(best.parameters[3]);
    out.ellError = best.errors[3];
    out.chi2PerDof = best.chi2 / best.degreesOfFreedom;
    out.converged = true;
    return out;
}

LinearCombinationFit fitLinearCombination(std::span<const std::function<double(double)>> basis,
                                          std::span<const double> z, std::span<const double> u,
                                          std::span<const double> uError, double zLow, double zHigh) {
    LinearCombinationFit out;
    std::vector<std::size_t> rows;
    bool measuredErrors = !uError.empty();
    for (std::size_t k = 0; k < z.size(); ++k)
        if (z[k] >= zLow && z[k] <= zHigh && std::isfinite(u[k])) {
            rows.push_back(k);
            if (!uError.empty() && !(std::isfinite(uError[k]) && uError[k] > 0)) measuredErrors = false;
        }
    const auto m = static_cast<Eigen::Index>(basis.size());
    const auto n = static_cast<Eigen::Index>(rows.size());
    out.points = static_cast<int>(n);
    if (n <= m) {
        out.message = "too few points (" + std::to_string(n) + ") for " + std::to_string(m) + " coefficients";
        return out;
    }
    Eigen::MatrixXd a(n, m);
    Eigen::VectorXd b(n);
    for (Eigen::Index r = 0; r < n; ++r) {
        const std::size_t k = rows[static_cast<std::size_t>(r)];
        const double w = measuredErrors ? 1 / uError[k] : 1.0;
        for (Eigen::Index c = 0; c < m; ++c) a(r, c) = w * basis[static_cast<std::size_t>(c)](z[k]);
        b[r] = w * u[k];
    }
    const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    if (qr.rank() < m) {
        out.message = "the basis functions are not independent on these points";
        return out;
    }
    out.coefficients = qr.solve(b);
    const double chi2 = (a * out.coefficients - b).squaredNorm();
    out.chi2PerDof = chi2 / static_cast<double>(n - m);
    out.covariance = (a.transpose() * a).inverse();
    if (!measuredErrors || out.chi2PerDof > 1) out.covariance *= out.chi2PerDof;
    out.converged = out.coefficients.allFinite();
    return out;
}

double sinhProfileSlope(const SinhProfileFit& fit, double z) {
    return fit.amplitude / fit.ell * std::cosh((z - fit.centre) / fit.ell);
}

double valueWhereCrossing(std::span<const double> z, std::span<const double> f, std::span<const double> g,
                          double level, double zStart, double zEnd) {
    std::vector<std::size_t> order;
    for (std::size_t k = 0; k < z.size(); ++k)
        if (z[k] >= std::min(zStart, zEnd) && z[k] <= std::max(zStart, zEnd) && std::isfinite(g[k]) && std::isfinite(f[k]))
            order.push_back(k);
    if (zStart > zEnd) std::reverse(order.begin(), order.end());
    for (std::size_t q = 1; q < order.size(); ++q) {
        const std::size_t a = order[q - 1], b = order[q];
        if ((g[a] - level) * (g[b] - level) <= 0 && g[a] != g[b]) {
            const double t = (level - g[a]) / (g[b] - g[a]);
            return f[a] + t * (f[b] - f[a]);
        }
    }
    return std::numeric_limits<double>::quiet_NaN();
}

double valueAt(std::span<const double> z, std::span<const double> f, double z0) {
    for (std::size_t k = 1; k < z.size(); ++k)
        if (z[k - 1] <= z0 && z0 <= z[k]) {
            const double t = (z0 - z[k - 1]) / (z[k] - z[k - 1]);
            return f[k - 1] + t * (f[k] - f[k - 1]);
        }
    return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace dem2d
