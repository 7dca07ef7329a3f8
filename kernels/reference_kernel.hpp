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
template <ContactLaw law, Friction friction>
void referenceContactForces(const ContactParams& params, ParticleStore& store, PairList& pairs,
                            const PeriodicBox& box, double dt, PairRange range, ForceDiagnostics& diagnostics);

// The reference's (law, friction) points: X(law, friction) for each (declared here, instantiated in
// reference_kernel.cpp, listed in kernel_table.cpp).
#define DEM2D_REFERENCE_VARIANTS(X)              \
    X(ContactLaw::Hooke, Friction::Off)          \
    X(ContactLaw::Hooke, Friction::Coulomb)      \
    X(ContactLaw::Hertz, Friction::Off)          \
    X(ContactLaw::Hertz, Friction::Coulomb)

#define DEM2D_REFERENCE_DECLARE(law, friction)                                                                 \
    extern template void referenceContactForces<law, friction>(const ContactParams&, ParticleStore&, PairList&, \
                                                                const PeriodicBox&, double, PairRange, ForceDiagnostics&);
DEM2D_REFERENCE_VARIANTS(DEM2D_REFERENCE_DECLARE)
#undef DEM2D_REFERENCE_DECLARE

}  // namespace dem2d
