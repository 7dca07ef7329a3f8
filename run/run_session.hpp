// One run of a profile from its scene to its outputs: phases (preparation, transient with the
// scene's controllers, measurement), periodic outputs, checkpoints, and resumption. The session owns
// the run's data (RunState, run_state.hpp) and drives the one loop; the rest of a run is free
// functions over that data.
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "engine/operations.hpp"
#include "engine/stop_request.hpp"
#include "io/checkpoint_file.hpp"
#include "run_state.hpp"

namespace dem2d {

class RunSession {
public:
    // Builds the profile's scene in `directory`, generated and prepared (compression for
    // periodic scenes) or from scene.initial_configuration by the scene's rule; writes profile.toml.
    static RunSession start(const RunProfile& profile, const std::filesystem::path& directory, bool quiet);

    // Continues the run saved in directory/checkpoint.dem2d. Throws CheckpointError (nothing
    // written) if the checkpoint is damaged or from a build with another layout.
    static RunSession resume(const std::filesystem::path& directory, bool quiet);

    // Runs to the end of the measurement (or until a guard trips, or SIGINT/SIGTERM),
    // writes the outputs; returns the exit code (0 done, 3 unstable, 128 + signal).
    // stopAfterStep: stop (with a checkpoint, as on a signal) once this step is done; 0 = never.
    int run(std::uint64_t stopAfterStep = 0);

    const Simulation& simulation() const { return *state_.sim; }

    // The resume path on a checkpoint's payload (what follows the file's header), without a file:
    // restores everything a run would, in memory, and advances `steps` steps through the run's own
    // operations (the scene's, sampling at its interval, the time series) without writing anything.
    // For the resume fuzz target.
    static void restoreAndStep(FieldReader payload, std::uint64_t steps);

private:
    RunSession() = default;
    // The operations every stepping of this run carries, in their order: the scene's, the overlap
    // peak's reset at the transient's end, the sampling (every sample_interval steps of the
    // measurement) and the time series row. `files`: the periodic snapshots and checkpoints too (not
    // on the fuzz target's replay, which writes nothing).
    void addStepOperations(Operations& ops, bool files);
    // progress.toml (step, end step, speed) at most every 2 s, for `dem2d sweep`'s progress view
    void reportProgress(std::chrono::steady_clock::time_point begin, std::uint64_t firstStep);
    // brings the wall time up to now first, so that every checkpoint carries the time spent so far
    void writeCheckpoint();
    void loadCheckpoint();
    void restoreFields(FieldReader& r, const std::string& source);  // refusals name the checkpoint's writer
    void restoreWrittenFields(FieldReader& r, const std::string& source);

    std::unique_ptr<StopSignals> signals_;  // SIGINT / SIGTERM are requests to stop while the session lives
    bool quiet_ = false;
    RunState state_;
    SampleBuffers samples_;
};

}  // namespace dem2d
