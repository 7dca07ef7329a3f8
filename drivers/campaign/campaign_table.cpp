// Building campaign.csv from the point directories.
#include "campaign_table.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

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
    out += ",seed,status,detail,wall_time_s,ns_per_particle_step,steps,adaptive_met,adaptive_relative_error";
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
        out += fmt::format(",{},{},\"{}\",{},{},{},{},{}", p.seed, statusName(s.status), detail, cell(t["wall_time_s"]),
                           cell(t["ns_per_particle_step"]), cell(t["steps"]), cell(t["adaptive"]["met"]),
                           cell(t["adaptive"]["relative_error"]));
        for (const auto& o : observables)
            out += "," + cell(t[o]) + "," + cell(t[o + "_err"]) + "," + cell(t["blocking"][o + "_err"]);
        out += "\n";
    }
    return out;
}

}  // namespace dem2d
