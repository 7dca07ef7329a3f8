// The trend of a series across blocks.
#include "stationarity.hpp"

#include <cmath>

namespace dem2d {

Trend trendOfBlockMeans(std::span<const double> blockMeans, double blockTime) {
    Trend t;
    double n = 0, st = 0, sm = 0;
    for (std::size_t b = 0; b < blockMeans.size(); ++b)
        if (std::isfinite(blockMeans[b])) n += 1, st += (static_cast<double>(b) + 0.5) * blockTime, sm += blockMeans[b];
    t.blocks = static_cast<std::size_t>(n);
    if (t.blocks < 2) return t;
    const double tMean = st / n;
    t.mean = sm / n;
    double stt = 0, stm = 0, first = 0, last = 0;
    bool seen = false;
    for (std::size_t b = 0; b < blockMeans.size(); ++b) {
        if (!std::isfinite(blockMeans[b])) continue;
        const double time = (static_cast<double>(b) + 0.5) * blockTime;
        stt += (time - tMean) * (time - tMean);
        stm += (time - tMean) * (blockMeans[b] - t.mean);
        if (!seen) first = time, seen = true;
        last = time;
    }
    t.span = last - first;
    if (!(stt > 0)) return t;
    t.slope = stm / stt;
    if (t.blocks < 3) return t;
    double residuals = 0;
    for (std::size_t b = 0; b < blockMeans.size(); ++b) {
        if (!std::isfinite(blockMeans[b])) continue;
        const double time = (static_cast<double>(b) + 0.5) * blockTime;
        const double r = blockMeans[b] - t.mean - t.slope * (time - tMean);
        residuals += r * r;
    }
    t.slopeError = std::sqrt(residuals / (n - 2) / stt);
    return t;
}

Trend trendOfSeries(std::span<const double> series, std::size_t blocks, double sampleTime) {
    if (blocks == 0 || series.size() < blocks) return {};
    const std::size_t perBlock = series.size() / blocks;
    std::vector<double> means(blocks, 0.0);
    for (std::size_t b = 0; b < blocks; ++b) {
        double sum = 0, n = 0;
        for (std::size_t k = b * perBlock; k < (b + 1) * perBlock; ++k)
            if (std::isfinite(series[k])) sum += series[k], n += 1;
        means[b] = n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
    }
    return trendOfBlockMeans(means, static_cast<double>(perBlock) * sampleTime);
}

}  // namespace dem2d
