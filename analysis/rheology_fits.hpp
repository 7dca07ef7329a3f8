// Fits of the rheology's constitutive laws and of the non-local calibration, with uncertainties
// (PHYSICS.md section 7). Each fit takes measured points with one-sigma errors and returns
// the parameters, their one-sigma errors (from the covariance, scaled by chi2/dof when > 1),
// chi2/dof and the number of points used. Bad input (too few points, NaN, negative errors,
// I or kappa outside their domain) throws std::invalid_argument naming the problem.
#pragma once

#include <span>
#include <string>

namespace dem2d {

// Measured points y(x) +- sigma. sigma may be empty (unit weights).
struct MeasuredPoints {
    std::span<const double> x, y, sigma;
};

struct FitQuality {
    double chi2PerDof = 0;
    int points = 0;
};

// mu(I) = mu_c + (mu_2 - mu_c) / (1 + I_0 / I), fitted on I > 0.
struct MuOfIFit {
    double muC = 0, muCError = 0;
    double mu2 = 0, mu2Error = 0;
    double i0 = 0, i0Error = 0;
    FitQuality quality;
    double operator()(double inertialNumber) const;
};
MuOfIFit fitMuOfI(const MeasuredPoints& muOfI);

// phi(I) = phi_c - a I, fitted on I >= 0 (linear least squares).
struct PhiOfIFit {
    double phiC = 0, phiCError = 0;
    double slope = 0, slopeError = 0;  // a
    FitQuality quality;
    double operator()(double inertialNumber) const { return phiC - slope * inertialNumber; }
};
PhiOfIFit fitPhiOfI(const MeasuredPoints& phiOfI);

// chi(kappa) = nu kappa (through the origin) on the points with kappa <= kappaMax,
// kappa = d^2 / ell^2 and chi = 1 - |Y_b| from each measured ell(Y_b). The errors of
// kappa (from ell) enter as an effective variance sigma_chi^2 + nu^2 sigma_kappa^2.
struct ChiPoint {
    double kappa, kappaError;
    double chi, chiError;
};
// One (kappa, chi) point from a measured ell (reduced, d) at a measured Y_b.
ChiPoint chiPointFromEll(double ell, double ellError, double yieldBulk, double yieldBulkError);
struct NuFit {
    double nu = 0, nuError = 0;
    FitQuality quality;
};
NuFit fitNuFromChi(std::span<const ChiPoint> points, double kappaMax);

// Near yield: ell = A (1 - |Y|)^(-n); the theory's n = 1/2 and A = sqrt(nu) d.
// x = Y (|Y| < 1), y = ell, sigma = ell's error.
struct NearYieldFit {
    double amplitude = 0, amplitudeError = 0;  // A (reduced, d)
    double exponent = 0, exponentError = 0;    // n
    FitQuality quality;
};
NearYieldFit fitNearYieldLaw(const MeasuredPoints& ellOfY);

}  // namespace dem2d
