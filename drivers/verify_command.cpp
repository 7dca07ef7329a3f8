// dem2d verify: the reference kernel, the profile's kernel on 1 and T threads, and a resumed run,
// stepped in lockstep from one prepared state and compared field by field at every step.
#include "verify_command.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <memory>
#include <thread>

#include <fmt/format.h>
#include <omp.h>
#include <toml++/toml.h>

#include "analysis/blocking_analysis.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/csv_table.hpp"
#include "io/simulation_checkpoint.hpp"
#include "io/toml_output.hpp"
#include "profile/profile_loader.hpp"
#include "scenes/scene.hpp"
#include "profile/tier_profile.hpp"
#include "version.hpp"

namespace dem2d {

namespace fs = std::filesystem;

bool ObservableComparison::withinBudget() const { return std::abs(selected - reference) <= budget; }

int VerifyReport::exitCode() const {
    const bool bitwiseFailed = std::any_of(checks.begin(), checks.end(), [](const VerifyCheck& c) { return !c.passed(); });
    return bitwiseFailed || goldenMismatch.found ? 4 : 0;
}

namespace {

// One run of the verification: its profile (kernel, threads), scene and simulation.
struct Variant {
    std::string label;
    int threads = 1;
    RunProfile profile;
    std::unique_ptr<Scene> scene;
    std::unique_ptr<Simulation> sim;
    Measurements measured;
    Operations operations;  // the scene's (its controller acting, as in a transient) and the sampling
};

// The per-grain fields compared, by name; omega and torque read 0 for a store without spins.
using FieldReaderFn = double (*)(const ParticleStore&, std::size_t);
const std::vector<std::pair<const char*, FieldReaderFn>>& grainFields() {
    static const std::vector<std::pair<const char*, FieldReaderFn>> fields{
        {"x", [](const ParticleStore& s, std::size_t k) { return s.x[k]; }},
        {"z", [](const ParticleStore& s, std::size_t k) { return s.z[k]; }},
        {"vx", [](const ParticleStore& s, std::size_t k) { return s.vx[k]; }},
        {"vz", [](const ParticleStore& s, std::size_t k) { return s.vz[k]; }},
        {"omega", [](const ParticleStore& s, std::size_t k) { return s.spinOf(k); }},
        {"fx", [](const ParticleStore& s, std::size_t k) { return s.fx[k]; }},
        {"fz", [](const ParticleStore& s, std::size_t k) { return s.fz[k]; }},
        {"torque", [](const ParticleStore& s, std::size_t k) { return s.torqueOf(k); }}};
    return fields;
}

// The state a run of the profile starts from (generated and prepared, or from its starting state),
// the scene begun: as a checkpoint payload, so that every variant restores the same bits.
FieldWriter preparedState(const RunProfile& profile, std::unique_ptr<Scene>& scene) {
    scene = makeScene(profile);
    std::unique_ptr<Simulation> sim;
    if (!profile.scene.initialConfiguration.empty()) {
        sim = scene->fromState(readStartingState(profile.scene.initialConfiguration));
    } else {
        Random random(profile.numerics.seed);
        sim = scene->generate(random);
        scene->prepare(*sim, {});
    }
    scene->begin(*sim);
    FieldWriter w;
    writeSimulationFields(w, *sim);
    scene->save(w);
    return w;
}

// The steps verify compares are a transient's that never ends: the controllers act throughout.
constexpr std::uint64_t c_endlessTransient = std::numeric_limits<std::uint64_t>::max();

void addOperations(Variant& v) {
    v.scene->addOperations(v.operations, *v.sim, RunPhases{&c_endlessTransient, &c_endlessTransient});
    v.operations.add({"sample", StepPoint::After, Trigger::every(static_cast<std::uint64_t>(v.profile.measure.sampleInterval)),
                      [&v](std::uint64_t) { v.scene->sample(*v.sim, v.measured); }});
}

void restore(Variant& v, const std::vector<char>& payload, const VerifyOptions& o, bool selected) {
    const ContactParams contact = deriveContactParams(v.profile.contact, v.profile.scene.grainMass);
    StepSettings settings = stepSettingsOf(v.profile, contact);
    if (selected && o.kernel) settings.kernel = o.kernel;
    if (v.threads > 1) settings.parallelMinGrains = 0;  // the thread team, whatever the size
    FieldReader r(payload, "verify");
    v.scene = makeScene(v.profile);
    v.sim = std::make_unique<Simulation>(readSimulationFields(r, contact, settings));
    v.scene->load(r, *v.sim);
    v.measured.blocks = static_cast<std::size_t>(v.profile.measure.blocks);
    v.measured.sampleTime = static_cast<double>(v.profile.measure.sampleInterval) * v.sim->dt();
    v.operations = Operations{};  // the new scene's and simulation's
    addOperations(v);
}

void advance(Variant& v) {
    omp_set_num_threads(v.threads);
    v.operations.step(*v.sim);
}

// The first field of the first grain (by id) that differs, then the springs (by ids).
FieldDifference firstDifference(const Simulation& a, const Simulation& b) {
    FieldDifference d;
    const ParticleStore& sa = a.store();
    const ParticleStore& sb = b.store();
    for (std::uint32_t id = 0; id < sa.size(); ++id) {
        const std::size_t ka = sa.indexOfId(id), kb = sb.indexOfId(id);
        for (const auto& [name, read] : grainFields()) {
            const double x = read(sa, ka), y = read(sb, kb);
            if (x != y && !(std::isnan(x) && std::isnan(y))) return {true, a.steps(), id, name, x, y};
        }
    }
    auto springs = [](const Simulation& s) {
        std::vector<ContactRecord> h = s.neighborList().history(s.store());
        std::sort(h.begin(), h.end(), [](const auto& p, const auto& q) {
            return std::pair{p.idLow, p.idHigh} < std::pair{q.idLow, q.idHigh};
        });
        return h;
    };
    const auto ha = springs(a), hb = springs(b);
    for (std::size_t k = 0; k < std::max(ha.size(), hb.size()); ++k) {
        if (k >= ha.size() || k >= hb.size())
            return {true, a.steps(), (k < ha.size() ? ha : hb)[k].idLow, "spring (a contact only one run has)",
                    k < ha.size() ? ha[k].xi : 0.0, k < hb.size() ? hb[k].xi : 0.0};
        if (ha[k].idLow != hb[k].idLow || ha[k].idHigh != hb[k].idHigh)
            return {true, a.steps(), std::min(ha[k].idLow, hb[k].idLow), "spring (different contacts)", ha[k].xi, hb[k].xi};
        if (ha[k].xi != hb[k].xi) return {true, a.steps(), ha[k].idLow, "spring", ha[k].xi, hb[k].xi};
    }
    return d;
}

// Per field: max over grains |b - a| / max over grains |a| (0 where both are 0).
std::vector<double> relativeDeviation(const Simulation& a, const Simulation& b) {
    std::vector<double> out;
    const ParticleStore& sa = a.store();
    const ParticleStore& sb = b.store();
    for (const auto& [name, read] : grainFields()) {
        double worst = 0, scale = 0;
        for (std::uint32_t id = 0; id < sa.size(); ++id) {
            const double x = read(sa, sa.indexOfId(id)), y = read(sb, sb.indexOfId(id));
            worst = std::max(worst, std::abs(y - x));
            scale = std::max(scale, std::abs(x));
        }
        out.push_back(scale > 0 ? worst / scale : 0.0);
    }
    return out;
}

// The exponential growth rate of a deviation: least squares of ln(deviation) against time over
// the steps where it lies between 1e-14 and 1e-2 (above round-off, below saturation).
double growthRate(const std::vector<std::vector<double>>& deviation, std::size_t field, double dt) {
    double n = 0, st = 0, sy = 0, stt = 0, sty = 0;
    for (std::size_t k = 0; k < deviation.size(); ++k) {
        const double d = deviation[k][field];
        if (!(d > 1e-14 && d < 1e-2)) continue;
        const double t = static_cast<double>(k + 1) * dt, y = std::log(d);
        n += 1, st += t, sy += y, stt += t * t, sty += t * y;
    }
    const double variance = stt - st * st / std::max(n, 1.0);
    return n >= 3 && variance > 0 ? (sty - st * sy / n) / variance : std::nan("");
}

// The fingerprint of a state: a 64-bit FNV-1a hash of each field (grains by id), and a few values.
struct Fingerprint {
    std::uint64_t step = 0;
    std::map<std::string, std::string> hashes;
    double x0 = 0, vx0 = 0, kinetic = 0;
};

Fingerprint fingerprintOf(const Simulation& sim) {
    Fingerprint f;
    f.step = sim.steps();
    const ParticleStore& s = sim.store();
    for (const auto& [name, read] : grainFields()) {
        std::uint64_t h = 1469598103934665603ull;
        for (std::uint32_t id = 0; id < s.size(); ++id) {
            const double v = read(s, s.indexOfId(id));
            const auto* bytes = reinterpret_cast<const unsigned char*>(&v);
            for (std::size_t b = 0; b < sizeof v; ++b) h = (h ^ bytes[b]) * 1099511628211ull;
        }
        f.hashes[name] = fmt::format("{:016x}", h);
    }
    const std::size_t k0 = s.indexOfId(0);
    f.x0 = s.x[k0], f.vx0 = s.vx[k0];
    for (std::size_t k = 0; k < s.size(); ++k)
        if (s.invMass[k] > 0) f.kinetic += 0.5 * (s.vx[k] * s.vx[k] + s.vz[k] * s.vz[k]) / s.invMass[k];
    return f;
}

std::string goldenText(const std::vector<Fingerprint>& prints, const VerifyReport& r) {
    toml::table t;
    t.insert("dem2d", std::string(c_version) + " (" + c_gitHash + ")");
    t.insert("profile", r.profile);
    t.insert("kernel", r.kernel);
    t.insert("grains", static_cast<std::int64_t>(r.grains));
    // one array per quantity, the k-th entries of all of them the k-th fingerprint
    toml::table f;
    toml::array steps, x0, vx0, kinetic;
    std::map<std::string, toml::array> hashes;
    for (const Fingerprint& p : prints) {
        steps.push_back(static_cast<std::int64_t>(p.step));
        x0.push_back(p.x0), vx0.push_back(p.vx0), kinetic.push_back(p.kinetic);
        for (const auto& [name, hash] : p.hashes) hashes[name].push_back(hash);
    }
    f.insert("step", std::move(steps));
    for (auto& [name, a] : hashes) f.insert("hash_" + name, std::move(a));
    f.insert("x_of_grain_0", std::move(x0));
    f.insert("vx_of_grain_0", std::move(vx0));
    f.insert("kinetic_energy", std::move(kinetic));
    t.insert("fingerprint", std::move(f));
    // the scene's observables over the run (mean, blocking error): what "the same statistics" is judged on
    toml::table observables;
    for (const ObservableComparison& c : r.observables) observables.insert(c.name, toml::array{c.selected, c.selectedError});
    t.insert("observables", std::move(observables));
    return formatToml(t, "dem2d verify fingerprint: per-field FNV-1a hashes of the grains (by id) every few steps; "
                         "dem2d verify --against FILE compares a run with it");
}

// An observable's (mean, error) in a fingerprint file, when it has one.
std::optional<std::pair<double, double>> theirObservable(const toml::table& t, const std::string& name) {
    const toml::array* their = t["observables"][name].as_array();
    if (!their || their->size() != 2) return std::nullopt;
    return std::pair{their->get(0)->value_or(std::nan("")), their->get(1)->value_or(std::nan(""))};
}

// Compares this run's fingerprints with a file's: the first step whose hashes differ, and whether
// the values still agree statistically there; where every hash agrees, the observables must too.
void compareGolden(const std::vector<Fingerprint>& mine, const std::string& path, VerifyReport& r) {
    toml::table t;
    try {
        t = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        throw std::runtime_error(path + ": not a dem2d verify fingerprint: " + std::string(e.description()));
    }
    const toml::array* steps = t["fingerprint"]["step"].as_array();
    const toml::array* kinetic = t["fingerprint"]["kinetic_energy"].as_array();
    if (!steps || !kinetic || kinetic->size() != steps->size())
        throw std::runtime_error(path + ": no [fingerprint] arrays (written by dem2d verify --write-golden?)");
    if (t["grains"].value_or(std::int64_t{-1}) != static_cast<std::int64_t>(r.grains))
        throw std::runtime_error(fmt::format("{}: a fingerprint of {} grains, this run has {}", path,
                                             t["grains"].value_or(std::int64_t{-1}), r.grains));
    r.goldenChecked = true;
    std::size_t compared = 0;
    for (std::size_t k = 0; k < steps->size(); ++k) {
        const auto step = steps->get(k)->value<std::int64_t>();
        const auto it = std::find_if(mine.begin(), mine.end(), [&](const Fingerprint& f) {
            return step && static_cast<std::int64_t>(f.step) == *step;
        });
        if (it == mine.end()) continue;
        ++compared;
        for (const auto& [name, hash] : it->hashes) {
            const toml::array* theirHashes = t["fingerprint"]["hash_" + name].as_array();
            const toml::node* theirHash = theirHashes ? theirHashes->get(k) : nullptr;
            if (theirHash && theirHash->value_or(std::string()) == hash) continue;
            const double theirs = kinetic->get(k)->value_or(std::nan(""));
            r.goldenMismatch = {true, it->step, 0, name, theirs, it->kinetic};
            // the same statistics: every observable's mean within 2 combined errors of theirs
            std::string statistics;
            bool same = true;
            for (const ObservableComparison& c : r.observables) {
                const auto their = theirObservable(t, c.name);
                if (!their) continue;
                const auto [mean, error] = *their;
                const bool agrees = std::abs(c.selected - mean) <= 2 * std::hypot(c.selectedError, error);
                same = same && agrees;
                statistics += fmt::format("{}{} {:.6g} +- {:.2g} against their {:.6g} +- {:.2g}", statistics.empty() ? "" : "; ",
                                          c.name, c.selected, c.selectedError, mean, error);
            }
            r.goldenSummary = fmt::format(
                "different bits from step {} on (field {} first; theirs: kernel {}, dem2d {}); {}: {}", it->step, name,
                t["kernel"].value_or(std::string("?")), t["dem2d"].value_or(std::string("?")),
                same ? "the same statistics (every observable within 2 combined errors)" : "NOT the same statistics",
                statistics);
            return;
        }
    }
    if (compared == 0) throw std::runtime_error(path + ": no fingerprint at a step this run reached (use the same --steps)");
    // the same bits make the same observables, to the last digit: a difference says the file was
    // edited or the estimators changed, and the observables the file holds are what is compared
    for (const ObservableComparison& c : r.observables) {
        const auto their = theirObservable(t, c.name);
        if (their && their->first == c.selected && their->second == c.selectedError) continue;
        r.goldenMismatch = {true, mine.empty() ? 0 : mine.back().step, 0, "observable " + c.name,
                            their ? their->first : std::nan(""), c.selected};
        r.goldenSummary = fmt::format(
            "the same bits at all {} fingerprinted steps, but the observable {} = {:.17g} +- {:.3g} against their {}: "
            "the fingerprint file was edited, or the observables' estimators changed",
            compared, c.name, c.selected, c.selectedError,
            their ? fmt::format("{:.17g} +- {:.3g}", their->first, their->second) : std::string("(none)"));
        return;
    }
    r.goldenSummary = fmt::format("the same bits at all {} fingerprinted steps, and the same {} observables", compared,
                                  r.observables.size());
}

}  // namespace

namespace {

// The scene's observables, reference against the profile's kernel, with the tier's budget (or 2
// combined errors).
std::vector<ObservableComparison> compareObservables(const Measurements& reference, const Measurements& selected,
                                                     const std::string& tierPath) {
    std::map<std::string, double> budget;
    if (!tierPath.empty()) budget = tierBudget(tierPath);
    std::vector<ObservableComparison> out;
    for (const auto& [name, series] : reference.series) {
        const std::vector<double>& other = selected.at(name);
        if (series.empty() || other.empty()) continue;
        const BlockingEstimate a = blockingAnalysis(series), b = blockingAnalysis(other);
        ObservableComparison c{name, a.mean, a.error, b.mean, b.error, 0};
        c.budget = budget.count(name) ? budget.at(name) : 2 * std::hypot(a.error, b.error);
        out.push_back(c);
    }
    return out;
}

// The four runs, restored from one prepared state: the reference on one thread, the profile's kernel
// on one and on `threads` threads, and the one that will be checkpointed and resumed half-way.
std::vector<Variant> variantsOf(const RunProfile& profile, const FieldWriter& prepared, const VerifyOptions& o, int threads) {
    RunProfile referenceProfile = profile;
    referenceProfile.numerics.kernel = "reference";
    referenceProfile.numerics.precision = "double";  // the reference is double only
    std::vector<Variant> v(4);
    v[0].label = "reference, 1 thread";
    v[0].profile = referenceProfile;
    v[1].label = "profile's kernel, 1 thread";
    v[2].label = fmt::format("profile's kernel, {} threads (thread team)", threads);
    v[2].threads = threads;
    v[3].label = "profile's kernel, 1 thread, checkpointed and resumed half-way";
    for (std::size_t k = 1; k < 4; ++k) v[k].profile = profile;
    for (std::size_t k = 0; k < 4; ++k) restore(v[k], prepared.bytes(), o, k > 0);
    return v;
}

}  // namespace

VerifyReport runVerification(const VerifyOptions& o) {
    std::vector<std::string> overrides;
    if (!o.tierPath.empty()) overrides = tierOverrides(o.tierPath);
    overrides.insert(overrides.end(), o.overrides.begin(), o.overrides.end());
    overrides.push_back("output.plots=false");
    const RunProfile profile = loadProfile(o.profilePath, overrides);
    VerifyReport r;
    r.profile = o.profilePath;
    std::unique_ptr<Scene> scene;
    const FieldWriter prepared = preparedState(profile, scene);

    const int threads = o.threads > 0 ? o.threads : std::max(2, static_cast<int>(std::thread::hardware_concurrency()));
    std::vector<Variant> v = variantsOf(profile, prepared, o, threads);
    r.kernel = std::string(v[1].sim->kernel().name);
    r.referenceKernel = std::string(v[0].sim->kernel().name);
    r.grains = v[1].sim->store().size();
    r.dt = v[1].sim->dt();
    r.threads = threads;
    r.taskPipeline = v[2].sim->kernel().colourParallel();
    const bool doublePrecision = v[1].sim->kernel().precision == Precision::Double;

    VerifyCheck kernelCheck{r.kernel + " against " + r.referenceKernel, doublePrecision, {}, {}, {}, {}};
    VerifyCheck threadCheck{v[2].label + " against 1 thread", true, {}, {}, {}, {}};
    VerifyCheck resumeCheck{"resumed against uninterrupted", true, {}, {}, {}, {}};
    if (!doublePrecision)
        for (const auto& [name, read] : grainFields()) kernelCheck.fields.emplace_back(name);

    const auto nc = static_cast<std::uint64_t>(std::ceil(profile.numerics.stepsPerCollision));
    const std::uint64_t planned = o.steps > 0 ? o.steps : 40 * nc;
    const std::uint64_t longest = o.steps > 0 ? o.steps : 10 * planned;
    const std::uint64_t start = v[1].sim->steps(), rebuildsAtStart = v[1].sim->neighborList().rebuildCount();
    const std::uint64_t interval = o.goldenInterval > 0 ? o.goldenInterval : std::max<std::uint64_t>(1, planned / 20);
    std::vector<Fingerprint> prints;
    std::uint64_t done = 0;
    // the threaded variant's team leads the whole loop; the others step in order beside it
    omp_set_num_threads(threads);
    v[2].sim->withThreadTeam([&] {
        for (; done < longest; ++done) {
            if (done >= planned && o.steps == 0 && v[1].sim->neighborList().rebuildCount() - rebuildsAtStart >= 3) break;
            if (done == planned / 2) {  // the resumed run: saved and restored mid-way, as a checkpoint is
                FieldWriter w;
                writeSimulationFields(w, *v[3].sim);
                v[3].scene->save(w);
                restore(v[3], w.bytes(), o, true);
            }
            for (Variant& variant : v) advance(variant);
            if (kernelCheck.bitwiseRequired) {
                if (!kernelCheck.first.found) kernelCheck.first = firstDifference(*v[0].sim, *v[1].sim);
            } else {
                kernelCheck.deviation.push_back(relativeDeviation(*v[0].sim, *v[1].sim));
            }
            if (!threadCheck.first.found) threadCheck.first = firstDifference(*v[1].sim, *v[2].sim);
            if (!resumeCheck.first.found) resumeCheck.first = firstDifference(*v[1].sim, *v[3].sim);
            if ((v[1].sim->steps() - start) % interval == 0) prints.push_back(fingerprintOf(*v[1].sim));
        }
    });
    omp_set_num_threads(threads);
    r.steps = done;
    r.rebuilds = v[1].sim->neighborList().rebuildCount() - rebuildsAtStart;
    for (std::size_t f = 0; f < kernelCheck.fields.size(); ++f) kernelCheck.growthRate.push_back(growthRate(kernelCheck.deviation, f, r.dt));
    r.checks = {kernelCheck, threadCheck, resumeCheck};

    r.observables = compareObservables(v[0].measured, v[1].measured, o.tierPath);
    if (!o.writeGolden.empty()) {
        writeFileAtomically(o.writeGolden, goldenText(prints, r));
        r.goldenWritten = o.writeGolden;
    }
    if (!o.against.empty()) compareGolden(prints, o.against, r);
    return r;
}

namespace {

std::string describe(const FieldDifference& d) {
    return fmt::format("differ from step {}: grain {}, {} = {:.17g} against {:.17g}", d.step, d.grain, d.field, d.a, d.b);
}

std::string reportToml(const VerifyReport& r) {
    toml::table t;
    t.insert("profile", r.profile);
    t.insert("kernel", r.kernel);
    t.insert("reference_kernel", r.referenceKernel);
    t.insert("grains", static_cast<std::int64_t>(r.grains));
    t.insert("steps", static_cast<std::int64_t>(r.steps));
    t.insert("dt_t0", r.dt);
    t.insert("rebuilds", static_cast<std::int64_t>(r.rebuilds));
    t.insert("threads", r.threads);
    t.insert("passed", r.exitCode() == 0);
    const char* checkNames[] = {"kernel", "threads", "resume"};
    for (std::size_t k = 0; k < r.checks.size(); ++k) {
        const VerifyCheck& c = r.checks[k];
        toml::table row;
        row.insert("name", c.name);
        row.insert("bitwise_required", c.bitwiseRequired);
        row.insert("passed", c.passed());
        if (c.first.found) {
            row.insert("first_step", static_cast<std::int64_t>(c.first.step));
            row.insert("first_grain", static_cast<std::int64_t>(c.first.grain));
            row.insert("first_field", c.first.field);
            row.insert("values", toml::array{c.first.a, c.first.b});
        }
        for (std::size_t f = 0; f < c.fields.size(); ++f) {
            row.insert("final_deviation_" + c.fields[f], c.deviation.empty() ? 0.0 : c.deviation.back()[f]);
            if (std::isfinite(c.growthRate[f])) row.insert("growth_rate_per_t0_" + c.fields[f], c.growthRate[f]);
        }
        t.insert(std::string("check_") + checkNames[k], std::move(row));
    }
    for (const ObservableComparison& c : r.observables) {
        toml::table row;
        row.insert("reference", c.reference);
        row.insert("reference_err", c.referenceError);
        row.insert("selected", c.selected);
        row.insert("selected_err", c.selectedError);
        row.insert("budget", c.budget);
        row.insert("within_budget", c.withinBudget());
        t.insert("observable_" + c.name, std::move(row));
    }
    if (r.goldenChecked) t.insert("against", r.goldenSummary);
    if (!r.goldenWritten.empty()) t.insert("golden_written", r.goldenWritten);
    return formatToml(t, "dem2d verify: the profile's run against the scalar reference, other thread counts and a "
                         "resumption (reduced units: d, t0, P_w)");
}

std::string deviationCsv(const VerifyReport& r) {
    const VerifyCheck& c = r.checks.front();
    std::vector<CsvColumn> columns{{"step", ""}, {"t", "t0"}};
    for (const std::string& f : c.fields) columns.push_back({"deviation_" + f, ""});
    CsvTable table(std::move(columns), "dem2d verify: largest relative deviation of each field of the profile's "
                                       "kernel from the reference (max over grains |b - a| / max |a|), per step");
    for (std::size_t k = 0; k < c.deviation.size(); ++k) {
        std::vector<CsvCell> row{static_cast<std::int64_t>(k + 1), static_cast<double>(k + 1) * r.dt};
        for (const double d : c.deviation[k]) row.emplace_back(d);
        table.addRow(std::move(row));
    }
    return table.text();
}

}  // namespace

int verifyProfile(const VerifyOptions& o) {
    const VerifyReport r = runVerification(o);
    RunProfile profile = loadProfile(o.profilePath, o.overrides);
    const fs::path out = o.outDirectory.empty() ? fs::path(profile.output.directory + "-verify") : fs::path(o.outDirectory);
    fs::create_directories(out);
    writeFileAtomically((out / "verify.toml").string(), reportToml(r));
    if (!r.checks.front().bitwiseRequired) writeFileAtomically((out / "verify_deviation.csv").string(), deviationCsv(r));
    if (!o.quiet) {
        fmt::print("dem2d verify {}: {} grains, {} steps of {:.4g} t0 ({} list rebuilds); kernel {}\n", r.profile, r.grains,
                   r.steps, r.dt, r.rebuilds, r.kernel);
        for (const VerifyCheck& c : r.checks) {
            std::string result;
            if (c.bitwiseRequired) result = c.first.found ? "FAILED: " + describe(c.first) : "bitwise equal at every step";
            else {
                double worst = 0, rate = 0;
                for (std::size_t f = 0; f < c.fields.size(); ++f) {
                    worst = std::max(worst, c.deviation.empty() ? 0.0 : c.deviation.back()[f]);
                    if (std::isfinite(c.growthRate[f])) rate = std::max(rate, c.growthRate[f]);
                }
                result = fmt::format("reduced precision: largest relative deviation {:.3g} at the end, growing at "
                                     "{:.3g} per t0 (verify_deviation.csv)", worst, rate);
            }
            fmt::print("  {:<64} {}\n", c.name, result);
        }
        if (!r.taskPipeline) fmt::print("  (the profile's kernel is not colour-parallel: its threads run the step in order)\n");
        for (const ObservableComparison& c : r.observables)
            fmt::print("  observable {:<30} reference {:.6g} +- {:.2g}, profile's kernel {:.6g} +- {:.2g}: {} (budget {:.2g})\n",
                       c.name, c.reference, c.referenceError, c.selected, c.selectedError,
                       c.withinBudget() ? "within its budget" : "OUTSIDE its budget", c.budget);
        if (r.goldenChecked) fmt::print("  against {}: {}\n", o.against, r.goldenSummary);
        if (!r.goldenWritten.empty()) fmt::print("  fingerprint written to {}\n", r.goldenWritten);
        fmt::print("{}: {}\n", r.exitCode() == 0 ? "passed" : "FAILED", (out / "verify.toml").string());
    }
    return r.exitCode();
}

}  // namespace dem2d
