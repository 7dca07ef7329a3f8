"""mu_c settled (issue 22, docs/results/paper/PROTOCOL.md section 1): the critical friction of each
friction's Lees-Edwards calibration points from three fit forms on the same accepted points,

  (a) mu = mu_c + (mu_2 - mu_c) / (1 + I_0 / I)   on every I   (the paper's form: the convention)
  (b) mu = mu_c + a I^alpha                        on every I
  (c) mu = mu_c + b I                              on I <= 0.005,

each weighted by the runs' blocking errors, its error scaled by sqrt(chi^2/dof) where that is > 1
(as dem2d analyze does). The systematic of mu_c is half the range of the three,
added in quadrature to form (a)'s statistical error. For f = 0 the protocol takes the form with the
smallest chi^2/dof that is <= 2, else (b).

Accepted points (the protocol's rule): pressure_settled, steady_state, and the mean pressure within
1 % of the imposed one; the others are listed and left out.

mu_c also where ell diverges: ell = A (mu_ell - x)^(-n) fitted free on the shear cells given with
--cells (no band, or Y_m = Y_b), x = tau / P_b = Y_b (measured) x the mu_c the run used. mu_ell is
compared with mu_c(a), not used as the convention.

usage: /usr/bin/python3 -m studies.paper.mu_c_forms CAMPAIGN_DIR [--cells DIR ...] [--out DIR]
Writes mu_c.toml and mu_c_forms.png into --out (default: CAMPAIGN_DIR/mu_c).
"""
from __future__ import annotations

import argparse
import glob
import math
import os
from dataclasses import dataclass, field
from typing import Any, Callable

import numpy as np
from scipy.optimize import curve_fit

from dem2d.plotting import plt, save
from dem2d.runs import read_toml

LINEAR_MAX_I = 0.005  # form (c)'s range
PRESSURE_TOLERANCE = 0.01


@dataclass
class Point:
    run: str
    friction: float
    inertial: float
    mu: float
    mu_err: float
    accepted: bool
    why: str = ""


@dataclass
class FormFit:
    form: str
    mu_c: float
    mu_c_err: float
    chi2_per_dof: float
    points: int
    params: dict[str, float] = field(default_factory=dict)


def form_a(i: Any, mu_c: float, mu_2: float, i_0: float) -> Any:
    return mu_c + (mu_2 - mu_c) / (1 + i_0 / i)


def form_b(i: Any, mu_c: float, a: float, alpha: float) -> Any:
    return mu_c + a * np.power(i, alpha)


def form_c(i: Any, mu_c: float, b: float) -> Any:
    return mu_c + b * i


FORMS: dict[str, tuple[Callable[..., Any], list[str], float]] = {
    "a": (form_a, ["mu_c", "mu_2", "I_0"], math.inf),
    "b": (form_b, ["mu_c", "a", "alpha"], math.inf),
    "c": (form_c, ["mu_c", "b"], LINEAR_MAX_I),
}


def load_points(directory: str) -> list[Point]:
    """Every completed Lees-Edwards run under the campaign directory, judged by the protocol's rule."""
    points = []
    for path in sorted(glob.glob(os.path.join(directory, "*", "*", "summary.toml"))):
        s = read_toml(path)
        if not str(s.get("status", "")).startswith("completed"):
            continue
        p = read_toml(os.path.join(os.path.dirname(path), "profile.toml"))
        if p["scene"]["type"] != "lees_edwards":
            continue
        why = []
        if s.get("pressure_settled") is not True:
            why.append("pressure not settled")
        if s.get("steady_state") is not True:
            why.append("not steady: " + str(s.get("steady_state_failed", "")))
        imposed = p["scene"]["pressure"]
        if abs(s["pressure_box_Pw"] - imposed) > PRESSURE_TOLERANCE * imposed:
            why.append(f"pressure {s['pressure_box_Pw']:.4g} P_w, imposed {imposed:g}")
        points.append(Point(os.path.relpath(os.path.dirname(path), directory), p["contact"]["friction"],
                            s["inertial_number"], s["mu"], s["mu_err"], not why, "; ".join(why)))
    return points


def fit_form(name: str, points: list[Point]) -> FormFit | None:
    function, names, max_i = FORMS[name]
    used = [p for p in points if p.accepted and p.inertial <= max_i * (1 + 1e-3)]  # measured I: 0.00500002
    if len(used) <= len(names):
        return None
    i = np.array([p.inertial for p in used])
    mu = np.array([p.mu for p in used])
    err = np.array([p.mu_err for p in used])
    start = {"a": [mu.min(), mu.max() + 0.2, 0.1], "b": [mu.min() - 0.01, 0.5, 0.5], "c": [mu.min(), 1.0]}[name]
    try:
        values, cov = curve_fit(function, i, mu, p0=start, sigma=err, absolute_sigma=True, maxfev=20000)
    except RuntimeError:
        return None
    chi2 = float(np.sum(((mu - function(i, *values)) / err) ** 2))
    dof = len(used) - len(names)
    # the error scaled by sqrt(chi2/dof) where the form fits worse than the errors say (as dem2d analyze)
    scale = max(1.0, math.sqrt(chi2 / dof))
    return FormFit(name, float(values[0]), float(math.sqrt(cov[0, 0])) * scale, chi2 / dof, len(used),
                   {n: float(v) for n, v in zip(names, values)})


