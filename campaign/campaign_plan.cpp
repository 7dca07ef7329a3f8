// Reading, checking and expanding campaign files.
#include "campaign_plan.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/checkpoint_file.hpp"
#include "profile/override_text.hpp"
#include "profile/profile_loader.hpp"
#include "profile/tier_profile.hpp"

namespace dem2d {

namespace {

// A value as the profile loader's --set reads it back: shortest round-trip numbers, quoted strings.
// The value as a directory name part: the override text without quotes, safe characters only.
std::string nameText(const std::string& text) {
    std::string out;
    for (char c : text)
        if (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+') out += c;
        else if (c != '"' && c != '\'') out += '-';
    return out;
}

std::string shortKey(const std::string& key) { return key.substr(key.rfind('.') + 1); }

}  // namespace

std::string directoryNameProblem(const std::string& name) {
    if (name.empty()) return "is empty";
    if (name == "." || name == "..") return "is '" + name + "', not a directory of its own";
    if (name.front() == '.') return "starts with '.' (names beginning with '.' are the sweep's own: .dem2d-*)";
    if (name.size() > 200) return "is longer than 200 characters";
    for (const char c : name)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == '_'))
            return fmt::format("holds '{}': a name is letters, digits and . - + _ only (no path: it is one directory "
                               "inside --out)",
                               c == '/' ? std::string("/") : std::string(1, c));
    return "";
}

namespace {

class CampaignReader {
public:
    explicit CampaignReader(std::filesystem::path file) : file_(std::move(file)) {}

    void error(const toml::node* at, const std::string& message) {
        const int line = at ? static_cast<int>(at->source().begin.line) : 0;
        errors_.push_back(fmt::format("{}:{}: {}", file_.string(), line, message));
    }
    void error(const std::string& message) { errors_.push_back(file_.string() + ": " + message); }
    bool failed() const { return !errors_.empty(); }
    std::size_t errorCount() const { return errors_.size(); }
    [[noreturn]] void fail() const {
        std::string all;
        for (const auto& e : errors_) all += e + "\n";
        all.pop_back();
        throw CampaignError(all);
    }

    // Keys of a table other than the allowed ones are errors.
    void onlyKeys(const toml::table& t, std::initializer_list<const char*> allowed, const std::string& where) {
        for (auto&& [key, value] : t) {
            const std::string k(key.str());
            if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return k == a; })) {
                std::string list;
                for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
                error(&value, "unknown key '" + k + "' in " + where + " (allowed: " + list + ")");
            }
        }
    }

    // section.key=value overrides of a table of "section.key" = value, in file order.
    std::vector<std::string> overridesOf(const toml::node* node, const std::string& where) {
        std::vector<std::string> out;
        if (!node) return out;
        const toml::table* t = node->as_table();
        if (!t) {
            error(node, where + " must be a table of \"section.key\" = value");
            return out;
        }
        std::vector<std::pair<int, std::string>> ordered;
        for (auto&& [key, value] : *t) {
            const std::string k(key.str());
            if (k.find('.') == std::string::npos) error(&value, where + ": '" + k + "' is not section.key");
            if (value.is_table() || value.is_array()) error(&value, where + ": '" + k + "' must be a single value");
            ordered.emplace_back(static_cast<int>(value.source().begin.line), k + "=" + overrideText(value));
        }
        std::stable_sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
        for (auto& [line, o] : ordered) out.push_back(std::move(o));
        return out;
    }

    std::filesystem::path file_;
    std::vector<std::string> errors_;
};

struct Axis {
    std::string key;
    std::vector<std::string> values;  // override texts
    int line = 0;
};

}  // namespace

