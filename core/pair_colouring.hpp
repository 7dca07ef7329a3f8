// Deterministic greedy edge colouring of the pair list, so that no colour touches a grain twice.
#pragma once

#include <cstddef>

#include "neighbor_list.hpp"

namespace dem2d {

// Cuts the list into blocks of c_blockPairs consecutive pairs; gives each pair, in
// list order, the smallest colour free at both its grains within its block; gives
// each block the smallest phase used by no earlier block sharing a grain; then
// reorders the pairs by (phase, block, colour), stably, and fills the PairList's
// segment, block and phase tables. Depends only on the list order.
// grainCount: number of grains the indices refer to. xi is reordered along when
// it has one entry per pair, and left alone otherwise (the caller fills it).
// The colours within blocks and the reordering run as pieces (forEach); only the phases, which
// depend on every earlier block, are one pass. The result is the same however the pieces run.
inline constexpr std::size_t c_blockPairs = 4096;
void colourPairs(PairList& pairs, std::size_t grainCount, const ForEachPiece& forEach = inOrder);

}  // namespace dem2d
