// Contact and body-force samples for the slab profiles.
#include "profile_sampling.hpp"

#include <cmath>

#include "kernels/contact_law.hpp"

namespace dem2d {

namespace {

template <ContactLaw law, Friction friction>
OverlapStatistics sampleContactsWith(const Simulation& sim, std::vector<ContactSample>& out) {
    const ParticleStore& s = sim.store();
    const PairList& pairs = sim.neighborList().pairs();
    const PeriodicBox& box = sim.box();
    OverlapAccumulator overlaps;
    for (std::size_t p = 0; p < pairs.size(); ++p) {
        const auto i = pairs.i[p], j = pairs.j[p];
        // most pairs of the list are apart: skip them before the law (a sample's largest cost). The
        // bound is loose by 1e-9 so that no pair the law would find touching is skipped: the samples
        // are bitwise those of evaluating every pair
        double dx = s.x[i] - s.x[j], dz = s.z[i] - s.z[j];
        minimumImage(box, dx, dz);
        const double reach = s.radius[i] + s.radius[j];
        const double dist2 = dx * dx + dz * dz;
        if (dist2 > reach * reach * (1 + 1e-9)) continue;
        // every pair contactOverlaps counts passes the bound (sqrt(d2) < reach: d2 < reach^2), and
        // the pairs come in its order: its statistics, without its own pass over the list
        overlaps.add(reach, dist2);
        const PairState<double> pair = gatherPair(s, box, i, j);
        // dt = 0: the spring already holds this step's update (and its Coulomb cap)
        double xi = pairs.xi[p];
        const PairForce<double> f = pairContact<law, friction>(sim.contact(), pair, xi, 0.0);
        if (f.overlap <= 0) continue;
        ContactSample c{pair.dx, pair.dz, f.fx, f.fz, s.z[i], s.z[j]};
        c.freeI = s.kind[i] == GrainKind::Free;
        c.freeJ = s.kind[j] == GrainKind::Free;
        if constexpr (friction == Friction::Coulomb) {
            // at the Coulomb limit: |F_t| = f F_n up to the rounding of the spring's rescaling
            const double dist = std::sqrt(pair.dx * pair.dx + pair.dz * pair.dz);
            const double nx = pair.dx / dist, nz = pair.dz / dist;
            const double fn = f.fx * nx + f.fz * nz, ft = f.fz * nx - f.fx * nz;
            c.sliding = fn > 0 && std::abs(ft) >= sim.contact().friction * fn * (1 - 1e-9);
        }
        out.push_back(c);
    }
    return overlaps.result();
}

}  // namespace

OverlapStatistics sampleContacts(const Simulation& sim, std::vector<ContactSample>& out) {
    out.clear();
    const bool coulomb = sim.kernel().friction == Friction::Coulomb;
    if (sim.kernel().law == ContactLaw::Hertz)
        return coulomb ? sampleContactsWith<ContactLaw::Hertz, Friction::Coulomb>(sim, out)
                       : sampleContactsWith<ContactLaw::Hertz, Friction::Off>(sim, out);
    return coulomb ? sampleContactsWith<ContactLaw::Hooke, Friction::Coulomb>(sim, out)
                   : sampleContactsWith<ContactLaw::Hooke, Friction::Off>(sim, out);
}

void sampleBodyForces(const Simulation& sim, std::vector<BodyForceSample>& out) {
    out.clear();
    if (!sim.bodyForces()) return;
    const ParticleStore& s = sim.store();
    const int bands = sim.bodyForces()->lines ? 4 : 2;
    for (int b = 0; b < bands; ++b) {
        const ForceBand& band = sim.lastBands()[b];
        const std::size_t count = sim.bandCounts()[b];
        if (count == 0) continue;
        const double fx = band.totalFx / static_cast<double>(count), fz = band.totalFz / static_cast<double>(count);
        for (std::size_t k = 0; k < s.size(); ++k)
            if (s.kind[k] == GrainKind::Free && s.z[k] >= band.zLow && s.z[k] < band.zHigh)
                out.push_back({s.z[k], fx, fz});
    }
}

}  // namespace dem2d
