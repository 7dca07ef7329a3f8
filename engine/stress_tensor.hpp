// The Cauchy stress of a whole box, as the simulation measures it.
#pragma once

namespace dem2d {

// Tension positive: kinetic part (velocities relative to the imposed affine flow) plus the
// contact virial, over the box area (reduced, P_w).
struct StressTensor {
    double xx = 0, zz = 0, xz = 0, zx = 0;
    double pressure() const { return -0.5 * (xx + zz); }
};

}  // namespace dem2d
