// Estimators of one number per block of the time-resolved profiles (SlabProfiles::blockValues),
// and their mean and error across the blocks: what drifts, and what an error bar is worth.
#pragma once

#include <span>
#include <vector>

#include "block_average.hpp"
#include "slab_profiles.hpp"

namespace dem2d {

// Per block: the mean of column c over the slabs whose |z| lies in [absLow, absHigh) (NaN where none
// is finite). z: the slab centres.
std::vector<double> windowMeanPerBlock(const SlabProfiles::BlockValues& v, std::size_t column,
                                       std::span<const double> z, double absLow, double absHigh);

// The band's windows (docs/results/paper/PROTOCOL.md section 3): the core |z| < H_m - w/2, and
// beside each line H_m + w/2 <= |z| < H_m + w/2 + 2 d.
struct BandWindows {
    double core = 0, besideLow = 0, besideHigh = 0;
};
BandWindows bandWindows(double hM, double lineWidth);

// The least-squares slope of u against z over the points whose |z| lies in [absLow, absHigh), the
// two sides z > 0 and z < 0 each with an intercept of its own and one common slope (for a window
// that straddles z = 0, one line); NaN where fewer than two points. The one estimator of the band's
// windows, for the data's blocks and for a model's profile alike.
double windowSlope(std::span<const double> z, std::span<const double> u, double absLow, double absHigh);

// Per block: windowSlope of column c over the slabs (z: the slab centres).
std::vector<double> slopePerBlock(const SlabProfiles::BlockValues& v, std::size_t column, std::span<const double> z,
                                  double absLow, double absHigh);

// Mean over blocks and its standard error (the blocks taken as independent); non-finite blocks
// left out.
MeanError meanOverBlocks(std::span<const double> perBlock);

// sum(a) / sum(b) over the blocks with its jackknife error (leave one block out): a ratio of two
// noisy means without the bias and blow-up of a per-block ratio.
MeanError jackknifeRatio(std::span<const double> a, std::span<const double> b);

// The column index of a name in v.names (std::out_of_range otherwise).
std::size_t columnIndex(const SlabProfiles::BlockValues& v, const std::string& name);

}  // namespace dem2d
