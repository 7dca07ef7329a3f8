// Velocity-Verlet integration of translation and rotation (kick - drift - forces - kick).
#pragma once

#include "particle_store.hpp"
#include "periodic_box.hpp"

namespace dem2d {

// v += dt/2 F/m and omega += dt/2 T/I; grains of zero inverse mass do not move.
void halfKick(ParticleStore& store, double dt);

// x += dt v for every grain (wall grains follow their imposed velocity), then wrap.
void drift(ParticleStore& store, const PeriodicBox& box, double dt);

}  // namespace dem2d
