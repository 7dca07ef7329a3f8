// Kernel variant table (no self-registration: every variant is listed here) and run-time selection.
#include "kernel_table.hpp"

#include <deque>
#include <type_traits>
#include <vector>
#include <stdexcept>
#include <string>

#include <xsimd/xsimd.hpp>

#include "kernel_choice.hpp"
#include "reference_kernel.hpp"
#include "simd_kernel.hpp"

namespace dem2d {

// explicit instantiations live in simd_kernel_avx2.cpp and simd_kernel_avx512.cpp
#define DEM2D_DECLARE(Arch, law, friction, precision) extern template struct SimdContactKernel<Arch, law, friction, precision>;
DEM2D_SIMD_VARIANTS(DEM2D_DECLARE, xsimd::avx2)
DEM2D_SIMD_VARIANTS(DEM2D_DECLARE, xsimd::avx512f)
#undef DEM2D_DECLARE

namespace {

template <class Arch>
constexpr SimdArch c_archOf = std::is_same_v<Arch, xsimd::avx2> ? SimdArch::Avx2 : SimdArch::Avx512;

// "<law>.<friction>.<backend>[.<precision>]": double-precision SIMD names carry no suffix (they are
// the default and keep the benchmark history); the mixed and float variants end in ".mixed" and ".float".
std::string variantName(ContactLaw law, Friction friction, SimdArch arch, Precision precision) {
    std::string name = law == ContactLaw::Hertz ? "hertz" : "hooke";
    name += friction == Friction::Coulomb ? ".coulomb" : ".frictionless";
    name += arch == SimdArch::None ? ".reference" : arch == SimdArch::Avx2 ? ".simd-avx2" : ".simd-avx512";
    if (precision != Precision::Double) name.append(".").append(precisionName(precision));  // (GCC 12: -Wrestrict on "." + string)
    return name;
}

// Every variant built into this program, in one list: DEM2D_REFERENCE_VARIANTS, then each
// architecture's DEM2D_SIMD_VARIANTS. The names live as long as the table.
struct KernelTable {
    std::deque<std::string> names;
    std::vector<ContactKernel> kernels;

    void add(ContactLaw law, Friction friction, Backend backend, SimdArch arch, Precision precision,
             ContactForceFunction compute) {
        names.push_back(variantName(law, friction, arch, precision));
        kernels.push_back({names.back(), law, friction, backend, arch, precision, compute});
    }

    KernelTable() {
#define DEM2D_ADD_REFERENCE(law, friction) \
    add(law, friction, Backend::Reference, SimdArch::None, Precision::Double, &referenceContactForces<law, friction>);
        DEM2D_REFERENCE_VARIANTS(DEM2D_ADD_REFERENCE)
#undef DEM2D_ADD_REFERENCE
#define DEM2D_ADD(Arch, law, friction, precision) \
    add(law, friction, Backend::Simd, c_archOf<Arch>, precision, &SimdContactKernel<Arch, law, friction, precision>::compute);
        DEM2D_SIMD_VARIANTS(DEM2D_ADD, xsimd::avx2)
        DEM2D_SIMD_VARIANTS(DEM2D_ADD, xsimd::avx512f)
#undef DEM2D_ADD
    }
};

const std::vector<ContactKernel>& table() {
    static const KernelTable t;
    return t.kernels;
}

}  // namespace

std::span<const ContactKernel> contactKernels() { return table(); }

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

const ContactKernel& selectKernel(Backend backend, Friction friction, Precision precision, ContactLaw law) {
    if (backend == Backend::Reference && precision != Precision::Double)
        throw std::invalid_argument("the reference kernel is double precision only: use kernel = \"simd\" for "
                                    "precision = \"" + std::string(precisionName(precision)) + "\"");
    if (backend == Backend::Simd) return fastestSimdKernel(law, friction, precision);
    const ContactKernel* best = nullptr;
    for (const auto& k : table())
        if (k.backend == backend && k.law == law && k.friction == friction && k.precision == precision && runsHere(k))
            best = &k;
    if (!best) throw std::invalid_argument("no contact kernel built for the requested backend and friction");
    return *best;
}

const ContactKernel& kernelByName(std::string_view name) {
    std::string names;
    for (const auto& k : table()) {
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
