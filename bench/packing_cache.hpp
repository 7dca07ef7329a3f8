// Dense packings for the benchmarks, prepared once per (size, friction): a 2000-grain packing
// compressed to P = 1, tiled periodically for larger sizes, optionally sheared (Lees-Edwards).
#pragma once

#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "core/random.hpp"
#include "scenes/packing_preparation.hpp"
#include "profile/profile_loader.hpp"

namespace dem2d::bench {

struct Packing {
    ParticleStore store;
    PeriodicBox box;
};

// The default law; Hertz with the k_n whose stiffness at the unit force equals the default Hooke k_n
// (1.5 k_n sqrt(delta_1 / 4) = k_n,Hooke, i.e. k_n = (k_n,Hooke / (0.75 2^(1/3)))^(3/2)), so that the
// Hooke-prepared packings carry Hertz contacts of about the same overlaps and count.
inline ContactSettings benchContact(Friction friction, ContactLaw law = ContactLaw::Hooke) {
    ContactSettings c = loadProfileFromString("", "bench").contact;
    if (friction == Friction::Off) c.friction = 0;
    if (law == ContactLaw::Hertz) {
        c.law = law;
        c.kn = std::pow(c.kn / (0.75 * std::cbrt(2.0)), 1.5);
    }
    return c;
}

inline StepSettings benchStep(const ContactParams& contact) {
    const RunProfile profile = loadProfileFromString("", "bench");
    StepSettings step;
    step.dt = timeStep(contact, profile.numerics.stepsPerCollision);
    step.skin = profile.numerics.skin;
    step.guards = profile.guards;
    step.guardInterval = profile.guardInterval;
    return step;
}

class PackingCache {
public:
    // n must be 2000 k^2 (tiles of the base packing) or at most 2000.
    const Packing& get(std::size_t n, Friction friction) {
        const auto key = std::pair{n, friction};
        if (auto it = packings_.find(key); it != packings_.end()) return it->second;
        const std::size_t baseSize = n >= 2000 ? 2000 : n;
        const Packing& base = basePacking(baseSize, friction);
        const int tiles = static_cast<int>(std::lround(std::sqrt(static_cast<double>(n / baseSize))));
        if (static_cast<std::size_t>(tiles) * static_cast<std::size_t>(tiles) * baseSize != n)
            throw std::invalid_argument("benchmark size must be 2000 k^2 or at most 2000");
        Packing tiled{ParticleStore{}, base.box};
        tiled.store = tilePeriodically(base.store, tiled.box, tiles, tiles);
        return packings_.emplace(key, std::move(tiled)).first->second;
    }

private:
    const Packing& basePacking(std::size_t n, Friction friction) {
        const auto key = std::pair{n, friction};
        if (auto it = packings_.find(key); it != packings_.end()) return it->second;
        RunProfile profile = loadProfileFromString("", "bench");
        profile.scene.grains = static_cast<std::int64_t>(n);
        const double side = std::sqrt(static_cast<double>(n) * 0.7959 / 0.4);  // start at packing fraction 0.4
        PeriodicBox box{side, side, true};
        Random random(profile.numerics.seed);
        ParticleStore store = insertRandomGrains(profile.scene, box, random);
        const ContactParams contact = deriveContactParams(benchContact(friction), 1.0);
        Simulation sim(std::move(store), box, contact, benchStep(contact));
        PreparationSettings fast = profile.preparation;
        fast.maxStrainRate = 0.05;
        fast.maxTime = 60;
        compressToPressure(sim, 1.0, fast);
        return packings_.emplace(key, Packing{sim.store(), sim.box()}).first->second;
    }

    std::map<std::pair<std::size_t, Friction>, Packing> packings_;
};

inline PackingCache& packings() {
    static PackingCache cache;
    return cache;
}

}  // namespace dem2d::bench
