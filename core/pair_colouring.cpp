// Greedy edge colouring with a 64-bit colour mask per grain, then a stable counting sort.
#include "pair_colouring.hpp"

#include <bit>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace dem2d {

void colourPairs(PairList& pairs, std::size_t grainCount) {
    const std::size_t n = pairs.size();
    std::vector<std::uint64_t> used(grainCount, 0);
    std::vector<std::uint8_t> colour(n);
    int colours = 0;
    for (std::size_t p = 0; p < n; ++p) {
        const auto i = static_cast<std::size_t>(pairs.i[p]), j = static_cast<std::size_t>(pairs.j[p]);
        const std::uint64_t free = ~(used[i] | used[j]);
        if (free == 0) throw std::runtime_error("pair colouring needs more than 64 colours (a grain with > 64 neighbours)");
        const int c = std::countr_zero(free);
        colour[p] = static_cast<std::uint8_t>(c);
        used[i] |= std::uint64_t{1} << c;
        used[j] |= std::uint64_t{1} << c;
        colours = std::max(colours, c + 1);
    }
    pairs.colourStart.assign(static_cast<std::size_t>(colours) + 1, 0);
    for (std::size_t p = 0; p < n; ++p) ++pairs.colourStart[colour[p] + 1];
    for (int c = 0; c < colours; ++c) pairs.colourStart[c + 1] += pairs.colourStart[c];
    std::vector<std::size_t> next(pairs.colourStart.begin(), pairs.colourStart.end() - 1);
    const bool withHistory = pairs.xi.size() == n;
    PairList sorted;
    sorted.i.resize(n);
    sorted.j.resize(n);
    if (withHistory) sorted.xi.resize(n);
    for (std::size_t p = 0; p < n; ++p) {
        const std::size_t q = next[colour[p]]++;
        sorted.i[q] = pairs.i[p];
        sorted.j[q] = pairs.j[p];
        if (withHistory) sorted.xi[q] = pairs.xi[p];
    }
    pairs.i.swap(sorted.i);
    pairs.j.swap(sorted.j);
    if (withHistory) pairs.xi.swap(sorted.xi);
}

}  // namespace dem2d
