// Tangential contact history: kept across neighbour rebuilds and arbitrary re-orderings of the store.
#include <doctest/doctest.h>

#include <algorithm>
#include <map>
#include <numeric>

#include "core/random.hpp"
#include "kernels/reference_kernel.hpp"
#include "scenes/packing_preparation.hpp"
#include "scene_fixtures.hpp"

using namespace dem2d;

namespace {

// A frictional gas compressed until it has many live, loaded contacts.
Simulation loadedGas() {
    const ContactParams params = deriveContactParams(test::paperContact(0.9, 0.4), 1.0);
    const PeriodicBox box{14, 14, true};
    Simulation sim(test::randomGas(100, box, 5, 2.0), box, params, test::stepSettings(params, 50));
    PreparationSettings squeeze{0.05, 0.02, 1e-9, 16.0};
    compressToPressure(sim, 1.0, squeeze);
    return sim;
}

struct ForcesById {
    std::vector<double> fx, fz, torque;
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> xi;
};

ForcesById evaluate(const Simulation& sim, ParticleStore store, NeighborList list) {
    store.clearForces();
    ForceDiagnostics diag;
    referenceContactForces<ContactLaw::Hooke, Friction::Coulomb>(sim.contact(), store, list.pairs(), sim.box(), sim.dt(),
                                              {0, list.pairs().size()}, diag);
    ForcesById out;
    out.fx.resize(store.size());
    out.fz.resize(store.size());
    out.torque.resize(store.size());
    for (std::size_t k = 0; k < store.size(); ++k) {
        out.fx[store.id[k]] = store.fx[k];
        out.fz[store.id[k]] = store.fz[k];
        out.torque[store.id[k]] = store.torque[k];
    }
    for (const auto& c : list.history(store)) out.xi[{c.idLow, c.idHigh}] = c.xi;
    return out;
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("tangential history survives a rebuild and a re-sort: forces bitwise equal") {
        Simulation sim = loadedGas();
        NeighborList& list = sim.neighborList();
        list.rebuild(sim.store(), sim.box());  // sorted by (Morton cell, id)
        const auto live = list.history(sim.store());
        REQUIRE(live.size() > 20);

        const ForcesById before = evaluate(sim, sim.store(), list);

        // scramble the store, then let a fresh list rebuild from the ids alone
        ParticleStore scrambled = sim.store();
        std::vector<std::uint32_t> order(scrambled.size());
        std::iota(order.begin(), order.end(), 0u);
        Random random(99);
        for (std::size_t k = order.size() - 1; k > 0; --k)
            std::swap(order[k], order[static_cast<std::size_t>(random.uniform() * static_cast<double>(k + 1))]);
        scrambled.permute(order);
        NeighborList fresh(list.skin());
        fresh.seedHistory(live);
        fresh.rebuild(scrambled, sim.box());
        for (std::size_t k = 0; k < scrambled.size(); ++k) REQUIRE(scrambled.id[k] == sim.store().id[k]);

        const ForcesById after = evaluate(sim, scrambled, fresh);
        CHECK(before.fx == after.fx);  // exact comparison: bitwise equal
        CHECK(before.fz == after.fz);
        CHECK(before.torque == after.torque);
        CHECK(before.xi == after.xi);
    }

    TEST_CASE("each live contact keeps its exact xi when grains have moved and the list is rebuilt") {
        Simulation sim = loadedGas();
        NeighborList& list = sim.neighborList();
        const auto live = list.history(sim.store());
        REQUIRE(!live.empty());
        list.rebuild(sim.store(), sim.box());
        std::map<std::pair<std::uint32_t, std::uint32_t>, double> after;
        for (const auto& c : list.history(sim.store())) after[{c.idLow, c.idHigh}] = c.xi;
        CHECK(after.size() == live.size());
        for (const auto& c : live) CHECK(after[{c.idLow, c.idHigh}] == c.xi);
    }

    TEST_CASE("a seeded history keeps the smaller spring of a pair named twice and drops ids that name no listed pair") {
        // the rule the earlier sort-and-search transfer had (its lower_bound found the smaller of
        // two springs of one key), kept by the bucket lookup that replaced it
        Simulation sim = loadedGas();
        NeighborList& list = sim.neighborList();
        list.rebuild(sim.store(), sim.box());
        const auto live = list.history(sim.store());
        REQUIRE(live.size() > 2);
        std::vector<ContactRecord> seeded = live;
        seeded.push_back({live[0].idLow, live[0].idHigh, live[0].xi - 1.0});  // smaller: it wins
        seeded.push_back({live[1].idLow, live[1].idHigh, live[1].xi + 1.0});  // larger: the original stays
        const auto n = static_cast<std::uint32_t>(sim.store().size());
        seeded.push_back({n + 5, n + 6, 0.5});  // ids beyond the store
        seeded.push_back({live[2].idHigh, live[2].idLow, 0.25});  // the ids the wrong way round: no listed pair
        NeighborList fresh(list.skin());
        fresh.seedHistory(seeded);
        ParticleStore store = sim.store();
        fresh.rebuild(store, sim.box());
        std::map<std::pair<std::uint32_t, std::uint32_t>, double> after;
        for (const auto& c : fresh.history(store)) after[{c.idLow, c.idHigh}] = c.xi;
        CHECK(after.size() == live.size());
        CHECK(after[{live[0].idLow, live[0].idHigh}] == live[0].xi - 1.0);
        CHECK(after[{live[1].idLow, live[1].idHigh}] == live[1].xi);
        CHECK(after[{live[2].idLow, live[2].idHigh}] == live[2].xi);
    }

    TEST_CASE("a contact that opens drops its history") {
        // two grains pressed together then pulled apart: xi must return to 0
        const ContactParams params = deriveContactParams(test::paperContact(0.9, 0.4), 1.0);
        ParticleStore store;
        GrainState a, b;
        a.x = 5;
        a.z = 5;
        a.vx = 0.2;
        a.vz = 0.05;
        b.x = 5.99;
        b.z = 5;
        b.vx = -0.2;
        store.add(a);
        store.add(b);
        Simulation sim(std::move(store), PeriodicBox{20, 20, true}, params, test::stepSettings(params, 50));
        bool hadHistory = false;
        for (int k = 0; k < 2000; ++k) {
            sim.step();
            hadHistory = hadHistory || !sim.neighborList().history(sim.store()).empty();
        }
        CHECK(hadHistory);
        CHECK(sim.forces().contacts == 0);
        CHECK(sim.neighborList().history(sim.store()).empty());
    }
}
