// Where runs stop being trustworthy, from the measured stability map
// (scripts/stability_map.py -> docs/results/stability/): the profile loader warns about a
// setting outside the map's stable region, naming the map's numbers. The hard time-step bound
// (n_c below half the velocity-Verlet critical step) is a refusal in the loader itself; the
// map found every n_c at or above it stable for e in [0.01, 1] and f in [0, 10].
#pragma once

#include <string>
#include <vector>

#include "scenes/run_profile.hpp"

namespace dem2d {

// The map's numbers (default guards, 400-grain Lees-Edwards cells started from a packing
// relaxed at k_n/P = 1e4, 20 t0 or strain 2 each).
struct StabilityMap {
    // the overlap guard stopped every cell at or below this stiffness, at every I tested (0.01 ... 1)
    static constexpr double c_stiffnessAlwaysStopped = 30;
    // ... and, up to each stiffness, the cells from this inertial number on
    struct StiffnessLimit {
        double stiffness;  // k_n / P at or below which ...
        double inertial;   // ... runs at I >= this were stopped by the overlap guard
    };
    static constexpr StiffnessLimit c_stiffnessLimits[] = {{100, 0.3}, {1000, 1.0}};
    // the rigid limit the model is meant for (PHYSICS.md)
    static constexpr double c_rigidStiffness = 1e3;
    // from a static packing at I >= 0.3 the height servo of issue 21 (its gain sized for an elastic
    // packing, the collisional one is far softer) takes ~11 t0 to dilate it (phi 0.81 -> 0.71):
    // a run without 20 t0 of transient averaged 1.3 to 4.5 P_w (map of 2026-12-17)
    static constexpr double c_fastInertial = 0.3;
    static constexpr double c_fastServoTime = 20;
};

// The warnings a profile earns from the map (empty when it is inside the stable region).
std::vector<std::string> stabilityWarnings(const RunProfile& profile);

}  // namespace dem2d
