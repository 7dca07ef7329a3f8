// Verlet half neighbour list with a skin, and the tangential history of each contact.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "aligned_allocator.hpp"
#include "for_each_piece.hpp"
#include "particle_store.hpp"
#include "periodic_box.hpp"

namespace dem2d {

// Candidate pairs (each unordered pair once). In every pair the grain at
// index i has the smaller stable id, so the sign of the tangential spring xi
// (defined with the normal pointing from j to i) never depends on storage order.
// The list is cut into spatial blocks of consecutive pairs (the build order follows
// the Morton cells), and ordered by (phase, block, colour):
// - a segment [colourStart[s], colourStart[s+1]) holds one colour of one block: no
//   grain appears twice in it, so its pairs can share SIMD lanes;
// - blocks of one phase share no grain, so they can run on different threads; the
//   segments of one block run one after the other, which keeps a block's grains in cache.
// Processing the segments in list order is always correct. Indices are 64-bit to
// feed SIMD gathers directly.
struct PairList {
    AlignedVector<std::int64_t> i, j;
    AlignedVector<double> xi;  // tangential elastic displacement (reduced, d); 0 = no contact yet
    // r_i + r_j (reduced, d), the distance below which the pair touches: derived from the store at
    // each build and restore, so that the SIMD kernel's distance pass loads it instead of gathering
    // both radii (never written to checkpoints)
    AlignedVector<double> sumRadii;
    std::vector<std::size_t> colourStart;        // segment s: pairs [colourStart[s], colourStart[s+1])
    std::vector<std::size_t> blockSegmentStart;  // block b: segments [blockSegmentStart[b], ...[b+1])
    std::vector<std::size_t> phaseBlockStart;    // phase k: blocks [phaseBlockStart[k], ...[k+1])
    std::size_t size() const { return i.size(); }
    std::size_t colours() const { return colourStart.empty() ? 0 : colourStart.size() - 1; }
    std::size_t blocks() const { return blockSegmentStart.empty() ? 0 : blockSegmentStart.size() - 1; }
    std::size_t phases() const { return phaseBlockStart.empty() ? 0 : phaseBlockStart.size() - 1; }
};

// A contact's tangential spring keyed by the stable ids of its grains.
struct ContactRecord {
    std::uint32_t idLow, idHigh;
    double xi;
};

class NeighborList {
public:
    // Everything the list holds, for checkpoints: restoring it continues bitwise.
    struct State {
        PairList pairs;
        AlignedVector<double> x0, z0;
        double cutoff = 0, offset0 = 0;
        std::size_t rebuildCount = 0;
        // Throws std::invalid_argument, naming the field (as a checkpoint names it: list.i, ...) and
        // the problem, unless this is a state the kernels can run on for this store: pair arrays of
        // one length, every index a grain of the store with the smaller id at i, springs finite,
        // segment, block and phase starts monotone from 0 to the list's end, no grain twice in a
        // colour segment nor in two blocks of one phase, positions at the build one per grain.
        void validate(const ParticleStore& store) const;
    };
    State state() const { return {pairs_, x0_, z0_, cutoff_, offset0_, rebuildCount_}; }
    // The list as saved, with its derived data recomputed from the store it belongs to.
    void restore(State s, const ParticleStore& store) {
        pairs_ = std::move(s.pairs);
        deriveSumRadii(store);
        x0_ = std::move(s.x0);
        z0_ = std::move(s.z0);
        cutoff_ = s.cutoff;
        offset0_ = s.offset0;
        rebuildCount_ = s.rebuildCount;
    }

    explicit NeighborList(double skin);

    double skin() const { return skin_; }

    // True when some grain moved more than half the skin since the last build.
    bool needsRebuild(const ParticleStore& store, const PeriodicBox& box) const;
    // The same test on grains [begin, end) only (the list must have been built).
    bool movedTooFar(const ParticleStore& store, const PeriodicBox& box, std::size_t begin, std::size_t end) const;

    // Sorts the grains by Morton cell, lists every pair closer than the sum of
    // radii plus the skin, and carries each live contact's xi over by stable ids. The Morton sort,
    // the cell search and its join, the colouring, the touching-first order, the history transfer
    // and the sums of radii run as pieces through forEach, each into its own part or range, joined
    // in a fixed order: the list is the same however they ran.
    void rebuild(ParticleStore& store, const PeriodicBox& box, const ForEachPiece& forEach = inOrder);

    // Springs to restore at the next rebuild (stable ids, idLow < idHigh), e.g. from a file;
    // they replace the list's own.
    void seedHistory(std::vector<ContactRecord> contacts) { seeded_ = std::move(contacts); }

    // Live contacts (xi != 0) by stable ids, in pair-list order.
    std::vector<ContactRecord> history(const ParticleStore& store) const;

    PairList& pairs() { return pairs_; }
    const PairList& pairs() const { return pairs_; }
    std::size_t rebuildCount() const { return rebuildCount_; }

private:
    // Within each colour segment, pairs touching now come first (stable); see the definition.
    void touchingFirstInEachColour(const ParticleStore& store, const PeriodicBox& box, const ForEachPiece& forEach);

    double skin_;
    void deriveSumRadii(const ParticleStore& store, const ForEachPiece& forEach = inOrder);
    PairList pairs_;
    std::vector<ContactRecord> seeded_;
    AlignedVector<double> x0_, z0_;  // positions at the last build
    double cutoff_ = 0;              // largest pair reach at the last build (reduced, d)
    double offset0_ = 0;             // Lees-Edwards shear displacement at the last build
    std::size_t rebuildCount_ = 0;
};

}  // namespace dem2d
