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
#include "io/lammps_data_file.hpp"
#include "io/simulation_checkpoint.hpp"
#include "io/snapshot_files.hpp"
#include "io/toml_output.hpp"
#include "profile_loader.hpp"
#include "profile_sampling.hpp"
#include "profile_tables.hpp"
#include "python_plots.hpp"
#include "progress_meter.hpp"
#include "version.hpp"

namespace dem2d {

namespace {

volatile std::sig_atomic_t g_stopSignal = 0;
extern "C" void onStopSignal(int signal) { g_stopSignal = signal; }

std::uint64_t stepsFor(double duration, double dt) {
    return static_cast<std::uint64_t>(std::llround(duration / dt));
}

constexpr double c_nan = std::numeric_limits<double>::quiet_NaN();

}  // namespace

RunSession RunSession::start(const RunProfile& profile, const std::filesystem::path& directory, bool quiet) {
    RunSession session;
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
        session.sim_ = scene.fromState(readStartingState(statePath));
        session.startedFrom_ = statePath;
    }
    std::filesystem::create_directories(directory);
    writeFileAtomically((directory / "profile.toml").string(), profile.resolvedToml);
    for (const std::string& warning : profile.warnings) fmt::print(stderr, "dem2d: warning: {}\n", warning);

    if (statePath.empty()) {
        Random random(profile.numerics.seed);
        session.sim_ = scene.generate(random);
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
    session.measureEnd_ = session.transientEnd_ + stepsFor(profile.measure.duration, dt);
    session.timeseries_ =
        "step,time_t0,kinetic_energy_per_grain_Pwd2,elastic_energy_per_grain_Pwd2,pressure_Pw,packing_fraction,"
        "contacts,neighbour_rebuilds,wall_normal_stress_Pw,wall_shear_stress_Pw,gap_d,bulk_pressure_setpoint_Pw,"
        "line_force_Pw_d,box_height_d,shear_stress_box_Pw\n";
    session.timeseries_ += session.thermoRow();

    fmt::print("dem2d {} ({}): scene {}, {} grains, kernel {}, dt = {:.4g} t0 (t_c = {:.4g} t0, n_c = {}); "
               "transient to step {}, measurement to step {}\n",
               c_version, c_gitHash, scene.name(), session.sim_->store().size(), session.sim_->kernel().name, dt,
               deriveContactParams(profile.contact, profile.scene.grainMass).collisionTime,
               profile.numerics.stepsPerCollision, session.transientEnd_, session.measureEnd_);
    std::fflush(stdout);
    return session;
}

double RunSession::zOrigin() const {
    if (sim_->walls()) return 0.5 * (sim_->walls()->bottom.z + sim_->walls()->top.z);
    return 0.5 * sim_->box().lz;
}

std::string RunSession::thermoRow() const {
    const Simulation& sim = *sim_;
    const double n = static_cast<double>(sim.store().size());
    const StressTensor s = sim.stress();
    const std::optional<WallPair>& walls = sim.walls();
    const double lx = sim.box().lx;
    const double wallNormal = walls ? walls->normalStress(lx) : c_nan;
    return fmt::format("{},{:.10g},{:.8g},{:.8g},{:.8g},{:.8g},{},{},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g},{:.8g}\n",
                       sim.steps(), sim.time(), kineticEnergy(sim.store()) / n,
                       elasticEnergy(sim.store(), sim.neighborList().pairs(), sim.box(), sim.contact()) / n,
                       walls ? wallNormal : -s.zz, walls ? c_nan : packingFraction(sim.store(), sim.box()),
                       sim.forces().contacts, sim.neighborList().rebuildCount(), wallNormal,
                       walls ? walls->shearStress(lx) : c_nan, walls ? walls->gap() : c_nan,
                       scene_->bulkPressureSetpoint(), scene_->lineForce(),
                       sim.box().periodicZ ? sim.box().lz : c_nan, s.xz);
}

void RunSession::afterStep() {
    Simulation& sim = *sim_;
    const std::uint64_t step = sim.steps();
    scene_->afterStep(sim, step <= transientEnd_, step == transientEnd_);
    if (step == transientEnd_) sim.resetOverlapPeak();  // each sample's peak covers its own interval
    if (step > transientEnd_ && step <= measureEnd_ &&
        (step - transientEnd_) % static_cast<std::uint64_t>(profile_.measure.sampleInterval) == 0)
        sample();
    if (step % static_cast<std::uint64_t>(profile_.output.thermoInterval) == 0) timeseries_ += thermoRow();
    if (profile_.output.snapshotInterval > 0 && step % static_cast<std::uint64_t>(profile_.output.snapshotInterval) == 0) {
        const auto snapshots = dir_ / "snapshots";
        writeFileAtomically((snapshots / fmt::format("snapshot_{:010d}.vtp", step)).string(),
                            formatVtp(sim.store(), sim.time()));
        writeFileAtomically((snapshots / fmt::format("snapshot_{:010d}.xyz", step)).string(),
                            formatExtendedXyz(sim.store(), sim.box(), sim.time()));
    }
    if (profile_.output.checkpointInterval > 0 && step % static_cast<std::uint64_t>(profile_.output.checkpointInterval) == 0)
        writeCheckpoint();
}

void RunSession::sample() {
    const Simulation& sim = *sim_;
    // a sample of a state that blew up between two guard checks would be garbage: the guard's verdict now
    const ParticleStore& store = sim.store();
    for (std::size_t k = 0; k < store.size(); ++k)
        if (!std::isfinite(store.x[k]) || !std::isfinite(store.z[k]) || !std::isfinite(store.vx[k]) ||
            !std::isfinite(store.vz[k]))
            throw InstabilityError(sim.steps(), "position", fmt::format("step {}: grain {} is no longer finite",
                                                                        sim.steps(), store.id[k]));
    Measurements& m = measured_;
    if (!m.profiles) {
        // the slab grid is laid at the first sample, around the current cell
        // walls: the gap and a margin; periodic z: whole slabs tiling the period exactly
        const double halfHeight = sim.walls() ? 0.5 * sim.walls()->gap() + 1.0 : 0.5 * sim.box().lz;
        const auto count = static_cast<std::size_t>(
            sim.walls() ? std::ceil(2 * halfHeight / profile_.measure.slabWidth)
                        : std::max(1.0, std::round(2 * halfHeight / profile_.measure.slabWidth)));
        const double width = sim.walls() ? profile_.measure.slabWidth : 2 * halfHeight / static_cast<double>(count);
        const std::uint64_t totalSamples =
            (measureEnd_ - transientEnd_) / static_cast<std::uint64_t>(profile_.measure.sampleInterval);
        const std::size_t perBlock = std::max<std::size_t>(1, totalSamples / m.blocks);
        m.profiles.emplace(-0.5 * width * static_cast<double>(count), width, count, sim.box().lx, m.blocks, perBlock);
    }
    std::vector<ContactSample> contacts;
    std::vector<BodyForceSample> bodies;
    sampleContacts(sim, contacts);
    sampleBodyForces(sim, bodies);
    m.profiles->addSample(sim.store(), zOrigin(), sim.box().periodicZ ? sim.box().lz : 0.0, contacts, bodies);
    scene_->sample(sim, m);
    // every scene: the overlaps now (mean over contacts) and the largest at any step since the last sample
    m.add("overlap_mean", contactOverlaps(sim.store(), sim.neighborList().pairs(), sim.box()).mean);
    m.add("overlap_max", sim.overlapPeak().fraction);
    sim_->resetOverlapPeak();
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
    writeFileAtomically((dir_ / "progress.toml").string(),
                        formatToml(t, "dem2d run in progress (an adaptive run may move end_step)"));
}

void RunSession::checkTargetObservable() const {
    const std::string& target = profile_.measure.targetObservable;
    if (target.empty()) return;
    Measurements probe;
    scene_->sample(*sim_, probe);
    if (probe.series.count(target)) return;
    std::string names;
    for (const auto& [name, values] : probe.series) names += (names.empty() ? "" : ", ") + name;
    throw std::invalid_argument("measure.target_observable = '" + target + "': the " + std::string(scene_->name()) +
                                " scene has no such observable (it has: " + names + ")");
}

std::size_t RunSession::trendBlocks() const {
    // the profiles' blocks (an adaptive run adds some), at least measure.blocks
    const std::size_t profileBlocks = measured_.profiles ? measured_.profiles->completedBlocks() : 0;
    return std::max(measured_.blocks, profileBlocks);
}

std::string RunSession::adaptiveVerdict(bool& met) const {
    // met: the target is reached (precision, steadiness, strain); the text says what is missing
    const MeasureSettings& ms = profile_.measure;
    const std::vector<double>& series = measured_.at(ms.targetObservable);
    const BlockingEstimate b = blockingAnalysis(series);
    const double relative = b.error / std::abs(b.mean);
    const std::size_t half = series.size() / 2;
    const BlockingEstimate first = blockingAnalysis(std::span(series).first(half));
    const BlockingEstimate second = blockingAnalysis(std::span(series).subspan(half));
    const bool steady = std::abs(first.mean - second.mean) < 3 * std::hypot(first.error, second.error);
    const Trend trend = trendOfSeries(series, trendBlocks(), measured_.sampleTime);
    const double strain = scene_->regionStrain(*sim_, measured_);
    std::string missing;
    if (!b.converged) missing += "too few samples for a blocking error; ";
    if (!(relative <= ms.targetRelativeError))
        missing += fmt::format("relative error {:.3g} > {:.3g}; ", relative, ms.targetRelativeError);
    if (!steady) missing += fmt::format("halves differ ({:.4g} vs {:.4g}); ", first.mean, second.mean);
    if (!trend.stationary())
        missing += fmt::format("drifts by {:.3g} of its mean ({:.2g} sigma); ", trend.relativeDrift(), trend.sigma());
    if (strain < ms.minStrain) missing += fmt::format("region strain {:.3g} < {:.3g}; ", strain, ms.minStrain);
    met = missing.empty();
    return missing.empty() ? "target met" : missing.substr(0, missing.size() - 2);
}

int RunSession::run(std::uint64_t stopAfterStep) {
    g_stopSignal = 0;
    auto previousInt = std::signal(SIGINT, onStopSignal);
    auto previousTerm = std::signal(SIGTERM, onStopSignal);
    Simulation& sim = *sim_;
    std::string status = "completed";
    int code = 0;
    const auto begin = std::chrono::steady_clock::now();
    const std::uint64_t firstStep = sim.steps();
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
            while (sim.steps() < measureEnd_) {
                scene_->beforeStep(sim);
                sim.step();
                afterStep();
                meter.update(sim.steps());
                if ((sim.steps() & 255) == 0) reportProgress(begin, firstStep);
                // adaptive length: at the end of the window, one more block unless the target is met
                if (ms.adaptive() && sim.steps() == measureEnd_ && measureEnd_ + blockSteps <= longest) {
                    bool met = false;
                    adaptiveVerdict(met);
                    if (!met) {
                        measureEnd_ += blockSteps;
                        meter.setTotal(measureEnd_);
                    }
                }
                if (g_stopSignal != 0 || (stopAfterStep > 0 && sim.steps() >= stopAfterStep)) break;
            }
        } catch (const InstabilityError& e) {
            status = std::string("stopped: ") + e.what();
            stoppedBy_ = e.quantity();
            stoppedAtStep_ = e.step();
            fmt::print(stderr, "dem2d: {}\n", e.what());
            code = 3;
        }
    }
    stepsThisSession_ = sim.steps() - firstStep;
    sessionSeconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
    wallSeconds_ += sessionSeconds_;
    const bool interrupted = code == 0 && sim.steps() < measureEnd_;
    if (interrupted) {
        const int signal = g_stopSignal;
        status = signal != 0 ? fmt::format("interrupted by signal {} at step {}", signal, sim.steps())
                             : fmt::format("paused at step {}", sim.steps());
        code = signal != 0 ? 128 + signal : 0;
        writeCheckpoint();
        fmt::print(stderr, "dem2d: {}; checkpoint written: continue with `dem2d resume {}`\n", status, dir_.string());
    } else if (code == 0 && profile_.output.checkpointInterval > 0) {
        writeCheckpoint();
    }
    std::signal(SIGINT, previousInt);
    std::signal(SIGTERM, previousTerm);
    writeOutputs(status);
    return code;
}

