// Test oracle: contact forces of a state by brute force over all pairs (minimum image, no cells,
// no neighbour list), the contact law evaluated with the given springs and no spring update.
#pragma once

#include <algorithm>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "core/neighbor_list.hpp"
#include "kernels/contact_law.hpp"

namespace dem2d::test {

struct AllPairsForces {
    std::vector<double> fx, fz, torque;  // by store index
    std::size_t contacts = 0;
};

// O(N^2): every pair of grains (at least one free) once, i the lower stable id as in the lists.
inline AllPairsForces allPairsForces(const ParticleStore& s, const PeriodicBox& box, const ContactParams& params,
                                     const std::vector<ContactRecord>& springs) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, double> xiOf;
    for (const auto& c : springs) xiOf[{c.idLow, c.idHigh}] = c.xi;
    AllPairsForces out;
    out.fx.assign(s.size(), 0.0);
    out.fz.assign(s.size(), 0.0);
    out.torque.assign(s.size(), 0.0);
    for (std::size_t a = 0; a < s.size(); ++a)
        for (std::size_t b = a + 1; b < s.size(); ++b) {
            if (s.invMass[a] == 0 && s.invMass[b] == 0) continue;
            const bool aFirst = s.id[a] < s.id[b];
            const auto i = static_cast<std::uint32_t>(aFirst ? a : b), j = static_cast<std::uint32_t>(aFirst ? b : a);
            const auto found = xiOf.find({s.id[i], s.id[j]});
            double xi = found == xiOf.end() ? 0.0 : found->second;
            const PairState<double> pair = gatherPair(s, box, i, j);
            const PairForce<double> f = params.friction > 0 ? pairContact<ContactLaw::Hooke, Friction::Coulomb>(params, pair, xi, 0.0)
                                                            : pairContact<ContactLaw::Hooke, Friction::Off>(params, pair, xi, 0.0);
            if (f.overlap <= 0) continue;
            ++out.contacts;
            out.fx[i] += f.fx;
            out.fz[i] += f.fz;
            out.fx[j] -= f.fx;
            out.fz[j] -= f.fz;
            out.torque[i] += f.torqueI;
            out.torque[j] += f.torqueJ;
        }
    return out;
}

// Largest difference between the store's forces and the oracle's, over the largest force.
inline double worstRelativeForceError(const ParticleStore& s, const AllPairsForces& o) {
    double worst = 0, largest = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
        worst = std::max({worst, std::abs(s.fx[k] - o.fx[k]), std::abs(s.fz[k] - o.fz[k]),
                          std::abs(s.torque[k] - o.torque[k])});
        largest = std::max({largest, std::abs(o.fx[k]), std::abs(o.fz[k])});
    }
    return largest > 0 ? worst / largest : worst;
}

}  // namespace dem2d::test
