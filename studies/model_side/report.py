"""The second step of the model-side study (model_side.py): from the committed CSVs alone --
docs/results/campaigns/decisive/report/runs.csv (the data's estimators per run) and
docs/results/paper/model_side/{model_runs,nu_refit,f0_acceptance}.csv (the models per run and
variant) -- the conditions, every verdict's error budget (PROTOCOL-2 section D), verdicts.csv,
conditions.csv, the figures and report.md. `verdicts()` is what the tests recompute.
"""
from __future__ import annotations

import csv
import math
import os
import sys
from dataclasses import dataclass, field
from typing import Any

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "python"))
sys.path.append(ROOT)  # the other studies as packages: studies.paper, studies.decisive, ...

from dem2d import models  # noqa: E402
from dem2d.stats import mean_se  # noqa: E402

RUNS = os.path.join(ROOT, "docs/results/campaigns/decisive/report/runs.csv")
RUNS_F0 = os.path.join(ROOT, "docs/results/campaigns/decisive/report/runs_f0.csv")
EXPERIMENTS = os.path.join(ROOT, "docs/results/paper/model_side/experiments_runs.csv")  # section C's runs
MIN_REALIZATIONS = 3
TIME_STEP_LN_R = 0.10  # PROTOCOL-2 D, provisional until C.2
DRIFT_LN_R = 0.028
H_B_NOMINAL, H_M = 19.0, 2.5
MU_C_VARIANTS = ("central", "mu_c_minus", "mu_c_plus", "form_b", "form_c")
NU_VARIANTS = ("central", "nu_minus", "nu_plus", "nu_ell_of_Y", "nu_window_low", "nu_window_high")
Y_BS = (0.8, 0.9, 0.95)


def read(path: str) -> list[dict[str, str]]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(v: Any) -> float:
    try:
        return float(v)
    except (TypeError, ValueError):
        return math.nan


@dataclass
class Condition:
    """A (Y_b, Y_m) condition of the main series: its accepted runs' data and models."""
    y_b: float
    y_m: float
    data: list[dict[str, str]] = field(default_factory=list)                # runs.csv rows, accepted (amended)
    model: dict[str, list[dict[str, str]]] = field(default_factory=dict)    # variant -> model_runs rows

    @property
    def decided(self) -> bool:
        return len(self.data) >= MIN_REALIZATIONS

    def data_mean(self, key: str) -> tuple[float, float]:
        return mean_se([num(r[key]) for r in self.data])

    def model_mean(self, key: str, variant: str = "central") -> float:
        return mean_se([num(r[key]) for r in self.model[variant]])[0]

    def ln_r_data(self) -> tuple[float, float]:
        """ln r, r = mean gammadot_b / |mean gammadot_m| (PROTOCOL.md section 3), gammadot_b where Y (with
        mu_c(a)) crosses 1 -- the crossings the model is read at -- and its relative error."""
        b, b_se = mean_se([num(r["gammadot_b_measured"]) for r in self.model["central"]])
        m, m_se = self.data_mean("gammadot_m")
        return math.log(b / abs(m)), math.hypot(b_se / b, m_se / m)

    def spread(self, key: str, variants: tuple[str, ...], transform: Any = math.log) -> float:
        """Half the range of the model's condition mean over the variants (a part of the budget)."""
        values = [transform(self.model_mean(key, v)) for v in variants]
        return 0.5 * (max(values) - min(values))


def conditions(model_rows: list[dict[str, str]], runs: list[dict[str, str]], delta: float = 5.0,
               groups: tuple[str, ...] = ("Yb_Ym",)) -> dict[tuple[float, float], Condition]:
    """The accepted (amended) runs of the groups at wall layer delta, line width 1, n_c = 20, by (Y_b, Y_m)."""
    by_run = {r["run"]: r for r in runs}
    out: dict[tuple[float, float], Condition] = {}
    for row in model_rows:
        if not (num(row["Delta"]) == delta and num(row["line_width"]) == 1 and num(row["n_c"]) == 20):
            continue
        if row["accepted_amended"] != "True" or not row["run"].startswith(groups):
            continue
        key = (num(row["Y_b"]), num(row["Y_m"]))
        c = out.setdefault(key, Condition(*key))
        c.model.setdefault(row["variant"], []).append(row)
        if row["variant"] == "central":
            c.data.append({**by_run[row["run"]], **row})
    return out


