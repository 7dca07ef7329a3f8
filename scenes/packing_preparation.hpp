// Preparing a periodic packing: grains inserted without overlap, compressed to a target pressure
// and relaxed; periodic tiling of a packing.
#pragma once

#include <functional>

#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"
#include "core/random.hpp"
#include "run_profile.hpp"
#include "engine/simulation.hpp"

namespace dem2d {

// Random sequential insertion of scene.grains disks (diameters uniform in
// [diameter_min, diameter_max]) into the box, at rest, with no overlap. Where a seed's draw jams
// before every grain is in, the box (and the grains in it) is stretched by 5 % and the insertion
// goes on: it cannot fail at any density a profile may ask. *enlargements counts the stretches.
ParticleStore insertRandomGrains(const PackingSceneSettings& scene, PeriodicBox& box, Random& random,
                                 int* enlargements = nullptr);

struct PreparationReport {
    double time = 0;            // simulated preparation time (reduced, t0)
    std::uint64_t steps = 0;
    double pressure = 0;        // at the end (reduced, P_w)
    double packingFraction = 0;
    double kineticEnergyPerGrain = 0;  // (reduced, P_w d^2)
    bool converged = false;
};

// Servo-controls the box size (isotropic affine strain rate, at most
// max_strain_rate) until the pressure is within the tolerance of the target and
// the kinetic energy per grain is below its threshold, or max_time passes.
// progress(fractionOfMaxTime) is called now and then.
PreparationReport compressToPressure(Simulation& sim, double pressure, const PreparationSettings& settings,
                                     const std::function<void(double)>& progress = {});

// Copies of the store side by side, nx along x and nz along z (box grows to match).
ParticleStore tilePeriodically(const ParticleStore& store, PeriodicBox& box, int nx, int nz);

}  // namespace dem2d
