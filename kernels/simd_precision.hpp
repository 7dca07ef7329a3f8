// Float batches with as many lanes as a double batch, and the conversions between them,
// for the mixed- and float-precision SIMD kernels.
//
// Include only from a translation unit compiled for the architecture it uses: the
// conversions are intrinsics of that instruction set; like the law, they live in the
// translation unit's DEM2D_KERNEL_ARCH namespace. Each float batch type is used by one
// translation unit only (sse4_2 floats by the AVX2 one, avx2 floats by the AVX-512 one).
#pragma once

#include <immintrin.h>

#include <xsimd/xsimd.hpp>

#include "contact_law.hpp"  // DEM2D_KERNEL_ARCH

namespace dem2d::simd_detail {
inline namespace DEM2D_KERNEL_ARCH {

template <class Arch>
struct NarrowArch;  // the architecture whose float batch has the lanes of batch<double, Arch>

#if defined(__AVX2__)
template <>
struct NarrowArch<xsimd::avx2> {
    using type = xsimd::sse4_2;
};
inline xsimd::batch<float, xsimd::sse4_2> narrow(const xsimd::batch<double, xsimd::avx2>& v) {
    return _mm256_cvtpd_ps(v);
}
inline xsimd::batch<double, xsimd::avx2> widen(const xsimd::batch<float, xsimd::sse4_2>& v) {
    return _mm256_cvtps_pd(v);
}
#endif

#if defined(__AVX512F__)
template <>
struct NarrowArch<xsimd::avx512f> {
    using type = xsimd::avx2;
};
inline xsimd::batch<float, xsimd::avx2> narrow(const xsimd::batch<double, xsimd::avx512f>& v) {
    return _mm512_cvtpd_ps(v);
}
inline xsimd::batch<double, xsimd::avx512f> widen(const xsimd::batch<float, xsimd::avx2>& v) {
    return _mm512_cvtps_pd(v);
}
#endif

template <class Arch>
using NarrowBatch = xsimd::batch<float, typename NarrowArch<Arch>::type>;

// A double-batch mask as the float-batch mask of the same lanes.
template <class Arch>
inline auto narrowMask(const xsimd::batch_bool<double, Arch>& mask) {
    using Wide = xsimd::batch<double, Arch>;
    return narrow(xsimd::select(mask, Wide(1.0), Wide(0.0))) > NarrowBatch<Arch>(0.0f);
}

}  // namespace DEM2D_KERNEL_ARCH
}  // namespace dem2d::simd_detail