void RunSession::writeOutputs(const std::string& status) const {
    const Simulation& sim = *sim_;
    const bool crashed = status.starts_with("stopped");
    const std::string stem = crashed ? "crash" : "final";
    writeConfiguration((dir_ / (stem + ".config")).string(), sim.store(), sim.box(),
                       sim.neighborList().history(sim.store()), scene_->carriedState());
    writeFileAtomically((dir_ / (stem + ".vtp")).string(), formatVtp(sim.store(), sim.time()));
    writeFileAtomically((dir_ / (stem + ".xyz")).string(), formatExtendedXyz(sim.store(), sim.box(), sim.time()));
    if (profile_.output.lammpsData) writeLammpsData((dir_ / (stem + ".data")).string(), sim.store(), sim.box());
    writeFileAtomically((dir_ / "timeseries.csv").string(), timeseries_);

    if (measured_.profilesReady()) {
        const SlabProfiles& profiles = *measured_.profiles;
        const double density = profile_.scene.grainMass / (std::numbers::pi / 4);
        writeFileAtomically((dir_ / "profiles.csv").string(), profilesCsv(profiles, scene_->muC(), density));
        const double blockTime = static_cast<double>(profiles.samplesPerBlock()) * measured_.sampleTime;
        writeFileAtomically((dir_ / "profiles_blocks.csv").string(),
                            blockProfilesCsv(profiles, scene_->muC(), density,
                                             static_cast<double>(transientEnd_) * sim.dt(), blockTime));
    }
    writeFileAtomically((dir_ / "summary.toml").string(), summary(status));

    const double particleSteps = static_cast<double>(sim.store().size()) * static_cast<double>(stepsThisSession_);
    fmt::print("{}: step {} (t = {:.4g} t0), {:.2f} s this session ({:.1f} ns/particle-step); outputs in {}\n",
               status, sim.steps(), sim.time(), sessionSeconds_,
               particleSteps > 0 ? sessionSeconds_ * 1e9 / particleSteps : 0.0, dir_.string());

    if (profile_.output.plots && measured_.profilesReady()) runPythonPlot("plot_profiles", {dir_.string()});
}

