"""The verdicts' model side (issue 40; docs/results/paper/PROTOCOL-2.md): the decisive campaign's
properties 1, 7 and 8 re-decided against the nonlinear non-local model read through the data's own
estimators, R_edge against window-consistent nulls, Eq. 5 at the measured H_b, nu re-fitted on the
decisive Y_m = Y_b cells, and every verdict with its error budget (section D).

Two steps:
  compute  (needs the dem2d binary): re-fits nu, runs `dem2d analyze` on copies of every decisive run
           once per variant of the constants (section D) and writes the per-run model numbers,
           OUT/model_runs.csv and OUT/nu_refit.csv -- the committed inputs of the second step;
  report   (the committed CSVs alone): the conditions, the budget, the verdicts (verdicts.csv), the
           figures and report.md.

usage: /usr/bin/python3 studies/model_side/model_side.py compute [--dem2d BIN] [--out DIR]
       /usr/bin/python3 studies/model_side/model_side.py report [--out DIR]
(from the repository root; OUT defaults to docs/results/paper/model_side)
"""
from __future__ import annotations

import argparse
import csv
import math
import os
import shutil
import subprocess
import sys
import tempfile
from typing import Any

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
sys.path.append(ROOT)  # the other studies as packages: studies.paper, studies.decisive, ...

from dem2d import models  # noqa: E402
from dem2d.runs import Run, read_campaign, read_toml, write_rows  # noqa: E402
from dem2d.stats import mean_se  # noqa: E402
from studies.decisive.decisive import settled_and_steady  # noqa: E402  (PROTOCOL.md section 4, shared)

DECISIVE = os.path.join(ROOT, "docs/results/campaigns/decisive")
DECISIVE_F0 = os.path.join(ROOT, "docs/results/campaigns/decisive_f0")
OUT = os.path.join(ROOT, "docs/results/paper/model_side")

# PROTOCOL-2 A.5: mu(I) form (a) of calibration_v2, and its mu_c band (the three fit forms, +- 0.003)
MU_A = (0.262686, 0.759744, 0.336663)
MU_C_FORMS = {"form_b": 0.261572, "form_c": 0.262599}
MU_C_SHIFT = 0.003
NU_OF_ELL_OF_Y = 4.83  # the five ell_of_Y cells (calibration_v2/README.md), shown beside the re-fit
WINDOWS = {"13": "ell_d_w13", "16.5": "ell_d_w16.5", "18.5": "ell_d_w18.5", "20.5": "ell_d"}  # B.4
WALL_TOLERANCE = 0.002    # A.4: |sigma_w / P_w - 1|

MIN_REALIZATIONS = 3
# D: the provisional time-step part (until C.2 decides it) and the drive drift, on ln r and ln gammadot_b
TIME_STEP_LN_R = 0.10
DRIFT_LN_R = 0.028
H_B_NOMINAL, H_M, LINE_WIDTH = 19.0, 2.5, 1.0


# ---- compute -------------------------------------------------------------------------------

def number(summary: dict[str, Any], key: str) -> float:
    value = summary.get(key, summary.get("blocking", {}).get(key, math.nan))
    return float(value) if isinstance(value, (int, float)) else math.nan


def amended_acceptance(run: Run) -> tuple[bool, str]:
    """PROTOCOL.md section 4 with PROTOCOL-2 A.4's wall-stress tolerance in place of the 2-sigma test."""
    failed = settled_and_steady(run)
    if failed:
        return failed
    wall = number(run.summary, "wall_normal_stress_Pw") / float(run.setting("scene.pressure"))
    if not abs(wall - 1) <= WALL_TOLERANCE:
        return False, f"wall normal stress {wall:.5g} P_w (tolerance {WALL_TOLERANCE})"
    return True, ""


def read_runs_csv(path: str) -> dict[str, dict[str, str]]:
    with open(path, newline="") as f:
        return {row["run"]: row for row in csv.DictReader(f)}


def fit_nu(chi: list[float], chi_err: list[float], kappa: list[float], kappa_err: list[float]) -> tuple[float, float, float]:
    """chi = nu kappa through the origin with the effective variance s_chi^2 + nu^2 s_kappa^2, iterated
    (analysis/rheology_fits.cpp's fitNuFromChi); its error chi2-scaled when chi2/dof > 1. Returns
    (nu, error, chi2/dof)."""
    nu = 5.0
    for _ in range(200):
        w = [1 / (sc ** 2 + nu ** 2 * sk ** 2) for sc, sk in zip(chi_err, kappa_err)]
        nu = sum(wi * k * c for wi, k, c in zip(w, kappa, chi)) / sum(wi * k * k for wi, k in zip(w, kappa))
    w = [1 / (sc ** 2 + nu ** 2 * sk ** 2) for sc, sk in zip(chi_err, kappa_err)]
    error = 1 / math.sqrt(sum(wi * k * k for wi, k in zip(w, kappa)))
    dof = max(1, len(chi) - 1)
    chi2 = sum(wi * (c - nu * k) ** 2 for wi, c, k in zip(w, chi, kappa)) / dof
    return nu, error * math.sqrt(max(1.0, chi2)), chi2


