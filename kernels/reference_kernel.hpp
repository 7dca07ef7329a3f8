// The scalar reference contact-force kernel: the plainest loop over the pair list, the oracle.
#pragma once

#include "core/contact_params.hpp"
#include "core/force_diagnostics.hpp"
#include "core/neighbor_list.hpp"
#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"
#include "pair_range.hpp"
#include "variant_axes.hpp"

namespace dem2d {

// Adds the contact force and torque of every pair of the range, in list order, to
// the store's accumulators (which the caller zeroes) and updates the pairs'
// tangential springs.
template <Friction friction>
void referenceContactForces(const ContactParams& params, ParticleStore& store, PairList& pairs,
                            const PeriodicBox& box, double dt, PairRange range, ForceDiagnostics& diagnostics);

extern template void referenceContactForces<Friction::Off>(const ContactParams&, ParticleStore&, PairList&,
                                                            const PeriodicBox&, double, PairRange, ForceDiagnostics&);
extern template void referenceContactForces<Friction::Coulomb>(const ContactParams&, ParticleStore&, PairList&,
                                                                const PeriodicBox&, double, PairRange,
                                                                ForceDiagnostics&);

}  // namespace dem2d
