// Scalar reference kernel: one pair at a time, in list order, double precision.
#include "reference_kernel.hpp"

#include "contact_law.hpp"

namespace dem2d {

template <ContactLaw law, Friction friction>
void referenceContactForces(const ContactParams& params, ParticleStore& s, PairList& pairs,
                            const PeriodicBox& box, double dt, PairRange range, ForceDiagnostics& diag) {
    for (std::size_t p = range.begin; p < range.end; ++p) {
        const auto i = pairs.i[p], j = pairs.j[p];
        const PairState<double> pair = gatherPair(s, box, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));

        const PairForce<double> f = pairContact<law, friction>(params, pair, pairs.xi[p], dt);
        if (f.overlap <= 0) continue;

        s.fx[i] += f.fx;
        s.fz[i] += f.fz;
        s.fx[j] -= f.fx;
        s.fz[j] -= f.fz;
        if constexpr (friction == Friction::Coulomb) {  // no torque without friction (and no spin stored)
            s.torque[i] += f.torqueI;
            s.torque[j] += f.torqueJ;
        }

        ++diag.contacts;
        diag.virialXX += pair.dx * f.fx;
        diag.virialZZ += pair.dz * f.fz;
        diag.virialXZ += pair.dx * f.fz;
        diag.virialZX += pair.dz * f.fx;
        const double overlapFraction = f.overlap / (pair.ri + pair.rj);
        if (overlapFraction > diag.maxOverlapFraction) {
            diag.maxOverlapFraction = overlapFraction;
            diag.maxOverlapIdI = s.id[i];
            diag.maxOverlapIdJ = s.id[j];
        }
    }
}

#define DEM2D_REFERENCE_INSTANTIATE(law, friction)                                                  \
    template void referenceContactForces<law, friction>(const ContactParams&, ParticleStore&, PairList&, \
                                                         const PeriodicBox&, double, PairRange, ForceDiagnostics&);
DEM2D_REFERENCE_VARIANTS(DEM2D_REFERENCE_INSTANTIATE)
#undef DEM2D_REFERENCE_INSTANTIATE

}  // namespace dem2d
