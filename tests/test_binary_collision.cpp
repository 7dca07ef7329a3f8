// Binary collisions against their analytic outcomes: restitution, duration, sliding, sticking, spin-up.
#include <doctest/doctest.h>

#include <cmath>

#include "core/contact_params.hpp"
#include "scene_fixtures.hpp"

using namespace dem2d;

namespace {

struct Impact {
    double nx = 1, nz = 0;  // unit normal from the target to the mover at first touch
    double vx = 0, vz = 0;  // mover velocity (reduced, d/t0)
    double omega = 0;       // mover spin (reduced, 1/t0)
    bool immovableTarget = false;
};

struct Outcome {
    double vx = 0, vz = 0, omega = 0;  // mover after the collision
    double contactTime = 0;            // time with a live contact (reduced, t0)
};

// The mover (radius 0.5, mass 1) starts just outside contact with the target
// (radius 0.5, mass 1 or immovable) and runs until the contact has opened.
Outcome collide(const ContactSettings& settings, const Impact& impact, double stepsPerCollision = 200) {
    const ContactParams params = deriveContactParams(settings, 1.0);
    const double centre = 10, gap = 1.0 + 1e-4;
    ParticleStore store;
    GrainState mover;
    mover.x = centre + gap * impact.nx;
    mover.z = centre + gap * impact.nz;
    mover.vx = impact.vx;
    mover.vz = impact.vz;
    mover.omega = impact.omega;
    store.add(mover);
    GrainState target;
    target.x = target.z = centre;
    target.mass = impact.immovableTarget ? 0 : 1;
    target.kind = impact.immovableTarget ? GrainKind::Wall : GrainKind::Free;
    store.add(target);

    Simulation sim(std::move(store), PeriodicBox{40, 40, true}, params, test::stepSettings(params, stepsPerCollision));
    Outcome out;
    bool touched = false;
    for (int k = 0; k < 1000000; ++k) {
        sim.step();
        if (sim.forces().contacts > 0) {
            touched = true;
            out.contactTime += sim.dt();
        } else if (touched) {
            break;
        }
    }
    REQUIRE(touched);
    const std::size_t k = sim.store().indexOfId(0);
    out.vx = sim.store().vx[k];
    out.vz = sim.store().vz[k];
    out.omega = sim.store().spinOf(k);
    return out;
}

constexpr double c_inertia = 1.0 / 8;  // m D^2 / 8 for m = D = 1

}  // namespace

