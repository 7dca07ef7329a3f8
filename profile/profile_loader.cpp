// Profile loading: defaults, file and overrides merged as TOML, checked key by key and range by range.
#include "profile_loader.hpp"

#include "scenes/scene_types.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/contact_params.hpp"
#include "io/toml_output.hpp"
#include "calibrated_mu_c.hpp"
#include "profile_budget.hpp"
#include "profile_schema.hpp"
#include "kernels/kernel_table.hpp"
#include "stability_bounds.hpp"

namespace dem2d {

namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1] ? 1 : 0)});
            diagonal = up;
        }
    }
    return row[b.size()];
}

// " (did you mean 'x'?)" for the closest candidate, if close enough.
std::string didYouMean(const std::string& name, const std::vector<std::string>& candidates) {
    std::string best;
    std::size_t bestDistance = std::string::npos;
    for (const auto& c : candidates) {
        const std::size_t d = editDistance(name, c);
        if (d < bestDistance) bestDistance = d, best = c;
    }
    const std::size_t tolerated = std::max<std::size_t>(2, name.size() / 3);
    return bestDistance <= tolerated ? " (did you mean '" + best + "'?)" : "";
}

std::string typeName(toml::node_type t) {
    switch (t) {
        case toml::node_type::string: return "a string";
        case toml::node_type::integer: return "an integer";
        case toml::node_type::floating_point: return "a number";
        case toml::node_type::boolean: return "a boolean";
        case toml::node_type::table: return "a table";
        case toml::node_type::array: return "an array";
        default: return "a date/time";
    }
}

// A value is acceptable if its type is the default's, or an integer where a number is expected.
bool typeCompatible(toml::node_type wanted, toml::node_type given) {
    return wanted == given || (wanted == toml::node_type::floating_point && given == toml::node_type::integer);
}

// A value as a user would type it: shortest round-trip decimals, quoted strings.
std::string formatValue(toml::node_view<toml::node> node) {
    if (node.is_floating_point()) return fmt::format("{}", *node.value<double>());
    if (node.is_integer()) return fmt::format("{}", *node.value<std::int64_t>());
    if (node.is_string()) return "'" + *node.value<std::string>() + "'";
    std::ostringstream os;
    os << node;
    return os.str();
}

std::string where(const std::string& file, const toml::source_region& region) {
    return file + ":" + std::to_string(region.begin.line);
}

// Keys that profiles once had. A profile for a new run that sets one is refused by name with what
// replaced it; the profile.toml of a finished run (dem2d analyze) or a checkpoint's profile ignores it.
struct RetiredKey {
    const char* key;
    const char* replacement;
};
constexpr RetiredKey c_retiredKeys[] = {
    {"lees_edwards.height_servo_rate",
     "retired at 23b94f2 (issue 21): the height servo's response time is lees_edwards.servo_response (contact times), "
     "its largest rate lees_edwards.servo_max_rate (shear rates)"},
    {"lees_edwards.height_servo_interval",
     "retired at 23b94f2 (issue 21): the height servo reads sigma_zz at every step, from the step's own sums"},
};

const RetiredKey* retiredKey(const std::string& dotted) {
    for (const RetiredKey& r : c_retiredKeys)
        if (dotted == r.key) return &r;
    return nullptr;
}

class ProfileBuilder {
public:
    ProfileBuilder(std::string sourceName, ProfileReading reading) : source_(std::move(sourceName)), reading_(reading) {
        defaults_ = profileDefaults();
        resolved_ = defaults_;
        for (auto&& [section, table] : defaults_)
            for (auto&& [key, value] : *table.as_table()) location_[std::string(section.str()) + "." + std::string(key.str())] = "defaults";
    }

    void mergeFile(const std::string& text) {
        toml::table user;
        try {
            user = toml::parse(std::string_view(text), std::string_view(source_));
        } catch (const toml::parse_error& e) {
            throw ProfileError(where(source_, e.source()) + ": TOML syntax error: " + std::string(e.description()));
        }
        for (auto&& [section, node] : user) {
            const std::string sectionName(section.str());
            const toml::table* defaultSection = defaults_[sectionName].as_table();
            if (!defaultSection) {
                error(where(source_, section.source()), "unknown section [" + sectionName + "]" +
                                                            didYouMean(sectionName, sectionNames()));
                continue;
            }
            if (!node.is_table()) {
                error(where(source_, section.source()), "'" + sectionName + "' must be a table [" + sectionName + "]");
                continue;
            }
            for (auto&& [key, value] : *node.as_table())
                assign(sectionName, std::string(key.str()), value, where(source_, key.source()));
        }
    }

