// Least-squares fits of measured profiles (Levenberg-Marquardt on Eigen) and derived profile numbers.
#pragma once

#include <functional>
#include <span>
#include <string>

#include <Eigen/Dense>

namespace dem2d {

struct FitResult {
    Eigen::VectorXd parameters;
    Eigen::VectorXd errors;  // one standard deviation, from the covariance (scaled by chi2/dof when > 1,
                             // or always when no point carries an error)
    double chi2 = 0;
    int degreesOfFreedom = 0;
    bool converged = false;
    std::string message;
};

using ModelFunction = std::function<double(const Eigen::VectorXd& parameters, double x)>;

// Weighted least squares: minimises sum ((y - model) / sigma)^2 from a start point.
// sigma may hold zeros or NaN (then every point gets weight 1). Never throws for a
// failed fit: converged = false and message say why.
FitResult fitLevenbergMarquardt(const ModelFunction& model, std::span<const double> x, std::span<const double> y,
                                std::span<const double> sigma, const Eigen::VectorXd& start, int maxIterations = 200);

// The bulk velocity profile u(z) = u0 + A sinh((z - z0) / ell) (PHYSICS.md section 6),
// fitted on zLow <= z <= zHigh (z from the cell middle).
struct SinhProfileFit {
    double ell = 0, ellError = 0;  // relaxation length (reduced, d)
    double amplitude = 0, offset = 0, centre = 0;  // u = offset + amplitude sinh((z - centre) / ell)
    double chi2PerDof = 0;
    int points = 0;
    bool converged = false;
    std::string message;
};
// du/dz of a fitted sinh profile at z.
double sinhProfileSlope(const SinhProfileFit& fit, double z);
SinhProfileFit fitSinhProfile(std::span<const double> z, std::span<const double> u, std::span<const double> uError,
                              double zLow, double zHigh);

// Weighted linear least squares u(z) = sum_k c_k basis_k(z) on zLow <= z <= zHigh (points with a
// finite u): coefficients and their covariance (scaled by chi2/dof when > 1, or always without
// errors). converged = false (and message) with fewer points than coefficients + 1.
struct LinearCombinationFit {
    Eigen::VectorXd coefficients;
    Eigen::MatrixXd covariance;
    double chi2PerDof = 0;
    int points = 0;
    bool converged = false;
    std::string message;
};
LinearCombinationFit fitLinearCombination(std::span<const std::function<double(double)>> basis,
                                          std::span<const double> z, std::span<const double> u,
                                          std::span<const double> uError, double zLow, double zHigh);

// Linear interpolation of f at the first z (scanning from zStart toward zEnd) where
// g crosses `level`; NaN if it never does.
double valueWhereCrossing(std::span<const double> z, std::span<const double> f, std::span<const double> g,
                          double level, double zStart, double zEnd);

// Linear interpolation of f at z0; NaN outside the data.
double valueAt(std::span<const double> z, std::span<const double> f, double z0);

}  // namespace dem2d
