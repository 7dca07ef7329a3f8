// SimdContactKernel for AVX512 (8 doubles per batch); this file is compiled with the AVX-512 flags.
// Float lanes of the mixed and float variants match the double lanes (half-width float batches).
#include "simd_kernel_impl.hpp"

namespace dem2d {
#define DEM2D_INSTANTIATE(Arch, law, friction, precision) template struct SimdContactKernel<Arch, law, friction, precision>;
DEM2D_SIMD_VARIANTS(DEM2D_INSTANTIATE, xsimd::avx512f)
#undef DEM2D_INSTANTIATE
}  // namespace dem2d
