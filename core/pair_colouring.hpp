// Deterministic greedy edge colouring of the pair list, so that no colour touches a grain twice.
#pragma once

#include <cstddef>

#include "neighbor_list.hpp"

namespace dem2d {

// Gives each pair, in list order, the smallest colour used by neither of its
// grains, then reorders the pairs by colour (stable) and fills colourStart.
// Depends only on the list order: the same list always gets the same colouring.
// grainCount: number of grains the indices refer to. xi is reordered along when
// it has one entry per pair, and left alone otherwise (the caller fills it).
void colourPairs(PairList& pairs, std::size_t grainCount);

}  // namespace dem2d
