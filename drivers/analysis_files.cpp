// The files of dem2d analyze.
#include "analysis_files.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "io/csv_table.hpp"
#include "io/toml_output.hpp"

namespace dem2d {

namespace {

constexpr double c_nan = std::numeric_limits<double>::quiet_NaN();

void insertQuality(toml::table& t, const FitQuality& q) {
    t.insert("chi2_per_dof", significant(q.chi2PerDof, 4));
    t.insert("points", static_cast<std::int64_t>(q.points));
}

void value(toml::table& into, const char* key, double v) { into.insert_or_assign(key, significant(v, 6)); }

}  // namespace

Calibration loadCalibrationFile(const std::string& path) {
    Calibration cal;
    toml::table t;
    try {
        t = toml::parse_file(path);
    } catch (const toml::parse_error& e) {
        throw std::runtime_error(path + ": " + std::string(e.description()));
    }
    auto get = [&](const char* section, const char* key) { return t[section][key].value<double>(); };
    if (get("mu_of_I", "mu_c") && get("mu_of_I", "mu_2") && get("mu_of_I", "I_0")) {
        MuOfIFit mu;
        mu.muC = *get("mu_of_I", "mu_c"), mu.mu2 = *get("mu_of_I", "mu_2"), mu.i0 = *get("mu_of_I", "I_0");
        mu.muCError = get("mu_of_I", "mu_c_err").value_or(c_nan);
        mu.mu2Error = get("mu_of_I", "mu_2_err").value_or(c_nan);
        mu.i0Error = get("mu_of_I", "I_0_err").value_or(c_nan);
        cal.mu = mu;
        cal.muSource = "file " + path;
    }
    if (get("chi_of_kappa", "nu")) {
        NuFit nu;
        nu.nu = *get("chi_of_kappa", "nu");
        nu.nuError = get("chi_of_kappa", "nu_err").value_or(c_nan);
        cal.nu = nu;
        cal.nuSource = "file " + path;
    }
    return cal;
}

std::string calibrationToml(const Calibration& cal) {
    toml::table t;
    t.insert("mu_source", cal.muSource);
    t.insert("nu_source", cal.nuSource);
    if (cal.mu) {
        toml::table m;
        m.insert("form", "mu(I) = mu_c + (mu_2 - mu_c) / (1 + I_0 / I)");
        insertMeasured(m, "mu_c", cal.mu->muC, cal.mu->muCError);
        insertMeasured(m, "mu_2", cal.mu->mu2, cal.mu->mu2Error);
        insertMeasured(m, "I_0", cal.mu->i0, cal.mu->i0Error);
        insertQuality(m, cal.mu->quality);
        t.insert("mu_of_I", std::move(m));
    }
    if (cal.phi) {
        toml::table m;
        m.insert("form", fmt::format("phi(I) = phi_c - a I, fitted on I <= {}", c_phiFitMaxI));
        insertMeasured(m, "phi_c", cal.phi->phiC, cal.phi->phiCError);
        insertMeasured(m, "a", cal.phi->slope, cal.phi->slopeError);
        insertQuality(m, cal.phi->quality);
        t.insert("phi_of_I", std::move(m));
    }
    if (cal.nu) {
        toml::table m;
        m.insert("form", "chi(kappa) = nu kappa, kappa = d^2/ell^2, chi = 1 - |Y_b|");
        insertMeasured(m, "nu", cal.nu->nu, cal.nu->nuError);
        insertQuality(m, cal.nu->quality);
        t.insert("chi_of_kappa", std::move(m));
    }
    if (cal.nearYield) {
        toml::table m;
        m.insert("form", "ell = A (1 - |Y|)^(-n); theory: n = 1/2, A = sqrt(nu) d");
        insertMeasured(m, "amplitude_d", cal.nearYield->amplitude, cal.nearYield->amplitudeError);
        insertMeasured(m, "exponent", cal.nearYield->exponent, cal.nearYield->exponentError);
        insertQuality(m, cal.nearYield->quality);
        t.insert("near_yield", std::move(m));
    }
    toml::array notes;
    for (const auto& n : cal.notes) notes.push_back(n);
    t.insert("not_fitted", std::move(notes));
    toml::array leftOut, unsteady;
    for (const auto& r : cal.runsLeftOut) leftOut.push_back(r);
    for (const auto& r : cal.unsteadyRunsUsed) unsteady.push_back(r);
    t.insert("runs_left_out_not_steady", std::move(leftOut));
    t.insert("unsteady_runs_used", std::move(unsteady));
    return formatToml(t, "dem2d calibration: reduced units (d, P_w, t0); errors one standard deviation");
}

std::string localPointsCsv(std::span<const LocalRheologyPoint> points) {
    CsvTable table({{"run", ""}, {"I", ""}, {"mu", ""}, {"mu_err", ""}, {"phi", ""}, {"phi_err", ""}},
                   "mu(I) and phi(I) points from Lees-Edwards runs; errors are standard errors over blocks");
    for (const LocalRheologyPoint& p : points) table.addRow({p.run, p.inertialNumber, p.mu, p.muError, p.phi, p.phiError});
    return table.text();
}

std::string ellPointsCsv(std::span<const EllPoint> points, std::span<const ChiPoint> chi) {
    CsvTable table({{"run", ""}, {"Y_b", ""}, {"Y_b_err", ""}, {"ell", "d"}, {"ell_d_err", ""}, {"kappa", ""},
                    {"kappa_err", ""}, {"chi", ""}, {"chi_err", ""}},
                   "ell(Y_b) from shear cells without a band; kappa = d^2/ell^2, chi = 1 - |Y_b|; lengths in d");
    for (std::size_t k = 0; k < points.size(); ++k) {
        if (!std::isfinite(chi[k].kappa)) continue;  // |Y_b| >= 1: left out of the fit (noted there)
        const EllPoint& p = points[k];
        table.addRow({p.run, p.yieldBulk, p.yieldBulkError, p.ell, p.ellError, chi[k].kappa, chi[k].kappaError, chi[k].chi,
                      chi[k].chiError});
    }
    return table.text();
}

std::string muPhiModelCsv(const CalibrationCurves& c) {
    CsvTable table({{"I", ""}, {"mu_model", ""}, {"phi_model", ""}}, "calibration model curves; I and Y reduced, ell in d");
    for (std::size_t k = 0; k < c.inertialNumber.size(); ++k) table.addRow({c.inertialNumber[k], c.mu[k], c.phi[k]});
    return table.text();
}

std::string ellModelCsv(const CalibrationCurves& c) {
    CsvTable table({{"Y", ""}, {"ell_nu_law", "d"}, {"ell_near_yield_fit", "d"}}, "ell(Y) by nu and by the near-yield fit");
    for (std::size_t k = 0; k < c.yield.size(); ++k) table.addRow({c.yield[k], c.ellFromNu[k], c.ellNearYield[k]});
    return table.text();
}

namespace {

// One solution of the non-local model: how it was solved, and its numbers through the data's estimators.
toml::table solverTable(const CellAnalysis::Solver& s, const std::string& wallBoundary, const char* variable) {
    toml::table solver;
    if (!s.run) {
        solver.insert("status", s.status);
        return solver;
    }
    solver.insert("input", "Y(z), P(z) as measured; no adjustable parameter");
    solver.insert("variable", std::string(variable));
    solver.insert("wall_boundary", wallBoundary);
    solver.insert("boundaries", s.boundaries);
    solver.insert("converged", s.converged);
    solver.insert("iterations", static_cast<std::int64_t>(s.iterations));
    solver.insert("max_residual", significant(s.maxResidual, 3));
    solver.insert("message", s.message);
    value(solver, "domain_bottom_d", s.domainBottom);
    value(solver, "domain_top_d", s.domainTop);
    solver.insert("grid_points", static_cast<std::int64_t>(s.gridPoints));
    if (s.gammadotB) value(solver, "gammadot_b_per_t0", *s.gammadotB);  // at the measured bulk boundaries
    if (s.gridCheckGammadotB) {
        // relative changes on a grid twice as fine
        solver.insert("grid_check_gammadot_b_change", significant(*s.gridCheckGammadotB, 3));
        solver.insert("grid_check_max_I_change", significant(*s.gridCheckMaxI, 3));
    } else if (!s.gridCheckNote.empty()) {
        solver.insert("grid_check", s.gridCheckNote);
    }
    if (s.gammadotM) {
        value(solver, "gammadot_m_per_t0", *s.gammadotM);
        value(solver, "shear_rate_ratio", *s.gammadotB / std::abs(*s.gammadotM));
    }
    // the data's estimators on the model's slab means (PROTOCOL-2 B.1)
    if (s.gammadotMCore) value(solver, "gammadot_m_core_per_t0", *s.gammadotMCore);
    if (s.gammadotBeside) value(solver, "gammadot_beside_band_per_t0", *s.gammadotBeside);
    if (s.rEdge) value(solver, "R_edge_outer_over_inner", *s.rEdge);
    if (s.ratioCore) value(solver, "shear_rate_ratio_core", *s.ratioCore);
    if (s.ell) value(solver, "ell_d", *s.ell);  // sinh fit of the model u_x, the data's window and weights
    return solver;
}

}  // namespace

std::string cellAnalysisToml(const CellAnalysis& a, const Calibration& cal, const std::string& runDirectory, bool hasBand,
                             const std::string& wallBoundary) {
    toml::table t, measured, linear;
    t.insert("kind", hasBand ? "micro_rheometer" : "shear_cell");
    value(t, "mu_c", a.muC);
    t.insert("mu_source", cal.muSource);
    value(t, "nu", a.nu.value_or(c_nan));
    t.insert("nu_source", cal.nuSource);
    value(measured, "yield_bulk", a.yieldBulk);
    value(measured, "bulk_boundary_top_d", a.bulkBoundaryTop);
    value(measured, "bulk_boundary_bottom_d", a.bulkBoundaryBottom);
    value(measured, "gammadot_b_per_t0", a.gammadotB);
    if (a.ell) {
        insertMeasured(measured, "ell_d", a.ell->value, a.ell->error);
        measured.insert("ell_fit_chi2_per_dof", significant(a.ellFitChi2PerDof, 3));
        value(measured, "ell_fit_window_d", a.ellFitWindow);
    }
    if (hasBand) {
        value(measured, "yield_band", a.yieldBand);
        value(measured, "h_b_measured_d", a.hBMeasured);  // |bulk boundary| - H_m
        insertMeasured(measured, "gammadot_m_per_t0", a.gammadotM ? a.gammadotM->value : c_nan,
                       a.gammadotM ? a.gammadotM->error : c_nan);
        measured.insert("gammadot_m_method", a.gammadotMMethod);
        measured.insert("gammadot_m_resolved", a.gammadotMResolved);  // |gammadot_m| > 2 errors
        value(measured, "shear_rate_ratio", a.shearRateRatio());     // gammadot_b / |gammadot_m|
        measured.insert("R_convention", a.rConvention);
        if (a.rTop) insertMeasured(measured, "R_top", a.rTop->value, a.rTop->error);
        if (a.rBottom) insertMeasured(measured, "R_bottom", a.rBottom->value, a.rBottom->error);
    }
    if (!a.linearNote.empty()) linear.insert("none", a.linearNote);
    if (a.linearEll) {
        linear.insert("form", "ell = d sqrt(nu / (1 - Y_b))");
        value(linear, "ell_d", *a.linearEll);
    }
    if (a.geometry) {
        const MicroRheometerGeometry& g = *a.geometry;
        linear.insert("form", "ell(Y) = d sqrt(nu / (1 - |Y|)); H_b as measured; R outer / inner");
        value(linear, "ell_band_d", g.ellBand);
        value(linear, "ell_bulk_d", g.ellBulk);
        value(linear, "shear_rate_ratio_eq5", shearRateRatioEq5(g));
        value(linear, "shear_rate_ratio_exact", shearRateRatioExact(g));
        value(linear, "shear_rate_ratio_exact_fluidity", shearRateRatioExact(g, JoinCondition::Fluidity));
        value(linear, "R_gradient_expansion", discontinuityRatio(g, JoinCondition::GradientExpansion));
        value(linear, "R_fluidity", discontinuityRatio(g, JoinCondition::Fluidity));  // Y_b / |Y_m|
    }
    if (a.linearNulls.rEdgeGe) {
        // through the data's slabs and windows (PROTOCOL-2 B.2): the window-consistent nulls
        const CellAnalysis::LinearNulls& n = a.linearNulls;
        value(linear, "R_edge_windows_gradient_expansion", *n.rEdgeGe);
        value(linear, "R_edge_windows_fluidity", *n.rEdgeFluidity);
        value(linear, "shear_rate_ratio_core_gradient_expansion", *n.ratioCoreGe);
        value(linear, "shear_rate_ratio_core_fluidity", *n.ratioCoreFluidity);
        toml::array ellM, ge, fl;
        for (std::size_t k = 0; k < n.ellM.size(); ++k)
            ellM.push_back(n.ellM[k]), ge.push_back(significant(n.rEdgeGeAtEllM[k], 6)),
                fl.push_back(significant(n.rEdgeFluidityAtEllM[k], 6));
        linear.insert("R_edge_windows_at_ell_m_d", std::move(ellM));
        linear.insert("R_edge_windows_gradient_expansion_at_ell_m", std::move(ge));
        linear.insert("R_edge_windows_fluidity_at_ell_m", std::move(fl));
    }
    t.insert("measured", std::move(measured));
    if (!linear.empty()) t.insert("linear_prediction", std::move(linear));
    t.insert("nonlocal_solver", solverTable(a.solver, wallBoundary, "I"));
    if (a.solverFluidity.run) t.insert("nonlocal_solver_fluidity", solverTable(a.solverFluidity, wallBoundary, "f = I / |Y|"));
    return formatToml(t, "dem2d analysis of " + runDirectory + ": reduced units (d, P_w, t0)");
}

std::string modelProfilesCsv(const CellAnalysis& a) {
    const CellAnalysis::Solver& s = a.solver;
    if (s.z.empty()) return "";
    CsvTable table({{"z", "d"}, {"Y_input", ""}, {"P_input", "Pw"}, {"I_model", ""}, {"gammadot_model", "per_t0"},
                    {"ux_model", "d_per_t0"}, {"gammadot_linear_ge", "per_t0"}, {"gammadot_linear_fluidity", "per_t0"}},
                   "dem2d non-local model on the measured Y(z) and P(z); z from the cell middle; linear-model shear rates "
                   "scaled to the measured gammadot_m (NaN outside the creeping zones)");
    for (std::size_t k = 0; k < s.z.size(); ++k)
        table.addRow({s.z[k], s.yieldInput[k], s.pressureInput[k], s.inertialNumber[k], s.gammadot[k], s.ux[k], s.linearGe[k],
                      s.linearFluidity[k]});
    return table.text();
}

}  // namespace dem2d
