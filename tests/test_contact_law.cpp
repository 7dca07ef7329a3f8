// The contact law against independent facts: its elastic forces are minus the derivative of the
// elastic energy the observables compute (a separate formula), and the reference kernel reproduces
// a committed golden state bit for bit (forces at the state and the whole state one step later).
//
// Regenerate the golden file (only after a change to the law that is meant to change the numbers,
// and say so in the commit): DEM2D_WRITE_GOLDEN=1 build/release/tests/dem_tests -tc="*golden*"
#include <doctest/doctest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "core/observables.hpp"
#include "io/configuration_file.hpp"
#include "kernels/contact_law.hpp"
#include "run_fixtures.hpp"
#include "scene_fixtures.hpp"

using namespace dem2d;

namespace {

// Two grains at rest on the x axis, centres r apart (radii 0.5 and 0.45), and their one pair.
struct TwoGrains {
    ParticleStore store;
    PairList pairs;
    PeriodicBox box{20, 20, true};
};

TwoGrains twoGrainsAt(double r, double xi) {
    TwoGrains t;
    GrainState a, b;
    a.x = 5, a.z = 5, a.radius = 0.5, a.mass = 1;
    b.x = 5 + r, b.z = 5, b.radius = 0.45, b.mass = 1;
    t.store.add(a);
    t.store.add(b);
    t.pairs.i.push_back(0);
    t.pairs.j.push_back(1);
    t.pairs.xi.push_back(xi);
    return t;
}

}  // namespace