TEST_SUITE("physics") {
    TEST_CASE("head-on collision restores the configured restitution and lasts t_c") {
        // Tolerance: e within 1e-3 (the bound). Time stepping leaves an
        // error ~ zeta / n_c in e (3e-3 at e = 0.1, n_c = 200; see the next test),
        // so n_c = 1000 here. Duration within 1 %: counted in steps of t_c / 1000.
        for (double e : {0.1, 0.5, 0.9, 0.99}) {
            CAPTURE(e);
            const ContactSettings settings = test::paperContact(e, 0.0);
            const ContactParams params = deriveContactParams(settings, 1.0);
            Impact impact;
            impact.vx = -1;  // mover on the +x side, moving toward the target
            const Outcome r = collide(settings, impact, 1000);
            // equal masses: relative speed after = e * before, centre of mass at -1/2
            const double measured = (r.vx - -0.5) / 0.5;
            CHECK(std::abs(measured - e) < 1e-3);
            CHECK(r.contactTime == doctest::Approx(params.collisionTime).epsilon(0.01));
            if (e >= 0.5) {
                // PHYSICS.md's t_c = pi / omega_d is the unclamped limit; it agrees
                // with the clamped overlap time within 1 % for e >= 0.5
                CHECK(r.contactTime == doctest::Approx(params.dampedHalfPeriod).epsilon(0.01));
            }
        }
    }

    TEST_CASE("the restitution error of the time stepping shrinks like 1/n_c") {
        // Measures the speed/accuracy trade of n_c. The dashpot force jumps to
        // eta v at first touch and the contact opens between steps, so the error
        // in e is a sawtooth in the step phase of amplitude ~ zeta / n_c, not a
        // smooth power law: compare the worst error over a band of n_c. An 8x
        // smaller step must cut the worst error by more than 3x (first order
        // predicts 8x; the sawtooth's sampling makes the band maxima noisy).
        const ContactSettings settings = test::paperContact(0.5, 0.0);
        Impact impact;
        impact.vx = -1;
        auto worstError = [&](std::initializer_list<double> band) {
            double worst = 0;
            for (double stepsPerCollision : band)
                worst = std::max(worst, std::abs((collide(settings, impact, stepsPerCollision).vx + 0.5) / 0.5 - 0.5));
            return worst;
        };
        const double coarse = worstError({100, 141, 200, 283}), fine = worstError({800, 1131, 1600, 2263});
        CAPTURE(coarse);
        CAPTURE(fine);
        CHECK(coarse > 3 * fine);
        CHECK(coarse < 5e-3);  // at n_c >= 100 the error stays below 5e-3 for e = 0.5
    }

    TEST_CASE("the solved damping ratio restores e where the textbook formula misses it") {
        // With the textbook zeta the clamped law gives e = 0.90207 for a target 0.9
        // (independently integrated: Schwager & Poeschel, Granular Matter 2007).
        const double e = 0.9;
        const double textbook = -std::log(e) / std::sqrt(M_PI * M_PI + std::log(e) * std::log(e));
        CHECK(clampedCollision(textbook).restitution == doctest::Approx(0.90207).epsilon(1e-4));
        CHECK(clampedCollision(dampingRatioForRestitution(e)).restitution == doctest::Approx(e).epsilon(1e-12));
        CHECK(dampingRatioForRestitution(1.0) == 0.0);
        // the overdamped branch reaches small restitutions too
        CHECK(clampedCollision(dampingRatioForRestitution(0.01)).restitution == doctest::Approx(0.01).epsilon(1e-9));
    }

    TEST_CASE("oblique collision in the sliding regime transfers f times the normal impulse") {
        // A disk falls on an immovable grain with a large tangential speed and
        // slides through the whole contact: J_t = f J_n, J_n = m (1 + e) v_n.
        // Then dv_x = -f (1 + e) v_n and I d(omega) = a J_t (a = R = 1/2).
        // Tolerance 1 %: only the lever arm R - delta/2 and the turn of the normal
        // while the disk slides over the curved target depart from the impulse
        // model; kn = 1e8 makes the contact short enough (turn ~ 1e-3 rad).
        const double e = 0.9, f = 0.3, vn = 1.0, vt = 2.0;
        Impact impact;
        impact.nx = 0;
        impact.nz = 1;
        impact.vx = vt;
        impact.vz = -vn;
        impact.immovableTarget = true;
        const Outcome r = collide(test::paperContact(e, f, 1e8), impact);
        const double jn = (1 + e) * vn;
        CHECK(r.vz == doctest::Approx(e * vn).epsilon(0.01));
        CHECK(r.vx == doctest::Approx(vt - f * jn).epsilon(0.01));
        CHECK(r.omega == doctest::Approx(0.5 * -f * jn / c_inertia).epsilon(0.01));
        // still sliding at the end: contact-point speed v_x + omega a stays positive
        CHECK(r.vx + 0.5 * r.omega > 0);
    }

    TEST_CASE("oblique collision in the sticking regime: the tangential spring rings as a harmonic oscillator") {
        // Small tangential speed, f = 10: the contact sticks. The contact point's tangential speed u
        // then obeys m_t u'' = -k_t u with 1/m_t = 1/m + a^2/I = 3 (a = 1/2, I = 1/8), so it rings at
        // omega_t = sqrt(3 k_t) from u(0) = v_t: u = v_t cos(omega_t t), until the normal force
        // vanishes (the clamped law's force time t_f; after it the Coulomb cap is 0 and nothing acts).
        // The tangential impulse is J_t = -m_t v_t (1 - cos(omega_t t_f)), here 0.117 of the normal's
        // scale: tolerance 1 % (the arm's variation and the normal's turn are 1e-4 at kn = 1e8, the
        // time step's phase error (omega_t dt)^2 ~ 1e-4, the last slipping steps near t_f ~ 1e-3).
        const double e = 0.9, f = 10, vn = 1.0, vt = 0.2;
        Impact impact;
        impact.nx = 0;
        impact.nz = 1;
        impact.vx = vt;
        impact.vz = -vn;
        impact.immovableTarget = true;
        const ContactSettings law = test::paperContact(e, f, 1e8);
        const Outcome r = collide(law, impact);
        const ContactParams params = deriveContactParams(law, 1.0);
        const double omega0 = std::sqrt(params.kn / 1.0);  // m_eff = m against an immovable target
        const double forceTime = clampedCollision(params.zeta).forceTime / omega0;
        const double omegaT = std::sqrt(3 * params.kt);
        const double predicted = -(vt / 3) * (1 - std::cos(omegaT * forceTime));
        const double jt = r.vx - vt;  // m = 1
        CAPTURE(predicted);
        CHECK(jt == doctest::Approx(predicted).epsilon(0.01));
        CHECK(std::abs(jt) < f * (1 + e) * vn);  // inside the Coulomb cone, as it must be
        CHECK(c_inertia * r.omega == doctest::Approx(0.5 * jt).epsilon(2e-3));  // the impulse acts at the contact point
        CHECK(r.vz == doctest::Approx(e * vn).epsilon(0.01));
    }

    TEST_CASE("a spinning disk dropped on a grain spins down and is kicked sideways") {
        // Spin-up by friction: contact-point speed omega0 a = 5 >> v_n, the disk
        // slides throughout, J_t = -f J_n along x. Then v_x = -f (1 + e) v_n and
        // omega = omega0 - a f (1 + e) v_n / I. Tolerance 1 % as above.
        const double e = 0.9, f = 0.3, vn = 1.0, omega0 = 10;
        Impact impact;
        impact.nx = 0;
        impact.nz = 1;
        impact.vz = -vn;
        impact.omega = omega0;
        impact.immovableTarget = true;
        const Outcome r = collide(test::paperContact(e, f, 1e8), impact);
        const double jn = (1 + e) * vn;
        CHECK(r.vx == doctest::Approx(-f * jn).epsilon(0.01));
        CHECK(r.omega == doctest::Approx(omega0 - 0.5 * f * jn / c_inertia).epsilon(0.01));
    }
}
