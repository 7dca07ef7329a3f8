// What a state file may hold (reduced units: d, m): beyond these a number is not a grain or a box of
// this model but a damaged, crafted or mistyped file. Every state reader (configuration, LAMMPS data,
// checkpoint) refuses it, naming the file, the line or field and the bound, so that nothing
// non-physical reaches the integrator (a mass of 1e-300 makes 1/m overflow within a step).
#pragma once

#include <cmath>
#include <string>

namespace dem2d::state_bounds {

inline constexpr double c_maxLength = 1e8;  // |x|, |z| and the box's periods (d)
inline constexpr double c_minRadius = 1e-3, c_maxRadius = 1e3;  // (d)
inline constexpr double c_minMass = 1e-6, c_maxMass = 1e6;      // a free grain's (m)

// "" when the value is within its bound, else why not ("radius 1e-09 outside [0.001, 1000] d").
inline std::string lengthProblem(const char* what, double v) {
    return std::isfinite(v) && std::abs(v) <= c_maxLength ? "" : std::string(what) + " " + std::to_string(v) +
                                                                      " is not finite or beyond 1e8 d";
}
inline std::string periodProblem(const char* what, double v) {
    return v > 0 && v <= c_maxLength ? "" : std::string(what) + " " + std::to_string(v) + " is not in (0, 1e8] d";
}
inline std::string radiusProblem(double r) {
    return r >= c_minRadius && r <= c_maxRadius ? "" : "radius " + std::to_string(r) + " is not in [0.001, 1000] d";
}
inline std::string massProblem(double m) {
    return m >= c_minMass && m <= c_maxMass ? ""
                                            : "a free grain's mass " + std::to_string(m) + " is not in [1e-06, 1e+06] m";
}

}  // namespace dem2d::state_bounds
