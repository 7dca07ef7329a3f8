// A restored checkpoint judged as a whole (issue 39): every counter, grid and flag of the run is
// checked against the profile and against the others before a step is taken, so that a crafted or
// damaged checkpoint is refused (CheckpointError, exit InvalidCheckpoint) instead of running to a
// "completed" run with altered profiles, half a measurement or NaN results.
#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "io/checkpoint_file.hpp"
#include "run_state.hpp"
#include "scenes/scene_types.hpp"

namespace dem2d {

namespace {

std::uint64_t stepsFor(double duration, double dt) { return static_cast<std::uint64_t>(std::llround(duration / dt)); }

[[noreturn]] void refuse(const std::string& path, const std::string& what) {
    throw CheckpointError(path + ": checkpoint " + what);
}

bool allFinite(const std::vector<double>& values) {
    return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

void checkRestoredGeometry(const RunState& run, const std::string& path) {
    const Simulation& sim = *run.sim;
    const SceneType* type = findSceneType(run.profile.scene.type);
    const bool walled = type && type->walls;
    if (sim.box().periodicZ == walled)
        refuse(path, fmt::format("box.periodic_z = {}: a {} scene's box is {}periodic along z", sim.box().periodicZ,
                                 run.profile.scene.type, walled ? "not " : ""));
    if (sim.walls().has_value() != walled)
        refuse(path, fmt::format("walls.present = {}, but the profile's scene {} {} walls", sim.walls().has_value(),
                                 run.profile.scene.type, walled ? "has" : "has no"));
    std::size_t wallGrains = 0;
    const ParticleStore& s = sim.store();
    for (std::size_t k = 0; k < s.size(); ++k) wallGrains += s.kind[k] == GrainKind::Wall ? 1 : 0;
    const std::size_t wallIds = walled ? sim.walls()->bottom.grainIds.size() + sim.walls()->top.grainIds.size() : 0;
    if (wallGrains != wallIds)
        refuse(path, fmt::format("grains.kind: {} wall grains, but the walls hold {}", wallGrains, wallIds));
    if (walled && !(std::abs(sim.box().lx - run.profile.shearCell.lx) <= 1e-9 * run.profile.shearCell.lx))
        refuse(path, fmt::format("box.lx = {} differs from the profile's shear_cell.lx = {}", sim.box().lx,
                                 run.profile.shearCell.lx));
    if (!(type && type->sheared) && sim.box().shearVelocity != 0)
        refuse(path, fmt::format("box.shear_velocity = {}: a {} scene is not sheared", sim.box().shearVelocity,
                                 run.profile.scene.type));
}

void checkRestoredProgress(const RunState& run, const std::string& path) {
    const Simulation& sim = *run.sim;
    const MeasureSettings& ms = run.profile.measure;
    const double dt = sim.dt();
    const std::uint64_t transient = stepsFor(ms.transient, dt), window = stepsFor(ms.duration, dt);
    const std::uint64_t blockSteps =
        std::max<std::uint64_t>(static_cast<std::uint64_t>(ms.sampleInterval), stepsFor(ms.duration / static_cast<double>(ms.blocks), dt));
    if (run.transientEnd < transient || run.transientEnd - transient > sim.steps())
        refuse(path, fmt::format("run.transient_end = {}: the transient of {} steps cannot end there at step {}",
                                 run.transientEnd, transient, sim.steps()));
    if (run.measureEnd < run.transientEnd || run.measureEnd - run.transientEnd < window)
        refuse(path, fmt::format("run.measure_end = {}: the measurement of {} steps after the transient's end {} ends later",
                                 run.measureEnd, window, run.transientEnd));
    const std::uint64_t extra = run.measureEnd - run.transientEnd - window;
    const std::uint64_t longest = std::max(window, ms.adaptive() ? stepsFor(ms.maxDuration, dt) : window);
    if (extra > 0 && (!ms.adaptive() || extra % blockSteps != 0 || run.measureEnd - run.transientEnd > longest))
        refuse(path, fmt::format("run.measure_end = {}: {} steps beyond the measurement's {}, which {}", run.measureEnd,
                                 extra, window,
                                 ms.adaptive() ? "is not a whole number of blocks within measure.max_duration"
                                               : "a run of fixed length never takes"));
    if (sim.steps() > run.measureEnd)
        refuse(path, fmt::format("simulation.steps = {} is past run.measure_end = {}", sim.steps(), run.measureEnd));
    if (!(run.cost.wallSeconds >= 0) || !(run.cost.timedSecondsBefore >= 0) || !std::isfinite(run.cost.timedSecondsBefore) ||
        run.cost.timedStepsBefore > sim.steps())
        refuse(path, "run.wall_seconds/run.timed_*: negative, not finite, or more steps timed than taken");
    if (!run.timeseries.starts_with(thermoHeader()))
        refuse(path, "run.timeseries does not start with timeseries.csv's header");
}

namespace {

void checkRestoredProfiles(const RunState& run, const std::string& path, std::uint64_t sampled) {
    const Simulation& sim = *run.sim;
    const MeasureSettings& ms = run.profile.measure;
    const SlabProfiles& p = *run.measured.profiles;
    const std::size_t count = p.slabCount();
    const double width = p.slabWidth(), extent = width * static_cast<double>(count);
    if (sim.walls()) {
        // (the gap the grid was laid across, at the first sample, is not the gap now: the walls close in)
        if (width != ms.slabWidth)
            refuse(path, fmt::format("profiles.slab_width = {}: a walled cell's slabs are measure.slab_width = {} wide",
                                     width, ms.slabWidth));
    } else if (std::abs(width / ms.slabWidth - 1) > 0.5 / static_cast<double>(count) + 1e-9 ||
               std::abs(extent - sim.box().lz) > 0.5 * sim.box().lz) {
        refuse(path, fmt::format("profiles.slab_width/slab_count = {} x {}: not whole slabs of ~measure.slab_width = {} "
                                 "tiling the period lz = {:.4g} d",
                                 width, count, ms.slabWidth, sim.box().lz));
    }
    // exact since the checkpoint keeps the grid as laid; checkpoints written before recomputed it (1e-15 off)
    if (!(std::abs(p.zMin() + 0.5 * extent) <= 1e-12 * extent))
        refuse(path, fmt::format("profiles.z_min = {}: the slabs are laid centred, from {}", p.zMin(), -0.5 * extent));
    const std::uint64_t window = stepsFor(ms.duration, sim.dt()) / static_cast<std::uint64_t>(ms.sampleInterval);
    const std::uint64_t perBlock = std::max<std::uint64_t>(1, window / static_cast<std::uint64_t>(ms.blocks));
    if (p.samplesPerBlock() != perBlock)
        refuse(path, fmt::format("profiles.samples_per_block = {}: the measurement's {} samples in {} blocks make {}",
                                 p.samplesPerBlock(), window, ms.blocks, perBlock));
    if (p.rawSamplesInBlock() != sampled % perBlock || p.completedBlocks() != sampled / perBlock)
        refuse(path, fmt::format("profiles.blocks_done/samples_in_block = {}/{}: {} samples make {}/{}", p.completedBlocks(),
                                 p.rawSamplesInBlock(), sampled, sampled / perBlock, sampled % perBlock));
    if (!allFinite(p.rawSums()) || !allFinite(p.rawBlocks()))
        refuse(path, "profiles.sums/blocks: a value that is not finite");
}

}  // namespace

void checkRestoredSamples(const RunState& run, const std::string& path) {
    const Simulation& sim = *run.sim;
    const MeasureSettings& ms = run.profile.measure;
    const auto interval = static_cast<std::uint64_t>(ms.sampleInterval);
    const std::uint64_t sampled = sim.steps() > run.transientEnd ? (std::min(sim.steps(), run.measureEnd) - run.transientEnd) / interval : 0;
    // the series a sample of this scene adds, by name (the scene's own, and the run's overlaps)
    Measurements scratch;
    run.scene->sample(sim, scratch);
    std::set<std::string> expected{std::string(sampled::c_overlapMean.name), std::string(sampled::c_overlapMax.name)};
    for (const auto& [name, values] : scratch.series) expected.insert(name);
    const Measurements& m = run.measured;
    if (sampled > 0) {
        std::set<std::string> names;
        for (const auto& [name, values] : m.series) names.insert(name);
        if (names != expected)
            refuse(path, fmt::format("samples.*: the series {} are not this scene's ({})", fmt::join(names, ", "),
                                     fmt::join(expected, ", ")));
    } else if (!m.series.empty()) {
        refuse(path, fmt::format("samples.*: {} series before the measurement began", m.series.size()));
    }
    for (const auto& [name, values] : m.series) {
        if (values.size() != sampled)
            refuse(path, fmt::format("samples.{}: {} samples, but steps {} to {} every {} take {}", name, values.size(),
                                     run.transientEnd, std::min(sim.steps(), run.measureEnd), interval, sampled));
        if (!allFinite(values)) refuse(path, fmt::format("samples.{}: a sample that is not finite", name));
    }
    if (m.profiles.has_value() != (sampled > 0))
        refuse(path, fmt::format("profiles.present = {} after {} samples", m.profiles.has_value(), sampled));
    if (m.profiles) checkRestoredProfiles(run, path, sampled);
}

}  // namespace dem2d
