// Mean and standard error of a time series from consecutive block means.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

namespace dem2d {

struct MeanError {
    double mean = std::numeric_limits<double>::quiet_NaN();
    double error = std::numeric_limits<double>::quiet_NaN();
};

// Mean and standard error of the mean from `blocks` consecutive block means (a trailing
// remainder shorter than a block is left out); NaN with fewer samples than blocks or < 2 blocks.
MeanError blockAverage(const std::vector<double>& series, std::size_t blocks);

}  // namespace dem2d
