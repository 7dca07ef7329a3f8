// A running simulation: grain store, box, neighbour list and the step pipeline
// (kick, drift, rebuild when needed, contact forces, kick, guards).
#pragma once

#include <cstdint>

#include "core/contact_params.hpp"
#include "core/force_diagnostics.hpp"
#include "core/neighbor_list.hpp"
#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"
#include "core/stability_guard.hpp"
#include "kernels/kernel_table.hpp"

namespace dem2d {

struct StepSettings {
    double dt = 0;                   // (reduced, t0)
    double skin = 0.3;               // (reduced, d)
    Backend backend = Backend::Reference;
    GuardLimits guards{0.1, 1e3};
    std::int64_t guardInterval = 50;  // steps between guard checks
};

class Simulation {
public:
    // Builds the neighbour list and the initial forces.
    Simulation(ParticleStore store, const PeriodicBox& box, const ContactParams& contact, const StepSettings& settings);

    // One velocity-Verlet step. Throws InstabilityError when a guard trips.
    void step();
    void run(std::uint64_t steps);

    // Scales the box and every position by (sx, sz) (affine compression or dilation).
    void deformAffinely(double sx, double sz);

    ParticleStore& store() { return store_; }
    const ParticleStore& store() const { return store_; }
    const PeriodicBox& box() const { return box_; }
    NeighborList& neighborList() { return neighbors_; }
    const NeighborList& neighborList() const { return neighbors_; }
    const ContactParams& contact() const { return contact_; }
    const ContactKernel& kernel() const { return *kernel_; }
    const ForceDiagnostics& forces() const { return diagnostics_; }
    double dt() const { return settings_.dt; }
    double time() const { return static_cast<double>(steps_) * settings_.dt; }
    std::uint64_t steps() const { return steps_; }

    // Pressure (P = trace(sigma)/2) from the last force evaluation: contact virial
    // plus kinetic part, over the box area (reduced, P_w).
    double pressure() const;

    // Recomputes the forces from the current state (after the state was changed from outside).
    void refreshForces();

private:
    void computeForces();

    ParticleStore store_;
    PeriodicBox box_;
    ContactParams contact_;
    StepSettings settings_;
    const ContactKernel* kernel_;
    NeighborList neighbors_;
    ForceDiagnostics diagnostics_;
    std::uint64_t steps_ = 0;
};

}  // namespace dem2d