@dataclass
class Budget:
    """A comparison d = data - model with its parts; the verdict at the total and at each part's ends."""
    d: float
    parts: dict[str, float]

    @property
    def total(self) -> float:
        return math.sqrt(sum(p * p for p in self.parts.values()))

    def z(self) -> float:
        return self.d / self.total

    def consistent(self) -> bool:
        return abs(self.d) <= 2 * self.total

    def deciding(self) -> str:
        """'' when the verdict holds at both ends of every systematic part taken alone, else that part."""
        base = self.consistent()
        for name, p in self.parts.items():
            if name == "statistical":
                continue
            rest = math.sqrt(max(0.0, self.total ** 2 - p * p))
            for end in (self.d + p, self.d - p):
                if (abs(end) <= 2 * rest) != base:
                    return name
        return ""

    def text(self) -> str:
        parts = ", ".join(f"{k} {v:.3g}" for k, v in self.parts.items())
        return f"{self.d:+.3f} ± {self.total:.3f} ({self.z():+.1f} total errors; parts: {parts})"


def measured_time_step(c: Condition) -> dict[str, float] | None:
    """C.2's measured systematic for this condition's band (the (0.9, -0.5) pairs for Y_m < 0, the
    (0.9, 0.9) pairs for the others), or None while C.2 is undecided (PROTOCOL-2 D, its deviation of
    14:40 UTC)."""
    if not os.path.exists(EXPERIMENTS):
        return None
    import experiments  # noqa: E402 (it imports this study's model_side, as this module does)
    return experiments.time_step_systematic(read(EXPERIMENTS), -0.5 if c.y_m < 0 else 0.9)


def ln_r_budget(c: Condition, model_key: str) -> Budget:
    ln_r, stat = c.ln_r_data()
    measured = measured_time_step(c)
    return Budget(ln_r - math.log(c.model_mean(model_key)), {
        "statistical": stat,
        "mu_c": c.spread(model_key, MU_C_VARIANTS),
        "nu": c.spread(model_key, NU_VARIANTS),
        "time step": measured["ln_r"] if measured else TIME_STEP_LN_R,
        "drive drift": DRIFT_LN_R})


def r_edge_budget(c: Condition, model_key: str) -> Budget:
    r, se = c.data_mean("R_outer_over_inner")
    ident = lambda x: x  # noqa: E731
    return Budget(r - c.model_mean(model_key), {
        "statistical": se,
        "mu_c": c.spread(model_key, MU_C_VARIANTS, ident),
        "nu": c.spread(model_key, NU_VARIANTS, ident),
        "time step": (measured["ln_R_edge"] * r if (measured := measured_time_step(c)) else tier_check_r_edge_part(c))})


_TIER: dict[str, float] = {}


def tier_check_r_edge_part(c: Condition) -> float:
    """The provisional time-step part of R_edge: the tier check's (0.9, -0.5) runs at n_c = 50 against the
    same seeds at n_c = 20, |ln R(50) - ln R(20)|, times R (PROTOCOL-2 D until C.2)."""
    if "ln" not in _TIER:
        runs = read(RUNS)
        r50 = mean_se([num(r["R_outer_over_inner"]) for r in runs if r["run"].startswith("tier_check/")])[0]
        r20 = mean_se([num(r["R_outer_over_inner"]) for r in runs
                       if r["run"] in ("Yb_Ym_s12/yield_bulk0.9_yield_band-0.5_seed1", "Yb_Ym_s12/yield_bulk0.9_yield_band-0.5_seed2")])[0]
        _TIER["ln"] = abs(math.log(r50 / r20))
    return _TIER["ln"] * c.data_mean("R_outer_over_inner")[0]


def exponent(ys: list[float], ells: list[float], errors: list[float]) -> tuple[float, float]:
    """n of ell = A (1 - Y)^-n by weighted least squares in ln ell against -ln(1 - Y) (3 points)."""
    x = [-math.log(1 - y) for y in ys]
    yv = [math.log(e) for e in ells]
    w = [(e / s) ** 2 if s > 0 else 1.0 for e, s in zip(ells, errors)]
    sw, sx, sy = sum(w), sum(wi * xi for wi, xi in zip(w, x)), sum(wi * yi for wi, yi in zip(w, yv))
    sxx = sum(wi * xi * xi for wi, xi in zip(w, x)) - sx * sx / sw
    sxy = sum(wi * xi * yi for wi, xi, yi in zip(w, x, yv)) - sx * sy / sw
    n = sxy / sxx
    resid = sum(wi * (yi - (sy / sw + n * (xi - sx / sw))) ** 2 for wi, xi, yi in zip(w, x, yv))
    return n, math.sqrt(1 / sxx) * math.sqrt(max(1.0, resid / max(1, len(x) - 2)))


