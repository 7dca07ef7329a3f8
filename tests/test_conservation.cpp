// Conservation laws: energy of an elastic frictionless gas, linear and angular momentum.
#include <doctest/doctest.h>

#include <cmath>

#include "core/observables.hpp"
#include "core/random.hpp"
#include "core/velocity_verlet.hpp"
#include "scene_fixtures.hpp"

using namespace dem2d;

namespace {

// The largest |E / E_0 - 1| over 100 blocks of 1000 steps (kinetic + elastic energy, the law's own
// elastic energy), and how many contacts the blocks' last steps saw.
std::pair<double, std::size_t> energyExcursion(Simulation& sim) {
    auto energy = [&] {
        return kineticEnergy(sim.store()) + elasticEnergy(sim.store(), sim.neighborList().pairs(), sim.box(), sim.contact());
    };
    const double e0 = energy();
    double worst = 0;
    std::size_t collisionsSeen = 0;
    for (int block = 0; block < 100; ++block) {
        sim.run(1000);
        collisionsSeen += sim.forces().contacts;
        worst = std::max(worst, std::abs(energy() / e0 - 1));
    }
    return {worst, collisionsSeen};
}

}  // namespace

TEST_SUITE("physics") {
    TEST_CASE("an elastic frictionless dense gas conserves energy over 1e5 steps") {
        // 150 grains at packing fraction 0.45 in a periodic box, speeds ~ 1.
        // Velocity Verlet is symplectic for the conservative linear spring; its
        // energy error is bounded, of order (omega dt)^2 times the elastic energy
        // in the contacts, so n_c = 500 keeps it below 1e-6 of the total (the bound).
        const ContactParams params = deriveContactParams(test::paperContact(1.0, 0.0), 1.0);
        const PeriodicBox box{16, 16, true};
        Simulation sim(test::randomGas(150, box, 7), box, params, test::stepSettings(params, 500));
        // frictionless: the simulation keeps no spin (the gas's random ones are dropped), so the
        // energy is translational and elastic only
        REQUIRE(!sim.store().hasRotation());
        const auto [largest, collisionsSeen] = energyExcursion(sim);
        const double worst = largest;  // a plain variable: CAPTURE's lambda cannot take a binding (clang 14)
        CAPTURE(worst);
        CHECK(collisionsSeen > 10);  // it is a gas that collides, not free flight
        CHECK(worst < 1e-6);
    }

    TEST_CASE("an elastic frictionless Hertz gas conserves energy over 1e5 steps") {
        // as above with the Hertz law: V = (2/5) k_n sqrt(R) delta^(5/2) is conservative too. Its
        // collisions at speeds ~1 overlap ~8 times delta_1, where the law is ~2.8 times stiffer than its
        // time scale says: n_c = 1000 keeps the error below the same 1e-6.
        ContactSettings settings = test::paperContact(1.0, 0.0);
        settings.law = ContactLaw::Hertz;
        const ContactParams params = deriveContactParams(settings, 1.0);
        const PeriodicBox box{16, 16, true};
        Simulation sim(test::randomGas(150, box, 7), box, params, test::stepSettings(params, 1000));
        REQUIRE(sim.kernel().law == ContactLaw::Hertz);
        const auto [largest, collisionsSeen] = energyExcursion(sim);
        const double worst = largest;  // a plain variable: CAPTURE's lambda cannot take a binding (clang 14)
        CAPTURE(worst);
        MESSAGE("Hertz elastic gas: largest relative energy excursion " << worst);
        CHECK(collisionsSeen > 10);
        CHECK(worst < 1e-6);
    }

    TEST_CASE("linear momentum is conserved to round-off in a periodic frictional gas") {
        // Each pair adds +F to i and -F to j, so the sum changes only by rounding:
        // tolerance 1e-12 of the total momentum scale N * m * v.
        const ContactParams params = deriveContactParams(test::paperContact(0.9, 0.4), 1.0);
        const PeriodicBox box{16, 16, true};
        Simulation sim(test::randomGas(150, box, 11), box, params, test::stepSettings(params, 50));
        const Momentum m0 = momentum(sim.store());
        sim.run(20000);
        const Momentum m1 = momentum(sim.store());
        CHECK(std::abs(m1.px - m0.px) < 1e-12 * 150);
        CHECK(std::abs(m1.pz - m0.pz) < 1e-12 * 150);
    }

    TEST_CASE("angular momentum (orbital + spin) is conserved to round-off without walls") {
        // A frictional cluster far from any periodic boundary: with the contact
        // point at the middle of the overlap the lever arms add up to the centre
        // distance, so torques and the moment of the pair force cancel exactly.
        // Tolerance 1e-11 of the angular momentum scale N m v L.
        const ContactParams params = deriveContactParams(test::paperContact(0.9, 0.4), 1.0);
        const PeriodicBox box{200, 200, true};
        ParticleStore store;
        Random random(3);
        for (int row = 0; row < 6; ++row)
            for (int col = 0; col < 6; ++col) {
                GrainState g;
                g.radius = 0.5 * random.uniform(0.8, 1.2);
                g.x = 100 + 1.25 * col;
                g.z = 100 + 1.25 * row;
                g.vx = random.uniform(-1, 1) - 0.1 * (g.x - 103);  // converging
                g.vz = random.uniform(-1, 1) - 0.1 * (g.z - 103);
                g.omega = random.uniform(-2, 2);
                store.add(g);
            }
        Simulation sim(std::move(store), box, params, test::stepSettings(params, 50));
        const Momentum m0 = momentum(sim.store());
        std::size_t contacts = 0;
        for (int k = 0; k < 40; ++k) {
            sim.run(500);
            contacts += sim.forces().contacts;
        }
        const Momentum m1 = momentum(sim.store());
        CHECK(contacts > 0);
        CHECK(std::abs(m1.angular - m0.angular) < 1e-11 * 36 * 100);
    }
}