def uniform_cells(runs: dict[str, dict[str, str]], accepted: dict[str, bool]) -> dict[float, list[dict[str, str]]]:
    """The main series' Y_m = Y_b conditions (Delta = 5, line width 1, n_c = 20): their accepted runs."""
    cells: dict[float, list[dict[str, str]]] = {}
    for name, r in runs.items():
        if not accepted.get(name) or float(r["Delta"]) != 5 or float(r["line_width"]) != 1 or float(r["n_c"]) != 20:
            continue
        if float(r["Y_m"]) == float(r["Y_b"]):
            cells.setdefault(float(r["Y_b"]), []).append(r)
    return cells


def refit_nu(cells: dict[float, list[dict[str, str]]], mu_c: float, column: str = "ell_d") -> tuple[float, float, float]:
    """B.4: nu from the condition means (realization errors) of the Y_m = Y_b cells at this mu_c."""
    chi, chi_err, kappa, kappa_err = [], [], [], []
    for members in cells.values():
        y, y_se = mean_se([float(r["Y_b_measured"]) * float(r["mu_c_run"]) / mu_c for r in members])
        ell, ell_se = mean_se([float(r[column]) for r in members])
        chi.append(1 - y)
        chi_err.append(y_se)
        kappa.append(1 / ell ** 2)
        kappa_err.append(2 * ell_se / ell ** 3)
    return fit_nu(chi, chi_err, kappa, kappa_err)


def variants(cells: dict[float, list[dict[str, str]]]) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Section D's constants: the central (form (a), nu re-fitted), mu_c at the other forms and +- 0.003
    (nu re-fitted at each, as Y re-expressed with it moves chi), nu +- its error, nu over the windows,
    nu = 4.83. Returns the variants and the nu re-fit table."""
    mu_c, mu_2, i_0 = MU_A
    nu, nu_err, chi2 = refit_nu(cells, mu_c)
    table = [{"variant": "central", "mu_c": mu_c, "window_d": "20.5", "nu": nu, "nu_err": nu_err, "chi2_per_dof": chi2}]
    out = [{"variant": "central", "mu_c": mu_c, "mu_2": mu_2, "i_0": i_0, "nu": nu}]
    for name, shifted in [("mu_c_minus", mu_c - MU_C_SHIFT), ("mu_c_plus", mu_c + MU_C_SHIFT), *MU_C_FORMS.items()]:
        n, e, c2 = refit_nu(cells, shifted)
        table.append({"variant": name, "mu_c": shifted, "window_d": "20.5", "nu": n, "nu_err": e, "chi2_per_dof": c2})
        out.append({"variant": name, "mu_c": shifted, "mu_2": mu_2, "i_0": i_0, "nu": n})
    out.append({"variant": "nu_minus", "mu_c": mu_c, "mu_2": mu_2, "i_0": i_0, "nu": nu - nu_err})
    out.append({"variant": "nu_plus", "mu_c": mu_c, "mu_2": mu_2, "i_0": i_0, "nu": nu + nu_err})
    out.append({"variant": "nu_ell_of_Y", "mu_c": mu_c, "mu_2": mu_2, "i_0": i_0, "nu": NU_OF_ELL_OF_Y})
    by_window = []
    for window, column in WINDOWS.items():
        n, e, c2 = refit_nu(cells, mu_c, column)
        by_window.append(n)
        if window != "20.5":
            table.append({"variant": f"window_{window}", "mu_c": mu_c, "window_d": window, "nu": n, "nu_err": e,
                          "chi2_per_dof": c2})
    out.append({"variant": "nu_window_low", "mu_c": mu_c, "mu_2": mu_2, "i_0": i_0, "nu": min(by_window)})
    out.append({"variant": "nu_window_high", "mu_c": mu_c, "mu_2": mu_2, "i_0": i_0, "nu": max(by_window)})
    return out, table


MODEL_KEYS = {  # model_runs.csv column -> (analysis.toml table, key)
    "h_b_measured": ("measured", "h_b_measured_d"), "gammadot_b_measured": ("measured", "gammadot_b_per_t0"),
    "eq5_measured_hb": ("linear_prediction", "shear_rate_ratio_eq5"),
    "exact_measured_hb": ("linear_prediction", "shear_rate_ratio_exact"),
    "exact_fluidity_measured_hb": ("linear_prediction", "shear_rate_ratio_exact_fluidity"),
    "ell_band_linear": ("linear_prediction", "ell_band_d"), "ell_bulk_linear": ("linear_prediction", "ell_bulk_d"),
    "R_null_linear_ge": ("linear_prediction", "R_edge_windows_gradient_expansion"),
    "R_null_linear_fluidity": ("linear_prediction", "R_edge_windows_fluidity"),
    "r_linear_ge_windows": ("linear_prediction", "shear_rate_ratio_core_gradient_expansion"),
    "r_linear_fluidity_windows": ("linear_prediction", "shear_rate_ratio_core_fluidity"),
    "ge_converged": ("nonlocal_solver", "converged"), "ge_gammadot_b": ("nonlocal_solver", "gammadot_b_per_t0"),
    "ge_gammadot_m_core": ("nonlocal_solver", "gammadot_m_core_per_t0"),
    "ge_R_edge": ("nonlocal_solver", "R_edge_outer_over_inner"), "ge_r": ("nonlocal_solver", "shear_rate_ratio_core"),
    "ge_ell": ("nonlocal_solver", "ell_d"), "ge_grid_check": ("nonlocal_solver", "grid_check_gammadot_b_change"),
    "fl_converged": ("nonlocal_solver_fluidity", "converged"),
    "fl_gammadot_m_core": ("nonlocal_solver_fluidity", "gammadot_m_core_per_t0"),
    "fl_R_edge": ("nonlocal_solver_fluidity", "R_edge_outer_over_inner"),
    "fl_r": ("nonlocal_solver_fluidity", "shear_rate_ratio_core"),
}


def analyse_variant(dem2d: str, names: list[str], variant: dict[str, Any], scratch: str) -> dict[str, dict[str, Any]]:
    """`dem2d analyze` on fresh copies of the runs (it writes beside them) with this variant's constants."""
    work = os.path.join(scratch, variant["variant"])
    directories = []
    for name in names:
        target = os.path.join(work, name)
        os.makedirs(target, exist_ok=True)
        for file in ("profile.toml", "summary.toml", "profiles.csv"):
            shutil.copy(os.path.join(DECISIVE, name, file), target)
        directories.append(target)
    command = [dem2d, "analyze", *directories, "--out", os.path.join(work, "analysis"), "--no-plots", "--quiet",
               "--include-unsteady", "--mu-c", repr(variant["mu_c"]), "--mu-2", repr(variant["mu_2"]),
               "--i0", repr(variant["i_0"]), "--nu", repr(variant["nu"])]
    subprocess.run(command, check=True, stderr=subprocess.DEVNULL)
    out = {}
    for name, directory in zip(names, directories):
        a = read_toml(os.path.join(directory, "analysis.toml"))
        row: dict[str, Any] = {}
        for column, (table, key) in MODEL_KEYS.items():
            value = a.get(table, {}).get(key, math.nan)
            row[column] = value if isinstance(value, bool) else float(value) if isinstance(value, (int, float)) else math.nan
        out[name] = row
    return out


