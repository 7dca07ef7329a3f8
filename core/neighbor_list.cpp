// Verlet list rebuild: Morton sort, cell search, and transfer of contact history by stable ids.
#include "neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>

#include "cell_grid.hpp"
#include "load_time_clones.hpp"
#include "pair_colouring.hpp"
#include "stability_guard.hpp"

namespace dem2d {

namespace {

// The springs of the live contacts, found by the lower id of their grains: a bucket per id (ids are
// 0 .. n - 1), each holding the higher ids and the springs. Built by counting in O(contacts), where a
// sort of the contacts by key was the rebuild's largest sequential part once every contact carried
// a spring; a lookup scans one bucket (a grain has a few contacts). The springs found are the sort's:
// where a saved state names a pair twice, the smaller spring, as its lower_bound found.
class SpringsById {
public:
    SpringsById(std::span<const ContactRecord> live, std::size_t ids) : start_(ids + 2, 0) {
        for (const ContactRecord& c : live)
            if (c.idLow < ids) ++start_[c.idLow + 2];
        for (std::size_t k = 2; k < start_.size(); ++k) start_[k] += start_[k - 1];
        entries_.resize(start_.back());
        for (const ContactRecord& c : live)
            if (c.idLow < ids) entries_[start_[c.idLow + 1]++] = {c.idHigh, c.xi};  // start_[k + 1] ends at k's end
    }

    bool empty() const { return entries_.empty(); }

