// A run's checkpoint: everything that continues it bitwise, written and restored; the resume
// path for the fuzz target.
#include "run_session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include <fmt/format.h>
#include <unistd.h>

#include "analysis/blocking_analysis.hpp"
#include "analysis/stationarity.hpp"
#include "core/observables.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/configuration_file.hpp"
#include "io/io_error.hpp"
#include "io/lammps_data_file.hpp"
#include "io/saved_fields.hpp"
#include "io/simulation_checkpoint.hpp"
#include "io/snapshot_files.hpp"
#include "io/toml_output.hpp"
#include "profile/profile_loader.hpp"
#include "profile_sampling.hpp"
#include "profile_tables.hpp"
#include "io/python_plots.hpp"
#include "progress_meter.hpp"
#include "version.hpp"

namespace dem2d {

namespace {

std::string writerName() { return fmt::format("dem2d {} ({})", c_version, c_gitHash); }  // "dem2d <version> (<commit>)"

}  // namespace

void RunSession::writeCheckpoint() {
    state_.cost.account();
    FieldWriter w;
    w.putString("writer.dem2d", writerName());
    w.putString("profile.resolved", state_.profile.resolvedToml);
    writeSimulationFields(w, *state_.sim);
    state_.scene->save(w);
    SaveFields save{w, "run."};
    state_.visitProgress(save);  // the writer only reads
    w.put<std::uint64_t>("run.timed_steps", state_.cost.timedSteps(state_.sim->steps()));
    w.put("run.timed_seconds", state_.cost.timedSeconds());
    const Measurements& m = state_.measured;
    for (const auto& [name, values] : m.series) w.putArray("samples." + name, values);
    w.put("profiles.present", m.profiles.has_value());
    if (m.profiles) saveFields(w, "profiles.", *m.profiles);
    writeCheckpointFile((state_.dir / "checkpoint.dem2d").string(), w);
}

RunSession RunSession::resume(const std::filesystem::path& directory, bool quiet) {
    RunSession session;
    session.signals_ = std::make_unique<StopSignals>();
    session.state_.dir = directory;
    session.quiet_ = quiet;
    session.loadCheckpoint();
    return session;
}

void RunSession::loadCheckpoint() {
    const std::string path = (state_.dir / "checkpoint.dem2d").string();
    FieldReader r = readCheckpointFile(path);  // IoError when the disk refuses it: the checkpoint is not judged
    // whatever refuses what the file holds refuses the checkpoint (exit InvalidCheckpoint): a sweep
    // tells that from a failure of the disk, and redoes the point only then
    try {
        restoreFields(r, path);
    } catch (const CheckpointError&) {
        throw;
    } catch (const IoError&) {
        throw;
    } catch (const std::bad_alloc&) {
        throw CheckpointError(path + ": its sizes ask for more memory than this machine has");
    } catch (const std::exception& e) {
        throw CheckpointError(path + ": " + e.what());
    }
    fmt::print("dem2d {} ({}): resuming {} at step {} of {}\n", c_version, c_gitHash, state_.dir.string(), state_.sim->steps(),
               state_.measureEnd);
}

void RunSession::restoreAndStep(FieldReader payload, std::uint64_t steps) {
    RunSession session;
    session.quiet_ = true;
    session.restoreFields(payload, "fuzz.dem2d");
    Operations ops;
    session.addStepOperations(ops, false);  // the run's own operations, but no file
    for (std::uint64_t k = 0; k < steps; ++k) ops.step(*session.state_.sim);
}


void RunSession::restoreFields(FieldReader& r, const std::string& path) {
    // checkpoints record their writer since 1d525aa; a refusal says who wrote the file and who reads it
    const std::string writer = r.has("writer.dem2d") ? r.getString("writer.dem2d") : "a dem2d older than 1d525aa";
    try {
        restoreWrittenFields(r, path);
    } catch (const std::runtime_error& e) {
        if (writer == writerName()) throw;
        throw CheckpointError(path + ": written by " + writer + ", read by " + writerName() + ": " + e.what());
    }
}

void RunSession::restoreWrittenFields(FieldReader& r, const std::string& path) {
    state_.profile = loadProfileFromString(r.getString("profile.resolved"), path);
    state_.measured.blocks = static_cast<std::size_t>(state_.profile.measure.blocks);
    state_.measured.duration = state_.profile.measure.duration;
    state_.scene = makeScene(state_.profile);
    const ContactParams contact = deriveContactParams(state_.profile.contact, state_.profile.scene.grainMass);
    state_.sim = std::make_unique<Simulation>(readSimulationFields(r, contact, stepSettingsOf(state_.profile, contact)));
    checkRestoredGeometry(state_, path);  // the box, walls and kinds the scene's own restore relies on
    state_.scene->load(r, *state_.sim);
    LoadFields load{r, "run."};
    state_.visitProgress(load);
    // the cost of the earlier sessions; a checkpoint written before these fields existed starts at 0
    if (r.has("run.timed_steps")) state_.cost.timedStepsBefore = r.get<std::uint64_t>("run.timed_steps");
    if (r.has("run.timed_seconds")) state_.cost.timedSecondsBefore = r.get<double>("run.timed_seconds");
    state_.cost.sessionFirstStep = state_.sim->steps();
    FiniteFields finite{"run.", {}};
    state_.visitProgress(finite);
    if (!finite.notFinite.empty()) throw CheckpointError(path + ": checkpoint run.wall_seconds is not finite");
    Measurements& m = state_.measured;
    m.sampleTime = static_cast<double>(state_.profile.measure.sampleInterval) * state_.sim->dt();
    for (const std::string& name : r.namesWithPrefix("samples."))
        r.getArray(name, m.series[name.substr(std::string("samples.").size())]);
    if (r.get<bool>("profiles.present")) {
        const double zMin = r.get<double>("profiles.z_min"), width = r.get<double>("profiles.slab_width");
        const auto count = r.get<std::uint64_t>("profiles.slab_count");
        const auto perBlock = r.get<std::uint64_t>("profiles.samples_per_block");
        // the grid's size is checked before anything is allocated for it
        if (count == 0 || count > 1000000 || !(width > 0) || !std::isfinite(width) || !std::isfinite(zMin))
            throw CheckpointError(path + ": checkpoint profiles.slab_count/slab_width/z_min do not describe a slab grid");
        m.profiles.emplace(zMin, width, count, state_.sim->box().lx, m.blocks, std::max<std::uint64_t>(1, perBlock));
        const std::size_t sums = m.profiles->rawSums().size();
        loadFields(r, "profiles.", *m.profiles);  // the grid as checked above, then its sums and counters
        if (m.profiles->samplesPerBlock() == 0)
            throw CheckpointError(path + ": checkpoint profiles.samples_per_block is 0");
        // compared by division: a crafted blocks_done near 2^64 must not wrap a product into a match
        const std::size_t blockValues = m.profiles->rawBlocks().size();
        if (m.profiles->rawSums().size() != sums || blockValues % sums != 0 ||
            blockValues / sums != m.profiles->completedBlocks())
            throw CheckpointError(path + ": checkpoint profile arrays do not match the slab grid");
    }
    r.requireAllRead();
    checkRestoredProgress(state_, path);
    checkRestoredSamples(state_, path);
}

}  // namespace dem2d