def settled_y(c: Condition) -> float:
    """Y_b re-expressed with mu_c(a) (Y scales as 1 / mu_c)."""
    return mean_se([num(r["Y_b_measured"]) * num(r["mu_c_run"]) / num(r["mu_c"]) for r in c.data])[0]


def property1(conds: dict[tuple[float, float], Condition]) -> dict[str, Any]:
    cells = [conds[(y, y)] for y in Y_BS if (y, y) in conds]
    decided = all(c.decided for c in cells) and len(cells) == 3
    ys = [settled_y(c) for c in cells]
    data = [c.data_mean("ell_d") for c in cells]
    n_data, n_err = exponent(ys, [m for m, _ in data], [s for _, s in data])
    window_ns = []
    for column in ("ell_d_w13", "ell_d_w16.5", "ell_d_w18.5", "ell_d"):
        means = [c.data_mean(column) for c in cells]
        window_ns.append(exponent(ys, [m for m, _ in means], [s for _, s in means])[0])
    def model_n(variant: str) -> float:
        return exponent(ys, [c.model_mean("ge_ell", variant) for c in cells], [1e-3] * len(cells))[0]
    n_model = model_n("central")
    spread = lambda vs: 0.5 * (max(map(model_n, vs)) - min(map(model_n, vs)))  # noqa: E731
    budget = Budget(n_data - n_model, {"statistical": n_err, "fit window": 0.5 * (max(window_ns) - min(window_ns)),
                                       "mu_c": spread(MU_C_VARIANTS), "nu": spread(NU_VARIANTS)})
    ells = "; ".join(f"ell({y:.2f}) = {m:.2f} ± {s:.2f} d against the model's {c.model_mean('ge_ell'):.2f}"
                     for y, (m, s), c in zip(Y_BS, data, cells))
    verdict = "undecided" if not decided else ("fragile" if budget.deciding() else
                                               "reproduced" if budget.consistent() else "not reproduced")
    short = (f"n = {n_data:.3f} ± {n_err:.3f} (data) against the nonlinear model's {n_model:.3f} through the same sinh "
             f"fit: {budget.d:+.3f} ± {budget.total:.3f} with the full budget ({budget.z():+.1f} errors; the linear theory's "
             f"1/2 is not the estimator's); ell(0.90) = {data[1][0]:.2f} d")
    return {"property": 1, "verdict_word": verdict, "short": short, "claim": "ell diverges as (1 - Y_b)^(-1/2); ell ~ 10 d at Y_b = 0.9",
            "number": f"n = {n_data:.3f} ± {n_err:.3f} (data, the 20.5 d sinh fit) against the nonlinear model's "
                      f"n = {n_model:.3f} through the same fit (the linear theory's 1/2); {ells}",
            "comparison": budget.text(), "verdict": f"{verdict} (the model's n, not 1/2, is the estimator's prediction)",
            "deciding_part": budget.deciding(), "figure": "model_side/ell_models.png"}


def property7(conds: dict[tuple[float, float], Condition]) -> dict[str, Any]:
    lines, verdicts, deciding = [], [], set()
    for (y_b, y_m), c in sorted(conds.items()):
        if not c.decided:
            lines.append(f"({y_b:g}, {y_m:g}) undecided ({len(c.data)} accepted)")
            verdicts.append("undecided")
            continue
        nl = ln_r_budget(c, "ge_r")
        lin = ln_r_budget(c, "eq5_measured_hb")
        ln_r = c.ln_r_data()[0]
        lines.append(f"({y_b:g}, {y_m:g}): r = {math.exp(ln_r):.1f} against the nonlinear model's "
                     f"{c.model_mean('ge_r'):.1f} (ln {nl.text()}), Eq. 5 at the measured H_b "
                     f"{c.model_mean('eq5_measured_hb'):.1f} (ln {lin.d:+.2f})")
        part = nl.deciding()
        verdicts.append("fragile" if part else "consistent" if nl.consistent() else "inconsistent")
        if part:
            deciding.add(part)
    if "inconsistent" in verdicts:
        verdict = "not reproduced"
    elif "fragile" in verdicts:
        verdict = "fragile"
    elif "undecided" in verdicts:
        verdict = "undecided"
    else:
        verdict = "reproduced"
    counts = {v: verdicts.count(v) for v in ("consistent", "inconsistent", "fragile", "undecided")}
    def series(y_m_of: Any) -> str:
        parts = []
        for y_b in Y_BS:
            c = conds.get((y_b, y_m_of(y_b)))
            parts.append(f"{ln_r_budget(c, 'ge_r').d:+.2f} ± {ln_r_budget(c, 'ge_r').total:.2f}" if c and c.decided else "undecided")
        return ", ".join(parts)
    short = (f"ln r - ln r(nonlinear) at Y_b = 0.80, 0.90, 0.95: Y_m = -0.5 {series(lambda y: -0.5)}; +0.6 "
             f"{series(lambda y: 0.6)}; Y_m = Y_b {series(lambda y: y)}")
    return {"property": 7, "verdict_word": verdict, "short": short, "claim": "Eq. 5 (the non-local model) with no adjustable parameter",
            "number": "; ".join(lines), "comparison": ", ".join(f"{n} {v}" for v, n in counts.items() if n),
            "verdict": verdict + " against the nonlinear model", "deciding_part": ", ".join(sorted(deciding)),
            "figure": "model_side/ratio_models.png"}