    void applyOverride(const std::string& assignment) {
        const auto eq = assignment.find('=');
        const std::string loc = "--set " + assignment;
        const auto dot = assignment.find('.');
        if (eq == std::string::npos || dot == std::string::npos || dot > eq) {
            error(loc, "expected section.key=value");
            return;
        }
        const std::string section = assignment.substr(0, dot);
        const std::string key = assignment.substr(dot + 1, eq - dot - 1);
        const std::string valueText = assignment.substr(eq + 1);
        if (!defaults_[section].as_table()) {
            error(loc, "unknown section [" + section + "]" + didYouMean(section, sectionNames()));
            return;
        }
        toml::table parsed;
        try {
            parsed = toml::parse(std::string_view("value = " + valueText));
        } catch (const toml::parse_error&) {
            // not TOML: take it as a bare string (paths, names)
            parsed.insert_or_assign("value", valueText);
        }
        assign(section, key, *parsed.get("value"), loc);
    }

    void error(const std::string& loc, const std::string& message) { errors_.push_back(loc + ": " + message); }

    void throwIfErrors() const {
        if (errors_.empty()) return;
        std::string all;
        for (const auto& e : errors_) all += e + "\n";
        all.pop_back();
        throw ProfileError(all);
    }

    bool hasErrors() const { return !errors_.empty(); }
    // A value the loader derived (a calibrated constant), written into the resolved profile.
    void setResolved(const std::string& section, const std::string& key, double value) {
        resolved_[section].as_table()->insert_or_assign(key, value);
    }
    ProfileReading reading() const { return reading_; }
    const std::string& location(const std::string& key) const { return location_.at(key); }
    const toml::table& resolved() const { return resolved_; }


    // Records a range violation of key unless ok.
    void require(bool ok, const std::string& key, const std::string& rule) {
        if (ok) return;
        error(location(key), key + " = " + formatValue(resolved_.at_path(key)) + ": " + rule);
    }

private:
    std::vector<std::string> sectionNames() const {
        std::vector<std::string> names;
        for (auto&& [s, t] : defaults_) names.emplace_back(s.str());
        return names;
    }

    void assign(const std::string& section, const std::string& key, const toml::node& value, const std::string& loc) {
        const toml::table& defaultSection = *defaults_[section].as_table();
        const toml::node* wanted = defaultSection.get(key);
        if (const RetiredKey* retired = wanted ? nullptr : retiredKey(section + "." + key)) {
            if (reading_ == ProfileReading::NewRun) error(loc, section + "." + key + " was " + retired->replacement);
            return;
        }
        if (!wanted) {
            std::vector<std::string> keys;
            for (auto&& [k, v] : defaultSection) keys.emplace_back(k.str());
            error(loc, "unknown key '" + section + "." + key + "'" + didYouMean(key, keys));
            return;
        }
        if (!typeCompatible(wanted->type(), value.type())) {
            error(loc, section + "." + key + " must be " + typeName(wanted->type()) + ", not " + typeName(value.type()));
            return;
        }
        if (value.is_floating_point() && !std::isfinite(*value.value<double>())) {
            error(loc, fmt::format("{}.{} = {}: must be a finite number", section, key, *value.value<double>()));
            return;
        }
        auto& target = *resolved_[section].as_table();
        if (wanted->type() == toml::node_type::floating_point)
            target.insert_or_assign(key, *value.value<double>());
        else
            target.insert_or_assign(key, value);
        location_[section + "." + key] = loc;
    }

    std::string source_;
    ProfileReading reading_;
    toml::table defaults_, resolved_;
    std::map<std::string, std::string> location_;
    std::vector<std::string> errors_;
};

// Fills each member from the resolved table, checking a number against its declared range and an
// enumerated text against its names (the schema's visit, profile_schema.hpp).
class ResolvedReader {
public:
    explicit ResolvedReader(ProfileBuilder& b) : b_(b) {}
    void section(std::string_view name) { section_ = name; }

    template <class T>
    void operator()(T& member, std::type_identity_t<T>, const FieldSpec& spec) {
        const std::string key = section_ + "." + std::string(spec.key);
        const auto node = b_.resolved().at_path(key);
        if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
            member = *node.value<T>();
        } else if constexpr (std::is_enum_v<T>) {
            const std::string text = *node.value<std::string>();
            const auto names = enumNames(T{});
            const auto it = std::find(names.begin(), names.end(), text);
            b_.require(it != names.end(), key, "must be one of: " + fmt::format("{}", fmt::join(names, ", ")));
            member = static_cast<T>(it == names.end() ? 0 : it - names.begin());
        } else {
            const double value = *node.value<double>();  // a wrongly typed value was refused, and the default kept
            const FieldRange range = parseFieldRange(spec.range);
            b_.require(range.contains(value), key, "must be in " + range.text);
            if constexpr (std::is_floating_point_v<T>) member = value;
            else member = range.contains(value) ? static_cast<T>(*node.value<std::int64_t>()) : T{};
        }
    }

