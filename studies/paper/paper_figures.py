"""The paper's figures from the committed campaigns (issue 13): each as PNG + CSV, reduced units.

usage: /usr/bin/python3 -m studies.paper.paper_figures [--campaigns DIR] [--out DIR]

Reads, under DIR (default docs/results/campaigns):
  ell_of_Y/analysis_f*/ell_points.csv, ell_model.csv   Fig. 1c: ell(Y_b) and the nu law;
  microrheometer_Ym/<group>/<point>/                    Figs. 3d, 4, 5 (points analysed by
                                                        `dem2d analyze`: analysis.toml);
  microrheometer_Hb/<group>/<point>/ (when present)     Fig. 3b with the H_b = 19 d ladder.
  microrheometer_linearity/, microrheometer_linearity_controlled/ (when present)  Fig. 3a;
  microrheometer_seed2/ (when present)  a second seed in Figs. 3d and 5;
  microrheometer_Hm/<group>/<point>/ (when present)  Fig. 3c with the H_m = 2.5 d ladder.
Writes into --out (default docs/results/paper) fig1c_ell.{png,csv}, fig3d_rate_vs_Ym.{png,csv},
fig3b_collapse.{png,csv}, fig3a_linearity.{png,csv}, fig3c_band_width.{png,csv}, fig4_profiles.{png,csv}, fig5_R.{png,csv},
decay_fits.csv (property 3) and cpu_time.csv (each figure's campaigns and their core-hours). Every CSV is long format
(one row per plotted value: series, x, y, y_err) with a comment line naming the axes.

Model curves have no adjustable parameter: ell(Y) = sqrt(nu / (1 - |Y|)) d with the calibrated nu
of each friction (the calibration file each analysis names). Fig. 4's bulk curves are fits (the
paper's dashed lines: gammadot_+- free, ell fixed), computed here as `dem2d analyze` computes them
for R; the test `paper_figures.check` holds the two to the same numbers."""
from __future__ import annotations

from typing import Any

import csv
import argparse
import math
import tomllib
import os
import sys

import numpy as np

from dem2d.runs import read_csv_lists as read_csv
from dem2d.models import collapsed_rate, ell_of, eq5, ratio_exact
from .microrheometer_report import collect, load, nu_error
from dem2d.plotting import DPI, plt

Y_B = 0.9  # the paper's bulk yield parameter (every campaign here targets it)


class Figure:
    """A figure's plotted values, written as one long-format CSV next to its PNG."""

    def __init__(self, name: str, axes_note: str) -> None:
        self.name, self.axes_note = name, axes_note
        self.rows: list[tuple[str, float, float, float]] = []

    def add(self, series: Any, xs: Any, ys: Any, errors: Any = None) -> Any:
        errors = errors if errors is not None else [math.nan] * len(xs)
        for x, y, e in zip(xs, ys, errors):
            self.rows.append((series, x, y, e))

    def write_csv(self, out: Any) -> Any:
        with open(os.path.join(out, self.name + ".csv"), "w") as f:
            f.write(f"# {self.name} (python -m studies.paper.paper_figures): {self.axes_note}; reduced units (d, t0, P_w)\n")
            f.write("series,x,y,y_err\n")
            for series, x, y, e in self.rows:
                f.write(f"{series},{x:.6g},{y:.6g},{e:.6g}\n")


def finite(*values: Any) -> Any:
    return all(isinstance(v, float) and math.isfinite(v) or isinstance(v, int) for v in values)


# --- the side fits of Fig. 4 (the same as dem2d analyze's, for R) -------------------------------

def weighted_fit(basis: Any, z: Any, y: Any, err: Any, lo: Any, hi: Any) -> Any:
    """Linear least squares of y on the basis over lo <= z <= hi, weighted by 1/err where every
    error is positive (else unweighted), covariance scaled by chi2/dof when that exceeds 1 or the
    errors are not measured. Returns (coefficients, covariance) or None."""
    rows = [k for k in range(len(z)) if lo <= z[k] <= hi and math.isfinite(y[k])]
    measured = all(math.isfinite(err[k]) and err[k] > 0 for k in rows)
    if len(rows) <= len(basis):
        return None
    w = np.array([1.0 / err[k] if measured else 1.0 for k in rows])
    a = np.array([[f(z[k]) for f in basis] for k in rows]) * w[:, None]
    b = np.array([y[k] for k in rows]) * w
    coef, *_ = np.linalg.lstsq(a, b, rcond=None)
    chi2 = float(np.sum((a @ coef - b) ** 2)) / (len(rows) - len(basis))
    cov = np.linalg.inv(a.T @ a)
    if not measured or chi2 > 1:
        cov = cov * chi2
    return coef, cov


def side_fits(point: Any) -> Any:
    """Band fit c cosh(z/ell_m) and per-side bulk fits a e^s + b e^-s, s = (|z| - H_m)/ell, of the
    measured shear rate, with ell, ell_m of the analysis. Returns a dict with the fitted curves'
    functions and R (outer/inner) per side with errors."""
    prof, analysis, cell = point["profiles"], point["analysis"], point["cell"]
    measured, linear = analysis["measured"], analysis["linear_prediction"]
    z, g, ge = prof["z_d"], prof["gammadot_per_t0"], prof["gammadot_per_t0_err"]
    h_m, edge = cell["h_m"], 0.5 * cell["line_width"]
    ell_m, ell = linear["ell_band_d"], linear["ell_bulk_d"]
    band = weighted_fit([lambda x: math.cosh(x / ell_m)], z, g, ge, -h_m + edge, h_m - edge)
    c, c_err = band[0][0], math.sqrt(band[1][0, 0])
    inner, inner_err = c * math.cosh(h_m / ell_m), c_err * math.cosh(h_m / ell_m)
    out = {"band": lambda x: c * math.cosh(x / ell_m), "gammadot_m": c, "gammadot_m_err": c_err}
    basis = [lambda x: math.exp((abs(x) - h_m) / ell), lambda x: math.exp(-(abs(x) - h_m) / ell)]
    for side, lo, hi in (("top", h_m + edge, measured["bulk_boundary_top_d"]),
                         ("bottom", measured["bulk_boundary_bottom_d"], -h_m - edge)):
        coef, cov = weighted_fit(basis, z, g, ge, lo, hi)
        outer = coef[0] + coef[1]
        outer_err = math.sqrt(max(0.0, cov[0, 0] + cov[1, 1] + 2 * cov[0, 1]))
        r = abs(outer / inner)
        out[side] = (lambda a, b: lambda x: a * basis[0](x) + b * basis[1](x))(coef[0], coef[1])
        out[side + "_range"] = (lo, hi)
        out["R_" + side] = r
        out["R_" + side + "_err"] = r * math.hypot(outer_err / outer, inner_err / inner)
    return out