@dataclass
class EllPoint:
    run: str
    friction: float
    x: float  # tau / P_b
    ell: float
    ell_err: float


def load_cells(directories: list[str]) -> list[EllPoint]:
    """The cells' ell against tau / P_b, from every completed shear cell without a band or at Y_m = Y_b."""
    cells = []
    for directory in directories:
        for path in sorted(glob.glob(os.path.join(directory, "**", "summary.toml"), recursive=True)):
            s = read_toml(path)
            if not str(s.get("status", "")).startswith("completed") or "ell_d" not in s:
                continue
            p = read_toml(os.path.join(os.path.dirname(path), "profile.toml"))
            cell = p.get("shear_cell", {})
            if p["scene"]["type"] == "microrheometer" and cell.get("yield_band") != cell.get("yield_bulk"):
                continue
            cells.append(EllPoint(os.path.relpath(os.path.dirname(path), directory), p["contact"]["friction"],
                                  s["yield_bulk_measured"] * cell["mu_c"], s["ell_d"], s["ell_d_err"]))
    return cells


def ell_law(x: Any, a: float, mu_ell: float, n: float) -> Any:
    return a * np.power(np.maximum(mu_ell - x, 1e-12), -n)


def fit_ell_divergence(cells: list[EllPoint]) -> dict[str, float] | None:
    """mu_ell, A and n of ell = A (mu_ell - x)^(-n), free; errors chi2-scaled as the forms'."""
    if len(cells) <= 3:
        return None
    x = np.array([c.x for c in cells])
    ell = np.array([c.ell for c in cells])
    err = np.array([c.ell_err for c in cells])
    try:
        values, cov = curve_fit(ell_law, x, ell, p0=[2.0, x.max() * 1.05, 0.5], sigma=err, absolute_sigma=True,
                                bounds=([0, x.max() + 1e-6, 0], [np.inf, 10 * x.max(), 5]), maxfev=20000)
    except (RuntimeError, ValueError):
        return None
    chi2 = float(np.sum(((ell - ell_law(x, *values)) / err) ** 2))
    dof = len(cells) - 3
    scale = max(1.0, math.sqrt(chi2 / dof))
    errs = np.sqrt(np.diag(cov)) * scale
    # mu_ell on its lower bound (just above the largest x): the cells show no divergence to fit
    at_bound = float(values[1] - x.max() < 1e-4)
    return {"at_bound": at_bound, "mu_ell": float(values[1]), "mu_ell_err": float(errs[1]), "A": float(values[0]), "A_err": float(errs[0]),
            "n": float(values[2]), "n_err": float(errs[2]), "chi2_per_dof": chi2 / dof, "cells": len(cells)}


def settle(fits: dict[str, FormFit], frictionless: bool) -> dict[str, Any]:
    """The convention and its total error: form (a) (f > 0) or the protocol's f = 0 rule."""
    values = [f.mu_c for f in fits.values()]
    systematic = 0.5 * (max(values) - min(values)) if len(values) >= 2 else math.nan
    if frictionless:
        good = sorted((f for f in fits.values() if f.chi2_per_dof <= 2), key=lambda f: f.chi2_per_dof)
        if good:
            chosen, statistical, rule = good[0], good[0].mu_c_err, "the form with the smallest chi2/dof <= 2"
        else:
            chosen, statistical = fits["b"], fits["b"].mu_c_err  # already scaled by sqrt(chi2/dof)
            rule = "no form with chi2/dof <= 2: form (b), its error scaled by sqrt(chi2/dof)"
    else:
        chosen, statistical, rule = fits["a"], fits["a"].mu_c_err, "form (a), the paper's"
    return {"form": chosen.form, "rule": rule, "mu_c": chosen.mu_c, "statistical_err": statistical,
            "systematic": systematic, "total_err": math.hypot(statistical, systematic)}