namespace {

// One [[group]] as read from the file, before it is expanded into points.
struct PointRule {
    std::map<std::string, std::string> where;
    std::vector<std::string> set;
};
struct GroupSpec {
    std::string name, where;
    std::filesystem::path basePath;
    std::string mode = "crossed";
    std::vector<std::uint64_t> seeds;
    bool seedsGiven = false;
    std::vector<Axis> axes;
    std::string along, startFrom;
    std::vector<std::string> set;  // the group's tier, then its set
    std::vector<PointRule> rules;
};

// A tier (profiles/tiers/*.toml, relative to the campaign file) lays its numerics under the sets.
std::vector<std::string> tierOf(CampaignReader& reader, const std::filesystem::path& file, const toml::table& table) {
    std::vector<std::string> overrides;
    if (const auto tier = table["tier"].value<std::string>()) {
        try {
            overrides = tierOverrides(file.parent_path() / *tier);
        } catch (const ProfileError& e) {
            reader.error(table.get("tier"), std::string("tier: ") + e.what());
        }
    } else if (table.get("tier")) {
        reader.error(table.get("tier"), "tier must be a path to a tier profile (profiles/tiers/*.toml)");
    }
    return overrides;
}

std::vector<std::uint64_t> seedsOf(CampaignReader& reader, const toml::table& group, bool& given) {
    std::vector<std::uint64_t> seeds;
    given = false;
    if (const toml::node* s = group.get("seeds")) {
        given = true;
        const toml::array* a = s->as_array();
        if (!a || a->empty()) reader.error(s, "seeds must be a non-empty array of integers");
        else
            for (const auto& v : *a) {
                const auto seed = v.value<std::int64_t>();
                if (!seed || *seed < 0) reader.error(&v, "a seed must be a non-negative integer");
                else seeds.push_back(static_cast<std::uint64_t>(*seed));
            }
    }
    if (seeds.empty()) seeds.push_back(1);
    return seeds;
}

// The axes in file order (each "section.key" = [values]).
std::vector<Axis> axesOf(CampaignReader& reader, const toml::table& group, const std::string& where) {
    std::vector<Axis> axes;
    const toml::node* a = group.get("axes");
    if (!a) return axes;
    const toml::table* t = a->as_table();
    if (!t) {
        reader.error(a, where + ": axes must be a table of \"section.key\" = [values]");
        return axes;
    }
    for (auto&& [key, value] : *t) {
        Axis axis{std::string(key.str()), {}, static_cast<int>(value.source().begin.line)};
        const toml::array* values = value.as_array();
        if (axis.key.find('.') == std::string::npos) reader.error(&value, "axis '" + axis.key + "' is not section.key");
        if (!values || values->empty()) {
            reader.error(&value, "axis '" + axis.key + "' must be a non-empty array of values");
            continue;
        }
        for (const auto& v : *values) axis.values.push_back(overrideText(v));
        axes.push_back(std::move(axis));
    }
    std::sort(axes.begin(), axes.end(), [](const Axis& x, const Axis& y) { return x.line < y.line; });
    return axes;
}

std::vector<PointRule> rulesOf(CampaignReader& reader, const toml::table& group, const std::vector<Axis>& axes,
                               const std::string& where) {
    std::vector<PointRule> rules;
    const toml::array* pts = group["point"].as_array();
    if (!pts) return rules;
    for (const auto& p : *pts) {
        const toml::table* pt = p.as_table();
        if (!pt) continue;
        reader.onlyKeys(*pt, {"where", "set"}, where + " [[group.point]]");
        PointRule rule;
        if (const toml::table* w = (*pt)["where"].as_table())
            for (auto&& [key, value] : *w) rule.where[std::string(key.str())] = overrideText(value);
        else reader.error(pt, "[[group.point]] needs where = { \"section.key\" = value, ... }");
        rule.set = reader.overridesOf(pt->get("set"), "[[group.point]] set");
        for (const auto& entry : rule.where) {
            const std::string& key = entry.first;  // a named reference: the lambda captures it
            if (std::none_of(axes.begin(), axes.end(), [&](const Axis& axis) { return axis.key == key; }))
                reader.error(pt, "[[group.point]] where names '" + key + "', not an axis of the group");
        }
        rules.push_back(std::move(rule));
    }
    return rules;
}

// A group read and checked; nullopt where it cannot be expanded (its errors recorded).
std::optional<GroupSpec> parseGroup(CampaignReader& reader, const std::filesystem::path& file, const toml::table& group,
                                    std::size_t index, const CampaignPlan& plan) {
    GroupSpec g;
    g.where = fmt::format("[[group]] {}", index + 1);
    const std::size_t errorsBefore = reader.errorCount();
    reader.onlyKeys(group, {"name", "base", "tier", "mode", "seeds", "continue_along", "start_from", "axes", "set", "point"},
                    g.where);
    g.name = group["name"].value_or(fmt::format("group{}", index + 1));
    if (const toml::node* n = group.get("name"); n && !n->is_string()) reader.error(n, g.where + ": name must be a string");
    if (const std::string problem = directoryNameProblem(g.name); !problem.empty())
        reader.error(group.get("name") ? group.get("name") : &group,
                     fmt::format("{}: name '{}' {}", g.where, g.name, problem));
    const std::optional<std::string> base = group["base"].value<std::string>();
    if (!base) {
        reader.error(&group, g.where + " has no base profile (base = \"path\", relative to the campaign file)");
        return std::nullopt;
    }
    g.basePath = file.parent_path() / *base;
    if (!std::filesystem::exists(g.basePath))
        reader.error(group.get("base"), "base profile " + g.basePath.string() + " does not exist");
    g.mode = group["mode"].value_or(std::string("crossed"));
    if (g.mode != "crossed" && g.mode != "zipped") reader.error(group.get("mode"), "mode must be 'crossed' or 'zipped'");
    g.seeds = seedsOf(reader, group, g.seedsGiven);
    g.axes = axesOf(reader, group, g.where);
    if (g.mode == "zipped")
        for (const Axis& axis : g.axes)
            if (axis.values.size() != g.axes.front().values.size())
                reader.error(fmt::format("{}: zipped axes must have equal lengths ('{}' has {}, '{}' has {})", g.where,
                                         g.axes.front().key, g.axes.front().values.size(), axis.key, axis.values.size()));
    g.along = group["continue_along"].value_or(std::string());
    if (!g.along.empty() && std::none_of(g.axes.begin(), g.axes.end(), [&](const Axis& a) { return a.key == g.along; }))
        reader.error(group.get("continue_along"), "continue_along = '" + g.along + "' is not one of the group's axes");
    // the continuation axis varies fastest, so that a chain's points are consecutive
    if (g.mode == "crossed" && !g.along.empty())
        std::stable_partition(g.axes.begin(), g.axes.end(), [&](const Axis& a) { return a.key != g.along; });
    // start_from = "group/point": every point of this group starts from that earlier point's final
    // state, and runs after it in its task (a protocol switch from one state)
    g.startFrom = group["start_from"].value_or(std::string());
    if (!g.startFrom.empty()) {
        if (std::none_of(plan.points.begin(), plan.points.end(), [&](const CampaignPoint& q) { return q.path() == g.startFrom; }))
            reader.error(group.get("start_from"), "start_from = '" + g.startFrom + "' is not a point of an earlier group");
        else if (!g.along.empty())
            reader.error(group.get("start_from"), "a group has either start_from or continue_along, not both");
    }
    g.set = tierOf(reader, file, group);
    for (auto& o : reader.overridesOf(group.get("set"), g.where + " set")) g.set.push_back(std::move(o));
    g.rules = rulesOf(reader, group, g.axes, g.where);
    if (reader.errorCount() > errorsBefore) return std::nullopt;  // this group cannot expand; the others still do
    return g;
}

// The combinations of axis values: crossed = cartesian product (last axis fastest), zipped = the
// k-th value of each.
std::vector<std::vector<std::size_t>> combinationsOf(const GroupSpec& g) {
    std::vector<std::vector<std::size_t>> combinations;
    if (g.axes.empty()) {
        combinations.push_back({});
    } else if (g.mode == "zipped") {
        for (std::size_t k = 0; k < g.axes.front().values.size(); ++k) combinations.emplace_back(g.axes.size(), k);
    } else {
        std::vector<std::size_t> index(g.axes.size(), 0);
        while (true) {
            combinations.push_back(index);
            std::size_t a = g.axes.size();
            while (a > 0 && ++index[a - 1] == g.axes[a - 1].values.size()) index[--a] = 0;
            if (a == 0) break;
        }
    }
    return combinations;
}

// A point's directory name: its axis values in the file's axis order (whatever the run order), and
// its seed when the group names seeds.
std::string pointName(const GroupSpec& g, const CampaignPoint& point) {
    std::vector<std::pair<std::string, std::string>> named = point.parameters;
    auto line = [&](const std::string& k) {
        return std::find_if(g.axes.begin(), g.axes.end(), [&](const Axis& ax) { return ax.key == k; })->line;
    };
    std::sort(named.begin(), named.end(), [&](const auto& x, const auto& y) { return line(x.first) < line(y.first); });
    std::vector<std::string> parts;
    for (const auto& [key, v] : named) parts.push_back(shortKey(key) + nameText(v));
    if (g.seedsGiven || g.seeds.size() > 1) parts.push_back(fmt::format("seed{}", point.seed));
    std::string name;
    for (const std::string& part : parts) {
        if (!name.empty()) name += '_';
        name += part;
    }
    return name.empty() ? "point" : name;
}

// The points a group expands to, counted before anything is built (a double: a crossed product of
// long axes may be beyond any size).
double pointCountOf(const GroupSpec& g) {
    double combinations = g.axes.empty() ? 1 : g.mode == "zipped" ? static_cast<double>(g.axes.front().values.size()) : 1;
    if (g.mode != "zipped")
        for (const Axis& a : g.axes) combinations *= static_cast<double>(a.values.size());
    return combinations * static_cast<double>(g.seeds.size());
}

void expandGroup(CampaignReader& reader, const GroupSpec& g, const std::vector<std::string>& campaignSet,
                 const std::vector<std::string>& extraOverrides, CampaignPlan& plan) {
    std::size_t sourceTask = 0;
    if (!g.startFrom.empty())
        for (std::size_t t = 0; t < plan.tasks.size(); ++t)
            for (const std::size_t q : plan.tasks[t].points)
                if (plan.points[q].path() == g.startFrom) sourceTask = t;
    const auto combinations = combinationsOf(g);
    for (const std::uint64_t seed : g.seeds)
        for (std::size_t c = 0; c < combinations.size(); ++c) {
            CampaignPoint point;
            point.group = g.name;
            point.seed = seed;
            std::map<std::string, std::string> values;
            for (std::size_t a = 0; a < g.axes.size(); ++a) {
                const std::string& v = g.axes[a].values[combinations[c][a]];
                point.parameters.emplace_back(g.axes[a].key, v);
                values[g.axes[a].key] = v;
            }
            point.name = pointName(g, point);
            point.overrides = campaignSet;
            point.overrides.insert(point.overrides.end(), g.set.begin(), g.set.end());
            for (const auto& [key, v] : point.parameters) point.overrides.push_back(key + "=" + v);
            for (const PointRule& rule : g.rules)
                if (std::all_of(rule.where.begin(), rule.where.end(), [&](const auto& w) { return values[w.first] == w.second; }))
                    point.overrides.insert(point.overrides.end(), rule.set.begin(), rule.set.end());
            point.overrides.push_back(fmt::format("numerics.seed={}", seed));
            // a chain: the points of one combination of the other axes, along the continuation axis
            const bool newChain = g.along.empty() || c == 0 || (g.mode == "crossed" && combinations[c].back() == 0);
            if (!g.along.empty() && !newChain) point.previous = plan.points.back().path();
            if (!g.startFrom.empty()) point.previous = g.startFrom;
            if (!point.previous.empty())
                point.overrides.push_back("scene.initial_configuration=" + point.previous + "/final.config");
            point.overrides.insert(point.overrides.end(), extraOverrides.begin(), extraOverrides.end());
            try {
                point.profile = loadProfile(g.basePath.string(), point.overrides);
            } catch (const ProfileError& e) {
                reader.error(fmt::format("point {}/{} has an invalid profile:\n  {}", g.name, point.name, e.what()));
            }
            if (!g.startFrom.empty()) {
                plan.tasks[sourceTask].points.push_back(plan.points.size());
            } else {
                if (newChain) plan.tasks.push_back({});
                plan.tasks.back().points.push_back(plan.points.size());
            }
            plan.points.push_back(std::move(point));
        }
}

// The plan's identity: point paths and resolved profiles (without their comment lines, which name
// the file they came from), so that a campaign moved elsewhere is the same campaign.
std::string fingerprintOf(const CampaignPlan& plan) {
    std::string identity = plan.name;
    for (const auto& p : plan.points) {
        identity += '\n';
        identity += p.path();
        identity += '\n';
        std::istringstream lines(p.profile.resolvedToml);
        for (std::string line; std::getline(lines, line);)
            if (!line.starts_with("#")) {
                identity += line;
                identity += '\n';
            }
    }
    return fmt::format("{:016x}", fnv1a64(identity.data(), identity.size()));
}

}  // namespace

