// The yield-parameter controller.
#include "yield_controller.hpp"

#include <algorithm>

namespace dem2d {

YieldController::YieldController(const ShearCellSettings& cell, double wallPressure)
    : cell_(cell), wallPressure_(wallPressure) {
    // start where the bands exert nothing: P_b = P_w
    tauAverage_ = cell.muC * cell.yieldBulk * wallPressure;
    bulkPressure_ = wallPressure;
}

YieldController::YieldController(const ShearCellSettings& cell, double wallPressure, double shearStressAverage)
    : cell_(cell), wallPressure_(wallPressure), tauAverage_(shearStressAverage) {
    bulkPressure_ = std::max(0.0, tauAverage_) / (cell.muC * cell.yieldBulk);
}

void YieldController::applyTo(BodyForceBands& bands) const {
    const double lx = cell_.lx;
    bands.layerForce = (bulkPressure_ - wallPressure_) * lx;
    const double tauBand = cell_.yieldBand * cell_.muC * bulkPressure_;
    bands.lineForce = bands.lines ? (tauAverage_ - tauBand) * lx : 0.0;
}

void YieldController::update(double wallShearStress, double dt, BodyForceBands& bands) {
    const double averaging = frozen_ ? cell_.measurementControllerTime : cell_.controllerTime;
    if (averaging > 0) {
        tauAverage_ += (wallShearStress - tauAverage_) * std::min(1.0, dt / averaging);
        bulkPressure_ = std::max(0.0, tauAverage_) / (cell_.muC * cell_.yieldBulk);
    }
    applyTo(bands);
}

}  // namespace dem2d
