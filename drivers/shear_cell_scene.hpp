// The paper's shear cell (Fig. 1a): two rough walls of glued grains, pressure-controlled along z,
// grains inserted between them; the body-force bands and their yield-parameter controller.
#pragma once

#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"
#include "core/random.hpp"
#include "run_profile.hpp"
#include "simulation.hpp"

namespace dem2d {

struct ShearCellScene {
    ParticleStore store;
    PeriodicBox box;
    WallPair walls;
    BodyForceBands bands;
    std::size_t freeGrains = 0;
};

// Walls: rows of grains of the scene's size distribution spanning shear_cell.lx,
// the bottom at z = 0, the top above a random insertion at insert_fraction of
// N = fill_fraction * L_x * gap / <grain area> grains (gap = 2 Delta + 2 (H_b + H_m)).
// Each wall is loaded by P_w L_x toward the grains and driven along x.
ShearCellScene buildShearCell(const RunProfile& profile, Random& random);

// Sets the body forces from the measured wall shear stress: P_b = tau / (mu_c Y_b)
// and the line force (tau_b - tau_m) L_x with tau_m = Y_m mu_c P_b, tau averaged
// over controller_time; frozen at the end of the transient.
class YieldController {
public:
    YieldController() = default;
    YieldController(const ShearCellSettings& cell, double wallPressure);

    // One step of the running average and the resulting bands (unless frozen).
    void update(double wallShearStress, double dt, BodyForceBands& bands);
    void freeze() { frozen_ = true; }
    bool frozen() const { return frozen_; }
    double averagedShearStress() const { return tauAverage_; }
    double bulkPressure() const { return bulkPressure_; }

    // The target bands for the current average (used by update; also after restart).
    void applyTo(BodyForceBands& bands) const;

private:
    ShearCellSettings cell_;
    double wallPressure_ = 1;
    double tauAverage_ = 0;
    double bulkPressure_ = 1;
    bool frozen_ = false;
};

}  // namespace dem2d
