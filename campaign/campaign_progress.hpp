// How far a campaign has come and how long the rest will take: each running point's own
// progress.toml (written every ~2 s by its `dem2d run` or `resume`, with that process's pid), the
// measured ns/particle-step of the finished and running points, and the steps of the others. Read by
// the sweep's live line and by `dem2d sweep --status`, which must tell a running point from one
// whose run was killed.
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "campaign_plan.hpp"

namespace dem2d {

struct RunProgress {
    double step = 0, endStep = 0, grains = 0;
    double nsPerParticleStep = 0;  // measured by the run this session
    long pid = 0;                  // the process writing it (0: written before runs recorded it)

    double fraction() const { return endStep > 0 ? step / endStep : 0.0; }
    double remainingSeconds() const { return (endStep - step) * grains * nsPerParticleStep * 1e-9; }
};

// The point's progress.toml, if it has a readable one.
std::optional<RunProgress> readProgress(const std::filesystem::path& pointDirectory);

// Whether the process that wrote the progress runs now, as this point's run: alive, and its
// command line names the point's directory (a pid reused by another program does not count).
bool runsNow(const RunProgress& progress, const std::filesystem::path& pointDirectory);

struct RemainingWork {
    double grainSteps = 0;  // still to do: the running points' rest and every unfinished point's steps
    double nsSum = 0;       // measured ns/particle-step over `measured` points (finished and running)
    int measured = 0;
    int running = 0;

    double nsPerParticleStep() const { return measured > 0 ? nsSum / measured : 0.0; }
    // wall seconds at `jobs` points at a time (0 when nothing was measured yet)
    double etaSeconds(int jobs) const { return grainSteps * nsPerParticleStep() * 1e-9 / (jobs > 0 ? jobs : 1); }
};

// The campaign's remaining work in `out`. `known` lists points the caller knows are running (the
// sweep's children); the others count as running when runsNow says so.
RemainingWork remainingWork(const CampaignPlan& plan, const std::filesystem::path& out,
                            const std::vector<std::size_t>& known = {});

// The grain-steps a point still needs: 0 when finished or stopped, the rest of its progress when it
// ran (running, or checkpointed), else its budget's.
double remainingGrainSteps(const CampaignPlan& plan, const std::filesystem::path& out, std::size_t point);

// The tasks in the order a sweep starts them: the costliest first (the sum of their points'
// remaining grain-steps), ties in plan order. Longest first keeps the last task to start from
// outlasting the others: the campaign's wall time stays close to its work over the cores.
std::vector<std::size_t> costliestFirst(const CampaignPlan& plan, const std::filesystem::path& out,
                                        std::vector<std::size_t> tasks);

}  // namespace dem2d
