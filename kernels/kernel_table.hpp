// The one table of contact-force kernel variants: name, axes and entry point.
#pragma once

#include <span>
#include <string_view>

#include "core/contact_params.hpp"
#include "core/force_diagnostics.hpp"
#include "core/neighbor_list.hpp"
#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"
#include "variant_axes.hpp"

namespace dem2d {

using ContactForceFunction = void (*)(const ContactParams&, ParticleStore&, PairList&, const PeriodicBox&, double,
                                      ForceDiagnostics&);

struct ContactKernel {
    std::string_view name;  // e.g. "hooke.coulomb.reference"
    Friction friction;
    Backend backend;
    ContactForceFunction compute;
};

std::span<const ContactKernel> contactKernels();

// The variant for these axes; throws std::invalid_argument if none is built.
const ContactKernel& selectKernel(Backend backend, Friction friction);

// Backend by its profile name ("reference"); throws std::invalid_argument.
Backend backendByName(std::string_view name);

}  // namespace dem2d