    // The spring of the pair (idLow, idHigh), 0 where it had none.
    double find(std::uint32_t idLow, std::uint32_t idHigh) const {
        bool found = false;
        double xi = 0;
        for (std::size_t e = start_[idLow]; e < start_[idLow + 1]; ++e)
            if (entries_[e].idHigh == idHigh && (!found || entries_[e].xi < xi)) {
                xi = entries_[e].xi;
                found = true;
            }
        return xi;
    }

private:
    struct Entry {
        std::uint32_t idHigh;
        double xi;
    };
    std::vector<std::size_t> start_;  // bucket k is [start_[k], start_[k + 1])
    std::vector<Entry> entries_;
};

// Pieces of the cell search and of the history transfer: enough to share among threads, few
// enough that joining them costs nothing measurable.
constexpr std::size_t c_searchCellsPerPiece = 256;
constexpr std::size_t c_pairsPerPiece = 8192;

}  // namespace

namespace {

// starts[0] = 0, non-decreasing, starts.back() = end; empty only where end is 0 and empty is allowed
void requireStarts(const std::vector<std::size_t>& starts, std::size_t end, const char* name) {
    if (starts.empty()) {
        if (end == 0) return;
        throw std::invalid_argument(std::string(name) + " is empty but must cover " + std::to_string(end) + " entries");
    }
    if (starts.front() != 0) throw std::invalid_argument(std::string(name) + " does not start at 0");
    if (!std::is_sorted(starts.begin(), starts.end())) throw std::invalid_argument(std::string(name) + " is not monotone");
    if (starts.back() != end)
        throw std::invalid_argument(std::string(name) + " ends at " + std::to_string(starts.back()) + ", not at " +
                                    std::to_string(end));
}

}  // namespace

void NeighborList::State::validate(const ParticleStore& store) const {
    const std::size_t n = store.size(), count = pairs.i.size();
    if (pairs.j.size() != count || pairs.xi.size() != count)
        throw std::invalid_argument("list.i, list.j and list.xi have different lengths");
    for (std::size_t p = 0; p < count; ++p) {
        const std::int64_t i = pairs.i[p], j = pairs.j[p];
        if (i < 0 || j < 0 || static_cast<std::size_t>(i) >= n || static_cast<std::size_t>(j) >= n)
            throw std::invalid_argument("list.i/list.j: pair " + std::to_string(p) + " names a grain outside the store");
        if (!(store.id[static_cast<std::size_t>(i)] < store.id[static_cast<std::size_t>(j)]))
            throw std::invalid_argument("list.i/list.j: pair " + std::to_string(p) + " does not have the smaller id at i");
        if (!std::isfinite(pairs.xi[p])) throw std::invalid_argument("list.xi: a spring that is not finite");
    }
    requireStarts(pairs.colourStart, count, "list.colour_start");
    requireStarts(pairs.blockSegmentStart, pairs.colours(), "list.block_segment_start");
    requireStarts(pairs.phaseBlockStart, pairs.blocks(), "list.phase_block_start");
    // what lets the kernels share SIMD lanes and threads: no grain twice in a segment, and the
    // blocks of a phase disjoint (a mark per grain: the segment, then the block, that last used it)
    std::vector<std::size_t> segmentOf(n, SIZE_MAX), blockOf(n, SIZE_MAX);
    for (std::size_t phase = 0; phase < pairs.phases(); ++phase)
        for (std::size_t b = pairs.phaseBlockStart[phase]; b < pairs.phaseBlockStart[phase + 1]; ++b)
            for (std::size_t seg = pairs.blockSegmentStart[b]; seg < pairs.blockSegmentStart[b + 1]; ++seg)
                for (std::size_t p = pairs.colourStart[seg]; p < pairs.colourStart[seg + 1]; ++p)
                    for (const std::int64_t g : {pairs.i[p], pairs.j[p]}) {
                        const auto k = static_cast<std::size_t>(g);
                        if (segmentOf[k] == seg)
                            throw std::invalid_argument("list.colour_start: grain " + std::to_string(store.id[k]) +
                                                        " appears twice in colour segment " + std::to_string(seg));
                        // a grain seen in another block of this phase: blockOf holds (phase, block) packed
                        const std::size_t mark = phase * (pairs.blocks() + 1) + b;
                        if (blockOf[k] != SIZE_MAX && blockOf[k] / (pairs.blocks() + 1) == phase && blockOf[k] != mark)
                            throw std::invalid_argument("list.phase_block_start: grain " + std::to_string(store.id[k]) +
                                                        " is in two blocks of phase " + std::to_string(phase));
                        segmentOf[k] = seg;
                        blockOf[k] = mark;
                    }
    if (x0.size() != n || z0.size() != n)
        throw std::invalid_argument("list.x0/list.z0: " + std::to_string(x0.size()) + " positions for " +
                                    std::to_string(n) + " grains");
    for (std::size_t k = 0; k < n; ++k)
        if (!std::isfinite(x0[k]) || !std::isfinite(z0[k]))
            throw std::invalid_argument("list.x0/list.z0: a position that is not finite");
    if (!std::isfinite(cutoff) || cutoff < 0) throw std::invalid_argument("list.cutoff is not a finite length");
    if (!std::isfinite(offset0)) throw std::invalid_argument("list.offset0 is not finite");
}

NeighborList::NeighborList(double skin) : skin_(skin) {
    if (!(skin > 0)) throw std::invalid_argument("neighbour skin must be positive");
}

bool NeighborList::needsRebuild(const ParticleStore& store, const PeriodicBox& box) const {
    const std::size_t n = store.size();
    if (x0_.size() != n) return true;
    return movedTooFar(store, box, 0, n);
}

namespace {

// PeriodicBox::minimumImage's number of periods, without a branch (0 inside half a period).
inline double imagePeriods(double d, double period) {
    const double periods = std::nearbyint(d / period);
    return std::abs(d) > 0.5 * period ? periods : 0.0;
}

// How many grains of [begin, end) moved (from the affine flow) by more than sqrt(limit2) since
// the build: the same arithmetic as minimumImage and the affine correction, written without
// branches and counted rather than stopped at the first (restrict arrays, an AVX2 clone chosen at
// load time) so that the loop vectorises. A list is usually still valid: the whole range is read.
template <bool periodicZ>
DEM2D_AVX2_CLONE std::size_t countMovedTooFar(
    const double* __restrict x, const double* __restrict z, const double* __restrict x0,
    const double* __restrict z0, const PeriodicBox box, double offsetChange, double limit2, std::size_t begin,
    std::size_t end) {
    std::size_t over = 0;
    for (std::size_t k = begin; k < end; ++k) {
        double dx = x[k] - x0[k], dz = z[k] - z0[k];
        if constexpr (periodicZ) {
            const double periods = imagePeriods(dz, box.lz);
            dz -= periods * box.lz;
            dx -= periods * box.shearOffset;
        }
        dx -= box.lx * imagePeriods(dx, box.lx);
        dx -= offsetChange * (z0[k] + 0.5 * dz - 0.5 * box.lz) / box.lz;  // 0 without shear
        over += !(dx * dx + dz * dz <= limit2) ? 1 : 0;  // a NaN counts: the rebuild then stops the run at once
    }
    return over;
}

}  // namespace

bool NeighborList::movedTooFar(const ParticleStore& store, const PeriodicBox& box, std::size_t begin,
                               std::size_t end) const {
    // Under Lees-Edwards shear, displacements are measured from the affine flow
    // u_x = gammadot (z - lz/2), and two neighbours (at most a cutoff apart in z)
    // drift apart affinely by at most |offset change| * cutoff / lz: the list stays
    // valid while 2 max|non-affine displacement| + that drift < skin. The criterion
    // does not depend on the box height. Without shear it is max|d| < skin / 2.
    const double offsetChange = box.shearDisplacement - offset0_;
    const double budget = 0.5 * (skin_ - std::abs(offsetChange) * cutoff_ / box.lz);
    if (budget <= 0) return true;
    const double limit2 = budget * budget;
    const std::size_t over =
        box.periodicZ ? countMovedTooFar<true>(store.x.data(), store.z.data(), x0_.data(), z0_.data(), box,
                                               offsetChange, limit2, begin, end)
                      : countMovedTooFar<false>(store.x.data(), store.z.data(), x0_.data(), z0_.data(), box,
                                                offsetChange, limit2, begin, end);
    return over > 0;
}

namespace {

// A grain whose position is not finite, or lies more than a million box lengths away, comes from a
// state that blew up between two guard checks: an instability (the step rethrows it with its number),
// before any position becomes a cell index.
void requireInBounds(const ParticleStore& store, const PeriodicBox& box, std::size_t k) {
    constexpr double c_farOut = 1e6;  // box lengths
    const double x = store.x[k], z = store.z[k];
    const double reachX = c_farOut * box.lx, reachZ = c_farOut * std::max(box.lz, 1.0);
    if (std::isfinite(x) && std::isfinite(z) && std::abs(x) < reachX && std::abs(z) < reachZ) return;
    throw InstabilityError(0, "position",
                           "grain " + std::to_string(store.id[k]) + " is at (" + std::to_string(x) + ", " +
                               std::to_string(z) + "): not finite, or a million box lengths away (the state blew up)");
}

}  // namespace

void NeighborList::rebuild(ParticleStore& store, const PeriodicBox& box, const ForEachPiece& forEach) {
    const std::size_t n = store.size();

    // live contacts before the re-sort, by stable ids; a seeded history (a saved state's springs)
    // replaces them
    const SpringsById springs(seeded_.empty() ? this->history(store) : seeded_, store.size());
    seeded_.clear();

    double maxRadius = 0, zMin = 0, zMax = 0;
    for (std::size_t k = 0; k < n; ++k) {
        requireInBounds(store, box, k);
        maxRadius = std::max(maxRadius, store.radius[k]);
        zMin = k == 0 ? store.z[k] : std::min(zMin, store.z[k]);
        zMax = k == 0 ? store.z[k] : std::max(zMax, store.z[k]);
    }
    const double cutoff = 2 * maxRadius + skin_;
    cutoff_ = cutoff;
    offset0_ = box.shearDisplacement;
    // a runtime failure, not a programming error: a box that a servo or a loaded state made too small
    if (box.lx < 2 * cutoff || (box.periodicZ && box.lz < 2 * cutoff))
        throw std::runtime_error("box period is shorter than twice the neighbour cutoff (grain diameter + skin)");

    const CellGrid grid(box, cutoff, zMin, zMax);
    std::vector<std::uint32_t> order, cellStart;
    grid.sortByCell(store, order, cellStart, forEach);
    store.permute(order, forEach);

    // the cell search, a piece per run of cell ranks, each into its own part; the parts joined in
    // rank order are the list a single pass over the ranks would make
    const std::size_t searchPieces = piecesOf(grid.cellCount(), c_searchCellsPerPiece);
    std::vector<std::vector<std::int64_t>> partI(searchPieces), partJ(searchPieces);
    forEach(searchPieces, [&](std::size_t piece) {
        std::vector<std::uint32_t> cells;
        const auto firstRank = static_cast<std::uint32_t>(piece * c_searchCellsPerPiece);
        const auto endRank = static_cast<std::uint32_t>(std::min<std::size_t>(grid.cellCount(), (piece + 1) * c_searchCellsPerPiece));
        for (std::uint32_t rank = firstRank; rank < endRank; ++rank) {
            grid.neighbourCells(rank, cells);
            for (std::uint32_t a = cellStart[rank]; a < cellStart[rank + 1]; ++a) {
                for (const std::uint32_t c : cells) {
                    for (std::uint32_t b = cellStart[c]; b < cellStart[c + 1]; ++b) {
                        if (b <= a) continue;  // each unordered pair once
                        double dx = store.x[a] - store.x[b];
                        double dz = store.z[a] - store.z[b];
                        box.minimumImage(dx, dz);
                        const double reach = store.radius[a] + store.radius[b] + skin_;
                        if (dx * dx + dz * dz >= reach * reach) continue;
                        if (store.invMass[a] == 0 && store.invMass[b] == 0) continue;  // two immovable grains
                        const bool aFirst = store.id[a] < store.id[b];
                        partI[piece].push_back(static_cast<std::int64_t>(aFirst ? a : b));
                        partJ[piece].push_back(static_cast<std::int64_t>(aFirst ? b : a));
                    }
                }
            }
        }
    });
    // joined at offsets known from the parts' sizes, a piece per part
    std::vector<std::size_t> partStart(searchPieces + 1, 0);
    for (std::size_t piece = 0; piece < searchPieces; ++piece) partStart[piece + 1] = partStart[piece] + partI[piece].size();
    pairs_.i.resize(partStart.back());
    pairs_.j.resize(partStart.back());
    forEach(searchPieces, [&](std::size_t piece) {
        std::copy(partI[piece].begin(), partI[piece].end(), pairs_.i.begin() + static_cast<std::ptrdiff_t>(partStart[piece]));
        std::copy(partJ[piece].begin(), partJ[piece].end(), pairs_.j.begin() + static_cast<std::ptrdiff_t>(partStart[piece]));
    });

    colourPairs(pairs_, n, forEach);
    touchingFirstInEachColour(store, box, forEach);
    pairs_.xi.assign(pairs_.size(), 0.0);
    if (!springs.empty()) {
        forEach(piecesOf(pairs_.size(), c_pairsPerPiece), [&](std::size_t piece) {
            const std::size_t end = std::min(pairs_.size(), (piece + 1) * c_pairsPerPiece);
            for (std::size_t p = piece * c_pairsPerPiece; p < end; ++p)
                pairs_.xi[p] = springs.find(store.id[pairs_.i[p]], store.id[pairs_.j[p]]);
        });
    }

    deriveSumRadii(store, forEach);
    x0_.assign(store.x.begin(), store.x.begin() + static_cast<std::ptrdiff_t>(n));
    z0_.assign(store.z.begin(), store.z.begin() + static_cast<std::ptrdiff_t>(n));
    ++rebuildCount_;
}

void NeighborList::deriveSumRadii(const ParticleStore& store, const ForEachPiece& forEach) {
    pairs_.sumRadii.resize(pairs_.size());
    forEach(piecesOf(pairs_.size(), c_pairsPerPiece), [&](std::size_t piece) {
        const std::size_t end = std::min(pairs_.size(), (piece + 1) * c_pairsPerPiece);
        for (std::size_t p = piece * c_pairsPerPiece; p < end; ++p)
            pairs_.sumRadii[p] = store.radius[static_cast<std::size_t>(pairs_.i[p])] +
                                 store.radius[static_cast<std::size_t>(pairs_.j[p])];
    });
}

void NeighborList::touchingFirstInEachColour(const ParticleStore& store, const PeriodicBox& box,
                                             const ForEachPiece& forEach) {
    // Most listed pairs are within the skin but not touching, and most contacts last longer
    // than a list does: with the touching pairs first, a SIMD batch is mostly all-touching or
    // all-open, and open batches are skipped after the distance test. Inside one colour no
    // grain appears twice, so this order changes no grain's summation order: forces and
    // trajectories are what they were, for every kernel.
    // one piece per colour segment: the segments are disjoint ranges of the list
    forEach(pairs_.colours(), [&](std::size_t c) {
        std::vector<std::int64_t> i, j;
        const std::size_t begin = pairs_.colourStart[c], end = pairs_.colourStart[c + 1];
        for (int touching = 1; touching >= 0; --touching)
            for (std::size_t p = begin; p < end; ++p) {
                const auto a = static_cast<std::size_t>(pairs_.i[p]), b = static_cast<std::size_t>(pairs_.j[p]);
                double dx = store.x[a] - store.x[b];
                double dz = store.z[a] - store.z[b];
                box.minimumImage(dx, dz);
                const double sumR = store.radius[a] + store.radius[b];
                if ((dx * dx + dz * dz < sumR * sumR) == (touching == 1)) {
                    i.push_back(pairs_.i[p]);
                    j.push_back(pairs_.j[p]);
                }
            }
        std::copy(i.begin(), i.end(), pairs_.i.begin() + static_cast<std::ptrdiff_t>(begin));
        std::copy(j.begin(), j.end(), pairs_.j.begin() + static_cast<std::ptrdiff_t>(begin));
    });
}

std::vector<ContactRecord> NeighborList::history(const ParticleStore& store) const {
    std::vector<ContactRecord> out;
    for (std::size_t p = 0; p < pairs_.size(); ++p)
        if (pairs_.xi[p] != 0.0) out.push_back({store.id[pairs_.i[p]], store.id[pairs_.j[p]], pairs_.xi[p]});
    return out;
}

}  // namespace dem2d
