// A campaign: groups of points (a base profile, axes crossed or zipped, overrides, seeds), each
// point a run directory with its resolved profile; points along a continuation axis form a chain
// whose points start from their predecessor's final state. Read from a TOML campaign file and
// checked whole before anything runs.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "scenes/run_profile.hpp"

namespace dem2d {

// A campaign file that cannot run: every problem, with the file and line.
class CampaignError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct CampaignPoint {
    std::string group;
    std::string name;                 // directory name inside the group: axis values and seed
    std::vector<std::pair<std::string, std::string>> parameters;  // (section.key, value as written)
    std::uint64_t seed = 0;
    std::vector<std::string> overrides;  // every section.key=value applied to the base, in order
    std::string previous;                // the point it continues from ("group/name"), or ""
    RunProfile profile;                  // resolved (initial_configuration relative to the campaign directory)
    std::string path() const { return group + "/" + name; }
};

// A sequence of points run one after the other (a continuation chain, or a single point): the
// unit a job engine (GNU parallel, a Slurm array task) runs.
struct CampaignTask {
    std::vector<std::size_t> points;  // indices into CampaignPlan::points, in run order
};

struct CampaignPlan {
    std::string name;
    std::filesystem::path source;     // the campaign file
    std::vector<CampaignPoint> points;
    std::vector<CampaignTask> tasks;
    std::vector<std::string> observables;  // summary keys reported per point in campaign.csv ([] = all)
    std::string fingerprint;          // identifies the plan: a directory holds one campaign only
};

// Why a group's, point's or campaign's name cannot be a directory inside --out ("" when it can):
// not empty, not "." or "..", no leading '.', letters, digits and . - + _ only (so never a path).
std::string directoryNameProblem(const std::string& name);

// Reads and expands a campaign file; `overrides` (section.key=value) apply to every point after
// the file's own. Throws CampaignError listing every problem (unknown keys, empty axes, zipped
// axes of unequal length, a point whose profile is invalid) with the file and line.
CampaignPlan loadCampaign(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

}  // namespace dem2d
