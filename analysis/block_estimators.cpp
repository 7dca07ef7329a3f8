// Per-block estimators.
#include "block_estimators.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dem2d {

namespace {

bool inWindow(double z, double absLow, double absHigh) { return std::abs(z) >= absLow && std::abs(z) < absHigh; }

}  // namespace

std::vector<double> windowMeanPerBlock(const SlabProfiles::BlockValues& v, std::size_t column,
                                       std::span<const double> z, double absLow, double absHigh) {
    std::vector<double> out(v.blocks, std::nan(""));
    for (std::size_t b = 0; b < v.blocks; ++b) {
        double sum = 0, n = 0;
        for (std::size_t k = 0; k < v.slabs; ++k) {
            const double x = v.value(b, k, column);
            if (inWindow(z[k], absLow, absHigh) && std::isfinite(x)) sum += x, n += 1;
        }
        if (n > 0) out[b] = sum / n;
    }
    return out;
}

BandWindows bandWindows(double hM, double lineWidth) {
    constexpr double c_besideWidth = 2.0;  // (d)
    return {hM - 0.5 * lineWidth, hM + 0.5 * lineWidth, hM + 0.5 * lineWidth + c_besideWidth};
}

double windowSlope(std::span<const double> z, std::span<const double> u, double absLow, double absHigh) {
    const bool straddles = absLow <= 0;
    double szz = 0, szu = 0;
    for (const int side : {1, -1}) {
        if (straddles && side < 0) break;  // one window through z = 0: one line
        double n = 0, sz = 0, su = 0;
        auto onSide = [&](double zk) { return straddles || (side > 0 ? zk > 0 : zk < 0); };
        for (std::size_t k = 0; k < z.size(); ++k)
            if (inWindow(z[k], absLow, absHigh) && onSide(z[k]) && std::isfinite(u[k])) n += 1, sz += z[k], su += u[k];
        if (n < 2) continue;
        const double zMean = sz / n, uMean = su / n;
        for (std::size_t k = 0; k < z.size(); ++k) {
            if (!(inWindow(z[k], absLow, absHigh) && onSide(z[k]) && std::isfinite(u[k]))) continue;
            szz += (z[k] - zMean) * (z[k] - zMean);
            szu += (z[k] - zMean) * (u[k] - uMean);
        }
    }
    return szz > 0 ? szu / szz : std::nan("");
}

std::vector<double> slopePerBlock(const SlabProfiles::BlockValues& v, std::size_t column, std::span<const double> z,
                                  double absLow, double absHigh) {
    std::vector<double> out(v.blocks, std::nan(""));
    std::vector<double> u(v.slabs);
    for (std::size_t b = 0; b < v.blocks; ++b) {
        for (std::size_t k = 0; k < v.slabs; ++k) u[k] = v.value(b, k, column);
        out[b] = windowSlope(z.first(v.slabs), u, absLow, absHigh);
    }
    return out;
}

MeanError meanOverBlocks(std::span<const double> perBlock) {
    double sum = 0, sum2 = 0, n = 0;
    for (const double x : perBlock)
        if (std::isfinite(x)) sum += x, sum2 += x * x, n += 1;
    MeanError out;
    if (n < 1) return out;
    out.mean = sum / n;
    if (n >= 2) out.error = std::sqrt(std::max(0.0, (sum2 - n * out.mean * out.mean) / (n - 1)) / n);
    return out;
}

MeanError jackknifeRatio(std::span<const double> a, std::span<const double> b) {
    if (a.size() != b.size()) throw std::invalid_argument("jackknifeRatio: series of different lengths");
    double sa = 0, sb = 0, n = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
        if (std::isfinite(a[k]) && std::isfinite(b[k])) sa += a[k], sb += b[k], n += 1;
    MeanError out;
    if (n < 2 || sb == 0) return out;
    out.mean = sa / sb;
    double s = 0, s2 = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        if (!(std::isfinite(a[k]) && std::isfinite(b[k]))) continue;
        const double r = (sa - a[k]) / (sb - b[k]);
        s += r, s2 += r * r;
    }
    const double mean = s / n;
    out.error = std::sqrt(std::max(0.0, (n - 1) / n * (s2 - n * mean * mean)));
    return out;
}

std::size_t columnIndex(const SlabProfiles::BlockValues& v, const std::string& name) {
    const auto it = std::find(v.names.begin(), v.names.end(), name);
    if (it == v.names.end()) throw std::out_of_range("no profile column " + name);
    return static_cast<std::size_t>(it - v.names.begin());
}

}  // namespace dem2d