def property8(conds: dict[tuple[float, float], Condition]) -> dict[str, Any]:
    lines, verdicts, deciding = [], [], set()
    for (y_b, y_m), c in sorted(conds.items()):
        if y_m == y_b:
            continue
        if not c.decided:
            lines.append(f"({y_b:g}, {y_m:g}) undecided")
            verdicts.append("undecided")
            continue
        ge, fl = r_edge_budget(c, "ge_R_edge"), r_edge_budget(c, "fl_R_edge")
        r, se = c.data_mean("R_outer_over_inner")
        lines.append(f"({y_b:g}, {y_m:+g}): R_edge = {r:.2f} ± {se:.2f} against the windows' nulls "
                     f"{c.model_mean('ge_R_edge'):.2f} (gradient expansion, {ge.z():+.1f}) and "
                     f"{c.model_mean('fl_R_edge'):.2f} (fluidity, {fl.z():+.1f}); linear "
                     f"{c.model_mean('R_null_linear_ge'):.2f} / {c.model_mean('R_null_linear_fluidity'):.2f}")
        if y_m < 0:  # the paper's claim: no discontinuity (the gradient expansion's join) for Y_m < 0
            ok, part = ge.consistent(), ge.deciding()
        else:        # and one (R above the gradient expansion's null) for Y_m > 0
            ok, part = ge.d > 2 * ge.total, ge.deciding()
        verdicts.append("fragile" if part else "consistent" if ok else "inconsistent")
        if part:
            deciding.add(part)
    verdict = ("not reproduced" if "inconsistent" in verdicts else "fragile" if "fragile" in verdicts
               else "undecided" if "undecided" in verdicts else "reproduced")
    def zs(y_m: float, key: str) -> str:
        return ", ".join(f"{r_edge_budget(conds[(y, y_m)], key).z():+.1f}" for y in Y_BS
                         if (y, y_m) in conds and conds[(y, y_m)].decided)
    short = (f"Y_m = -0.5: R_edge against the window null of the gradient expansion {zs(-0.5, 'ge_R_edge')} errors, of "
             f"the fluidity join {zs(-0.5, 'fl_R_edge')}; +0.6: above the gradient expansion's null by {zs(0.6, 'ge_R_edge')}")
    return {"property": 8, "verdict_word": verdict, "short": short, "claim": "R = 1 (no jump) for Y_m < 0; R > 1 and a phi jump for f = 0.4, Y_m > 0",
            "number": "; ".join(lines), "comparison": ", ".join(verdicts),
            "verdict": verdict + " against the window-consistent nulls (f = 0.4)",
            "deciding_part": ", ".join(sorted(deciding)), "figure": "model_side/R_edge_nulls.png"}


