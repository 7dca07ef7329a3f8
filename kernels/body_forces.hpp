// Body forces on bands of grains: the gravity-like fields that shape the stress profiles.
#pragma once

#include <cstddef>

#include "core/particle_store.hpp"

namespace dem2d {

// Every free grain whose centre lies in [zLow, zHigh) receives an equal share of
// the band's total force, so the total is exact whatever the band holds.
struct ForceBand {
    double zLow = 0, zHigh = 0;         // (reduced, d)
    double totalFx = 0, totalFz = 0;    // (reduced, P_w d)
};

// Adds the band's force to the store's accumulators; returns the number of grains loaded.
std::size_t applyBandForce(ParticleStore& store, const ForceBand& band);

}  // namespace dem2d
