// dem2d analyze: the runs read, the analysis library called (calibration across runs, then each cell
// against the models), its typed results written.
#include "analyze_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <sstream>
#include <tuple>
#include <filesystem>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "analysis/calibration.hpp"
#include "analysis/profile_fits.hpp"
#include "analysis/profile_table.hpp"
#include "analysis/shear_cell_analysis.hpp"
#include "analysis_files.hpp"
#include "campaign/ensemble_stats.hpp"
#include "core/reduced_units.hpp"
#include "io/python_plots.hpp"
#include "scenes/scene_types.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_table.hpp"
#include "io/toml_output.hpp"
#include "profile/profile_loader.hpp"

namespace dem2d {

namespace {

namespace fs = std::filesystem;
constexpr double c_nan = std::numeric_limits<double>::quiet_NaN();

struct RunData {
    fs::path dir;
    RunProfile profile;
    toml::table summary;
    ProfileTable profiles;
    const SceneType* type() const { return findSceneType(profile.scene.type); }
    bool isLeesEdwards() const { return type() && type()->sheared; }
    bool isShearCell() const { return type() && type()->walls; }
    bool hasBand() const { return type() && type()->band; }
    // no band, or a band whose lines exert nothing (Y_m = Y_b): the bulk's profile is one sinh
    bool uniformBulk() const { return !hasBand() || profile.shearCell.yieldBand == profile.shearCell.yieldBulk; }
    double number(const std::string& key) const { return summary[key].value<double>().value_or(c_nan); }
    double requireNumber(const std::string& key) const {
        const double v = number(key);
        if (!std::isfinite(v)) throw std::runtime_error((dir / "summary.toml").string() + ": no number '" + key + "'");
        return v;
    }
    std::vector<double> column(const std::string& name) const {
        const auto c = profiles.column(name);
        return {c.begin(), c.end()};
    }
};

RunData readRun(const std::string& directory) {
    const fs::path dir(directory);
    for (const char* file : {"profile.toml", "summary.toml"})
        if (!fs::exists(dir / file))
            throw std::runtime_error(directory + ": no " + file + " (is this a finished dem2d run directory?)");
    RunData run{dir, loadProfile((dir / "profile.toml").string(), {}, ProfileReading::FinishedRun), {}, {}};
    try {
        run.summary = toml::parse_file((dir / "summary.toml").string());
    } catch (const toml::parse_error& e) {
        throw std::runtime_error((dir / "summary.toml").string() + ": " + std::string(e.description()));
    }
    if (!run.isLeesEdwards() && !run.isShearCell())
        throw std::runtime_error(directory + ": scene '" + run.profile.scene.type +
                                 "' has no rheology to analyse (use lees_edwards, shear_cell or microrheometer runs)");
    // a shear cell is analysed through its profiles; a Lees-Edwards run through its summary
    if (run.isShearCell()) {
        if (!fs::exists(dir / "profiles.csv")) throw std::runtime_error(directory + ": no profiles.csv (a shear cell needs it)");
        run.profiles = ProfileTable::read((dir / "profiles.csv").string());
    }
    return run;
}

double grainDensityOf(const RunProfile& p) { return grainDensity(p.scene.grainMass); }

double muCInUse(const Calibration& cal, const RunData& run) { return cal.mu ? cal.mu->muC : run.profile.shearCell.muC; }

std::vector<LocalRheologyPoint> localPoints(const std::vector<RunData>& runs) {
    std::vector<LocalRheologyPoint> points;
    for (const auto& r : runs)
        if (r.isLeesEdwards())
            points.push_back({r.dir.string(), r.requireNumber("inertial_number"), r.requireNumber("mu"), r.requireNumber("mu_err"),
                              r.requireNumber("packing_fraction"), r.requireNumber("packing_fraction_err")});
    return points;
}

// the calibration's cells: no band (a micro-rheometer at Y_m = Y_b reports its ell in its analysis.toml,
// but does not move nu); Y_b re-expressed with the calibration's mu_c
std::vector<EllPoint> ellPoints(const std::vector<RunData>& runs, const Calibration& cal) {
    std::vector<EllPoint> points;
    for (const auto& r : runs) {
        if (!r.isShearCell() || r.hasBand()) continue;
        const auto& sc = r.profile.shearCell;
        const double window = sc.hB + sc.hM - 1.0;  // as the run's own summary
        const SinhProfileFit fit = fitSinhProfile(r.column("z_d"), r.column("ux_d_per_t0"), r.column("ux_d_per_t0_err"),
                                                  -window, window);
        if (!fit.converged) continue;
        const double scale = sc.muC / muCInUse(cal, r);
        points.push_back({r.dir.string(), r.requireNumber("yield_bulk_measured") * scale,
                          r.requireNumber("yield_bulk_measured_err") * scale, fit.ell, fit.ellError});
    }
    return points;
}

void applyOverrides(const AnalyzeOptions& o, Calibration& cal) {
    if (o.muC || o.mu2 || o.i0) {
        if (!cal.mu && !(o.muC && o.mu2 && o.i0))
            throw std::runtime_error("--mu-c, --mu-2 and --i0 must be given together when no mu(I) is fitted or loaded");
        MuOfIFit mu = cal.mu.value_or(MuOfIFit{});
        if (o.muC) mu.muC = *o.muC, mu.muCError = 0;
        if (o.mu2) mu.mu2 = *o.mu2, mu.mu2Error = 0;
        if (o.i0) mu.i0 = *o.i0, mu.i0Error = 0;
        cal.mu = mu;
        cal.muSource = "command line";
    }
    if (o.nu) {
        NuFit nu;
        nu.nu = *o.nu;
        cal.nu = nu;
        cal.nuSource = "command line";
    }
}

// The cell as the analysis library takes it: its profiles and what it was asked and measured.
std::pair<CellProfiles, CellSetup> cellInput(const RunData& run) {
    CellProfiles p{run.column("z_d"), run.column("ux_d_per_t0"), run.column("ux_d_per_t0_err"),
                   run.column("gammadot_per_t0"), run.column("gammadot_per_t0_err"), run.column("P_Pw"),
                   run.column("tau_Pw"), run.column("I"), run.column("phi")};
    const auto& sc = run.profile.shearCell;
    CellSetup s;
    s.hB = sc.hB, s.hM = sc.hM, s.lineWidth = sc.lineWidth;
    s.hasBand = run.hasBand();
    s.uniformBulk = run.uniformBulk();
    s.runMuC = sc.muC;
    s.yieldBulkMeasured = run.requireNumber("yield_bulk_measured");
    s.yieldBulkMeasuredError = run.number("yield_bulk_measured_err");
    s.yieldBandMeasured = run.hasBand() ? run.requireNumber("yield_band_measured") : 0.0;
    s.grainDensity = grainDensityOf(run.profile);
    return {std::move(p), s};
}

// The runs' realizations: runs whose resolved profiles differ only by seed, output directory and
// starting state are one condition. Each run's numbers are its summary's and its analysis.toml's
// (sections flattened as section.key).
std::string ensemblesCsv(const std::vector<RunData>& runs) {
    auto condition = [](const RunData& r) {
        std::istringstream in(r.profile.resolvedToml);
        std::string line, key;
        while (std::getline(in, line))
            if (!line.starts_with("seed ") && !line.starts_with("directory ") && !line.starts_with("initial_configuration "))
                key += line + "\n";
        return key;
    };
    std::vector<toml::table> tables(runs.size());
    for (std::size_t k = 0; k < runs.size(); ++k) {
        tables[k] = runs[k].summary;
        const fs::path analysis = runs[k].dir / "analysis.toml";
        if (!fs::exists(analysis)) continue;
        const toml::table a = toml::parse_file(analysis.string());
        for (auto&& [section, node] : a)
            if (const toml::table* sub = node.as_table())
                for (auto&& [key, value] : *sub)
                    if (value.is_number()) tables[k].insert(std::string(section.str()) + "." + std::string(key.str()), value);
    }
    std::vector<std::pair<std::string, std::vector<std::size_t>>> ensembles;
    for (std::size_t k = 0; k < runs.size(); ++k) {
        const std::string key = condition(runs[k]);
        auto it = std::find_if(ensembles.begin(), ensembles.end(), [&](const auto& e) { return e.first == key; });
        if (it == ensembles.end()) ensembles.push_back({key, {k}});
        else it->second.push_back(k);
    }
    CsvTable table(ensembleColumns({{"ensemble", ""}, {"runs", ""}}), c_ensembleComment);
    for (std::size_t e = 0; e < ensembles.size(); ++e) {
        const auto& members = ensembles[e].second;
        std::vector<const toml::table*> members_;
        std::string names;
        for (const std::size_t m : members) {
            members_.push_back(&tables[m]);
            names += (names.empty() ? "" : " ") + runs[m].dir.string();
        }
        // the observables: every number of the first run with an error, and every number the
        // analysis adds (its sections)
        std::vector<std::string> keys;
        for (auto&& [key, value] : tables[members.front()]) {
            const std::string k(key.str());
            if (!value.is_number() || k.ends_with("_err")) continue;
            if (tables[members.front()].contains(k + "_err") || k.find('.') != std::string::npos) keys.push_back(k);
        }
        for (const std::string& k : keys)
            table.addRow(ensembleRow({static_cast<std::int64_t>(e), names}, k, ensembleStats(members_, k)));
    }
    return table.text();
}

}  // namespace

int analyzeRuns(const AnalyzeOptions& options) {
    if (options.runDirectories.empty()) throw std::runtime_error("analyze: no run directory given");
    WallBoundary wall = WallBoundary::Local;
    try {
        wall = wallBoundaryByName(options.wallBoundary);
    } catch (const std::invalid_argument& e) {
        throw std::runtime_error(std::string("analyze: ") + e.what());  // bad input, as every refusal of analyze
    }
    std::vector<RunData> runs;
    std::vector<std::string> leftOut, unsteadyUsed;
    for (const auto& d : options.runDirectories) {
        RunData run = readRun(d);
        // a run that did not settle fits nothing unless asked for, and is named either way
        if (const std::optional<bool> steady = run.summary["steady_state"].value<bool>(); steady && !*steady) {
            const std::string why = d + ": " + run.summary["steady_state_failed"].value_or(std::string("not steady"));
            (options.includeUnsteady ? unsteadyUsed : leftOut).push_back(why);
            fmt::print(stderr, "dem2d analyze: {} run {} (steady_state = false: {})\n",
                       options.includeUnsteady ? "using the unsteady" : "leaving out the unsteady", d,
                       run.summary["steady_state_failed"].value_or(std::string("?")));
            if (!options.includeUnsteady) continue;
        }
        runs.push_back(std::move(run));
    }
    if (runs.empty())
        throw std::runtime_error(fmt::format("analyze: none of the {} runs is steady (summary steady_state = false); "
                                             "--include-unsteady uses them, named as such",
                                             options.runDirectories.size()));
    const fs::path out = options.outDirectory.empty()
                             ? fs::absolute(runs.front().dir).lexically_normal().parent_path() / "analysis"
                             : fs::path(options.outDirectory);
    fs::create_directories(out);

    Calibration cal = options.calibrationFile.empty() ? Calibration{} : loadCalibrationFile(options.calibrationFile);
    cal.runsLeftOut = leftOut;
    cal.unsteadyRunsUsed = unsteadyUsed;
    const std::vector<LocalRheologyPoint> local = localPoints(runs);
    if (!local.empty()) writeFileAtomically((out / "mu_phi_points.csv").string(), localPointsCsv(local));
    fitLocalRheology(local, cal);
    applyOverrides(options, cal);
    const std::vector<EllPoint> ells = ellPoints(runs, cal);
    const std::vector<ChiPoint> chi = fitNonlocalCalibration(ells, cal);
    if (!ells.empty()) writeFileAtomically((out / "ell_points.csv").string(), ellPointsCsv(ells, chi));
    applyOverrides(options, cal);  // an explicit nu wins over the fitted one
    writeFileAtomically((out / "calibration.toml").string(), calibrationToml(cal));
    const CalibrationCurves curves = calibrationCurves(cal);
    writeFileAtomically((out / "mu_phi_model.csv").string(), muPhiModelCsv(curves));
    writeFileAtomically((out / "ell_model.csv").string(), ellModelCsv(curves));
    if (options.plots) runPythonPlot("plot_analysis", {"calibration", out.string()});

    std::string report;
    for (const auto& run : runs) {
        if (!run.isShearCell()) continue;
        const auto [profiles, setup] = cellInput(run);
        CellAnalysis a;
        try {
            a = analyseCell(profiles, setup, cal, wall);
        } catch (const std::runtime_error& e) {
            throw std::runtime_error(run.dir.string() + ": " + e.what());
        }
        writeFileAtomically((run.dir / "analysis.toml").string(),
                            cellAnalysisToml(a, cal, run.dir.string(), run.hasBand(), options.wallBoundary));
        if (const std::string csv = modelProfilesCsv(a); !csv.empty())
            writeFileAtomically((run.dir / "model_profiles.csv").string(), csv);
        if (!a.solver.run) report += fmt::format("{}: non-local model not run (no mu(I) or nu)\n", run.dir.string());
        else if (a.solver.converged)
            report += fmt::format("{}: non-local model converged in {} iterations\n", run.dir.string(), a.solver.iterations);
        else report += fmt::format("{}: non-local model did NOT converge: {}\n", run.dir.string(), a.solver.message);
        if (options.plots) runPythonPlot("plot_analysis", {"run", run.dir.string()});
    }
    writeFileAtomically((out / "ensembles.csv").string(), ensemblesCsv(runs));
    if (!options.quiet) {
        fmt::print("calibration: mu(I) from {}, nu from {}; written to {}\n", cal.muSource, cal.nuSource, out.string());
        if (cal.mu)
            fmt::print("  mu_c = {:.4f} +- {:.4f}, mu_2 = {:.4f} +- {:.4f}, I_0 = {:.4g} +- {:.2g} (reduced)\n", cal.mu->muC,
                       cal.mu->muCError, cal.mu->mu2, cal.mu->mu2Error, cal.mu->i0, cal.mu->i0Error);
        if (cal.nu) fmt::print("  nu = {:.4g} +- {:.2g} (reduced)\n", cal.nu->nu, cal.nu->nuError);
        if (cal.nearYield)
            fmt::print("  near yield: ell = {:.3g} d (1 - |Y|)^-({:.3f} +- {:.3f})\n", cal.nearYield->amplitude,
                       cal.nearYield->exponent, cal.nearYield->exponentError);
        for (const auto& n : cal.notes) fmt::print("  note: {}\n", n);
        for (const auto& r : leftOut) fmt::print("  left out, not steady: {}\n", r);
        for (const auto& r : unsteadyUsed) fmt::print("  used although NOT steady (--include-unsteady): {}\n", r);
        fmt::print("{}", report);
    }
    return 0;
}

}  // namespace dem2d
