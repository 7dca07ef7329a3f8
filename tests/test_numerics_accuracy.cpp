// The numerics behind the speed/accuracy trade: what the time step costs where the answer is
// exact (elastic energy), the overlap measurements, and guards that see every step.
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <numbers>

#include "core/observables.hpp"
#include "scene_fixtures.hpp"

using namespace dem2d;

namespace {

// Largest |E / E0 - 1| of a 150-grain elastic frictionless gas (packing fraction ~0.45,
// speeds ~1 d/t0) over `duration` t0, energy checked every quarter collision.
double elasticGasEnergyError(double stepsPerCollision, double duration) {
    const ContactParams params = deriveContactParams(test::paperContact(1.0, 0.0), 1.0);
    const PeriodicBox box{16, 16, true};
    Simulation sim(test::randomGas(150, box, 11), box, params, test::stepSettings(params, stepsPerCollision));
    // frictionless: the simulation keeps no spin (the gas's random ones are dropped), so the
    // energy is translational and elastic only
    REQUIRE(!sim.store().hasRotation());
    auto energy = [&] {
        return kineticEnergy(sim.store()) + elasticEnergy(sim.store(), sim.neighborList().pairs(), sim.box(), sim.contact());
    };
    const double e0 = energy();
    const auto quarter = static_cast<std::uint64_t>(stepsPerCollision / 4);
    double worst = 0;
    while (sim.time() < duration) {
        sim.run(quarter);
        worst = std::max(worst, std::abs(energy() / e0 - 1));
    }
    return worst;
}

}  // namespace

TEST_SUITE("physics") {
    TEST_CASE("an elastic gas keeps its energy within the velocity-Verlet bound (pi / n_c)^2 / 4") {
        // Velocity Verlet conserves a shadow energy of each contact's harmonic oscillator; the true
        // energy departs from it by at most (omega dt)^2 / 4 of the energy in the contact, and
        // omega dt = pi / n_c for e = 1 (t_c = pi / omega). No more than the whole energy is ever in
        // contacts, so (pi / n_c)^2 / 4 bounds the relative error, whatever the packing (entering and
        // leaving a contact between steps adds an error of higher order, measured in
        // bench/numerics_accuracy: it stays below this bound over 50 t0, ~1e4 collisions).
        for (double nc : {10.0, 20.0, 100.0}) {
            CAPTURE(nc);
            const double worst = elasticGasEnergyError(nc, 20.0);
            CAPTURE(worst);
            CHECK(worst < std::pow(std::numbers::pi / nc, 2) / 4);
        }
        // and it is second order in dt: 5x smaller steps cut it by more than 10x (25x predicted)
        CHECK(elasticGasEnergyError(20, 10.0) > 10 * elasticGasEnergyError(100, 10.0));
    }

    TEST_CASE("overlap statistics: exact for a known pair -- zero for open pairs") {
        ParticleStore store;
        GrainState a, b, c;
        a.x = 5, a.z = 5, a.radius = 0.5;
        b.x = 5.9, b.z = 5, b.radius = 0.5;  // delta = 0.1 of R_i + R_j = 1
        c.x = 8, c.z = 5, c.radius = 0.4;    // open against both
        store.add(a);
        store.add(b);
        store.add(c);
        const ContactParams params = deriveContactParams(test::paperContact(), 1.0);
        const PeriodicBox box{20, 20, true};
        Simulation sim(std::move(store), box, params, test::stepSettings(params, 50));
        const OverlapStatistics o = contactOverlaps(sim.store(), sim.neighborList().pairs(), sim.box());
        CHECK(o.contacts == 1);
        CHECK(o.mean == doctest::Approx(0.1).epsilon(1e-12));
        CHECK(o.max == doctest::Approx(0.1).epsilon(1e-12));
    }

    TEST_CASE("the overlap guard sees an overlap that comes and goes between two checks") {
        // Head-on elastic collision at relative speed v: the largest overlap is v / omega (omega =
        // sqrt(k_n / m_eff) = sqrt(2e4)); v = 21 gives ~0.15 of the pair's mean diameter. At n_c = 20
        // the contact lasts 20 steps, all between two checks 1000 steps apart.
        auto collide = [](double limit) {
            ParticleStore store;
            GrainState a, b;
            a.x = 10, a.z = b.z = 10, b.x = 11.2;
            a.vx = 10.5, b.vx = -10.5;
            store.add(a);
            store.add(b);
            const ContactParams params = deriveContactParams(test::paperContact(1.0, 0.0), 1.0);
            StepSettings settings = test::stepSettings(params, 20);
            settings.guards.maxOverlapFraction = limit;
            settings.guardInterval = 1000;
            auto sim = std::make_unique<Simulation>(std::move(store), PeriodicBox{40, 40, true}, params, settings);
            sim->run(999);
            return sim;
        };
        const auto loose = collide(0.2);
        const double expected = 21.0 / std::sqrt(2e4);
        CHECK(loose->overlapPeak().fraction == doctest::Approx(expected).epsilon(0.03));
        CHECK(loose->forces().contacts == 0);  // the contact is over before the check
        bool stopped = false;
        try {
            collide(0.1)->step();  // step 1000: the check
        } catch (const InstabilityError& e) {
            stopped = true;
            CHECK(e.quantity() == "overlap");
            CHECK(e.step() == 1000);
        }
        CHECK(stopped);
    }

    TEST_CASE("stage timing counts every sequential step and leaves the trajectory bit for bit") {
        const ContactParams params = deriveContactParams(test::paperContact(), 1.0);
        const PeriodicBox box{14, 14, true};
        Simulation plain(test::randomGas(80, box, 3), box, params, test::stepSettings(params, 50));
        Simulation timed(test::randomGas(80, box, 3), box, params, test::stepSettings(params, 50));
        timed.setStageTiming(true);
        plain.run(500);
        timed.run(500);
        CHECK(timed.stageTimes().steps == 500);
        CHECK(timed.stageTimes().contacts > 0);
        CHECK(plain.stageTimes().steps == 0);
        for (std::size_t k = 0; k < plain.store().size(); ++k) {
            CHECK(plain.store().x[k] == timed.store().x[k]);
            CHECK(plain.store().vx[k] == timed.store().vx[k]);
        }
    }
}

TEST_SUITE("physics") {
    TEST_CASE("a step just beyond the time-step bound is stopped by a guard -- never finishes silently") {
        // The loader refuses n_c below the bound (4 at e = 0.9); the engine itself, given such a
        // step (n_c = 2: dt above the velocity-Verlet critical step of the stiffest contacts), must
        // stop on a guard rather than produce a state.
        const ContactParams params = deriveContactParams(test::paperContact(0.9, 0.4), 1.0);
        CHECK(minimumStepsPerCollision(params) == 4);
        const PeriodicBox box{14, 14, true};
        StepSettings settings = test::stepSettings(params, 2);
        settings.guards = GuardLimits{0.1, 1e3};  // the defaults' guards
        settings.guardInterval = 50;
        Simulation sim(test::randomGas(150, box, 5), box, params, settings);
        std::string quantity;
        try {
            sim.run(200000);
        } catch (const InstabilityError& e) {
            quantity = e.quantity();
        }
        CAPTURE(sim.steps());
        CHECK_FALSE(quantity.empty());
    }
}
