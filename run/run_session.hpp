// One run of a profile from its scene to its outputs: phases (preparation, transient with the
// scene's controllers, measurement), periodic outputs, checkpoints, and resumption.
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <string>

#include "engine/operations.hpp"
#include "engine/simulation.hpp"
#include "engine/stop_request.hpp"
#include "scenes/run_profile.hpp"
#include "scenes/measurements.hpp"
#include "scenes/scene.hpp"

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

    const Simulation& simulation() const { return *sim_; }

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
    void sample();
    // progress.toml (step, end step, speed) at most every 2 s, for `dem2d sweep`'s progress view
    void reportProgress(std::chrono::steady_clock::time_point begin, std::uint64_t firstStep);
    // Refuses (std::invalid_argument) a measure.target_observable the scene does not sample.
    void checkTargetObservable() const;
    // Whether an adaptive run's target is met (precision, steady halves, no trend across blocks,
    // region strain), and the text of what is missing.
    std::string adaptiveVerdict(bool& met) const;
    // blocks the trend tests cut a series into
    std::size_t trendBlocks() const;
    // brings the wall time up to now first, so that every checkpoint carries the time spent so far
    void writeCheckpoint();
    void loadCheckpoint();
    void restoreFields(FieldReader& r, const std::string& source);  // refusals name the checkpoint's writer
    void restoreWrittenFields(FieldReader& r, const std::string& source);
    static std::string writerName();  // "dem2d <version> (<commit>)"
    // the restored state judged as a whole against the profile (run_restore_checks.cpp): the scene's
    // box, walls and grain kinds; the phases' step counters; the samples and the slab profiles' grid
    // and counters. Each throws CheckpointError naming the field.
    void checkRestoredGeometry(const std::string& source) const;
    void checkRestoredProgress(const std::string& source) const;
    void checkRestoredSamples(const std::string& source);
    void checkRestoredProfiles(const std::string& source, std::uint64_t sampled) const;
    void writeOutputs(const std::string& status) const;
    static std::string thermoHeader();  // timeseries.csv's columns, declared once
    std::string thermoRow() const;
    std::string summary(const std::string& status) const;
    // summary.toml's parts: the run itself (version, host, cost, guards), its steadiness (the judged
    // observable and the scene's settle checks), the adaptive length's verdict
    void summarizeRun(const std::string& status, toml::table& t) const;
    void summarizeSteadiness(toml::table& t) const;
    void summarizeAdaptive(toml::table& t) const;
    double zOrigin() const;

    std::unique_ptr<StopSignals> signals_;  // SIGINT / SIGTERM are requests to stop while the session lives
    RunProfile profile_;
    std::filesystem::path dir_;
    bool quiet_ = false;
    std::unique_ptr<Scene> scene_;
    std::unique_ptr<Simulation> sim_;
    std::string startedFrom_ = "generated";  // or the state file the run started from
    std::uint64_t transientEnd_ = 0, measureEnd_ = 0;
    Measurements measured_;
    // a sample's contact and body-force samples, kept so that their storage is reused
    std::vector<ContactSample> contactSamples_;
    std::vector<BodyForceSample> bodySamples_;
    std::string timeseries_;
    double wallSeconds_ = 0;  // compute time spent so far, all sessions (s), up to accountedUntil_
    // when wallSeconds_ was last brought up to date: a periodic checkpoint carries the time spent so far,
    // so that a run killed after it and resumed reports its whole cost
    std::chrono::steady_clock::time_point accountedUntil_{};
    void accountWallTime();

    // The run's progress as saved in a checkpoint ("run." fields), declared once.
    template <class V>
    void visitProgress(V& v) {
        v("started_from", startedFrom_);
        v("transient_end", transientEnd_);
        v("measure_end", measureEnd_);
        v("timeseries", timeseries_);
        v("wall_seconds", wallSeconds_);
    }
    std::chrono::steady_clock::time_point lastProgress_{};
    std::uint64_t stepsThisSession_ = 0;
    double sessionSeconds_ = 0;
    // the step loop's cost over every earlier session (checkpoint fields run.timed_*): a resumed run,
    // even one that was already complete, reports the cost of all its steps
    std::uint64_t timedStepsBefore_ = 0;
    double timedSecondsBefore_ = 0;
    std::uint64_t sessionFirstStep_ = 0;
    std::chrono::steady_clock::time_point sessionBegin_{};
    std::uint64_t timedSteps() const;  // all sessions, this one up to now
    double timedSeconds() const;
    std::string preparationFailure_;  // a guard tripped while preparing
    std::string stoppedBy_;           // the guard that stopped the run (its quantity), if one did
    std::uint64_t stoppedAtStep_ = 0;
};

}  // namespace dem2d
