// The axes along which contact-force kernels vary; each variant is a point on these axes.
#pragma once

#include "core/contact_params.hpp"  // ContactLaw: Hooke or Hertz, an axis like Friction

namespace dem2d {

// Friction::Off skips the tangential spring, its history and the torques.
enum class Friction { Off, Coulomb };

// Reference: the plain scalar loop that every faster kernel is checked against.
// Simd: xsimd batches of pairs within one colour (conflict-free scatters).
enum class Backend { Reference, Simd };

// Instruction set of a SIMD variant, chosen at run time from what the CPU offers.
enum class SimdArch { None, Avx2, Avx512 };

// Arithmetic of the contact law. The store, the springs and the force sums stay double
// in every variant; what changes is the precision of the per-pair arithmetic.
//   Double: everything in double (the reference's precision).
//   Mixed:  separation, distance and overlap in double (sumR - dist cancels: at
//           delta ~ 1e-4 d a float distance would lose 3 digits), the rest in float.
//   Float:  the whole law in float, from positions rounded to float (error grows
//           with the box size: float spacing at |x| = L is ~6e-8 L).
enum class Precision { Double, Mixed, Float };

}  // namespace dem2d
