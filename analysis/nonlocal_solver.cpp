// Newton's method on the log-I form of the non-local equation; see nonlocal_solver.hpp.
#include "nonlocal_solver.hpp"

#include <algorithm>
#include <optional>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Sparse>
#include <Eigen/SparseLU>

namespace dem2d {

namespace {

constexpr double c_iFloor = 1e-300;  // I below this is zero for every purpose here

double muOf(const MuOfIFit& mu, double i) { return mu.muC + (mu.mu2 - mu.muC) * i / (i + mu.i0); }
double muSlope(const MuOfIFit& mu, double i) { return (mu.mu2 - mu.muC) * mu.i0 / ((i + mu.i0) * (i + mu.i0)); }

// The smallest |Y| a fluidity variable divides by: where the stress vanishes I = f |Y| does too.
constexpr double c_yieldFloor = 1e-12;

struct Discretisation {
    const NonlocalProblem& problem;
    std::vector<double> z, absYield;
    double h;
    std::vector<double> scale;  // I = e^s scale: 1, or |Y| in the fluidity variable

    // kappa demanded by the local law at I = e^s scale, and its derivative in s
    double kappaLocal(double s, std::size_t k) const {
        const double i = std::exp(s) * scale[k];
        return (1 - absYield[k] * problem.mu.muC / muOf(problem.mu, i)) / problem.nu;
    }
    double kappaLocalSlope(double s, std::size_t k) const {
        const double i = std::exp(s) * scale[k];
        const double m = muOf(problem.mu, i);
        return absYield[k] * problem.mu.muC * muSlope(problem.mu, i) * i / (m * m * problem.nu);
    }

    Eigen::VectorXd residual(const Eigen::VectorXd& s) const {
        const auto n = s.size();
        Eigen::VectorXd f(n);
        for (Eigen::Index k = 0; k < n; ++k) {
            const auto q = static_cast<std::size_t>(k);
            const NonlocalBoundary* b = k == 0 ? &problem.bottom : (k == n - 1 ? &problem.top : nullptr);
            if (b && b->fixedValue) {
                f[k] = s[k] - std::log(b->value / scale[q]);
                continue;
            }
            // zero slope at a free boundary: the ghost point mirrors the inner neighbour
            const double left = k == 0 ? s[1] : s[k - 1];
            const double right = k == n - 1 ? s[n - 2] : s[k + 1];
            const double second = (left - 2 * s[k] + right) / (h * h);
            const double first = (right - left) / (2 * h);
            f[k] = second + first * first - kappaLocal(s[k], q);
        }
        return f;
    }

