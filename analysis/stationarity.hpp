// Is a measured series stationary? Its linear trend across consecutive blocks, with an error.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace dem2d {

// The least-squares line through the block means m_b against the blocks' middle times t_b:
// slope (per unit of time) with its standard error from the scatter about the line (the blocks
// taken as independent, which they are when each is long against the series' correlation time),
// and the drift over the whole span, slope * (t_last - t_first), relative to the mean.
struct Trend {
    std::size_t blocks = 0;
    double mean = std::numeric_limits<double>::quiet_NaN();
    double slope = std::numeric_limits<double>::quiet_NaN();       // per unit of time
    double slopeError = std::numeric_limits<double>::quiet_NaN();  // per unit of time
    double span = 0;                                                // t_last - t_first (unit of time)
    bool defined() const { return blocks >= 4 && slopeError == slopeError; }
    // slope / error (NaN when undefined)
    double sigma() const { return slope / slopeError; }
    // the drift of the line over the span, relative to |mean|
    double relativeDrift() const { return slope * span / std::abs(mean); }
    // no trend at two standard errors: |slope| < 2 error
    bool stationary() const { return defined() && std::abs(slope) < 2 * slopeError; }
};

// From block means at equally spaced times (blockTime apart); non-finite blocks are left out.
Trend trendOfBlockMeans(std::span<const double> blockMeans, double blockTime);

// From a series of samples (sampleTime apart) cut into `blocks` consecutive blocks (a remainder
// shorter than a block is left out).
Trend trendOfSeries(std::span<const double> series, std::size_t blocks, double sampleTime);

}  // namespace dem2d
