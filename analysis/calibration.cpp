// The cross-run calibration.
#include "calibration.hpp"

#include <cmath>
#include <limits>

#include <cstdio>
#include <string>

namespace dem2d {

namespace {

std::string number(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%.4g", v);
    return text;
}

}  // namespace

void fitLocalRheology(std::span<const LocalRheologyPoint> points, Calibration& cal) {
    std::vector<double> i, mu, muErr, iSlow, phiSlow, phiSlowErr;
    for (const LocalRheologyPoint& p : points) {
        i.push_back(p.inertialNumber), mu.push_back(p.mu), muErr.push_back(p.muError);
        if (p.inertialNumber <= c_phiFitMaxI)
            iSlow.push_back(p.inertialNumber), phiSlow.push_back(p.phi), phiSlowErr.push_back(p.phiError);
    }
    if (i.empty()) return;
    if (i.size() >= 4) {
        cal.mu = fitMuOfI({i, mu, muErr});
        cal.muSource = "fit of " + std::to_string(i.size()) + " Lees-Edwards runs";
    } else {
        cal.notes.push_back("mu(I): " + std::to_string(i.size()) + " Lees-Edwards run(s), the 3-parameter fit needs at least 4");
    }
    // phi(I) is linear only in the slow regime: fitted there (PHYSICS.md section 7's form)
    if (iSlow.size() >= 3) cal.phi = fitPhiOfI({iSlow, phiSlow, phiSlowErr});
    else
        cal.notes.push_back("phi(I): " + std::to_string(iSlow.size()) + " Lees-Edwards run(s) with I <= " +
                            number(c_phiFitMaxI) + ", the fit needs at least 3");
}

std::vector<ChiPoint> fitNonlocalCalibration(std::span<const EllPoint> points, Calibration& cal) {
    std::vector<ChiPoint> chi;
    std::vector<double> y, ell, ellErr;
    for (const EllPoint& p : points) {
        if (!(std::abs(p.yieldBulk) < 1)) {
            cal.notes.push_back(p.run + ": |Y_b| = " + number(p.yieldBulk) + " >= 1, not a creeping bulk: left out");
            chi.push_back({std::nan(""), std::nan(""), std::nan(""), std::nan("")});
            continue;
        }
        chi.push_back(chiPointFromEll(p.ell, p.ellError, p.yieldBulk, p.yieldBulkError));
        y.push_back(p.yieldBulk), ell.push_back(p.ell), ellErr.push_back(p.ellError);
    }
    std::vector<ChiPoint> used;
    for (const ChiPoint& c : chi)
        if (std::isfinite(c.kappa)) used.push_back(c);
    if (used.size() >= 2) {
        cal.nu = fitNuFromChi(used, 1.0);
        cal.nuSource = "chi(kappa) fit of " + std::to_string(used.size()) + " shear cells";
    } else if (used.size() == 1) {
        // one point fixes nu = chi / kappa; its error from the point's
        const ChiPoint& c = used[0];
        NuFit one;
        one.nu = c.chi / c.kappa;
        one.nuError = one.nu * std::hypot(c.chiError / c.chi, c.kappaError / c.kappa);
        one.quality = {0.0, 1};
        cal.nu = one;
        cal.nuSource = "one shear cell (nu = chi / kappa)";
    }
    if (y.size() >= 3) cal.nearYield = fitNearYieldLaw({y, ell, ellErr});
    else if (!points.empty())
        cal.notes.push_back("near-yield law: " + std::to_string(y.size()) + " shear cell(s), the fit needs at least 3");
    return chi;
}

CalibrationCurves calibrationCurves(const Calibration& cal) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    CalibrationCurves c;
    for (int k = 0; k <= 60; ++k) {
        const double i = 1e-4 * std::pow(10.0, k / 15.0);  // 1e-4 .. 1
        c.inertialNumber.push_back(i);
        c.mu.push_back(cal.mu ? (*cal.mu)(i) : nan);
        c.phi.push_back(cal.phi ? (*cal.phi)(i) : nan);
    }
    for (int k = 0; k <= 98; ++k) {
        const double y = 0.01 * k;
        c.yield.push_back(y);
        c.ellFromNu.push_back(cal.nu ? ellOfYield(*cal.nu, y) : nan);
        c.ellNearYield.push_back(cal.nearYield ? cal.nearYield->amplitude * std::pow(1 - y, -cal.nearYield->exponent) : nan);
    }
    return c;
}

}  // namespace dem2d
