// Two-level deterministic colouring: pair colours inside spatial blocks, phases across blocks.
#include "pair_colouring.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <stdexcept>
#include <utility>
#include <vector>

namespace dem2d {

namespace {

// Smallest bit not set in mask; throws if all 64 are taken.
int firstFree(std::uint64_t mask, const char* what) {
    if (~mask == 0) throw std::runtime_error(std::string("pair colouring needs more than 64 ") + what);
    return std::countr_zero(~mask);
}

constexpr std::size_t c_maxColours = 64;
// at most this many runs of blocks colour at once, each with a mask per grain it names
constexpr std::size_t c_colouringPieces = 8;

struct BlockColours {
    std::vector<std::uint8_t> colour;        // per pair
    std::vector<std::uint32_t> countOf;      // per block and colour: pairs of that colour
    std::vector<std::uint8_t> coloursUsed;   // per block: highest colour + 1
};

// The lowest and highest grain index that pairs [begin, end) name (begin < end).
std::pair<std::size_t, std::size_t> grainRange(const PairList& pairs, std::size_t begin, std::size_t end) {
    std::int64_t lowest = pairs.i[begin], highest = pairs.i[begin];
    for (std::size_t p = begin; p < end; ++p) {
        lowest = std::min({lowest, pairs.i[p], pairs.j[p]});
        highest = std::max({highest, pairs.i[p], pairs.j[p]});
    }
    return {static_cast<std::size_t>(lowest), static_cast<std::size_t>(highest)};
}

// Each pair, in list order, the smallest colour free at both its grains within its block. A
// block's colours depend on its own pairs only, so runs of blocks colour as independent pieces.
BlockColours colourWithinBlocks(const PairList& pairs, std::size_t blocks, const ForEachPiece& forEach) {
    const std::size_t n = pairs.size();
    BlockColours out{std::vector<std::uint8_t>(n), std::vector<std::uint32_t>(blocks * c_maxColours, 0),
                     std::vector<std::uint8_t>(blocks, 0)};
    const std::size_t pieces = std::min(blocks, c_colouringPieces);
    forEach(pieces, [&](std::size_t piece) {
        const std::size_t firstBlock = piece * blocks / pieces, lastBlock = (piece + 1) * blocks / pieces;
        // the masks of the grains this piece's pairs name only (they are near in the cell order):
        // zeroing a mask per grain of the whole store for each piece would cost more than it colours
        const auto [lowest, highest] = grainRange(pairs, firstBlock * c_blockPairs, std::min(n, lastBlock * c_blockPairs));
        std::vector<std::uint64_t> used(highest + 1 - lowest, 0);
        std::vector<std::size_t> touched;
        for (std::size_t b = firstBlock; b < lastBlock; ++b) {
            const std::size_t begin = b * c_blockPairs, end = std::min(n, begin + c_blockPairs);
            touched.clear();
            for (std::size_t p = begin; p < end; ++p) {
                const auto i = static_cast<std::size_t>(pairs.i[p]) - lowest, j = static_cast<std::size_t>(pairs.j[p]) - lowest;
                const int c = firstFree(used[i] | used[j], "colours (a grain with > 64 neighbours)");
                out.colour[p] = static_cast<std::uint8_t>(c);
                ++out.countOf[b * c_maxColours + static_cast<std::size_t>(c)];
                for (const std::size_t g : {i, j}) {
                    if (used[g] == 0) touched.push_back(g);
                    used[g] |= std::uint64_t{1} << c;
                }
                out.coloursUsed[b] = std::max(out.coloursUsed[b], static_cast<std::uint8_t>(c + 1));
            }
            for (const std::size_t g : touched) used[g] = 0;
        }
    });
    return out;
}

// Each block, in list order, the smallest phase used by no earlier block sharing a grain: one pass.
std::vector<std::uint8_t> phasesOfBlocks(const PairList& pairs, std::size_t blocks, std::size_t grainCount) {
    const std::size_t n = pairs.size();
    std::vector<std::uint8_t> phase(blocks);
    std::vector<std::uint64_t> blockPhases(grainCount, 0);
    for (std::size_t b = 0; b < blocks; ++b) {
        const std::size_t begin = b * c_blockPairs, end = std::min(n, begin + c_blockPairs);
        std::uint64_t conflicting = 0;
        for (std::size_t p = begin; p < end; ++p)
            conflicting |= blockPhases[static_cast<std::size_t>(pairs.i[p])] | blockPhases[static_cast<std::size_t>(pairs.j[p])];
        const int k = firstFree(conflicting, "phases");
        phase[b] = static_cast<std::uint8_t>(k);
        for (std::size_t p = begin; p < end; ++p) {
            blockPhases[static_cast<std::size_t>(pairs.i[p])] |= std::uint64_t{1} << k;
            blockPhases[static_cast<std::size_t>(pairs.j[p])] |= std::uint64_t{1} << k;
        }
    }
    return phase;
}

}  // namespace

void colourPairs(PairList& pairs, std::size_t grainCount, const ForEachPiece& forEach) {
    const std::size_t n = pairs.size();
    const std::size_t blocks = piecesOf(n, c_blockPairs);
    const BlockColours coloured = colourWithinBlocks(pairs, blocks, forEach);
    const std::vector<std::uint8_t> phase = phasesOfBlocks(pairs, blocks, grainCount);
    const int phases = blocks == 0 ? 0 : *std::max_element(phase.begin(), phase.end()) + 1;

    // stable order by (phase, block, colour): blocks by phase, then pairs inside each block by
    // colour. Where each block's pairs and segments go is known before any moves, so blocks move
    // as independent pieces.
    std::vector<std::size_t> blockOrder;
    pairs.phaseBlockStart.assign(1, 0);
    for (int k = 0; k < phases; ++k) {
        for (std::size_t b = 0; b < blocks; ++b)
            if (phase[b] == k) blockOrder.push_back(b);
        pairs.phaseBlockStart.push_back(blockOrder.size());
    }
    std::vector<std::size_t> firstPair(blocks + 1, 0), firstSegment(blocks + 1, 0);  // by position in blockOrder
    for (std::size_t o = 0; o < blocks; ++o) {
        const std::size_t b = blockOrder[o];
        const std::size_t begin = b * c_blockPairs, end = std::min(n, begin + c_blockPairs);
        std::size_t segments = 0;
        for (std::size_t c = 0; c < c_maxColours; ++c) segments += coloured.countOf[b * c_maxColours + c] > 0;
        firstPair[o + 1] = firstPair[o] + (end - begin);
        firstSegment[o + 1] = firstSegment[o] + segments;
    }
    const bool withHistory = pairs.xi.size() == n;
    PairList sorted;
    sorted.i.resize(n);
    sorted.j.resize(n);
    if (withHistory) sorted.xi.resize(n);
    sorted.colourStart.assign(firstSegment[blocks] + 1, 0);
    sorted.blockSegmentStart.assign(firstSegment.begin(), firstSegment.end());
    forEach(blocks, [&](std::size_t o) {
        const std::size_t b = blockOrder[o];
        const std::size_t begin = b * c_blockPairs, end = std::min(n, begin + c_blockPairs);
        // each colour's first position from the block's counts, then one pass places every pair
        // (in list order within its colour)
        std::array<std::size_t, c_maxColours> next{};
        std::size_t q = firstPair[o], segment = firstSegment[o];
        for (std::size_t c = 0; c < coloured.coloursUsed[b]; ++c) {
            next[c] = q;
            const std::uint32_t count = coloured.countOf[b * c_maxColours + c];
            if (count > 0) sorted.colourStart[++segment] = q += count;
        }
        for (std::size_t p = begin; p < end; ++p) {
            const std::size_t to = next[coloured.colour[p]]++;
            sorted.i[to] = pairs.i[p];
            sorted.j[to] = pairs.j[p];
            if (withHistory) sorted.xi[to] = pairs.xi[p];
        }
    });
    pairs.i.swap(sorted.i);
    pairs.j.swap(sorted.j);
    if (withHistory) pairs.xi.swap(sorted.xi);
    pairs.colourStart.swap(sorted.colourStart);
    pairs.blockSegmentStart.swap(sorted.blockSegmentStart);
}

}  // namespace dem2d
