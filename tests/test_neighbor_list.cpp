// Verlet list against a brute-force O(N^2) search, periodic images included; Morton codes; store identity.
#include <doctest/doctest.h>

#include <algorithm>
#include <limits>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include "core/cell_grid.hpp"
#include "core/morton.hpp"
#include "core/neighbor_list.hpp"
#include "core/stability_guard.hpp"
#include "scene_fixtures.hpp"

using namespace dem2d;

namespace {

using PairSet = std::set<std::pair<std::uint32_t, std::uint32_t>>;

PairSet bruteForce(const ParticleStore& s, const PeriodicBox& box, double skin) {
    PairSet out;
    for (std::size_t a = 0; a < s.size(); ++a)
        for (std::size_t b = a + 1; b < s.size(); ++b) {
            double dx = s.x[a] - s.x[b], dz = s.z[a] - s.z[b];
            box.minimumImage(dx, dz);
            const double reach = s.radius[a] + s.radius[b] + skin;
            if (dx * dx + dz * dz < reach * reach) out.insert(std::minmax(s.id[a], s.id[b]));
        }
    return out;
}

// Independent oracle under Lees-Edwards shear: every image (m lx + k offset, k lz), k in {-1, 0, 1},
// m in {-2 ... 2} (an offset near lx puts the nearest image two periods along x).
PairSet shearedImagePairs(const ParticleStore& s, const PeriodicBox& box, double skin) {
    PairSet out;
    for (std::size_t a = 0; a < s.size(); ++a)
        for (std::size_t b = a + 1; b < s.size(); ++b) {
            double best = 1e300;
            for (int k = -1; k <= 1; ++k)
                for (int m = -2; m <= 2; ++m) {
                    const double dx = s.x[a] - (s.x[b] + m * box.lx + k * box.shearOffset);
                    const double dz = s.z[a] - (s.z[b] + k * box.lz);
                    best = std::min(best, dx * dx + dz * dz);
                }
            const double reach = s.radius[a] + s.radius[b] + skin;
            if (best < reach * reach) out.insert(std::minmax(s.id[a], s.id[b]));
        }
    return out;
}

// A random gas in a sheared box of width lx (height 9 d), its list built.
struct ShearedCase {
    PeriodicBox box;
    ParticleStore store;
    double skin = 0.4;
    NeighborList list{0.4};
};
ShearedCase shearedCase(double lx, std::size_t grains, std::uint64_t seed, double offset) {
    ShearedCase c;
    c.box = PeriodicBox{lx, 9.0, true};
    c.box.shearOffset = offset;
    c.box.shearVelocity = 0.5;  // marks the box as sheared
    c.store = test::randomGas(grains, PeriodicBox{lx, 9.0, true}, seed);
    c.list.rebuild(c.store, c.box);
    return c;
}

PairSet listed(const ParticleStore& s, const PairList& pairs) {
    PairSet out;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
        REQUIRE(s.id[pairs.i[p]] < s.id[pairs.j[p]]);  // orientation convention
        const bool inserted = out.insert({s.id[pairs.i[p]], s.id[pairs.j[p]]}).second;
        REQUIRE(inserted);  // no pair twice
    }
    return out;
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("Morton codes interleave bits") {
        CHECK(mortonCode(0, 0) == 0);
        CHECK(mortonCode(1, 0) == 1);
        CHECK(mortonCode(0, 1) == 2);
        CHECK(mortonCode(3, 3) == 15);
        CHECK(mortonCode(0xffff, 0) == 0x55555555u);
    }

    TEST_CASE("neighbour list equals brute force on random configurations with periodic images") {
        struct Case {
            double lx, lz;
            bool periodicZ;
            std::size_t n;
            double skin;
        };
        // small boxes (2-3 cells a side, where stencil cells repeat), tall, wide, walls-like (z open)
        const Case cases[] = {{5.0, 5.0, true, 10, 0.3},   {7.3, 6.1, true, 25, 0.5}, {30, 8, true, 150, 0.3},
                              {9, 40, true, 200, 0.2},      {20, 20, false, 250, 0.3}, {6.5, 30, false, 60, 0.7},
                              {40, 40, true, 900, 0.3}};
        for (const auto& c : cases) {
            for (std::uint64_t seed = 1; seed <= 3; ++seed) {
                CAPTURE(c.lx);
                CAPTURE(c.lz);
                CAPTURE(seed);
                const PeriodicBox box{c.lx, c.lz, c.periodicZ};
                ParticleStore store = test::randomGas(c.n, PeriodicBox{c.lx, c.lz, true}, seed);
                // overlaps allowed too: jitter some grains onto others
                for (std::size_t k = 0; k + 1 < store.size(); k += 7) store.x[k] = store.x[k + 1] + 0.3;
                for (std::size_t k = 0; k < store.size(); ++k) box.wrap(store.x[k], store.z[k]);
                NeighborList list(c.skin);
                list.rebuild(store, box);
                CHECK(listed(store, list.pairs()) == bruteForce(store, box, c.skin));
            }
        }
    }

