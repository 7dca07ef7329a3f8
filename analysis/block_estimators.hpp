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

// Per block: the least-squares slope of column c against z over the slabs whose |z| lies in
// [absLow, absHigh), the two sides z > 0 and z < 0 each with an intercept of its own and one
// common slope (for a window that straddles z = 0, one line).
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
