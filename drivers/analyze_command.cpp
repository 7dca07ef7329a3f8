// dem2d analyze: calibration fits across runs, then the linear and full non-local models per run.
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

#include "analysis/nonlocal_linear.hpp"
#include "analysis/nonlocal_solver.hpp"
#include "analysis/profile_fits.hpp"
#include "analysis/profile_table.hpp"
#include "analysis/rheology_fits.hpp"
#include "ensemble_stats.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_table.hpp"
#include "io/toml_output.hpp"
#include "profile_loader.hpp"

namespace dem2d {

namespace {

namespace fs = std::filesystem;
constexpr double c_nan = std::numeric_limits<double>::quiet_NaN();

struct RunData {
    fs::path dir;
    RunProfile profile;
    toml::table summary;
    ProfileTable profiles;
    bool isLeesEdwards() const { return profile.scene.type == "lees_edwards"; }
    bool isShearCell() const { return profile.scene.type == "shear_cell" || profile.scene.type == "microrheometer"; }
    bool hasBand() const { return profile.scene.type == "microrheometer"; }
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

double grainDensityOf(const RunProfile& p) { return p.scene.grainMass / (std::numbers::pi / 4); }

// The calibration in force and where each part came from.
struct Calibration {
    std::optional<MuOfIFit> mu;
    std::optional<PhiOfIFit> phi;
    std::optional<NuFit> nu;
    std::optional<NearYieldFit> nearYield;
    std::string muSource = "none", nuSource = "none";
    std::vector<std::string> notes;
};

// The fit quality entries of a calibration section.
void insertQuality(toml::table& t, const FitQuality& q) {
    t.insert("chi2_per_dof", significant(q.chi2PerDof, 4));
    t.insert("points", static_cast<std::int64_t>(q.points));
}

// ---- cross-run calibration ----------------------------------------------------------------

struct EllPoint {
    std::string run;
    double yieldBulk, yieldBulkError, ell, ellError;
};

// Y(z) = (tau / P)(z) / mu_c with the calibration's mu_c (NaN where P <= 0).
std::vector<double> yieldProfile(const RunData& run, double muC) {
    const auto tau = run.column("tau_Pw"), p = run.column("P_Pw");
    std::vector<double> y(tau.size());
    for (std::size_t k = 0; k < y.size(); ++k) y[k] = p[k] > 0 ? tau[k] / p[k] / muC : c_nan;
    return y;
}

double muCInUse(const Calibration& cal, const RunData& run) {
    return cal.mu ? cal.mu->muC : run.profile.shearCell.muC;
}

// phi(I) = phi_c - a I is fitted on I <= this (it curves down faster beyond; measured chi2/dof
// ~ 100 with I = 0.3 included)
constexpr double phiFitMaxI = 0.15;

void fitLeesEdwards(const std::vector<RunData>& runs, Calibration& cal, const fs::path& out) {
    std::vector<double> i, mu, muErr, phi, phiErr;
    std::string csv = "# mu(I) and phi(I) points from Lees-Edwards runs; errors are standard errors over blocks\n"
                      "run,I,mu,mu_err,phi,phi_err\n";
    for (const auto& r : runs) {
        if (!r.isLeesEdwards()) continue;
        i.push_back(r.requireNumber("inertial_number"));
        mu.push_back(r.requireNumber("mu"));
        muErr.push_back(r.requireNumber("mu_err"));
        phi.push_back(r.requireNumber("packing_fraction"));
        phiErr.push_back(r.requireNumber("packing_fraction_err"));
        csv += fmt::format("{},{:.8g},{:.8g},{:.4g},{:.8g},{:.4g}\n", r.dir.string(), i.back(), mu.back(), muErr.back(),
                           phi.back(), phiErr.back());
    }
    if (i.empty()) return;
    writeFileAtomically((out / "mu_phi_points.csv").string(), csv);
    if (i.size() >= 4) {
        cal.mu = fitMuOfI({i, mu, muErr});
        cal.muSource = fmt::format("fit of {} Lees-Edwards runs", i.size());
    } else {
        cal.notes.push_back(fmt::format("mu(I): {} Lees-Edwards run(s), the 3-parameter fit needs at least 4", i.size()));
    }
    // phi(I) is linear only in the slow regime: fit it there (PHYSICS.md section 7's form)
    std::vector<double> iSlow, phiSlow, phiSlowErr;
    for (std::size_t k = 0; k < i.size(); ++k)
        if (i[k] <= phiFitMaxI) iSlow.push_back(i[k]), phiSlow.push_back(phi[k]), phiSlowErr.push_back(phiErr[k]);
    if (iSlow.size() >= 3) cal.phi = fitPhiOfI({iSlow, phiSlow, phiSlowErr});
    else
        cal.notes.push_back(fmt::format("phi(I): {} Lees-Edwards run(s) with I <= {}, the fit needs at least 3",
                                        iSlow.size(), phiFitMaxI));
}

std::vector<EllPoint> measureEllPoints(const std::vector<RunData>& runs, const Calibration& cal) {
    std::vector<EllPoint> points;
    for (const auto& r : runs) {
        // the calibration's cells: no band (a micro-rheometer at Y_m = Y_b reports its ell in its
        // analysis.toml, but does not move nu)
        if (!r.isShearCell() || r.hasBand()) continue;
        const auto& sc = r.profile.shearCell;
        const double window = sc.hB + sc.hM - 1.0;  // as the run's own summary
        const auto z = r.column("z_d"), ux = r.column("ux_d_per_t0"), uxErr = r.column("ux_d_per_t0_err");
        const SinhProfileFit fit = fitSinhProfile(z, ux, uxErr, -window, window);
        if (!fit.converged) continue;
        // Y_b re-expressed with the calibration's mu_c
        const double scale = sc.muC / muCInUse(cal, r);
        points.push_back({r.dir.string(), r.requireNumber("yield_bulk_measured") * scale,
                          r.requireNumber("yield_bulk_measured_err") * scale, fit.ell, fit.ellError});
    }
    return points;
}

void fitNonlocalCalibration(const std::vector<EllPoint>& points, Calibration& cal, const fs::path& out) {
    if (points.empty()) return;
    std::string csv = "# ell(Y_b) from shear cells without a band; kappa = d^2/ell^2, chi = 1 - |Y_b|; lengths in d\n"
                      "run,Y_b,Y_b_err,ell_d,ell_d_err,kappa,kappa_err,chi,chi_err\n";
    std::vector<ChiPoint> chi;
    std::vector<double> y, ell, ellErr;
    for (const auto& p : points) {
        if (!(std::abs(p.yieldBulk) < 1)) {
            cal.notes.push_back(fmt::format("{}: |Y_b| = {:.4g} >= 1, not a creeping bulk: left out", p.run, p.yieldBulk));
            continue;
        }
        const ChiPoint c = chiPointFromEll(p.ell, p.ellError, p.yieldBulk, p.yieldBulkError);
        chi.push_back(c);
        y.push_back(p.yieldBulk), ell.push_back(p.ell), ellErr.push_back(p.ellError);
        csv += fmt::format("{},{:.6g},{:.3g},{:.6g},{:.3g},{:.6g},{:.3g},{:.6g},{:.3g}\n", p.run, p.yieldBulk,
                           p.yieldBulkError, p.ell, p.ellError, c.kappa, c.kappaError, c.chi, c.chiError);
    }
    writeFileAtomically((out / "ell_points.csv").string(), csv);
    if (chi.size() >= 2) {
        cal.nu = fitNuFromChi(chi, 1.0);
        cal.nuSource = fmt::format("chi(kappa) fit of {} shear cells", chi.size());
    } else if (chi.size() == 1) {
        // one point fixes nu = chi / kappa; its error from the point's
        const ChiPoint& c = chi[0];
        NuFit one;
        one.nu = c.chi / c.kappa;
        one.nuError = one.nu * std::hypot(c.chiError / c.chi, c.kappaError / c.kappa);
        one.quality = {0.0, 1};
        cal.nu = one;
        cal.nuSource = "one shear cell (nu = chi / kappa)";
    }
    if (y.size() >= 3) cal.nearYield = fitNearYieldLaw({y, ell, ellErr});
    else cal.notes.push_back(fmt::format("near-yield law: {} shear cell(s), the fit needs at least 3", y.size()));
}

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

void writeCalibration(const Calibration& cal, const fs::path& out) {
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
        m.insert("form", fmt::format("phi(I) = phi_c - a I, fitted on I <= {}", phiFitMaxI));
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
    writeFileAtomically((out / "calibration.toml").string(),
                        formatToml(t, "dem2d calibration: reduced units (d, P_w, t0); errors one standard deviation"));

    // model curves for the plots
    std::string curves = "# calibration model curves; I and Y reduced, ell in d\nI,mu_model,phi_model\n";
    for (int k = 0; k <= 60; ++k) {
        const double i = 1e-4 * std::pow(10.0, k / 15.0);  // 1e-4 .. 1
        curves += fmt::format("{:.6g},{:.6g},{:.6g}\n", i, cal.mu ? (*cal.mu)(i) : c_nan, cal.phi ? (*cal.phi)(i) : c_nan);
    }
    writeFileAtomically((out / "mu_phi_model.csv").string(), curves);
    std::string ell = "Y,ell_nu_law_d,ell_near_yield_fit_d\n";
    for (int k = 0; k <= 98; ++k) {
        const double y = 0.01 * k;
        ell += fmt::format("{:.4g},{:.6g},{:.6g}\n", y, cal.nu ? std::sqrt(cal.nu->nu / (1 - y)) : c_nan,
                           cal.nearYield ? cal.nearYield->amplitude * std::pow(1 - y, -cal.nearYield->exponent) : c_nan);
    }
    writeFileAtomically((out / "ell_model.csv").string(), ell);
}

// ---- per-run models -------------------------------------------------------------------------

// ell(Y) of the linear theory from nu: d sqrt(nu / (1 - |Y|)).
double ellOf(const NuFit& nu, double y) { return std::sqrt(nu.nu / (1 - std::abs(y))); }

std::string analyseShearCell(const RunData& run, const Calibration& cal, const std::string& wallBoundary,
                             std::string& report) {
    const auto& sc = run.profile.shearCell;
    const double muC = muCInUse(cal, run);
    const auto z = run.column("z_d"), ux = run.column("ux_d_per_t0"), uxErr = run.column("ux_d_per_t0_err");
    const auto gd = run.column("gammadot_per_t0"), p = run.column("P_Pw"), phi = run.column("phi");
    const std::vector<double> y = yieldProfile(run, muC);

    toml::table t, measured, linear, solver;
    auto value = [](toml::table& into, const char* key, double v) { into.insert_or_assign(key, significant(v, 6)); };
    t.insert("kind", run.hasBand() ? "micro_rheometer" : "shear_cell");
    value(t, "mu_c", muC);
    t.insert("mu_source", cal.muSource);
    value(t, "nu", cal.nu ? cal.nu->nu : c_nan);
    t.insert("nu_source", cal.nuSource);

    // measured: where Y crosses 1 on each side, gammadot there, the bulk/band Y
    const double top = z.back(), bottom = z.front();
    const double zTop = valueWhereCrossing(z, z, y, 1.0, top - 1.0, 0.0);
    const double zBottom = valueWhereCrossing(z, z, y, 1.0, bottom + 1.0, 0.0);
    const double gbTop = valueWhereCrossing(z, gd, y, 1.0, top - 1.0, 0.0);
    const double gbBottom = valueWhereCrossing(z, gd, y, 1.0, bottom + 1.0, 0.0);
    const double gammadotB = 0.5 * (std::abs(gbTop) + std::abs(gbBottom));
    const double scale = sc.muC / muC;  // the run's Y used its profile mu_c
    const double yb = run.requireNumber("yield_bulk_measured") * scale;
    value(measured, "yield_bulk", yb);
    value(measured, "bulk_boundary_top_d", zTop);
    value(measured, "bulk_boundary_bottom_d", zBottom);
    value(measured, "gammadot_b_per_t0", gammadotB);
    const double window = sc.hB + sc.hM - 1.0;
    const double hBMeasured = 0.5 * (std::abs(zTop) + std::abs(zBottom)) - sc.hM;

    std::vector<double> linearGe(0), linearFluidity(0);
    MicroRheometerGeometry geometry;
    double gammadotM = c_nan;
    if (!run.hasBand()) {
        const SinhProfileFit fit = fitSinhProfile(z, ux, uxErr, -window, window);
        if (fit.converged) {
            insertMeasured(measured, "ell_d", fit.ell, fit.ellError);
            measured.insert("ell_fit_chi2_per_dof", significant(fit.chi2PerDof, 3));
            value(measured, "ell_fit_window_d", window);
        }
        if (cal.nu && std::abs(yb) < 1) {
            linear.insert("form", "ell = d sqrt(nu / (1 - Y_b))");
            value(linear, "ell_d", ellOf(*cal.nu, yb));
        } else if (cal.nu) {
            linear.insert("none", "|Y_b| >= 1: the bulk flows (ell diverges at yield)");
        }
    } else {
        if (run.uniformBulk()) {
            const SinhProfileFit fit = fitSinhProfile(z, ux, uxErr, -window, window);
            if (fit.converged) {
                insertMeasured(measured, "ell_d", fit.ell, fit.ellError);
                measured.insert("ell_fit_chi2_per_dof", significant(fit.chi2PerDof, 3));
                value(measured, "ell_fit_window_d", window);
            }
        }
        const double ym = run.requireNumber("yield_band_measured") * scale;
        // each side's model fit of the measured shear rate (block errors of gammadot itself, which
        // a common drift of u_x does not inflate): in the band gammadot = c cosh(z/ell_m); in the
        // bulk gammadot = a e^{s} + b e^{-s}, s = (|z| - H_m)/ell, with the calibrated ell(Y)
        // (linear least squares); without nu, constants (ell -> infinity)
        const auto gdErr = run.column("gammadot_per_t0_err");
        const double edge = 0.5 * sc.lineWidth;
        const double ellM = cal.nu ? ellOf(*cal.nu, ym) : INFINITY, ellB = cal.nu ? ellOf(*cal.nu, yb) : INFINITY;
        using Basis = std::function<double(double)>;
        const std::vector<Basis> bandBasis{[&](double x) { return std::isfinite(ellM) ? std::cosh(x / ellM) : 1.0; }};
        const LinearCombinationFit band = fitLinearCombination(bandBasis, z, gd, gdErr, -sc.hM + edge, sc.hM - edge);
        auto bandSlope = [&](double x) {
            const double c = std::isfinite(ellM) ? std::cosh(x / ellM) : 1.0;
            return std::pair{band.coefficients[0] * c, std::sqrt(band.covariance(0, 0)) * c};
        };
        struct SideSlope {
            double value = c_nan, error = c_nan;
        };
        auto bulkSlopeAtEdge = [&](double sign, double zFar) {
            SideSlope out;
            const std::vector<Basis> basis{
                [&](double x) { return std::isfinite(ellB) ? std::exp((std::abs(x) - sc.hM) / ellB) : 1.0; },
                [&](double x) { return std::exp(-(std::abs(x) - sc.hM) / ellB); }};
            const std::span<const Basis> used(basis.data(), std::isfinite(ellB) ? 2 : 1);
            const double lo = sign > 0 ? sc.hM + edge : zFar, hi = sign > 0 ? zFar : -sc.hM - edge;
            const LinearCombinationFit fit = fitLinearCombination(used, z, gd, gdErr, lo, hi);
            if (!fit.converged) return out;
            // gammadot at |z| = H_m: a + b
            if (std::isfinite(ellB)) {
                out.value = fit.coefficients[0] + fit.coefficients[1];
                out.error = std::sqrt(std::max(0.0, fit.covariance(0, 0) + fit.covariance(1, 1) + 2 * fit.covariance(0, 1)));
            } else {
                out.value = fit.coefficients[0];
                out.error = std::sqrt(fit.covariance(0, 0));
            }
            return out;
        };
        double gammadotMError = c_nan;
        if (band.converged) std::tie(gammadotM, gammadotMError) = bandSlope(0.0);
        const bool resolved = std::abs(gammadotM) > 2 * gammadotMError;
        value(measured, "yield_band", ym);
        value(measured, "h_b_measured_d", hBMeasured);  // |bulk boundary| - H_m
        insertMeasured(measured, "gammadot_m_per_t0", gammadotM, gammadotMError);
        measured.insert("gammadot_m_method",
                        "band fit of gammadot at z = 0 (" +
                            (std::isfinite(ellM) ? fmt::format("cosh with ell_m = {:.4g} d", ellM)
                                                 : std::string("straight line, no nu")) +
                            ")");
        measured.insert("gammadot_m_resolved", resolved);  // |gammadot_m| > 2 errors
        value(measured, "shear_rate_ratio", gammadotB / std::abs(gammadotM));  // gammadot_b / |gammadot_m|
        const SideSlope outerTop = bulkSlopeAtEdge(+1, zTop), outerBottom = bulkSlopeAtEdge(-1, zBottom);
        if (band.converged && std::isfinite(outerTop.value) && std::isfinite(outerBottom.value)) {
            double innerTop = 0, innerTopErr = 0;  // named, not a structured binding: captured below
            std::tie(innerTop, innerTopErr) = bandSlope(sc.hM);
            const double rTop = std::abs(outerTop.value / innerTop), rBottom = std::abs(outerBottom.value / innerTop);
            auto rError = [&](double r, const SideSlope& o) { return r * std::hypot(o.error / o.value, innerTopErr / innerTop); };
            measured.insert("R_convention", "R = |gammadot|(H_m+) / |gammadot|(H_m-): outer (bulk) side over inner "
                                            "(band) side, each from its side's fit (the paper quotes the reciprocal)");
            insertMeasured(measured, "R_top", rTop, rError(rTop, outerTop));
            insertMeasured(measured, "R_bottom", rBottom, rError(rBottom, outerBottom));
        } else {
            measured.insert("R_convention", "R not measured: a side's model fit failed (too few points in a zone)");
        }
        if (cal.nu && !(std::abs(yb) < 1 && std::abs(ym) < 1)) {
            linear.insert("none", "|Y_b| or |Y_m| >= 1: outside the creeping regime");
        } else if (cal.nu) {
            geometry = {sc.hM, hBMeasured, ellOf(*cal.nu, ym), ellOf(*cal.nu, yb), ym, yb};
            linear.insert("form", "ell(Y) = d sqrt(nu / (1 - |Y|)); H_b as measured; R outer / inner");
            value(linear, "ell_band_d", geometry.ellBand);
            value(linear, "ell_bulk_d", geometry.ellBulk);
            value(linear, "shear_rate_ratio_eq5", shearRateRatioEq5(geometry));
            value(linear, "shear_rate_ratio_exact", shearRateRatioExact(geometry));
            value(linear, "shear_rate_ratio_exact_fluidity", shearRateRatioExact(geometry, JoinCondition::Fluidity));
            value(linear, "R_gradient_expansion", discontinuityRatio(geometry, JoinCondition::GradientExpansion));
            value(linear, "R_fluidity", discontinuityRatio(geometry, JoinCondition::Fluidity));  // Y_b / |Y_m|
        }
    }

    // the full non-local model on the measured Y(z) and P(z), no adjustable parameter
    std::string csv;
    if (!cal.mu || !cal.nu) {
        solver.insert("status", "not run: needs mu(I) and nu (Lees-Edwards and bulk shear-cell runs, "
                                "--calibration or --mu-c/--mu-2/--i0/--nu)");
        report += fmt::format("{}: non-local model not run (no mu(I) or nu)\n", run.dir.string());
    } else {
        // the contiguous free-grain region around the middle (phi > 0.5, Y and P measured)
        std::size_t mid = 0;
        for (std::size_t k = 0; k < z.size(); ++k)
            if (std::abs(z[k]) < std::abs(z[mid])) mid = k;
        auto usable = [&](std::size_t k) { return phi[k] > 0.5 && std::isfinite(y[k]) && p[k] > 0; };
        std::size_t lo = mid, hi = mid;
        while (lo > 0 && usable(lo - 1)) --lo;
        while (hi + 1 < z.size() && usable(hi + 1)) ++hi;
        if (hi - lo < 4) throw std::runtime_error(run.dir.string() + ": fewer than 5 usable slabs for the non-local model");
        const std::vector<double> zs(z.begin() + static_cast<std::ptrdiff_t>(lo), z.begin() + static_cast<std::ptrdiff_t>(hi + 1));
        NonlocalProblem problem;
        problem.zBottom = zs.front(), problem.zTop = zs.back();
        problem.yieldAt = interpolatedProfile(zs, {y.begin() + static_cast<std::ptrdiff_t>(lo), y.begin() + static_cast<std::ptrdiff_t>(hi + 1)}, "Y(z)");
        problem.pressureAt = interpolatedProfile(zs, {p.begin() + static_cast<std::ptrdiff_t>(lo), p.begin() + static_cast<std::ptrdiff_t>(hi + 1)}, "P(z)");
        problem.mu = *cal.mu;
        problem.nu = cal.nu->nu;
        const auto measuredI = run.column("I");
        std::string boundaryNote;
        for (auto [end, k] : {std::pair{&problem.bottom, lo}, std::pair{&problem.top, hi}}) {
            double fixedI = 0;
            if (wallBoundary == "local") fixedI = localInertialNumber(*cal.mu, y[k]);
            else if (wallBoundary == "measured") fixedI = measuredI[k];
            if (std::isfinite(fixedI) && fixedI > 0) {
                *end = {true, fixedI};
                boundaryNote += fmt::format("I({:.4g}) = {:.4g}; ", z[k], fixedI);
            } else {
                boundaryNote += fmt::format("dI/dz = 0 at {:.4g}; ", z[k]);
            }
        }
        problem.density = grainDensityOf(run.profile);
        problem.zVelocityReference = 0;
        problem.velocityReference = valueAt(z, ux, 0.0);
        if (!std::isfinite(problem.velocityReference)) problem.velocityReference = 0;
        NonlocalSolverOptions options;
        options.points = 4 * (hi - lo) + 1;  // 4 grid points per slab
        const NonlocalSolution sol = solveNonlocal(problem, options);
        solver.insert("input", "Y(z), P(z) as measured; no adjustable parameter");
        solver.insert("wall_boundary", wallBoundary);
        solver.insert("boundaries", boundaryNote);
        solver.insert("converged", sol.converged);
        solver.insert("iterations", static_cast<std::int64_t>(sol.iterations));
        solver.insert("max_residual", significant(sol.residual, 3));
        solver.insert("message", sol.message);
        value(solver, "domain_bottom_d", problem.zBottom);
        value(solver, "domain_top_d", problem.zTop);
        solver.insert("grid_points", static_cast<std::int64_t>(options.points));
        if (sol.converged) {
            const double mTop = valueAt(sol.z, sol.shearRate, zTop), mBottom = valueAt(sol.z, sol.shearRate, zBottom);
            const double modelB = 0.5 * (std::abs(mTop) + std::abs(mBottom));
            value(solver, "gammadot_b_per_t0", modelB);  // at the measured bulk boundaries
            // grid check: the same problem on a grid twice as fine
            NonlocalSolverOptions fine = options;
            fine.points = 2 * (options.points - 1) + 1;
            const NonlocalSolution refined = solveNonlocal(problem, fine);
            if (refined.converged) {
                const double fineB = 0.5 * (std::abs(valueAt(refined.z, refined.shearRate, zTop)) +
                                            std::abs(valueAt(refined.z, refined.shearRate, zBottom)));
                double worst = 0;
                for (std::size_t k = 0; k < sol.z.size(); ++k)
                    if (sol.inertialNumber[k] > 0)
                        worst = std::max(worst, std::abs(refined.inertialNumber[2 * k] / sol.inertialNumber[k] - 1));
                // relative changes on a grid twice as fine
                solver.insert("grid_check_gammadot_b_change", significant(std::abs(fineB / modelB - 1), 3));
                solver.insert("grid_check_max_I_change", significant(worst, 3));
            } else {
                solver.insert("grid_check", "the finer grid did not converge: " + refined.message);
            }
            if (run.hasBand()) {
                const double modelM = valueAt(sol.z, sol.shearRate, 0.0);
                value(solver, "gammadot_m_per_t0", modelM);
                value(solver, "shear_rate_ratio", modelB / std::abs(modelM));
            } else {
                const SinhProfileFit fit = fitSinhProfile(sol.z, sol.velocity, {}, -window, window);
                if (fit.converged) value(solver, "ell_d", fit.ell);  // sinh fit of the model u_x, same window
            }
            report += fmt::format("{}: non-local model converged in {} iterations\n", run.dir.string(), sol.iterations);
            csv = "# dem2d non-local model on the measured Y(z) and P(z); z from the cell middle; linear-model shear "
                  "rates scaled to the measured gammadot_m (NaN outside the creeping zones)\n"
                  "z_d,Y_input,P_input_Pw,I_model,gammadot_model_per_t0,ux_model_d_per_t0,gammadot_linear_ge_per_t0,"
                  "gammadot_linear_fluidity_per_t0\n";
            for (std::size_t k = 0; k < sol.z.size(); ++k) {
                double ge = c_nan, fl = c_nan;
                if (run.hasBand() && cal.nu && std::abs(sol.z[k]) <= geometry.hM + geometry.hB && std::isfinite(gammadotM)) {
                    ge = linearShearRate(geometry, JoinCondition::GradientExpansion, gammadotM, sol.z[k]);
                    fl = linearShearRate(geometry, JoinCondition::Fluidity, gammadotM, sol.z[k]);
                }
                csv += fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}\n", sol.z[k],
                                   problem.yieldAt(sol.z[k]), problem.pressureAt(sol.z[k]), sol.inertialNumber[k],
                                   sol.shearRate[k], sol.velocity[k], ge, fl);
            }
        } else {
            report += fmt::format("{}: non-local model did NOT converge: {}\n", run.dir.string(), sol.message);
        }
    }
    t.insert("measured", std::move(measured));
    if (!linear.empty()) t.insert("linear_prediction", std::move(linear));
    t.insert("nonlocal_solver", std::move(solver));
    const std::string text = formatToml(t, "dem2d analysis of " + run.dir.string() + ": reduced units (d, P_w, t0)");
    writeFileAtomically((run.dir / "analysis.toml").string(), text);
    if (!csv.empty()) writeFileAtomically((run.dir / "model_profiles.csv").string(), csv);
    return text;
}

void plot(const std::string& mode, const fs::path& target, bool enabled) {
    if (!enabled) return;
    const std::string command = fmt::format("/usr/bin/python3 {}/scripts/plot_analysis.py {} '{}' > /dev/null 2>&1",
                                            DEM2D_SOURCE_DIR, mode, target.string());
    if (std::system(command.c_str()) != 0)
        fmt::print(stderr, "dem2d: warning: plotting failed (needs /usr/bin/python3 with matplotlib): {}\n", command);
}

}  // namespace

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