def property6() -> dict[str, Any]:
    """f = 0: r(+0.6) against r(-0.6), re-read with PROTOCOL-2 A.4's wall-stress tolerance."""
    accepted = {r["run"]: r["accepted_amended"] == "True"
                for r in read(os.path.join(ROOT, "docs/results/paper/model_side/f0_acceptance.csv"))}
    runs = [r for r in read(RUNS_F0) if accepted.get(r["run"])]
    def ln_r(y_m: float) -> tuple[float, float, int]:
        members = [r for r in runs if num(r["Y_m"]) == y_m]
        b, b_se = mean_se([num(r["gammadot_b_Y1"]) for r in members])
        m, m_se = mean_se([num(r["gammadot_m"]) for r in members])
        return math.log(b / abs(m)), math.hypot(b_se / b, m_se / m), len(members)
    (a, sa, na), (b, sb, nb) = ln_r(0.6), ln_r(-0.6)
    decided = na >= MIN_REALIZATIONS and nb >= MIN_REALIZATIONS
    d, e = b - a, math.hypot(sa, sb)
    verdict = "undecided" if not decided else "reproduced" if abs(d) <= 2 * e else "not reproduced"
    short = f"r(-0.6) / r(+0.6) = {math.exp(d):.2f} at f = 0 (ln {d:+.2f} ± {e:.2f}, {d / e:+.1f} errors)"
    return {"property": 6, "verdict_word": verdict, "short": short, "claim": "frictionless curves symmetric in Y_m",
            "number": f"f = 0, Y_b = 0.9: r(+0.6) = {math.exp(a):.1f} ({na} runs), r(-0.6) = {math.exp(b):.1f} ({nb} runs)",
            "comparison": f"ln r(-0.6) - ln r(+0.6) = {d:+.2f} ± {e:.2f} ({d / e:+.1f} errors)",
            "verdict": verdict + " (PROTOCOL-2 A.4's wall-stress tolerance: the third -0.6 run accepted)",
            "deciding_part": "", "figure": "fig3d_rate_vs_Ym.png"}


def band_factor(conds: dict[tuple[float, float], Condition]) -> list[dict[str, Any]]:
    """F(Y_m) = r(Y_m) / r(Y_m = Y_b) at each Y_b: data, nonlinear and linear (B.5); the phi jump beside it."""
    rows = []
    for (y_b, y_m), c in sorted(conds.items()):
        control = conds.get((y_b, y_b))
        if y_m == y_b or control is None:
            continue
        (a, sa), (b, sb) = c.ln_r_data(), control.ln_r_data()
        jump, jump_se = c.data_mean("phi_jump")
        rows.append({"Y_b": y_b, "Y_m": y_m, "decided": c.decided and control.decided,
                     "F_data": math.exp(a - b), "ln_F_err": math.hypot(sa, sb),
                     "F_nonlinear": c.model_mean("ge_r") / control.model_mean("ge_r"),
                     "F_nonlinear_fluidity": c.model_mean("fl_r") / control.model_mean("fl_r"),
                     "F_eq5": c.model_mean("eq5_measured_hb") / control.model_mean("eq5_measured_hb"),
                     "phi_jump": jump, "phi_jump_se": jump_se})
    return rows


def condition_table(conds: dict[tuple[float, float], Condition]) -> list[dict[str, Any]]:
    rows = []
    for (y_b, y_m), c in sorted(conds.items()):
        ln_r, ln_err = c.ln_r_data()
        r, r_se = c.data_mean("R_outer_over_inner")
        eq5_nominal = mean_se([models.eq5(H_B_NOMINAL, H_M, num(m["ell_bulk_linear"]), num(m["ell_band_linear"]))
                               for m in c.model["central"]])[0]
        rows.append({"Y_b": y_b, "Y_m": y_m, "accepted": len(c.data), "decided": c.decided,
                     "r": math.exp(ln_r), "ln_r_err": ln_err,
                     "r_nonlinear": c.model_mean("ge_r"), "r_nonlinear_fluidity": c.model_mean("fl_r"),
                     "eq5_measured_hb": c.model_mean("eq5_measured_hb"), "eq5_nominal_hb": eq5_nominal,
                     "exact_measured_hb": c.model_mean("exact_measured_hb"), "h_b_measured": c.model_mean("h_b_measured"),
                     "R_edge": r, "R_edge_se": r_se, "R_null_nonlinear_ge": c.model_mean("ge_R_edge"),
                     "R_null_nonlinear_fluidity": c.model_mean("fl_R_edge"),
                     "R_null_linear_ge": c.model_mean("R_null_linear_ge"),
                     "R_null_linear_fluidity": c.model_mean("R_null_linear_fluidity"),
                     "ell": c.data_mean("ell_d")[0] if y_m == y_b else math.nan,
                     "ell_nonlinear": c.model_mean("ge_ell") if y_m == y_b else math.nan})
    return rows