private:
    ProfileBuilder& b_;
    std::string section_;
};

RunProfile toProfile(ProfileBuilder& b) {
    RunProfile p;
    ResolvedReader reader(b);
    visitProfile(reader, p);
    return p;
}

// The rules that involve more than one key, or a name.
void validate(ProfileBuilder& b, const RunProfile& p) {
    const auto& s = p.scene;
    const SceneType* type = findSceneType(s.type);
    b.require(type != nullptr, "scene.type", "unknown scene (available: " + sceneTypeNames() + ")");
    const bool walled = type && type->walls;
    b.require(s.diameterMax >= s.diameterMin, "scene.diameter_max", "must be at least scene.diameter_min");
    if (!walled && s.initialConfiguration.empty() && s.lx > 0 && s.lz > 0 && s.diameterMin > 0) {
        // random insertion jams near packing fraction 0.55: ask for at most 0.5
        const double dMin = s.diameterMin, dMax = std::max(s.diameterMax, dMin);
        const double meanSquare = (dMax * dMax + dMax * dMin + dMin * dMin) / 3;
        const double fraction = static_cast<double>(s.grains) * M_PI / 4 * meanSquare / (s.lx * s.lz);
        b.require(fraction <= 0.5, "scene.grains",
                  "more grains than fit the box: initial packing fraction " + std::to_string(fraction) +
                      " exceeds 0.5, the limit of random insertion (enlarge scene.lx / scene.lz)");
        const double cutoff = 2 * (dMax + p.numerics.skin);
        b.require(s.lx >= cutoff, "scene.lx", "box period must be at least twice (diameter_max + skin)");
        b.require(s.lz >= cutoff, "scene.lz", "box period must be at least twice (diameter_max + skin)");
    }


    const auto& c = p.contact;
    b.require(!(c.friction > 0 && !(c.ktOverKn > 0)), "contact.kt_over_kn",
              "must be positive when contact.friction > 0 (the tangential spring carries friction)");

    const auto& n = p.numerics;
    try {
        const Precision precision = precisionByName(n.precision);
        if (n.kernel == "reference" || n.kernel == "simd") {
            selectKernel(backendByName(n.kernel), c.friction > 0 ? Friction::Coulomb : Friction::Off, precision, c.law);
        } else {
            const ContactKernel& k = kernelByName(n.kernel);
            b.require(runsHere(k), "numerics.kernel", "this CPU cannot run it");
            b.require((k.friction == Friction::Coulomb) == (c.friction > 0), "numerics.kernel",
                      "its friction axis does not match contact.friction");
            b.require(k.law == c.law, "numerics.kernel", "its law does not match contact.law");
            b.require(k.precision == precision, "numerics.kernel",
                      "its precision is " + std::string(precisionName(k.precision)) + " but numerics.precision is " +
                          n.precision);
        }
    } catch (const std::invalid_argument& e) {
        b.require(false, std::string(e.what()).find("precision") != std::string::npos ? "numerics.precision"
                                                                                       : "numerics.kernel",
                  e.what());
    }
    const auto& sc = p.shearCell;
    if (type && type->walls && !type->band)
        b.require(sc.hM == 0, "shear_cell.h_m",
                  "a shear cell has no band: set scene.type = 'microrheometer' for the band of half width H_m");
    if (type && type->band) b.require(sc.hM > 0, "shear_cell.h_m", "the micro-rheometer's band needs H_m > 0");
    b.require(sc.lineWidth > 0 && (sc.hM == 0 || sc.lineWidth < sc.hM), "shear_cell.line_width",
              "must be positive and narrower than shear_cell.h_m");
    b.require(sc.insertFraction > 0 && sc.insertFraction <= 0.5, "shear_cell.insert_fraction",
              "must be in (0, 0.5] (random insertion jams near 0.55)");
    b.require(sc.yieldBand < sc.yieldBulk * 10 && sc.yieldBand > -10, "shear_cell.yield_band", "must be in (-10, 10 Y_b)");
    if (walled)
        b.require(sc.lx >= 2 * (s.diameterMax + p.numerics.skin), "shear_cell.lx",
                  "cell period must be at least twice (diameter_max + skin)");
    const auto& m = p.measure;
    if (m.adaptive()) {
        b.require(m.maxDuration >= m.duration && m.maxDuration > 0, "measure.max_duration",
                  "must be at least measure.duration when measure.target_observable is set");
        b.require(m.duration > 0, "measure.duration", "must be positive for an adaptive run (the first window)");
    }
    b.require(!p.output.directory.empty(), "output.directory", "must not be empty");

    // the time-step bound depends on a valid contact law
    if (c.kn > 0 && c.restitution > 0 && c.restitution <= 1 && c.friction >= 0 && c.ktOverKn >= 0 &&
        s.grainMass > 0 && c.tangentialDampingRatio >= 0 && !(c.friction > 0 && !(c.ktOverKn > 0))) {
        const ContactParams params = deriveContactParams(c, s.grainMass);
        const bool finiteTimes = std::isfinite(params.collisionTime) && params.collisionTime > 0 &&
                                 std::isfinite(params.criticalTimeStep) && params.criticalTimeStep > 0;
        b.require(finiteTimes, "scene.grain_mass",
                  fmt::format("{:.6g} with contact.k_n = {:.6g} gives a contact time that is not a positive finite number",
                              s.grainMass, c.kn));
        if (!finiteTimes) return;
        const double minimum = minimumStepsPerCollision(params);
        b.require(n.stepsPerCollision >= minimum, "numerics.n_c",
                  fmt::format("below the stability bound n_c >= {:.6g}", minimum) +
                      " for these contact parameters (half the velocity-Verlet critical step)");
    }
}

