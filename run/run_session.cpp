// The run session: the scene, the step loop with its controllers and sampling, outputs,
// checkpoints and resumption.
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
#include "io/simulation_checkpoint.hpp"
#include "io/snapshot_files.hpp"
#include "io/toml_output.hpp"
#include "profile/profile_budget.hpp"
#include "profile/profile_loader.hpp"
#include "profile_sampling.hpp"
#include "profile_tables.hpp"
#include "io/python_plots.hpp"
#include "progress_meter.hpp"
#include "version.hpp"

namespace dem2d {

namespace {


std::uint64_t stepsFor(double duration, double dt) {
    return static_cast<std::uint64_t>(std::llround(duration / dt));
}


}  // namespace

RunSession RunSession::start(const RunProfile& profile, const std::filesystem::path& directory, bool quiet) {
    RunSession session;
    session.signals_ = std::make_unique<StopSignals>();  // from here a signal is a request to stop
    session.profile_ = profile;
    session.dir_ = directory;
    session.quiet_ = quiet;
    session.measured_.blocks = static_cast<std::size_t>(profile.measure.blocks);
    session.measured_.duration = profile.measure.duration;
    // the scene and its starting state first: a state that does not fit is refused before
    // anything is written
    session.scene_ = makeScene(profile);
    Scene& scene = *session.scene_;
    const std::string& statePath = profile.scene.initialConfiguration;
    if (!statePath.empty()) {
        // every refusal of the state names the key that asked for it
        try {
            StartingState state = readStartingState(statePath);
            const ContactParams contact = deriveContactParams(profile.contact, profile.scene.grainMass);
            requireIntegrable(state, profile.contact, timeStep(contact, profile.numerics.stepsPerCollision));
            session.sim_ = scene.fromState(std::move(state));
        } catch (const IoError&) {
            throw;
        } catch (const std::runtime_error& e) {
            throw SceneStateError(fmt::format("scene.initial_configuration = '{}': {}", statePath, e.what()));
        }
        session.startedFrom_ = statePath;
    } else {
        Random random(profile.numerics.seed);
        session.sim_ = scene.generate(random);  // a packing that cannot be generated is refused here, nothing written
    }
    const ProfileBudget budget = estimateBudget(profile, static_cast<double>(session.sim_->store().size()));
    if (!statePath.empty()) {
        // the state's own grain count, checked as the profile's was
        std::string refused;
        for (const BudgetProblem& problem : budgetProblems(profile, budget))
            if (!problem.warning) refused += fmt::format("\n{}: {}", problem.key, problem.message);
        if (!refused.empty()) throw ProfileError(statePath + ": the state's " + std::to_string(session.sim_->store().size()) +
                                                 " grains exceed the profile's limits:" + refused);
    }
    std::filesystem::create_directories(directory);
    writeFileAtomically((directory / "profile.toml").string(), profile.resolvedToml);
    for (const std::string& warning : profile.warnings) fmt::print(stderr, "dem2d: warning: {}\n", warning);
    for (const std::string& note : profile.notes) fmt::print("{}\n", note);
    fmt::print("budget: {} (limits.*)\n", budget.summary());

    if (statePath.empty()) {
        ProgressMeter meter("prepare", 100, 1, !quiet);
        std::optional<PreparationReport> prep;
        try {
            prep = scene.prepare(*session.sim_, [&](double fraction) {
                meter.update(static_cast<std::uint64_t>(fraction * 100));
            });
        } catch (const InstabilityError& e) {
            session.preparationFailure_ = e.what();  // reported by run(), with the state at the stop
            session.stoppedBy_ = e.quantity();
            session.stoppedAtStep_ = e.step();
        }
        meter.finish();
        if (!session.preparationFailure_.empty()) return session;
        if (prep) {
            fmt::print("preparation: {} after {:.4g} t0 ({} steps): P = {:.4f} P_w, phi = {:.4f}, "
                       "kinetic energy per grain = {:.3g} P_w d^2\n",
                       prep->converged ? "relaxed" : "NOT relaxed (preparation.max_time reached)", prep->time,
                       prep->steps, prep->pressure, prep->packingFraction, prep->kineticEnergyPerGrain);
            writeConfiguration((directory / "packing.config").string(), session.sim_->store(), session.sim_->box(),
                               session.sim_->neighborList().history(session.sim_->store()), scene.carriedState());
        }
    } else {
        fmt::print("{} from {}: {}\n", scene.name(), statePath, scene.stateRule());
    }
    scene.begin(*session.sim_);

    const double dt = session.sim_->dt();
    session.measured_.sampleTime = static_cast<double>(profile.measure.sampleInterval) * dt;
    session.checkTargetObservable();
    session.transientEnd_ = session.sim_->steps() + stepsFor(profile.measure.transient, dt);
    if (session.transientEnd_ == session.sim_->steps()) session.sim_->resetOverlapPeak();  // no transient: from here
    session.measureEnd_ = session.transientEnd_ + stepsFor(profile.measure.duration, dt);
    session.timeseries_ = thermoHeader();
    session.timeseries_ += session.thermoRow();

    fmt::print("dem2d {} ({}): scene {}, {} grains, kernel {}, dt = {:.4g} t0 (t_c = {:.4g} t0, n_c = {}); "
               "transient to step {}, measurement to step {}\n",
               c_version, c_gitHash, scene.name(), session.sim_->store().size(), session.sim_->kernel().name, dt,
               deriveContactParams(profile.contact, profile.scene.grainMass).collisionTime,
               profile.numerics.stepsPerCollision, session.transientEnd_, session.measureEnd_);
    std::fflush(stdout);
    return session;
}

void RunSession::addStepOperations(Operations& ops, bool files) {
    Simulation& sim = *sim_;
    scene_->addOperations(ops, sim, RunPhases{&transientEnd_, &measureEnd_});
    // each sample's overlap peak covers its own interval
    ops.add({"overlap_peak_reset", StepPoint::After, Trigger::at(&transientEnd_), [&sim](std::uint64_t) { sim.resetOverlapPeak(); }});
    ops.add({"sample", StepPoint::After,
             Trigger::inWindow(static_cast<std::uint64_t>(profile_.measure.sampleInterval), &transientEnd_, &measureEnd_),
             [this](std::uint64_t) { sample(); }});
    ops.add({"timeseries_row", StepPoint::After, Trigger::every(static_cast<std::uint64_t>(profile_.output.thermoInterval)),
             [this](std::uint64_t) { timeseries_ += thermoRow(); }});
    if (!files) return;
    if (profile_.output.snapshotInterval > 0)
        ops.add({"snapshot", StepPoint::After, Trigger::every(static_cast<std::uint64_t>(profile_.output.snapshotInterval)),
                 [this, &sim](std::uint64_t step) {
                     const auto snapshots = dir_ / "snapshots";
                     writeFileAtomically((snapshots / fmt::format("snapshot_{:010d}.vtp", step)).string(),
                                         formatVtp(sim.store(), sim.time()));
                     writeFileAtomically((snapshots / fmt::format("snapshot_{:010d}.xyz", step)).string(),
                                         formatExtendedXyz(sim.store(), sim.box(), sim.time()));
                 }});
    if (profile_.output.checkpointInterval > 0)
        ops.add({"checkpoint", StepPoint::After, Trigger::every(static_cast<std::uint64_t>(profile_.output.checkpointInterval)),
                 [this](std::uint64_t) { writeCheckpoint(); }});
}

std::uint64_t RunSession::timedSteps() const { return timedStepsBefore_ + (sim_->steps() - sessionFirstStep_); }

double RunSession::timedSeconds() const {
    return timedSecondsBefore_ + std::chrono::duration<double>(accountedUntil_ - sessionBegin_).count();
}

void RunSession::accountWallTime() {
    const auto now = std::chrono::steady_clock::now();
    wallSeconds_ += std::chrono::duration<double>(now - accountedUntil_).count();
    accountedUntil_ = now;
}

void RunSession::reportProgress(std::chrono::steady_clock::time_point begin, std::uint64_t firstStep) {
    const auto now = std::chrono::steady_clock::now();
    if (now - lastProgress_ < std::chrono::seconds(2)) return;
    lastProgress_ = now;
    const double seconds = std::chrono::duration<double>(now - begin).count();
    const double particleSteps = static_cast<double>(sim_->store().size()) * static_cast<double>(sim_->steps() - firstStep);
    toml::table t;
    t.insert("step", static_cast<std::int64_t>(sim_->steps()));
    t.insert("end_step", static_cast<std::int64_t>(measureEnd_));
    t.insert("grains", static_cast<std::int64_t>(sim_->store().size()));
    t.insert("ns_per_particle_step", significant(particleSteps > 0 ? seconds * 1e9 / particleSteps : 0.0, 4));
    t.insert("pid", static_cast<std::int64_t>(::getpid()));  // so that `dem2d sweep --status` tells a running point
    writeFileAtomically((dir_ / "progress.toml").string(),
                        formatToml(t, "dem2d run in progress (an adaptive run may move end_step)"));
}

int RunSession::run(std::uint64_t stopAfterStep) {
    if (!signals_) signals_ = std::make_unique<StopSignals>();
    Simulation& sim = *sim_;
    std::string status = "completed";
    int code = 0;
    const auto begin = std::chrono::steady_clock::now();
    accountedUntil_ = begin;
    const std::uint64_t firstStep = sim.steps();
    sessionBegin_ = begin;
    sessionFirstStep_ = firstStep;
    if (!preparationFailure_.empty()) {
        status = "stopped: " + preparationFailure_ + " (during preparation)";
        fmt::print(stderr, "dem2d: {}\n", status);
        code = 3;
    } else {
        ProgressMeter meter("run", measureEnd_, sim.dt(), !quiet_);
        meter.setStrainRate(scene_->strainRate(sim));
        try {
            const MeasureSettings& ms = profile_.measure;
            const std::uint64_t blockSteps =
                std::max<std::uint64_t>(static_cast<std::uint64_t>(ms.sampleInterval),
                                        stepsFor(ms.duration / static_cast<double>(ms.blocks), sim.dt()));
            const std::uint64_t longest = transientEnd_ + stepsFor(ms.maxDuration, sim.dt());
            Operations ops;
            addStepOperations(ops, true);
            ops.add({"progress_meter", StepPoint::After, Trigger::everyStep(), [&meter](std::uint64_t step) { meter.update(step); }});
            ops.add({"progress_file", StepPoint::After, Trigger::every(256),
                     [&, begin, firstStep](std::uint64_t) { reportProgress(begin, firstStep); }});
            if (ms.adaptive())
                // adaptive length: at the end of the window, one more block unless the target is met
                ops.add({"adaptive_length", StepPoint::After, Trigger::at(&measureEnd_), [&](std::uint64_t) {
                             if (measureEnd_ + blockSteps > longest) return;
                             bool met = false;
                             adaptiveVerdict(met);
                             if (!met) {
                                 measureEnd_ += blockSteps;
                                 meter.setTotal(measureEnd_);
                             }
                         }});
            // the one loop, whole in one thread team (the parallel path): no fork and join per step
            sim.withThreadTeam([&] {
                while (sim.steps() < measureEnd_) {
                    ops.step(sim);
                    if (stopSignal() != 0 || (stopAfterStep > 0 && sim.steps() >= stopAfterStep)) break;
                }
            });
        } catch (const InstabilityError& e) {
            status = std::string("stopped: ") + e.what();
            stoppedBy_ = e.quantity();
            stoppedAtStep_ = e.step();
            fmt::print(stderr, "dem2d: {}\n", e.what());
            code = 3;
        }
    }
    stepsThisSession_ = sim.steps() - firstStep;
    accountWallTime();
    sessionSeconds_ = std::chrono::duration<double>(accountedUntil_ - begin).count();
    const bool interrupted = code == 0 && sim.steps() < measureEnd_;
    if (interrupted) {
        const int signal = stopSignal();
        status = signal != 0 ? fmt::format("interrupted by signal {} at step {}", signal, sim.steps())
                             : fmt::format("paused at step {}", sim.steps());
        code = signal != 0 ? 128 + signal : 0;
        writeCheckpoint();
        fmt::print(stderr, "dem2d: {}; checkpoint written: continue with `dem2d resume {}`\n", status, dir_.string());
    } else if (code == 0 && profile_.output.checkpointInterval > 0) {
        writeCheckpoint();
    }
    writeOutputs(status);
    return code;
}

// ---- checkpoints -------------------------------------------------------------------------

}  // namespace dem2d
