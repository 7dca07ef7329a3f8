// A scene without friction stores no spin: the store drops its spin arrays, and nothing the
// frictionless kernels and integrator compute changes by a bit.
#include <doctest/doctest.h>

#include <numeric>

#include "core/neighbor_list.hpp"
#include "core/velocity_verlet.hpp"
#include "kernels/kernel_table.hpp"
#include "scene_fixtures.hpp"

using namespace dem2d;

namespace {

// The translational state and forces of two stores, compared bit for bit over the live grains.
bool sameTranslation(const ParticleStore& a, const ParticleStore& b) {
    if (a.size() != b.size()) return false;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (a.x[k] != b.x[k] || a.z[k] != b.z[k] || a.vx[k] != b.vx[k] || a.vz[k] != b.vz[k] || a.fx[k] != b.fx[k] ||
            a.fz[k] != b.fz[k] || a.radius[k] != b.radius[k] || a.invMass[k] != b.invMass[k] || a.id[k] != b.id[k])
            return false;
    return true;
}

// One evaluation of a kernel over the whole list, colour by colour (a SIMD batch never spans two).
ForceDiagnostics evaluate(const ContactKernel& k, const ContactParams& params, ParticleStore& s, PairList& pairs,
                          const PeriodicBox& box, double dt) {
    ForceDiagnostics diag;
    s.clearForces();
    if (!k.colourParallel()) {
        k.compute(params, s, pairs, box, dt, {0, pairs.size()}, diag);
        return diag;
    }
    for (std::size_t c = 0; c < pairs.colours(); ++c) k.compute(params, s, pairs, box, dt, {pairs.colourStart[c], pairs.colourStart[c + 1]}, diag);
    return diag;
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("a store without rotation holds no spin arrays and keeps every other field") {
        const PeriodicBox box{12, 12, true};
        const ParticleStore spinning = test::randomGas(40, box, 3);
        ParticleStore still = spinning;
        still.setRotation(false);
        CHECK_FALSE(still.hasRotation());
        CHECK(still.omega.empty());
        CHECK(still.torque.empty());
        CHECK(still.invInertia.empty());
        CHECK(still.omega.capacity() == 0);  // the memory is released, not only cleared
        CHECK(sameTranslation(spinning, still));
        CHECK(still.grain(5).omega == 0.0);
        CHECK(still.spinOf(5) == 0.0);
        CHECK(still.torqueOf(5) == 0.0);

        // adding and re-ordering work without the spin arrays, which stay absent
        GrainState g;
        g.x = 1;
        g.z = 2;
        g.omega = 7;  // dropped: the store keeps no spin
        g.mass = 2;
        const std::size_t added = still.add(g);
        CHECK(still.omega.empty());
        CHECK(still.grain(added).omega == 0.0);
        CHECK(still.grain(added).mass == 2.0);
        std::vector<std::uint32_t> reversed(still.size());
        std::iota(reversed.rbegin(), reversed.rend(), 0u);
        still.permute(reversed);
        CHECK(still.omega.empty());
        CHECK(still.x[0] == 1.0);
        CHECK(still.indexOfId(40) == 0);

        // switched back on: grains at rest in rotation, with the disk inertia add() gives
        ParticleStore back = spinning;
        back.setRotation(false);
        back.setRotation(true);
        REQUIRE(back.omega.size() == spinning.omega.size());
        for (std::size_t k = 0; k < spinning.size(); ++k) {
            CHECK(back.omega[k] == 0.0);
            CHECK(back.invInertia[k] == spinning.invInertia[k]);
        }
    }

    TEST_CASE("frictionless forces and integration are bitwise the same with and without spin arrays") {
        // A dense frictionless gas (inflated to packing ~0.7, contacts everywhere): every frictionless kernel
        // variant and the integrator, once on a store with spins and once on one without.
        const ContactParams params = deriveContactParams(test::paperContact(0.9, 0.0), 1.0);
        const PeriodicBox box{14, 14, true};
        ParticleStore withSpin = test::randomGas(110, box, 5);  // packing ~0.45
        for (std::size_t k = 0; k < withSpin.size(); ++k) withSpin.radius[k] *= 1.25;  // ~0.7: overlapping
        ParticleStore without = withSpin;
        without.setRotation(false);
        NeighborList listA(0.3), listB(0.3);
        listA.rebuild(withSpin, box);
        listB.rebuild(without, box);
        REQUIRE(sameTranslation(withSpin, without));  // the same Morton order
        const double dt = timeStep(params, 50);
        int variants = 0;
        for (const ContactKernel& kernel : contactKernels()) {
            if (kernel.friction != Friction::Off || !runsHere(kernel)) continue;
            CAPTURE(kernel.name);
            ++variants;
            const ForceDiagnostics da = evaluate(kernel, params, withSpin, listA.pairs(), box, dt);
            const ForceDiagnostics db = evaluate(kernel, params, without, listB.pairs(), box, dt);
            CHECK(da.contacts > 50);  // 77 pairs touch: every lane path is exercised
            CHECK(da.contacts == db.contacts);
            CHECK(sameTranslation(withSpin, without));
        }
        CHECK(variants >= 2);  // the reference and at least one SIMD variant
        kickAndDrift<Rotation::Off>(withSpin, box, dt, {0, withSpin.size()});
        kickAndDrift<Rotation::Off>(without, box, dt, {0, without.size()});
        CHECK(sameTranslation(withSpin, without));
        // integrating spins that are not there is refused, not undefined
        CHECK_THROWS_AS(halfKick<Rotation::On>(without, dt, {0, without.size()}), std::invalid_argument);
    }

    TEST_CASE("a frictionless simulation stores no spin -- a frictional one does") {
        const PeriodicBox box{12, 12, true};
        for (const double friction : {0.0, 0.4}) {
            CAPTURE(friction);
            const ContactParams params = deriveContactParams(test::paperContact(0.9, friction), 1.0);
            Simulation sim(test::randomGas(60, box, 9), box, params, test::stepSettings(params, 50));
            sim.run(200);
            CHECK(sim.store().hasRotation() == (friction > 0));
            CHECK(sim.store().omega.size() == (friction > 0 ? sim.store().paddedSize() : 0));
        }
    }
}
