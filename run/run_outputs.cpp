// What a run leaves in its directory: configurations, snapshots, time series, profiles, plots, and
// summary.toml.
#include "run_state.hpp"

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
#include "core/reduced_units.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/configuration_file.hpp"
#include "io/lammps_data_file.hpp"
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

void writeRunOutputs(const RunState& run, const std::string& status) {
    const Simulation& sim = *run.sim;
    const bool crashed = status.starts_with("stopped");
    const std::string stem = crashed ? "crash" : "final";
    writeConfiguration((run.dir / (stem + ".config")).string(), sim.store(), sim.box(),
                       sim.neighborList().history(sim.store()), run.scene->carriedState());
    writeFileAtomically((run.dir / (stem + ".vtp")).string(), formatVtp(sim.store(), sim.time()));
    writeFileAtomically((run.dir / (stem + ".xyz")).string(), formatExtendedXyz(sim.store(), sim.box(), sim.time()));
    if (run.profile.output.lammpsData) writeLammpsData((run.dir / (stem + ".data")).string(), sim.store(), sim.box());
    writeFileAtomically((run.dir / "timeseries.csv").string(), run.timeseries);

    if (run.measured.profilesReady()) {
        const SlabProfiles& profiles = *run.measured.profiles;
        const double density = grainDensity(run.profile.scene.grainMass);
        writeFileAtomically((run.dir / "profiles.csv").string(), profilesCsv(profiles, run.scene->muC(), density));
        const double blockTime = static_cast<double>(profiles.samplesPerBlock()) * run.measured.sampleTime;
        writeFileAtomically((run.dir / "profiles_blocks.csv").string(),
                            blockProfilesCsv(profiles, run.scene->muC(), density,
                                             static_cast<double>(run.transientEnd) * sim.dt(), blockTime));
    }
    writeFileAtomically((run.dir / "summary.toml").string(), runSummary(run, status));

    const double particleSteps = static_cast<double>(sim.store().size()) * static_cast<double>(run.cost.stepsThisSession);
    fmt::print("{}: step {} (t = {:.4g} t0), {:.2f} s this session ({:.1f} ns/particle-step); outputs in {}\n",
               status, sim.steps(), sim.time(), run.cost.sessionSeconds,
               particleSteps > 0 ? run.cost.sessionSeconds * 1e9 / particleSteps : 0.0, run.dir.string());

    if (run.profile.output.plots && run.measured.profilesReady()) runPythonPlot("plot_profiles", {run.dir.string()});
}

