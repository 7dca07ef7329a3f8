// Periodic packings: insertion, pressure-controlled compression and relaxation, tiling.
#include "packing_preparation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/observables.hpp"

namespace dem2d {

ParticleStore insertRandomGrains(const PackingSceneSettings& scene, const PeriodicBox& box, Random& random) {
    // a coarse grid (cell = largest diameter) makes each overlap test local
    const int nx = std::max(1, static_cast<int>(box.lx / scene.diameterMax));
    const int nz = std::max(1, static_cast<int>(box.lz / scene.diameterMax));
    const double cellX = box.lx / nx, cellZ = box.lz / nz;
    std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(nx) * nz);
    auto cellOf = [&](double x, double z) {
        const int cx = std::min(nx - 1, static_cast<int>(x / cellX));
        const int cz = std::min(nz - 1, static_cast<int>(z / cellZ));
        return std::pair{cx, cz};
    };

    ParticleStore store;
    constexpr int c_attemptsPerGrain = 100000;
    for (std::int64_t k = 0; k < scene.grains; ++k) {
        GrainState g;
        g.radius = 0.5 * random.uniform(scene.diameterMin, scene.diameterMax);
        g.mass = scene.grainMass;
        bool placed = false;
        for (int attempt = 0; attempt < c_attemptsPerGrain && !placed; ++attempt) {
            g.x = random.uniform(0, box.lx);
            g.z = random.uniform(0, box.lz);
            const auto [cx, cz] = cellOf(g.x, g.z);
            placed = true;
            for (int dz = -1; dz <= 1 && placed; ++dz)
                for (int dx = -1; dx <= 1 && placed; ++dx) {
                    const auto& cell = cells[static_cast<std::size_t>((cz + dz + nz) % nz) * nx + (cx + dx + nx) % nx];
                    for (const std::size_t other : cell) {
                        double sx = g.x - store.x[other], sz = g.z - store.z[other];
                        box.minimumImage(sx, sz);
                        const double reach = g.radius + store.radius[other];
                        if (sx * sx + sz * sz < reach * reach) {
                            placed = false;
                            break;
                        }
                    }
                }
        }
        if (!placed)
            throw std::runtime_error("cannot insert grain " + std::to_string(k) + " of " + std::to_string(scene.grains) +
                                     " without overlap: the box is too full (enlarge scene.lx / scene.lz)");
        const std::size_t index = store.add(g);
        const auto [cx, cz] = cellOf(g.x, g.z);
        cells[static_cast<std::size_t>(cz) * nx + cx].push_back(index);
    }
    return store;
}

PreparationReport compressToPressure(Simulation& sim, double pressure, const PreparationSettings& settings,
                                     const std::function<void(double)>& progress) {
    PreparationReport report;
    const std::uint64_t maxSteps = static_cast<std::uint64_t>(std::ceil(settings.maxTime / sim.dt()));
    const std::size_t n = sim.store().size();
    // once near the target, the state must hold for a while before it counts as relaxed
    const std::uint64_t holdSteps = static_cast<std::uint64_t>(std::ceil(1.0 / sim.dt()));
    std::uint64_t held = 0;
    const std::uint64_t start = sim.steps();
    for (std::uint64_t k = 0; k < maxSteps; ++k) {
        // affine strain rate: expand when over-pressed, compress when under-pressed
        const double mismatch = sim.pressure() / pressure - 1;
        const double rate = settings.maxStrainRate * std::tanh(mismatch);
        const double scale = 1 + rate * sim.dt();
        sim.deformAffinely(scale, scale);
        sim.step();

        const bool pressureOk = std::abs(sim.pressure() / pressure - 1) < settings.pressureTolerance;
        const bool calm = kineticEnergy(sim.store()) / static_cast<double>(n) < settings.kineticEnergyPerGrain;
        held = pressureOk && calm ? held + 1 : 0;
        if (held >= holdSteps) {
            report.converged = true;
            break;
        }
        if (progress && k % 2000 == 0) progress(static_cast<double>(k) / static_cast<double>(maxSteps));
    }
    report.steps = sim.steps() - start;
    report.time = static_cast<double>(report.steps) * sim.dt();
    report.pressure = sim.pressure();
    report.packingFraction = packingFraction(sim.store(), sim.box());
    report.kineticEnergyPerGrain = kineticEnergy(sim.store()) / static_cast<double>(n);
    return report;
}

ParticleStore tilePeriodically(const ParticleStore& store, PeriodicBox& box, int nx, int nz) {
    if (nx < 1 || nz < 1) throw std::invalid_argument("tile counts must be at least 1");
    ParticleStore tiled;
    for (int tz = 0; tz < nz; ++tz)
        for (int tx = 0; tx < nx; ++tx)
            for (std::uint32_t grainId = 0; grainId < store.size(); ++grainId) {
                GrainState g = store.grain(store.indexOfId(grainId));
                g.x += tx * box.lx;
                g.z += tz * box.lz;
                tiled.add(g);
            }
    box.lx *= nx;
    box.lz *= nz;
    return tiled;
}

}  // namespace dem2d
