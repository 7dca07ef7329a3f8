// Particle snapshots for viewers: VTK PolyData (.vtp, ParaView) and extended XYZ (OVITO).
// Our (x, z) plane is written as the viewers' (x, y) plane.
#pragma once

#include <string>

#include "core/particle_store.hpp"
#include "core/periodic_box.hpp"

namespace dem2d {

// ASCII VTK XML PolyData: points (x, z, 0) and point data id, kind, radius,
// velocity, angular velocity, force, torque (reduced units).
std::string formatVtp(const ParticleStore& store, double time);

// Extended XYZ with a Lattice for the box, Time, and per-atom id, species (free
// or wall), radius, pos, velo, omega, force, torque (reduced units).
std::string formatExtendedXyz(const ParticleStore& store, const PeriodicBox& box, double time);

}  // namespace dem2d
