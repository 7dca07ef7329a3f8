// Velocity-Verlet half kicks and drift over the SoA store.
#include "velocity_verlet.hpp"

namespace dem2d {

template <Rotation rotation>
void halfKick(ParticleStore& s, double dt) {
    const double h = 0.5 * dt;
    const std::size_t n = s.size();
    for (std::size_t k = 0; k < n; ++k) {
        s.vx[k] += h * s.fx[k] * s.invMass[k];
        s.vz[k] += h * s.fz[k] * s.invMass[k];
        if constexpr (rotation == Rotation::On) s.omega[k] += h * s.torque[k] * s.invInertia[k];
    }
}

template void halfKick<Rotation::Off>(ParticleStore&, double);
template void halfKick<Rotation::On>(ParticleStore&, double);

void drift(ParticleStore& s, const PeriodicBox& box, double dt) {
    const std::size_t n = s.size();
    for (std::size_t k = 0; k < n; ++k) {
        s.x[k] += dt * s.vx[k];
        s.z[k] += dt * s.vz[k];
        box.wrap(s.x[k], s.z[k], s.vx[k]);
    }
}

}  // namespace dem2d
