// SimdContactKernel for AVX2 (4 doubles per batch); this file is compiled with -mavx2.
// Float lanes of the mixed and float variants match the double lanes (half-width float batches).
#include "simd_kernel_impl.hpp"

namespace dem2d {
template struct SimdContactKernel<xsimd::avx2, Friction::Off, Precision::Double>;
template struct SimdContactKernel<xsimd::avx2, Friction::Coulomb, Precision::Double>;
template struct SimdContactKernel<xsimd::avx2, Friction::Off, Precision::Mixed>;
template struct SimdContactKernel<xsimd::avx2, Friction::Coulomb, Precision::Mixed>;
template struct SimdContactKernel<xsimd::avx2, Friction::Off, Precision::Float>;
template struct SimdContactKernel<xsimd::avx2, Friction::Coulomb, Precision::Float>;
}  // namespace dem2d