# --- loading ------------------------------------------------------------------------------------

def points_of(campaign: Any) -> Any:
    """Every analysed point of a campaign directory: the report's row plus its raw files."""
    if not os.path.isdir(campaign):
        return []
    points = []
    for row in collect(campaign):
        d = os.path.join(campaign, row["group"], row["point"])
        analysis = load(os.path.join(d, "analysis.toml"))
        points.append({"row": row, "dir": d, "analysis": analysis, "campaign": os.path.basename(os.path.normpath(campaign)),
                       "cell": load(os.path.join(d, "profile.toml"))["shear_cell"],
                       "profiles": read_csv(os.path.join(d, "profiles.csv")),
                       "nu": analysis["nu"], "nu_err": nu_error(analysis, campaign)})
    return points


def of_ym(points: Any) -> Any:
    """The Y_m campaign's points (Figs. 3d, 4, 5 and the decay fits: H_b = 19 d, 2H_m = 5 d)."""
    return [p for p in points if p["campaign"] == "microrheometer_Ym"]


def of_seed2(points: Any) -> Any:
    """The second seed's points (same geometry, controller acting): extra markers in Figs. 3d, 5."""
    return [p for p in points if p["campaign"] == "microrheometer_seed2"]


def ladder_f04(points: Any) -> Any:
    """The f = 0.4 ladder of the Y_m campaign: the H_b = 19 d, H_m = 2.5 d member of Figs. 3b, 3c."""
    return [p for p in of_ym(points) if p["row"]["group"] == "f0.4"]


def steady(row: Any) -> Any:
    return row["adaptive_met"] is True


def resolved(row: Any) -> bool:
    """The band rate beyond 2 of its errors (PROTOCOL.md section 3's rule for a condition, per run)."""
    return bool(abs(row["gammadot_m_per_t0"]) > 2 * row["gammadot_m_per_t0_err"])


def upper_limit(row: Any, ratio: str) -> float:
    """|gammadot_m| / gammadot_b of an unresolved point at its limit |gammadot_m| + 2 errors."""
    g, e = abs(row["gammadot_m_per_t0"]), row["gammadot_m_per_t0_err"]
    return float((g + 2 * e) / g / row[ratio])


def friction_nu(points: Any, friction: Any) -> Any:
    for p in points:
        if p["row"]["friction"] == friction:
            return p["nu"], p["nu_err"]
    return math.nan, math.nan


# --- figures ------------------------------------------------------------------------------------

def nu_of(calibration_path: str) -> tuple[float, float]:
    """nu and its error from an analysis' calibration.toml (wherever its table puts them)."""
    with open(calibration_path, "rb") as f:
        data = tomllib.load(f)
    tables = [data] + [v for v in data.values() if isinstance(v, dict)]
    for t in tables:
        if isinstance(t.get("nu"), (int, float)):
            return float(t["nu"]), float(t.get("nu_err", math.nan))
    return math.nan, math.nan


