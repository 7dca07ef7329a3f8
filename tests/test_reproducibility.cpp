// A profile and a seed determine a run: identical outputs for the same seed, different for another.
#include <doctest/doctest.h>

#include "profile/profile_loader.hpp"
#include "run_fixtures.hpp"
#include "test_profiles.hpp"

using namespace dem2d;

namespace {

std::string finalState(const std::string& name, const std::vector<std::string>& overrides) {
    REQUIRE(test::runText(name,
                          "[scene]\ngrains = 40\nlx = 10.0\nlz = 10.0\n"
                          "[preparation]\nmax_time = 5.0\n[measure]\ntransient = 0.0\nduration = 1.0\n",
                          overrides) == 0);
    return test::readText(test::scratchDir(name) / "run" / "final.config");
}

}  // namespace

TEST_SUITE("determinism") {
    TEST_CASE("same profile and seed give bitwise the same final state and another seed does not") {
        const std::string a = finalState("seed1a", {"numerics.seed=1"});
        const std::string b = finalState("seed1b", {"numerics.seed=1"});
        const std::string c = finalState("seed2", {"numerics.seed=2"});
        CHECK(a.size() > 1000);
        CHECK(a == b);
        CHECK(a != c);
    }
}

#include <algorithm>

#include <omp.h>

namespace {

std::string finalWithThreads(const std::string& name, const char* profile, int threads) {
    omp_set_num_threads(threads);
    const std::string run = name + "-t" + std::to_string(threads);
    REQUIRE(dem2d::test::runText(run, profile) == 0);
    return dem2d::test::readText(dem2d::test::scratchDir(run) / "run" / "final.config") +
           dem2d::test::readText(dem2d::test::scratchDir(run) / "run" / "profiles.csv");
}

}  // namespace

TEST_SUITE("determinism") {
    TEST_CASE("the SIMD kernel on the thread team gives bitwise the same run on any thread count") {
        // Compares one thread with OMP_NUM_THREADS (the plain suite: at least 2); CTest's
        // determinism matrix runs it with OMP_NUM_THREADS = 2, 3, 4. Walls, body forces, the band
        // controller and Lees-Edwards images all take part.
        const int threads = std::max(2, omp_get_max_threads());
        for (const auto& [name, profile] : {std::pair{"threads-cell", test::profiles::threadedMicrorheometer}, {"threads-le", test::profiles::threadedShearBox}}) {
            const std::string scene = name;  // CAPTURE cannot take a structured binding (clang 14)
            CAPTURE(scene);
            CAPTURE(threads);
            const std::string one = finalWithThreads(name, profile, 1);
            CHECK(one.size() > 1000);
            CHECK(finalWithThreads(name, profile, threads) == one);
        }
        omp_set_num_threads(threads);
    }
}

#include <algorithm>
#include <set>

#include "engine/block_order.hpp"
#include "engine/thread_team.hpp"
#include "scenes/packing_preparation.hpp"
#include "scenes/scene.hpp"

