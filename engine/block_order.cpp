// The contact stage's block order: predecessors by the last block to touch each grain; shares by grain.
#include "block_order.hpp"

#include <algorithm>

namespace dem2d {

void findBlockPredecessors(BlockOrder& order, const PairList& pairs, std::size_t grains) {
    const std::size_t blocks = pairs.blocks();
    order.lastBlockOf.assign(grains, -1);
    order.addedFor.assign(blocks, 0);
    order.predecessorStart.assign(1, 0);
    order.predecessors.clear();
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t first = pairs.colourStart[pairs.blockSegmentStart[b]];
        const std::size_t last = pairs.colourStart[pairs.blockSegmentStart[b + 1]];
        auto touch = [&](std::int64_t grain) {
            std::int32_t& previous = order.lastBlockOf[static_cast<std::size_t>(grain)];
            const auto p = static_cast<std::size_t>(previous);
            // the chain of a grain's blocks: the earlier ones precede its last one already
            if (previous >= 0 && p != b && order.addedFor[p] != b + 1) {
                order.addedFor[p] = static_cast<std::uint32_t>(b + 1);
                order.predecessors.push_back(static_cast<std::uint32_t>(p));
            }
            previous = static_cast<std::int32_t>(b);
        };
        for (std::size_t k = first; k < last; ++k) {
            touch(pairs.i[k]);
            touch(pairs.j[k]);
        }
        order.predecessorStart.push_back(static_cast<std::uint32_t>(order.predecessors.size()));
    }
}

void shareBlocks(BlockOrder& order, const PairList& pairs, std::span<const std::size_t> firstGrain) {
    const std::size_t members = firstGrain.size() - 1, blocks = pairs.blocks();
    order.shareStart.assign(members + 1, 0);
    order.sharePieces.clear();
    for (std::size_t m = 0; m < members; ++m) {
        for (std::size_t b = 0; b < blocks; ++b) {
            const std::size_t first = pairs.colourStart[pairs.blockSegmentStart[b]];
            const bool empty = first == pairs.colourStart[pairs.blockSegmentStart[b + 1]];
            // an empty block (a list read from a file may hold one) goes to the first share
            const std::size_t grain = empty ? 0 : static_cast<std::size_t>(pairs.i[first]);
            if (grain >= firstGrain[m] && grain < firstGrain[m + 1]) order.sharePieces.push_back(static_cast<std::uint32_t>(b));
        }
        order.shareStart[m + 1] = static_cast<std::uint32_t>(order.sharePieces.size());
    }
}

}  // namespace dem2d
