// Velocity-Verlet integration of translation and rotation (kick - drift - forces - kick).
#pragma once

#include "particle_store.hpp"
#include "periodic_box.hpp"

namespace dem2d {

// Whether a scene integrates spins: frictionless grains never spin, and skip it.
enum class Rotation { Off, On };

// Grains [begin, end) of the store.
struct GrainRange {
    std::size_t begin = 0, end = 0;
};

// v += dt/2 F/m (and omega += dt/2 T/I with Rotation::On, which needs store.hasRotation(); with
// Rotation::Off the spin arrays are not touched, and need not exist); grains of zero inverse mass
// do not move.
template <Rotation rotation>
void halfKick(ParticleStore& store, double dt, GrainRange range);
extern template void halfKick<Rotation::Off>(ParticleStore&, double, GrainRange);
extern template void halfKick<Rotation::On>(ParticleStore&, double, GrainRange);

// halfKick that also returns the sum over the range of m v_z^2 after the kick (grains of zero
// inverse mass count 0): the zz kinetic stress times the area, at the cost of two loads already in
// cache. Summed in four interleaved partial sums added in a fixed order, so that the result depends
// on the range only, never on the thread that computed it; the kick itself is halfKick's, bit for bit.
template <Rotation rotation>
double halfKickSummingKineticZZ(ParticleStore& store, double dt, GrainRange range);
extern template double halfKickSummingKineticZZ<Rotation::Off>(ParticleStore&, double, GrainRange);
extern template double halfKickSummingKineticZZ<Rotation::On>(ParticleStore&, double, GrainRange);

// The same sum of m v_z^2 over the range as halfKickSummingKineticZZ, without a kick: for a state set
// from outside (a restart gives the bits the uninterrupted run had).
double sumKineticZZ(const ParticleStore& store, GrainRange range);

// halfKick then drift for each grain in one pass over memory (the same arithmetic, so the
// same bits as the two calls one after the other), clearing the forces it consumed (for the
// next force evaluation). Wall grains' velocities must be set first.
template <Rotation rotation>
void kickAndDrift(ParticleStore& store, const PeriodicBox& box, double dt, GrainRange range);
extern template void kickAndDrift<Rotation::Off>(ParticleStore&, const PeriodicBox&, double, GrainRange);
extern template void kickAndDrift<Rotation::On>(ParticleStore&, const PeriodicBox&, double, GrainRange);

// x += dt v for every grain (wall grains follow their imposed velocity), then wrap
// (a grain crossing a Lees-Edwards boundary has its x velocity shifted).
void drift(ParticleStore& store, const PeriodicBox& box, double dt, GrainRange range);

}  // namespace dem2d