// shear_cell.mu_c = 0: the committed calibration's, written into the resolved profile so that the run's
// profile.toml records the number; a shear cell without one is refused (Y would mean nothing)
void resolveMuC(ProfileBuilder& b, RunProfile& p) {
    if (p.shearCell.muC != 0) return;
    const SceneType* type = findSceneType(p.scene.type);
    const std::optional<CalibratedMuC> calibrated = calibratedMuC(p);
    if (!calibrated) {
        b.require(!(type && type->walls), "shear_cell.mu_c",
                  fmt::format("the committed calibration (profiles/calibration/mu_c.toml) has no mu_c for contact.law = {}, "
                              "friction = {} and diameters {} to {}: set shear_cell.mu_c to the calibrated value (the "
                              "cell's Y is defined by it)",
                              p.contact.law == ContactLaw::Hertz ? "hertz" : "hooke", p.contact.friction,
                              p.scene.diameterMin, p.scene.diameterMax));
        return;  // a periodic scene: its profiles' Y column stays empty (NaN)
    }
    p.shearCell.muC = calibrated->muC;
    b.setResolved("shear_cell", "mu_c", calibrated->muC);
    if (type && type->walls && !calibrated->differences.empty())
        p.warnings.push_back(fmt::format("shear_cell.mu_c = {} is the committed calibration's at {}: Y carries the "
                                         "difference (set shear_cell.mu_c to a value calibrated at these settings)",
                                         calibrated->muC, calibrated->differences));
    if (type && type->walls)
        p.notes.push_back(fmt::format("shear_cell.mu_c = {} +- {} from the committed calibration ({}): Y is measured "
                                      "against it",
                                      calibrated->muC, calibrated->error, calibrated->source));
}

}  // namespace

RunProfile loadProfileFromString(const std::string& text, const std::string& sourceName,
                                 const std::vector<std::string>& overrides, ProfileReading reading) {
    ProfileBuilder builder(sourceName, reading);
    builder.mergeFile(text);
    for (const auto& o : overrides) builder.applyOverride(o);
    // every problem at once: keys refused while merging keep their defaults, so the checks of
    // values below still see a complete profile
    RunProfile profile = toProfile(builder);
    validate(builder, profile);
    // what it asks of the machine, once it is otherwise valid (a finished run's profile is not judged)
    if (!builder.hasErrors()) resolveMuC(builder, profile);
    std::vector<std::string> budgetWarnings;
    if (!builder.hasErrors() && reading == ProfileReading::NewRun)
        for (const BudgetProblem& problem : budgetProblems(profile, estimateBudget(profile))) {
            if (problem.warning) budgetWarnings.push_back(problem.key + ": " + problem.message);
            else builder.require(false, problem.key, problem.message);
        }
    builder.throwIfErrors();
    for (std::vector<std::string>* more : {&budgetWarnings}) profile.warnings.insert(profile.warnings.end(), more->begin(), more->end());
    const std::vector<std::string> stability = stabilityWarnings(profile);
    profile.warnings.insert(profile.warnings.begin(), stability.begin(), stability.end());
    profile.resolvedToml = formatResolvedProfile(builder.resolved(), "resolved dem2d profile (from " + sourceName +
                                                                          ", all defaults filled in)");
    profile.source = sourceName;
    return profile;
}

RunProfile loadProfile(const std::string& path, const std::vector<std::string>& overrides, ProfileReading reading) {
    std::ifstream in(path);
    if (!in) throw ProfileError(path + ": cannot open the profile");
    std::stringstream text;
    text << in.rdbuf();
    return loadProfileFromString(text.str(), path, overrides, reading);
}

}  // namespace dem2d
