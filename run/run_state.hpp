// One run as data: its profile, directory, scene and simulation, its phases, what it measured, what
// it cost and how it ended. The session (run_session.hpp) owns one and drives the loop; the parts
// of a run are free functions over it, one concern per file: sampling (run_sampling.cpp), the
// adaptive length (run_adaptive.cpp), the outputs and summary.toml (run_outputs.cpp), the judged
// restore of a checkpoint (run_restore_checks.cpp).
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "analysis/slab_profiles.hpp"
#include "engine/simulation.hpp"
#include "scenes/measurements.hpp"
#include "scenes/run_profile.hpp"
#include "scenes/scene.hpp"

namespace dem2d {

// What the run's steps cost, over every session of it (a resumed run reports the cost of all its steps).
struct RunCost {
    using Clock = std::chrono::steady_clock;
    double wallSeconds = 0;  // compute time spent so far, all sessions (s), up to accountedUntil
    // when wallSeconds was last brought up to date: a periodic checkpoint carries the time spent so
    // far, so that a run killed after it and resumed reports its whole cost
    Clock::time_point accountedUntil{};
    Clock::time_point sessionBegin{};
    std::uint64_t sessionFirstStep = 0;
    std::uint64_t stepsThisSession = 0;
    double sessionSeconds = 0;
    // the step loop's cost over every earlier session (checkpoint fields run.timed_*)
    std::uint64_t timedStepsBefore = 0;
    double timedSecondsBefore = 0;
    Clock::time_point lastProgress{};  // progress.toml's last write

    void beginSession(Clock::time_point begin, std::uint64_t firstStep) {
        accountedUntil = sessionBegin = begin;
        sessionFirstStep = firstStep;
    }
    void account() {
        const auto now = Clock::now();
        wallSeconds += std::chrono::duration<double>(now - accountedUntil).count();
        accountedUntil = now;
    }
    // all sessions, this one up to stepsNow / accountedUntil
    std::uint64_t timedSteps(std::uint64_t stepsNow) const { return timedStepsBefore + (stepsNow - sessionFirstStep); }
    double timedSeconds() const { return timedSecondsBefore + std::chrono::duration<double>(accountedUntil - sessionBegin).count(); }
};

// Why a run stopped early, when it did.
struct RunEnding {
    std::string preparationFailure;  // a guard tripped while preparing
    std::string stoppedBy;           // the guard that stopped the run (its quantity), if one did
    std::uint64_t stoppedAtStep = 0;
};

struct RunState {
    RunProfile profile;
    std::filesystem::path dir;
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Simulation> sim;
    std::string startedFrom = "generated";  // or the state file the run started from
    std::uint64_t transientEnd = 0, measureEnd = 0;  // the phases' last steps (an adaptive run moves measureEnd)
    Measurements measured;
    std::string timeseries;  // timeseries.csv so far
    RunCost cost;
    RunEnding ending;

    // The run's progress as saved in a checkpoint ("run." fields), declared once.
    template <class V>
    void visitProgress(V& v) {
        v("started_from", startedFrom);
        v("transient_end", transientEnd);
        v("measure_end", measureEnd);
        v("timeseries", timeseries);
        v("wall_seconds", cost.wallSeconds);
    }
};

// run_sampling.cpp: a sample's contact and body-force samples, kept so that their storage is reused
struct SampleBuffers {
    std::vector<ContactSample> contacts;
    std::vector<BodyForceSample> bodies;
};
// The slab profiles and the scene's observables now (the slab grid laid at the first sample).
void takeSample(RunState& run, SampleBuffers& buffers);
// timeseries.csv's columns, declared once, and its row now
std::string thermoHeader();
std::string thermoRow(const RunState& run);

// run_adaptive.cpp: refuses (std::invalid_argument) a measure.target_observable the scene does not sample
void checkTargetObservable(const RunState& run);
// blocks the trend tests cut a series into: the profiles' blocks (an adaptive run adds some), at least measure.blocks
std::size_t trendBlocks(const Measurements& measured);
// Whether an adaptive run's target is met (precision, steady halves, no trend across blocks, region
// strain), and the text of what is missing.
std::string adaptiveVerdict(const RunState& run, bool& met);

// run_outputs.cpp: the final (or crash) state's files, the time series, the profiles and summary.toml
void writeRunOutputs(const RunState& run, const std::string& status);
std::string runSummary(const RunState& run, const std::string& status);

// run_restore_checks.cpp: the restored state judged as a whole against the profile: the scene's box,
// walls and grain kinds (before the scene's own restore, which relies on them); the phases' step
// counters; the samples and the slab profiles' grid and counters. Each throws CheckpointError naming the field.
void checkRestoredGeometry(const RunState& run, const std::string& source);
void checkRestoredProgress(const RunState& run, const std::string& source);
void checkRestoredSamples(const RunState& run, const std::string& source);

}  // namespace dem2d
