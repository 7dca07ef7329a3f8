// Band body forces: count every band's grains in one pass, then share the totals in a second.
#include "body_forces.hpp"

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "core/load_time_clones.hpp"

namespace dem2d {

namespace {

// Both passes without branches, for a fixed number of bands, so that they vectorise: a grain's
// membership of band b is a 0/1 number, and a grain outside a band adds 0 (the same sums, in
// band order, as adding only where it belongs). The free grains' 0/1 weights are taken from the
// kinds first, in a loop of their own: mixing the byte-wide kinds into the double comparisons made
// the compiler widen every byte, three times slower (the same sums either way).
template <std::size_t m>
DEM2D_AVX2_CLONE void bandLoops(
    const double* __restrict z, const GrainKind* __restrict kind, double* __restrict fx, double* __restrict fz,
    std::size_t n, const ForceBand* bands, std::size_t* counts, double* __restrict freeWeight) {
    for (std::size_t k = 0; k < n; ++k) freeWeight[k] = kind[k] == GrainKind::Free ? 1.0 : 0.0;
    double zLow[m], zHigh[m];
    for (std::size_t b = 0; b < m; ++b) zLow[b] = bands[b].zLow, zHigh[b] = bands[b].zHigh;
    // counted in integers: a sum of doubles is not reassociated, so it would not vectorise (it did
    // not: 13 instructions a grain, half the bands' cost); whole numbers give the same count either way
    std::int64_t count[m] = {};
    for (std::size_t k = 0; k < n; ++k)
        for (std::size_t b = 0; b < m; ++b) count[b] += (z[k] >= zLow[b]) & (z[k] < zHigh[b]) & (freeWeight[k] > 0.0);
    double shareX[m], shareZ[m];
    for (std::size_t b = 0; b < m; ++b) {
        counts[b] = static_cast<std::size_t>(count[b]);
        const double grains = static_cast<double>(count[b]);
        shareX[b] = counts[b] > 0 ? bands[b].totalFx / grains : 0.0;
        shareZ[b] = counts[b] > 0 ? bands[b].totalFz / grains : 0.0;
    }
    for (std::size_t k = 0; k < n; ++k) {
        double x = fx[k], y = fz[k];
        for (std::size_t b = 0; b < m; ++b) {
            const double inside = (z[k] >= zLow[b]) & (z[k] < zHigh[b]) ? freeWeight[k] : 0.0;
            x += inside * shareX[b];
            y += inside * shareZ[b];
        }
        fx[k] = x;
        fz[k] = y;
    }
}

}  // namespace

void applyBandForces(ParticleStore& s, std::span<const ForceBand> bands, std::span<std::size_t> counts) {
    if (counts.size() < bands.size()) throw std::invalid_argument("applyBandForces: fewer counts than bands");
    static thread_local std::vector<double> freeWeight;  // scratch, one per thread
    freeWeight.resize(s.size());
    auto run = [&](auto bandCount) {
        bandLoops<decltype(bandCount)::value>(s.z.data(), s.kind.data(), s.fx.data(), s.fz.data(), s.size(),
                                               bands.data(), counts.data(), freeWeight.data());
    };
    switch (bands.size()) {
        case 0: return;
        case 1: return run(std::integral_constant<std::size_t, 1>{});
        case 2: return run(std::integral_constant<std::size_t, 2>{});
        case 3: return run(std::integral_constant<std::size_t, 3>{});
        case 4: return run(std::integral_constant<std::size_t, 4>{});
        default: throw std::invalid_argument("applyBandForces: at most 4 bands");
    }
}

}  // namespace dem2d