std::string RunSession::summary(const std::string& status) const {
    const Simulation& sim = *sim_;
    const double particleSteps = static_cast<double>(sim.store().size()) * static_cast<double>(stepsThisSession_);
    char host[256] = {};
    if (::gethostname(host, sizeof(host) - 1) != 0) std::snprintf(host, sizeof(host), "unknown");
    toml::table t;
    t.insert("version", c_version);
    t.insert("git", c_gitHash);
    t.insert("host", std::string(host));
    t.insert("profile", profile_.source);
    t.insert("scene", std::string(scene_->name()));
    t.insert("started_from", startedFrom_);
    t.insert("seed", static_cast<std::int64_t>(profile_.numerics.seed));
    t.insert("status", status);
    t.insert("kernel", std::string(sim.kernel().name));
    t.insert("grains", static_cast<std::int64_t>(sim.store().size()));
    t.insert("steps", static_cast<std::int64_t>(sim.steps()));
    t.insert("time_t0", sim.time());
    t.insert("dt_t0", sim.dt());
    t.insert("wall_time_s", significant(wallSeconds_, 6));
    t.insert("ns_per_particle_step", significant(particleSteps > 0 ? sessionSeconds_ * 1e9 / particleSteps : 0.0, 4));
    // what a campaign pays: wall time per unit of simulated time (this session's steps)
    const double sessionTime = static_cast<double>(stepsThisSession_) * sim.dt();
    t.insert("wall_seconds_per_t0", significant(sessionTime > 0 ? sessionSeconds_ / sessionTime : 0.0, 4));
    if (!profile_.warnings.empty()) {
        toml::array warnings;
        for (const std::string& w : profile_.warnings) warnings.push_back(w);
        t.insert("warnings", std::move(warnings));
    }
    if (!stoppedBy_.empty()) {
        t.insert("stopped_by", stoppedBy_);
        t.insert("stopped_at_step", static_cast<std::int64_t>(stoppedAtStep_));
    }
    if (const std::vector<double>& peaks = measured_.at("overlap_max"); !peaks.empty())
        t.insert("overlap_peak", significant(*std::max_element(peaks.begin(), peaks.end()), 6));
    // steady state: the judged observable (the adaptive target, else the scene's steadiness
    // observable) agrees between the first and second half of the measurement within 3 sigma, and
    // has no trend across the blocks at 2 sigma (analysis/stationarity.hpp)
    const Measurements& m = measured_;
    const std::string judged = profile_.measure.adaptive() ? profile_.measure.targetObservable : scene_->steadyObservable();
    const std::vector<double>& judgedSeries = m.at(judged);
    std::vector<std::string> unsteady;
    if (judgedSeries.size() >= 2 * m.blocks) {
        const std::size_t half = judgedSeries.size() / 2;
        const std::size_t halfBlocks = std::max<std::size_t>(2, m.blocks / 2);
        const auto middle = judgedSeries.begin() + static_cast<std::ptrdiff_t>(half);
        const MeanError first = blockAverage(std::vector<double>(judgedSeries.begin(), middle), halfBlocks);
        const MeanError second = blockAverage(std::vector<double>(middle, judgedSeries.end()), halfBlocks);
        if (!(std::abs(first.mean - second.mean) < 3 * std::hypot(first.error, second.error)))
            unsteady.push_back(fmt::format("{}: its halves differ ({:.4g} vs {:.4g})", judged, first.mean, second.mean));
        const Trend trend = trendOfSeries(judgedSeries, trendBlocks(), m.sampleTime);
        if (!trend.stationary())
            unsteady.push_back(fmt::format("{}: it drifts by {:.3g} of its mean over the measurement ({:.2g} sigma)",
                                           judged, trend.relativeDrift(), trend.sigma()));
        t.insert("judged_first_half", significant(first.mean, 6));
        t.insert("judged_second_half", significant(second.mean, 6));
    } else {
        unsteady.push_back(fmt::format("{}: {} samples, too few to judge (at least {})", judged, judgedSeries.size(),
                                       2 * m.blocks));
    }
    // the scene's own criteria: walls at their geometry, pressure at its target, set points held
    toml::table settled;
    for (const Scene::SettleCheck& c : scene_->settleChecks(sim, m)) {
        settled.insert(c.name, c.ok);
        settled.insert(c.name + "_detail", c.detail);
        if (!c.ok) unsteady.push_back("not settled: " + c.detail);
    }
    if (!settled.empty()) t.insert("settled", std::move(settled));
    t.insert("steady_state", unsteady.empty());
    t.insert("steady_observable", judged);
    if (!unsteady.empty()) {
        std::string why;
        for (const std::string& u : unsteady) why += (why.empty() ? "" : "; ") + u;
        t.insert("steady_state_failed", why);
    }
    scene_->summarize(sim, m, t);
    // every observable with its blocking error (honest for correlated samples; the block errors
    // above use measure.blocks fixed blocks), correlation time and whether the blocking converged
    toml::table blocking;
    for (const auto& [name, values] : m.series) {
        const BlockingEstimate b = blockingAnalysis(values);
        if (b.samples == 0) continue;
        insertMeasured(blocking, name, b.mean, b.error);
        blocking.insert(name + "_correlation_time_t0", significant(b.correlationTime * m.sampleTime, 3));
        blocking.insert(name + "_reliable", b.converged);
    }
    t.insert("blocking", std::move(blocking));
    // every observable's linear trend across the blocks (slope per t0 with its error, and the drift
    // over the measurement relative to the mean): what is steady and what still drifts
    toml::table trends;
    for (const auto& [name, values] : m.series) {
        const Trend trend = trendOfSeries(values, trendBlocks(), m.sampleTime);
        if (!trend.defined()) continue;
        insertMeasured(trends, name + "_slope_per_t0", trend.slope, trend.slopeError);
        trends.insert(name + "_relative_drift", significant(trend.relativeDrift(), 3));
        trends.insert(name + "_stationary", trend.stationary());
    }
    trends.insert("blocks", static_cast<std::int64_t>(trendBlocks()));
    t.insert("trend", std::move(trends));
    if (profile_.measure.adaptive() && !m.at(profile_.measure.targetObservable).empty()) {
        bool met = false;
        toml::table adaptive;
        adaptive.insert("observable", profile_.measure.targetObservable);
        adaptive.insert("verdict", adaptiveVerdict(met));
        adaptive.insert("met", met);
        adaptive.insert("target_relative_error", profile_.measure.targetRelativeError);
        const BlockingEstimate b = blockingAnalysis(m.at(profile_.measure.targetObservable));
        adaptive.insert("relative_error", significant(b.error / std::abs(b.mean), 3));
        adaptive.insert("region_strain", significant(scene_->regionStrain(sim, m), 4));
        adaptive.insert("measured_time_t0", significant(m.measuredTime(), 6));
        t.insert("adaptive", std::move(adaptive));
    }
    // the derived contact law, as another code needs it (LAMMPS' gamma_n is eta_n per unit m_eff)
    const ContactParams& c = sim.contact();
    const double pairMass = 0.5 * profile_.scene.grainMass;  // m_eff of two free grains
    toml::table law;
    law.insert("kn_Pw", c.kn);
    law.insert("kt_Pw", c.kt);
    law.insert("friction", c.friction);
    law.insert("damping_ratio", c.zeta);
    law.insert("eta_n_free_pair_m_per_t0", c.dampingPrefactor * std::sqrt(pairMass));
    law.insert("lammps_gamma_n_per_t0", c.dampingPrefactor / std::sqrt(pairMass));
    law.insert("collision_time_t0", c.collisionTime);
    t.insert("contact", std::move(law));
    return formatToml(t, "dem2d run summary: reduced units (d, m, P_w, t0); errors are standard errors over blocks");
}

