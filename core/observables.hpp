// Whole-system observables: energies, momenta, packing fraction (reduced units).
#pragma once

#include <algorithm>
#include <cmath>

#include "contact_params.hpp"
#include "neighbor_list.hpp"
#include "particle_store.hpp"
#include "periodic_box.hpp"

namespace dem2d {

struct Momentum {
    double px = 0, pz = 0;  // linear (reduced, m d / t0)
    double angular = 0;     // about the origin, orbital + spin (reduced, m d^2 / t0)
};

// Translational plus rotational kinetic energy of the free grains (reduced, P_w d^2).
double kineticEnergy(const ParticleStore& store);

// Elastic energy stored in the contacts: k_n delta^2 / 2 + k_t xi^2 / 2 (reduced, P_w d^2).
double elasticEnergy(const ParticleStore& store, const PairList& pairs, const PeriodicBox& box,
                     const ContactParams& params);

// Momenta of the free grains. The angular part uses unwrapped-looking positions as
// stored, so it is meaningful only while no grain crosses a periodic boundary.
Momentum momentum(const ParticleStore& store);

// Overlaps delta / (R_i + R_j) of the touching pairs of a list (reduced; the guard's measure).
struct OverlapStatistics {
    double mean = 0;  // over touching pairs
    double max = 0;
    std::size_t contacts = 0;
};
OverlapStatistics contactOverlaps(const ParticleStore& store, const PairList& pairs, const PeriodicBox& box);

// contactOverlaps' accumulation, pair by pair, for a pass over the pairs that does other work too
// (the profile sampler): the same pairs in the same order give the same statistics bit for bit.
class OverlapAccumulator {
public:
    // reach = R_i + R_j, dist2 = the minimum-image squared distance
    void add(double reach, double dist2) {
        const double delta = reach - std::sqrt(dist2);
        if (delta <= 0) return;
        sum_ += delta / reach;
        o_.max = std::max(o_.max, delta / reach);
        ++o_.contacts;
    }
    OverlapStatistics result() const {
        OverlapStatistics o = o_;
        o.mean = o.contacts > 0 ? sum_ / static_cast<double>(o.contacts) : 0.0;
        return o;
    }

private:
    OverlapStatistics o_;
    double sum_ = 0;
};

// Total disk area over the box area.
double packingFraction(const ParticleStore& store, const PeriodicBox& box);

}  // namespace dem2d
