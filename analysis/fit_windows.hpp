// The windows of the fits and means over a shear cell's bulk, each written once.
#pragma once

namespace dem2d {

// The bulk's half-width for the sinh fit of u_x(z) and the bulk's means: |z| <= H_b + H_m - 1 d, one
// grain short of the boundary layers (whose body forces reach into the last slabs).
inline double bulkFitHalfWidth(double hB, double hM) { return hB + hM - 1.0; }

}  // namespace dem2d