def layer_rule(model_rows: list[dict[str, str]], runs: list[dict[str, str]]) -> list[dict[str, Any]]:
    """B.3: PROTOCOL.md section 5's layer rule read against Eq. 5 at the nominal and the measured H_b, and
    against the nonlinear model: at Y_b = 0.9, the offset ln r - ln(model) at Delta = 2.5 against 10 d."""
    by_delta = {d: conditions(model_rows, runs, d, ("layers",) if d != 5 else ("Yb_Ym",)) for d in (2.5, 5.0, 10.0)}
    rows = []
    for y_m in (-0.5, 0.9):
        cells = {d: by_delta[d].get((0.9, y_m)) for d in by_delta}
        row: dict[str, Any] = {"Y_m": y_m, **{f"accepted_Delta{d:g}": len(c.data) if c else 0 for d, c in cells.items()}}
        thin, thick = cells[2.5], cells[10.0]
        decided = bool(thin and thick and thin.decided and thick.decided)
        for label, key in (("eq5_nominal", None), ("eq5_measured", "eq5_measured_hb"), ("nonlinear", "ge_r")):
            def offset(c: Condition) -> float:
                model = (mean_se([models.eq5(H_B_NOMINAL, H_M, num(m["ell_bulk_linear"]), num(m["ell_band_linear"]))
                                  for m in c.model["central"]])[0] if key is None else c.model_mean(key))
                return c.ln_r_data()[0] - math.log(model)
            if not decided:
                row[f"{label}_offset_change"], row[f"{label}_error"], row[f"{label}_reading"] = math.nan, math.nan, "undecided"
                continue
            assert thick is not None and thin is not None  # decided: both layers have their realizations
            change = offset(thick) - offset(thin)  # > 0: the thin layers are closer to the model
            error = math.hypot(thin.ln_r_data()[1], thick.ln_r_data()[1])
            row[f"{label}_offset_change"], row[f"{label}_error"] = change, error
            row[f"{label}_reading"] = ("the thin layers closer by > 2 errors" if change > 2 * error else
                                       "the thick layers closer by > 2 errors" if change < -2 * error else
                                       "no dependence on Delta within 2 errors")
        rows.append(row)
    return rows


def verdicts(out: str) -> list[dict[str, Any]]:
    conds = conditions(read(os.path.join(out, "model_runs.csv")), read(RUNS))
    return [property1(conds), property6(), property7(conds), property8(conds)]


# Rows 2-5: the earlier campaigns re-read with the decisive campaign's realization spread (reread.md,
# `python -m studies.paper.reread`); every number quoted here must be one reread computes (the tests check it).
EARLIER = {
    2: ("gammadot_m ∝ gammadot_b (Fig. 3a)",
        "a constant ratio over three wall speeds: chi²/dof 1.10, p = 0.33 (with gammadot_m's error and s alone p = 0.089)",
        "reproduced", "fig3a_linearity.png"),
    3: ("gammadot_m decays ~exponentially with 1 - \\|Y_m\\|",
        "k = 2.75 +- 0.74 against Eq. 5's 2.09 (f = 0.4, Y_m < 0); faster than Eq. 5 at f = 0, Y_m > 0 (+2.3 combined errors)",
        "reproduced", "decay_fits.csv"),
    4: ("collapse by gammadot_B = gammadot_b exp(-H_b/ell) (Fig. 3b)",
        "one constant per Y_m group: chi²/dof 0.84 at Y_m ≈ 0.6; 3.79 and 2.85 at -0.5 and Y_b with every point "
        "(0.33 and 0.13 without the two set aside after the data)", "fragile", "fig3b_collapse.png"),
    5: ("a wider band decays faster (Fig. 3c)",
        "ln fall 4.41 +- 0.25 at H_m = 14.5 d against 1.23 +- 0.30 at 2.5 d (+8.2 combined errors); 7.5 d +1.8",
        "reproduced", "fig3c_band_width.png"),
}
PAPER_CLAIMS = {1: "ell diverges as (1 - Y_b)^(-1/2); ell ~ 10 d at Y_b = 0.9", 6: "frictionless curves symmetric in Y_m",
                7: "Eq. 5 with no adjustable parameter", 8: "R = 1 for Y_m < 0; R > 1 and a phi jump for f = 0.4, Y_m > 0"}


def readme_table(vs: list[dict[str, Any]]) -> str:
    """The results page's first table: one line per property (PROTOCOL-2 E)."""
    by = {v["property"]: v for v in vs}
    lines = ["| # | the paper's claim | dem2d (full error) | verdict | figure |", "| --- | --- | --- | --- | --- |"]
    for n in range(1, 9):
        if n in EARLIER:
            claim, number, verdict, figure = EARLIER[n]
        else:
            v = by[n]
            claim, number, verdict, figure = PAPER_CLAIMS[n], v["short"], v["verdict_word"], v["figure"]
        lines.append(f"| [{n}](property-{n}.md) | {claim} | {number} | **{verdict}** | `{figure}` |")
    return "\n".join(lines)


def write_readme_table(vs: list[dict[str, Any]], readme: str) -> None:
    text = open(readme).read()
    begin, end = "<!-- verdict-table:begin -->", "<!-- verdict-table:end -->"
    head, rest = text.split(begin)
    _, tail = rest.split(end)
    with open(readme, "w") as f:
        f.write(head + begin + "\n" + readme_table(vs) + "\n" + end + tail)