// ---- checkpoints -------------------------------------------------------------------------

void RunSession::writeCheckpoint() const {
    FieldWriter w;
    w.putString("profile.resolved", profile_.resolvedToml);
    writeSimulationFields(w, *sim_);
    scene_->save(w);
    w.putString("run.started_from", startedFrom_);
    w.put<std::uint64_t>("run.transient_end", transientEnd_);
    w.put<std::uint64_t>("run.measure_end", measureEnd_);
    w.putString("run.timeseries", timeseries_);
    w.put("run.wall_seconds", wallSeconds_);
    const Measurements& m = measured_;
    for (const auto& [name, values] : m.series) w.putArray("samples." + name, values);
    w.put("profiles.present", m.profiles.has_value());
    if (m.profiles) {
        const SlabProfiles& p = *m.profiles;
        w.put("profiles.z_min", p.slabCentre(0) - 0.5 * p.slabWidth());
        w.put("profiles.slab_width", p.slabWidth());
        w.put<std::uint64_t>("profiles.slab_count", p.slabCount());
        w.putArray("profiles.sums", p.rawSums());
        w.putArray("profiles.blocks", p.rawBlocks());
        w.put<std::uint64_t>("profiles.samples_in_block", p.rawSamplesInBlock());
        w.put<std::uint64_t>("profiles.blocks_done", p.completedBlocks());
        // an adaptive run's end moves: the block length is the one its first sample fixed
        w.put<std::uint64_t>("profiles.samples_per_block", p.samplesPerBlock());
    }
    writeCheckpointFile((dir_ / "checkpoint.dem2d").string(), w);
}

