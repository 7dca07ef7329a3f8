// The axes along which contact-force kernels vary; each variant is a point on these axes.
#pragma once

namespace dem2d {

// Friction::Off skips the tangential spring, its history and the torques.
enum class Friction { Off, Coulomb };

// Reference: the plain scalar loop that every faster kernel is checked against.
enum class Backend { Reference };

}  // namespace dem2d
