// The contact laws of PHYSICS.md section 3 (Hooke) and docs/contact_laws.md (Hertz), written once for
// any value type (double or a SIMD batch).
#pragma once

#include <cmath>
#include <cstdint>
#include <utility>

#include "core/contact_params.hpp"
#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"
#include "variant_axes.hpp"

// Each translation unit compiled with an instruction set of its own (simd_kernel_<arch>.cpp sets
// DEM2D_KERNEL_ARCH) sees the law in an inline namespace named after it. Its out-of-line copies
// (at -O0 nothing is inlined) then have names of their own and can never stand in, at link time,
// for the portable copies the reference kernel uses.
#ifndef DEM2D_KERNEL_ARCH
#define DEM2D_KERNEL_ARCH portable
#endif

namespace dem2d {
inline namespace DEM2D_KERNEL_ARCH {

// Scalar counterparts of the SIMD operations the law uses, found by overload
// resolution for double and by argument-dependent lookup for SIMD batches.
inline double select(bool condition, double a, double b) { return condition ? a : b; }

// Relative state of a pair (i, j): separation and velocity of i with respect to j.
template <class T>
struct PairState {
    T dx, dz;          // x_i - x_j, minimum image (reduced, d)
    T dvx, dvz;        // v_i - v_j (reduced, d/t0)
    T ri, rj;          // radii (reduced, d)
    T omegai, omegaj;  // angular velocities (reduced, 1/t0)
    T invMassSum;      // 1/m_i + 1/m_j (reduced, 1/m)
};

// PeriodicBox::minimumImage, the same operations in the same order (tested bit for bit), in this
// namespace so that every instruction set has its own copy.
inline int minimumImage(const PeriodicBox& box, double& dx, double& dz) {
    int k = 0;
    if (box.periodicZ && std::abs(dz) > 0.5 * box.lz) {
        k = static_cast<int>(std::nearbyint(dz / box.lz));
        dz -= k * box.lz;
        dx -= k * box.shearOffset;
    }
    if (std::abs(dx) > 0.5 * box.lx) dx -= box.lx * std::nearbyint(dx / box.lx);
    return k;
}

// The relative state of grains i and j of the store: minimum image, and the
// Lees-Edwards velocity of j's image when the pair crosses a sheared boundary.
inline PairState<double> gatherPair(const ParticleStore& s, const PeriodicBox& box, std::uint32_t i, std::uint32_t j) {
    PairState<double> pair{};
    pair.dx = s.x[i] - s.x[j];
    pair.dz = s.z[i] - s.z[j];
    const int image = minimumImage(box, pair.dx, pair.dz);
    pair.dvx = s.vx[i] - s.vx[j] - image * box.shearVelocity;
    pair.dvz = s.vz[i] - s.vz[j];
    pair.ri = s.radius[i];
    pair.rj = s.radius[j];
    pair.omegai = s.hasRotation() ? s.omega[i] : 0.0;  // a frictionless store holds no spin
    pair.omegaj = s.hasRotation() ? s.omega[j] : 0.0;
    pair.invMassSum = s.invMass[i] + s.invMass[j];
    return pair;
}

// Force on i (the force on j is its opposite) and the torque on each grain.
template <class T>
struct PairForce {
    T fx, fz;
    T torqueI, torqueJ;
    T overlap;  // delta where touching, else 0 (reduced, d)
};

// The mask type of comparisons on T: bool for double, a batch_bool for SIMD batches.
template <class T>
using MaskOf = decltype(std::declval<T>() < std::declval<T>());

// Where the pair touches, along which normal and by how much.
template <class T>
struct ContactGeometry {
    MaskOf<T> touching;
    T nx, nz;  // unit normal from j to i
    T delta;   // overlap where touching, else 0 (reduced, d)
};

// The geometric half of the law: distance, normal and overlap. Kept apart so that the
// mixed-precision kernel can do this cancellation-prone part (sumR - dist) in double.
template <class T>
inline ContactGeometry<T> contactGeometry(const PairState<T>& s) {
    using std::sqrt;
    const T zero(0.0);
    const T dist2 = s.dx * s.dx + s.dz * s.dz;
    const T sumR = s.ri + s.rj;
    const auto touching = dist2 < sumR * sumR;
    const T dist = sqrt(dist2);
    const T invDist = T(1.0) / dist;  // one division for both components of the normal
    return {touching, s.dx * invDist, s.dz * invDist, select(touching, sumR - dist, zero)};
}

// The force half of the law for a known geometry. xi is the pair's tangential spring,
// updated in place (kept while touching, reset to 0 when the contact opens). dt advances xi.
// Contact point: the middle of the overlap, at lever arms R_i - delta/2 and
// R_j - delta/2 that add up to the centre distance, so that torques conserve
// angular momentum exactly.
// Hertz (as LAMMPS's gran/hertz/history): spring and dashpot, normal and tangential, times
// sqrt(R_eff delta); the Coulomb cap and the spring's rescaling act on the scaled force. For Hooke
// the factor is not formed at all (if constexpr): Hooke's arithmetic is what it was before Hertz.
template <ContactLaw law, Friction friction, class T>
inline PairForce<T> contactForce(const ContactParams& p, const PairState<T>& s, const ContactGeometry<T>& g, T& xi,
                                 double dt) {
    using std::abs;
    using std::max;
    using std::sqrt;
    const T zero(0.0);
    const auto touching = g.touching;
    const T nx = g.nx, nz = g.nz, delta = g.delta;
    const T eta = T(p.dampingPrefactor) * sqrt(T(1.0) / s.invMassSum);
    const T vn = s.dvx * nx + s.dvz * nz;  // > 0 when separating

    // normal force: spring + dashpot, clamped at zero (no attraction)
    T fn;
    [[maybe_unused]] T hertz;  // sqrt(R_eff delta); 1 where not touching, so that it can divide
    if constexpr (law == ContactLaw::Hertz) {
        hertz = select(touching, sqrt(s.ri * s.rj / (s.ri + s.rj) * delta), T(1.0));
        fn = select(touching, max(hertz * (T(p.kn) * delta - eta * vn), zero), zero);
    } else {
        fn = select(touching, max(T(p.kn) * delta - eta * vn, zero), zero);
    }

    PairForce<T> out{fn * nx, fn * nz, zero, zero, delta};
    if constexpr (friction == Friction::Coulomb) {
        const T half = T(0.5) * delta;
        const T ai = s.ri - half, aj = s.rj - half;
        // tangential velocity of i relative to j at the contact point, along t = (-nz, nx)
        const T vt = s.dvz * nx - s.dvx * nz - (ai * s.omegai + aj * s.omegaj);
        const T etaT = T(p.tangentialDampingRatio) * eta;
        const T xiTrial = xi + vt * T(dt);
        T ftTrial;
        if constexpr (law == ContactLaw::Hertz)
            ftTrial = -hertz * (T(p.kt) * xiTrial + etaT * vt);
        else
            ftTrial = -T(p.kt) * xiTrial - etaT * vt;
        // Coulomb: cap |F_t| at f F_n and rescale the spring to match (Cundall & Strack)
        const T limit = T(p.friction) * fn;
        const auto slips = abs(ftTrial) > limit;
        const T ftCapped = select(ftTrial < zero, -limit, limit);
        const T ft = select(touching, select(slips, ftCapped, ftTrial), zero);
        T xiSlid;
        if constexpr (law == ContactLaw::Hertz)
            xiSlid = -(ftCapped / hertz + etaT * vt) * T(p.invKt);
        else
            xiSlid = -(ftCapped + etaT * vt) * T(p.invKt);
        xi = select(touching, select(slips, xiSlid, xiTrial), zero);
        out.fx = out.fx - ft * nz;
        out.fz = out.fz + ft * nx;
        out.torqueI = -ai * ft;
        out.torqueJ = -aj * ft;
    } else {
        xi = zero;
    }
    return out;
}

// One evaluation of the whole law (geometry, then forces) in the precision of T.
template <ContactLaw law, Friction friction, class T>
inline PairForce<T> pairContact(const ContactParams& p, const PairState<T>& s, T& xi, double dt) {
    return contactForce<law, friction>(p, s, contactGeometry(s), xi, dt);
}

}  // namespace DEM2D_KERNEL_ARCH
}  // namespace dem2d
