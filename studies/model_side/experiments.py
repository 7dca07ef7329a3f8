"""The experiments of PROTOCOL-2 section C (profiles/campaigns/model_side.toml and model_side_seed4.toml;
compact results in docs/results/campaigns/model_side/ and model_side_seed4/) read by its rules: C.2 the time step (paired from one state),
C.1 a wide band, C.3 the wall speed, C.4 the width. Works on a campaign in progress: a condition
with fewer than three accepted realizations is undecided.

usage: /usr/bin/python3 studies/model_side/experiments.py compute [--dem2d BIN]   (the models, needs dem2d)
       /usr/bin/python3 studies/model_side/experiments.py report                  (the committed CSVs alone)
Writes docs/results/paper/model_side/experiments_runs.csv (compute) and experiments.md (report).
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

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import model_side  # noqa: E402
from model_side import ROOT, OUT, amended_acceptance, number  # noqa: E402
from studies.decisive.decisive_ell_and_R import sinh_fit_ell  # noqa: E402
from dem2d.runs import read_campaign, read_csv_columns, read_toml, write_rows  # noqa: E402
from dem2d.stats import mean_se  # noqa: E402

CAMPAIGN = os.path.join(ROOT, "docs/results/campaigns/model_side")
# C.2's fourth (0.9, -0.5) seed, a campaign of its own (PROTOCOL-2's deviation of 15:10 UTC)
CAMPAIGNS = (CAMPAIGN, os.path.join(ROOT, "docs/results/campaigns/model_side_seed4"))
DRIVE_HALVES_ERRORS = 3.0  # A.4: gammadot_b's halves within 3 combined block errors
MIN_REALIZATIONS = 3


def drive_stationary(blocks_csv: str) -> tuple[bool, float]:
    """A.4's drive rule: gammadot_b (mean of the walls' crossings) in the first half of the blocks against
    the second, within 3 combined errors (each half's mean over its blocks with its standard error).
    Returns (stationary, the relative change)."""
    b = read_csv_columns(blocks_csv)
    rate = [0.5 * (t + u) for t, u in zip(b["gammadot_b_top_per_t0"], b["gammadot_b_bottom_per_t0"])]
    half = len(rate) // 2
    (m1, e1), (m2, e2) = mean_se(rate[:half]), mean_se(rate[half:])
    return abs(m2 - m1) <= DRIVE_HALVES_ERRORS * math.hypot(e1, e2), (m2 - m1) / m1


def wall_slip(profiles_csv: str, wall_speed: float) -> float:
    """The first dense layer's |u_x| (the outermost slabs with phi > 0.5, both walls) over V/2."""
    p = read_csv_columns(profiles_csv)
    dense = [k for k, phi in enumerate(p["phi"]) if phi > 0.5]
    return 0.5 * (abs(p["ux_d_per_t0"][dense[0]]) + abs(p["ux_d_per_t0"][dense[-1]])) / (0.5 * wall_speed)


def band_ell(profiles_csv: str, h_m: float, line_width: float) -> float:
    """C.1: ell_m of u_x = u0 + A sinh(z / ell_m) over the band's core |z| < H_m - w/2."""
    p = read_csv_columns(profiles_csv)
    return sinh_fit_ell(p["z_d"], p["ux_d_per_t0"], p["ux_d_per_t0_err"], h_m - 0.5 * line_width - 0.25)


def band_acceptance(run: Any) -> tuple[bool, str]:
    """PROTOCOL.md section 4 as it reads -- steady judged on the band's shear rate -- with A.4's wall-stress
    tolerance. The campaign file set no measure.target_observable, so each run's own steady_state judged
    the wall shear stress (the shear cell's default): PROTOCOL-2's deviation of 13:05 UTC. The band's rate
    is judged by its trend across the blocks ([trend] gammadot_band_per_t0_stationary)."""
    s = run.summary
    ok, why = amended_acceptance(run)
    if ok or not why.startswith("not steady"):
        return ok, why
    trend = s.get("trend", {})
    if trend.get("gammadot_band_per_t0_stationary") is True:
        # the rest of section 4 on the same run: the steady test was the only failure
        patched = type(run)(run.directory, run.profile, dict(s, steady_state=True))
        return amended_acceptance(patched)
    return False, "the band's rate drifts across the blocks"


def compute(dem2d: str) -> None:
    runs = {name: (directory, run) for directory in CAMPAIGNS if os.path.exists(os.path.join(directory, "plan.toml"))
            for name, run in read_campaign(directory).runs.items()}
    mu_c, mu_2, i_0 = model_side.MU_A
    nu = next(float(r["nu"]) for r in csv.DictReader(open(os.path.join(OUT, "nu_refit.csv"))) if r["variant"] == "central")
    rows = []
    with tempfile.TemporaryDirectory() as scratch:
        names = sorted(n for n, (_, run) in runs.items() if run.summary.get("status") == "completed")
        dirs = []
        for name in names:
            target = os.path.join(scratch, name)
            os.makedirs(target)
            for f in ("profile.toml", "summary.toml", "profiles.csv"):
                shutil.copy(os.path.join(runs[name][0], name, f), target)
            dirs.append(target)
        if dirs:
            subprocess.run([dem2d, "analyze", *dirs, "--out", os.path.join(scratch, "analysis"), "--no-plots", "--quiet",
                            "--include-unsteady", "--mu-c", repr(mu_c), "--mu-2", repr(mu_2), "--i0", repr(i_0),
                            "--nu", repr(nu)], check=True, stderr=subprocess.DEVNULL)
        for name, directory in zip(names, dirs):
            campaign_dir, run = runs[name]
            s = run.summary
            a = read_toml(os.path.join(directory, "analysis.toml"))
            ok, why = band_acceptance(run)
            stationary, drift = drive_stationary(os.path.join(campaign_dir, name, "blocks.csv"))
            h_m, w = float(run.setting("shear_cell.h_m")), float(run.setting("shear_cell.line_width"))
            rows.append({
                "run": name, "group": name.split("/")[0], "seed": run.setting("numerics.seed"),
                "n_c": float(run.setting("numerics.n_c")), "Y_b": float(run.setting("shear_cell.yield_bulk")),
                "Y_m": float(run.setting("shear_cell.yield_band")), "H_b": float(run.setting("shear_cell.h_b")),
                "H_m": h_m, "L_x": float(run.setting("shear_cell.lx")), "V": float(run.setting("shear_cell.wall_speed")),
                "accepted": ok and stationary, "rejected_because": why or ("" if stationary else f"the drive drifts ({drift:+.3f})"),
                "drive_change": drift,
                "gammadot_m": number(s, "gammadot_band_per_t0"), "gammadot_m_err": number(s, "gammadot_band_per_t0_err"),
                "gammadot_b": a["measured"]["gammadot_b_per_t0"], "R_edge": number(s, "R_edge_outer_over_inner"),
                "R_edge_err": number(s, "R_edge_outer_over_inner_err"), "ell": number(s, "ell_d"),
                "ell_band": band_ell(os.path.join(campaign_dir, name, "profiles.csv"), h_m, w),
                "ell_band_model": math.sqrt(nu / (1 - abs(float(a["measured"]["yield_band"])))),
                "wall_slip": wall_slip(os.path.join(campaign_dir, name, "profiles.csv"), float(run.setting("shear_cell.wall_speed"))),
                "model_r": a.get("nonlocal_solver", {}).get("shear_rate_ratio_core", math.nan),
                "model_R_edge": a.get("nonlocal_solver", {}).get("R_edge_outer_over_inner", math.nan),
                "model_R_edge_fluidity": a.get("nonlocal_solver_fluidity", {}).get("R_edge_outer_over_inner", math.nan),
                "model_ell": a.get("nonlocal_solver", {}).get("ell_d", math.nan)})
    if rows:
        write_rows(os.path.join(OUT, "experiments_runs.csv"), rows)
    print(f"{len(rows)} finished points of the experiments: {OUT}/experiments_runs.csv")


def num(v: Any) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


def ln_r(rows: list[dict[str, str]]) -> tuple[float, float]:
    (b, sb), (m, sm) = mean_se([num(r["gammadot_b"]) for r in rows]), mean_se([num(r["gammadot_m"]) for r in rows])
    return math.log(b / abs(m)), math.hypot(sb / b, sm / m)


def paired_value(rows: list[dict[str, str]], y_m: float, n_c: float,
                 value: Any) -> tuple[float, float, int]:
    """C.2: the mean over seeds of value(run at n_c) - value(run at n_c = 20), paired by the seed's base
    state; a seed whose pair is not accepted or whose value is not finite is left out."""
    diffs = []
    for r in rows:
        if r["group"] != f"c2_Ym{y_m:g}_seed{r['group'].rsplit('seed', 1)[-1]}" or num(r["n_c"]) != n_c:
            continue
        twin = [q for q in rows if q["group"] == r["group"] and num(q["n_c"]) == 20 and q["accepted"] == "True"]
        if r["accepted"] == "True" and twin:
            d = value(r) - value(twin[0])
            if math.isfinite(d):
                diffs.append(d)
    m, se = mean_se(diffs)
    return m, se, len(diffs)


def log_of(key: str) -> Any:
    """ln |X| of a run row (NaN where X is not positive in magnitude)."""
    return lambda r: math.log(abs(num(r[key]))) if abs(num(r[key])) > 0 else math.nan


def paired(rows: list[dict[str, str]], y_m: float, n_c: float, key: str) -> tuple[float, float, int]:
    """C.2: the mean over seeds of ln X(n_c) - ln X(20), paired by the seed's base state."""
    return paired_value(rows, y_m, n_c, log_of(key))


def time_step_systematic(rows: list[dict[str, str]], y_m: float) -> dict[str, float] | None:
    """PROTOCOL-2 C.2 -> D: the time step's measured systematic at (0.9, y_m), n_c = 200 against 20, as
    its size with its error, sqrt(mean^2 + s.e.^2), on ln r (= ln gammadot_b - ln |gammadot_m|, paired per
    seed) and on ln R_edge; None until three seeds are paired (the provisional parts hold until then)."""
    ln_r = lambda r: log_of("gammadot_b")(r) - log_of("gammadot_m")(r)  # noqa: E731
    m, se, n = paired_value(rows, y_m, 200.0, ln_r)
    m_edge, se_edge, n_edge = paired(rows, y_m, 200.0, "R_edge")
    if min(n, n_edge) < MIN_REALIZATIONS:
        return None
    return {"ln_r": math.hypot(m, se), "ln_R_edge": math.hypot(m_edge, se_edge), "seeds": float(min(n, n_edge))}


def report(page: str = os.path.join(OUT, "experiments.md")) -> None:
    """experiments.md (or `page`) from the committed experiments_runs.csv."""
    path = os.path.join(OUT, "experiments_runs.csv")
    if not os.path.exists(path):
        print("no finished point of the experiments yet")
        return
    rows = list(csv.DictReader(open(path)))
    accepted = [r for r in rows if r["accepted"] == "True"]
    decisive = {(num(r["Y_b"]), num(r["Y_m"])): r for r in csv.DictReader(open(os.path.join(OUT, "conditions.csv")))}
    lines = ["# PROTOCOL-2 section C: the experiments (issue 40)", "",
             "Generated by `studies/model_side/experiments.py report` from `experiments_runs.csv`; the campaigns are "
             "`profiles/campaigns/model_side.toml` and C.2's fourth (0.9, -0.5) seed, `model_side_seed4.toml` "
             f"(PROTOCOL-2's deviation of 15:10) ({len(rows)} finished points, {len(accepted)} accepted by A.4: the "
             "set points, steady, the wall stress within 0.2 %, the drive's halves within 3 errors).", "",
             "## C.2 The time step (paired from one state per seed; 2 000 t0 each)", "",
             "| condition | X | n_c = 50 − 20 | n_c = 200 − 20 | reading (2 s.e.) |", "| --- | --- | --- | --- | --- |"]
    for y_m in (-0.5, 0.9):
        for key, label in (("gammadot_m", "ln γ̇_m"), ("gammadot_b", "ln γ̇_b"), ("R_edge", "ln R_edge"), ("ell", "ln ℓ")):
            if key == "ell" and y_m != 0.9:
                continue
            cells, reading = [], "undecided (< 3 seeds)"
            for n_c in (50.0, 200.0):
                m, se, n = paired(rows, y_m, n_c, key)
                cells.append(f"{m:+.3f} ± {se:.3f} ({n} seeds)" if n else "—")
                if n_c == 200.0 and n >= MIN_REALIZATIONS:
                    reading = "moves it" if abs(m) > 2 * se else "does not move it"
            lines.append(f"| (0.9, {y_m:+g}) | {label} | {cells[0]} | {cells[1]} | {reading} |")
    lines += ["", "## C.1 A wide band (H_b = 7, 2H_m = 29, Y_b = 0.9)", "",
              "| Y_m | accepted | ℓ_m (sinh fit of the core) | √(ν/(1 − \\|Y_m\\|)) | R_edge | its null (nonlinear: I / fluidity) | reading |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    for y_m in (-0.5, 0.6, 0.9):
        members = [r for r in accepted if r["group"] == "c1_wide_band" and num(r["Y_m"]) == y_m]
        ell, ell_se = mean_se([num(r["ell_band"]) for r in members])
        r_edge, r_se = mean_se([num(r["R_edge"]) for r in members])
        null, null_fl = mean_se([num(r["model_R_edge"]) for r in members])[0], mean_se([num(r["model_R_edge_fluidity"]) for r in members])[0]
        model_ell = mean_se([num(r["ell_band_model"]) for r in members])[0]
        reading = "undecided"
        if len(members) >= MIN_REALIZATIONS and y_m != 0.9:
            short = model_ell - ell > 2 * ell_se
            jump = r_edge - null > 2 * r_se
            reading = ("a jump at the interface" if jump else "no jump") + ("; ℓ_m is short" if short else "; ℓ_m as the model")
        lines.append(f"| {y_m:+g} | {len(members)} | {ell:.2f} ± {ell_se:.2f} | {model_ell:.2f} | {r_edge:.2f} ± {r_se:.2f} | "
                     f"{null:.2f} / {null_fl:.2f} | {reading} |")
    lines += ["", "## C.3 The wall speed at Y_m = Y_b = 0.9 (against the decisive V = 1)", "",
              "| V | accepted | r | ln r − ln r(V = 1) | the nonlinear model's change | reading |", "| --- | --- | --- | --- | --- | --- |"]
    base = decisive.get((0.9, 0.9))
    for v in (0.25, 4.0):
        members = [r for r in accepted if r["group"] == "c3_wall_speed" and num(r["V"]) == v]
        if len(members) < 2 or base is None:
            lines.append(f"| {v:g} | {len(members)} | — | — | — | undecided |")
            continue
        lr, lr_err = ln_r(members)
        change = lr - math.log(num(base["r"]))
        error = math.hypot(lr_err, num(base["ln_r_err"]))
        model_change = math.log(mean_se([num(r["model_r"]) for r in members])[0]) - math.log(num(base["r_nonlinear"]))
        reading = ("undecided" if len(members) < MIN_REALIZATIONS else
                   "the gap moves as the model says" if abs(change - model_change) <= 2 * error else "it does not")
        lines.append(f"| {v:g} | {len(members)} | {math.exp(lr):.1f} | {change:+.2f} ± {error:.2f} | {model_change:+.2f} | {reading} |")
    lines += ["", "## C.4 The width L_x = 72 (against the decisive L_x = 36)", "",
              "| condition | accepted | r | ln r − ln r(36) | ℓ | the walls' slip | reading |", "| --- | --- | --- | --- | --- | --- | --- |"]
    for y_m in (-0.5, 0.9):
        members = [r for r in accepted if r["group"] == "c4_width" and num(r["Y_m"]) == y_m]
        ref = decisive.get((0.9, y_m))
        if len(members) < 2 or ref is None:
            lines.append(f"| (0.9, {y_m:+g}) | {len(members)} | — | — | — | — | undecided |")
            continue
        lr, lr_err = ln_r(members)
        d, e = lr - math.log(num(ref["r"])), math.hypot(lr_err, num(ref["ln_r_err"]))
        ell_mean, ell_se = mean_se([num(r["ell"]) for r in members])
        slip = mean_se([num(r["wall_slip"]) for r in members])[0]
        reading = ("undecided" if len(members) < MIN_REALIZATIONS else
                   "the width does not cut the rearrangements off" if abs(d) <= 2 * e else "the width matters")
        lines.append(f"| (0.9, {y_m:+g}) | {len(members)} | {math.exp(lr):.1f} | {d:+.2f} ± {e:.2f} | "
                     f"{ell_mean:.2f} ± {ell_se:.2f} | {slip:.2f} | {reading} |")
    lines += ["", "Runs not accepted: " + ("; ".join(f"{r['run']} ({r['rejected_because']})" for r in rows if r["accepted"] != "True") or "none"), ""]
    with open(page, "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {page}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("step", choices=["compute", "report"])
    parser.add_argument("--dem2d", default=os.path.join(ROOT, "build/release/drivers/dem2d"))
    a = parser.parse_args(argv)
    if a.step == "compute":
        compute(a.dem2d)
    else:
        report()
    return 0


if __name__ == "__main__":
    sys.exit(main())
