// Turns the simulation state into the samples the slab profiles accumulate: per-contact forces
// along branch vectors, and the body force on each loaded grain.
#pragma once

#include <vector>

#include "analysis/slab_profiles.hpp"
#include "core/observables.hpp"
#include "engine/simulation.hpp"

namespace dem2d {

// The force of every touching pair as the kernel applied it at the last step
// (the contact law re-evaluated with the stored spring and no spring update); returns the list's
// overlap statistics, bit for bit contactOverlaps', from the same pass.
OverlapStatistics sampleContacts(const Simulation& sim, std::vector<ContactSample>& out);

// The body force on every grain of every band at the last step.
void sampleBodyForces(const Simulation& sim, std::vector<BodyForceSample>& out);

}  // namespace dem2d