def write_csv(path: str, rows: list[dict[str, Any]]) -> None:
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for row in rows:
            w.writerow({k: f"{v:.6g}" if isinstance(v, float) else v for k, v in row.items()})


def figures(conds: dict[tuple[float, float], Condition], out: str) -> None:
    from dem2d.plotting import plt, save
    # r against Y_m at each Y_b: data, the nonlinear model (both joins), Eq. 5 at the measured H_b
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), sharey=True)
    for ax, y_b in zip(axes, Y_BS):
        cs = sorted((c for (yb, _), c in conds.items() if yb == y_b), key=lambda c: c.y_m)
        xs = [c.y_m for c in cs]
        ax.errorbar(xs, [math.exp(c.ln_r_data()[0]) for c in cs],
                    yerr=[math.exp(c.ln_r_data()[0]) * c.ln_r_data()[1] for c in cs], fmt="ko", label="DEM (Y = 1)")
        ax.plot(xs, [c.model_mean("ge_r") for c in cs], "s-", label="nonlinear, I join")
        ax.plot(xs, [c.model_mean("fl_r") for c in cs], "^--", label="nonlinear, fluidity join")
        ax.plot(xs, [c.model_mean("eq5_measured_hb") for c in cs], "v:", label="Eq. 5, measured H_b")
        ax.set_yscale("log")
        ax.set_title(f"Y_b = {y_b:g}")
        ax.set_xlabel("Y_m")
    axes[0].set_ylabel("r = gammadot_b / |gammadot_m|")
    axes[0].legend(fontsize=7)
    save(fig, os.path.join(out, "ratio_models.png"))
    # R_edge against its window-consistent nulls
    fig, ax = plt.subplots(figsize=(6, 4))
    cs = sorted((c for c in conds.values() if c.y_m != c.y_b), key=lambda c: (c.y_m, c.y_b))
    xs = list(range(len(cs)))
    ax.errorbar(xs, [c.data_mean("R_outer_over_inner")[0] for c in cs],
                yerr=[c.data_mean("R_outer_over_inner")[1] for c in cs], fmt="ko", label="DEM")
    for key, style, label in (("ge_R_edge", "s", "nonlinear, I join"), ("fl_R_edge", "^", "nonlinear, fluidity join"),
                              ("R_null_linear_ge", "x", "linear, I join"), ("R_null_linear_fluidity", "+", "linear, fluidity")):
        ax.plot(xs, [c.model_mean(key) for c in cs], style, label=label)
    ax.set_xticks(xs, [f"{c.y_b:g}, {c.y_m:+g}" for c in cs], rotation=30, fontsize=7)
    ax.set_ylabel("R_edge (outer / inner, the windows of section 3)")
    ax.axhline(1, color="gray", lw=0.5)
    ax.legend(fontsize=7)
    save(fig, os.path.join(out, "R_edge_nulls.png"))
    # the band's own factor against Y_b
    fig, ax = plt.subplots(figsize=(6, 4))
    for y_m, colour in ((-0.5, "C0"), (0.6, "C1")):
        rows = [r for r in band_factor(conds) if r["Y_m"] == y_m]
        ax.errorbar([r["Y_b"] for r in rows], [r["F_data"] for r in rows],
                    yerr=[r["F_data"] * r["ln_F_err"] for r in rows], fmt="o", color=colour, label=f"DEM, Y_m = {y_m:+g}")
        ax.plot([r["Y_b"] for r in rows], [r["F_nonlinear"] for r in rows], "s-", color=colour, alpha=0.6, label="nonlinear")
        ax.plot([r["Y_b"] for r in rows], [r["F_eq5"] for r in rows], "v:", color=colour, alpha=0.6, label="Eq. 5")
    ax.set_yscale("log")
    ax.set_xlabel("Y_b")
    ax.set_ylabel("F = r(Y_m) / r(Y_m = Y_b)")
    ax.legend(fontsize=7)
    save(fig, os.path.join(out, "band_factor.png"))
    # ell at Y_m = Y_b: data, the nonlinear model through the same fit, the linear sqrt(nu / (1 - Y))
    fig, ax = plt.subplots(figsize=(5, 4))
    cells = [conds[(y, y)] for y in Y_BS]
    ax.errorbar([settled_y(c) for c in cells], [c.data_mean("ell_d")[0] for c in cells],
                yerr=[c.data_mean("ell_d")[1] for c in cells], fmt="ko", label="DEM (sinh fit, 20.5 d)")
    ax.plot([settled_y(c) for c in cells], [c.model_mean("ge_ell") for c in cells], "s-", label="nonlinear, same fit")
    ax.plot([settled_y(c) for c in cells], [c.model_mean("ell_bulk_linear") for c in cells], "v:", label="sqrt(nu / (1 - Y))")
    ax.set_xlabel("Y_b (mu_c of form (a))")
    ax.set_ylabel("ell (d)")
    ax.legend(fontsize=7)
    save(fig, os.path.join(out, "ell_models.png"))