def compute(dem2d: str, out: str) -> None:
    campaign = read_campaign(DECISIVE)
    runs = read_runs_csv(os.path.join(DECISIVE, "report/runs.csv"))
    accepted = {}
    why = {}
    for name, run in campaign.runs.items():
        if run.profile.get("scene", {}).get("type") == "microrheometer":
            accepted[name], why[name] = amended_acceptance(run)
    cells = uniform_cells(runs, accepted)
    variant_list, nu_table = variants(cells)
    names = sorted(n for n in accepted if n in runs)
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        for variant in variant_list:
            models_of = analyse_variant(dem2d, names, variant, scratch)
            for name in names:
                r = runs[name]
                rows.append({"run": name, "variant": variant["variant"], "mu_c": variant["mu_c"], "nu": variant["nu"],
                             "accepted_amended": accepted[name], "rejected_amended_because": why[name],
                             **{k: r[k] for k in ("Y_b", "Y_m", "Delta", "line_width", "n_c", "accepted")},
                             **models_of[name]})
    os.makedirs(out, exist_ok=True)
    write_rows(os.path.join(out, "model_runs.csv"), rows)
    write_rows(os.path.join(out, "nu_refit.csv"), nu_table)
    f0 = []
    for name, run in sorted(read_campaign(DECISIVE_F0).runs.items()):
        ok, reason = amended_acceptance(run)
        f0.append({"run": name, "Y_m": float(run.setting("shear_cell.yield_band")), "accepted_amended": ok,
                   "rejected_amended_because": reason})
    write_rows(os.path.join(out, "f0_acceptance.csv"), f0)
    print(f"wrote {len(rows)} rows ({len(variant_list)} variants x {len(names)} runs) to {out}/model_runs.csv")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("step", choices=["compute", "report"])
    parser.add_argument("--dem2d", default=os.path.join(ROOT, "build/release/drivers/dem2d"))
    parser.add_argument("--out", default=OUT)
    a = parser.parse_args(argv)
    if a.step == "compute":
        compute(a.dem2d, a.out)
    else:
        from report import report  # the second step (studies/model_side/report.py)
        report(a.out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
