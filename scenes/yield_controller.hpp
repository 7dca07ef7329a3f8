// The shear cell's yield-parameter controller: body forces set from the measured wall shear stress.
#pragma once

#include "engine/body_force_bands.hpp"
#include "run_profile.hpp"

namespace dem2d {

// Sets the body forces from the running average of the wall shear stress tau:
// P_b = tau / (mu_c Y_b) and the line force (tau - tau_m) L_x with tau_m = Y_m mu_c P_b;
// the average is exponential over controller_time. At the end of the transient it freezes, or,
// with measurement_controller_time > 0, goes on averaging over that (longer) time: a frozen force
// is an absolute force, and a wall shear stress still drifting during the measurement then moves
// Y_b and Y_m off their targets.
class YieldController {
public:
    YieldController() = default;
    // Starts where the bands exert nothing (P_b = P_w), or from a carried average of tau.
    YieldController(const ShearCellSettings& cell, double wallPressure);
    YieldController(const ShearCellSettings& cell, double wallPressure, double shearStressAverage);

    // One step of the running average (over controller_time, or after freeze() over
    // measurement_controller_time, none when that is 0) and the resulting bands.
    void update(double wallShearStress, double dt, BodyForceBands& bands);
    void freeze() { frozen_ = true; }
    bool frozen() const { return frozen_; }
    // Whether update() can move anything: in the transient, or after it with a measurement time.
    bool acting() const { return !frozen_ || cell_.measurementControllerTime > 0; }
    double averagedShearStress() const { return tauAverage_; }
    double bulkPressure() const { return bulkPressure_; }

    // The target bands for the current average (used by update; also after restart).
    void applyTo(BodyForceBands& bands) const;

    // The exact state, for checkpoints.
    struct State {
        double tauAverage, bulkPressure;
        bool frozen;
    };
    State state() const { return {tauAverage_, bulkPressure_, frozen_}; }
    template <class V>
    friend void visitFields(V& v, State& s) {  // its saved fields (io/saved_fields.hpp)
        v("tau_average", s.tauAverage);
        v("bulk_pressure", s.bulkPressure);
        v("frozen", s.frozen);
    }
    void restore(const State& s) { tauAverage_ = s.tauAverage, bulkPressure_ = s.bulkPressure, frozen_ = s.frozen; }

private:
    ShearCellSettings cell_;
    double wallPressure_ = 1;
    double tauAverage_ = 0;
    double bulkPressure_ = 1;
    bool frozen_ = false;
};

}  // namespace dem2d
