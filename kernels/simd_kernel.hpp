// SIMD contact-force kernel: batches of pairs of one colour, gathered from the SoA store, the
// contact law evaluated on xsimd batches, forces scattered without conflicts.
#pragma once

#include "core/contact_params.hpp"
#include "core/force_diagnostics.hpp"
#include "core/neighbor_list.hpp"
#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"
#include "pair_range.hpp"
#include "variant_axes.hpp"

namespace dem2d {

// Defined in simd_kernel_impl.hpp, instantiated once per architecture in
// simd_kernel_<arch>.cpp (each compiled with that architecture's flags).
template <class Arch, ContactLaw law, Friction friction, Precision precision>
struct SimdContactKernel {
    // Adds the forces of pairs [range) (one colour) to the store and updates their springs.
    static void compute(const ContactParams& params, ParticleStore& store, PairList& pairs, const PeriodicBox& box,
                        double dt, PairRange range, ForceDiagnostics& diagnostics);
};

// Every (law, friction, precision) point of one architecture: X(Arch, law, friction, precision)
// for each, so that the instantiations (simd_kernel_<arch>.cpp) and the table (kernel_table.cpp)
// come from one list.
#define DEM2D_SIMD_VARIANTS(X, Arch)                                              \
    X(Arch, ContactLaw::Hooke, Friction::Off, Precision::Double)                  \
    X(Arch, ContactLaw::Hooke, Friction::Coulomb, Precision::Double)              \
    X(Arch, ContactLaw::Hooke, Friction::Off, Precision::Mixed)                   \
    X(Arch, ContactLaw::Hooke, Friction::Coulomb, Precision::Mixed)               \
    X(Arch, ContactLaw::Hooke, Friction::Off, Precision::Float)                   \
    X(Arch, ContactLaw::Hooke, Friction::Coulomb, Precision::Float)               \
    X(Arch, ContactLaw::Hertz, Friction::Off, Precision::Double)                  \
    X(Arch, ContactLaw::Hertz, Friction::Coulomb, Precision::Double)              \
    X(Arch, ContactLaw::Hertz, Friction::Off, Precision::Mixed)                   \
    X(Arch, ContactLaw::Hertz, Friction::Coulomb, Precision::Mixed)               \
    X(Arch, ContactLaw::Hertz, Friction::Off, Precision::Float)                   \
    X(Arch, ContactLaw::Hertz, Friction::Coulomb, Precision::Float)

}  // namespace dem2d
