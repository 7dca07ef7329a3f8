// Kernel variant table (no self-registration: every variant is listed here).
#include "kernel_table.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include "reference_kernel.hpp"

namespace dem2d {

namespace {

const std::array<ContactKernel, 2> c_kernels{{
    {"hooke.frictionless.reference", Friction::Off, Backend::Reference, &referenceContactForces<Friction::Off>},
    {"hooke.coulomb.reference", Friction::Coulomb, Backend::Reference, &referenceContactForces<Friction::Coulomb>},
}};

}  // namespace

std::span<const ContactKernel> contactKernels() { return c_kernels; }

const ContactKernel& selectKernel(Backend backend, Friction friction) {
    for (const auto& k : c_kernels)
        if (k.backend == backend && k.friction == friction) return k;
    throw std::invalid_argument("no contact kernel built for the requested backend and friction");
}

Backend backendByName(std::string_view name) {
    if (name == "reference") return Backend::Reference;
    throw std::invalid_argument("unknown kernel backend '" + std::string(name) + "' (available: reference)");
}

}  // namespace dem2d
