// Simulation box: periodic along x, optionally periodic along z (plain or Lees-Edwards sheared images);
// minimum-image geometry.
#pragma once

#include <cmath>

namespace dem2d {

struct PeriodicBox {
    double lx = 1;           // period along x (reduced, d)
    double lz = 1;           // period along z when periodicZ (reduced, d)
    bool periodicZ = false;  // true: doubly periodic box; false: z is bounded by walls
    // Lees-Edwards: the image above (z + lz) is shifted by shearOffset along x and
    // moves at +shearVelocity = gammadot * lz along x. Both 0 for a plain box.
    double shearOffset = 0;    // in [0, lx) (reduced, d)
    double shearVelocity = 0;  // (reduced, d/t0)
    double shearDisplacement = 0;  // total offset advanced, not wrapped (reduced, d)

    // Advances the Lees-Edwards images by shearVelocity * dt.
    void advanceShear(double dt) {
        shearDisplacement += shearVelocity * dt;
        shearOffset = shearDisplacement - lx * std::floor(shearDisplacement / lx);
    }

    // Minimum-image separation vector (in place); returns the index k of the z
    // image crossed (j taken at z_j + k lz), so that velocities can be corrected
    // by k * shearVelocity.
    // (The tests |d| > L/2 only skip work: inside them nearbyint would give 0.)
    int minimumImage(double& dx, double& dz) const {
        int k = 0;
        if (periodicZ && std::abs(dz) > 0.5 * lz) {
            k = static_cast<int>(std::nearbyint(dz / lz));
            dz -= k * lz;
            dx -= k * shearOffset;
        }
        if (std::abs(dx) > 0.5 * lx) dx -= lx * std::nearbyint(dx / lx);
        return k;
    }

    // Brings a position back into [0, lx) x [0, lz); returns the number of z
    // periods removed (a grain leaving through the top has k = 1).
    // (The range tests only skip work: inside the box floor would give 0.)
    int wrap(double& x, double& z) const {
        int k = 0;
        if (periodicZ && (z < 0 || z >= lz)) {
            k = static_cast<int>(std::floor(z / lz));
            z -= k * lz;
            x -= k * shearOffset;
        }
        if (x < 0 || x >= lx) x -= lx * std::floor(x / lx);
        return k;
    }

    // Same, also shifting the velocity of a grain that crossed a sheared boundary.
    void wrap(double& x, double& z, double& vx) const {
        const int k = wrap(x, z);
        vx -= k * shearVelocity;
    }

    bool sheared() const { return periodicZ && shearVelocity != 0; }
    // The images across z are shifted along x, now (a static offset) or as the shear advances.
    bool shiftedImages() const { return periodicZ && (shearOffset != 0 || shearVelocity != 0); }
    double area() const { return lx * lz; }
};

}  // namespace dem2d
