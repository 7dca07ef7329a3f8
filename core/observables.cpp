// Energies, momenta and packing fraction of the grain store.
#include "observables.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dem2d {

double kineticEnergy(const ParticleStore& s) {
    double e = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (s.invMass[k] == 0) continue;
        e += 0.5 * (s.vx[k] * s.vx[k] + s.vz[k] * s.vz[k]) / s.invMass[k];
        if (s.hasRotation()) e += 0.5 * s.omega[k] * s.omega[k] / s.invInertia[k];
    }
    return e;
}

double elasticEnergy(const ParticleStore& s, const PairList& pairs, const PeriodicBox& box,
                     const ContactParams& params) {
    double e = 0;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
        const auto i = pairs.i[p], j = pairs.j[p];
        double dx = s.x[i] - s.x[j], dz = s.z[i] - s.z[j];
        box.minimumImage(dx, dz);
        const double delta = s.radius[i] + s.radius[j] - std::sqrt(dx * dx + dz * dz);
        if (!(delta > 0)) continue;
        if (params.law == ContactLaw::Hertz) {
            // V_n = (2/5) k_n sqrt(R_eff) delta^(5/2); the tangential spring's stiffness k_t sqrt(R_eff delta)
            const double factor = std::sqrt(s.radius[i] * s.radius[j] / (s.radius[i] + s.radius[j]) * delta);
            e += 0.4 * params.kn * factor * delta * delta + 0.5 * params.kt * factor * pairs.xi[p] * pairs.xi[p];
        } else {
            e += 0.5 * params.kn * delta * delta + 0.5 * params.kt * pairs.xi[p] * pairs.xi[p];
        }
    }
    return e;
}

OverlapStatistics contactOverlaps(const ParticleStore& s, const PairList& pairs, const PeriodicBox& box) {
    OverlapAccumulator o;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
        const auto i = pairs.i[p], j = pairs.j[p];
        double dx = s.x[i] - s.x[j], dz = s.z[i] - s.z[j];
        box.minimumImage(dx, dz);
        o.add(s.radius[i] + s.radius[j], dx * dx + dz * dz);
    }
    return o.result();
}

Momentum momentum(const ParticleStore& s) {
    Momentum m;
    for (std::size_t k = 0; k < s.size(); ++k) {
        if (s.invMass[k] == 0) continue;
        const double mass = 1 / s.invMass[k];
        m.px += mass * s.vx[k];
        m.pz += mass * s.vz[k];
        // 2D cross product in the (x, z) plane, counter-clockwise positive
        m.angular += mass * (s.x[k] * s.vz[k] - s.z[k] * s.vx[k]);
        if (s.hasRotation()) m.angular += s.omega[k] / s.invInertia[k];
    }
    return m;
}

double packingFraction(const ParticleStore& s, const PeriodicBox& box) {
    double area = 0;
    for (std::size_t k = 0; k < s.size(); ++k) area += std::numbers::pi * s.radius[k] * s.radius[k];
    return area / box.area();
}

}  // namespace dem2d