def fig1c(campaigns: Any, out: Any, plt: Any) -> Any:
    fig = Figure("fig1c_ell", "panel a: x = Y_b (measured), y = ell (d), series data_f*/nu_law_f*; panel b: x = kappa "
                 "= d^2/ell^2, y = chi = 1 - |Y_b|, series chi_kappa_f*/chi_fit_f* (chi = nu kappa)")
    fig_, (ax, bx) = plt.subplots(1, 2, figsize=(10, 4.2))
    for friction, colour, marker in (("0.0", "C3", "o"), ("0.4", "C2", "s")):
        base = os.path.join(campaigns, "ell_of_Y", f"analysis_f{friction}")
        pts, model = read_csv(os.path.join(base, "ell_points.csv"), True), read_csv(os.path.join(base, "ell_model.csv"), True)
        if pts is None or model is None:
            continue
        keep = [k for k in range(len(pts["ell_d"])) if pts["ell_d_err"][k] < 0.5 * pts["ell_d"][k]]
        x = [pts["Y_b"][k] for k in keep]
        y = [pts["ell_d"][k] for k in keep]
        e = [pts["ell_d_err"][k] for k in keep]
        ax.errorbar(x, y, yerr=e, fmt=marker, color=colour, capsize=3, label=f"DEM, f = {friction}")
        ax.plot(model["Y"], model["ell_nu_law_d"], "-", color=colour, lw=1, label=f"sqrt(nu / (1 - Y)), f = {friction}")
        fig.add(f"data_f{friction}", x, y, e)
        fig.add(f"nu_law_f{friction}", model["Y"], model["ell_nu_law_d"])
        # the paper's Fig. 1c inset: chi against kappa, the line chi = nu kappa through the origin
        kappa = [pts["kappa"][k] for k in keep]
        chi = [pts["chi"][k] for k in keep]
        bx.errorbar(kappa, chi, xerr=[pts["kappa_err"][k] for k in keep], yerr=[pts["chi_err"][k] for k in keep],
                    fmt=marker, color=colour, capsize=3, label=f"DEM, f = {friction}")
        fig.add(f"chi_kappa_f{friction}", kappa, chi, [pts["chi_err"][k] for k in keep])
        nu, nu_err = nu_of(os.path.join(base, "calibration.toml"))
        if math.isfinite(nu):
            line = [0.0, max(kappa) * 1.2]
            bx.plot(line, [nu * k for k in line], "-", color=colour, lw=1,
                    label=f"chi = nu kappa, nu = {nu:.2f} +- {nu_err:.2f}")
            fig.add(f"chi_fit_f{friction}", line, [nu * k for k in line])
    ax.set_xlabel("Y_b (reduced)")
    ax.set_ylabel("ell (d)")
    ax.set_ylim(0, 25)
    ax.set_xlim(0.4, 1.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("Fig. 1c: relaxation length (cells with error < 50 %)", fontsize=9)
    bx.set_xlabel("kappa = d^2 / ell^2")
    bx.set_ylabel("chi = 1 - |Y_b|")
    bx.set_xlim(left=0)
    bx.set_ylim(bottom=0)
    bx.grid(alpha=0.3)
    bx.legend(fontsize=7)
    bx.set_title("chi(kappa) (the paper's inset; nu of the committed analysis)", fontsize=9)
    save(plt, fig, out, fig_)


def model_curve(nu: Any, h_b: Any, h_m: Any, y_ms: Any, form: Any) -> Any:
    ell = ell_of(nu, Y_B)
    return [1.0 / form(h_b, h_m, ell, ell_of(nu, y)) for y in y_ms]


def fig3d(points: Any, out: Any, plt: Any) -> Any:
    seed2 = of_seed2(points)
    points = of_ym(points)
    fig = Figure("fig3d_rate_vs_Ym", "x = Y_m (measured), y = |gammadot_m| / gammadot_b; "
                 "boundary: gammadot_b where Y = 1, uniform: at the uniform bulk's edge")
    y_grid = [v / 100 for v in range(-85, 90)]
    fig_, axes = plt.subplots(1, 2, figsize=(11, 4.4), sharey=True)
    style = {0.4: ("C2", "s"), 0.0: ("C3", "o")}
    for ax, which in zip(axes, ("boundary", "uniform")):
        for friction, (colour, marker) in style.items():
            pts = sorted((p for p in points if p["row"]["friction"] == friction and p["row"]["h_b_target_d"] == 19.0),
                         key=lambda p: p["row"]["yield_band_measured"])
            if not pts:
                continue
            ratio = "ratio_measured" if which == "boundary" else "ratio_uniform_edge"
            for is_steady in (True, False):
                sel = [p["row"] for p in pts if steady(p["row"]) == is_steady and finite(p["row"][ratio])
                       and resolved(p["row"])]
                x = [r["yield_band_measured"] for r in sel]
                y = [1.0 / r[ratio] for r in sel]
                e = [r[ratio + "_err"] / r[ratio] ** 2 for r in sel]
                label = f"f = {friction}, {'steady' if is_steady else 'not steady'}"
                ax.errorbar(x, y, yerr=e, fmt=marker, color=colour, mfc=colour if is_steady else "none", capsize=3,
                            label=label)
                fig.add(f"{which}_f{friction}_{'steady' if is_steady else 'not_steady'}", x, y, e)
            # unresolved band rates (|gammadot_m| < 2 errors): upper limits at |gammadot_m| + 2 errors
            sel = [p["row"] for p in pts if finite(p["row"][ratio]) and not resolved(p["row"])]
            if sel:
                x = [r["yield_band_measured"] for r in sel]
                y = [upper_limit(r, ratio) for r in sel]
                ax.errorbar(x, y, yerr=[0.35 * v for v in y], uplims=True, fmt="v", color=colour, mfc="none",
                            label=f"f = {friction}, unresolved: upper limit")
                fig.add(f"{which}_f{friction}_upper_limit", x, y)
            # Eq. 5 at each point's own measured Y_b, Y_m and H_b (the curves below are at the targets)
            own = "ratio_eq5" if which == "boundary" else "ratio_eq5_uniform_edge"
            sel = [p["row"] for p in pts if finite(p["row"][own])]
            x = [r["yield_band_measured"] for r in sel]
            y = [1.0 / r[own] for r in sel]
            ax.plot(x, y, "x", color=colour, ms=6, label=f"Eq. 5 at the point's measured Y_b, Y_m, H_b, f = {friction}")
            fig.add(f"{which}_eq5_at_point_f{friction}", x, y)
            nu, dnu = friction_nu(pts, friction)
            h_b = (np.mean([p["row"]["h_b_measured_d"] for p in pts]) if which == "boundary"
                   else np.mean([p["row"]["h_b_uniform_d"] for p in pts]))
            h_m = pts[0]["cell"]["h_m"]
            curve = model_curve(nu, h_b, h_m, y_grid, eq5)
            ax.plot(y_grid, curve, "-", color=colour, lw=1, label=f"Eq. 5 at Y_b = 0.9, H_b = {h_b:.1f} d, f = {friction}")
            fig.add(f"{which}_eq5_f{friction}", y_grid, curve)
            exact = model_curve(nu, h_b, h_m, y_grid, ratio_exact)
            ax.plot(y_grid, exact, ":", color=colour, lw=1)
            fig.add(f"{which}_exact_f{friction}", y_grid, exact)
            if math.isfinite(dnu):
                lo, hi = model_curve(nu - dnu, h_b, h_m, y_grid, eq5), model_curve(nu + dnu, h_b, h_m, y_grid, eq5)
                ax.fill_between(y_grid, lo, hi, color=colour, alpha=0.12, lw=0)
                fig.add(f"{which}_eq5_nu_minus_sd_f{friction}", y_grid, lo)
                fig.add(f"{which}_eq5_nu_plus_sd_f{friction}", y_grid, hi)
        ratio = "ratio_measured" if which == "boundary" else "ratio_uniform_edge"
        sel = [p["row"] for p in seed2 if finite(p["row"][ratio])]
        if sel:
            x = [r["yield_band_measured"] for r in sel]
            y = [1.0 / r[ratio] for r in sel]
            e = [r[ratio + "_err"] / r[ratio] ** 2 for r in sel]
            ax.errorbar(x, y, yerr=e, fmt="D", color="C2", mfc="none", mew=1.5, ms=7, capsize=3,
                        label="f = 0.4, seed 2, controller acting")
            fig.add(f"{which}_f0.4_seed2", x, y, e)
        ax.set_yscale("log")
        ax.set_xlabel("Y_m (measured, reduced)")
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("|gammadot_m| / gammadot_b (reduced)")
    axes[0].set_title("gammadot_b where Y crosses 1 (the paper's definition)", fontsize=9)
    axes[1].set_title("gammadot_b at the uniform bulk's edge (Eq. 5's assumption)", fontsize=9)
    handles, labels = axes[0].get_legend_handles_labels()
    fig_.legend(handles, labels, fontsize=7, loc="lower center", ncol=4, bbox_to_anchor=(0.5, -0.02))
    fig_.suptitle("Fig. 3d: Y_b = 0.9, H_b = 19 d, 2H_m = 5 d; lines: Eq. 5 (solid, band: nu +- s.d.), "
                  "exact finite-H_b form (dotted); no adjustable parameter", fontsize=9)
    fig_.tight_layout(rect=(0, 0.1, 1, 1))
    save(plt, fig, out, fig_)


def fig3b(points: Any, out: Any, plt: Any) -> Any:
    points = ladder_f04(points) + [p for p in points if p["campaign"] == "microrheometer_Hb"]
    fig = Figure("fig3b_collapse", "x = Y_m (measured), y = |gammadot_m| / gammadot_B, "
                 "gammadot_B = gammadot_b exp(-H_b/ell), H_b and gammadot_b where Y crosses 1; raw: |gammadot_m|/gammadot_b")
    family = sorted({p["row"]["h_b_target_d"] for p in points})
    if len(family) < 2:
        return
    fig_, axes = plt.subplots(1, 2, figsize=(11, 4.4))
    for k, h_b in enumerate(family):
        pts = sorted((p for p in points if p["row"]["h_b_target_d"] == h_b and finite(p["row"]["ratio_measured"])),
                     key=lambda p: p["row"]["yield_band_measured"])
        for is_steady in (True, False):
            sel = [p["row"] for p in pts if steady(p["row"]) == is_steady]
            x = [r["yield_band_measured"] for r in sel]
            raw = [1.0 / r["ratio_measured"] for r in sel]
            raw_e = [r["ratio_measured_err"] / r["ratio_measured"] ** 2 for r in sel]
            factor = [math.exp(-r["h_b_measured_d"] / r["ell_bulk_d"]) for r in sel]
            y = [a / f for a, f in zip(raw, factor)]
            e = [a / f for a, f in zip(raw_e, factor)]
            tag = "steady" if is_steady else "not_steady"
            kw = dict(fmt="o", color=f"C{k}", mfc=f"C{k}" if is_steady else "none", capsize=3)
            axes[0].errorbar(x, raw, yerr=raw_e, label=f"H_b = {h_b:g} d, {tag.replace('_', ' ')}", **kw)
            axes[1].errorbar(x, y, yerr=e, **kw)
            fig.add(f"raw_Hb{h_b:g}_{tag}", x, raw, raw_e)
            fig.add(f"collapsed_Hb{h_b:g}_{tag}", x, y, e)
    nu, _ = friction_nu(points, 0.4)
    h_m = points[0]["cell"]["h_m"]
    y_grid = [v / 100 for v in range(-85, 90)]
    curve = [collapsed_rate(h_m, ell_of(nu, Y_B), ell_of(nu, y)) for y in y_grid]
    axes[1].plot(y_grid, curve, "-", color="k", lw=1, label="Eq. 5 without its H_b factor")
    fig.add("eq5_collapsed", y_grid, curve)
    for ax in axes:
        ax.set_yscale("log")
        ax.set_xlabel("Y_m (measured, reduced)")
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("|gammadot_m| / gammadot_b (reduced)")
    axes[1].set_ylabel("|gammadot_m| / gammadot_B (reduced)")
    axes[0].legend(fontsize=7)
    axes[1].legend(fontsize=7)
    fig_.suptitle("Fig. 3b: f = 0.4, Y_b = 0.9, 2H_m = 5 d; gammadot_B = gammadot_b exp(-H_b/ell), ell = ell(Y_b measured)",
                  fontsize=9)
    fig_.tight_layout()
    save(plt, fig, out, fig_)


def gammadot_b_sides(point: Any) -> tuple[float, float]:
    """gammadot_b at Y = 1 as the mean of the two walls' crossings and its error, half their
    difference (the standard error of two estimates); nan where the run lacks them."""
    with open(os.path.join(point["dir"], "summary.toml"), "rb") as f:
        s = tomllib.load(f)
    top, bottom = s.get("gammadot_b_top_per_t0"), s.get("gammadot_b_bottom_per_t0")
    if not isinstance(top, float) or not isinstance(bottom, float):
        return math.nan, math.nan
    return 0.5 * (top + bottom), 0.5 * abs(top - bottom)


def fig3a(points: Any, out: Any, plt: Any) -> Any:
    """Linearity: |gammadot_m| against gammadot_b over the wall speeds of one geometry and Y_m, the
    controlled series only (each wall speed from rest, the controller acting: the frozen-controller
    chain's points sit off their set points); gammadot_b with its two-wall error."""
    campaign, what = "microrheometer_linearity_controlled", "from rest, controller acting"
    pts = sorted((p for p in points if p["campaign"] == campaign), key=lambda p: p["row"]["gammadot_b_per_t0"])
    if len(pts) < 2:
        return
    fig = Figure("fig3a_linearity", "x = gammadot_b (1/t0, where Y crosses 1: the mean of the two walls' crossings), "
                 "y = |gammadot_m| (1/t0); series <campaign>_data (y_err: gammadot_m's; x errors in "
                 "<campaign>_gammadot_b_err as y), <campaign>_proportional (weighted least squares through 0)")
    ax = plt.figure(figsize=(6.4, 4.6)).gca()
    rows = [p["row"] for p in pts]
    sides = [gammadot_b_sides(p) for p in pts]
    xs = [x if math.isfinite(x) else r["gammadot_b_per_t0"] for (x, _), r in zip(sides, rows)]
    xe = [e for _, e in sides]
    ys = [abs(r["gammadot_m_per_t0"]) for r in rows]
    es = [r["gammadot_m_per_t0_err"] for r in rows]
    for p, x, y, e, ex in zip(pts, xs, ys, es, xe):
        r = p["row"]
        ax.errorbar([x], [y], yerr=[e], xerr=[ex] if math.isfinite(ex) else None, fmt="o", color="C1",
                    mfc="C1" if steady(r) else "none", capsize=3)
        ax.annotate(f"V = {p['cell']['wall_speed']:g}, Y_b = {r['yield_bulk_measured']:.3f}", (x, y), fontsize=6,
                    xytext=(4, 4), textcoords="offset points")
    fig.add(f"{campaign}_data", xs, ys, es)
    fig.add(f"{campaign}_gammadot_b_err", xs, xe)
    # the weights take both errors: var(y - s x) = e_y^2 + s^2 e_x^2, iterated from the y-only slope
    slope = sum(x * y / e ** 2 for x, y, e in zip(xs, ys, es)) / sum(x * x / e ** 2 for x, e in zip(xs, es))
    for _ in range(20):
        w = [1 / (e ** 2 + (slope * ex) ** 2 if math.isfinite(ex) else e ** 2) for e, ex in zip(es, xe)]
        slope = sum(wi * x * y for wi, x, y in zip(w, xs, ys)) / sum(wi * x * x for wi, x in zip(w, xs))
    chi2 = sum(wi * (y - slope * x) ** 2 for wi, x, y in zip(w, xs, ys)) / (len(rows) - 1)
    grid = [0, 1.15 * max(xs)]
    ax.plot(grid, [slope * g for g in grid], "-", color="C1", lw=1,
            label=f"{what}: |gammadot_m| = gammadot_b / {1 / slope:.3g}, chi2/dof {chi2:.2g} (both errors)")
    fig.add(f"{campaign}_proportional", grid, [slope * g for g in grid])
    c = pts[0]["cell"]
    title = f"Y_m = {c['yield_band']:g}, H_b = {c['h_b']:g} d, 2H_m = {2 * c['h_m']:g} d"
    ax.set_xlabel("gammadot_b (1/t0; error: half the two walls' difference)")
    ax.set_ylabel("|gammadot_m| (1/t0)")
    ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=6, loc="upper left")
    ax.set_title(f"Fig. 3a: f = 0.4, Y_b = 0.9 (target), {title}; open: not steady", fontsize=8)
    save(plt, fig, out)


