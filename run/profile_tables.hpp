// The slab profiles as CSV tables: profiles.csv (means and block errors) and profiles_blocks.csv
// (every block on its own: the time-resolved profiles).
#pragma once

#include <string>

#include "analysis/slab_profiles.hpp"

namespace dem2d {

// muC, density: for Y and I (reduced). The slab centres z are measured from the cell's middle.
std::string profilesCsv(const SlabProfiles& profiles, double muC, double density);

// One row per block and slab; block b covers [measureStart + b blockTime, measureStart + (b+1) blockTime)
// of simulated time (t0).
std::string blockProfilesCsv(const SlabProfiles& profiles, double muC, double density, double measureStart,
                             double blockTime);

}  // namespace dem2d
