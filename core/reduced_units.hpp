// Derived quantities of the reduced units (lengths by the mean diameter d, masses by the grain mass
// m, stresses by P_w), each written once.
#pragma once

#include <numbers>

namespace dem2d {

// The 2D density entering the inertial number, rho = m / (pi d^2 / 4) with d = 1: every grain has
// the mass m whatever its size (PHYSICS.md), and a disk of the mean diameter its area.
inline double grainDensity(double grainMass) { return grainMass / (std::numbers::pi / 4); }

}  // namespace dem2d