def fig3c(points: Any, out: Any, plt: Any) -> Any:
    """Band width at a fixed cell, 2 (H_b + H_m) = 43 d: |gammadot_m| / gammadot_b against Y_m per
    H_m, with Eq. 5 at each (H_b, H_m) and the measured ell(Y_b)."""
    family = ladder_f04(points) + [p for p in points if p["campaign"] == "microrheometer_Hm"]
    widths = sorted({p["cell"]["h_m"] for p in family})
    if len(widths) < 2:
        return
    fig = Figure("fig3c_band_width", "x = Y_m (measured), y = |gammadot_m| / gammadot_b (gammadot_b where Y "
                 "crosses 1); series data_Hm<H_m>_<steady|not_steady>, eq5_Hm<H_m> (Y_b = 0.9, H_b as measured)")
    ax = plt.figure(figsize=(6, 4.4)).gca()
    nu, _ = friction_nu(family, 0.4)
    for k, h_m in enumerate(widths):
        pts = sorted((p for p in family if p["cell"]["h_m"] == h_m and p["row"]["yield_band_target"] >= 0.6
                      and finite(p["row"]["ratio_measured"])), key=lambda p: p["row"]["yield_band_measured"])
        for is_steady in (True, False):
            sel = [p["row"] for p in pts if steady(p["row"]) == is_steady]
            x = [r["yield_band_measured"] for r in sel]
            y = [1.0 / r["ratio_measured"] for r in sel]
            e = [r["ratio_measured_err"] / r["ratio_measured"] ** 2 for r in sel]
            ax.errorbar(x, y, yerr=e, fmt="o", color=f"C{k}", mfc=f"C{k}" if is_steady else "none", capsize=3,
                        label=f"H_m = {h_m:g} d (H_b = {pts[0]['cell']['h_b']:g} d), {'steady' if is_steady else 'not steady'}")
            fig.add(f"data_Hm{h_m:g}_{'steady' if is_steady else 'not_steady'}", x, y, e)
        h_b = np.mean([p["row"]["h_b_measured_d"] for p in pts])
        grid = [v / 100 for v in range(55, 91)]
        curve = model_curve(nu, h_b, h_m, grid, eq5)
        ax.plot(grid, curve, "-", color=f"C{k}", lw=1)
        fig.add(f"eq5_Hm{h_m:g}", grid, curve)
    log_axes_against_ym(ax, "|gammadot_m| / gammadot_b (reduced)",
                        "Fig. 3c: f = 0.4, Y_b = 0.9, 2(H_b + H_m) = 43 d; lines: Eq. 5")
    save(plt, fig, out)


