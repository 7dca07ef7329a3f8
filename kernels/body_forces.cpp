// Band body forces: count every band's grains in one pass, then share the totals in a second.
#include "body_forces.hpp"

#include <algorithm>
#include <stdexcept>

namespace dem2d {

void applyBandForces(ParticleStore& s, std::span<const ForceBand> bands, std::span<std::size_t> counts) {
    constexpr std::size_t c_maxBands = 8;
    if (bands.size() > c_maxBands || counts.size() < bands.size()) throw std::invalid_argument("applyBandForces: bad band count");
    const std::size_t n = s.size(), m = bands.size();
    std::size_t count[c_maxBands] = {};
    for (std::size_t k = 0; k < n; ++k) {
        if (s.kind[k] != GrainKind::Free) continue;
        const double z = s.z[k];
        for (std::size_t b = 0; b < m; ++b) count[b] += z >= bands[b].zLow && z < bands[b].zHigh ? 1 : 0;
    }
    double fx[c_maxBands], fz[c_maxBands];
    for (std::size_t b = 0; b < m; ++b) {
        counts[b] = count[b];
        fx[b] = count[b] > 0 ? bands[b].totalFx / static_cast<double>(count[b]) : 0.0;
        fz[b] = count[b] > 0 ? bands[b].totalFz / static_cast<double>(count[b]) : 0.0;
    }
    for (std::size_t k = 0; k < n; ++k) {
        if (s.kind[k] != GrainKind::Free) continue;
        const double z = s.z[k];
        for (std::size_t b = 0; b < m; ++b)
            if (z >= bands[b].zLow && z < bands[b].zHigh) {
                s.fx[k] += fx[b];
                s.fz[k] += fz[b];
            }
    }
}

}  // namespace dem2d
