// What a run measures during its averaging window: per-sample scalars (for block errors) and
// the slab profiles. The run session fills it; scenes summarise it.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "analysis/block_average.hpp"
#include "analysis/slab_profiles.hpp"

namespace dem2d {

struct Measurements {
    std::vector<double> wallNormal, wallShear, gap;  // walls' stresses (P_w) and gap (d), when there are walls
    std::vector<double> pressure, shear, packing;    // box stress -sigma_zz, sigma_xz (P_w), packing fraction
    std::optional<SlabProfiles> profiles;
    std::size_t blocks = 10;  // block averages for the errors
    double duration = 0;      // averaging time asked for (t0)

    bool profilesReady() const { return profiles && profiles->completedBlocks() >= 2; }
};

}  // namespace dem2d