def decay_selection(points: Any, friction: float, sign: int) -> list[Any]:
    """Property 3's points of one branch: the Y_m campaign's ladders at H_b = 19 d, Y_m of the
    branch's sign or Y_m = Y_b (shared by both branches), |gammadot_m| > 2 errors."""
    return [p for p in of_ym(points) if (r := p["row"])["friction"] == friction and r["h_b_target_d"] == 19.0
            and r["group"] not in ("rest", "from_bulk")
            and (sign * r["yield_band_target"] > 0 or r["yield_band_target"] == Y_B)
            and abs(r["gammadot_m_per_t0"]) > 2 * r["gammadot_m_per_t0_err"]]


def weighted_line(x: Any, y: Any, sigma: Any) -> tuple[float, float, float]:
    """Property 3's fit: y = a - k x by weighted least squares, the covariance scaled by chi2/dof
    where that exceeds 1. Returns (k, its error, chi2/dof; nan without dof)."""
    xa, w = np.asarray(x, float), 1 / np.asarray(sigma, float)
    a = np.vstack([np.ones_like(xa), -xa]).T * w[:, None]
    coef, *_ = np.linalg.lstsq(a, np.asarray(y) * w, rcond=None)
    resid = a @ coef - np.asarray(y) * w
    dof = len(xa) - 2
    chi2 = float(resid @ resid) / dof if dof else math.nan
    cov = np.linalg.inv(a.T @ a) * max(1.0, chi2 if dof else 1.0)
    return float(coef[1]), math.sqrt(cov[1, 1]), chi2


