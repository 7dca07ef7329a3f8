// Block averages of a time series.
#include "block_average.hpp"

#include <algorithm>
#include <cmath>

namespace dem2d {

MeanError blockAverage(const std::vector<double>& v, std::size_t blocks) {
    MeanError out;
    if (v.size() < blocks || blocks < 2) return out;
    const std::size_t per = v.size() / blocks;
    std::vector<double> means(blocks, 0.0);
    for (std::size_t b = 0; b < blocks; ++b) {
        for (std::size_t k = 0; k < per; ++k) means[b] += v[b * per + k];
        means[b] /= static_cast<double>(per);
    }
    double sum = 0, sum2 = 0;
    for (double m : means) sum += m, sum2 += m * m;
    const auto n = static_cast<double>(blocks);
    out.mean = sum / n;
    out.error = std::sqrt(std::max(0.0, (sum2 - n * out.mean * out.mean) / (n - 1)) / n);
    return out;
}

}  // namespace dem2d
