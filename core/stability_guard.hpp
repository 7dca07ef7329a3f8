// Instability detection: NaN/inf state, excessive overlap, kinetic-energy blow-up.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>

#include "force_diagnostics.hpp"
#include "particle_store.hpp"

namespace dem2d {

struct GuardLimits {
    double maxOverlapFraction = 0;         // largest accepted delta / (R_i + R_j)
    double maxKineticEnergyPerGrain = 0;   // (reduced, P_w d^2)
};

// Thrown when a guard trips; what() names the step, the grains and the quantity.
class InstabilityError : public std::runtime_error {
public:
    InstabilityError(std::uint64_t step, std::string quantity, const std::string& message)
        : std::runtime_error(message), step_(step), quantity_(std::move(quantity)) {}
    std::uint64_t step() const { return step_; }
    const std::string& quantity() const { return quantity_; }

private:
    std::uint64_t step_;
    std::string quantity_;
};

// Throws InstabilityError if any limit is exceeded at this step.
void checkStability(const ParticleStore& store, const ForceDiagnostics& forces, const GuardLimits& limits,
                    std::uint64_t step);

}  // namespace dem2d
