// Rigid-wall stage: force sums over wall grains and the wall's rigid-body half kicks.
#include "rigid_walls.hpp"

namespace dem2d {

void sumWallForces(const ParticleStore& s, RigidWall& wall) {
    double fx = 0, fz = 0;
    for (const std::uint32_t grainId : wall.grainIds) {
        const std::size_t k = s.indexOfId(grainId);
        fx += s.fx[k];
        fz += s.fz[k];
    }
    wall.contactFx = fx;
    wall.contactFz = fz;
}

void wallHalfKick(RigidWall& wall, double dt) {
    const double h = 0.5 * dt / wall.mass;
    wall.vz += h * (wall.contactFz + wall.appliedFz - wall.damping * wall.vz);
    if (wall.drive == WallDrive::Force) wall.vx += h * (wall.contactFx + wall.appliedFx);
}

void setWallGrainVelocities(ParticleStore& s, const RigidWall& wall) {
    for (const std::uint32_t grainId : wall.grainIds) {
        const std::size_t k = s.indexOfId(grainId);
        s.vx[k] = wall.vx;
        s.vz[k] = wall.vz;
        if (s.hasRotation()) s.omega[k] = 0;
    }
}

}  // namespace dem2d