def decay_fits(points: Any, out: Any) -> Any:
    """Property 3: |gammadot_m| / gammadot_b ~ exp(-k (1 - |Y_m|)) per friction and sign of Y_m
    (Y_m = Y_b shared by both branches), from the points whose gammadot_m is resolved (> 2 errors),
    weighted by their relative errors; Eq. 5 at the same points fitted the same way."""
    rows = []
    for friction in (0.4, 0.0):
        for branch, sign in (("Y_m>0", 1), ("Y_m<0", -1)):
            sel = [p["row"] for p in decay_selection(points, friction, sign)]
            if len(sel) < 3:
                continue
            x = np.array([1 - abs(r["yield_band_measured"]) for r in sel])
            y = np.log([1 / r["ratio_measured"] for r in sel])
            k, k_err, chi2 = weighted_line(x, y, [r["gammadot_m_per_t0_err"] / abs(r["gammadot_m_per_t0"]) for r in sel])
            model = np.polyfit(x, np.log([1 / r["ratio_eq5"] for r in sel]), 1)
            rows.append((friction, branch, len(sel), k, k_err, -model[0], chi2, min(x), max(x)))
    with open(os.path.join(out, "decay_fits.csv"), "w") as f:
        f.write("# property 3: |gammadot_m|/gammadot_b ~ exp(-k (1 - |Y_m|)), H_b = 19 d, points with "
                "|gammadot_m| > 2 errors (python -m studies.paper.paper_figures); k_eq5: the same fit of Eq. 5 at those points\n")
        f.write("friction,branch,points,k,k_err,k_eq5,chi2_per_dof,x_min,x_max\n")
        for r in rows:
            f.write(",".join(str(v) if isinstance(v, (int, str)) else f"{v:.4g}" for v in r) + "\n")
    return rows


def fig4_points(points: Any) -> Any:
    """The Fig. 4 pair (f = 0.4, Y_m = 0.6 and -0.5): the ladder's points where done, else the
    longest-averaged other protocol."""
    chosen, points = [], of_ym(points)
    for target in (0.6, -0.5):
        cands = [p for p in points if p["row"]["friction"] == 0.4 and p["row"]["h_b_target_d"] == 19.0
                 and p["row"]["yield_band_target"] == target]
        if cands:
            chosen.append(max(cands, key=lambda p: (p["row"]["group"] == "f0.4", p["row"]["averaged_t0"])))
    return chosen


