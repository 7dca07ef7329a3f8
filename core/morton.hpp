// Morton (Z-order) codes of 2D cell coordinates, so that cells close in space are close in memory.
#pragma once

#include <cstdint>

namespace dem2d {

// Spreads the low 16 bits of v so that bit k lands on bit 2k.
constexpr std::uint32_t spreadBits16(std::uint32_t v) {
    v &= 0x0000ffffu;
    v = (v | (v << 8)) & 0x00ff00ffu;
    v = (v | (v << 4)) & 0x0f0f0f0fu;
    v = (v | (v << 2)) & 0x33333333u;
    v = (v | (v << 1)) & 0x55555555u;
    return v;
}

constexpr std::uint32_t mortonCode(std::uint32_t cx, std::uint32_t cz) {
    return spreadBits16(cx) | (spreadBits16(cz) << 1);
}

}  // namespace dem2d