RunSession RunSession::resume(const std::filesystem::path& directory, bool quiet) {
    RunSession session;
    session.dir_ = directory;
    session.quiet_ = quiet;
    session.loadCheckpoint();
    return session;
}

void RunSession::loadCheckpoint() {
    const std::string path = (dir_ / "checkpoint.dem2d").string();
    FieldReader r = readCheckpointFile(path);
    restoreFields(r, path);
    fmt::print("dem2d {} ({}): resuming {} at step {} of {}\n", c_version, c_gitHash, dir_.string(), sim_->steps(),
               measureEnd_);
}

void RunSession::restoreAndStep(FieldReader payload, std::uint64_t steps) {
    RunSession session;
    session.quiet_ = true;
    session.restoreFields(payload, "fuzz.dem2d");
    for (std::uint64_t k = 0; k < steps; ++k) {
        session.scene_->beforeStep(*session.sim_);
        session.sim_->step();
        Simulation& sim = *session.sim_;
        const std::uint64_t step = sim.steps();
        session.scene_->afterStep(sim, step <= session.transientEnd_, step == session.transientEnd_);
        if (step > session.transientEnd_) session.sample();
    }
}

void RunSession::restoreFields(FieldReader& r, const std::string& path) {
    profile_ = loadProfileFromString(r.getString("profile.resolved"), path);
    measured_.blocks = static_cast<std::size_t>(profile_.measure.blocks);
    measured_.duration = profile_.measure.duration;
    scene_ = makeScene(profile_);
    const ContactParams contact = deriveContactParams(profile_.contact, profile_.scene.grainMass);
    sim_ = std::make_unique<Simulation>(readSimulationFields(r, contact, stepSettingsOf(profile_, contact)));
    scene_->load(r, *sim_);
    startedFrom_ = r.getString("run.started_from");
    transientEnd_ = r.get<std::uint64_t>("run.transient_end");
    measureEnd_ = r.get<std::uint64_t>("run.measure_end");
    timeseries_ = r.getString("run.timeseries");
    wallSeconds_ = r.get<double>("run.wall_seconds");
    Measurements& m = measured_;
    m.sampleTime = static_cast<double>(profile_.measure.sampleInterval) * sim_->dt();
    for (const std::string& name : r.namesWithPrefix("samples."))
        r.getArray(name, m.series[name.substr(std::string("samples.").size())]);
    if (r.get<bool>("profiles.present")) {
        const double zMin = r.get<double>("profiles.z_min"), width = r.get<double>("profiles.slab_width");
        const auto count = r.get<std::uint64_t>("profiles.slab_count");
        const auto perBlock = r.get<std::uint64_t>("profiles.samples_per_block");
        // the grid's size is checked before anything is allocated for it
        if (count == 0 || count > 1000000 || !(width > 0) || !std::isfinite(width) || !std::isfinite(zMin))
            throw CheckpointError(path + ": checkpoint profiles.slab_count/slab_width/z_min do not describe a slab grid");
        m.profiles.emplace(zMin, width, count, sim_->box().lx, m.blocks, std::max<std::uint64_t>(1, perBlock));
        const std::size_t sums = m.profiles->rawSums().size();
        r.getArray("profiles.sums", m.profiles->rawSums());
        r.getArray("profiles.blocks", m.profiles->rawBlocks());
        m.profiles->rawSamplesInBlock() = r.get<std::uint64_t>("profiles.samples_in_block");
        m.profiles->rawBlocksDone() = r.get<std::uint64_t>("profiles.blocks_done");
        if (m.profiles->rawSums().size() != sums || m.profiles->rawBlocks().size() != m.profiles->completedBlocks() * sums)
            throw CheckpointError(path + ": checkpoint profile arrays do not match the slab grid");
    }
    r.requireAllRead();
}

}  // namespace dem2d