def fig4(points: Any, out: Any, plt: Any) -> Any:
    fig = Figure("fig4_profiles", "x = z (d, from the cell middle), y = gammadot (1/t0) or phi; series "
                 "<point>_data, _band_model (Eq. 3, amplitude from the band fit), _bulk_fit_top/bottom (Eq. 4, "
                 "gammadot_+- fitted, ell fixed), _phi")
    chosen = fig4_points(points)
    if not chosen:
        return
    fig_, axes = plt.subplots(2, len(chosen), figsize=(5.5 * len(chosen), 7.5), sharex=True, squeeze=False)
    for col, p in enumerate(chosen):
        prof, cell, row = p["profiles"], p["cell"], p["row"]
        fits = side_fits(p)
        tag = f"{row['group']}_Ym{row['yield_band_target']:g}"
        z = prof["z_d"]
        lo_b, hi_t = fits["bottom_range"][0], fits["top_range"][1]
        keep = [k for k in range(len(z)) if lo_b - 3 <= z[k] <= hi_t + 3 and math.isfinite(prof["gammadot_per_t0"][k])]
        zs = [z[k] for k in keep]
        ax = axes[0][col]
        g = [prof["gammadot_per_t0"][k] for k in keep]
        ge = [prof["gammadot_per_t0_err"][k] for k in keep]
        ax.errorbar(zs, g, yerr=ge, fmt=".", color="C0", ms=4, lw=0.6, label="DEM")
        fig.add(f"{tag}_data", zs, g, ge)
        h_m = cell["h_m"]
        zb = list(np.linspace(-h_m, h_m, 41))
        band = [fits["band"](x) for x in zb]
        ax.plot(zb, band, "-", color="C1", lw=1.5, label=f"band model, ell_m = {p['analysis']['linear_prediction']['ell_band_d']:.2f} d")
        fig.add(f"{tag}_band_model", zb, band)
        for side in ("top", "bottom"):
            lo, hi = fits[side + "_range"]
            zz = list(np.linspace(lo, hi, 60))
            yy = [fits[side](x) for x in zz]
            ax.plot(zz, yy, "--", color="C2", lw=1.2,
                    label=f"bulk fit, ell = {p['analysis']['linear_prediction']['ell_bulk_d']:.2f} d" if side == "top" else None)
            fig.add(f"{tag}_bulk_fit_{side}", zz, yy)
        ax.axhline(0, color="k", lw=0.5)
        for s in (-1, 1):
            ax.axvspan(s * h_m - 0.5 * cell["line_width"], s * h_m + 0.5 * cell["line_width"], color="0.85", lw=0)
        ax.set_ylabel("gammadot (1/t0)")
        ax.set_yscale("symlog", linthresh=max(1e-5, 2 * abs(fits["gammadot_m"])))
        ax.set_title(f"Y_m = {row['yield_band_measured']:.2f} (target {row['yield_band_target']:g}, {row['group']}), "
                     f"Y_b = {row['yield_bulk_measured']:.3f}; R top {fits['R_top']:.2g} +- {fits['R_top_err']:.1g}, "
                     f"bottom {fits['R_bottom']:.2g} +- {fits['R_bottom_err']:.1g}", fontsize=8)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        ax = axes[1][col]
        phi = [prof["phi"][k] for k in keep]
        pe = [prof["phi_err"][k] for k in keep]
        ax.errorbar(zs, phi, yerr=pe, fmt=".", color="C0", ms=4, lw=0.6)
        fig.add(f"{tag}_phi", zs, phi, pe)
        for s in (-1, 1):
            ax.axvspan(s * h_m - 0.5 * cell["line_width"], s * h_m + 0.5 * cell["line_width"], color="0.85", lw=0)
        ax.set_xlabel("z (d)")
        ax.set_ylabel("phi")
        ax.grid(alpha=0.3)
    fig_.suptitle("Fig. 4: f = 0.4, Y_b = 0.9, H_b = 19 d, 2H_m = 5 d; grey: the force lines; R = outer / inner; "
                  "gammadot on a symmetric log axis (linear within 2 |gammadot_m| of 0)",
                  fontsize=9)
    fig_.tight_layout()
    save(plt, fig, out, fig_)


def fig5(points: Any, out: Any, plt: Any) -> Any:
    seed2 = [p["row"] for p in of_seed2(points) if finite(p["row"]["R_top"], p["row"]["R_bottom"])]
    points = of_ym(points)
    fig = Figure("fig5_R", "x = Y_m (measured), y = R = |gammadot|(H_m+) / |gammadot|(H_m-) (outer over inner; "
                 "the paper quotes the reciprocal), mean of the two sides weighted by their errors")
    ax = plt.figure(figsize=(6, 4.4)).gca()
    for friction, (colour, marker) in {0.4: ("C2", "s"), 0.0: ("C3", "o")}.items():
        pts = sorted((p for p in points if p["row"]["friction"] == friction and p["row"]["h_b_target_d"] == 19.0
                      and finite(p["row"]["R_top"], p["row"]["R_bottom"])), key=lambda p: p["row"]["yield_band_measured"])
        for is_steady in (True, False):
            sel = [p["row"] for p in pts if steady(p["row"]) == is_steady]
            x = [r["yield_band_measured"] for r in sel]
            y, e = [mean_R(r)[0] for r in sel], [mean_R(r)[1] for r in sel]
            ax.errorbar(x, y, yerr=e, fmt=marker, color=colour, mfc=colour if is_steady else "none", capsize=3,
                        label=f"f = {friction}, {'steady' if is_steady else 'not steady'}")
            fig.add(f"f{friction}_{'steady' if is_steady else 'not_steady'}", x, y, e)
    if seed2:
        x = [r["yield_band_measured"] for r in seed2]
        y, e = [mean_R(r)[0] for r in seed2], [mean_R(r)[1] for r in seed2]
        ax.errorbar(x, y, yerr=e, fmt="D", color="C2", mfc="none", mew=1.5, capsize=3, label="f = 0.4, seed 2")
        fig.add("f0.4_seed2", x, y, e)
    y_grid = [v / 100 for v in range(-85, 90) if v != 0]
    ax.axhline(1, color="k", lw=2, label="gradient expansion: R = 1")
    fluid = [Y_B / abs(y) for y in y_grid]
    ax.plot(y_grid, fluid, ":", color="k", label="fluidity: R = Y_b / |Y_m|")
    fig.add("gradient_expansion", [y_grid[0], y_grid[-1]], [1.0, 1.0])
    fig.add("fluidity", y_grid, fluid)
    ax.set_ylim(0.1, 30)
    log_axes_against_ym(ax, "R (outer / inner)", "Fig. 5: Y_b = 0.9, H_b = 19 d, 2H_m = 5 d")
    save(plt, fig, out)


def log_axes_against_ym(ax: Any, ylabel: Any, title: Any) -> Any:
    """A single-panel figure's axes: log y against the measured Y_m, grid, legend, title."""
    ax.set_yscale("log")
    ax.set_xlabel("Y_m (measured, reduced)")
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=7)
    ax.set_title(title, fontsize=9)


def mean_R(row: Any) -> Any:
    """R of a point: the two sides' values weighted by their errors, and its error."""
    w = [1 / row["R_top_err"] ** 2, 1 / row["R_bottom_err"] ** 2]
    return (w[0] * row["R_top"] + w[1] * row["R_bottom"]) / sum(w), 1 / math.sqrt(sum(w))


