// Building campaign.csv from the point directories.
#include "campaign_table.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "ensemble_stats.hpp"
#include "io/csv_table.hpp"
#include "point_state.hpp"

namespace dem2d {

namespace {

// A summary value as a table cell: a number, a flag, a text, or nothing.
CsvCell cell(const toml::node_view<const toml::node>& node) {
    if (const auto i = node.value_exact<std::int64_t>()) return *i;
    if (const auto v = node.value<double>()) return *v;
    if (const auto flag = node.value<bool>()) return *flag;
    if (const auto text = node.value<std::string>()) return *text;
    return std::monostate{};
}

std::vector<PointState> statesOf(const CampaignPlan& plan, const std::filesystem::path& directory, bool keepErrors) {
    std::vector<PointState> states;
    for (const CampaignPoint& p : plan.points) {
        try {
            states.push_back(inspectPoint(directory / p.path()));
        } catch (const std::exception& e) {
            PointState s;
            if (keepErrors) s.status = PointStatus::Damaged, s.detail = e.what();
            states.push_back(std::move(s));
        }
    }
    return states;
}

// The observables of a plan, or every summary value with an error in any of the states.
std::vector<std::string> observablesOf(const CampaignPlan& plan, const std::vector<PointState>& states) {
    if (!plan.observables.empty()) return plan.observables;
    std::set<std::string> found;
    for (const PointState& s : states)
        for (auto&& [key, value] : s.summary) {
            const std::string k(key.str());
            if (!k.ends_with("_err") && s.summary.contains(k + "_err")) found.insert(k);
        }
    return {found.begin(), found.end()};
}

}  // namespace

std::string campaignTable(const CampaignPlan& plan, const std::filesystem::path& directory) {
    const std::vector<PointState> states = statesOf(plan, directory, true);
    // columns: the union of the axes, then the observables
    std::vector<std::string> axes;
    for (const CampaignPoint& p : plan.points)
        for (const auto& [key, value] : p.parameters)
            if (std::find(axes.begin(), axes.end(), key) == axes.end()) axes.push_back(key);
    const std::vector<std::string> observables = observablesOf(plan, states);
    std::vector<CsvColumn> columns{{"group", ""}, {"point", ""}};
    for (const auto& a : axes) columns.push_back({a, ""});
    for (const char* name : {"seed", "status", "detail", "wall_time_s", "ns_per_particle_step", "steps", "adaptive_met",
                             "adaptive_relative_error", "steady_state", "steady_state_failed"})
        columns.push_back({name, ""});
    for (const auto& o : observables)
        for (const std::string& name : {o, o + "_err", o + "_err_blocking"}) columns.push_back({name, ""});
    CsvTable table(std::move(columns));
    for (std::size_t k = 0; k < plan.points.size(); ++k) {
        const CampaignPoint& p = plan.points[k];
        const PointState& s = states[k];
        const toml::table& t = s.summary;
        std::vector<CsvCell> row{p.group, p.name};
        for (const auto& a : axes) {
            const auto it = std::find_if(p.parameters.begin(), p.parameters.end(), [&](const auto& kv) { return kv.first == a; });
            std::string v = it == p.parameters.end() ? "" : it->second;
            if (v.size() >= 2 && (v.front() == '\'' || v.front() == '"')) v = v.substr(1, v.size() - 2);
            row.emplace_back(v);
        }
        row.emplace_back(static_cast<std::int64_t>(p.seed));
        row.emplace_back(std::string(statusName(s.status)));
        row.emplace_back(s.detail);
        for (const char* key : {"wall_time_s", "ns_per_particle_step", "steps"}) row.push_back(cell(t[key]));
        row.push_back(cell(t["adaptive"]["met"]));
        row.push_back(cell(t["adaptive"]["relative_error"]));
        row.push_back(cell(t["steady_state"]));
        row.push_back(cell(t["steady_state_failed"]));
        for (const auto& o : observables) {
            row.push_back(cell(t[o]));
            row.push_back(cell(t[o + "_err"]));
            row.push_back(cell(t["blocking"][o + "_err"]));
        }
        table.addRow(std::move(row));
    }
    return table.text();
}

std::string ensembleTable(const CampaignPlan& plan, const std::filesystem::path& directory) {
    const std::vector<PointState> states = statesOf(plan, directory, false);
    const std::vector<std::string> observables = observablesOf(plan, states);
    // ensembles in the order their first point appears: (group, parameters without the seed)
    std::vector<std::pair<std::string, std::vector<std::size_t>>> ensembles;
    for (std::size_t k = 0; k < plan.points.size(); ++k) {
        const CampaignPoint& p = plan.points[k];
        std::string key = p.group;
        for (const auto& [name, value] : p.parameters) key += "|" + name + "=" + value;
        auto it = std::find_if(ensembles.begin(), ensembles.end(), [&](const auto& e) { return e.first == key; });
        if (it == ensembles.end()) ensembles.push_back({key, {k}});
        else it->second.push_back(k);
    }
    CsvTable table(ensembleColumns({{"group", ""}, {"parameters", ""}, {"seeds", ""}, {"done", ""}, {"steady", ""}}),
                   c_ensembleComment);
    for (const auto& [key, members] : ensembles) {
        const CampaignPoint& first = plan.points[members.front()];
        std::string parameters, seeds;
        for (const auto& [name, value] : first.parameters) parameters += (parameters.empty() ? "" : " ") + name + "=" + value;
        std::vector<const toml::table*> done;
        std::int64_t steady = 0;
        for (const std::size_t m : members) {
            seeds += (seeds.empty() ? "" : " ") + std::to_string(plan.points[m].seed);
            if (states[m].status != PointStatus::Done) continue;
            done.push_back(&states[m].summary);
            steady += states[m].summary["steady_state"].value_or(false) ? 1 : 0;
        }
        for (const std::string& o : observables)
            table.addRow(ensembleRow({first.group, parameters, seeds, static_cast<std::int64_t>(done.size()), steady}, o,
                                     ensembleStats(done, o)));
    }
    return table.text();
}

}  // namespace dem2d
