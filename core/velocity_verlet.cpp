// Velocity-Verlet half kicks and drift over the SoA store.
#include "velocity_verlet.hpp"

#include <cmath>
#include <stdexcept>

#include "load_time_clones.hpp"

namespace dem2d {

namespace {

// Rotation::On integrates the store's spins, which it must hold.
template <Rotation rotation>
void requireSpins(const ParticleStore& s) {
    if constexpr (rotation == Rotation::On)
        if (!s.hasRotation()) throw std::invalid_argument("Rotation::On needs a store that holds spins");
}

// restrict parameters (no aliasing tests) and an AVX2 clone chosen at load time
template <Rotation rotation>
DEM2D_AVX2_CLONE void halfKickLoop(
    double* __restrict vx, double* __restrict vz, double* __restrict omega, const double* __restrict fx,
    const double* __restrict fz, const double* __restrict torque, const double* __restrict invMass,
    const double* __restrict invInertia, double dt, std::size_t begin, std::size_t end) {
    const double h = 0.5 * dt;
    for (std::size_t k = begin; k < end; ++k) {
        vx[k] += h * fx[k] * invMass[k];
        vz[k] += h * fz[k] * invMass[k];
        if constexpr (rotation == Rotation::On) omega[k] += h * torque[k] * invInertia[k];
    }
}

}  // namespace

template <Rotation rotation>
void halfKick(ParticleStore& s, double dt, GrainRange range) {
    requireSpins<rotation>(s);
    halfKickLoop<rotation>(s.vx.data(), s.vz.data(), s.omega.data(), s.fx.data(), s.fz.data(), s.torque.data(),
                           s.invMass.data(), s.invInertia.data(), dt, range.begin, range.end);
}

template void halfKick<Rotation::Off>(ParticleStore&, double, GrainRange);
template void halfKick<Rotation::On>(ParticleStore&, double, GrainRange);

namespace {

// m v_z^2 of one grain after its kick; a grain of zero inverse mass (wall, padding) gives 0. The
// division is by a safe value and the mask multiplies, so that the loop has no branch to vectorise.
inline double kineticZZ(double vz, double invMass) {
    const bool free = invMass > 0;
    return vz * vz / (free ? invMass : 1.0) * (free ? 1.0 : 0.0);
}

template <Rotation rotation>
DEM2D_AVX2_CLONE double halfKickSummingLoop(
    double* __restrict vx, double* __restrict vz, double* __restrict omega, const double* __restrict fx,
    const double* __restrict fz, const double* __restrict torque, const double* __restrict invMass,
    const double* __restrict invInertia, double dt, std::size_t begin, std::size_t end) {
    const double h = 0.5 * dt;
    constexpr std::size_t lanes = 4;
    double partial[lanes] = {0, 0, 0, 0};
    std::size_t k = begin;
    for (; k + lanes <= end; k += lanes)
        for (std::size_t l = 0; l < lanes; ++l) {
            vx[k + l] += h * fx[k + l] * invMass[k + l];
            vz[k + l] += h * fz[k + l] * invMass[k + l];
            if constexpr (rotation == Rotation::On) omega[k + l] += h * torque[k + l] * invInertia[k + l];
            partial[l] += kineticZZ(vz[k + l], invMass[k + l]);
        }
    for (std::size_t l = 0; k < end; ++k, ++l) {
        vx[k] += h * fx[k] * invMass[k];
        vz[k] += h * fz[k] * invMass[k];
        if constexpr (rotation == Rotation::On) omega[k] += h * torque[k] * invInertia[k];
        partial[l] += kineticZZ(vz[k], invMass[k]);
    }
    return (partial[0] + partial[1]) + (partial[2] + partial[3]);
}

}  // namespace

template <Rotation rotation>
double halfKickSummingKineticZZ(ParticleStore& s, double dt, GrainRange range) {
    requireSpins<rotation>(s);
    return halfKickSummingLoop<rotation>(s.vx.data(), s.vz.data(), s.omega.data(), s.fx.data(), s.fz.data(),
                                         s.torque.data(), s.invMass.data(), s.invInertia.data(), dt, range.begin,
                                         range.end);
}

double sumKineticZZ(const ParticleStore& s, GrainRange range) {
    constexpr std::size_t lanes = 4;
    double partial[lanes] = {0, 0, 0, 0};
    std::size_t k = range.begin;
    for (; k + lanes <= range.end; k += lanes)
        for (std::size_t l = 0; l < lanes; ++l) partial[l] += kineticZZ(s.vz[k + l], s.invMass[k + l]);
    for (std::size_t l = 0; k < range.end; ++k, ++l) partial[l] += kineticZZ(s.vz[k], s.invMass[k]);
    return (partial[0] + partial[1]) + (partial[2] + partial[3]);
}

template double halfKickSummingKineticZZ<Rotation::Off>(ParticleStore&, double, GrainRange);
template double halfKickSummingKineticZZ<Rotation::On>(ParticleStore&, double, GrainRange);

namespace {

// PeriodicBox::wrap written without branches, for a vectorisable loop: the number of periods is
// computed for every grain and kept only where the grain left the box, so a grain inside it
// removes exactly 0 periods. The same operations on the same values: the same bits.
inline double periodsOutside(double v, double period) {
    const double periods = std::floor(v / period);
    return (v < 0) | (v >= period) ? periods : 0.0;  // | not ||: no branch
}

// The loop takes the arrays as restrict parameters, so that it needs no aliasing tests.
// target_clones: an AVX2 copy of the loop for CPUs that have it (chosen at load time), as the
// portable build's SSE2 has no vector floor; the arithmetic is the same either way.
template <Rotation rotation, bool periodicZ>
DEM2D_AVX2_CLONE void kickAndDriftLoop(
    double* __restrict x, double* __restrict z, double* __restrict vx, double* __restrict vz,
    double* __restrict omega, double* __restrict fx, double* __restrict fz, double* __restrict torque,
    const double* __restrict invMass, const double* __restrict invInertia, const PeriodicBox box, double dt,
    std::size_t begin, std::size_t end) {
    const double h = 0.5 * dt;
    const double lx = box.lx, lz = box.lz, offset = box.shearOffset, shearVelocity = box.shearVelocity;
    for (std::size_t k = begin; k < end; ++k) {
        double u = vx[k] + h * fx[k] * invMass[k];
        const double w = vz[k] + h * fz[k] * invMass[k];
        if constexpr (rotation == Rotation::On) omega[k] += h * torque[k] * invInertia[k];
        // the forces are consumed: cleared for the next evaluation while they are in cache
        fx[k] = 0;
        fz[k] = 0;
        if constexpr (rotation == Rotation::On) torque[k] = 0;
        double xk = x[k] + dt * u, zk = z[k] + dt * w;
        if constexpr (periodicZ) {
            const double periods = periodsOutside(zk, lz);
            zk -= periods * lz;
            xk -= periods * offset;
            u -= periods * shearVelocity;
        }
        xk -= lx * periodsOutside(xk, lx);
        vx[k] = u;
        vz[k] = w;
        x[k] = xk;
        z[k] = zk;
    }
}

template <Rotation rotation, bool periodicZ>
void kickAndDriftLoop(ParticleStore& s, const PeriodicBox& box, double dt, GrainRange range) {
    kickAndDriftLoop<rotation, periodicZ>(s.x.data(), s.z.data(), s.vx.data(), s.vz.data(), s.omega.data(),
                                          s.fx.data(), s.fz.data(), s.torque.data(), s.invMass.data(),
                                          s.invInertia.data(), box, dt, range.begin, range.end);
}

}  // namespace

template <Rotation rotation>
void kickAndDrift(ParticleStore& s, const PeriodicBox& box, double dt, GrainRange range) {
    requireSpins<rotation>(s);
    if (box.periodicZ) kickAndDriftLoop<rotation, true>(s, box, dt, range);
    else kickAndDriftLoop<rotation, false>(s, box, dt, range);
}

template void kickAndDrift<Rotation::Off>(ParticleStore&, const PeriodicBox&, double, GrainRange);
template void kickAndDrift<Rotation::On>(ParticleStore&, const PeriodicBox&, double, GrainRange);

void drift(ParticleStore& s, const PeriodicBox& box, double dt, GrainRange range) {
    for (std::size_t k = range.begin; k < range.end; ++k) {
        s.x[k] += dt * s.vx[k];
        s.z[k] += dt * s.vz[k];
        box.wrap(s.x[k], s.z[k], s.vx[k]);
    }
}

}  // namespace dem2d
