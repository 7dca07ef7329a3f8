// Periodic packings: insertion, pressure-controlled compression and relaxation, tiling.
#include "packing_preparation.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/observables.hpp"
#include "engine/operations.hpp"
#include "engine/stop_request.hpp"

namespace dem2d {

namespace {

// The insertion's coarse grid (cell = largest diameter), so that each overlap test is local.
class InsertionGrid {
public:
    InsertionGrid(const PeriodicBox& box, double cellSize)
        : nx_(std::max(1, static_cast<int>(box.lx / cellSize))), nz_(std::max(1, static_cast<int>(box.lz / cellSize))),
          cellX_(box.lx / nx_), cellZ_(box.lz / nz_), cells_(static_cast<std::size_t>(nx_) * nz_) {}

    void add(const ParticleStore& store, std::size_t index) { cells_[cellOf(store.x[index], store.z[index])].push_back(index); }

    // Whether a disk of radius r at (x, z) overlaps no grain of the store.
    bool free(const ParticleStore& store, const PeriodicBox& box, double x, double z, double r) const {
        const int cx = std::min(nx_ - 1, static_cast<int>(x / cellX_)), cz = std::min(nz_ - 1, static_cast<int>(z / cellZ_));
        for (int dz = -1; dz <= 1; ++dz)
            for (int dx = -1; dx <= 1; ++dx)
                for (const std::size_t other : cells_[static_cast<std::size_t>((cz + dz + nz_) % nz_) * nx_ + (cx + dx + nx_) % nx_]) {
                    double sx = x - store.x[other], sz = z - store.z[other];
                    box.minimumImage(sx, sz);
                    const double reach = r + store.radius[other];
                    if (sx * sx + sz * sz < reach * reach) return false;
                }
        return true;
    }

private:
    std::size_t cellOf(double x, double z) const {
        const int cx = std::min(nx_ - 1, static_cast<int>(x / cellX_)), cz = std::min(nz_ - 1, static_cast<int>(z / cellZ_));
        return static_cast<std::size_t>(cz) * nx_ + cx;
    }

    int nx_, nz_;
    double cellX_, cellZ_;
    std::vector<std::vector<std::size_t>> cells_;
};

}  // namespace

ParticleStore insertRandomGrains(const PackingSceneSettings& scene, PeriodicBox& box, Random& random,
                                 int* enlargements) {
    ParticleStore store;
    InsertionGrid grid(box, scene.diameterMax);
    constexpr int c_attemptsPerGrain = 100000;
    // random sequential insertion jams near packing fraction 0.55, and a seed's draw can jam it below
    // the 0.5 a profile may ask: where a grain finds no room, the box and every grain in it are
    // stretched by 5 % (no overlap can appear) and the insertion goes on. A seed that needs no room
    // draws exactly what it always drew; the compression that follows sets the density anyway.
    constexpr double c_stretch = 1.05;
    if (enlargements) *enlargements = 0;
    for (std::int64_t k = 0; k < scene.grains; ++k) {
        throwIfStopRequested();
        GrainState g;
        g.radius = 0.5 * random.uniform(scene.diameterMin, scene.diameterMax);
        g.mass = scene.grainMass;
        bool placed = false;
        for (int tries = 0; !placed; ++tries) {
            for (int attempt = 0; attempt < c_attemptsPerGrain && !placed; ++attempt) {
                g.x = random.uniform(0, box.lx);
                g.z = random.uniform(0, box.lz);
                placed = grid.free(store, box, g.x, g.z, g.radius);
            }
            if (placed) break;
            if (tries == 64)  // 1.05^64 = 23 times the area: only a grain larger than the box stays out
                throw std::runtime_error("cannot insert grain " + std::to_string(k) + " of " + std::to_string(scene.grains) +
                                         " without overlap even in a box 23 times larger (is a grain wider than the box?)");
            box.lx *= c_stretch;
            box.lz *= c_stretch;
            for (std::size_t i = 0; i < store.size(); ++i) store.x[i] *= c_stretch, store.z[i] *= c_stretch;
            grid = InsertionGrid(box, scene.diameterMax);
            for (std::size_t i = 0; i < store.size(); ++i) grid.add(store, i);
            if (enlargements) ++*enlargements;
        }
        grid.add(store, store.add(g));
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
    Operations ops;
    ops.add({"compression_servo", StepPoint::Before, Trigger::everyStep(), [&](std::uint64_t step) {
                 const std::uint64_t k = step - 1 - start;
                 if ((k & 1023) == 0) throwIfStopRequested();  // no checkpoint exists yet: the run stops here
                 // affine strain rate: expand when over-pressed, compress when under-pressed
                 const double mismatch = sim.pressure() / pressure - 1;
                 const double rate = settings.maxStrainRate * std::tanh(mismatch);
                 const double scale = 1 + rate * sim.dt();
                 sim.deformAffinely(scale, scale);
             }});
    ops.add({"relaxed_test", StepPoint::After, Trigger::everyStep(), [&](std::uint64_t step) {
                 const std::uint64_t k = step - 1 - start;
                 const bool pressureOk = std::abs(sim.pressure() / pressure - 1) < settings.pressureTolerance;
                 const bool calm = kineticEnergy(sim.store()) / static_cast<double>(n) < settings.kineticEnergyPerGrain;
                 held = pressureOk && calm ? held + 1 : 0;
                 if (held >= holdSteps) report.converged = true;
                 else if (progress && k % 2000 == 0) progress(static_cast<double>(k) / static_cast<double>(maxSteps));
             }});
    sim.withThreadTeam([&] {
        while (sim.steps() - start < maxSteps && !report.converged) ops.step(sim);
    });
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
