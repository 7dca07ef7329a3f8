// Rigid walls made of glued grains: force collection and rigid-body motion along x and z.
#pragma once

#include <cstdint>
#include <vector>

#include "core/particle_store.hpp"

namespace dem2d {

// How a wall moves along x: at an imposed velocity, or under an imposed force
// (stress-controlled shear).
enum class WallDrive { Velocity, Force };

struct RigidWall {
    std::vector<std::uint32_t> grainIds;  // stable ids of the wall's grains
    double z = 0;                         // z of the row's centre line (reduced, d)
    double vx = 0, vz = 0;                // (reduced, d/t0)
    double mass = 1;                      // (reduced, m)
    double damping = 0;                   // viscous damping of the z motion, force -damping vz (reduced, m/t0)
    WallDrive drive = WallDrive::Velocity;
    double appliedFx = 0;                 // imposed x force in Force drive (reduced, P_w d)
    double appliedFz = 0;                 // normal load, toward the grains (reduced, P_w d)
    double contactFx = 0, contactFz = 0;  // contact forces on its grains at the last evaluation
};

// Sums the contact forces that the kernel left on the wall's grains.
void sumWallForces(const ParticleStore& store, RigidWall& wall);

// Half-step velocity update of the rigid body: z always from its equation of
// motion (contact + load + damping); x only in Force drive.
void wallHalfKick(RigidWall& wall, double dt);

// Gives every grain of the wall the wall's velocity (rigid motion in the drift).
void setWallGrainVelocities(ParticleStore& store, const RigidWall& wall);

}  // namespace dem2d
