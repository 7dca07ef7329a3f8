// A range of the pair list that a kernel call processes.
#pragma once

#include <cstddef>

namespace dem2d {

// [begin, end) of the pair list. For SIMD kernels the range lies within one
// colour, so no grain is written twice.
struct PairRange {
    std::size_t begin = 0, end = 0;
};

}  // namespace dem2d
