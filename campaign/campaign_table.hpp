// campaign.csv: one row per point, built from the point directories alone (so writing it again is
// always the same): parameters, status, cost, and the measured observables with their errors.
#pragma once

#include <filesystem>
#include <string>

#include "campaign_plan.hpp"

namespace dem2d {

// The table's text. Observables: plan.observables, or every summary value that has an error
// (key and key_err); for each, the block error and, where the summary has it, the blocking error
// (key_err_blocking, honest for correlated samples).
std::string campaignTable(const CampaignPlan& plan, const std::filesystem::path& directory);

// ensembles.csv: the points that differ only by their seed, grouped (one row per group and
// parameter set): how many realizations are done (and steady), and for each observable the
// realization mean, standard deviation and standard error next to the root mean square of the runs'
// own errors (blocking where the summary has it) and their ratio spread / own error -- an error bar
// that holds across realizations is the standard error, not a run's own.
std::string ensembleTable(const CampaignPlan& plan, const std::filesystem::path& directory);

}  // namespace dem2d
