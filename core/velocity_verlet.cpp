// Velocity-Verlet half kicks and drift over the SoA store.
#include "velocity_verlet.hpp"

namespace dem2d {

template <Rotation rotation>
void halfKick(ParticleStore& s, double dt, GrainRange range) {
    const double h = 0.5 * dt;
    for (std::size_t k = range.begin; k < range.end; ++k) {
        s.vx[k] += h * s.fx[k] * s.invMass[k];
        s.vz[k] += h * s.fz[k] * s.invMass[k];
        if constexpr (rotation == Rotation::On) s.omega[k] += h * s.torque[k] * s.invInertia[k];
    }
}

template void halfKick<Rotation::Off>(ParticleStore&, double, GrainRange);
template void halfKick<Rotation::On>(ParticleStore&, double, GrainRange);

template <Rotation rotation>
void kickAndDrift(ParticleStore& s, const PeriodicBox& box, double dt, GrainRange range) {
    const double h = 0.5 * dt;
    for (std::size_t k = range.begin; k < range.end; ++k) {
        s.vx[k] += h * s.fx[k] * s.invMass[k];
        s.vz[k] += h * s.fz[k] * s.invMass[k];
        if constexpr (rotation == Rotation::On) s.omega[k] += h * s.torque[k] * s.invInertia[k];
        s.x[k] += dt * s.vx[k];
        s.z[k] += dt * s.vz[k];
        box.wrap(s.x[k], s.z[k], s.vx[k]);
    }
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
