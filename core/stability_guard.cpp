// Stability checks on the grain state after a step.
#include "stability_guard.hpp"

#include <cmath>
#include <sstream>

namespace dem2d {

namespace {

[[noreturn]] void fail(std::uint64_t step, const std::string& quantity, const std::string& detail) {
    std::ostringstream os;
    os << "instability at step " << step << ": " << detail;
    throw InstabilityError(step, quantity, os.str());
}

}  // namespace

void checkStability(const ParticleStore& s, const ForceDiagnostics& forces, const GuardLimits& limits,
                    std::uint64_t step) {
    double kinetic = 0;
    std::size_t free = 0;
    const bool spin = s.hasRotation();
    for (std::size_t k = 0; k < s.size(); ++k) {
        const double values[] = {s.x[k], s.z[k], s.vx[k], s.vz[k], s.fx[k], s.fz[k], s.spinOf(k), s.torqueOf(k)};
        static const char* names[] = {"x", "z", "vx", "vz", "fx", "fz", "omega", "torque"};
        for (int q = 0; q < 8; ++q)
            if (!std::isfinite(values[q]))
                fail(step, "non-finite", "grain " + std::to_string(s.id[k]) + " has " + names[q] + " = " +
                                             std::to_string(values[q]));
        if (s.invMass[k] > 0) {
            kinetic += 0.5 * (s.vx[k] * s.vx[k] + s.vz[k] * s.vz[k]) / s.invMass[k];
            if (spin) kinetic += 0.5 * s.omega[k] * s.omega[k] / s.invInertia[k];
            ++free;
        }
    }
    if (forces.maxOverlapFraction > limits.maxOverlapFraction) {
        std::ostringstream os;
        os << "overlap of grains " << forces.maxOverlapIdI << " and " << forces.maxOverlapIdJ << " is "
           << forces.maxOverlapFraction << " of their mean diameter (limit " << limits.maxOverlapFraction
           << "; raise numerics.n_c or contact.kn)";
        fail(step, "overlap", os.str());
    }
    if (free > 0 && kinetic / free > limits.maxKineticEnergyPerGrain) {
        std::ostringstream os;
        os << "kinetic energy per grain " << kinetic / free << " (reduced, P_w d^2) exceeds "
           << limits.maxKineticEnergyPerGrain << " (guards.max_kinetic_energy_per_grain)";
        fail(step, "kinetic-energy", os.str());
    }
}

}  // namespace dem2d
