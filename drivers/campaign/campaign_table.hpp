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

}  // namespace dem2d
