// Implementation of SimdContactKernel; included only by the per-architecture translation units.
#pragma once

#include <xsimd/xsimd.hpp>

#include "contact_law.hpp"
#include "simd_kernel.hpp"

namespace dem2d {

namespace simd_detail {

// The diagnostics and scatter of one pair, exactly as the reference kernel does them.
inline void accumulatePair(ParticleStore& s, std::int64_t i, std::int64_t j, double dx, double dz, double ri,
                           double rj, double fx, double fz, double torqueI, double torqueJ, double overlap,
                           ForceDiagnostics& diag) {
    if (overlap <= 0) return;
    s.fx[i] += fx;
    s.fz[i] += fz;
    s.fx[j] -= fx;
    s.fz[j] -= fz;
    s.torque[i] += torqueI;
    s.torque[j] += torqueJ;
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

}  // namespace simd_detail

template <class Arch, Friction friction>
void SimdContactKernel<Arch, friction>::compute(const ContactParams& params, ParticleStore& s, PairList& pairs,
                                                const PeriodicBox& box, double dt, PairRange range,
                                                ForceDiagnostics& diag) {
    using Real = xsimd::batch<double, Arch>;
    using Index = xsimd::batch<std::int64_t, Arch>;
    constexpr std::size_t c_lanes = Real::size;
    alignas(64) double dxL[c_lanes], dzL[c_lanes], riL[c_lanes], rjL[c_lanes];
    alignas(64) double fxL[c_lanes], fzL[c_lanes], tiL[c_lanes], tjL[c_lanes], ovL[c_lanes];

    const Real lx(box.lx), lz(box.lz), offset(box.shearOffset), shearVelocity(box.shearVelocity);
    std::size_t p = range.begin;
    for (; p + c_lanes <= range.end; p += c_lanes) {
        const Index i = Index::load_unaligned(&pairs.i[p]);
        const Index j = Index::load_unaligned(&pairs.j[p]);
        PairState<Real> st;
        st.dx = Real::gather(s.x.data(), i) - Real::gather(s.x.data(), j);
        st.dz = Real::gather(s.z.data(), i) - Real::gather(s.z.data(), j);
        // minimum image, as PeriodicBox::minimumImage does it
        Real image(0.0);
        if (box.periodicZ) {
            image = xsimd::nearbyint(st.dz / lz);
            st.dz = st.dz - image * lz;
            st.dx = st.dx - image * offset;
        }
        st.dx = st.dx - lx * xsimd::nearbyint(st.dx / lx);
        st.dvx = Real::gather(s.vx.data(), i) - Real::gather(s.vx.data(), j) - image * shearVelocity;
        st.dvz = Real::gather(s.vz.data(), i) - Real::gather(s.vz.data(), j);
        st.ri = Real::gather(s.radius.data(), i);
        st.rj = Real::gather(s.radius.data(), j);
        if constexpr (friction == Friction::Coulomb) {
            st.omegai = Real::gather(s.omega.data(), i);
            st.omegaj = Real::gather(s.omega.data(), j);
        } else {
            st.omegai = st.omegaj = Real(0.0);
        }
        st.invMassSum = Real::gather(s.invMass.data(), i) + Real::gather(s.invMass.data(), j);

        Real xi = Real::load_unaligned(&pairs.xi[p]);
        const PairForce<Real> f = hookeContact<friction>(params, st, xi, dt);
        xi.store_unaligned(&pairs.xi[p]);

        // conflict-free scatter: within a colour every grain appears in one lane at most
        if (xsimd::none(f.overlap > Real(0.0))) continue;
        st.dx.store_aligned(dxL);
        st.dz.store_aligned(dzL);
        st.ri.store_aligned(riL);
        st.rj.store_aligned(rjL);
        f.fx.store_aligned(fxL);
        f.fz.store_aligned(fzL);
        f.torqueI.store_aligned(tiL);
        f.torqueJ.store_aligned(tjL);
        f.overlap.store_aligned(ovL);
        for (std::size_t l = 0; l < c_lanes; ++l)
            simd_detail::accumulatePair(s, pairs.i[p + l], pairs.j[p + l], dxL[l], dzL[l], riL[l], rjL[l], fxL[l],
                                        fzL[l], tiL[l], tjL[l], ovL[l], diag);
    }
    // the tail, fewer pairs than lanes: the same law on scalars
    for (; p < range.end; ++p) {
        const auto i = pairs.i[p], j = pairs.j[p];
        const PairState<double> pair = gatherPair(s, box, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
        const PairForce<double> f = hookeContact<friction>(params, pair, pairs.xi[p], dt);
        simd_detail::accumulatePair(s, i, j, pair.dx, pair.dz, pair.ri, pair.rj, f.fx, f.fz, f.torqueI, f.torqueJ,
                                    f.overlap, diag);
    }
}

}  // namespace dem2d