    Eigen::SparseMatrix<double> jacobian(const Eigen::VectorXd& s) const {
        const auto n = s.size();
        std::vector<Eigen::Triplet<double>> t;
        t.reserve(static_cast<std::size_t>(3 * n));
        for (Eigen::Index k = 0; k < n; ++k) {
            const auto q = static_cast<std::size_t>(k);
            const NonlocalBoundary* b = k == 0 ? &problem.bottom : (k == n - 1 ? &problem.top : nullptr);
            if (b && b->fixedValue) {
                t.emplace_back(k, k, 1.0);
                continue;
            }
            t.emplace_back(k, k, -2 / (h * h) - kappaLocalSlope(s[k], q));
            if (k == 0) {
                t.emplace_back(k, 1, 2 / (h * h));  // first derivative vanishes with the mirror
            } else if (k == n - 1) {
                t.emplace_back(k, n - 2, 2 / (h * h));
            } else {
                const double first = (s[k + 1] - s[k - 1]) / (2 * h);
                t.emplace_back(k, k - 1, 1 / (h * h) - first / h);
                t.emplace_back(k, k + 1, 1 / (h * h) + first / h);
            }
        }
        Eigen::SparseMatrix<double> j(n, n);
        j.setFromTriplets(t.begin(), t.end());
        return j;
    }
};

void checkProblem(const NonlocalProblem& p, const NonlocalSolverOptions& o) {
    if (!(p.zTop > p.zBottom) || !std::isfinite(p.zBottom) || !std::isfinite(p.zTop))
        throw std::invalid_argument("non-local solver: the domain needs zTop > zBottom, both finite");
    if (!p.yieldAt || !p.pressureAt) throw std::invalid_argument("non-local solver: Y(z) and P(z) are required");
    if (!(p.nu > 0) || !std::isfinite(p.nu)) throw std::invalid_argument("non-local solver: nu must be positive");
    if (!(p.density > 0)) throw std::invalid_argument("non-local solver: the grain density must be positive");
    if (!(p.mu.muC > 0) || !(p.mu.mu2 > p.mu.muC) || !(p.mu.i0 > 0))
        throw std::invalid_argument("non-local solver: mu(I) needs mu_c > 0, mu_2 > mu_c and I_0 > 0");
    if (o.points < 5) throw std::invalid_argument("non-local solver: at least 5 grid points");
    for (const NonlocalBoundary* b : {&p.bottom, &p.top})
        if (b->fixedValue && !(b->value > 0))
            throw std::invalid_argument("non-local solver: a fixed boundary I must be positive");
}

}  // namespace

double localInertialNumber(const MuOfIFit& mu, double yield) {
    const double target = std::abs(yield) * mu.muC;
    if (target <= mu.muC) return 0;
    if (target >= mu.mu2) return std::numeric_limits<double>::quiet_NaN();
    return mu.i0 * (target - mu.muC) / (mu.mu2 - target);
}

std::function<double(double)> interpolatedProfile(std::vector<double> z, std::vector<double> value,
                                                  const std::string& what) {
    if (z.size() != value.size()) throw std::invalid_argument(what + ": z and values differ in length");
    if (z.size() < 2) throw std::invalid_argument(what + ": fewer than 2 points");
    for (std::size_t k = 0; k < z.size(); ++k) {
        if (!std::isfinite(z[k]) || !std::isfinite(value[k]))
            throw std::invalid_argument(what + ": NaN or infinite value at point " + std::to_string(k) + " (z = " +
                                        std::to_string(z[k]) + ")");
        if (k > 0 && !(z[k] > z[k - 1]))
            throw std::invalid_argument(what + ": z is not strictly increasing at point " + std::to_string(k));
    }
    return [z = std::move(z), v = std::move(value)](double x) {
        if (x <= z.front()) return v.front();
        if (x >= z.back()) return v.back();
        const auto it = std::upper_bound(z.begin(), z.end(), x);
        const auto k = static_cast<std::size_t>(it - z.begin());
        const double t = (x - z[k - 1]) / (z[k] - z[k - 1]);
        return v[k - 1] + t * (v[k] - v[k - 1]);
    };
}

namespace {

// Y, P and the sign of the flow on the grid; false (and a message) where the problem has no solution.
bool sampleProblem(const NonlocalProblem& problem, Discretisation& disc, std::vector<double>& pressure,
                   std::vector<double>& sign, NonlocalSolution& out) {
    const std::size_t n = disc.z.size();
    out.z.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        const double z = problem.zBottom + disc.h * static_cast<double>(k);
        disc.z[k] = out.z[k] = z;
        const double y = problem.yieldAt(z);
        pressure[k] = problem.pressureAt(z);
        if (!std::isfinite(y) || !std::isfinite(pressure[k]) || !(pressure[k] > 0)) {
            out.message = "Y or P is not finite (or P <= 0) at z = " + std::to_string(z);
            return false;
        }
        if (std::abs(y) * problem.mu.muC >= problem.mu.mu2) {
            out.message = "|Y| mu_c >= mu_2 at z = " + std::to_string(z) + ": the local law mu(I) has no solution there";
            return false;
        }
        disc.absYield[k] = std::abs(y);
        sign[k] = y < 0 ? -1.0 : 1.0;
        disc.scale[k] = problem.variable == NonlocalVariable::Fluidity ? std::max(std::abs(y), c_yieldFloor) : 1.0;
    }
    return true;
}

// The start of Newton's method: the local solution where |Y| > 1 (and the fixed boundaries),
// decaying at the local linear rate 1/ell(Y) into the creeping zones; nullopt when nothing flows
// and nothing drives (I = 0 is then the solution).
std::optional<Eigen::VectorXd> startingGuess(const NonlocalProblem& problem, const Discretisation& disc) {
    const std::size_t n = disc.z.size();
    const double none = -std::numeric_limits<double>::infinity();
    std::vector<double> seed(n, none);
    for (std::size_t k = 0; k < n; ++k) {
        const double iLocal = localInertialNumber(problem.mu, disc.absYield[k]);
        if (iLocal > 0) seed[k] = std::log(iLocal / disc.scale[k]);
    }
    if (problem.bottom.fixedValue) seed[0] = std::log(problem.bottom.value / disc.scale[0]);
    if (problem.top.fixedValue) seed[n - 1] = std::log(problem.top.value / disc.scale[n - 1]);
    if (std::all_of(seed.begin(), seed.end(), [&](double v) { return v == none; })) return std::nullopt;
    auto inverseEll = [&](std::size_t k) { return std::sqrt(std::max(1 - disc.absYield[k], 1e-6) / problem.nu); };
    for (std::size_t k = 1; k < n; ++k) seed[k] = std::max(seed[k], seed[k - 1] - disc.h * inverseEll(k));
    for (std::size_t k = n - 1; k-- > 0;) seed[k] = std::max(seed[k], seed[k + 1] - disc.h * inverseEll(k));
    Eigen::VectorXd s(static_cast<Eigen::Index>(n));
    for (std::size_t k = 0; k < n; ++k) s[static_cast<Eigen::Index>(k)] = std::max(seed[k], std::log(1e-200));
    return s;
}

// Newton on F(s) = 0; the line search asks for an Armijo decrease of |F|^2 / 2, for which the Newton
// direction is always a descent direction; convergence is judged on max |F|.
void newton(const Discretisation& disc, const NonlocalSolverOptions& options, Eigen::VectorXd& s, NonlocalSolution& out) {
    const double startMax = s.maxCoeff();
    Eigen::VectorXd f = disc.residual(s);
    double norm = f.lpNorm<Eigen::Infinity>();
    double merit = 0.5 * f.squaredNorm();
    Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
    for (out.iterations = 0; out.iterations < options.maxIterations; ++out.iterations) {
        if (!std::isfinite(norm)) break;
        if (norm < options.tolerance) {
            out.converged = true;
            break;
        }
        lu.compute(disc.jacobian(s));
        if (lu.info() != Eigen::Success) {
            out.message = "singular Newton matrix at iteration " + std::to_string(out.iterations);
            break;
        }
        Eigen::VectorXd step = lu.solve(-f);
        const double largest = step.lpNorm<Eigen::Infinity>();
        if (largest > 5) step *= 5 / largest;  // at most a factor e^5 in I per iteration
        double alpha = 1;
        bool accepted = false;
        for (int halving = 0; halving < 40 && !accepted; ++halving, alpha *= 0.5) {
            const Eigen::VectorXd candidate = s + alpha * step;
            const Eigen::VectorXd fc = disc.residual(candidate);
            const double mc = 0.5 * fc.squaredNorm();
            if (!(std::isfinite(mc) && mc <= (1 - 2e-4 * alpha) * merit)) continue;
            s = candidate, f = fc, merit = mc, norm = fc.lpNorm<Eigen::Infinity>();
            accepted = true;
        }
        if (!accepted) {
            // the line search stalls at round-off once the residual is tiny
            out.converged = norm < 1e3 * options.tolerance;
            if (!out.converged)
                out.message = "Newton line search failed at iteration " + std::to_string(out.iterations) +
                              " (max residual " + std::to_string(norm) + ")";
            break;
        }
    }
    out.residual = norm;
    if (out.converged) return;
    if (out.message.empty())
        out.message = "no convergence in " + std::to_string(options.maxIterations) + " Newton iterations (max residual " +
                      std::to_string(norm) + ")";
    if (s.maxCoeff() < startMax - 5)
        out.message += "; I was decaying toward 0 everywhere: with these boundaries the flowing zones are too thin "
                       "to sustain flow (drive a boundary with a fixed I)";
}

// I, gammadot and u_x from the solution (u_x by the trapezoidal rule, shifted so that u_x(z_ref) = u_ref).
void profilesOf(const NonlocalProblem& problem, const Discretisation& disc, const Eigen::VectorXd& s,
                const std::vector<double>& pressure, const std::vector<double>& sign, NonlocalSolution& out) {
    const std::size_t n = disc.z.size();
    out.inertialNumber.resize(n);
    out.shearRate.resize(n);
    out.velocity.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
        const double i = std::exp(s[static_cast<Eigen::Index>(k)]) * disc.scale[k];
        out.inertialNumber[k] = i < c_iFloor ? 0.0 : i;
        out.shearRate[k] = sign[k] * out.inertialNumber[k] * std::sqrt(pressure[k] / problem.density);
    }
    out.velocity[0] = 0;
    for (std::size_t k = 1; k < n; ++k)
        out.velocity[k] = out.velocity[k - 1] + 0.5 * disc.h * (out.shearRate[k] + out.shearRate[k - 1]);
    const double zr = std::clamp(problem.zVelocityReference, problem.zBottom, problem.zTop);
    const double t = (zr - problem.zBottom) / disc.h;
    const auto k0 = std::min(static_cast<std::size_t>(t), n - 2);
    const double atRef = out.velocity[k0] + (t - static_cast<double>(k0)) * (out.velocity[k0 + 1] - out.velocity[k0]);
    for (auto& u : out.velocity) u += problem.velocityReference - atRef;
}

}  // namespace

NonlocalSolution solveNonlocal(const NonlocalProblem& problem, const NonlocalSolverOptions& options) {
    checkProblem(problem, options);
    const std::size_t n = options.points;
    Discretisation disc{problem, std::vector<double>(n), std::vector<double>(n),
                        (problem.zTop - problem.zBottom) / static_cast<double>(n - 1), std::vector<double>(n, 1.0)};
    NonlocalSolution out;
    std::vector<double> pressure(n), sign(n);
    if (!sampleProblem(problem, disc, pressure, sign, out)) return out;
    std::optional<Eigen::VectorXd> s = startingGuess(problem, disc);
    if (!s) {
        out.inertialNumber.assign(n, 0.0);
        out.shearRate.assign(n, 0.0);
        out.velocity.assign(n, problem.velocityReference);
        out.converged = true;
        out.message = "no flowing zone and no driven boundary: I = 0 everywhere";
        return out;
    }
    newton(disc, options, *s, out);
    if (out.converged) profilesOf(problem, disc, *s, pressure, sign, out);
    return out;
}

}  // namespace dem2d