namespace {

toml::table blockingTable(const Measurements& m) {
    // every observable with its blocking error (honest for correlated samples; the block errors use
    // measure.blocks fixed blocks), correlation time and whether the blocking converged. The blocking
    // takes the latest 2^k samples: its mean differs from the summary's when the series drifts, so
    // the count it used is written beside it
    toml::table blocking;
    for (const auto& [name, values] : m.series) {
        const BlockingEstimate b = blockingAnalysis(values);
        if (b.samples == 0) continue;
        insertMeasured(blocking, name, b.mean, b.error);
        blocking.insert(name + "_correlation_time_t0", significant(b.correlationTime * m.sampleTime, 3));
        blocking.insert(name + "_reliable", b.converged);
        blocking.insert(name + "_latest_samples", static_cast<std::int64_t>(b.samples));
    }
    return blocking;
}

toml::table trendTable(const Measurements& m, std::size_t blocks) {
    // every observable's linear trend across the blocks (slope per t0 with its error, and the drift
    // over the measurement relative to the mean): what is steady and what still drifts
    toml::table trends;
    for (const auto& [name, values] : m.series) {
        const Trend trend = trendOfSeries(values, blocks, m.sampleTime);
        if (!trend.defined()) continue;
        insertMeasured(trends, name + "_slope_per_t0", trend.slope, trend.slopeError);
        trends.insert(name + "_relative_drift", significant(trend.relativeDrift(), 3));
        trends.insert(name + "_stationary", trend.stationary());
    }
    trends.insert("blocks", static_cast<std::int64_t>(blocks));
    return trends;
}

// the derived contact law, as another code needs it (LAMMPS' gamma_n is eta_n per unit m_eff)
toml::table contactTable(const ContactParams& c, double grainMass) {
    const double pairMass = 0.5 * grainMass;  // m_eff of two free grains
    toml::table law;
    law.insert("law", c.law == ContactLaw::Hertz ? "hertz" : "hooke");
    law.insert("kn_Pw", c.kn);  // Hertz: P_w / d^(1/2), the number LAMMPS's gran/hertz/history takes
    law.insert("stiffness_scale_Pw", c.stiffnessScale);  // dF_n/d(delta) at the unit force (Hooke: k_n)
    law.insert("kt_Pw", c.kt);
    law.insert("friction", c.friction);
    law.insert("damping_ratio", c.zeta);
    law.insert("eta_n_free_pair_m_per_t0", c.dampingPrefactor * std::sqrt(pairMass));
    law.insert("lammps_gamma_n_per_t0", c.dampingPrefactor / std::sqrt(pairMass));
    law.insert("collision_time_t0", c.collisionTime);
    return law;
}


void summarizeRun(const RunState& run, const std::string& status, toml::table& t) {
    const Simulation& sim = *run.sim;
    // the cost of the run's steps, all sessions together
    const double steps = static_cast<double>(run.cost.timedSteps(sim.steps())), seconds = run.cost.timedSeconds();
    const double particleSteps = static_cast<double>(sim.store().size()) * steps;
    char host[256] = {};
    if (::gethostname(host, sizeof(host) - 1) != 0) std::snprintf(host, sizeof(host), "unknown");
    t.insert("version", c_version);
    t.insert("git", c_gitHash);
    t.insert("host", std::string(host));
    t.insert("profile", run.profile.source);
    t.insert("scene", std::string(run.scene->name()));
    t.insert("started_from", run.startedFrom);
    t.insert("seed", static_cast<std::int64_t>(run.profile.numerics.seed));
    t.insert("status", status);
    t.insert("kernel", std::string(sim.kernel().name));
    t.insert("grains", static_cast<std::int64_t>(sim.store().size()));
    t.insert("steps", static_cast<std::int64_t>(sim.steps()));
    t.insert("time_t0", sim.time());
    t.insert("dt_t0", sim.dt());
    t.insert("wall_time_s", significant(run.cost.wallSeconds, 6));
    t.insert("ns_per_particle_step", significant(particleSteps > 0 ? seconds * 1e9 / particleSteps : 0.0, 4));
    // what a campaign pays: wall time per unit of simulated time (the step loop, every session)
    const double simulated = steps * sim.dt();
    t.insert("wall_seconds_per_t0", significant(simulated > 0 ? seconds / simulated : 0.0, 4));
    if (!run.profile.warnings.empty()) {
        toml::array warnings;
        for (const std::string& w : run.profile.warnings) warnings.push_back(w);
        t.insert("warnings", std::move(warnings));
    }
    if (!run.ending.stoppedBy.empty()) {
        t.insert("stopped_by", run.ending.stoppedBy);
        t.insert("stopped_at_step", static_cast<std::int64_t>(run.ending.stoppedAtStep));
    }
    if (const std::vector<double>& peaks = run.measured.at(sampled::c_overlapMax); !peaks.empty())
        t.insert("overlap_peak", significant(*std::max_element(peaks.begin(), peaks.end()), 6));
}

void summarizeSteadiness(const RunState& run, toml::table& t) {
    // steady state: the judged observable (the adaptive target, else the scene's steadiness
    // observable) agrees between the first and second half of the measurement within 3 sigma and
    // has no trend across the blocks at 2 sigma (analysis/stationarity.hpp), and the scene passes its
    // own settle checks
    const Measurements& m = run.measured;
    const std::string judged = run.profile.measure.adaptive() ? run.profile.measure.targetObservable
                                                              : std::string(run.scene->steadyObservable());
    const std::vector<double>& series = m.at(judged);
    std::vector<std::string> unsteady;
    if (series.size() >= 2 * m.blocks) {
        const std::size_t halfBlocks = std::max<std::size_t>(2, m.blocks / 2);
        const auto middle = series.begin() + static_cast<std::ptrdiff_t>(series.size() / 2);
        const MeanError first = blockAverage(std::vector<double>(series.begin(), middle), halfBlocks);
        const MeanError second = blockAverage(std::vector<double>(middle, series.end()), halfBlocks);
        if (!(std::abs(first.mean - second.mean) < 3 * std::hypot(first.error, second.error)))
            unsteady.push_back(fmt::format("{}: its halves differ ({:.4g} vs {:.4g})", judged, first.mean, second.mean));
        const Trend trend = trendOfSeries(series, trendBlocks(m), m.sampleTime);
        if (!trend.stationary())
            unsteady.push_back(fmt::format("{}: it drifts by {:.3g} of its mean over the measurement ({:.2g} sigma)",
                                           judged, trend.relativeDrift(), trend.sigma()));
        t.insert("judged_first_half", significant(first.mean, 6));
        t.insert("judged_second_half", significant(second.mean, 6));
    } else {
        unsteady.push_back(fmt::format("{}: {} samples, too few to judge (at least {})", judged, series.size(), 2 * m.blocks));
    }
    toml::table settled;
    for (const SettleCheck& c : run.scene->verdict(*run.sim, m).settleChecks) {
        settled.insert(c.name, c.ok);
        settled.insert(c.name + "_detail", c.detail);
        if (!c.ok) unsteady.push_back("not settled: " + c.detail);
    }
    if (!settled.empty()) t.insert("settled", std::move(settled));
    t.insert("steady_state", unsteady.empty());
    t.insert("steady_observable", judged);
    if (unsteady.empty()) return;
    std::string why;
    for (const std::string& u : unsteady) why += (why.empty() ? "" : "; ") + u;
    t.insert("steady_state_failed", why);
}

void summarizeAdaptive(const RunState& run, toml::table& t) {
    const Measurements& m = run.measured;
    if (!run.profile.measure.adaptive() || m.at(run.profile.measure.targetObservable).empty()) return;
    bool met = false;
    toml::table adaptive;
    adaptive.insert("observable", run.profile.measure.targetObservable);
    adaptive.insert("verdict", adaptiveVerdict(run, met));
    adaptive.insert("met", met);
    adaptive.insert("target_relative_error", run.profile.measure.targetRelativeError);
    const BlockingEstimate b = blockingAnalysis(m.at(run.profile.measure.targetObservable));
    adaptive.insert("relative_error", significant(b.error / std::abs(b.mean), 3));
    adaptive.insert("region_strain", significant(run.scene->verdict(*run.sim, m).regionStrain, 4));
    adaptive.insert("measured_time_t0", significant(m.measuredTime(), 6));
    t.insert("adaptive", std::move(adaptive));
}

}  // namespace

std::string runSummary(const RunState& run, const std::string& status) {
    toml::table t;
    summarizeRun(run, status, t);
    summarizeSteadiness(run, t);
    run.scene->summarize(*run.sim, run.measured, t);
    t.insert("blocking", blockingTable(run.measured));
    t.insert("trend", trendTable(run.measured, trendBlocks(run.measured)));
    summarizeAdaptive(run, t);
    t.insert("contact", contactTable(run.sim->contact(), run.profile.scene.grainMass));
    return formatToml(t, "dem2d run summary: reduced units (d, m, P_w, t0); errors are standard errors over blocks");
}

}  // namespace dem2d
