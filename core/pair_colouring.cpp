// Two-level deterministic colouring: pair colours inside spatial blocks, phases across blocks.
#include "pair_colouring.hpp"

#include <bit>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace dem2d {

namespace {

// Smallest bit not set in mask; throws if all 64 are taken.
int firstFree(std::uint64_t mask, const char* what) {
    if (~mask == 0) throw std::runtime_error(std::string("pair colouring needs more than 64 ") + what);
    return std::countr_zero(~mask);
}

}  // namespace

void colourPairs(PairList& pairs, std::size_t grainCount) {
    const std::size_t n = pairs.size();
    const std::size_t blocks = (n + c_blockPairs - 1) / c_blockPairs;
    std::vector<std::uint8_t> colour(n);
    std::vector<std::uint8_t> phase(blocks);
    std::vector<std::uint64_t> used(grainCount, 0), blockPhases(grainCount, 0);
    std::vector<std::size_t> touched;
    int phases = 0, coloursPerBlock = 0;
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t begin = b * c_blockPairs, end = std::min(n, begin + c_blockPairs);
        touched.clear();
        std::uint64_t conflicting = 0;
        for (std::size_t p = begin; p < end; ++p) {
            const auto i = static_cast<std::size_t>(pairs.i[p]), j = static_cast<std::size_t>(pairs.j[p]);
            const int c = firstFree(used[i] | used[j], "colours (a grain with > 64 neighbours)");
            colour[p] = static_cast<std::uint8_t>(c);
            for (const std::size_t g : {i, j}) {
                if (used[g] == 0) touched.push_back(g);
                used[g] |= std::uint64_t{1} << c;
            }
            coloursPerBlock = std::max(coloursPerBlock, c + 1);
            conflicting |= blockPhases[i] | blockPhases[j];
        }
        const int k = firstFree(conflicting, "phases");
        phase[b] = static_cast<std::uint8_t>(k);
        phases = std::max(phases, k + 1);
        for (const std::size_t g : touched) {
            used[g] = 0;
            blockPhases[g] |= std::uint64_t{1} << k;
        }
    }

    // stable order by (phase, block, colour): blocks by phase, then pairs inside each block by colour
    std::vector<std::size_t> blockOrder;
    pairs.phaseBlockStart.assign(1, 0);
    for (int k = 0; k < phases; ++k) {
        for (std::size_t b = 0; b < blocks; ++b)
            if (phase[b] == k) blockOrder.push_back(b);
        pairs.phaseBlockStart.push_back(blockOrder.size());
    }
    const bool withHistory = pairs.xi.size() == n;
    PairList sorted;
    sorted.i.resize(n);
    sorted.j.resize(n);
    if (withHistory) sorted.xi.resize(n);
    sorted.colourStart.assign(1, 0);
    sorted.blockSegmentStart.assign(1, 0);
    std::size_t q = 0;
    for (const std::size_t b : blockOrder) {
        const std::size_t begin = b * c_blockPairs, end = std::min(n, begin + c_blockPairs);
        for (int c = 0; c < coloursPerBlock; ++c) {
            const std::size_t segmentBegin = q;
            for (std::size_t p = begin; p < end; ++p) {
                if (colour[p] != c) continue;
                sorted.i[q] = pairs.i[p];
                sorted.j[q] = pairs.j[p];
                if (withHistory) sorted.xi[q] = pairs.xi[p];
                ++q;
            }
            if (q > segmentBegin) sorted.colourStart.push_back(q);
        }
        sorted.blockSegmentStart.push_back(sorted.colourStart.size() - 1);
    }
    pairs.i.swap(sorted.i);
    pairs.j.swap(sorted.j);
    if (withHistory) pairs.xi.swap(sorted.xi);
    pairs.colourStart.swap(sorted.colourStart);
    pairs.blockSegmentStart.swap(sorted.blockSegmentStart);
}

}  // namespace dem2d