    TEST_CASE("each listed pair carries its sum of radii after a build and after a restore") {
        // the SIMD distance pass reads r_i + r_j from the list: it must be the store's sum, pair by
        // pair, also when the list comes back from a checkpoint (which does not save it)
        const PeriodicBox box{20, 20, true};
        ParticleStore store = test::randomGas(250, box, 4);
        NeighborList list(0.3);
        list.rebuild(store, box);
        auto expected = [&](const PairList& pairs) {
            std::vector<double> sums;
            for (std::size_t p = 0; p < pairs.size(); ++p)
                sums.push_back(store.radius[static_cast<std::size_t>(pairs.i[p])] +
                               store.radius[static_cast<std::size_t>(pairs.j[p])]);
            return sums;
        };
        REQUIRE(list.pairs().size() > 50);
        const std::vector<double> built(list.pairs().sumRadii.begin(), list.pairs().sumRadii.end());
        CHECK(built == expected(list.pairs()));
        NeighborList::State saved = list.state();
        saved.pairs.sumRadii.clear();  // as read from a checkpoint
        NeighborList restored(0.3);
        restored.restore(std::move(saved), store);
        const std::vector<double> back(restored.pairs().sumRadii.begin(), restored.pairs().sumRadii.end());
        CHECK(back == expected(restored.pairs()));
    }

    TEST_CASE("under Lees-Edwards shear the list equals an explicit search over sheared images") {
        for (double offset : {0.0, 0.37, 3.9, 7.99}) {
            CAPTURE(offset);
            const ShearedCase c = shearedCase(8.0, 60, 31, offset);
            CHECK(listed(c.store, c.list.pairs()) == shearedImagePairs(c.store, c.box, c.skin));
        }
    }

    TEST_CASE("under Lees-Edwards shear a wide box's list equals the explicit search -- the shifted columns suffice") {
        // 40 d wide: 25 columns, so the row across the sheared boundary is searched by its shifted
        // columns alone (a narrow box lists the whole row); offsets on and between column edges
        for (double offset : {0.0, 1.6, 3.3, 17.05, 39.99}) {
            CAPTURE(offset);
            const ShearedCase c = shearedCase(40.0, 220, 77, offset);
            const PairSet expected = shearedImagePairs(c.store, c.box, c.skin);
            CHECK(expected.size() > 100);
            CHECK(listed(c.store, c.list.pairs()) == expected);
        }
    }

    TEST_CASE("a position that is no longer finite is an instability at the rebuild -- never a cell index") {
        // issue 39 (4): a NaN position reached CellGrid::cellRankOf and was cast to an index (a segfault)
        const PeriodicBox box{10, 10, true};
        for (const double bad : {std::nan(""), std::numeric_limits<double>::infinity(), 1e300}) {
            CAPTURE(bad);
            ParticleStore store = test::randomGas(30, box, 4);
            store.x[5] = bad;
            NeighborList list(0.4);
            CHECK_THROWS_AS(list.rebuild(store, box), InstabilityError);
        }
    }

    TEST_CASE("under shear a tall cell does not rebuild more often than a short one") {
        // Rows of grains 1.5 d apart (never touching) carried exactly by the affine
        // flow: only the affine drift between neighbours, gammadot * cutoff * t, uses
        // up the skin, so the rebuild count must not depend on the height. A
        // lab-frame criterion would rebuild 4 times more often in the 4x taller cell.
        auto rebuilds = [](double height) {
            const ContactParams params = deriveContactParams(test::paperContact(0.9, 0.4), 1.0);
            PeriodicBox box{10, height, true};
            ParticleStore store;
            const double gammadot = 0.5;
            for (int row = 0; row * 1.5 < height - 1; ++row)
                for (int col = 0; col < 8; ++col) {
                    GrainState g;
                    g.x = 1.25 * col + 0.3 * row;
                    g.z = 0.75 + 1.5 * row;
                    g.vx = gammadot * (g.z - 0.5 * height);
                    store.add(g);
                }
            Simulation sim(std::move(store), box, params, test::stepSettings(params, 50));
            sim.setShearRate(gammadot);
            const std::size_t before = sim.neighborList().rebuildCount();
            sim.run(20000);
            return sim.neighborList().rebuildCount() - before;
        };
        const std::size_t shortCell = rebuilds(10), tallCell = rebuilds(40);
        CAPTURE(shortCell);
        CAPTURE(tallCell);
        CHECK(shortCell > 5);
        CHECK(tallCell <= shortCell + 1);
        MESSAGE("rebuilds over 20000 steps: short cell " << shortCell << ", tall cell " << tallCell);
    }

    TEST_CASE("rebuild is triggered by a displacement beyond half the skin across periodic wrap") {
        const PeriodicBox box{10, 10, true};
        ParticleStore store = test::randomGas(30, box, 4);
        NeighborList list(0.4);
        list.rebuild(store, box);
        CHECK_FALSE(list.needsRebuild(store, box));
        const std::size_t k = 3;
        store.x[k] += 0.19;
        CHECK_FALSE(list.needsRebuild(store, box));
        store.x[k] += 0.02;
        CHECK(list.needsRebuild(store, box));
        // a move across the periodic boundary counts by its minimum image
        store.x[k] -= 0.21;
        store.x[k] += 10.0;
        CHECK_FALSE(list.needsRebuild(store, box));
    }

