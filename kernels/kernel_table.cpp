// Kernel variant table (no self-registration: every variant is listed here) and run-time selection.
#include "kernel_table.hpp"

#include <array>
#include <stdexcept>
#include <string>

#include <xsimd/xsimd.hpp>

#include "kernel_choice.hpp"
#include "reference_kernel.hpp"
#include "simd_kernel.hpp"

namespace dem2d {

// explicit instantiations live in simd_kernel_avx2.cpp and simd_kernel_avx512.cpp
extern template struct SimdContactKernel<xsimd::avx2, Friction::Off, Precision::Double>;
extern template struct SimdContactKernel<xsimd::avx2, Friction::Coulomb, Precision::Double>;
extern template struct SimdContactKernel<xsimd::avx2, Friction::Off, Precision::Mixed>;
extern template struct SimdContactKernel<xsimd::avx2, Friction::Coulomb, Precision::Mixed>;
extern template struct SimdContactKernel<xsimd::avx2, Friction::Off, Precision::Float>;
extern template struct SimdContactKernel<xsimd::avx2, Friction::Coulomb, Precision::Float>;
extern template struct SimdContactKernel<xsimd::avx512f, Friction::Off, Precision::Double>;
extern template struct SimdContactKernel<xsimd::avx512f, Friction::Coulomb, Precision::Double>;
extern template struct SimdContactKernel<xsimd::avx512f, Friction::Off, Precision::Mixed>;
extern template struct SimdContactKernel<xsimd::avx512f, Friction::Coulomb, Precision::Mixed>;
extern template struct SimdContactKernel<xsimd::avx512f, Friction::Off, Precision::Float>;
extern template struct SimdContactKernel<xsimd::avx512f, Friction::Coulomb, Precision::Float>;

namespace {

// Double-precision SIMD names carry no suffix (they are the default and keep the benchmark
// history); the mixed and float variants end in ".mixed" and ".float".
const std::array<ContactKernel, 14> c_kernels{{
    {"hooke.frictionless.reference", Friction::Off, Backend::Reference, SimdArch::None, Precision::Double,
     &referenceContactForces<Friction::Off>},
    {"hooke.coulomb.reference", Friction::Coulomb, Backend::Reference, SimdArch::None, Precision::Double,
     &referenceContactForces<Friction::Coulomb>},
    {"hooke.frictionless.simd-avx2", Friction::Off, Backend::Simd, SimdArch::Avx2, Precision::Double,
     &SimdContactKernel<xsimd::avx2, Friction::Off, Precision::Double>::compute},
    {"hooke.coulomb.simd-avx2", Friction::Coulomb, Backend::Simd, SimdArch::Avx2, Precision::Double,
     &SimdContactKernel<xsimd::avx2, Friction::Coulomb, Precision::Double>::compute},
    {"hooke.frictionless.simd-avx2.mixed", Friction::Off, Backend::Simd, SimdArch::Avx2, Precision::Mixed,
     &SimdContactKernel<xsimd::avx2, Friction::Off, Precision::Mixed>::compute},
    {"hooke.coulomb.simd-avx2.mixed", Friction::Coulomb, Backend::Simd, SimdArch::Avx2, Precision::Mixed,
     &SimdContactKernel<xsimd::avx2, Friction::Coulomb, Precision::Mixed>::compute},
    {"hooke.frictionless.simd-avx2.float", Friction::Off, Backend::Simd, SimdArch::Avx2, Precision::Float,
     &SimdContactKernel<xsimd::avx2, Friction::Off, Precision::Float>::compute},
    {"hooke.coulomb.simd-avx2.float", Friction::Coulomb, Backend::Simd, SimdArch::Avx2, Precision::Float,
     &SimdContactKernel<xsimd::avx2, Friction::Coulomb, Precision::Float>::compute},
    {"hooke.frictionless.simd-avx512", Friction::Off, Backend::Simd, SimdArch::Avx512, Precision::Double,
     &SimdContactKernel<xsimd::avx512f, Friction::Off, Precision::Double>::compute},
    {"hooke.coulomb.simd-avx512", Friction::Coulomb, Backend::Simd, SimdArch::Avx512, Precision::Double,
     &SimdContactKernel<xsimd::avx512f, Friction::Coulomb, Precision::Double>::compute},
    {"hooke.frictionless.simd-avx512.mixed", Friction::Off, Backend::Simd, SimdArch::Avx512, Precision::Mixed,
     &SimdContactKernel<xsimd::avx512f, Friction::Off, Precision::Mixed>::compute},
    {"hooke.coulomb.simd-avx512.mixed", Friction::Coulomb, Backend::Simd, SimdArch::Avx512, Precision::Mixed,
     &SimdContactKernel<xsimd::avx512f, Friction::Coulomb, Precision::Mixed>::compute},
    {"hooke.frictionless.simd-avx512.float", Friction::Off, Backend::Simd, SimdArch::Avx512, Precision::Float,
     &SimdContactKernel<xsimd::avx512f, Friction::Off, Precision::Float>::compute},
    {"hooke.coulomb.simd-avx512.float", Friction::Coulomb, Backend::Simd, SimdArch::Avx512, Precision::Float,
     &SimdContactKernel<xsimd::avx512f, Friction::Coulomb, Precision::Float>::compute},
}};

}  // namespace

std::span<const ContactKernel> contactKernels() { return c_kernels; }

bool runsHere(const ContactKernel& kernel) {
    // every instruction-set flag its translation unit is compiled with (kernels/CMakeLists.txt)
    switch (kernel.arch) {
        case SimdArch::None: return true;
        case SimdArch::Avx2: return __builtin_cpu_supports("avx2");
        case SimdArch::Avx512:
            return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
                   __builtin_cpu_supports("avx512cd") && __builtin_cpu_supports("avx512bw") &&
                   __builtin_cpu_supports("avx512vl");
    }
    return false;
}

const ContactKernel& selectKernel(Backend backend, Friction friction, Precision precision) {
    if (backend == Backend::Reference && precision != Precision::Double)
        throw std::invalid_argument("the reference kernel is double precision only: use kernel = \"simd\" for "
                                    "precision = \"" + std::string(precisionName(precision)) + "\"");
    if (backend == Backend::Simd) return fastestSimdKernel(friction, precision);
    const ContactKernel* best = nullptr;
    for (const auto& k : c_kernels)
        if (k.backend == backend && k.friction == friction && k.precision == precision && runsHere(k)) best = &k;
    if (!best) throw std::invalid_argument("no contact kernel built for the requested backend and friction");
    return *best;
}

const ContactKernel& kernelByName(std::string_view name) {
    std::string names;
    for (const auto& k : c_kernels) {
        if (k.name == name) return k;
        names += std::string(names.empty() ? "" : ", ") + std::string(k.name);
    }
    throw std::invalid_argument("unknown kernel '" + std::string(name) + "' (built: " + names + ")");
}

Precision precisionByName(std::string_view name) {
    if (name == "double") return Precision::Double;
    if (name == "mixed") return Precision::Mixed;
    if (name == "float") return Precision::Float;
    throw std::invalid_argument("unknown precision '" + std::string(name) + "' (available: double, mixed, float)");
}

std::string_view precisionName(Precision precision) {
    switch (precision) {
        case Precision::Double: return "double";
        case Precision::Mixed: return "mixed";
        case Precision::Float: return "float";
    }
    return "?";
}

Backend backendByName(std::string_view name) {
    if (name == "reference") return Backend::Reference;
    if (name == "simd") return Backend::Simd;
    throw std::invalid_argument("unknown kernel backend '" + std::string(name) + "' (available: reference, simd)");
}

}  // namespace dem2d
