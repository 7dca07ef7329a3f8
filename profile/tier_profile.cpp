// Tier files as overrides.
#include "tier_profile.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <utility>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "override_text.hpp"
#include "profile_loader.hpp"

namespace dem2d {

namespace {

const std::set<std::string>& tierKeys() {
    static const std::set<std::string> keys = {"numerics.n_c", "numerics.skin", "numerics.precision", "numerics.kernel",
                                               "contact.kn", "measure.sample_interval"};
    return keys;
}

// The tier file, or a ProfileError naming its line.
toml::table parseTierFile(const std::filesystem::path& tierFile) {
    try {
        return toml::parse_file(tierFile.string());
    } catch (const toml::parse_error& e) {
        throw ProfileError(fmt::format("{}:{}: TOML syntax error: {}", tierFile.string(), e.source().begin.line,
                                       e.description()));
    }
}

}  // namespace

std::vector<std::string> tierOverrides(const std::filesystem::path& tierFile) {
    const toml::table root = parseTierFile(tierFile);
    std::vector<std::pair<int, std::string>> ordered;
    std::string problems;
    for (auto&& [section, table] : root) {
        if (section.str() == "budget") continue;  // what the tier promises, read by tierBudget
        const toml::table* t = table.as_table();
        if (!t) {
            problems += fmt::format("{}:{}: '{}' is not a section\n", tierFile.string(), table.source().begin.line,
                                    section.str());
            continue;
        }
        for (auto&& [key, value] : *t) {
            const std::string name = std::string(section.str()) + "." + std::string(key.str());
            if (!tierKeys().count(name)) {
                std::string allowed;
                for (const auto& k : tierKeys()) allowed += (allowed.empty() ? "" : ", ") + k;
                problems += fmt::format("{}:{}: a tier may not set {} (a tier sets only the numerics: {})\n",
                                        tierFile.string(), value.source().begin.line, name, allowed);
                continue;
            }
            ordered.emplace_back(static_cast<int>(value.source().begin.line), name + "=" + overrideText(value));
        }
    }
    if (!problems.empty()) throw ProfileError(problems.substr(0, problems.size() - 1));
    std::stable_sort(ordered.begin(), ordered.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::string> out;
    for (auto& [line, o] : ordered) out.push_back(std::move(o));
    return out;
}

std::map<std::string, double> tierBudget(const std::filesystem::path& tierFile) {
    const toml::table root = parseTierFile(tierFile);
    std::map<std::string, double> out;
    if (const toml::table* b = root["budget"].as_table())
        for (auto&& [key, value] : *b) {
            const auto v = value.value<double>();
            if (!v || !(*v >= 0))
                throw ProfileError(fmt::format("{}:{}: budget.{} must be a non-negative number", tierFile.string(),
                                               value.source().begin.line, key.str()));
            out[std::string(key.str())] = *v;
        }
    return out;
}

}  // namespace dem2d
