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
    session.state_.profile = profile;
    session.state_.dir = directory;
    session.quiet_ = quiet;
    session.state_.measured.blocks = static_cast<std::size_t>(profile.measure.blocks);
    session.state_.measured.duration = profile.measure.duration;
    // the scene and its starting state first: a state that does not fit is refused before
    // anything is written
    session.state_.scene = makeScene(profile);
    Scene& scene = *session.state_.scene;
    const std::string& statePath = profile.scene.initialConfiguration;
    if (!statePath.empty()) {
        // every refusal of the state names the key that asked for it
        try {
            StartingState state = readStartingState(statePath);
            const ContactParams contact = deriveContactParams(profile.contact, profile.scene.grainMass);
            requireIntegrable(state, profile.contact, timeStep(contact, profile.numerics.stepsPerCollision));
            session.state_.sim = scene.fromState(std::move(state));
        } catch (const IoError&) {
            throw;
        } catch (const std::runtime_error& e) {
            throw SceneStateError(fmt::format("scene.initial_configuration = '{}': {}", statePath, e.what()));
        }
        session.state_.startedFrom = statePath;
    } else {
        Random random(profile.numerics.seed);
        session.state_.sim = scene.generate(random);  // a packing that cannot be generated is refused here, nothing written
    }
    const ProfileBudget budget = estimateBudget(profile, static_cast<double>(session.state_.sim->store().size()));
    if (!statePath.empty()) {
        // the state's own grain count, checked as the profile's was
        std::string refused;
        for (const BudgetProblem& problem : budgetProblems(profile, budget))
            if (!problem.warning) refused += fmt::format("\n{}: {}", problem.key, problem.message);
        if (!refused.empty()) throw ProfileError(statePath + ": the state's " + std::to_string(session.state_.sim->store().size()) +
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
            prep = scene.prepare(*session.state_.sim, [&](double fraction) {
                meter.update(static_cast<std::uint64_t>(fraction * 100));
            });
        } catch (const InstabilityError& e) {
            session.state_.ending.preparationFailure = e.what();  // reported by run(), with the state at the stop
            session.state_.ending.stoppedBy = e.quantity();
            session.state_.ending.stoppedAtStep = e.step();
        }
        meter.finish();
        if (!session.state_.ending.preparationFailure.empty()) return session;
        if (prep) {
            fmt::print("preparation: {} after {:.4g} t0 ({} steps): P = {:.4f} P_w, phi = {:.4f}, "
                       "kinetic energy per grain = {:.3g} P_w d^2\n",
                       prep->converged ? "relaxed" : "NOT relaxed (preparation.max_time reached)", prep->time,
                       prep->steps, prep->pressure, prep->packingFraction, prep->kineticEnergyPerGrain);
            writeConfiguration((directory / "packing.config").string(), session.state_.sim->store(), session.state_.sim->box(),
                               session.state_.sim->neighborList().history(session.state_.sim->store()), scene.carriedState());
        }
    } else {
        fmt::print("{} from {}: {}\n", scene.name(), statePath, scene.stateRule());
    }
    scene.begin(*session.state_.sim);

    const double dt = session.state_.sim->dt();
    session.state_.measured.sampleTime = static_cast<double>(profile.measure.sampleInterval) * dt;
    checkTargetObservable(session.state_);
    session.state_.transientEnd = session.state_.sim->steps() + stepsFor(profile.measure.transient, dt);
    if (session.state_.transientEnd == session.state_.sim->steps()) session.state_.sim->resetOverlapPeak();  // no transient: from here
    session.state_.measureEnd = session.state_.transientEnd + stepsFor(profile.measure.duration, dt);
    session.state_.timeseries = thermoHeader();
    session.state_.timeseries += thermoRow(session.state_);

    fmt::print("dem2d {} ({}): scene {}, {} grains, kernel {}, dt = {:.4g} t0 (t_c = {:.4g} t0, n_c = {}); "
               "transient to step {}, measurement to step {}\n",
               c_version, c_gitHash, scene.name(), session.state_.sim->store().size(), session.state_.sim->kernel().name, dt,
               deriveContactParams(profile.contact, profile.scene.grainMass).collisionTime,
               profile.numerics.stepsPerCollision, session.state_.transientEnd, session.state_.measureEnd);
    std::fflush(stdout);
    return session;
}

void RunSession::addStepOperations(Operations& ops, bool files) {
    Simulation& sim = *state_.sim;
    state_.scene->addOperations(ops, sim, RunPhases{&state_.transientEnd, &state_.measureEnd});
    // each sample's overlap peak covers its own interval
    ops.add({"overlap_peak_reset", StepPoint::After, Trigger::at(&state_.transientEnd), [&sim](std::uint64_t) { sim.resetOverlapPeak(); }});
    ops.add({"sample", StepPoint::After,
             Trigger::inWindow(static_cast<std::uint64_t>(state_.profile.measure.sampleInterval), &state_.transientEnd, &state_.measureEnd),
             [this](std::uint64_t) { takeSample(state_, samples_); }});
    ops.add({"timeseries_row", StepPoint::After, Trigger::every(static_cast<std::uint64_t>(state_.profile.output.thermoInterval)),
             [this](std::uint64_t) { state_.timeseries += thermoRow(state_); }});
    if (!files) return;
    if (state_.profile.output.snapshotInterval > 0)
        ops.add({"snapshot", StepPoint::After, Trigger::every(static_cast<std::uint64_t>(state_.profile.output.snapshotInterval)),
                 [this, &sim](std::uint64_t step) {
                     const auto snapshots = state_.dir / "snapshots";
                     writeFileAtomically((snapshots / fmt::format("snapshot_{:010d}.vtp", step)).string(),
                                         formatVtp(sim.store(), sim.time()));
                     writeFileAtomically((snapshots / fmt::format("snapshot_{:010d}.xyz", step)).string(),
                                         formatExtendedXyz(sim.store(), sim.box(), sim.time()));
                 }});
    if (state_.profile.output.checkpointInterval > 0)
        ops.add({"checkpoint", StepPoint::After, Trigger::every(static_cast<std::uint64_t>(state_.profile.output.checkpointInterval)),
                 [this](std::uint64_t) { writeCheckpoint(); }});
}