TEST_SUITE("unit") {
    TEST_CASE("the fused kick and drift equals a half kick then a drift bit for bit -- and clears the forces") {
        // sheared Lees-Edwards box, so that wrapping also shifts velocities
        PeriodicBox box{10, 10, true};
        box.shearVelocity = 0.7;
        box.shearOffset = 2.5;
        ParticleStore a = test::randomGas(40, box, 17, 3.0);
        Random random(5);
        for (std::size_t k = 0; k < a.size(); ++k) {
            a.fx[k] = random.uniform(-50, 50);
            a.fz[k] = random.uniform(-50, 50);
            a.torque[k] = random.uniform(-5, 5);
        }
        ParticleStore b = a;
        const ParticleStore before = a;
        const double dt = 0.3;  // large, so that many grains cross the boundaries
        halfKick<Rotation::On>(a, dt, {0, a.size()});
        drift(a, box, dt, {0, a.size()});
        kickAndDrift<Rotation::On>(b, box, dt, {0, b.size()});
        bool same = true;
        int crossedZ = 0;
        for (std::size_t k = 0; k < a.size(); ++k) {
            same = same && a.x[k] == b.x[k] && a.z[k] == b.z[k] && a.vx[k] == b.vx[k] && a.vz[k] == b.vz[k] &&
                   a.omega[k] == b.omega[k] && b.fx[k] == 0 && b.fz[k] == 0 && b.torque[k] == 0;
            const double zFree = before.z[k] + dt * (before.vz[k] + 0.5 * dt * before.fz[k] * before.invMass[k]);
            crossedZ += zFree < 0 || zFree >= box.lz;
        }
        CHECK(same);
        CHECK(crossedZ >= 3);  // the Lees-Edwards velocity shift was exercised
    }

    TEST_CASE("the summing half kick kicks as halfKick does and sums m v_z^2 in its fixed order") {
        PeriodicBox box{10, 10, true};
        ParticleStore a = test::randomGas(37, box, 23, 3.0);  // 37: the lanes' tail is exercised
        Random random(9);
        for (std::size_t k = 0; k < a.size(); ++k) {
            a.fx[k] = random.uniform(-50, 50);
            a.fz[k] = random.uniform(-50, 50);
            a.torque[k] = random.uniform(-5, 5);
        }
        a.invMass[3] = 0;  // a grain of zero inverse mass counts 0
        ParticleStore b = a;
        const double dt = 0.01;
        halfKick<Rotation::On>(a, dt, {0, a.size()});
        const double sum = halfKickSummingKineticZZ<Rotation::On>(b, dt, {0, b.size()});
        bool same = true;
        double naive = 0;
        for (std::size_t k = 0; k < a.size(); ++k) {
            same = same && a.vx[k] == b.vx[k] && a.vz[k] == b.vz[k] && a.omega[k] == b.omega[k];
            if (a.invMass[k] > 0) naive += a.vz[k] * a.vz[k] / a.invMass[k];
        }
        CHECK(same);
        CHECK(sum == sumKineticZZ(b, {0, b.size()}));  // bitwise: a restart re-creates the kick's sum
        CHECK(sum == doctest::Approx(naive).epsilon(1e-14));
        CHECK(sum > 0);
        // a sub-range sums only its grains
        CHECK(sumKineticZZ(b, {5, 9}) == doctest::Approx(b.vz[5] * b.vz[5] / b.invMass[5] + b.vz[6] * b.vz[6] / b.invMass[6] +
                                                           b.vz[7] * b.vz[7] / b.invMass[7] + b.vz[8] * b.vz[8] / b.invMass[8])
                                             .epsilon(1e-14));
    }
}
