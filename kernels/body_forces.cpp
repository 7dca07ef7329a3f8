// Band body forces: count the band's grains, then share the total force among them.
#include "body_forces.hpp"

namespace dem2d {

std::size_t applyBandForce(ParticleStore& s, const ForceBand& band) {
    const std::size_t n = s.size();
    std::size_t count = 0;
    for (std::size_t k = 0; k < n; ++k)
        if (s.kind[k] == GrainKind::Free && s.z[k] >= band.zLow && s.z[k] < band.zHigh) ++count;
    if (count == 0) return 0;
    const double fx = band.totalFx / static_cast<double>(count), fz = band.totalFz / static_cast<double>(count);
    for (std::size_t k = 0; k < n; ++k)
        if (s.kind[k] == GrainKind::Free && s.z[k] >= band.zLow && s.z[k] < band.zHigh) {
            s.fx[k] += fx;
            s.fz[k] += fz;
        }
    return count;
}

}  // namespace dem2d
