// The adaptive length of a run: its target observable, the verdict that stops it, the blocks its
// trend is judged over.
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

void checkTargetObservable(const RunState& run) {
    const std::string& target = run.profile.measure.targetObservable;
    if (target.empty()) return;
    Measurements probe;
    run.scene->sample(*run.sim, probe);
    if (probe.series.count(target)) return;
    std::string names;
    for (const auto& [name, values] : probe.series) names += (names.empty() ? "" : ", ") + name;
    throw std::invalid_argument("measure.target_observable = '" + target + "': the " + std::string(run.scene->name()) +
                                " scene has no such observable (it has: " + names + ")");
}

std::size_t trendBlocks(const Measurements& measured) {
    // the profiles' blocks (an adaptive run adds some), at least measure.blocks
    const std::size_t profileBlocks = measured.profiles ? measured.profiles->completedBlocks() : 0;
    return std::max(measured.blocks, profileBlocks);
}

std::string adaptiveVerdict(const RunState& run, bool& met) {
    // met: the target is reached (precision, steadiness, strain); the text says what is missing
    const MeasureSettings& ms = run.profile.measure;
    const std::vector<double>& series = run.measured.at(ms.targetObservable);
    const BlockingEstimate b = blockingAnalysis(series);
    const double relative = b.error / std::abs(b.mean);
    const std::size_t half = series.size() / 2;
    const BlockingEstimate first = blockingAnalysis(std::span(series).first(half));
    const BlockingEstimate second = blockingAnalysis(std::span(series).subspan(half));
    const bool steady = std::abs(first.mean - second.mean) < 3 * std::hypot(first.error, second.error);
    const Trend trend = trendOfSeries(series, trendBlocks(run.measured), run.measured.sampleTime);
    const double strain = run.scene->verdict(*run.sim, run.measured).regionStrain;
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

}  // namespace dem2d
