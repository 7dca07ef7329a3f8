// SimdContactKernel for AVX-512 (8 doubles per batch); this file is compiled with -mavx512f -mavx512dq.
#include "simd_kernel_impl.hpp"

namespace dem2d {
template struct SimdContactKernel<xsimd::avx512f, Friction::Off>;
template struct SimdContactKernel<xsimd::avx512f, Friction::Coulomb>;
}  // namespace dem2d
