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

std::string cell(const toml::node_view<const toml::node>& node) {
    if (const auto v = node.value<double>()) return fmt::format("{}", *v);
    if (const auto b = node.value<bool>()) return *b ? "true" : "false";
    if (const auto s = node.value<std::string>()) {
        std::string quoted = "\"";
        for (char c : *s) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
        return quoted + "\"";
    }
    return "";
}

}  // namespace

std::string campaignTable(const CampaignPlan& plan, const std::filesystem::path& directory) {
    std::vector<PointState> states;
    for (const CampaignPoint& p : plan.points) {
        try {
            states.push_back(inspectPoint(directory / p.path()));
        } catch (const std::exception& e) {
            PointState s;
            s.status = PointStatus::Damaged;
            s.detail = e.what();
            states.push_back(std::move(s));
        }
    }
    // columns: the union of the axes, then the observables
    std::vector<std::string> axes;
    for (const CampaignPoint& p : plan.points)
        for (const auto& [key, value] : p.parameters)
            if (std::find(axes.begin(), axes.end(), key) == axes.end()) axes.push_back(key);
    std::vector<std::string> observables = plan.observables;
    if (observables.empty()) {
        std::set<std::string> found;
        for (const PointState& s : states)
            for (auto&& [key, value] : s.summary) {
                const std::string k(key.str());
                if (!k.ends_with("_err") && s.summary.contains(k + "_err")) found.insert(k);
            }
        observables.assign(found.begin(), found.end());
    }
    std::string out = "group,point";
    for (const auto& a : axes) out += "," + a;
    out += ",seed,status,detail,wall_time_s,ns_per_particle_step,steps,adaptive_met,adaptive_relative_error,steady_state,"
           "steady_state_failed";
    for (const auto& o : observables) out += "," + o + "," + o + "_err," + o + "_err_blocking";
    out += "\n";
    for (std::size_t k = 0; k < plan.points.size(); ++k) {
        const CampaignPoint& p = plan.points[k];
        const PointState& s = states[k];
        out += p.group + "," + p.name;
        for (const auto& a : axes) {
            const auto it = std::find_if(p.parameters.begin(), p.parameters.end(), [&](const auto& kv) { return kv.first == a; });
            std::string v = it == p.parameters.end() ? "" : it->second;
            if (v.size() >= 2 && (v.front() == '\'' || v.front() == '"')) v = v.substr(1, v.size() - 2);
            out += "," + v;
        }
        const toml::table& t = s.summary;
        std::string detail;
        for (char c : s.detail) detail += c == '"' ? std::string("\"\"") : std::string(1, c);
        out += fmt::format(",{},{},\"{}\",{},{},{},{},{},{},{}", p.seed, statusName(s.status), detail,
                           cell(t["wall_time_s"]), cell(t["ns_per_particle_step"]), cell(t["steps"]),
                           cell(t["adaptive"]["met"]), cell(t["adaptive"]["relative_error"]), cell(t["steady_state"]),
                           cell(t["steady_state_failed"]));
        for (const auto& o : observables)
            out += "," + cell(t[o]) + "," + cell(t[o + "_err"]) + "," + cell(t["blocking"][o + "_err"]);
        out += "\n";
    }
    return out;
}

namespace {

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

std::string ensembleTable(const CampaignPlan& plan, const std::filesystem::path& directory) {
    std::vector<PointState> states;
    for (const CampaignPoint& p : plan.points) {
        try {
            states.push_back(inspectPoint(directory / p.path()));
        } catch (const std::exception&) {
            states.emplace_back();
        }
    }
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
