// The budget of a profile: steps, memory and cost from the profile alone, in doubles (a step count
// may be beyond any integer: that is what is refused), and the refusals naming the key.
#include "profile_budget.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <unistd.h>

#include "analysis/slab_profiles.hpp"
#include "core/contact_params.hpp"
#include "scenes/scene_types.hpp"
#include "scenes/shear_cell_scene.hpp"

namespace dem2d {

namespace {

// Bytes per grain: the store (13 arrays of 8 bytes, a permutation's scratch), the Verlet list (~6
// pairs of i, j, spring and radii sum, 32 bytes each, and the colouring's order), the cell grid's
// sort. Measured (/usr/bin/time, profiles/default.toml, 1 t0): 0.80 and 0.85 kB of resident memory
// per grain above the program's own 8 MB at 32 000 and 128 000 grains; 1 kB leaves room.
constexpr double c_bytesPerGrain = 1000;
// Per-sample scalars kept (the scenes sample at most ~12 series), each in memory, in the checkpoint's
// payload and in the blocking analysis' copy.
constexpr double c_bytesPerSample = 12 * 8 * 3;
// A row of timeseries.csv, in memory and in the checkpoint.
constexpr double c_bytesPerThermoRow = 2 * 250;
// Columns of the time-resolved profiles (profiles_blocks.csv) besides the accumulated fields.
constexpr double c_blockColumns = 40;

double stepsOf(double time, double dt) { return dt > 0 ? std::ceil(time / dt) : 0; }

std::string gib(double bytes) { return fmt::format("{:.3g} GiB", bytes / (1024.0 * 1024.0 * 1024.0)); }

bool generatesPackingByCompression(const RunProfile& p) {
    const SceneType* type = findSceneType(p.scene.type);
    return type && !type->walls && p.scene.initialConfiguration.empty();
}

}  // namespace

double ProfileBudget::coreHours() const {
    return grains * totalSteps() * c_nominalNsPerParticleStep * 1e-9 / 3600;
}

std::string ProfileBudget::summary() const {
    return fmt::format("{:.3g} steps (preparation <= {:.3g}, transient {:.3g}, measurement {:.3g}) of {:.4g} grains, "
                       "~{:.3g} MiB, ~{:.2g} core-h at {:.0f} ns/particle-step",
                       totalSteps(), preparationSteps, transientSteps, measurementSteps, grains,
                       memoryBytes() / (1024.0 * 1024.0), coreHours(), c_nominalNsPerParticleStep);
}

ProfileBudget estimateBudget(const RunProfile& p, double grains) {
    ProfileBudget b;
    const ContactParams contact = deriveContactParams(p.contact, p.scene.grainMass);
    b.dt = timeStep(contact, p.numerics.stepsPerCollision);
    const SceneType* type = findSceneType(p.scene.type);
    const bool walled = type && type->walls;
    if (grains > 0) b.grains = grains;
    else if (!p.scene.initialConfiguration.empty()) b.grains = 0;
    else if (walled) b.grains = shearCellFreeGrains(p) + shearCellWallGrains(p);
    else b.grains = static_cast<double>(p.scene.grains);

    const MeasureSettings& m = p.measure;
    if (generatesPackingByCompression(p)) b.preparationSteps = stepsOf(p.preparation.maxTime, b.dt);
    b.transientSteps = stepsOf(m.transient, b.dt);
    b.measurementSteps = stepsOf(m.adaptive() ? std::max(m.duration, m.maxDuration) : m.duration, b.dt);

    b.samples = std::floor(b.measurementSteps / static_cast<double>(std::max<std::int64_t>(1, m.sampleInterval)));
    const double height = walled ? p.shearCell.gap() + 4.0 : p.scene.lz;
    b.slabs = std::ceil(height / m.slabWidth);
    b.blocks = static_cast<double>(m.blocks) * (m.adaptive() && m.duration > 0 ? std::max(1.0, m.maxDuration / m.duration) : 1.0);

    b.grainBytes = b.grains * c_bytesPerGrain;
    if (!walled && p.scene.initialConfiguration.empty()) {
        // the insertion's grid: a list per cell of the largest diameter
        const double cells = std::ceil(p.scene.lx / p.scene.diameterMax) * std::ceil(p.scene.lz / p.scene.diameterMax);
        b.gridBytes = cells * 24;
    }
    b.profileBytes = b.slabs * 8 * (static_cast<double>(SlabProfiles::c_fieldCount) * (b.blocks + 2) + c_blockColumns * b.blocks);
    b.sampleBytes = b.samples * c_bytesPerSample;
    b.seriesBytes = b.totalSteps() / static_cast<double>(std::max<std::int64_t>(1, p.output.thermoInterval)) * c_bytesPerThermoRow;
    return b;
}

std::vector<BudgetProblem> budgetProblems(const RunProfile& p, const ProfileBudget& b) {
    std::vector<BudgetProblem> problems;
    const LimitSettings& limits = p.limits;
    const std::string timeStepText =
        fmt::format("dt = {:.4g} t0 (t_c / numerics.n_c, t_c from contact.kn and scene.grain_mass)", b.dt);
    auto steps = [&](const char* key, double value, double count) {
        if (count > limits.maxSteps)
            problems.push_back({key, fmt::format("{:.6g} t0 is {:.4g} steps at {}, more than limits.max_steps = {:.4g}",
                                                 value, count, timeStepText, limits.maxSteps)});
    };
    if (b.preparationSteps > 0) steps("preparation.max_time", p.preparation.maxTime, b.preparationSteps);
    steps("measure.transient", p.measure.transient, b.transientSteps);
    steps(p.measure.adaptive() ? "measure.max_duration" : "measure.duration",
          p.measure.adaptive() ? p.measure.maxDuration : p.measure.duration, b.measurementSteps);
    if (problems.empty() && b.totalSteps() > limits.maxSteps)
        problems.push_back({"limits.max_steps", fmt::format("the phases together take {:.4g} steps at {}, more than {:.4g}",
                                                            b.totalSteps(), timeStepText, limits.maxSteps)});
    if (!problems.empty()) return problems;  // the rest counts those steps

    if (generatesPackingByCompression(p) && p.scene.lx > 0 && p.scene.lz > 0) {
        // the servo compresses at most at max_strain_rate (tanh(-1) of it while the grains do not touch):
        // a box far too large for its grains does not reach a packing in preparation.max_time (the run goes
        // on from a loose one: said, not refused)
        const double dMin = p.scene.diameterMin, dMax = p.scene.diameterMax;
        const double phi0 = b.grains * std::numbers::pi / 4 * (dMax * dMax + dMax * dMin + dMin * dMin) / 3 /
                            (p.scene.lx * p.scene.lz);
        constexpr double c_jammed = 0.8, c_gasRate = 0.76;  // tanh(1)
        const double needed = std::log(c_jammed / phi0) / (2 * c_gasRate * p.preparation.maxStrainRate);
        if (phi0 < c_jammed && needed > p.preparation.maxTime)
            problems.push_back({"scene.lx", fmt::format("the box holds its grains at packing fraction {:.3g}: compressing "
                                                        "it to {} at preparation.max_strain_rate takes at least {:.4g} t0, "
                                                        "more than preparation.max_time = {:.4g} t0 (a smaller box, or "
                                                        "more grains)",
                                                        phi0, c_jammed, needed, p.preparation.maxTime),
                                true});
    }

    const double memoryLimit = memoryLimitBytes(limits);
    if (b.memoryBytes() > memoryLimit) {
        // named by the part that asks most
        const SceneType* type = findSceneType(p.scene.type);
        const struct {
            double bytes;
            const char* key;
        } parts[] = {{b.grainBytes, !p.scene.initialConfiguration.empty() ? "scene.initial_configuration"
                                    : type && type->walls                ? "shear_cell.lx"
                                                                         : "scene.grains"},
                     {b.gridBytes, "scene.lx"},
                     {b.profileBytes, b.blocks > b.slabs ? "measure.blocks" : "measure.slab_width"},
                     {b.sampleBytes, "measure.sample_interval"},
                     {b.seriesBytes, "output.thermo_interval"}};
        const auto largest = std::max_element(std::begin(parts), std::end(parts),
                                              [](const auto& x, const auto& y) { return x.bytes < y.bytes; });
        problems.push_back(
            {largest->key,
             fmt::format("the run needs ~{} (grains {}, insertion grid {}, slab profiles {} for {:.4g} slabs x {:.4g} "
                         "blocks, samples {}, time series {}), more than limits.max_memory_gib allows ({}{})",
                         gib(b.memoryBytes()), gib(b.grainBytes), gib(b.gridBytes), gib(b.profileBytes), b.slabs,
                         b.blocks, gib(b.sampleBytes), gib(b.seriesBytes), gib(memoryLimit),
                         limits.maxMemoryGib > 0 ? "" : ": 80 % of this machine's memory")});
    }
    if (b.coreHours() > limits.maxCoreHours)
        problems.push_back({"limits.max_core_hours",
                            fmt::format("the run would take ~{:.3g} core-h ({:.4g} grains x {:.4g} steps at {:.0f} "
                                        "ns/particle-step), more than {:.4g}",
                                        b.coreHours(), b.grains, b.totalSteps(), c_nominalNsPerParticleStep,
                                        limits.maxCoreHours)});
    return problems;
}

double machineMemoryBytes() {
    const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
    return pages > 0 && pageSize > 0 ? static_cast<double>(pages) * static_cast<double>(pageSize) : 8.0 * (1ull << 30);
}

double memoryLimitBytes(const LimitSettings& limits) {
    return limits.maxMemoryGib > 0 ? limits.maxMemoryGib * 1024.0 * 1024.0 * 1024.0 : 0.8 * machineMemoryBytes();
}

}  // namespace dem2d