TEST_SUITE("unit") {
    TEST_CASE("the elastic contact forces are minus the derivative of the elastic energy") {
        // e = 1 (no dashpot) and grains at rest: F_n = k_n delta and F_t = -k_t xi are conservative,
        // with V = k_n delta^2 / 2 + k_t xi^2 / 2 (core/observables.cpp's elasticEnergy, written apart
        // from the law). Central differences with h = 1e-7 d: truncation ~ h^2 V''' = 0, rounding
        // ~ eps V / h ~ 1e-9 of the force: tolerance 1e-6 relative.
        const ContactParams p = deriveContactParams(test::paperContact(1.0, 0.4, 1e4), 1.0);
        for (const double delta : {1e-4, 3e-3, 2e-2}) {
            const double r = 0.95 - delta, xi = 0.3 * delta, h = 1e-7;
            TwoGrains t = twoGrainsAt(r, xi);
            // the force on i (at x = 5) from j: along -x for a repulsion; its normal component along n = (i - j)/|.|
            PairState<double> s = gatherPair(t.store, t.box, 0, 1);
            double spring = xi;
            const PairForce<double> f = pairContact<ContactLaw::Hooke, Friction::Coulomb>(p, s, spring, 0.0);
            const double fn = -f.fx;  // n = -x: the normal component
            const double ft = f.fz * (-1.0);  // t = (-n_z, n_x) = (0, -1)
            auto energy = [&](double distance, double springLength) {
                const TwoGrains u = twoGrainsAt(distance, springLength);
                return elasticEnergy(u.store, u.pairs, u.box, p);
            };
            const double dVdr = (energy(r + h, xi) - energy(r - h, xi)) / (2 * h);
            const double dVdxi = (energy(r, xi + h) - energy(r, xi - h)) / (2 * h);
            CAPTURE(delta);
            CHECK(fn == doctest::Approx(-dVdr).epsilon(1e-6));  // F_n = -dV/dr = dV/d(delta)
            CHECK(ft == doctest::Approx(-dVdxi).epsilon(1e-6));
            // delta = 0.95 - ((5 + r) - 5): the positions round at 1e-15 d, delta to ~1e-11 of itself
            CHECK(fn == doctest::Approx(p.kn * delta).epsilon(1e-10));
        }
    }

    TEST_CASE("the elastic Hertz forces are minus the derivative of the Hertz elastic energy") {
        // e = 1, at rest: F_n = k_n sqrt(R delta) delta with V_n = (2/5) k_n sqrt(R) delta^(5/2), and at a
        // fixed overlap F_t = -k_t sqrt(R delta) xi with V_t = k_t sqrt(R delta) xi^2 / 2 (observables.cpp).
        // The normal check with xi = 0 (the tangential stiffness depends on delta: with a loaded spring
        // -dV/dr is not the normal force, for Hertz in LAMMPS either). Tolerances as the Hooke case.
        ContactSettings settings = test::paperContact(1.0, 0.4, 1e4);
        settings.law = ContactLaw::Hertz;
        const ContactParams p = deriveContactParams(settings, 1.0);
        const double rEff = 0.5 * 0.45 / 0.95;
        for (const double delta : {1e-4, 3e-3, 2e-2}) {
            const double r = 0.95 - delta, h = 1e-7;
            auto energy = [&](double distance, double springLength) {
                const TwoGrains u = twoGrainsAt(distance, springLength);
                return elasticEnergy(u.store, u.pairs, u.box, p);
            };
            TwoGrains t = twoGrainsAt(r, 0.0);
            PairState<double> s = gatherPair(t.store, t.box, 0, 1);
            double spring = 0.0;
            const double fn = -pairContact<ContactLaw::Hertz, Friction::Coulomb>(p, s, spring, 0.0).fx;
            const double dVdr = (energy(r + h, 0.0) - energy(r - h, 0.0)) / (2 * h);
            CAPTURE(delta);
            CHECK(fn == doctest::Approx(-dVdr).epsilon(1e-6));
            CHECK(fn == doctest::Approx(p.kn * std::sqrt(rEff * delta) * delta).epsilon(1e-10));
            // the tangential spring at this overlap
            const double xi = 0.3 * delta;
            TwoGrains loaded = twoGrainsAt(r, xi);
            s = gatherPair(loaded.store, loaded.box, 0, 1);
            spring = xi;
            const double ft = -pairContact<ContactLaw::Hertz, Friction::Coulomb>(p, s, spring, 0.0).fz;
            const double dVdxi = (energy(r, xi + h) - energy(r, xi - h)) / (2 * h);
            CHECK(ft == doctest::Approx(-dVdxi).epsilon(1e-6));
        }
    }

    TEST_CASE("the Hertz time scale is that of its stiffness at the unit force") {
        // at F_n = 1 (P_w d) an equal-disk pair (R_eff = 1/4) overlaps by delta_1 = (1 / (k_n / 2))^(2/3),
        // where dF/d(delta) = 1.5 k_n sqrt(delta_1 / 4): t_c and the damping are those of Hooke at that
        // stiffness; the dashpot, multiplied by sqrt(R delta_1) in the law, gives the same damping there
        for (const double kn : {1e3, 1e4, 1e5}) {
            ContactSettings hertz = test::paperContact(0.9, 0.4, kn);
            hertz.law = ContactLaw::Hertz;
            const ContactParams h = deriveContactParams(hertz, 1.0);
            const double delta1 = std::pow(2.0 / kn, 2.0 / 3.0);
            CAPTURE(kn);
            CHECK(kn * std::sqrt(0.25 * delta1) * delta1 == doctest::Approx(1.0).epsilon(1e-12));
            const double stiffness = 1.5 * kn * std::sqrt(0.25 * delta1);
            CHECK(h.stiffnessScale == doctest::Approx(stiffness).epsilon(1e-12));
            const ContactParams hooke = deriveContactParams(test::paperContact(0.9, 0.4, stiffness), 1.0);
            CHECK(h.collisionTime == doctest::Approx(hooke.collisionTime).epsilon(1e-12));
            // the critical step at 8 delta_1, where the law is sqrt(8) times stiffer
            CHECK(h.criticalTimeStep == doctest::Approx(hooke.criticalTimeStep / std::pow(8.0, 0.25)).epsilon(1e-12));
            CHECK(h.dampingPrefactor * std::sqrt(0.25 * delta1) == doctest::Approx(hooke.dampingPrefactor).epsilon(1e-12));
        }
    }

    TEST_CASE("the reference kernel reproduces the committed golden state bit for bit") {
        // tests/golden/sheared_60.config: 60 grains sheared in a Lees-Edwards box at I = 0.01 and
        // P = 1 (image offset and velocity set), f = 0.4, with their contact springs. Recorded: the forces of the state as it
        // is (springs not advanced), and every field one velocity-Verlet step later, for each grain
        // by id. Double precision without FMA contraction: the same IEEE operations give the same bits
        // on every conforming build, so the comparison is exact.
        const std::string dir = std::string(DEM2D_SOURCE_DIR) + "/tests/golden/";
        const Configuration c = readConfiguration(dir + "sheared_60.config");
        const ContactParams p = deriveContactParams(test::paperContact(0.9, 0.4, 1e4), 1.0);
        StepSettings settings = test::stepSettings(p, 50);
        settings.backend = Backend::Reference;
        Simulation sim(c.store, c.box, p, settings, c.contacts);
        std::string text = "# dem2d golden state: reference kernel, k_n = 1e4, k_t/k_n = 0.5, e = 0.9, f = 0.4, n_c = 50\n"
                           "stage,id,x,z,vx,vz,omega,fx,fz,torque\n";
        auto record = [&](const char* stage) {
            const ParticleStore& s = sim.store();
            for (std::uint32_t id = 0; id < s.size(); ++id) {
                const std::size_t k = s.indexOfId(id);
                text += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", stage, id, s.x[k], s.z[k], s.vx[k], s.vz[k], s.omega[k],
                                    s.fx[k], s.fz[k], s.torque[k]);
            }
        };
        record("state");
        sim.step();
        record("step1");
        const std::string golden = dir + "sheared_60_reference.csv";
        if (std::getenv("DEM2D_WRITE_GOLDEN")) {
            std::ofstream(golden) << text;
            MESSAGE("wrote " << golden);
        }
        const std::string expected = test::readText(golden);
        REQUIRE_FALSE(expected.empty());
        // field by field, so that a failure names the first grain and field that differ
        std::istringstream a(text), b(expected);
        std::string la, lb;
        int line = 0, differing = 0;
        while (std::getline(b, lb)) {
            ++line;
            REQUIRE(std::getline(a, la));
            if (la != lb && differing++ < 3) {
                CAPTURE(line);
                CAPTURE(la);
                CAPTURE(lb);
                CHECK(la == lb);
            }
        }
        CHECK(differing == 0);
        CHECK(line == 2 + 2 * 60);
        CHECK(sim.forces().contacts > 50);  // a dense state (phi = 0.817, P = 1): most pairs touch
    }
}