def report(out: str) -> None:
    conds = conditions(read(os.path.join(out, "model_runs.csv")), read(RUNS))
    vs = verdicts(out)
    write_csv(os.path.join(out, "verdicts.csv"), vs)
    write_readme_table(vs, os.path.join(out, "..", "README.md"))
    write_csv(os.path.join(out, "conditions.csv"), condition_table(conds))
    write_csv(os.path.join(out, "band_factor.csv"), band_factor(conds))
    figures(conds, out)
    nu = read(os.path.join(out, "nu_refit.csv"))
    lines = ["# The verdicts' model side (issue 40; PROTOCOL-2.md)", "",
             "Generated by `studies/model_side/model_side.py report` from the committed CSVs; do not edit.", "",
             "## Verdicts", "", "| property | claim | dem2d | comparison (data - model, its budget) | verdict | decided by |",
             "| --- | --- | --- | --- | --- | --- |"]
    for v in vs:
        lines.append(f"| {v['property']} | {v['claim']} | {v['number']} | {v['comparison']} | **{v['verdict']}** | "
                     f"{v['deciding_part'] or 'every part'} |")
    lines += ["", "## nu re-fitted (B.4)", "", "| variant | mu_c | window (d) | nu | error | chi2/dof |", "| --- | --- | --- | --- | --- | --- |"]
    lines += [f"| {r['variant']} | {num(r['mu_c']):.6g} | {r['window_d']} | {num(r['nu']):.3f} | {num(r['nu_err']):.3f} | "
              f"{num(r['chi2_per_dof']):.1f} |" for r in nu]
    lines += ["", "## The band's own factor (B.5)", "", "| Y_b | Y_m | F data | ln error | nonlinear | nonlinear, fluidity | Eq. 5 | phi jump |",
              "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    lines += [f"| {r['Y_b']:g} | {r['Y_m']:+g} | {r['F_data']:.2f} | {r['ln_F_err']:.2f} | {r['F_nonlinear']:.2f} | "
              f"{r['F_nonlinear_fluidity']:.2f} | {r['F_eq5']:.2f} | {r['phi_jump']:+.4f} ± {r['phi_jump_se']:.4f} |"
              for r in band_factor(conds)]
    layers = layer_rule(read(os.path.join(out, "model_runs.csv")), read(RUNS))
    write_csv(os.path.join(out, "layer_rule.csv"), layers)
    lines += ["", "## The layer rule at the measured H_b (B.3)", "",
              "ln r - ln(model) at Delta = 10 d minus the same at 2.5 d (Y_b = 0.9; > 0: the thin layers are closer to "
              "the model), against Eq. 5 at the nominal H_b = 19 d, at the measured H_b, and the nonlinear model:", "",
              "| Y_m | accepted (Delta 2.5 / 5 / 10) | Eq. 5, nominal H_b | Eq. 5, measured H_b | nonlinear |",
              "| --- | --- | --- | --- | --- |"]
    for r in layers:
        cells = [f"{r[f'{k}_offset_change']:+.2f} ± {r[f'{k}_error']:.2f} ({r[f'{k}_reading']})"
                 if math.isfinite(r[f"{k}_offset_change"]) else "undecided" for k in ("eq5_nominal", "eq5_measured", "nonlinear")]
        lines.append(f"| {r['Y_m']:+g} | {r['accepted_Delta2.5']} / {r['accepted_Delta5']} / {r['accepted_Delta10']} | "
                     + " | ".join(cells) + " |")
    lines += ["", "Figures: `ratio_models.png` (r against Y_m: data, both nonlinear joins, Eq. 5 at the measured H_b), "
              "`R_edge_nulls.png`, `band_factor.png`, `ell_models.png`; per condition: `conditions.csv`.", ""]
    with open(os.path.join(out, "report.md"), "w") as f:
        f.write("\n".join(lines))
    print(f"wrote {out}/report.md, verdicts.csv, conditions.csv, band_factor.csv and four figures")
