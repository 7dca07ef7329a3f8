// Automatic blocking analysis of a correlated series.
#include "blocking_analysis.hpp"

#include <cmath>

namespace dem2d {

namespace {

// The 0.99 quantile of the chi-square distribution with k degrees of freedom: exact values for
// small k, the Wilson-Hilferty approximation (relative error < 1e-3 from k = 30) above.
double chiSquare99(std::size_t k) {
    static constexpr double c_table[30] = {6.634897, 9.210340, 11.344867, 13.276704, 15.086272, 16.811894,
                                           18.475307, 20.090235, 21.665994, 23.209251, 24.724970, 26.216967,
                                           27.688250, 29.141238, 30.577914, 31.999927, 33.408664, 34.805306,
                                           36.190869, 37.566235, 38.932173, 40.289360, 41.638398, 42.979820,
                                           44.314105, 45.641683, 46.962942, 48.278236, 49.587884, 50.892181};
    if (k >= 1 && k <= 30) return c_table[k - 1];
    const double z = 2.326348, v = static_cast<double>(k), a = 2.0 / (9.0 * v);
    return v * std::pow(1 - a + z * std::sqrt(a), 3);
}

}  // namespace

BlockingEstimate blockingAnalysis(std::span<const double> series) {
    BlockingEstimate out;
    if (series.size() < 32) return out;
    std::size_t d = 0;
    while ((std::size_t{2} << d) <= series.size()) ++d;  // 2^d <= size
    const std::size_t n = std::size_t{1} << d;
    std::vector<double> x(series.end() - static_cast<std::ptrdiff_t>(n), series.end());
    double mean = 0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(n);
    out.mean = mean;
    out.samples = n;
    out.levels = d;
    // variance s_k and lag-1 autocovariance gamma_k of the series after k halvings
    std::vector<double> s(d), gamma(d);
    for (std::size_t k = 0; k < d; ++k) {
        const std::size_t m = x.size();
        double var = 0, cov = 0;
        for (std::size_t i = 0; i < m; ++i) var += (x[i] - mean) * (x[i] - mean);
        for (std::size_t i = 0; i + 1 < m; ++i) cov += (x[i] - mean) * (x[i + 1] - mean);
        s[k] = var / static_cast<double>(m);
        gamma[k] = cov / static_cast<double>(m);
        out.errorByLevel.push_back(std::sqrt(s[k] / static_cast<double>(m - 1)));
        for (std::size_t i = 0; i < m / 2; ++i) x[i] = 0.5 * (x[2 * i] + x[2 * i + 1]);
        x.resize(m / 2);
    }
    // Jonsson's test: M_k = sum_{j >= k} n_j (gamma_j / s_j)^2 is chi-square with d - k degrees of
    // freedom when the blocks of level k and beyond are uncorrelated; the first accepted k is used
    std::size_t level = d - 1;
    for (std::size_t k = 0; k < d; ++k) {
        double m = 0;
        for (std::size_t j = k; j < d; ++j) {
            const double r = s[j] > 0 ? gamma[j] / s[j] : 0.0;
            m += static_cast<double>(n >> j) * r * r;
        }
        if (m < chiSquare99(d - k)) {
            level = k;
            break;
        }
    }
    // The test accepts a level once the block means' correlation is too small to detect, which
    // for blocks of length L a few times the correlation time tau still leaves the variance low by
    // ~2 tau / L. Two more halvings (while at least 64 blocks remain) take L four times longer:
    // measured on AR(1) series, the error is then honest to a few per cent.
    for (int extra = 0; extra < 2 && (n >> (level + 1)) >= 64 && level + 1 < d; ++extra) ++level;
    const std::size_t blocks = n >> level;
    out.level = level;
    out.converged = blocks >= 16;
    out.error = std::sqrt(s[level] / static_cast<double>(blocks - 1));
    out.correlationTime = s[0] > 0 ? 0.5 * (out.error * out.error * static_cast<double>(n) / s[0] - 1) : 0.0;
    return out;
}

}  // namespace dem2d
