// The cross-run calibration of the rheology (PHYSICS.md section 7): mu(I) and phi(I) from
// homogeneous-shear points, nu and the near-yield law from the relaxation lengths ell(Y_b) of
// shear cells, with where each part came from, and the model curves the figures draw.
#pragma once

#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "rheology_fits.hpp"

namespace dem2d {

// One Lees-Edwards run's measured point (reduced).
struct LocalRheologyPoint {
    std::string run;
    double inertialNumber, mu, muError, phi, phiError;
};

// One shear cell's relaxation length at its measured Y_b (already re-expressed with the mu_c in force).
struct EllPoint {
    std::string run;
    double yieldBulk, yieldBulkError, ell, ellError;
};

struct Calibration {
    std::optional<MuOfIFit> mu;
    std::optional<PhiOfIFit> phi;
    std::optional<NuFit> nu;
    std::optional<NearYieldFit> nearYield;
    std::string muSource = "none", nuSource = "none";
    std::vector<std::string> notes;  // what could not be fitted, and why
    // the runs' steadiness (their summary's steady_state): runs left out as not steady, and runs that
    // are not steady but were used on request (dem2d analyze --include-unsteady), each "DIR: why"
    std::vector<std::string> runsLeftOut, unsteadyRunsUsed;
};

// phi(I) = phi_c - a I is fitted on I <= this (it curves down faster beyond: chi2/dof ~ 100 with 0.3)
inline constexpr double c_phiFitMaxI = 0.15;

// mu(I) from >= 4 points, phi(I) from >= 3 points with I <= c_phiFitMaxI; notes otherwise.
void fitLocalRheology(std::span<const LocalRheologyPoint> points, Calibration& cal);

// chi(kappa) = nu kappa from the cells with |Y_b| < 1 (one point fixes nu = chi / kappa), the near-yield
// law from >= 3; each cell's (kappa, chi) point is returned (for the table), bulk cells with
// |Y_b| >= 1 noted and left out.
std::vector<ChiPoint> fitNonlocalCalibration(std::span<const EllPoint> points, Calibration& cal);

// ell(Y) of the linear theory from nu: d sqrt(nu / (1 - |Y|)).
inline double ellOfYield(const NuFit& nu, double y) { return std::sqrt(nu.nu / (1 - std::abs(y))); }

// The model curves: mu(I) and phi(I) on 1e-4 <= I <= 1, ell(Y) by nu and by the near-yield fit on 0 <= Y < 0.99
// (NaN where the calibration lacks the part).
struct CalibrationCurves {
    std::vector<double> inertialNumber, mu, phi;
    std::vector<double> yield, ellFromNu, ellNearYield;
};
CalibrationCurves calibrationCurves(const Calibration& cal);

}  // namespace dem2d