int analyzeRuns(const AnalyzeOptions& options) {
    if (options.runDirectories.empty()) throw std::runtime_error("analyze: no run directory given");
    if (options.wallBoundary != "local" && options.wallBoundary != "measured" && options.wallBoundary != "no-flux")
        throw std::runtime_error("analyze: unknown wall boundary '" + options.wallBoundary +
                                 "' (available: local, measured, no-flux)");
    std::vector<RunData> runs;
    for (const auto& d : options.runDirectories) runs.push_back(readRun(d));
    const fs::path out = options.outDirectory.empty()
                             ? fs::absolute(runs.front().dir).lexically_normal().parent_path() / "analysis"
                             : fs::path(options.outDirectory);
    fs::create_directories(out);

    Calibration cal = options.calibrationFile.empty() ? Calibration{} : loadCalibrationFile(options.calibrationFile);
    fitLeesEdwards(runs, cal, out);
    applyOverrides(options, cal);
    fitNonlocalCalibration(measureEllPoints(runs, cal), cal, out);
    applyOverrides(options, cal);  // an explicit nu wins over the fitted one
    writeCalibration(cal, out);
    plot("calibration", out, options.plots);

    std::string report;
    for (const auto& run : runs)
        if (run.isShearCell()) {
            analyseShearCell(run, cal, options.wallBoundary, report);
            plot("run", run.dir, options.plots);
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
        fmt::print("{}", report);
    }
    return 0;
}

}  // namespace dem2d
