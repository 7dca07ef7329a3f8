// The one table of contact-force kernel variants: name, axes, architecture and entry point.
#pragma once

#include <span>
#include <string>
#include <string_view>

#include "core/contact_params.hpp"
#include "core/force_diagnostics.hpp"
#include "core/neighbor_list.hpp"
#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"
#include "pair_range.hpp"
#include "variant_axes.hpp"

namespace dem2d {

using ContactForceFunction = void (*)(const ContactParams&, ParticleStore&, PairList&, const PeriodicBox&, double,
                                      PairRange, ForceDiagnostics&);

struct ContactKernel {
    std::string_view name;  // e.g. "hooke.coulomb.simd-avx512", "hertz.frictionless.reference"
    ContactLaw law;
    Friction friction;
    Backend backend;
    SimdArch arch;
    Precision precision;
    ContactForceFunction compute;
    // Whether calls may be split into ranges within one colour and run
    // concurrently (SIMD variants); the reference runs on the whole list in order.
    bool colourParallel() const { return backend == Backend::Simd; }
};

// Every variant built into this program.
std::span<const ContactKernel> contactKernels();

// Whether this CPU can run the variant.
bool runsHere(const ContactKernel& kernel);

// The variant for these axes (for Simd, the fastest this CPU runs, measured once per process:
// kernel_choice.hpp); throws std::invalid_argument if none is usable (the reference is double only).
const ContactKernel& selectKernel(Backend backend, Friction friction, Precision precision = Precision::Double,
                                  ContactLaw law = ContactLaw::Hooke);

// A variant by its name; throws std::invalid_argument listing the names.
const ContactKernel& kernelByName(std::string_view name);

// Backend by its profile name ("reference", "simd"); throws std::invalid_argument.
Backend backendByName(std::string_view name);

// Precision by its profile name ("double", "mixed", "float"); throws std::invalid_argument.
Precision precisionByName(std::string_view name);
std::string_view precisionName(Precision precision);

}  // namespace dem2d
