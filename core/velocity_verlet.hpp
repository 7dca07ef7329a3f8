// Velocity-Verlet integration of translation and rotation (kick - drift - forces - kick).
#pragma once

#include "particle_store.hpp"
#include "periodic_box.hpp"

namespace dem2d {

// Whether a scene integrates spins: frictionless grains never spin, and skip it.
enum class Rotation { Off, On };

// v += dt/2 F/m (and omega += dt/2 T/I with Rotation::On); grains of zero inverse mass do not move.
template <Rotation rotation>
void halfKick(ParticleStore& store, double dt);
extern template void halfKick<Rotation::Off>(ParticleStore&, double);
extern template void halfKick<Rotation::On>(ParticleStore&, double);

// x += dt v for every grain (wall grains follow their imposed velocity), then wrap
// (a grain crossing a Lees-Edwards boundary has its x velocity shifted).
void drift(ParticleStore& store, const PeriodicBox& box, double dt);

}  // namespace dem2d
