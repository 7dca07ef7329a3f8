// Implementation of SimdContactKernel; included only by the per-architecture translation units.
//
// Two passes over each colour segment, so that the contact law runs on contacts, not on listed
// pairs: about a quarter of the listed pairs touch, and once a list ages nearly every batch of
// listed pairs holds one. Pass 1 gathers positions and radii only, finds the touching pairs and
// compacts them (with their separation) into a per-thread buffer; the open pairs' springs are
// zeroed, as the law would. Pass 2 evaluates the law on full batches of contacts. Inside one
// colour no grain appears twice, so the order of its pairs changes no grain's summation order:
// forces and springs equal the reference's bit for bit.
#pragma once

#include <bit>
#include <stdexcept>
#include <immintrin.h>

#include <xsimd/xsimd.hpp>

#include "contact_law.hpp"
#include "simd_kernel.hpp"
#include "simd_precision.hpp"

namespace dem2d {

namespace simd_detail {
inline namespace DEM2D_KERNEL_ARCH {

// The diagnostics and scatter of one pair, exactly as the reference kernel does them.
template <Friction friction>
inline void accumulatePair(ParticleStore& s, std::int64_t i, std::int64_t j, double dx, double dz, double ri,
                           double rj, double fx, double fz, double torqueI, double torqueJ, double overlap,
                           ForceDiagnostics& diag) {
    if (overlap <= 0) return;
    s.fx[i] += fx;
    s.fz[i] += fz;
    s.fx[j] -= fx;
    s.fz[j] -= fz;
    if constexpr (friction == Friction::Coulomb) {
        s.torque[i] += torqueI;
        s.torque[j] += torqueJ;
    }
    ++diag.contacts;
    diag.virialXX += dx * fx;
    diag.virialZZ += dz * fz;
    diag.virialXZ += dx * fz;
    diag.virialZX += dz * fx;
    const double overlapFraction = overlap / (ri + rj);
    if (overlapFraction > diag.maxOverlapFraction) {
        diag.maxOverlapFraction = overlapFraction;
        diag.maxOverlapIdI = s.id[i];
        diag.maxOverlapIdJ = s.id[j];
    }
}

// The touching pairs of one colour segment, compacted by pass 1: grain indices, pair index and
// the separation (minimum image) with its z image. One per thread, grown as needed.
struct ContactBuffer {
    AlignedVector<std::int64_t> i, j, pair;
    AlignedVector<double> dx, dz, image;
    void reserve(std::size_t n) {
        if (i.size() >= n) return;
        for (auto* v : {&i, &j, &pair}) v->resize(n);
        for (auto* v : {&dx, &dz, &image}) v->resize(n);
    }
};

template <class Arch>
ContactBuffer& threadContactBuffer() {
    static thread_local ContactBuffer buffer;
    return buffer;
}

// Gathers and scatters with the indices read from memory (where the pair and contact lists keep
// them): scalar loads and stores paired into 128-bit halves. Measured on this project's AMD
// EPYC, the hardware vgatherqpd / vscatterqpd make the kernel ~1.5x slower, and xsimd 8.1's
// batch::gather (which never reaches them for doubles) inserts lane by lane through a chain of
// broadcasts and blends.
template <class Arch>
xsimd::batch<double, Arch> gather(const double* base, const std::int64_t* index) {
    auto pair = [&](int l) { return _mm_loadh_pd(_mm_load_sd(base + index[l]), base + index[l + 1]); };
    const __m256d low = _mm256_insertf128_pd(_mm256_castpd128_pd256(pair(0)), pair(2), 1);
    if constexpr (std::is_same_v<Arch, xsimd::avx512f>) {
        const __m256d high = _mm256_insertf128_pd(_mm256_castpd128_pd256(pair(4)), pair(6), 1);
        return _mm512_insertf64x4(_mm512_castpd256_pd512(low), high, 1);
    } else {
        return low;
    }
}

template <class Arch>
void scatter(const xsimd::batch<double, Arch>& v, double* base, const std::int64_t* index) {
    auto store = [&](__m256d quarter, int l) {
        const __m128d a = _mm256_castpd256_pd128(quarter), b = _mm256_extractf128_pd(quarter, 1);
        _mm_store_sd(base + index[l], a);
        _mm_storeh_pd(base + index[l + 1], a);
        _mm_store_sd(base + index[l + 2], b);
        _mm_storeh_pd(base + index[l + 3], b);
    };
    if constexpr (std::is_same_v<Arch, xsimd::avx512f>) {
        store(_mm512_castpd512_pd256(v), 0);
        store(_mm512_extractf64x4_pd(v, 1), 4);
    } else {
        store(v, 0);
    }
}

// The lanes of a where the double mask is true, else of b (64-bit integers).
template <class Arch>
xsimd::batch<std::int64_t, Arch> selectIndex(const xsimd::batch_bool<double, Arch>& mask,
                                             const xsimd::batch<std::int64_t, Arch>& a,
                                             const xsimd::batch<std::int64_t, Arch>& b) {
    if constexpr (std::is_same_v<Arch, xsimd::avx512f>) return _mm512_mask_blend_epi64(static_cast<__mmask8>(mask), b, a);
    else return _mm256_castpd_si256(_mm256_blendv_pd(_mm256_castsi256_pd(b), _mm256_castsi256_pd(a), mask));
}

// Bit l set where lane l of the mask is true.
template <class Arch>
std::uint32_t laneMask(const xsimd::batch_bool<double, Arch>& mask) {
    if constexpr (std::is_same_v<Arch, xsimd::avx512f>) return static_cast<std::uint32_t>(static_cast<__mmask8>(mask));
    else return static_cast<std::uint32_t>(_mm256_movemask_pd(mask));
}

// For AVX2: the permutation (in 32-bit elements) that moves the 64-bit lanes selected by a
// 4-bit mask to the front, in lane order, one row per mask.
struct CompressTable {
    alignas(32) std::int32_t rows[16][8];
    constexpr CompressTable() : rows{} {
        for (int mask = 0; mask < 16; ++mask) {
            int n = 0;
            for (int lane = 0; lane < 4; ++lane)
                if (mask & (1 << lane)) rows[mask][2 * n] = 2 * lane, rows[mask][2 * n + 1] = 2 * lane + 1, ++n;
        }
    }
};
inline constexpr CompressTable c_compressTable{};

// Writes the lanes of v whose bit is set in mask to out, packed in lane order. It may write
// garbage up to a whole batch past the packed lanes: out must have a batch of room.
template <class Arch, class T>
void compressStore(const xsimd::batch<T, Arch>& v, std::uint32_t mask, T* out) {
    if constexpr (std::is_same_v<Arch, xsimd::avx512f>) {
        if constexpr (std::is_same_v<T, double>) _mm512_mask_compressstoreu_pd(out, static_cast<__mmask8>(mask), v);
        else _mm512_mask_compressstoreu_epi64(out, static_cast<__mmask8>(mask), v);
    } else {
        const __m256i permutation = _mm256_load_si256(reinterpret_cast<const __m256i*>(c_compressTable.rows[mask]));
        if constexpr (std::is_same_v<T, double>)
            _mm256_storeu_pd(out, _mm256_castsi256_pd(_mm256_permutevar8x32_epi32(_mm256_castpd_si256(v), permutation)));
        else
            _mm256_storeu_si256(reinterpret_cast<__m256i*>(out), _mm256_permutevar8x32_epi32(v, permutation));
    }
}

}  // namespace DEM2D_KERNEL_ARCH
}  // namespace simd_detail

template <class Arch, ContactLaw law, Friction friction, Precision precision>
void SimdContactKernel<Arch, law, friction, precision>::compute(const ContactParams& params, ParticleStore& s,
                                                           PairList& pairs, const PeriodicBox& box, double dt,
                                                           PairRange range, ForceDiagnostics& diag) {
    using Real = xsimd::batch<double, Arch>;
    using Index = xsimd::batch<std::int64_t, Arch>;
    constexpr std::size_t c_lanes = Real::size;
    constexpr std::uint32_t c_allLanes = (1u << c_lanes) - 1;
    const Real zero(0.0), one(1.0);
    const Real lx(box.lx), lz(box.lz), offset(box.shearOffset), shearVelocity(box.shearVelocity);
    const Real halfLx(0.5 * box.lx), halfLz(0.5 * box.lz);
    alignas(64) std::int64_t laneOffsets[c_lanes];
    for (std::size_t l = 0; l < c_lanes; ++l) laneOffsets[l] = static_cast<std::int64_t>(l);
    const Index lane = Index::load_aligned(laneOffsets);

    simd_detail::ContactBuffer& buffer = simd_detail::threadContactBuffer<Arch>();
    buffer.reserve(range.end - range.begin + c_lanes);
    std::size_t contacts = 0;

    // The arrays' addresses and each batch's lane indices in locals: the intrinsics' stores may
    // alias anything, so indices and data pointers read through memory were read again for every
    // gather (about 87 loads per grain-step, where the load ports were the bound). The same
    // loads of the same values, once: the same bits.
    const double* const radius = s.radius.data();
    const double* const posX = s.x.data();
    const double* const posZ = s.z.data();
    const double* const velX = s.vx.data();
    const double* const velZ = s.vz.data();
    const double* const spin = s.omega.data();
    const double* const invMass = s.invMass.data();
    double* const forceX = s.fx.data();
    double* const forceZ = s.fz.data();
    double* const torque = s.torque.data();
    double* const spring = pairs.xi.data();
    const std::int64_t* const listI = pairs.i.data();
    const std::int64_t* const listJ = pairs.j.data();
    if (pairs.sumRadii.size() < range.end) throw std::logic_error("SIMD contact kernel: a pair list without its sums of radii");
    const double* const sumRadii = pairs.sumRadii.data();
    auto lanesOf = [](const std::int64_t* from, std::int64_t* to) {
        for (std::size_t l = 0; l < c_lanes; ++l) to[l] = from[l];
    };

    // ---- pass 1: which listed pairs touch, and their separation --------------------------------
    std::size_t p = range.begin;
    for (; p + c_lanes <= range.end; p += c_lanes) {
        const Index i = Index::load_unaligned(listI + p);
        const Index j = Index::load_unaligned(listJ + p);
        using simd_detail::gather;
        alignas(64) std::int64_t pi[c_lanes], pj[c_lanes];
        lanesOf(listI + p, pi);
        lanesOf(listJ + p, pj);
        // r_i + r_j from the list (the same sum, made at the build): two gathers fewer
        const Real sumR = Real::load_unaligned(sumRadii + p);
        // separation and minimum image, as PeriodicBox::minimumImage does it, in double
        // except for the float variant, which rounds the positions first
        const Real xI = gather<Arch>(posX, pi), xJ = gather<Arch>(posX, pj);
        const Real zI = gather<Arch>(posZ, pi), zJ = gather<Arch>(posZ, pj);
        Real dx, dz, image(0.0);
        if constexpr (precision == Precision::Float) {
            using Narrow = simd_detail::NarrowBatch<Arch>;
            Narrow ndx = simd_detail::narrow(xI) - simd_detail::narrow(xJ);
            Narrow ndz = simd_detail::narrow(zI) - simd_detail::narrow(zJ);
            if (box.periodicZ) {
                const Narrow nimage = xsimd::nearbyint(ndz / Narrow(static_cast<float>(box.lz)));
                ndz = ndz - nimage * Narrow(static_cast<float>(box.lz));
                ndx = ndx - nimage * Narrow(static_cast<float>(box.shearOffset));
                image = simd_detail::widen(nimage);
            }
            const Narrow nlx(static_cast<float>(box.lx));
            ndx = ndx - nlx * xsimd::nearbyint(ndx / nlx);
            dx = simd_detail::widen(ndx);
            dz = simd_detail::widen(ndz);
        } else {
            // as minimumImage, work is skipped where no lane is beyond half a period (an image
            // of 0 subtracts exactly nothing): few batches cross a boundary
            dx = xI - xJ;
            dz = zI - zJ;
            if (box.periodicZ && xsimd::any(xsimd::abs(dz) > halfLz)) {
                image = xsimd::nearbyint(dz / lz);
                dz = dz - image * lz;
                dx = dx - image * offset;
            }
            if (xsimd::any(xsimd::abs(dx) > halfLx)) dx = dx - lx * xsimd::nearbyint(dx / lx);
        }
        // the law's own touching test (contactGeometry), on the same bits
        const auto touching = dx * dx + dz * dz < sumR * sumR;
        const std::uint32_t mask = simd_detail::laneMask<Arch>(touching);
        if (mask != c_allLanes) {
            // open pairs lose their spring, as the law does to them; touching ones are rewritten in pass 2
            const Real xi = Real::load_unaligned(spring + p);
            xsimd::select(touching, xi, zero).store_unaligned(spring + p);
        }
        if (mask == 0) continue;
        simd_detail::compressStore<Arch>(i, mask, &buffer.i[contacts]);
        simd_detail::compressStore<Arch>(j, mask, &buffer.j[contacts]);
        simd_detail::compressStore<Arch>(Index(static_cast<std::int64_t>(p)) + lane, mask, &buffer.pair[contacts]);
        simd_detail::compressStore<Arch>(dx, mask, &buffer.dx[contacts]);
        simd_detail::compressStore<Arch>(dz, mask, &buffer.dz[contacts]);
        simd_detail::compressStore<Arch>(image, mask, &buffer.image[contacts]);
        contacts += static_cast<std::size_t>(std::popcount(mask));
    }

    // the range's tail, fewer pairs than lanes: the same law on scalars, in double whatever the variant
    for (; p < range.end; ++p) {
        const auto i = pairs.i[p], j = pairs.j[p];
        const PairState<double> pair = gatherPair(s, box, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
        const PairForce<double> f = pairContact<law, friction>(params, pair, pairs.xi[p], dt);
        simd_detail::accumulatePair<friction>(s, i, j, pair.dx, pair.dz, pair.ri, pair.rj, f.fx, f.fz, f.torqueI, f.torqueJ,
                                    f.overlap, diag);
    }

    // ---- pass 2: the law on full batches of contacts --------------------------------------------
    // diagnostics accumulated lane-wise, reduced once at the end
    Real contactCount(0.0), virialXX(0.0), virialZZ(0.0), virialXZ(0.0), virialZX(0.0);
    Real bestFraction(0.0);
    Index bestPair(std::int64_t{-1});
    std::size_t c = 0;
    for (; c + c_lanes <= contacts; c += c_lanes) {
        using simd_detail::gather;
        using simd_detail::scatter;
        alignas(64) std::int64_t i[c_lanes], j[c_lanes], pair[c_lanes];
        lanesOf(&buffer.i[c], i);
        lanesOf(&buffer.j[c], j);
        lanesOf(&buffer.pair[c], pair);
        const Real dx = Real::load_aligned(&buffer.dx[c]), dz = Real::load_aligned(&buffer.dz[c]);
        const Real image = Real::load_aligned(&buffer.image[c]);
        const Real ri = gather<Arch>(radius, i), rj = gather<Arch>(radius, j);
        const Real dvx = gather<Arch>(velX, i) - gather<Arch>(velX, j) - image * shearVelocity;
        const Real dvz = gather<Arch>(velZ, i) - gather<Arch>(velZ, j);
        Real omegai = zero, omegaj = zero;
        if constexpr (friction == Friction::Coulomb) {
            omegai = gather<Arch>(spin, i);
            omegaj = gather<Arch>(spin, j);
        }
        const Real invMassSum = gather<Arch>(invMass, i) + gather<Arch>(invMass, j);

        Real xi = gather<Arch>(spring, pair);
        PairForce<Real> f;
        if constexpr (precision == Precision::Double) {
            const PairState<Real> st{dx, dz, dvx, dvz, ri, rj, omegai, omegaj, invMassSum};
            f = pairContact<law, friction>(params, st, xi, dt);
        } else {
            // the law in float on the lanes' relative state; springs and sums stay double
            using Narrow = simd_detail::NarrowBatch<Arch>;
            using simd_detail::narrow;
            using simd_detail::widen;
            const PairState<Narrow> st{narrow(dx),     narrow(dz),     narrow(dvx),    narrow(dvz),       narrow(ri),
                                       narrow(rj),     narrow(omegai), narrow(omegaj), narrow(invMassSum)};
            ContactGeometry<Narrow> g;
            if constexpr (precision == Precision::Mixed) {
                const PairState<Real> wide{dx, dz, dvx, dvz, ri, rj, omegai, omegaj, invMassSum};
                const ContactGeometry<Real> wg = contactGeometry(wide);
                g = {simd_detail::narrowMask(wg.touching), narrow(wg.nx), narrow(wg.nz), narrow(wg.delta)};
            } else {
                g = contactGeometry(st);
            }
            Narrow nxi = narrow(xi);
            const PairForce<Narrow> nf = contactForce<law, friction>(params, st, g, nxi, dt);
            xi = widen(nxi);
            f = {widen(nf.fx), widen(nf.fz), widen(nf.torqueI), widen(nf.torqueJ), widen(nf.overlap)};
        }
        scatter<Arch>(xi, spring, pair);

        // conflict-free scatter: within a colour every grain sits in one lane at most; a lane
        // whose float overlap rounded to zero adds exactly zero, as the reference skips it
        scatter<Arch>(gather<Arch>(forceX, i) + f.fx, forceX, i);
        scatter<Arch>(gather<Arch>(forceZ, i) + f.fz, forceZ, i);
        scatter<Arch>(gather<Arch>(forceX, j) - f.fx, forceX, j);
        scatter<Arch>(gather<Arch>(forceZ, j) - f.fz, forceZ, j);
        if constexpr (friction == Friction::Coulomb) {
            scatter<Arch>(gather<Arch>(torque, i) + f.torqueI, torque, i);
            scatter<Arch>(gather<Arch>(torque, j) + f.torqueJ, torque, j);
        }

        const auto touching = f.overlap > zero;
        contactCount = contactCount + xsimd::select(touching, one, zero);
        virialXX = virialXX + dx * f.fx;
        virialZZ = virialZZ + dz * f.fz;
        virialXZ = virialXZ + dx * f.fz;
        virialZX = virialZX + dz * f.fx;
        const Real fraction = f.overlap / (ri + rj);
        const auto better = fraction > bestFraction;
        bestFraction = xsimd::select(better, fraction, bestFraction);
        bestPair = simd_detail::selectIndex<Arch>(better, Index::load_unaligned(pair), bestPair);
    }
    diag.contacts += static_cast<std::size_t>(xsimd::hadd(contactCount));
    diag.virialXX += xsimd::hadd(virialXX);
    diag.virialZZ += xsimd::hadd(virialZZ);
    diag.virialXZ += xsimd::hadd(virialXZ);
    diag.virialZX += xsimd::hadd(virialZX);
    alignas(64) double fractions[c_lanes];
    alignas(64) std::int64_t bestPairs[c_lanes];
    bestFraction.store_aligned(fractions);
    bestPair.store_aligned(bestPairs);
    for (std::size_t l = 0; l < c_lanes; ++l)
        if (fractions[l] > diag.maxOverlapFraction && bestPairs[l] >= 0) {
            const auto q = static_cast<std::size_t>(bestPairs[l]);
            diag.maxOverlapFraction = fractions[l];
            diag.maxOverlapIdI = s.id[pairs.i[q]];
            diag.maxOverlapIdJ = s.id[pairs.j[q]];
        }

    // the last contacts, fewer than lanes: the scalar law, in double whatever the variant
    for (; c < contacts; ++c) {
        const auto i = buffer.i[c], j = buffer.j[c];
        const auto q = static_cast<std::size_t>(buffer.pair[c]);
        const PairState<double> pair = gatherPair(s, box, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
        const PairForce<double> f = pairContact<law, friction>(params, pair, pairs.xi[q], dt);
        simd_detail::accumulatePair<friction>(s, i, j, pair.dx, pair.dz, pair.ri, pair.rj, f.fx, f.fz, f.torqueI, f.torqueJ,
                                    f.overlap, diag);
    }
}

}  // namespace dem2d
