"""The decisive micro-rheometer campaign read by its protocol (issue 22; docs/results/paper/PROTOCOL.md
sections 3-5, fixed before the first run): every run's acceptance, every condition's realization
mean and standard error, the ratio r = gammadot_b / |gammadot_m| with gammadot_b at Y = 1 and
gammadot_m the band core's direct slope, R in both conventions, and Eq. 5 with its model band
(nu at the three ends of mu_c's band, Y re-expressed with the settled mu_c). Works on a campaign
in progress: conditions with fewer than 3 accepted realizations are reported as undecided.

usage: /usr/bin/python3 -m studies.decisive.decisive CAMPAIGN_DIR [--out DIR] [--mu-c LOW MU HIGH --nu LOW NU HIGH]
Writes runs.csv (one row per run, acceptance and the failed criterion), conditions.csv,
report.md, ratio.png, ell_and_R.png (properties 1 and 8), (section 2.3) aging.png and (2.2) layers.png under --out (default CAMPAIGN_DIR/report).
"""
from __future__ import annotations

import argparse
import csv
import glob
import math
import os
import re
import sys
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from dem2d import models
from .decisive_layers import boundary_layers, plot as plot_layers, uniform_edge_rate
from .decisive_ell_and_R import WINDOW_SCAN, plot as plot_ell_and_R, property1, property8, sinh_fit_ell, window_key
from studies.paper.mu_c_forms import EllPoint, load_cells
from dem2d.plotting import plt, save
from dem2d.runs import Run, RunError, read_campaign, write_rows
from dem2d.stats import mean_se

# the settled calibration (PROTOCOL.md section 1; docs/results/campaigns/calibration_v2): f = 0.4
# mu_c = 0.2627 +- 0.0011 (stat) +- 0.0006 (forms); nu from chi(kappa) of the ell_of_Y cells
# re-expressed with mu_c at its three band ends (dem2d analyze --mu-c, this commit's notes)
SETTLED_MU_C = 0.2627
NU_BAND = (4.55, 4.83, 5.11)
# mu_c's band (+- 0.0011 stat and 0.0006 forms in quadrature) paired with nu: a larger mu_c lowers
# every Y, raises chi = 1 - Y at the same ell, and so raises nu. Eq. 5's band moves both together
# (PROTOCOL.md section 1: "its systematic carried into every model band")
MU_C_BAND = (0.26145, 0.2627, 0.26395)
# f = 0 (section 2.5's own campaign file): mu_c = 0.0893 (form (b), calibration_v2) with its band of
# +- 0.0013 (stat) and 0.0062 (forms) in quadrature; nu at that mu_c is not calibrated, so no Eq. 5
F0_MU_C_BAND = (0.0830, 0.0893, 0.0956)
F0_NU_BAND = (math.nan, math.nan, math.nan)
YIELD_TOLERANCE = 0.01  # |Y - target| of an accepted run (section 4)
MIN_REALIZATIONS = 3    # a condition is decided with at least this many accepted runs
SETTINGS = {"Y_b": "shear_cell.yield_bulk", "Y_m": "shear_cell.yield_band", "Delta": "shear_cell.layer_thickness",
            "line_width": "shear_cell.line_width", "n_c": "numerics.n_c", "f": "contact.friction"}


def optional(run: Run, key: str) -> float:
    """A number of summary.toml: at the top level, else in [blocking] (the time series' estimates);
    nan where the run has neither."""
    for path in (key, "blocking." + key):
        try:
            return run.number(path)
        except RunError:
            continue
    return math.nan


def settled_and_steady(run: Run) -> tuple[bool, str] | None:
    """Section 4's first tests: completed, both set points within 0.01, steady; the first that fails
    (False and why), or None when all pass (the wall-pressure test is each protocol's own)."""
    s = run.summary
    if s.get("status") != "completed":
        return False, f"status {s.get('status')}"
    for measured, target, name in (("yield_bulk_measured", "yield_bulk_target", "Y_b"),
                                   ("yield_band_measured", "yield_band_target", "Y_m")):
        off = optional(run, measured) - optional(run, target)
        if not abs(off) <= YIELD_TOLERANCE:
            return False, f"{name} {off:+.4f} off its target"
    if s.get("steady_state") is not True:
        # the run's own verdict names the failed test (the trend across blocks, or the halves)
        return False, f"not steady: {s.get('steady_state_failed') or 'the band rate drifts or its halves disagree'}"
    return None


def acceptance(run: Run) -> tuple[bool, str]:
    """Section 4: completed, both set points within 0.01, steady, the wall pressure within 2 errors."""
    failed = settled_and_steady(run)
    if failed:
        return failed
    pressure = float(run.setting("scene.pressure"))
    wall, error = optional(run, "wall_normal_stress_Pw"), optional(run, "wall_normal_stress_Pw_err")
    if not abs(wall - pressure) <= 2 * error:
        return False, f"wall normal stress {wall:.5g} +- {error:.2g} for {pressure:g}"
    return True, ""


def condition_of(group: str, run: Run) -> tuple[Any, ...]:
    """Points that differ only by seed (and by the seed-range suffix of their group) share it."""
    base = re.sub(r"_s\d+$", "", group)
    return (base, *(float(run.setting(key)) for key in SETTINGS.values()))


@dataclass
class Condition:
    key: tuple[Any, ...]
    runs: list[dict[str, Any]] = field(default_factory=list)

    def accepted(self) -> list[dict[str, Any]]:
        return [r for r in self.runs if r["accepted"]]