def save(plt: Any, fig: Any, out: Any, handle: Any = None) -> Any:
    fig.write_csv(out)
    (handle or plt.gcf()).savefig(os.path.join(out, fig.name + ".png"), dpi=DPI, bbox_inches="tight")
    plt.close("all")


# The campaigns (and groups; None: all of it) each figure is drawn from, as the figures above select
# them: the CPU time behind a figure is theirs (campaign.csv's wall_time_s, one core per point).
FIGURE_SOURCES: dict[str, list[tuple[str, str | None]]] = {
    "fig1c_ell": [("ell_of_Y", None), ("calibration", None)],
    "fig3a_linearity": [("microrheometer_linearity_controlled", None)],
    "fig3b_collapse": [("microrheometer_Ym", "f0.4"), ("microrheometer_Hb", None)],
    "fig3c_band_width": [("microrheometer_Ym", "f0.4"), ("microrheometer_Hm", None)],
    "fig3d_rate_vs_Ym": [("microrheometer_Ym", None), ("microrheometer_seed2", None)],
    "fig4_profiles": [("microrheometer_Ym", None)],
    "fig5_R": [("microrheometer_Ym", None), ("microrheometer_seed2", None)],
    "decay_fits": [("microrheometer_Ym", "f0.4"), ("microrheometer_Ym", "f0.0")],
}


def campaign_seconds(campaigns: str, campaign: str, group: str | None) -> tuple[int, float]:
    """Points and core-seconds of a campaign (or one group of it) from its campaign.csv."""
    path = os.path.join(campaigns, campaign, "campaign.csv")
    if not os.path.exists(path):
        return 0, 0.0
    with open(path) as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))
                if group is None or r["group"] == group]
    times = [float(r["wall_time_s"]) for r in rows if r.get("wall_time_s")]
    return len(times), sum(times)


def figure_costs(campaigns: str, out: str) -> list[tuple[str, str, int, float]]:
    """Each figure's campaigns, points and core-hours, into cpu_time.csv."""
    table = []
    for figure, sources in FIGURE_SOURCES.items():
        counts = [campaign_seconds(campaigns, c, g) for c, g in sources]
        names = " + ".join(c if g is None else f"{c}/{g}" for c, g in sources)
        table.append((figure, names, sum(n for n, _ in counts), sum(t for _, t in counts) / 3600))
    with open(os.path.join(out, "cpu_time.csv"), "w", newline="") as f:
        f.write("# the CPU time behind each figure: its campaigns' points, one core each (campaign.csv wall_time_s)\n")
        writer = csv.writer(f)
        writer.writerow(["figure", "campaigns", "points", "core_hours"])
        writer.writerows((fig, names, n, f"{h:.2f}") for fig, names, n, h in table)
    return table


def main(argv: list[str] | None = None) -> None:
    root = os.getcwd()  # the defaults are the repository's directories, seen from its root
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--campaigns", default=os.path.join(root, "docs", "results", "campaigns"))
    parser.add_argument("--out", default=os.path.join(root, "docs", "results", "paper"))
    parser.add_argument("--check", action="store_true",
                        help="compare the side fits (R, gammadot_m), Eq. 5 and the exact form with dem2d analyze's "
                        "numbers of every point; exit 1 on a difference")
    args = parser.parse_args(argv)
    points = points_of(os.path.join(args.campaigns, "microrheometer_Ym"))
    points += points_of(os.path.join(args.campaigns, "microrheometer_Hb"))
    points += points_of(os.path.join(args.campaigns, "microrheometer_linearity"))
    for name in ("microrheometer_Hm", "microrheometer_linearity_controlled", "microrheometer_seed2"):
        points += points_of(os.path.join(args.campaigns, name))
    if not points:
        sys.exit(f"{args.campaigns}: no analysed micro-rheometer point")
    if args.check:
        worst = 0.0
        for p in points:
            fits, m, lin = side_fits(p), p["analysis"]["measured"], p["analysis"]["linear_prediction"]
            args_ = (m["h_b_measured_d"], p["cell"]["h_m"], lin["ell_bulk_d"], lin["ell_band_d"])
            pairs = [(fits["R_top"], m["R_top"]), (fits["R_bottom"], m["R_bottom"]),
                     (fits["gammadot_m"], m["gammadot_m_per_t0"]),
                     (eq5(*args_), lin["shear_rate_ratio_eq5"]), (ratio_exact(*args_), lin["shear_rate_ratio_exact"])]
            worst = max([worst] + [abs(mine - theirs) / abs(theirs) for mine, theirs in pairs])
        print(f"side fits, Eq. 5 and the exact form against dem2d analyze over {len(points)} points: "
              f"largest relative difference {worst:.2e}")
        # 1e-3: ell and the bulk boundaries come from analysis.toml at 6 significant digits, and a side
        # whose two exponentials nearly cancel (R ~ 0.03) amplifies that rounding ~100-fold
        sys.exit(0 if worst < 1e-3 else 1)
    os.makedirs(args.out, exist_ok=True)
    fig1c(args.campaigns, args.out, plt)
    fig3d(points, args.out, plt)
    fig3b(points, args.out, plt)
    fig3a(points, args.out, plt)
    fig3c(points, args.out, plt)
    for r in decay_fits(points, args.out):
        print(f"decay f = {r[0]} {r[1]}: k = {r[3]:.3g} +- {r[4]:.2g} over {r[2]} points (Eq. 5 there: {r[5]:.3g})")
    fig4(points, args.out, plt)
    fig5(points, args.out, plt)
    for figure, names, n, hours in figure_costs(args.campaigns, args.out):
        print(f"{figure}: {n} points, {hours:.2f} core-hours ({names})")
    print(f"figures of {len(points)} points written into {args.out}")


if __name__ == "__main__":
    main()
