// A model's profile read through the data's estimators (docs/results/paper/PROTOCOL-2.md B.1): its
// u_x averaged over the data's slabs, then the band's window slopes, R_edge and the ratio r exactly
// as the runs' profiles give them; and the linear model's profile for the window-consistent nulls.
#pragma once

#include <span>
#include <vector>

#include "block_estimators.hpp"
#include "nonlocal_linear.hpp"

namespace dem2d {

// The means of u over the slabs [c - w/2, c + w/2) centred at `centres`, from a profile given on a
// finer, increasing grid (trapezoidal rule on the grid and the slab's ends interpolated); NaN for a
// slab outside the grid.
std::vector<double> slabMeans(std::span<const double> zModel, std::span<const double> uModel,
                              std::span<const double> centres, double width);

// The band's estimators on one profile u(z) at the slab centres z (one block of the data's):
// gammadot_m = the core's slope, gammadot_beside = the slope beside the lines (one slope, an
// intercept per side), R_edge = |beside| / |core|.
struct BandEstimates {
    double gammadotM = 0, gammadotBeside = 0, rEdge = 0;
};
BandEstimates bandEstimates(std::span<const double> z, std::span<const double> ux, const BandWindows& windows);

// The linear model's u_x(z) on a grid over |z| <= H_m + H_b (u_x(0) = 0, |gammadot(0)| = 1: R_edge
// and r do not depend on the scale), for a join.
struct LinearProfile {
    std::vector<double> z, ux;
};
LinearProfile linearVelocityProfile(const MicroRheometerGeometry& g, JoinCondition join, std::size_t pointsPerD = 200);

}  // namespace dem2d
