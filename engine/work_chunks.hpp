// Fixed work sizes of the step pipeline, shared by its sequential and task-parallel forms.
#pragma once

#include <cstddef>

#include "core/force_diagnostics.hpp"

namespace dem2d {

// Fixed work sizes: results never depend on the thread count, because the chunks
// (and the order their diagnostics are merged in) are always the same. Pair work is
// cut into the pair list's blocks (core/pair_colouring.hpp).
inline constexpr std::size_t c_grainChunk = 4096;

inline void mergeDiagnostics(ForceDiagnostics& into, const ForceDiagnostics& part) {
    into.contacts += part.contacts;
    into.virialXX += part.virialXX;
    into.virialZZ += part.virialZZ;
    into.virialXZ += part.virialXZ;
    into.virialZX += part.virialZX;
    if (part.maxOverlapFraction > into.maxOverlapFraction) {
        into.maxOverlapFraction = part.maxOverlapFraction;
        into.maxOverlapIdI = part.maxOverlapIdI;
        into.maxOverlapIdJ = part.maxOverlapIdJ;
    }
}

inline std::size_t chunks(std::size_t n, std::size_t size) { return (n + size - 1) / size; }

}  // namespace dem2d
