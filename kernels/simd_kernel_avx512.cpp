// SimdContactKernel for AVX512 (8 doubles per batch); this file is compiled with the AVX-512 flags.
// Float lanes of the mixed and float variants match the double lanes (half-width float batches).
#include "simd_kernel_impl.hpp"

namespace dem2d {
template struct SimdContactKernel<xsimd::avx512f, Friction::Off, Precision::Double>;
template struct SimdContactKernel<xsimd::avx512f, Friction::Coulomb, Precision::Double>;
template struct SimdContactKernel<xsimd::avx512f, Friction::Off, Precision::Mixed>;
template struct SimdContactKernel<xsimd::avx512f, Friction::Coulomb, Precision::Mixed>;
template struct SimdContactKernel<xsimd::avx512f, Friction::Off, Precision::Float>;
template struct SimdContactKernel<xsimd::avx512f, Friction::Coulomb, Precision::Float>;
}  // namespace dem2d