void RunSession::reportProgress(std::chrono::steady_clock::time_point begin, std::uint64_t firstStep) {
    const auto now = std::chrono::steady_clock::now();
    if (now - state_.cost.lastProgress < std::chrono::seconds(2)) return;
    state_.cost.lastProgress = now;
    const double seconds = std::chrono::duration<double>(now - begin).count();
    const double particleSteps = static_cast<double>(state_.sim->store().size()) * static_cast<double>(state_.sim->steps() - firstStep);
    toml::table t;
    t.insert("step", static_cast<std::int64_t>(state_.sim->steps()));
    t.insert("end_step", static_cast<std::int64_t>(state_.measureEnd));
    t.insert("grains", static_cast<std::int64_t>(state_.sim->store().size()));
    t.insert("ns_per_particle_step", significant(particleSteps > 0 ? seconds * 1e9 / particleSteps : 0.0, 4));
    t.insert("pid", static_cast<std::int64_t>(::getpid()));  // so that `dem2d sweep --status` tells a running point
    writeFileAtomically((state_.dir / "progress.toml").string(),
                        formatToml(t, "dem2d run in progress (an adaptive run may move end_step)"));
}

int RunSession::run(std::uint64_t stopAfterStep) {
    if (!signals_) signals_ = std::make_unique<StopSignals>();
    Simulation& sim = *state_.sim;
    std::string status = "completed";
    int code = 0;
    const auto begin = std::chrono::steady_clock::now();
    const std::uint64_t firstStep = sim.steps();
    state_.cost.beginSession(begin, firstStep);
    if (!state_.ending.preparationFailure.empty()) {
        status = "stopped: " + state_.ending.preparationFailure + " (during preparation)";
        fmt::print(stderr, "dem2d: {}\n", status);
        code = 3;
    } else {
        ProgressMeter meter("run", state_.measureEnd, sim.dt(), !quiet_);
        meter.setStrainRate(state_.scene->readings(sim).strainRate);
        try {
            const MeasureSettings& ms = state_.profile.measure;
            const std::uint64_t blockSteps =
                std::max<std::uint64_t>(static_cast<std::uint64_t>(ms.sampleInterval),
                                        stepsFor(ms.duration / static_cast<double>(ms.blocks), sim.dt()));
            const std::uint64_t longest = state_.transientEnd + stepsFor(ms.maxDuration, sim.dt());
            Operations ops;
            addStepOperations(ops, true);
            ops.add({"progress_meter", StepPoint::After, Trigger::everyStep(), [&meter](std::uint64_t step) { meter.update(step); }});
            ops.add({"progress_file", StepPoint::After, Trigger::every(256),
                     [&, begin, firstStep](std::uint64_t) { reportProgress(begin, firstStep); }});
            if (ms.adaptive())
                // adaptive length: at the end of the window, one more block unless the target is met
                ops.add({"adaptive_length", StepPoint::After, Trigger::at(&state_.measureEnd), [&](std::uint64_t) {
                             if (state_.measureEnd + blockSteps > longest) return;
                             bool met = false;
                             adaptiveVerdict(state_, met);
                             if (!met) {
                                 state_.measureEnd += blockSteps;
                                 meter.setTotal(state_.measureEnd);
                             }
                         }});
            // the one loop, whole in one thread team (the parallel path): no fork and join per step
            sim.withThreadTeam([&] {
                while (sim.steps() < state_.measureEnd) {
                    ops.step(sim);
                    if (stopSignal() != 0 || (stopAfterStep > 0 && sim.steps() >= stopAfterStep)) break;
                }
            });
        } catch (const InstabilityError& e) {
            status = std::string("stopped: ") + e.what();
            state_.ending.stoppedBy = e.quantity();
            state_.ending.stoppedAtStep = e.step();
            fmt::print(stderr, "dem2d: {}\n", e.what());
            code = 3;
        }
    }
    state_.cost.stepsThisSession = sim.steps() - firstStep;
    state_.cost.account();
    state_.cost.sessionSeconds = std::chrono::duration<double>(state_.cost.accountedUntil - begin).count();
    const bool interrupted = code == 0 && sim.steps() < state_.measureEnd;
    if (interrupted) {
        const int signal = stopSignal();
        status = signal != 0 ? fmt::format("interrupted by signal {} at step {}", signal, sim.steps())
                             : fmt::format("paused at step {}", sim.steps());
        code = signal != 0 ? 128 + signal : 0;
        writeCheckpoint();
        fmt::print(stderr, "dem2d: {}; checkpoint written: continue with `dem2d resume {}`\n", status, state_.dir.string());
    } else if (code == 0 && state_.profile.output.checkpointInterval > 0) {
        writeCheckpoint();
    }
    writeRunOutputs(state_, status);
    return code;
}

// ---- checkpoints -------------------------------------------------------------------------

}  // namespace dem2d
