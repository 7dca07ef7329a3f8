// The two rigid walls of a shear cell, as the step pipeline moves them.
#pragma once

#include "kernels/rigid_walls.hpp"

namespace dem2d {

struct WallPair {
    RigidWall bottom, top;
    double gap() const { return top.z - bottom.z; }  // between the walls' centre lines (reduced, d)
    // Shear and normal stress the grains exert on the walls, averaged over both (reduced, P_w);
    // lx is the cell's period along x.
    double shearStress(double lx) const { return (bottom.contactFx - top.contactFx) / (2 * lx); }
    double normalStress(double lx) const { return (top.contactFz - bottom.contactFz) / (2 * lx); }
};

}  // namespace dem2d