def run_row(name: str, run: Run) -> dict[str, Any]:
    ok, why = acceptance(run)
    top, bottom = optional(run, "gammadot_b_top_per_t0"), optional(run, "gammadot_b_bottom_per_t0")
    edge_rate, h_b_uniform = uniform_edge_rate(run, optional(run, "yield_bulk_measured"))
    row: dict[str, Any] = {"run": name, "seed": run.setting("numerics.seed") if "numerics" in run.profile else ""}
    row.update({label: float(run.setting(key)) for label, key in SETTINGS.items()})
    row.update({
        "accepted": ok, "rejected_because": why,
        "Y_b_measured": optional(run, "yield_bulk_measured"), "Y_m_measured": optional(run, "yield_band_measured"),
        "mu_c_run": optional(run, "mu_c"),
        "gammadot_m": optional(run, "gammadot_band_per_t0"), "gammadot_m_err": optional(run, "gammadot_band_per_t0_err"),
        "gammadot_m_core_blocks": optional(run, "gammadot_m_core_per_t0"),
        "gammadot_m_core_blocks_err": optional(run, "gammadot_m_core_per_t0_err"),
        "gammadot_b_Y1": 0.5 * (top + bottom), "gammadot_b_top": top, "gammadot_b_bottom": bottom,
        "gammadot_b_edge": edge_rate, "h_b_uniform": h_b_uniform,  # section 3's diagnostic, 2.2's verdict
        "R_outer_over_inner": optional(run, "R_edge_outer_over_inner"),
        "R_outer_over_inner_err": optional(run, "R_edge_outer_over_inner_err"),
        "R_inner_over_outer": optional(run, "R_edge_inner_over_outer"),
        "phi_band": optional(run, "phi_band"), "phi_beside_band": optional(run, "phi_beside_band"),
        "phi_middle": optional(run, "phi_middle"), "Z_band": optional(run, "Z_band"),
        "phi_jump": optional(run, "phi_band") - optional(run, "phi_beside_band"),
        "sliding_fraction_band": optional(run, "sliding_fraction_band"), "band_layering": optional(run, "band_layering"),
        "ell_d": optional(run, "ell_d"), "ell_d_err": optional(run, "ell_d_err"), **ell_in_windows(run),
        "wall_time_s": optional(run, "wall_time_s"),
        "cpu_time_s": cpu_time(run),
    })
    return row


def ell_in_windows(run: Run) -> dict[str, float]:
    """The sinh fit's ell over each diagnostic window (section 3's 13 d and the scan of WINDOW_SCAN)
    of a run at Y_m = Y_b, from its profiles.csv, as ell_d_w<window>; nan for other runs."""
    keys = [window_key(w) for w in WINDOW_SCAN]
    if not math.isfinite(optional(run, "ell_d")) or not os.path.exists(os.path.join(run.directory, "profiles.csv")):
        return dict.fromkeys(keys, math.nan)
    p = run.profiles
    return {k: sinh_fit_ell(p.z, p["ux_d_per_t0"], p["ux_d_per_t0_err"], w) for k, w in zip(keys, WINDOW_SCAN)}


def cpu_time(run: Run) -> float:
    """A run's compute time (s on one core): its wall_time_s, or, where that is shorter, its last
    session's rate times all its steps. Before the fix of wall_time_s (issue 22), a periodic checkpoint
    saved the time of the earlier sessions only, so a run killed after one and resumed reported the
    resumed session's time; the rate estimate understates a run whose earlier sessions were slower."""
    wall = optional(run, "wall_time_s")
    by_rate = optional(run, "ns_per_particle_step") * optional(run, "grains") * optional(run, "steps") * 1e-9
    return max(wall, by_rate) if math.isfinite(by_rate) else wall


def eq5_values(y_b: float, y_m: float, h_b: float, h_m: float, mu_c_run: float,
               mu_c: float = SETTLED_MU_C, nus: tuple[float, ...] = NU_BAND,
               mu_cs: tuple[float, ...] | None = None) -> list[float]:
    """Eq. 5's r at the measured set points re-expressed with mu_c (Y ~ 1/mu_c), at each nu of the
    band, in the band's order; with mu_cs (one per nu) each end of the band re-expresses Y with its own
    mu_c, else every end with mu_c."""
    ends = mu_cs if mu_cs is not None else (mu_c,) * len(nus)
    return [models.eq5(h_b, h_m, models.ell_of(nu, y_b * mu_c_run / m), models.ell_of(nu, y_m * mu_c_run / m))
            for nu, m in zip(nus, ends)]


