// Simulation box: periodic along x, optionally periodic along z; minimum-image geometry.
#pragma once

#include <cmath>

namespace dem2d {

struct PeriodicBox {
    double lx = 1;           // period along x (reduced, d)
    double lz = 1;           // period along z when periodicZ (reduced, d)
    bool periodicZ = false;  // true: doubly periodic box; false: z is bounded by walls

    // Minimum-image separation vector (in place).
    void minimumImage(double& dx, double& dz) const {
        dx -= lx * std::nearbyint(dx / lx);
        if (periodicZ) dz -= lz * std::nearbyint(dz / lz);
    }

    // Brings a position back into [0, lx) x [0, lz).
    void wrap(double& x, double& z) const {
        x -= lx * std::floor(x / lx);
        if (periodicZ) z -= lz * std::floor(z / lz);
    }

    double area() const { return lx * lz; }
};

}  // namespace dem2d