    TEST_CASE("grains sorted by Morton cell keep their identity") {
        const PeriodicBox box{20, 20, true};
        ParticleStore store = test::randomGas(200, box, 8);
        const ParticleStore original = store;
        NeighborList list(0.3);
        list.rebuild(store, box);
        const CellGrid grid(box, 1.2 + 0.3, 0, 20);
        std::uint32_t previous = 0;
        bool reordered = false;
        for (std::size_t k = 0; k < store.size(); ++k) {
            const std::size_t was = original.indexOfId(store.id[k]);
            reordered = reordered || was != k;
            CHECK(store.x[k] == original.x[was]);
            CHECK(store.radius[k] == original.radius[was]);
            CHECK(store.indexOfId(store.id[k]) == k);
            const std::uint32_t rank = grid.cellRankOf(store.x[k], store.z[k]);
            CHECK(rank >= previous);  // non-decreasing Morton cell rank
            previous = rank;
        }
        CHECK(reordered);
    }

    TEST_CASE("the counting sort by cell equals sorting by cell rank then id however its pieces run") {
        // 20000 grains at random places (a sort needs no overlap check) over 96 x 96 cells: three
        // pieces of the binning (8192 grains each) and three of the sorts within cells (4096 cells),
        // about two grains per cell; ids scrambled against indices
        const PeriodicBox box{240, 240, true};
        ParticleStore store;
        Random random(11);
        for (int k = 0; k < 20000; ++k) {
            GrainState g;
            g.radius = 0.5;
            g.x = random.uniform(0, box.lx);
            g.z = random.uniform(0, box.lz);
            g.omega = random.uniform(-1, 1);
            store.add(g);
        }
        std::vector<std::uint32_t> shuffle(store.size());
        std::iota(shuffle.begin(), shuffle.end(), 0u);
        std::mt19937 rng(5);
        std::shuffle(shuffle.begin(), shuffle.end(), rng);
        store.permute(shuffle);
        const CellGrid grid(box, 2.5, 0, 240);
        REQUIRE(grid.cellCount() > 2 * 4096);
        std::vector<std::uint32_t> expected(store.size());
        std::iota(expected.begin(), expected.end(), 0u);
        std::sort(expected.begin(), expected.end(), [&](std::uint32_t a, std::uint32_t b) {
            const auto ra = grid.cellRankOf(store.x[a], store.z[a]), rb = grid.cellRankOf(store.x[b], store.z[b]);
            return ra != rb ? ra < rb : store.id[a] < store.id[b];
        });
        for (const ForEachPiece& forEach : {ForEachPiece(inOrder), ForEachPiece(test::backwards)}) {
            std::vector<std::uint32_t> order, cellStart;
            grid.sortByCell(store, order, cellStart, forEach);
            CHECK(order == expected);
            REQUIRE(cellStart.size() == grid.cellCount() + 1);
            CHECK(cellStart.back() == store.size());
            std::size_t outsideTheirCell = 0;
            for (std::size_t k = 0; k < order.size(); ++k) {
                const auto rank = grid.cellRankOf(store.x[order[k]], store.z[order[k]]);
                outsideTheirCell += !(cellStart[rank] <= k && k < cellStart[rank + 1]);
            }
            CHECK(outsideTheirCell == 0);
        }
        // the arrays permuted piece by piece, in any order, equal the permutation done in order
        ParticleStore a = store, b = store;
        a.permute(expected);
        b.permute(expected, test::backwards);
        CHECK(std::equal(a.x.begin(), a.x.end(), b.x.begin()));
        CHECK(std::equal(a.omega.begin(), a.omega.end(), b.omega.begin()));
        CHECK(std::equal(a.id.begin(), a.id.end(), b.id.begin()));
        std::size_t misindexed = 0;
        for (std::size_t k = 0; k < a.size(); ++k) misindexed += b.indexOfId(b.id[k]) != k;
        CHECK(misindexed == 0);
    }

    TEST_CASE("store arrays are 64-byte aligned and padded to the widest SIMD width") {
        ParticleStore store = test::randomGas(37, PeriodicBox{20, 20, true}, 2);
        CHECK(store.paddedSize() % ParticleStore::c_lanePadding == 0);
        CHECK(store.paddedSize() >= store.size());
        CHECK(reinterpret_cast<std::uintptr_t>(store.x.data()) % 64 == 0);
        CHECK(reinterpret_cast<std::uintptr_t>(store.invMass.data()) % 64 == 0);
        for (std::size_t k = store.size(); k < store.paddedSize(); ++k) {
            CHECK(store.radius[k] == 0);
            CHECK(store.invMass[k] == 0);
        }
    }
}
