// A campaign's progress and remaining work, from its points' directories.
#include "campaign_progress.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <fstream>
#include <iterator>
#include <string>

#include <toml++/toml.h>

#include "profile/profile_budget.hpp"
#include "point_state.hpp"

namespace dem2d {

namespace fs = std::filesystem;

std::optional<RunProgress> readProgress(const fs::path& dir) {
    const fs::path path = dir / "progress.toml";
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return std::nullopt;
    try {
        const toml::table t = toml::parse_file(path.string());
        RunProgress p;
        p.step = t["step"].value_or(0.0);
        p.endStep = t["end_step"].value_or(0.0);
        p.grains = t["grains"].value_or(0.0);
        p.nsPerParticleStep = t["ns_per_particle_step"].value_or(0.0);
        p.pid = t["pid"].value_or(std::int64_t{0});
        return p;
    } catch (const toml::parse_error&) {
        return std::nullopt;  // being replaced, or damaged: no progress to show
    }
}

bool runsNow(const RunProgress& progress, const fs::path& dir) {
    if (progress.pid <= 0) return false;
    if (::kill(static_cast<pid_t>(progress.pid), 0) != 0 && errno != EPERM) return false;
    // the command line (NUL-separated words) of that pid must name this point's directory
    std::ifstream in("/proc/" + std::to_string(progress.pid) + "/cmdline", std::ios::binary);
    const std::string cmdline((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string name = fs::path(dir).lexically_normal().filename().string();
    return !name.empty() && cmdline.find(name) != std::string::npos;
}

namespace {

// Grain-steps a point not yet measured will take, from its budget (profile_budget.hpp: the shear
// cell's own grain count; an adaptive run's longest measurement): its transient and measurement.
// A point that starts from a state not read yet counts the profile's grains.
double plannedGrainSteps(const CampaignPoint& p) {
    const ProfileBudget b = estimateBudget(p.profile);
    const double grains = b.grains > 0 ? b.grains : static_cast<double>(p.profile.scene.grains);
    return (b.transientSteps + b.measurementSteps) * grains;
}

}  // namespace

double remainingGrainSteps(const CampaignPlan& plan, const fs::path& out, std::size_t k) {
    const fs::path dir = out / plan.points[k].path();
    try {
        const PointState state = inspectPoint(dir);
        if (state.status == PointStatus::Done || state.status == PointStatus::Failed) return 0;
    } catch (const std::exception&) {
        return 0;  // another version's point: the sweep refuses it, it costs nothing here
    }
    const std::optional<RunProgress> progress = readProgress(dir);
    return progress && progress->endStep > 0 ? std::max(0.0, progress->endStep - progress->step) * progress->grains
                                             : plannedGrainSteps(plan.points[k]);
}

std::vector<std::size_t> costliestFirst(const CampaignPlan& plan, const fs::path& out, std::vector<std::size_t> tasks) {
    std::vector<double> cost(plan.tasks.size(), 0.0);
    for (const std::size_t t : tasks)
        for (const std::size_t k : plan.tasks[t].points) cost[t] += remainingGrainSteps(plan, out, k);
    std::stable_sort(tasks.begin(), tasks.end(), [&](std::size_t a, std::size_t b) { return cost[a] > cost[b]; });
    return tasks;
}

RemainingWork remainingWork(const CampaignPlan& plan, const fs::path& out, const std::vector<std::size_t>& known) {
    RemainingWork work;
    for (std::size_t k = 0; k < plan.points.size(); ++k) {
        const fs::path dir = out / plan.points[k].path();
        const std::optional<RunProgress> progress = readProgress(dir);
        const bool running = std::find(known.begin(), known.end(), k) != known.end() ||
                             (progress && runsNow(*progress, dir));
        PointState state;
        try {
            state = inspectPoint(dir);
        } catch (const std::exception&) {
            continue;  // another version's point: not this campaign's work
        }
        if (state.status == PointStatus::Done) {
            const double ns = state.summary["ns_per_particle_step"].value_or(0.0);
            if (ns > 0) work.nsSum += ns, ++work.measured;
            continue;
        }
        if (state.status == PointStatus::Failed) continue;
        work.running += running ? 1 : 0;
        if (running && progress && progress->nsPerParticleStep > 0) work.nsSum += progress->nsPerParticleStep, ++work.measured;
        work.grainSteps += remainingGrainSteps(plan, out, k);
    }
    return work;
}

}  // namespace dem2d
