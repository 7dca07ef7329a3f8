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
#include "key_ranges.hpp"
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
        defaults_ = toml::parse(std::string_view(defaultProfileText()), std::string_view("defaults.toml"));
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

    const std::string& location(const std::string& key) const { return location_.at(key); }
    const toml::table& resolved() const { return resolved_; }

    double number(const std::string& key) const { return *resolved_.at_path(key).value<double>(); }
    std::int64_t integer(const std::string& key) const { return *resolved_.at_path(key).value<std::int64_t>(); }
    std::string text(const std::string& key) const { return *resolved_.at_path(key).value<std::string>(); }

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

RunProfile toProfile(ProfileBuilder& b) {
    RunProfile p;
    p.scene.type = b.text("scene.type");
    p.scene.grains = b.integer("scene.grains");
    p.scene.lx = b.number("scene.lx");
    p.scene.lz = b.number("scene.lz");
    p.scene.diameterMin = b.number("scene.diameter_min");
    p.scene.diameterMax = b.number("scene.diameter_max");
    p.scene.grainMass = b.number("scene.grain_mass");
    p.scene.pressure = b.number("scene.pressure");
    p.scene.initialConfiguration = b.text("scene.initial_configuration");
    p.preparation.maxStrainRate = b.number("preparation.max_strain_rate");
    p.preparation.pressureTolerance = b.number("preparation.pressure_tolerance");
    p.preparation.kineticEnergyPerGrain = b.number("preparation.kinetic_energy_per_grain");
    p.preparation.maxTime = b.number("preparation.max_time");
    p.contact.kn = b.number("contact.kn");
    p.contact.ktOverKn = b.number("contact.kt_over_kn");
    p.contact.restitution = b.number("contact.restitution");
    p.contact.friction = b.number("contact.friction");
    p.contact.tangentialDampingRatio = b.number("contact.tangential_damping_ratio");
    p.numerics.stepsPerCollision = b.number("numerics.n_c");
    p.numerics.skin = b.number("numerics.skin");
    p.numerics.kernel = b.text("numerics.kernel");
    p.numerics.precision = b.text("numerics.precision");
    p.numerics.seed = static_cast<std::uint64_t>(b.integer("numerics.seed"));
    p.numerics.parallelMinGrains = b.integer("numerics.parallel_min_grains");
    auto& sc = p.shearCell;
    sc.lx = b.number("shear_cell.lx");
    sc.layerThickness = b.number("shear_cell.layer_thickness");
    sc.hB = b.number("shear_cell.h_b");
    sc.hM = b.number("shear_cell.h_m");
    sc.lineWidth = b.number("shear_cell.line_width");
    sc.fillFraction = b.number("shear_cell.fill_fraction");
    sc.insertFraction = b.number("shear_cell.insert_fraction");
    sc.drive = b.text("shear_cell.drive") == "stress" ? ShearDrive::Stress : ShearDrive::Velocity;
    sc.wallSpeed = b.number("shear_cell.wall_speed");
    sc.shearStress = b.number("shear_cell.shear_stress");
    sc.wallMass = b.number("shear_cell.wall_mass");
    sc.wallDamping = b.number("shear_cell.wall_damping");
    sc.yieldBulk = b.number("shear_cell.yield_bulk");
    sc.yieldBand = b.number("shear_cell.yield_band");
    sc.muC = b.number("shear_cell.mu_c");
    sc.controllerTime = b.number("shear_cell.controller_time");
    sc.measurementControllerTime = b.number("shear_cell.measurement_controller_time");
    p.leesEdwards.inertialNumber = b.number("lees_edwards.inertial_number");
    p.leesEdwards.servoResponse = b.number("lees_edwards.servo_response");
    p.leesEdwards.servoMaxRate = b.number("lees_edwards.servo_max_rate");
    p.measure.transient = b.number("measure.transient");
    p.measure.duration = b.number("measure.duration");
    p.measure.sampleInterval = b.integer("measure.sample_interval");
    p.measure.slabWidth = b.number("measure.slab_width");
    p.measure.blocks = b.integer("measure.blocks");
    p.measure.targetObservable = b.text("measure.target_observable");
    p.measure.targetRelativeError = b.number("measure.target_relative_error");
    p.measure.minStrain = b.number("measure.min_strain");
    p.measure.maxDuration = b.number("measure.max_duration");
    p.measure.setPointTolerance = b.number("measure.set_point_tolerance");
    p.guards.maxOverlapFraction = b.number("guards.max_overlap_fraction");
    p.guards.maxKineticEnergyPerGrain = b.number("guards.max_kinetic_energy_per_grain");
    p.guardInterval = b.integer("guards.check_interval");
    p.output.directory = b.text("output.directory");
    p.output.thermoInterval = b.integer("output.thermo_interval");
    p.output.snapshotInterval = b.integer("output.snapshot_interval");
    p.output.checkpointInterval = b.integer("output.checkpoint_interval");
    p.output.lammpsData = *b.resolved().at_path("output.lammps_data").value<bool>();
    p.output.plots = *b.resolved().at_path("output.plots").value<bool>();
    return p;
}

// Every number within the range its line of profiles/defaults.toml states.
void validateRanges(ProfileBuilder& b) {
    for (const auto& [key, range] : profileKeyRanges()) {
        const auto node = b.resolved().at_path(key);
        const std::optional<double> v = node.value<double>();
        if (!v) continue;  // a wrongly typed value was refused, and the default kept
        b.require(range.contains(*v), key, "must be in " + range.text + " (profiles/defaults.toml)");
    }
}

// The rules that involve more than one key, or a name.
void validate(ProfileBuilder& b, const RunProfile& p) {
    validateRanges(b);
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
            selectKernel(backendByName(n.kernel), c.friction > 0 ? Friction::Coulomb : Friction::Off, precision);
        } else {
            const ContactKernel& k = kernelByName(n.kernel);
            b.require(runsHere(k), "numerics.kernel", "this CPU cannot run it");
            b.require((k.friction == Friction::Coulomb) == (c.friction > 0), "numerics.kernel",
                      "its friction axis does not match contact.friction");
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
    const std::string drive = b.text("shear_cell.drive");
    b.require(drive == "velocity" || drive == "stress", "shear_cell.drive", "must be 'velocity' or 'stress'");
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
        const int minimum = minimumStepsPerCollision(params);
        b.require(n.stepsPerCollision >= minimum, "numerics.n_c",
                  "below the stability bound n_c >= " + std::to_string(minimum) +
                      " for these contact parameters (half the velocity-Verlet critical step)");
    }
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
    builder.throwIfErrors();
    profile.warnings = stabilityWarnings(profile);
    profile.resolvedToml = formatToml(builder.resolved(), "resolved dem2d profile (from " + sourceName +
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
