// Looking up the built-in calibration table.
#include "calibrated_mu_c.hpp"

#include <stdexcept>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

namespace dem2d {

namespace {

struct Entry {
    std::string law;
    double friction, kn, ktOverKn, restitution, tangentialDamping, diameterMin, diameterMax;
    CalibratedMuC value;
};

const std::vector<Entry>& entries() {
    static const std::vector<Entry> table = [] {
        std::vector<Entry> out;
        const toml::table t = toml::parse(std::string_view(calibrationTableText()), std::string_view("profiles/calibration/mu_c.toml"));
        const toml::array* list = t["mu_c"].as_array();
        if (!list) throw std::logic_error("profiles/calibration/mu_c.toml: no [[mu_c]] entries");
        for (const toml::node& node : *list) {
            const toml::table& e = *node.as_table();
            auto number = [&](const char* key) {
                const auto v = e[key].value<double>();
                if (!v) throw std::logic_error(std::string("profiles/calibration/mu_c.toml: an entry without ") + key);
                return *v;
            };
            out.push_back({e["law"].value_or(std::string()), number("friction"), number("kn"), number("kt_over_kn"),
                           number("restitution"), number("tangential_damping_ratio"), number("diameter_min"),
                           number("diameter_max"),
                           {number("mu_c"), number("mu_c_err"), e["source"].value_or(std::string()), std::string()}});
        }
        return out;
    }();
    return table;
}

}  // namespace

std::optional<CalibratedMuC> calibratedMuC(const RunProfile& p) {
    const ContactSettings& c = p.contact;
    const std::string law = c.law == ContactLaw::Hertz ? "hertz" : "hooke";
    for (const Entry& e : entries()) {
        if (e.law != law || e.friction != c.friction || e.diameterMin != p.scene.diameterMin ||
            e.diameterMax != p.scene.diameterMax)
            continue;
        CalibratedMuC found = e.value;
        std::vector<std::string> differ;
        auto compare = [&](const char* key, double calibrated, double profile) {
            if (calibrated != profile) differ.push_back(fmt::format("{} = {} (this profile: {})", key, calibrated, profile));
        };
        // kn is in units of the scene's pressure: the entries were measured at scene.pressure = 1
        compare("kn / scene.pressure", e.kn, c.kn / p.scene.pressure);
        compare("kt_over_kn", e.ktOverKn, c.ktOverKn);
        compare("restitution", e.restitution, c.restitution);
        compare("tangential_damping_ratio", e.tangentialDamping, c.tangentialDampingRatio);
        found.differences = fmt::format("{}", fmt::join(differ, ", "));
        return found;
    }
    return std::nullopt;
}

}  // namespace dem2d