def toml_text(results: dict[float, dict[str, Any]], points: list[Point]) -> str:
    lines = ["# mu_c from three fit forms (python -m studies.paper.mu_c_forms); reduced units; errors one s.d.",
             "# (a) mu_c + (mu_2 - mu_c)/(1 + I_0/I), (b) mu_c + a I^alpha, (c) mu_c + b I on I <= 0.005"]
    for friction, r in sorted(results.items(), reverse=True):
        lines.append(f"\n[friction_{friction:g}]")
        for key in ("form", "rule"):
            lines.append(f"{key} = {r['settled'][key]!r}")
        for key in ("mu_c", "statistical_err", "systematic", "total_err"):
            lines.append(f"{key} = {r['settled'][key]:.6g}")
        left_out = [f"{p.run}: {p.why}" for p in points if p.friction == friction and not p.accepted]
        lines.append("left_out = [" + ", ".join(repr(x) for x in left_out) + "]")
        if r.get("ell_divergence"):
            lines.append(f"\n[friction_{friction:g}.ell_divergence]")
            lines.append("form = 'ell = A (mu_ell - x)^(-n), x = tau / P_b'")
            lines.extend(f"{k} = {v:.6g}" for k, v in r["ell_divergence"].items())
        for fit in r["fits"].values():
            lines.append(f"\n[friction_{friction:g}.form_{fit.form}]")
            lines.append(f"mu_c = {fit.mu_c:.6g}\nmu_c_err = {fit.mu_c_err:.3g}\nchi2_per_dof = {fit.chi2_per_dof:.4g}"
                         f"\npoints = {fit.points}")
            lines.extend(f"{k} = {v:.6g}" for k, v in fit.params.items() if k != "mu_c")
    return "\n".join(lines) + "\n"


def plot(results: dict[float, dict[str, Any]], points: list[Point], path: str) -> None:
    fig, axes = plt.subplots(1, len(results), figsize=(4.6 * len(results), 3.8), squeeze=False)
    for ax, (friction, r) in zip(axes[0], sorted(results.items(), reverse=True)):
        mine = [p for p in points if p.friction == friction]
        for accepted, style in ((True, "ko"), (False, "rx")):
            sel = [p for p in mine if p.accepted == accepted]
            if sel:
                ax.errorbar([p.inertial for p in sel], [p.mu for p in sel], yerr=[p.mu_err for p in sel], fmt=style,
                            ms=4, capsize=2, label="accepted" if accepted else "left out")
        grid = np.logspace(math.log10(min(p.inertial for p in mine)) - 0.3, math.log10(max(p.inertial for p in mine)), 100)
        for fit, colour in zip(r["fits"].values(), ["#1b9e77", "#d95f02", "#7570b3"]):
            function, _, max_i = FORMS[fit.form]
            g = grid[grid <= max_i]
            ax.plot(g, function(g, *fit.params.values()), color=colour, lw=1,
                    label=f"({fit.form}) mu_c = {fit.mu_c:.4f} ± {fit.mu_c_err:.4f}, chi2/dof {fit.chi2_per_dof:.2g}")
        ax.set_xscale("log")
        ax.set_xlabel("inertial number I")
        ax.set_ylabel("mu = tau / P")
        ax.set_title(f"f = {friction:g}: mu_c = {r['settled']['mu_c']:.4f} ± {r['settled']['total_err']:.4f}", fontsize=9)
        ax.legend(fontsize=6)
    fig.tight_layout()
    save(fig, path)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="mu_c from three fit forms of the Lees-Edwards calibration.")
    ap.add_argument("campaign")
    ap.add_argument("--cells", nargs="*", default=[], help="shear-cell campaign directories for the ell fit")
    ap.add_argument("--out")
    a = ap.parse_args(argv)
    points = load_points(a.campaign)
    cells = load_cells(a.cells)
    if not points:
        raise SystemExit(f"{a.campaign}: no completed Lees-Edwards run (*/*/summary.toml)")
    results: dict[float, dict[str, Any]] = {}
    for friction in sorted({p.friction for p in points}):
        mine = [p for p in points if p.friction == friction]
        fits = {name: fit for name in FORMS if (fit := fit_form(name, mine)) is not None}
        if "a" not in fits or "b" not in fits:
            print(f"f = {friction:g}: too few accepted points for the three forms ({sum(p.accepted for p in mine)})")
            continue
        results[friction] = {"fits": fits, "settled": settle(fits, friction == 0),
                             "ell_divergence": fit_ell_divergence([c for c in cells if c.friction == friction])}
    out = a.out or os.path.join(a.campaign, "mu_c")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "mu_c.toml"), "w") as f:
        f.write(toml_text(results, points))
    if results:
        plot(results, points, os.path.join(out, "mu_c_forms.png"))
    for friction, r in sorted(results.items(), reverse=True):
        s = r["settled"]
        forms = ", ".join(f"({f.form}) {f.mu_c:.4f} ± {f.mu_c_err:.4f} [chi2/dof {f.chi2_per_dof:.2g}]"
                          for f in r["fits"].values())
        print(f"f = {friction:g}: {forms}; mu_c = {s['mu_c']:.4f} ± {s['statistical_err']:.4f} (stat) "
              f"± {s['systematic']:.4f} (forms) = ± {s['total_err']:.4f}")
        if r["ell_divergence"]:
            e = r["ell_divergence"]
            verdict = " -- NOT DETERMINED: mu_ell sits at its bound (the largest x)" if e["at_bound"] else ""
            print(f"  ell diverges at tau/P_b = {e['mu_ell']:.4f} ± {e['mu_ell_err']:.4f} (n = {e['n']:.2f} ± "
                  f"{e['n_err']:.2f}, {e['cells']} cells, chi2/dof {e['chi2_per_dof']:.2g}){verdict}")
    print(f"mu_c_forms -> {out}")


if __name__ == "__main__":
    main()
