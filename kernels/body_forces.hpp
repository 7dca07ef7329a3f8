// Body forces on bands of grains: the gravity-like fields that shape the stress profiles.
#pragma once

#include <cstddef>
#include <span>

#include "core/particle_store.hpp"

namespace dem2d {

// Every free grain whose centre lies in [zLow, zHigh) receives an equal share of
// the band's total force, so the total is exact whatever the band holds.
struct ForceBand {
    double zLow = 0, zHigh = 0;         // (reduced, d)
    double totalFx = 0, totalFz = 0;    // (reduced, P_w d)
};

// Adds every band's force (at most 4) to the store's accumulators in two passes over the grains (count,
// then share), whatever the number of bands; counts[b] receives the grains band b loaded. A
// grain in several bands gets their shares in band order.
void applyBandForces(ParticleStore& store, std::span<const ForceBand> bands, std::span<std::size_t> counts);

}  // namespace dem2d