namespace {

// A dense sheared box of 16000 grains: a compressed packing of 1000 grains tiled 4 x 4.
dem2d::Simulation largeShearedBox() {
    using namespace dem2d;
    static const std::pair<ParticleStore, PeriodicBox> packing = [] {
        RunProfile profile = loadProfileFromString("[scene]\ngrains = 1000\nlx = 46.0\nlz = 46.0\n", "large");
        PeriodicBox box{46.0, 46.0, true};
        Random random(7);
        const ContactParams contact = deriveContactParams(profile.contact, 1.0);
        Simulation sim(insertRandomGrains(profile.scene, box, random), box, contact, stepSettingsOf(profile, contact));
        PreparationSettings quick = profile.preparation;
        quick.maxStrainRate = 0.2;
        quick.maxTime = 8.0;
        compressToPressure(sim, 1.0, quick);
        PeriodicBox tiled = sim.box();
        ParticleStore store = tilePeriodically(sim.store(), tiled, 4, 4);
        return std::pair{std::move(store), tiled};
    }();
    RunProfile profile = loadProfileFromString("[numerics]\nkernel = \"simd\"\nparallel_min_grains = 0\n", "large");
    const ContactParams contact = deriveContactParams(profile.contact, 1.0);
    StepSettings step = stepSettingsOf(profile, contact);
    Simulation sim(packing.first, packing.second, contact, step);
    sim.setShearRate(0.05);
    sim.trackStressZZ(true);  // the kick's per-chunk sums take part
    return sim;
}

std::string stateAfterSteps(int threads, std::size_t& phases, std::size_t& blocks) {
    omp_set_num_threads(threads);
    dem2d::Simulation sim = largeShearedBox();
    sim.run(300);
    phases = sim.neighborList().pairs().phases();
    blocks = sim.neighborList().pairs().blocks();
    const dem2d::ParticleStore& s = sim.store();
    std::string bytes;
    for (const auto* field : {&s.x, &s.z, &s.vx, &s.vz, &s.omega, &s.fx, &s.fz, &s.torque})
        bytes.append(reinterpret_cast<const char*>(field->data()), s.size() * sizeof(double));
    const auto& xi = sim.neighborList().pairs().xi;
    bytes.append(reinterpret_cast<const char*>(xi.data()), xi.size() * sizeof(double));
    // the list itself: rebuilt on the parallel path (its pieces as a taskloop), pair for pair the same
    CHECK(sim.neighborList().rebuildCount() >= 2);
    for (const auto* index : {&sim.neighborList().pairs().i, &sim.neighborList().pairs().j})
        bytes.append(reinterpret_cast<const char*>(index->data()), index->size() * sizeof(std::int64_t));
    // sigma_zz from the step's sums: the same bits on every thread count, and the stress of the state
    const double zz = sim.stressZZ();
    CHECK(zz == doctest::Approx(sim.stress().zz).epsilon(1e-12));
    CHECK(zz < 0);
    bytes.append(reinterpret_cast<const char*>(&zz), sizeof zz);
    return bytes;
}

}  // namespace

