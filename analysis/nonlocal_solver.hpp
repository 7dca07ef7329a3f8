// The full non-local model in 1D (PHYSICS.md section 7): for given Y(z) and P(z) across the
// whole cell, solve
//     |Y(z)| = mu(I)/mu_c [1 - chi(kappa)],   kappa = d^2 I''/I,   chi(kappa) = nu kappa,
// for I(z) >= 0, then gammadot = sign(Y) I sqrt(P/rho) / d and u_x = integral of gammadot.
// Where |Y| > 1 the solution tends to the local I(Y) (mu(I) = |Y| mu_c); where |Y| < 1 it
// creeps with I'' = I/ell^2, ell = d sqrt(nu / (1 - |Y|)) (the linear regime).
//
// Method: s = ln I (I spans many decades and stays positive), so the equation reads
//     d^2 (s'' + s'^2) = (1 - |Y| mu_c / mu(e^s)) / nu,
// discretised with second-order central differences on a uniform grid, solved by Newton's
// method on the tridiagonal system (Eigen SparseLU) with a backtracking line search.
// Boundaries: dI/dz = 0 (no flux, the default) or a given I. The solver reports failure
// (converged = false and why) rather than returning a profile it does not trust.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "rheology_fits.hpp"

namespace dem2d {

struct NonlocalBoundary {
    bool fixedValue = false;  // false: dI/dz = 0; true: I = value
    double value = 0;
};

// The variable the model is solved in, which fixes how its solution joins across a jump of Y:
//   InertialNumber: I and I' continuous (the gradient expansion; "R = 1" at a sharp interface);
//   Fluidity: f = I / |Y| and f' continuous (the fluidity theory's join), the same equation
//             f'' = (f / nu) (1 - |Y| mu_c / mu(f |Y|)) holding where |Y| is uniform.
enum class NonlocalVariable { InertialNumber, Fluidity };

struct NonlocalProblem {
    double zBottom = 0, zTop = 0;               // domain (d)
    std::function<double(double)> yieldAt;      // Y(z), signed
    std::function<double(double)> pressureAt;   // P(z) > 0 (P_w)
    MuOfIFit mu;                                 // the local law mu(I)
    double nu = 0;                               // chi(kappa) = nu kappa
    double density = 0;                          // rho (m / d^2), for gammadot = I sqrt(P / rho)
    NonlocalBoundary bottom, top;
    double zVelocityReference = 0, velocityReference = 0;  // u_x(z_ref) = u_ref (d, d/t0)
    NonlocalVariable variable = NonlocalVariable::InertialNumber;  // a fixed boundary is given as I either way
};

struct NonlocalSolverOptions {
    std::size_t points = 401;      // grid points across [zBottom, zTop]
    int maxIterations = 200;
    double tolerance = 1e-10;      // on max |residual| (reduced) and on the last Newton step of s
};

struct NonlocalSolution {
    std::vector<double> z, inertialNumber, shearRate, velocity;  // (d), -, (1/t0), (d/t0)
    bool converged = false;
    int iterations = 0;
    double residual = 0;  // max |residual| of the discrete equation at the end
    std::string message;  // why it failed, or notes (e.g. "no flowing zone: I = 0")
};

NonlocalSolution solveNonlocal(const NonlocalProblem& problem, const NonlocalSolverOptions& options = {});

// Y(z) or P(z) from a measured profile by linear interpolation (clamped at the ends).
// Throws std::invalid_argument for fewer than 2 points, NaN, or z not strictly increasing.
std::function<double(double)> interpolatedProfile(std::vector<double> z, std::vector<double> value,
                                                  const std::string& what);

// The local inertial number where mu(I) = |Y| mu_c (0 for |Y| <= 1; NaN if |Y| mu_c >= mu_2).
double localInertialNumber(const MuOfIFit& mu, double yield);

}  // namespace dem2d