def eq5_band(y_b: float, y_m: float, h_b: float, h_m: float, mu_c_run: float,
             mu_c: float = SETTLED_MU_C, nus: tuple[float, ...] = NU_BAND) -> tuple[float, float, float]:
    """Eq. 5 over the nu band: (lowest, central, highest)."""
    values = eq5_values(y_b, y_m, h_b, h_m, mu_c_run, mu_c, nus)
    return min(values), values[len(values) // 2], max(values)


def condition_row(c: Condition, h_b: float, h_m: float, mu_cs: tuple[float, ...] = MU_C_BAND,
                  nus: tuple[float, ...] = NU_BAND) -> dict[str, Any]:
    """A condition's realization means and errors, its r, and Eq. 5 over the model band: mu_c and nu
    at the band's ends together (mu_cs[1] is the settled mu_c)."""
    acc = c.accepted()
    row: dict[str, Any] = {"group": c.key[0]}
    row.update({label: value for label, value in zip(SETTINGS, c.key[1:])})
    row.update({"runs": len(c.runs), "accepted": len(acc)})
    for name in ("gammadot_m", "gammadot_b_Y1", "gammadot_b_edge", "h_b_uniform", "R_outer_over_inner",
                 "R_inner_over_outer", "phi_band", "phi_beside_band", "phi_middle", "phi_jump", "Z_band",
                 "sliding_fraction_band", "band_layering", "ell_d",
                 *(window_key(w) for w in WINDOW_SCAN), "Y_b_measured", "Y_m_measured"):
        mean, se = mean_se([r[name] for r in acc])
        row[name], row[name + "_se"] = mean, se
    # the runs' own errors of the mean: a floor for a realization s.e. resting on 2-3 dof
    for name in ("R_outer_over_inner", "ell_d"):
        own_errors = [r[name + "_err"] for r in acc if math.isfinite(r[name + "_err"])]
        row[name + "_own"] = math.sqrt(sum(e * e for e in own_errors)) / len(own_errors) if own_errors else math.nan
    # the runs' own errors beside the realization spread
    own = [r["gammadot_m_err"] for r in acc if math.isfinite(r["gammadot_m_err"])]
    row["gammadot_m_own_err"] = math.sqrt(sum(e * e for e in own)) / len(own) if own else math.nan
    gm, gm_se, gb, gb_se = row["gammadot_m"], row["gammadot_m_se"], row["gammadot_b_Y1"], row["gammadot_b_Y1_se"]
    row["resolved"] = bool(math.isfinite(gm_se) and abs(gm) >= 2 * gm_se)
    row["ratio"] = gb / abs(gm) if row["resolved"] else math.nan
    row["ratio_rel_err"] = math.hypot(gb_se / gb, gm_se / gm) if row["resolved"] else math.nan
    # unresolved: |gammadot_m| < |mean| + 2 s.e., so r > gammadot_b / that
    row["ratio_lower_limit"] = gb / (abs(gm) + 2 * gm_se) if math.isfinite(gm_se) and not row["resolved"] else math.nan
    mu_c_run = mean_se([r["mu_c_run"] for r in acc])[0] if acc else math.nan
    row["mu_c_run"] = mu_c_run
    if acc and math.isfinite(row["Y_b_measured"]) and math.isfinite(row["Y_m_measured"]):
        by_nu = eq5_values(row["Y_b_measured"], row["Y_m_measured"], h_b, h_m, mu_c_run, mu_cs[1], nus, mu_cs)
        low, mid, high = min(by_nu), by_nu[len(by_nu) // 2], max(by_nu)
        first_nu, last_nu = by_nu[0], by_nu[-1]
    else:
        low = mid = high = first_nu = last_nu = math.nan
    # Eq. 5 at the band's first and last nu (not min and max): a difference between two conditions
    # at one nu keeps the model's correlation between them (property 7's slope test)
    row.update({"eq5": mid, "eq5_low": low, "eq5_high": high, "eq5_first_nu": first_nu, "eq5_last_nu": last_nu})
    row["decided"] = len(acc) >= MIN_REALIZATIONS
    return row


def collect(directory: str, mu_cs: tuple[float, ...] = MU_C_BAND,
            nus: tuple[float, ...] = NU_BAND, unsteady_back: bool = False) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    campaign = read_campaign(directory)
    conditions: dict[tuple[Any, ...], Condition] = {}
    runs = []
    geometry: dict[tuple[Any, ...], tuple[float, float]] = {}
    for name, run in sorted(campaign.runs.items()):
        if run.profile.get("scene", {}).get("type") != "microrheometer":
            continue
        row = run_row(name, run)
        if unsteady_back and row["rejected_because"].startswith("not steady"):
            row = dict(row, accepted=True)  # the sensitivity reading: what the steady rule kept out, back in
        runs.append(row)
        key = condition_of(name.split("/")[0], run)
        conditions.setdefault(key, Condition(key)).runs.append(row)
        geometry[key] = (float(run.setting("shear_cell.h_b")), float(run.setting("shear_cell.h_m")))
    rows = [condition_row(c, *geometry[k], mu_cs, nus) for k, c in conditions.items()]
    return runs, rows


def markdown(runs: list[dict[str, Any]], rows: list[dict[str, Any]], mu_cs: tuple[float, ...] = MU_C_BAND,
             nus: tuple[float, ...] = NU_BAND, rows_unsteady_back: list[dict[str, Any]] | None = None,
             ell_of_y_cells: list[EllPoint] | None = None, rows_f0: list[dict[str, Any]] | None = None,
             runs_f0: list[dict[str, Any]] | None = None) -> str:
    def g(v: float, spec: str = ".3g") -> str:
        return "—" if not math.isfinite(v) else format(v, spec)
    out = ["# The decisive campaign by its protocol (PROTOCOL.md sections 3-5)", "",
           f"{len(runs)} runs read, {sum(r['accepted'] for r in runs)} accepted. Errors are standard errors across "
           f"accepted realizations (sd/sqrt(n)); a condition needs >= {MIN_REALIZATIONS} of them to be decided. "
           f"Eq. 5 with the settled mu_c = {mu_cs[1]} and nu = {nus[1]}; its band moves both over mu_c's band, "
           f"(mu_c, nu) from ({mu_cs[0]}, {nus[0]}) to ({mu_cs[2]}, {nus[2]}), the runs' Y re-expressed with "
           "each mu_c (Y ~ 1/mu_c). Y measured: the realization mean with the runs' mu_c / with the settled one.", "",
           "| group | Y_b | Y_m | Delta | line | n_c | Y_b, Y_m measured | accepted/runs | gammadot_m (1/t0) | own err | gammadot_b(Y=1) | r | Eq. 5 [band] | R out/in | phi_band | state |",
           "| --- | ---: | ---: | ---: | ---: | ---: | --- | ---: | --- | ---: | --- | --- | --- | --- | ---: | --- |"]
    def order(r: dict[str, Any]) -> tuple[Any, ...]:
        return (r["group"], r["Y_b"], r["Y_m"], r["Delta"], r["line_width"], r["n_c"])
    for r in sorted(rows, key=order) + sorted(rows_f0 or [], key=order):
        if r["resolved"]:
            ratio = f"{r['ratio']:.3g} ± {r['ratio'] * r['ratio_rel_err']:.2g}"
        elif math.isfinite(r["ratio_lower_limit"]):
            ratio = f"> {r['ratio_lower_limit']:.3g} (unresolved)"
        else:
            ratio = "—"
        state = "decided" if r["decided"] else f"undecided ({r['accepted']} accepted)"
        # each friction's Y re-expressed with its own settled mu_c
        settled = r["mu_c_run"] / (F0_MU_C_BAND[1] if r["f"] == 0.0 else mu_cs[1])
        measured = (f"{g(r['Y_b_measured'], '.3f')}, {g(r['Y_m_measured'], '.3f')} / "
                    f"{g(r['Y_b_measured'] * settled, '.3f')}, {g(r['Y_m_measured'] * settled, '.3f')}")
        out.append(f"| {r['group']} | {r['Y_b']:g} | {r['Y_m']:g} | {r['Delta']:g} | {r['line_width']:g} | {r['n_c']:g} | "
                   f"{measured} | {r['accepted']}/{r['runs']} | {g(r['gammadot_m'])} ± {g(r['gammadot_m_se'], '.2g')} | "
                   f"{g(r['gammadot_m_own_err'], '.2g')} | {g(r['gammadot_b_Y1'])} ± {g(r['gammadot_b_Y1_se'], '.2g')} | "
                   f"{ratio} | {g(r['eq5'])} [{g(r['eq5_low'])}, {g(r['eq5_high'])}] | "
                   f"{g(r['R_outer_over_inner'])} ± {g(r['R_outer_over_inner_se'], '.2g')} | {g(r['phi_band'], '.4f')} | {state} |")
    rejected = [r for r in runs + (runs_f0 or []) if not r["accepted"]]
    if rejected:
        out += ["", "Runs not accepted (kept out of every verdict):", ""]
        out += [f"- `{r['run']}`: {r['rejected_because']}" for r in rejected]
    out += ["", "Property 7 by PROTOCOL.md section 5 (on ln r; errors: the realization s.e. and Eq. 5's nu band "
            "in quadrature; the offset common to every Y_b by generalised least squares, the band's part of "
            "the errors shared):", ""] + property7(rows)
    out += ["", "The boundary layers by PROTOCOL.md section 5 (group 2.2 beside 2.1's Delta = 5; on ln r, realization "
            "s.e.; the uniform-edge rate is section 3's diagnostic, which this rule reads):", ""]
    out += boundary_layers(rows)
    out += ["", "The tier check (section 0's amendment, group 2.6: (0.9, -0.5) at n_c = 50 against n_c = 20):", ""]
    out += tier_check(rows, runs)
    out += ["", "The two band-rate estimators of section 3 side by side (a diagnostic: the verdicts use gammadot_m):", ""]
    out += estimator_check(runs)
    out += ["", "Property 8 by PROTOCOL.md section 5 (R from the per-block edge slopes; errors: realization s.e.; "
            "in brackets, with the runs' own errors as a floor):", ""]
    out += property8(rows)
    out += ["", "Property 6 by PROTOCOL.md section 5 (the frictionless group 2.5; on ln r, realization s.e.; "
            "its rows in the table are the group `frictionless`, Eq. 5 not drawn at f = 0):", ""]
    out += property6(rows_f0 or [])
    out += ["", "Property 1 by PROTOCOL.md section 5 (ell of the sinh fit at Y_m = Y_b; errors: realization s.e., "
            "the model's band over mu_c's band in quadrature):", ""]
    out += property1(rows, mu_cs, nus, ell_of_y_cells)
    if rows_unsteady_back is not None and any(not r["accepted"] for r in runs):
        out += ["", "Sensitivity, a diagnostic and not a verdict: the same rules with the runs kept out as not "
                "steady put back:", ""] + property7(rows_unsteady_back) + property8(rows_unsteady_back)
        out += property1(rows_unsteady_back, mu_cs, nus, ell_of_y_cells)
    out += ["", "CPU time (each point runs on one core; its summary's `wall_time_s`, or its last session's "
            "rate times its steps where a resumed run under-reports: `cpu_time` in decisive.py):", "",
            "| group | points | core-hours | per point (s) |", "| --- | ---: | ---: | ---: |"]
    for group, seconds in cpu_time_by_group(runs):
        out.append(f"| {group} | {len(seconds)} | {sum(seconds) / 3600:.2f} | {sum(seconds) / len(seconds):.0f} |")
    return "\n".join(out) + "\n"


def cpu_time_by_group(runs: list[dict[str, Any]]) -> list[tuple[str, list[float]]]:
    """Each campaign group's points' compute times (one core each), and the whole campaign's as 'all'."""
    groups: dict[str, list[float]] = {}
    for r in runs:
        if math.isfinite(r["cpu_time_s"]):
            groups.setdefault(r["run"].split("/")[0], []).append(r["cpu_time_s"])
    out = sorted(groups.items())
    if out:
        out.append(("all", [t for _, times in out for t in times]))
    return out


SERIES = (("-0.5", lambda r: r["Y_m"] == -0.5), ("+0.6", lambda r: r["Y_m"] == 0.6),
          ("Y_b", lambda r: r["Y_m"] == r["Y_b"]))


def property7(rows: list[dict[str, Any]]) -> list[str]:
    """PROTOCOL.md section 5's rule for property 7 (Eq. 5), on ln r, per Y_m series of section 2.1
    (Delta = 5, line 1, n_c = 20): lines of text, one verdict per series and one per condition."""
    out = []
    main = [r for r in rows if r["group"] == "Yb_Ym" and r["Delta"] == 5.0 and r["line_width"] == 1.0 and r["n_c"] == 20.0]
    for label, member in SERIES:
        series = {r["Y_b"]: r for r in main if member(r)}
        usable = {y: r for y, r in series.items() if r["decided"] and r["resolved"]}
        checks = []
        for y_b, r in sorted(usable.items()):
            offset = math.log(r["ratio"]) - math.log(r["eq5"])
            band = 0.5 * (math.log(r["eq5_high"]) - math.log(r["eq5_low"]))
            err = math.hypot(r["ratio_rel_err"], band)
            checks.append((y_b, offset, err, r["ratio_rel_err"], band))
            out.append(f"- Y_m = {label}, Y_b = {y_b:g}: ln r - ln Eq. 5 = {offset:+.2f} ± {err:.2f} "
                       f"({'within' if abs(offset) <= 2 * err else 'beyond'} 2 combined errors)")
        if 0.8 not in usable or 0.95 not in usable:
            missing = ", ".join(f"{y:g}" for y in (0.8, 0.95) if y not in usable)
            out.append(f"- Y_m = {label}: **undecided** (Y_b = {missing} not decided and resolved)")
            continue
        lo, hi = usable[0.8], usable[0.95]
        fall = math.log(lo["ratio"]) - math.log(hi["ratio"])
        fall_err = math.hypot(lo["ratio_rel_err"], hi["ratio_rel_err"])
        model = [math.log(lo[k]) - math.log(hi[k]) for k in ("eq5_first_nu", "eq5", "eq5_last_nu")]
        model_err = 0.5 * abs(model[2] - model[0])
        slope_ok = abs(fall - model[1]) <= 2 * math.hypot(fall_err, model_err)
        every = all(abs(c[1]) <= 2 * c[2] for c in checks)
        one_sign = len(checks) >= 2 and (all(c[1] > 0 for c in checks) or all(c[1] < 0 for c in checks))
        # an offset common to every Y_b: each within 2 errors of the mean, the mean beyond 2 of 0
        mean, mean_err = common_offset([c[1] for c in checks], [c[3] for c in checks], [c[4] for c in checks])
        common = all(abs(c[1] - mean) <= 2 * c[2] for c in checks) and abs(mean) > 2 * mean_err
        if slope_ok and every:
            verdict = "Eq. 5 reproduced with no adjustable parameter"
        elif slope_ok and common:
            verdict = (f"Eq. 5's dependence on Y_b reproduced, with an amplitude gap: r = {math.exp(mean):.2g} x Eq. 5 "
                       f"(ln offset {mean:+.2f} ± {mean_err:.2f} common to the {len(checks)} Y_b decided)")
        elif slope_ok:
            verdict = "Eq. 5's dependence on Y_b reproduced; the amplitudes disagree, not by a common factor"
        else:
            verdict = "Eq. 5's dependence on Y_b not reproduced"
        if one_sign and not every:
            verdict += "; a systematic gap (every deviation of one sign)"
        z = (fall - model[1]) / math.hypot(fall_err, model_err)
        out.append(f"- Y_m = {label}: ln r(0.80) - ln r(0.95) = {fall:.2f} ± {fall_err:.2f} against Eq. 5's "
                   f"{model[1]:.2f} ± {model_err:.2f} ({z:+.1f} combined errors): **{verdict}**")
    return out


def tier_check(rows: list[dict[str, Any]], runs: list[dict[str, Any]] | None = None) -> list[str]:
    """PROTOCOL.md section 0's amendment (group 2.6): (0.9, -0.5) at n_c = 50 against "the same points
    of 2.1" at n_c = 20; beyond 2 combined realization errors, every gammadot_m of section 2 is read
    with that systematic. "The same points" is read two ways, both shown: 2.1's accepted seeds 1-2
    (the tier check's seeds) and all its accepted seeds; and seed by seed."""
    def pick(group: str, n_c: float) -> dict[str, Any] | None:
        return next((r for r in rows if r["group"] == group and r["Y_b"] == 0.9 and r["Y_m"] == -0.5
                     and r["Delta"] == 5.0 and r["line_width"] == 1.0 and r["n_c"] == n_c), None)
    check, base = pick("tier_check", 50.0), pick("Yb_Ym", 20.0)
    if check is None:
        return ["- **undecided**: no n_c = 50 run read yet"]
    if base is None or check["accepted"] < 2 or base["accepted"] < 2:
        return [f"- **undecided**: {check['accepted']} of 2 n_c = 50 runs accepted so far ({check['runs']} read)"]

    def of_main(seeds: set[int] | None) -> list[dict[str, Any]]:
        return [r for r in runs or [] if r["accepted"] and r["run"].startswith("Yb_Ym") and r["Y_b"] == 0.9
                and r["Y_m"] == -0.5 and r["Delta"] == 5.0 and r["n_c"] == 20.0
                and (seeds is None or int(r["seed"]) in seeds)]
    out, z_all = [], math.nan
    a, sa = check["gammadot_m"], check["gammadot_m_se"]
    for label, members in (("seeds 1-2 (the tier check's)", of_main({1, 2})), ("all accepted seeds", of_main(None))):
        b, sb = mean_se([r["gammadot_m"] for r in members])
        if not (len(members) >= 2 and math.isfinite(sb)):
            out.append(f"- gammadot_m against 2.1's {label}: fewer than 2 accepted runs")
            continue
        z = (a - b) / math.hypot(sa, sb)
        z_all = z
        out.append(f"- gammadot_m: n_c = 50 {a:.3g} ± {sa:.2g} ({check['accepted']} runs) against n_c = 20, {label}, "
                   f"{b:.3g} ± {sb:.2g} ({len(members)} runs): ratio {a / b:.3g}, {z:+.1f} combined realization errors")
    # the same comparison with section 3's cross-check estimator (a diagnostic): does the reading
    # depend on which of the two band rates is used?
    def cores(members: list[dict[str, Any]]) -> list[float]:
        return [v for v in (r.get("gammadot_m_core_blocks", math.nan) for r in members) if math.isfinite(v)]
    core_check = cores([r for r in runs or [] if r["accepted"] and r["run"].startswith("tier_check")])
    core_base = cores(of_main(None))
    if len(core_check) >= 2 and len(core_base) >= 2:
        (c, sc), (d, sd) = mean_se(core_check), mean_se(core_base)
        out.append(f"- the cross-check gammadot_m_core (each block's slab profile; a diagnostic): n_c = 50 {c:.3g} ± {sc:.2g} "
                   f"({len(core_check)} runs) against n_c = 20, all accepted seeds, {d:.3g} ± {sd:.2g} ({len(core_base)} runs): "
                   f"ratio {c / d:.3g}, "
                   f"{(c - d) / math.hypot(sc, sd):+.1f} combined realization errors")
    pairs = {int(r["seed"]): r["gammadot_m"] for r in of_main({1, 2})}
    for r in (r for r in runs or [] if r["accepted"] and r["run"].startswith("tier_check")):
        if int(r["seed"]) in pairs:
            out.append(f"- seed {r['seed']}: n_c = 50 / n_c = 20 = {r['gammadot_m'] / pairs[int(r['seed'])]:.3g} "
                       "(the same seed)")
    gb, gb_se, bb, bb_se = check["gammadot_b_Y1"], check["gammadot_b_Y1_se"], base["gammadot_b_Y1"], base["gammadot_b_Y1_se"]
    out.append(f"- gammadot_b(Y = 1): n_c = 50 {gb:.3g} ± {gb_se:.2g}, n_c = 20 {bb:.3g} ± {bb_se:.2g} "
               f"({(gb - bb) / math.hypot(gb_se, bb_se):+.1f} combined errors)")
    # the verdict on all of 2.1's accepted seeds (the larger sample; both readings are shown above)
    z = z_all
    caveat = ("an s.e. from two runs: under no difference |z| > 2 happens in roughly a quarter of draws, "
              "not 5 %, and a real 1.7x can hide in it")
    if math.isfinite(z) and abs(z) > 2:
        shift = math.log(abs(a) / abs(base["gammadot_m"]))
        out.append(f"- **the tiers differ (beyond 2 combined realization errors, all accepted seeds)**: every gammadot_m of "
                   f"section 2 is read with a systematic of {shift:+.2f} in ln |gammadot_m| (property 7's ln r offsets "
                   f"move by {-shift:+.2f}); {caveat}")
    elif math.isfinite(z):
        out.append(f"- **the tiers agree within 2 combined realization errors (all accepted seeds)**: no systematic "
                   f"from n_c = 20 that this check can see; {caveat}")
    return out


def estimator_check(runs: list[dict[str, Any]]) -> list[str]:
    """Section 3's gammadot_m (each sample's slope over the band core's grains, averaged) against its
    cross-check gammadot_m_core (the slope of each block's slab profile, averaged over the blocks), run by
    run, every run read: a diagnostic of the estimator, not a verdict. The two read the same samples;
    where their errors are positively correlated (as two slopes of one velocity field should be),
    their errors combined in quadrature bound the error of their difference from above."""
    pairs = [(r["run"], r["gammadot_m_core_blocks"] / r["gammadot_m"],
              (r["gammadot_m_core_blocks"] - r["gammadot_m"]) / math.hypot(r["gammadot_m_err"], r["gammadot_m_core_blocks_err"]))
             for r in runs if all(math.isfinite(r[k]) and r[k] != 0 for k in ("gammadot_m", "gammadot_m_core_blocks"))
             and math.isfinite(r["gammadot_m_err"]) and math.isfinite(r["gammadot_m_core_blocks_err"])
             and math.hypot(r["gammadot_m_err"], r["gammadot_m_core_blocks_err"]) > 0]
    if len(pairs) < 3:
        return ["- fewer than 3 runs with both estimators"]
    ratios = np.array([q[1] for q in pairs])
    low, mid, high = np.percentile(ratios, [16, 50, 84])
    apart = [f"`{name}` ({ratio:.2f}, {z:+.1f})" for name, ratio, z in pairs if abs(z) > 2]
    out = [f"- {len(pairs)} runs: gammadot_m_core / gammadot_m has median {mid:.3g} and central 68 % {low:.3g}-{high:.3g}; "
           f"the two differ by more than 2 combined own errors in {len(apart)} run(s)" + (f": {', '.join(apart)}" if apart else "")]
    by_group: dict[str, list[float]] = {}
    for name, ratio, _ in pairs:
        by_group.setdefault(re.sub(r"_s\d+$", "", name.split("/")[0]), []).append(ratio)
    out.append("- median by group: " + ", ".join(f"{g} {np.median(v):.3g} ({len(v)})" for g, v in sorted(by_group.items())))
    return out


def property6(rows: list[dict[str, Any]]) -> list[str]:
    """PROTOCOL.md section 5 for the frictionless group 2.5 (its own campaign, decisive_f0): f = 0 is
    symmetric if r(+0.6) and r(-0.6) at Y_b = 0.9 agree within 2 combined errors (on r, as section 5
    words it, with the realization s.e.; the same test on ln r is shown beside, a diagnostic); and
    property 8's f = 0 part: R = 1, and likewise the fluidity theory's Y_b/|Y_m|, within 2 s.e. at
    each band condition. Eq. 5 is not drawn at f = 0: nu at f = 0's settled mu_c is not calibrated."""
    f0 = {r["Y_m"]: r for r in rows if r["group"] == "frictionless" and r["f"] == 0.0 and r["Y_b"] == 0.9}
    if not f0:
        return ["- **undecided**: no f = 0 run read yet (the frictionless group runs after the layers)"]
    out = []
    for y_m, r in sorted(f0.items()):
        ratio = (f"r = {r['ratio']:.3g} ± {r['ratio'] * r['ratio_rel_err']:.2g}" if r["resolved"] else
                 f"r > {r['ratio_lower_limit']:.3g} (unresolved)" if math.isfinite(r["ratio_lower_limit"]) else "r —")
        state = "decided" if r["decided"] else f"undecided ({r['accepted']} of {r['runs']} accepted)"
        line = f"- f = 0, Y_b = 0.9, Y_m = {y_m:g}: {ratio}, {state}"
        R, se = r["R_outer_over_inner"], r["R_outer_over_inner_se"]
        if y_m != 0.9 and r["decided"] and math.isfinite(R) and math.isfinite(se) and se > 0:
            def test(target: float, name: str) -> str:
                return f"**{name} {'reproduced' if abs(R - target) <= 2 * se else 'not reproduced'}** ({(R - target) / se:+.1f} s.e.)"
            fluidity = r["Y_b_measured"] / abs(r["Y_m_measured"])
            line += (f"; R (outer/inner) = {R:.3g} ± {se:.2g}: {test(1.0, 'R = 1')}; "
                     f"{test(fluidity, f'the fluidity theory Y_b/|Y_m| = {fluidity:.2f}')}")
        out.append(line)
    plus, minus = f0.get(0.6), f0.get(-0.6)
    if plus is None or minus is None or not (plus["decided"] and minus["decided"]):
        out.append("- symmetry: **undecided** (Y_m = +0.6 and -0.6 both need >= 3 accepted realizations)")
    elif not (plus["resolved"] and minus["resolved"]):
        out.append("- symmetry: **undecided** (a band rate not resolved from 0 at 2 s.e.)")
    else:
        a, b = plus["ratio"], minus["ratio"]
        sa, sb = a * plus["ratio_rel_err"], b * minus["ratio_rel_err"]
        z = (a - b) / math.hypot(sa, sb)
        d, err = math.log(a) - math.log(b), math.hypot(plus["ratio_rel_err"], minus["ratio_rel_err"])
        verdict = "symmetric: property 6 reproduced" if abs(z) <= 2 else "not symmetric: property 6 not reproduced"
        agree = "the same" if (abs(z) <= 2) == (abs(d) <= 2 * err) else "the other"
        out.append(f"- symmetry: r(+0.6) - r(-0.6) = {a - b:+.3g} ± {math.hypot(sa, sb):.2g} ({z:+.1f} combined errors): "
                   f"**{verdict}**; on ln r (a diagnostic) {d:+.2f} ± {err:.2f} ({d / err:+.1f}): {agree} reading")
    return out


def common_offset(offsets: list[float], realization: list[float], band: list[float]) -> tuple[float, float]:
    """The offset in ln r common to several conditions, with its error: the generalised least-squares
    mean. Each condition's error is its realization s.e. (independent between conditions) and Eq. 5's
    band (one mu_c and nu for all, so fully correlated between them): C = diag(s^2) + b b^T. Treating
    the band as independent would shrink the error by about sqrt(n) where the band dominates."""
    o, s, b = np.asarray(offsets), np.asarray(realization), np.asarray(band)
    covariance = np.diag(s * s) + np.outer(b, b)
    w = np.linalg.solve(covariance, np.ones(len(o)))
    return float(w @ o / w.sum()), float(1 / math.sqrt(w.sum()))


def plot(rows: list[dict[str, Any]], path: str, runs: list[dict[str, Any]] | None = None) -> str:
    fig, ax = plt.subplots(figsize=(6.5, 4))
    # the runs the acceptance rule kept out: shown, never averaged (grey crosses, their own errors)
    rejected = [r for r in runs or [] if not r["accepted"] and r["run"].startswith("Yb_Ym")
                and r["Delta"] == 5.0 and r["gammadot_m"] != 0 and math.isfinite(r["gammadot_m"])]
    for n, r in enumerate(rejected):
        ratio = r["gammadot_b_Y1"] / abs(r["gammadot_m"])
        ax.errorbar(r["Y_b"], ratio, ratio * r["gammadot_m_err"] / abs(r["gammadot_m"]), fmt="x", color="0.5",
                    label="not accepted (one run, shown only)" if n == 0 else None)
    main = [r for r in rows if r["group"] == "Yb_Ym" and r["Delta"] == 5.0]
    for k, y_m in enumerate(sorted({r["Y_m"] for r in main if r["Y_m"] < 0.7}) + ["Y_b"]):
        pick = [r for r in main if (r["Y_m"] == r["Y_b"]) == (y_m == "Y_b") and (y_m == "Y_b" or r["Y_m"] == y_m)]
        pick.sort(key=lambda r: r["Y_b"])
        colour = f"C{k}"
        label = f"Y_m = {y_m}"
        xs = [r["Y_b"] for r in pick]
        if len(xs) > 1:
            ax.fill_between(xs, [r["eq5_low"] for r in pick], [r["eq5_high"] for r in pick], color=colour, alpha=0.2)
            ax.plot(xs, [r["eq5"] for r in pick], "-", color=colour, label=f"Eq. 5, {label}")
        else:  # one Y_b so far: Eq. 5 and its nu band as a bar
            ax.errorbar(xs, [r["eq5"] for r in pick], [[r["eq5"] - r["eq5_low"] for r in pick],
                        [r["eq5_high"] - r["eq5"] for r in pick]], fmt="_", ms=14, color=colour, label=f"Eq. 5, {label}")
        for r in pick:
            face = colour if r["decided"] else "none"
            if r["resolved"]:
                ax.errorbar(r["Y_b"], r["ratio"], r["ratio"] * r["ratio_rel_err"], fmt="o", color=colour, mfc=face)
            elif math.isfinite(r["ratio_lower_limit"]):
                ax.errorbar(r["Y_b"], r["ratio_lower_limit"], yerr=[[0], [0.3 * r["ratio_lower_limit"]]],
                            lolims=True, fmt="v", color=colour, mfc="none")
            elif r["accepted"] == 1 and r["gammadot_m"] != 0:
                # one realization: its own error only (no realization spread yet), drawn as a diamond
                ratio = r["gammadot_b_Y1"] / abs(r["gammadot_m"])
                ax.errorbar(r["Y_b"] + 0.004 * (k - 1), ratio, ratio * r["gammadot_m_own_err"] / abs(r["gammadot_m"]),
                            fmt="D", color=colour, mfc="none", ms=5)
    ax.set(yscale="log", xlabel="Y_b (set point)", ylabel="r = gammadot_b(Y=1) / |gammadot_m|",
           xlim=(0.76, 0.99))
    ax.set_title("Decisive campaign: r against Eq. 5\nopen: undecided; diamonds: one realization (its own error); "
                 "crosses: not accepted", fontsize=9)
    ax.legend(fontsize=8)
    return save(fig, path)


def read_blocks(path: str) -> dict[str, list[float]]:
    """A run's blocks.csv (python -m dem2d.time_resolved) as columns."""
    with open(path) as f:
        rows = list(csv.DictReader(line for line in f if not line.startswith("#")))
    return {key: [float(r[key]) for r in rows] for key in rows[0]} if rows else {}


AGING_PANELS = [("phi_band", "phi in the band core"), ("gammadot_m_core_per_t0", "gammadot_m (1/t0, block slope)"),
                ("Z_band", "Z in the band"), ("sliding_fraction_band", "sliding fraction in the band")]


def plot_aging(directory: str, path: str) -> str | None:
    """Section 2.3: each aging run's blocks against the time since the switch (None without runs)."""
    runs = sorted(glob.glob(os.path.join(directory, "aging", "*", "blocks.csv")))
    if not runs:
        return None
    fig, axes = plt.subplots(2, 2, figsize=(9, 6), sharex=True)
    for k, run in enumerate(runs):
        blocks = read_blocks(run)
        if not blocks:
            continue
        t = [0.5 * (a + b) for a, b in zip(blocks["t_start_t0"], blocks["t_end_t0"])]
        label = os.path.basename(os.path.dirname(run)).replace("yield_band", "Y_m -> ")
        for ax, (key, title) in zip(axes.flat, AGING_PANELS):
            ax.plot(t, blocks[key], "o-", ms=3, color=f"C{k}", label=label)
            ax.set_title(title, fontsize=9)
            ax.grid(alpha=0.3)
    for ax in axes[1]:
        ax.set_xlabel("t since the switch from Y_m = 0.9 (t0)")
    axes[0][0].legend(fontsize=8)
    fig.suptitle("Decisive campaign 2.3, aging and sign (one realization each)", fontsize=10)
    return save(fig, path)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("campaign", help="the decisive campaign's directory (dem2d sweep --out)")
    parser.add_argument("--out", default=None, help="where to write (default CAMPAIGN/report)")
    parser.add_argument("--mu-c", type=float, nargs=3, default=list(MU_C_BAND), metavar=("LOW", "MU", "HIGH"),
                        help="the settled mu_c and its band's ends (reduced)")
    parser.add_argument("--ell-of-y", default=None,
                        help="the ell_of_Y campaign whose cells join property 1's mu_ell fit (default: CAMPAIGN/../ell_of_Y)")
    parser.add_argument("--nu", type=float, nargs=3, default=list(NU_BAND), metavar=("LOW", "NU", "HIGH"),
                        help="nu at mu_c's band ends and centre")
    parser.add_argument("--frictionless", default=None,
                        help="the frictionless group's campaign (section 2.5; default: CAMPAIGN/../decisive_f0)")
    args = parser.parse_args(argv)
    nus, mu_cs = tuple(args.nu), tuple(args.mu_c)
    out = args.out or os.path.join(args.campaign, "report")
    os.makedirs(out, exist_ok=True)
    runs, rows = collect(args.campaign, mu_cs, nus)
    rows_unsteady_back = collect(args.campaign, mu_cs, nus, unsteady_back=True)[1]
    if not runs:
        print(f"{args.campaign}: no finished micro-rheometer run yet", file=sys.stderr)
        return 1
    write_rows(os.path.join(out, "runs.csv"), runs)
    write_rows(os.path.join(out, "conditions.csv"), rows)
    ell_of_y = args.ell_of_y or os.path.join(args.campaign, "..", "ell_of_Y")
    cells = load_cells([ell_of_y]) if os.path.isdir(ell_of_y) else []
    frictionless = args.frictionless or os.path.join(args.campaign, "..", "decisive_f0")
    runs_f0, rows_f0 = collect(frictionless, F0_MU_C_BAND, F0_NU_BAND) if os.path.isdir(frictionless) else ([], [])
    if runs_f0:
        write_rows(os.path.join(out, "runs_f0.csv"), runs_f0)
    text = markdown(runs, rows, mu_cs, nus, rows_unsteady_back, cells, rows_f0, runs_f0)
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write(text)
    plot(rows, os.path.join(out, "ratio.png"), runs)
    plot_aging(args.campaign, os.path.join(out, "aging.png"))
    plot_layers(rows, runs, os.path.join(out, "layers.png"))
    plot_ell_and_R(rows, os.path.join(out, "ell_and_R.png"), mu_cs, nus)
    print(text, end="")
    return 0


if __name__ == "__main__":
    sys.exit(main())
