// The contact stage's pair blocks as one loop of pieces that keeps the list's order where it
// matters. A block may run once, for each of its grains, the last earlier block (in the list's
// phase-major order) that touched the grain has finished. Then every grain takes its forces block
// by block in list order, as on one thread, so the sums are bitwise those of the phase-by-phase
// loop, while blocks of different colour phases overlap wherever they share no grain (no barrier
// per phase: issue 23's "a block runs as soon as its inputs are final").
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/neighbor_list.hpp"
#include "thread_team.hpp"

namespace dem2d {

struct BlockOrder {
    std::vector<std::uint32_t> predecessorStart;  // block b: predecessors[predecessorStart[b] .. [b + 1])
    std::vector<std::uint32_t> predecessors;
    std::vector<std::uint32_t> shareStart;   // member m: sharePieces[shareStart[m] .. [m + 1])
    std::vector<std::uint32_t> sharePieces;  // each member's blocks, increasing
    std::size_t builtForRebuild = static_cast<std::size_t>(-1);  // NeighborList::rebuildCount
    std::vector<std::int32_t> lastBlockOf;  // scratch: per grain, the last block seen to touch it
    std::vector<std::uint32_t> addedFor;    // scratch: per block, the block it was last added for + 1

    PieceOrder pieces() const { return {predecessorStart.data(), predecessors.data(), shareStart.data(), sharePieces.data()}; }
};

// Each block's predecessors in the list order (pairs.blocks() of them; a block's own grains twice
// count once). O(pairs).
void findBlockPredecessors(BlockOrder& order, const PairList& pairs, std::size_t grains);

// Member m's share: the blocks whose first pair's grain i lies in [firstGrain[m], firstGrain[m + 1])
// (firstGrain: members + 1 entries, increasing, the last past every grain), in block order.
void shareBlocks(BlockOrder& order, const PairList& pairs, std::span<const std::size_t> firstGrain);

}  // namespace dem2d
