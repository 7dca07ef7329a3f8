// SimdContactKernel for AVX2 (4 doubles per batch); this file is compiled with -mavx2.
#include "simd_kernel_impl.hpp"

namespace dem2d {
template struct SimdContactKernel<xsimd::avx2, Friction::Off>;
template struct SimdContactKernel<xsimd::avx2, Friction::Coulomb>;
}  // namespace dem2d
