// The axes along which contact-force kernels vary; each variant is a point on these axes.
#pragma once

namespace dem2d {

// Friction::Off skips the tangential spring, its history and the torques.
enum class Friction { Off, Coulomb };

// Reference: the plain scalar loop that every faster kernel is checked against.
// Simd: xsimd batches of pairs within one colour (conflict-free scatters).
enum class Backend { Reference, Simd };

// Instruction set of a SIMD variant, chosen at run time from what the CPU offers.
enum class SimdArch { None, Avx2, Avx512 };

}  // namespace dem2d