TEST_SUITE("determinism") {
    TEST_CASE("16000 grains in several phases and blocks step bitwise the same on any thread count") {
        // The small systems above fit in one block of pairs; here the pair list spans >= 8 blocks in
        // >= 2 phases, so blocks of a phase really run on different threads (OMP_NUM_THREADS of them,
        // at least 2; the determinism matrix sets 2, 3, 4).
        const int threads = std::max(2, omp_get_max_threads());
        std::size_t phases = 0, blocks = 0;
        const std::string one = stateAfterSteps(1, phases, blocks);
        CAPTURE(phases);
        CAPTURE(blocks);
        CHECK(phases >= 2);
        CHECK(blocks >= 8);
        CHECK(stateAfterSteps(threads, phases, blocks) == one);
        omp_set_num_threads(threads);
    }

    TEST_CASE("steps on the thread team -- outside it -- inside a foreign region: bitwise alike") {
        // the two ways to run a step: on the team that run() (withThreadTeam) holds, and in order on
        // this thread, as a step outside a team and a step inside another OpenMP region take
        const int threads = std::max(2, omp_get_max_threads());
        omp_set_num_threads(threads);
        dem2d::Simulation team = largeShearedBox(), outside = largeShearedBox(), foreign = largeShearedBox();
        REQUIRE(team.parallelStep());
        team.run(60);
        for (int k = 0; k < 60; ++k) outside.step();
        dem2d::ThreadTeam region;  // another OpenMP region, which this simulation does not lead
        region.lead([&] { foreign.run(60); });
        for (const dem2d::Simulation* other : {&outside, &foreign}) {
            CHECK(other->store().x == team.store().x);
            CHECK(other->store().vx == team.store().vx);
            CHECK(other->store().fx == team.store().fx);
            CHECK(other->store().omega == team.store().omega);
            CHECK(other->neighborList().pairs().xi == team.neighborList().pairs().xi);
        }
    }

    TEST_CASE("the block order chains every two blocks that share a grain and no others") {
        // against a brute force over the 16000-grain box's blocks: b's predecessors share a grain
        // with b and come earlier; every earlier block sharing a grain with b is reached from b
        // through predecessors (so it finishes before b starts); the shares hold every block once
        dem2d::Simulation sim = largeShearedBox();
        const dem2d::PairList& pairs = sim.neighborList().pairs();
        dem2d::BlockOrder order;
        dem2d::findBlockPredecessors(order, pairs, sim.store().size());
        const std::size_t blocks = pairs.blocks();
        REQUIRE(blocks >= 8);
        std::vector<std::set<std::int64_t>> grains(blocks);
        for (std::size_t b = 0; b < blocks; ++b)
            for (std::size_t k = pairs.colourStart[pairs.blockSegmentStart[b]]; k < pairs.colourStart[pairs.blockSegmentStart[b + 1]]; ++k)
                grains[b].insert({pairs.i[k], pairs.j[k]});
        auto share = [&](std::size_t a, std::size_t b) {
            return std::any_of(grains[a].begin(), grains[a].end(), [&](std::int64_t g) { return grains[b].count(g) > 0; });
        };
        bool predecessorsShare = true, earlierReached = true;
        std::size_t edges = 0;
        for (std::size_t b = 0; b < blocks; ++b) {
            std::vector<char> reached(blocks, 0);
            std::vector<std::size_t> stack{b};
            while (!stack.empty()) {
                const std::size_t c = stack.back();
                stack.pop_back();
                for (std::uint32_t k = order.predecessorStart[c]; k < order.predecessorStart[c + 1]; ++k) {
                    const std::uint32_t p = order.predecessors[k];
                    if (c == b) {
                        ++edges;
                        predecessorsShare = predecessorsShare && p < b && share(p, b);
                    }
                    if (!reached[p]) stack.push_back(p);
                    reached[p] = 1;
                }
            }
            for (std::size_t a = 0; a < b; ++a)
                if (share(a, b) && !reached[a]) earlierReached = false;
        }
        CHECK(edges > 0);
        CHECK(predecessorsShare);
        CHECK(earlierReached);
        const std::vector<std::size_t> firstGrain{0, 5000, 11000, sim.store().size()};
        dem2d::shareBlocks(order, pairs, firstGrain);
        std::vector<std::uint32_t> all(order.sharePieces);
        std::sort(all.begin(), all.end());
        CHECK(all.size() == blocks);
        CHECK(std::adjacent_find(all.begin(), all.end()) == all.end());
        CHECK(order.shareStart.back() == blocks);
    }

    TEST_CASE("an exception thrown inside the thread team reaches the caller unchanged") {
        const int threads = std::max(2, omp_get_max_threads());
        omp_set_num_threads(threads);
        dem2d::Simulation sim = largeShearedBox();
        bool caught = false;
        try {
            sim.withThreadTeam([&] {
                sim.step();
                throw dem2d::InstabilityError(sim.steps(), "overlap", "planted");
            });
        } catch (const dem2d::InstabilityError& e) {
            caught = e.quantity() == "overlap" && e.step() == 1;
        }
        CHECK(caught);
    }

    TEST_CASE("stage timing on the thread team counts every step and leaves the trajectory bit for bit") {
        // the stage table's one runner times the stages on the thread that runs them
        const int threads = std::max(2, omp_get_max_threads());
        omp_set_num_threads(threads);
        dem2d::Simulation plain = largeShearedBox(), timed = largeShearedBox();
        timed.setStageTiming(true);
        plain.run(40);
        timed.run(40);
        const dem2d::StageTimes& t = timed.stageTimes();
        CHECK(t.steps == 40);
        CHECK(t.kickDrift > 0);
        CHECK(t.contacts > 0);
        CHECK(t.kick > 0);
        CHECK(plain.stageTimes().steps == 0);
        CHECK(plain.store().x == timed.store().x);
        CHECK(plain.store().vx == timed.store().vx);
        CHECK(plain.store().fx == timed.store().fx);
    }
}
