// What a contact-force evaluation reports besides forces: largest overlap, contact virial, contact count.
#pragma once

#include <cstddef>
#include <cstdint>

namespace dem2d {

struct ForceDiagnostics {
    double maxOverlapFraction = 0;  // largest delta / (R_i + R_j) over the contacts (reduced)
    std::uint32_t maxOverlapIdI = 0, maxOverlapIdJ = 0;  // stable ids of that pair
    // contact virial sum over contacts of r_ij (x) F_ij, r_ij = x_i - x_j, F_ij the force on i
    // (reduced, P_w d^2): divide by the area for the contact stress
    double virialXX = 0, virialZZ = 0, virialXZ = 0, virialZX = 0;
    std::size_t contacts = 0;

    void clear() { *this = ForceDiagnostics{}; }
};

}  // namespace dem2d