CampaignPlan loadCampaign(const std::filesystem::path& file, const std::vector<std::string>& extraOverrides) {
    CampaignReader reader(file);
    toml::table root;
    try {
        root = toml::parse_file(file.string());
    } catch (const toml::parse_error& e) {
        throw CampaignError(fmt::format("{}:{}: TOML syntax error: {}", file.string(), e.source().begin.line,
                                        e.description()));
    }
    CampaignPlan plan;
    plan.source = file;
    reader.onlyKeys(root, {"campaign", "group"}, "the campaign file");
    const toml::table* campaign = root["campaign"].as_table();
    if (!campaign) {
        reader.error("no [campaign] table");
        reader.fail();
    }
    reader.onlyKeys(*campaign, {"name", "tier", "set", "observables", "max_points"}, "[campaign]");
    // a campaign's size is checked before it is expanded (a million points hold gigabytes of profiles)
    const double maxPoints = (*campaign)["max_points"].value_or(10000.0);
    if (!(maxPoints >= 1)) reader.error(campaign->get("max_points"), "[campaign] max_points must be a number >= 1");
    plan.name = (*campaign)["name"].value_or(file.stem().string());
    if (const std::string problem = directoryNameProblem(plan.name); !problem.empty())
        reader.error(campaign->get("name") ? campaign->get("name") : campaign,
                     fmt::format("[campaign] name '{}' {} (it names the default --out, runs/<name>)", plan.name, problem));
    if (const toml::array* obs = (*campaign)["observables"].as_array())
        for (const auto& o : *obs) plan.observables.push_back(o.value_or(std::string()));
    std::vector<std::string> campaignSet = tierOf(reader, file, *campaign);
    for (auto& o : reader.overridesOf(campaign->get("set"), "[campaign] set")) campaignSet.push_back(std::move(o));

    const toml::array* groups = root["group"].as_array();
    if (!groups || groups->empty()) reader.error("no [[group]]: a campaign needs at least one group of points");
    std::set<std::string> groupNames;
    for (std::size_t g = 0; groups && g < groups->size(); ++g) {
        const toml::table* group = groups->get(g)->as_table();
        if (!group) continue;
        const std::optional<GroupSpec> spec = parseGroup(reader, file, *group, g, plan);
        const std::string name = (*group)["name"].value_or(fmt::format("group{}", g + 1));
        if (!groupNames.insert(name).second) reader.error(group, "two groups are named '" + name + "'");
        if (spec && static_cast<double>(plan.points.size()) + pointCountOf(*spec) > maxPoints) {
            reader.error(group, fmt::format("{}: {:.4g} points bring the campaign beyond [campaign] max_points = {:.4g} "
                                            "(each point is a run directory and a resolved profile in memory: raise "
                                            "max_points if this is meant)",
                                            spec->where, pointCountOf(*spec), maxPoints));
            continue;
        }
        if (spec) expandGroup(reader, *spec, campaignSet, extraOverrides, plan);
    }
    std::set<std::string> paths;
    for (const auto& p : plan.points) {
        if (!paths.insert(p.path()).second) reader.error("two points share the directory " + p.path());
        if (const std::string problem = directoryNameProblem(p.name); !problem.empty())
            reader.error(fmt::format("point {}: its directory name '{}' {}", p.path(), p.name, problem));
    }
    if (reader.failed()) reader.fail();
    plan.fingerprint = fingerprintOf(plan);
    return plan;
}

}  // namespace dem2d
