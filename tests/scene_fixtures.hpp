// Small scenes shared by the tests: binary collisions, random gases, the reference contact law.
#pragma once

#include <cmath>
#include <functional>

#include "core/contact_params.hpp"
#include "core/for_each_piece.hpp"
#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"
#include "core/random.hpp"
#include "engine/simulation.hpp"

namespace dem2d::test {

// Runs the pieces last to first: a ForEachPiece whose order differs from inOrder's, so that a
// result that depends on the pieces' order shows.
inline void backwards(std::size_t count, const std::function<void(std::size_t)>& body) {
    for (std::size_t k = count; k-- > 0;) body(k);
}

// The paper's contact law with the given restitution and friction.
inline ContactSettings paperContact(double restitution = 0.9, double friction = 0.4, double kn = 1e4) {
    ContactSettings c;
    c.kn = kn;
    c.ktOverKn = 0.5;
    c.restitution = restitution;
    c.friction = friction;
    return c;
}

inline StepSettings stepSettings(const ContactParams& params, double stepsPerCollision, double skin = 0.3) {
    StepSettings s;
    s.dt = timeStep(params, stepsPerCollision);
    s.skin = skin;
    s.guards = GuardLimits{0.2, 1e6};
    s.guardInterval = 1;
    return s;
}

// Random non-overlapping grains in a doubly periodic box, random velocities and spins.
inline ParticleStore randomGas(std::size_t n, const PeriodicBox& box, std::uint64_t seed, double speed = 1.0) {
    Random random(seed);
    ParticleStore store;
    while (store.size() < n) {
        GrainState g;
        g.radius = 0.5 * random.uniform(0.8, 1.2);
        g.x = random.uniform(0, box.lx);
        g.z = random.uniform(0, box.lz);
        bool free = true;
        for (std::size_t k = 0; k < store.size() && free; ++k) {
            double dx = g.x - store.x[k], dz = g.z - store.z[k];
            box.minimumImage(dx, dz);
            free = dx * dx + dz * dz >= (g.radius + store.radius[k]) * (g.radius + store.radius[k]);
        }
        if (!free) continue;
        g.vx = speed * random.uniform(-1, 1);
        g.vz = speed * random.uniform(-1, 1);
        g.omega = speed * random.uniform(-1, 1);
        store.add(g);
    }
    return store;
}

}  // namespace dem2d::test
