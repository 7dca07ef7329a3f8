"""Properties 2-5 re-read with the decisive campaign's realization spread (PROTOCOL.md section 5).

Section 5: "2-5 keep their earlier campaigns, re-read with the measured realization spread of section 2
as their error, and say so". The spread is measured here on section 2.1 (group Yb_Ym, Delta = 5, line
width 1, n_c = 20): per condition with >= 3 accepted runs, the sample s.d. of ln r, r =
gammadot_b(Y = 1)/|gammadot_m| per run, pooled over the conditions (variances weighted by their dof).
Each earlier single-realization point's error in ln is then sqrt(own_rel_err^2 + s^2), and the
earlier selections and fit forms (studies.paper.paper_figures) are applied again:
  2: |gammadot_m|/gammadot_b over the three wall speeds of the controlled series, a constant;
  3: the decay rates k of ln(|gammadot_m|/gammadot_b) in 1 - |Y_m| against Eq. 5's at the same points;
  4: the collapsed |gammadot_m|/gammadot_B, a common constant per Y_m group over H_b;
  5: the falls of |gammadot_m|/gammadot_b from Y_m ~ 0.88 to ~ 0.58 per band width against Eq. 5's.
Verdicts by section 5's rule: a difference is significant beyond 2 combined errors; a constant fails
when its chi2 p-value is below 0.0455 (the two-sided tail of 2 s.d.).

usage: PYTHONPATH=python /usr/bin/python3 -m studies.paper.reread [--paper DIR] [--decisive DIR] [--out FILE]
(--campaigns DIR: the earlier campaigns, default the parent of --decisive's campaign)
"""
from __future__ import annotations

import argparse
import csv
import math
import os
import re
from dataclasses import dataclass, field
from typing import Any, Sequence

import numpy as np
from scipy import stats

from dem2d import models
from . import paper_figures as pf
from studies.decisive.decisive_ell_and_R import MAIN  # the section 2.1 conditions

MIN_RUNS = 3
P_TWO_SIGMA = math.erfc(2 / math.sqrt(2))  # 0.0455
EARLIER = ("microrheometer_Ym", "microrheometer_Hb", "microrheometer_linearity", "microrheometer_Hm",
           "microrheometer_linearity_controlled", "microrheometer_seed2")
# the four realizations of the no-band cell at 2(H_b + H_m) = 43 d behind README's "~40 %"
# (campaign, group; Y_m target 0.9): a sensitivity reading, not the protocol's
NO_BAND_CELLS = (("microrheometer_Ym", "f0.4"), ("microrheometer_Hm", "Hm7.5"), ("microrheometer_Hm", "Hm14.5"),
                 ("microrheometer_seed2", "f0.4_seed2"))
# property 4's two points README row 4 sets aside, (H_b target, Y_m target): the reason it gives
EARLIER_VERDICT = {2: "undecided", 3: "reproduced (faster than Eq. 5)", 4: "reproduced",
                   5: "reproduced (more steeply than Eq. 5)"}
COLLAPSES = {True: "collapses", False: "does not collapse"}
OUTLIERS = {(7.0, -0.5): "missed set point, Y_b 0.927", (15.0, 0.9): "unrelaxed start, middle 0.006 looser"}


# --- 1. the realization spread ------------------------------------------------------------------

@dataclass
class Pooled:
    sd: float
    dof: int

    def interval(self, level: float = 0.95) -> tuple[float, float]:
        """The chi2 confidence interval of the s.d."""
        lo, hi = stats.chi2.ppf([(1 + level) / 2, (1 - level) / 2], self.dof)
        return math.sqrt(self.dof / lo) * self.sd, math.sqrt(self.dof / hi) * self.sd


@dataclass
class ConditionSpread:
    y_b: float
    y_m: float
    n: int
    sd: dict[str, float]
    own_rel: float  # rms of the runs' own relative error of gammadot_m


def sample_sd(values: Sequence[float]) -> float:
    return float(np.std(values, ddof=1)) if len(values) > 1 else math.nan


def pooled_sd(samples: Sequence[Sequence[float]]) -> Pooled:
    """The pooled s.d. of groups with different means: sum (n_i - 1) s_i^2 / sum (n_i - 1)."""
    used = [s for s in samples if len(s) > 1]
    dof = sum(len(s) - 1 for s in used)
    var = sum((len(s) - 1) * sample_sd(s) ** 2 for s in used)
    return Pooled(math.sqrt(var / dof) if dof else math.nan, dof)


def in_main_series(row: dict[str, str]) -> bool:
    group = re.sub(r"_s\d+$", "", row["run"].split("/")[0])
    return (group == MAIN["group"] and row["accepted"] == "True"
            and all(float(row[k]) == v for k, v in MAIN.items() if k != "group"))


def ln_of(row: dict[str, str], what: str) -> float:
    gm, gb = abs(float(row["gammadot_m"])), float(row["gammadot_b_Y1"])
    return math.log({"ln_r": gb / gm, "ln_gm": gm, "ln_gb": gb}[what])


def conditions(runs: list[dict[str, str]]) -> dict[tuple[float, float], list[dict[str, str]]]:
    """Accepted runs of the main series with >= MIN_RUNS per condition, by (Y_b, Y_m)."""
    out: dict[tuple[float, float], list[dict[str, str]]] = {}
    for r in filter(in_main_series, runs):
        out.setdefault((float(r["Y_b"]), float(r["Y_m"])), []).append(r)
    return {k: v for k, v in sorted(out.items()) if len(v) >= MIN_RUNS}


def left_out(runs: list[dict[str, str]]) -> list[str]:
    """The main series' conditions with fewer than MIN_RUNS accepted runs: '(Y_b, Y_m): n'."""
    counts: dict[tuple[float, float], int] = {}
    for r in runs:
        if in_main_series(dict(r, accepted="True")):
            key = (float(r["Y_b"]), float(r["Y_m"]))
            counts[key] = counts.get(key, 0) + (r["accepted"] == "True")
    return [f"({yb:g}, {ym:g}): {n}" for (yb, ym), n in sorted(counts.items()) if n < MIN_RUNS]


def measure_spread(runs: list[dict[str, str]]) -> tuple[list[ConditionSpread], dict[str, Pooled]]:
    conds = conditions(runs)
    per = [ConditionSpread(yb, ym, len(rs), {w: sample_sd([ln_of(r, w) for r in rs]) for w in ("ln_r", "ln_gm", "ln_gb")},
                           math.sqrt(np.mean([(float(r["gammadot_m_err"]) / float(r["gammadot_m"])) ** 2 for r in rs])))
           for (yb, ym), rs in conds.items()]
    pooled = {w: pooled_sd([[ln_of(r, w) for r in rs] for rs in conds.values()]) for w in ("ln_r", "ln_gm", "ln_gb")}
    return per, pooled


def no_band_spread(points: list[dict[str, Any]]) -> Pooled:
    """The s.d. of ln r over README's four no-band realizations (the earlier '~40 %')."""
    sel = [p["row"]["ratio_measured"] for p in points if (p["campaign"], p["row"]["group"]) in NO_BAND_CELLS
           and p["row"]["yield_band_target"] == 0.9]
    return pooled_sd([np.log(sel).tolist()])


# --- errors and verdicts ------------------------------------------------------------------------

def inflate(own_rel: float, spread: float) -> float:
    """A single realization's error in ln: its own relative error and the realization s.d. in quadrature."""
    return math.hypot(own_rel, spread)


@dataclass
class ConstantFit:
    mean: float
    err: float
    chi2: float
    dof: int
    p: float
    pulls: list[float] = field(default_factory=list)


def constant_fit(y: Sequence[float], sigma: Sequence[float]) -> ConstantFit:
    """The weighted mean, chi2 of a constant, its p-value and each point's leave-one-out pull:
    (y_i - mean of the others) / their combined error."""
    ya, w = np.asarray(y, float), 1 / np.asarray(sigma, float) ** 2
    mean = float(np.sum(w * ya) / np.sum(w))
    chi2, dof = float(np.sum(w * (ya - mean) ** 2)), len(ya) - 1
    pulls = []
    for i in range(len(ya)):
        wo, yo = np.delete(w, i), np.delete(ya, i)
        pulls.append(float((ya[i] - np.sum(wo * yo) / np.sum(wo)) / math.sqrt(1 / w[i] + 1 / np.sum(wo))))
    return ConstantFit(mean, float(np.sum(w) ** -0.5), chi2, dof, float(stats.chi2.sf(chi2, dof)), pulls)


def constant_verdict(fit: ConstantFit) -> str:
    ok = fit.p >= P_TWO_SIGMA
    return (f"{'consistent with' if ok else 'not'} a constant (chi2/dof {fit.chi2 / fit.dof:.2f}, p = {fit.p:.3g}; "
            f"largest pull {max(fit.pulls, key=abs):+.1f})")


def difference_verdict(d: float, err: float) -> str:
    s = d / err
    return f"{s:+.1f} combined errors: {'within' if abs(s) <= 2 else 'beyond'} 2"


def agrees(mine: float, quoted: str) -> bool:
    """Does mine round to the quoted number (at the quoted number's decimals)?"""
    decimals = len(quoted.split(".")[1]) if "." in quoted else 0
    return abs(mine - float(quoted)) <= 0.5 * 10 ** -decimals + 1e-12


def reproduced(mine: float, quoted: str, what: str) -> str:
    return f"{what}: {mine:.4g} (earlier: {quoted}, {'reproduced' if agrees(mine, quoted) else 'NOT reproduced'})"


# --- the earlier points -------------------------------------------------------------------------

def load_points(campaigns: str) -> list[dict[str, Any]]:
    return [p for name in EARLIER for p in pf.points_of(os.path.join(campaigns, name))]


def eq5_at(row: dict[str, Any], h_m: float, nu: float) -> float:
    """Eq. 5's r at a point's measured H_b, Y_b, Y_m with nu (the row's ratio_eq5 at its own nu)."""
    return models.eq5(row["h_b_measured_d"], h_m, models.ell_of(nu, row["yield_bulk_measured"]),
                      models.ell_of(nu, row["yield_band_measured"]))


def read_series(path: str) -> dict[str, list[tuple[float, float, float]]]:
    """A committed long-format figure CSV: series -> [(x, y, y_err)]."""
    out: dict[str, list[tuple[float, float, float]]] = {}
    with open(path) as f:
        for r in csv.DictReader(line for line in f if not line.startswith("#")):
            out.setdefault(r["series"], []).append((float(r["x"]), float(r["y"]), float(r["y_err"])))
    return out


def same_points(committed: Sequence[tuple[float, ...]], mine: Sequence[tuple[float, ...]], rtol: float = 1e-4) -> bool:
    """The committed CSV's (x, y[, err]) against the recomputed, in x order (6 significant digits written)."""
    a, b = sorted(committed), sorted(mine)
    return len(a) == len(b) and all(np.allclose(u[:len(v)], v[:len(u)], rtol=rtol, atol=0) for u, v in zip(a, b))


def csv_line(ok: bool, name: str) -> str:
    return f"- committed `{name}`: {'the same points recomputed from the campaign directories' if ok else 'NOT reproduced from the campaign directories'}"


# --- property 2 ---------------------------------------------------------------------------------

def linearity(points: list[dict[str, Any]]) -> list[dict[str, float]]:
    """The controlled series (paper_figures.fig3a): V, gammadot_b (two walls' mean, error half their
    difference), |gammadot_m| and its error, ordered by the wall speed."""
    pts = sorted((p for p in points if p["campaign"] == "microrheometer_linearity_controlled"),
                 key=lambda p: p["row"]["gammadot_b_per_t0"])
    out = []
    for p in pts:
        gb, gb_err = pf.gammadot_b_sides(p)
        out.append({"V": p["cell"]["wall_speed"], "gb": gb, "gb_err": gb_err,
                    "gm": abs(p["row"]["gammadot_m_per_t0"]), "gm_err": p["row"]["gammadot_m_per_t0_err"]})
    return out


def proportional_chi2(pts: list[dict[str, float]], with_gb: bool) -> float:
    """chi2/dof of fig3a's proportional fit |gammadot_m| = s gammadot_b (both errors, iterated), as
    paper_figures.fig3a computes it; with_gb False: gammadot_m's error alone."""
    x, y, e = (np.array([p[k] for p in pts]) for k in ("gb", "gm", "gm_err"))
    xe = np.array([p["gb_err"] if with_gb else 0.0 for p in pts])
    slope = float(np.sum(x * y / e ** 2) / np.sum(x * x / e ** 2))
    for _ in range(20):
        w = 1 / (e ** 2 + (slope * xe) ** 2)
        slope = float(np.sum(w * x * y) / np.sum(w * x * x))
    return float(np.sum(w * (y - slope * x) ** 2)) / (len(pts) - 1)


def property2_fit(pts: list[dict[str, float]], spread: float, with_gb: bool) -> ConstantFit:
    y = [math.log(p["gm"] / p["gb"]) for p in pts]
    own = [math.hypot(p["gm_err"] / p["gm"], p["gb_err"] / p["gb"] if with_gb else 0.0) for p in pts]
    return constant_fit(y, [inflate(o, spread) for o in own])


# --- property 3 ---------------------------------------------------------------------------------

@dataclass
class Decay:
    friction: float
    branch: str
    n: int
    k: float
    k_err: float
    chi2: float
    k_eq5: float
    k_eq5_band: float  # half the change of k_eq5 over nu +- its s.d.


def decay(pts: list[dict[str, Any]], friction: float, branch: str, spread: float) -> Decay:
    rows = [p["row"] for p in pts]
    x = [1 - abs(r["yield_band_measured"]) for r in rows]
    y = [math.log(1 / r["ratio_measured"]) for r in rows]
    k, k_err, chi2 = pf.weighted_line(x, y, [inflate(r["gammadot_m_per_t0_err"] / abs(r["gammadot_m_per_t0"]), spread)
                                          for r in rows])
    k_eq5 = -float(np.polyfit(x, np.log([1 / r["ratio_eq5"] for r in rows]), 1)[0])
    nu, dnu, h_m = pts[0]["nu"], pts[0]["nu_err"], pts[0]["cell"]["h_m"]
    ends = [-float(np.polyfit(x, [-math.log(eq5_at(r, h_m, v)) for r in rows], 1)[0]) for v in (nu - dnu, nu + dnu)]
    return Decay(friction, branch, len(rows), k, k_err, chi2, k_eq5, abs(ends[1] - ends[0]) / 2)


def line_p(d: Decay) -> float:
    """The chi2 p-value of a decay line (n - 2 dof)."""
    return float(stats.chi2.sf(d.chi2 * (d.n - 2), d.n - 2))


def decays(points: list[dict[str, Any]], spread: float) -> list[Decay]:
    out = []
    for friction in (0.4, 0.0):
        for branch, sign in (("Y_m>0", 1), ("Y_m<0", -1)):
            sel = pf.decay_selection(points, friction, sign)
            if len(sel) >= 3:
                out.append(decay(sel, friction, branch, spread))
    return out


# --- property 4 ---------------------------------------------------------------------------------

def collapse_groups(points: list[dict[str, Any]]) -> dict[float, list[dict[str, Any]]]:
    """fig3b's points (the f = 0.4 H_b = 19 ladder and the H_b campaign) by Y_m target, where at
    least two H_b share it."""
    fam = [p for p in pf.ladder_f04(points) + [p for p in points if p["campaign"] == "microrheometer_Hb"]
           if pf.finite(p["row"]["ratio_measured"])]
    groups: dict[float, list[dict[str, Any]]] = {}
    for p in fam:
        groups.setdefault(p["row"]["yield_band_target"], []).append(p)
    return {t: sorted(g, key=lambda p: p["row"]["h_b_target_d"]) for t, g in sorted(groups.items())
            if len({p["row"]["h_b_target_d"] for p in g}) >= 2}


def ln_collapsed(row: dict[str, Any], collapsed: bool = True) -> float:
    """ln |gammadot_m|/gammadot_B, gammadot_B = gammadot_b exp(-H_b/ell) (fig3b); raw without the factor."""
    return -math.log(row["ratio_measured"]) + (row["h_b_measured_d"] / row["ell_bulk_d"] if collapsed else 0.0)


def collapse_fit(group: list[dict[str, Any]], spread: float, collapsed: bool = True) -> ConstantFit:
    rows = [p["row"] for p in group]
    return constant_fit([ln_collapsed(r, collapsed) for r in rows],
                        [inflate(r["ratio_measured_err"] / r["ratio_measured"], spread) for r in rows])


def without_outliers(group: list[dict[str, Any]]) -> list[dict[str, Any]]:
    return [p for p in group if (p["row"]["h_b_target_d"], p["row"]["yield_band_target"]) not in OUTLIERS]


# --- property 5 ---------------------------------------------------------------------------------

@dataclass
class Fall:
    h_m: float
    h_b: float
    ln_fall: float
    err: float
    ln_eq5: float
    eq5_band: float
    steady: bool  # both points met the steady-state rule


def band_width_pairs(points: list[dict[str, Any]]) -> dict[float, tuple[dict[str, Any], dict[str, Any]]]:
    """fig3c's family (the f = 0.4 ladder and the H_m campaign): per H_m the Y_m ~ 0.88 (target Y_b)
    and Y_m ~ 0.58 (target 0.6) points."""
    fam = pf.ladder_f04(points) + [p for p in points if p["campaign"] == "microrheometer_Hm"]
    out = {}
    for h_m in sorted({p["cell"]["h_m"] for p in fam}):
        by = {p["row"]["yield_band_target"]: p for p in fam if p["cell"]["h_m"] == h_m and pf.finite(p["row"]["ratio_measured"])}
        if pf.Y_B in by and 0.6 in by:
            out[h_m] = (by[pf.Y_B], by[0.6])
    return out


def fall(hi: dict[str, Any], lo: dict[str, Any], spread: float) -> Fall:
    """ln of |gammadot_m|/gammadot_b at Y_m ~ 0.88 over that at ~ 0.58, with Eq. 5's at the same
    points (band: nu +- s.d.)."""
    a, b, h_m = hi["row"], lo["row"], hi["cell"]["h_m"]
    err = math.hypot(*(inflate(r["ratio_measured_err"] / r["ratio_measured"], spread) for r in (a, b)))
    ends = [math.log(eq5_at(b, h_m, v) / eq5_at(a, h_m, v)) for v in (hi["nu"] - hi["nu_err"], hi["nu"] + hi["nu_err"])]
    return Fall(h_m, hi["cell"]["h_b"], math.log(b["ratio_measured"] / a["ratio_measured"]), err,
                math.log(b["ratio_eq5"] / a["ratio_eq5"]), abs(ends[1] - ends[0]) / 2,
                pf.steady(a) and pf.steady(b))


# --- the report ---------------------------------------------------------------------------------

def spread_section(per: list[ConditionSpread], pooled: dict[str, Pooled], no_band: Pooled,
                   runs: list[dict[str, str]]) -> list[str]:
    s = pooled["ln_r"]
    lo, hi = s.interval()
    lines = ["## 1. The realization spread (section 2.1: Delta = 5, line width 1, n_c = 20, f = 0.4, H_b = 19, 2H_m = 5)", "",
             "| Y_b | Y_m | accepted runs | s.d. ln r | s.d. ln \\|gammadot_m\\| | s.d. ln gammadot_b(Y=1) | runs' own rel. err of gammadot_m (rms) |",
             "| ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    lines += [f"| {c.y_b:g} | {c.y_m:g} | {c.n} | {c.sd['ln_r']:.3f} | {c.sd['ln_gm']:.3f} | {c.sd['ln_gb']:.3f} | {c.own_rel:.3f} |"
              for c in per]
    lines += ["", f"**Pooled (variances weighted by dof): s.d. of ln r = {s.sd:.3f} ({s.dof} dof; 95 % interval "
              f"[{lo:.3f}, {hi:.3f}])**; of ln |gammadot_m| {pooled['ln_gm'].sd:.3f}, of ln gammadot_b "
              f"{pooled['ln_gb'].sd:.3f} ({pooled['ln_gm'].dof} dof): the spread is the band's. From `runs.csv` as it stands "
              f"({len(runs)} runs, {sum(map(in_main_series, runs))} accepted in the main series); left out by the >= 3 rule "
              f"(accepted runs): {', '.join(left_out(runs)) or 'none'}.",
              "", "Read with it:",
              "- This s.d. includes the decisive runs' own noise (last column), so adding it to an earlier point's own "
              "error counts that part twice: conservative, by the protocol's prescription.",
              "- It is measured at 20 000 t0 of averaging in the paper's cell; the earlier points averaged 4000-6000 t0, "
              "several in other cells (H_b = 7-15, H_m up to 14.5). Their spread may be larger: README's four no-band "
              f"realizations at 2(H_b + H_m) = 43 d give s.d. of ln r = {no_band.sd:.3f} ({no_band.dof} dof). Each "
              "verdict below is shown with own errors only (the earlier reading), with the protocol's spread "
              "(the verdict), and with that larger spread (sensitivity).", ""]
    return lines


def spreads(s: float, no_band: float) -> list[tuple[str, float]]:
    return [("own errors only", 0.0), (f"protocol: s = {s:.3f}", s), (f"sensitivity: s = {no_band:.3f}", no_band)]


def section2(points: list[dict[str, Any]], paper: str, variants: list[tuple[str, float]]) -> tuple[list[str], str]:
    pts = linearity(points)
    com = read_series(os.path.join(paper, "fig3a_linearity.csv"))
    ok = same_points(com.get("microrheometer_linearity_controlled_data", []), [(p["gb"], p["gm"], p["gm_err"]) for p in pts])
    ratios = [p["gb"] / p["gm"] for p in pts]
    lines = ["## 2. Property 2: |gammadot_m| proportional to gammadot_b (Fig. 3a, controlled series)", "",
             csv_line(ok, "fig3a_linearity.csv"),
             "- " + "; ".join(reproduced(r, q, f"r at V = {p['V']:g}") for r, q, p in zip(ratios, ("236", "169", "152"), pts)),
             "- " + reproduced(proportional_chi2(pts, False), "12", "proportional fit chi2/dof, gammadot_m's errors alone")
             + "; " + reproduced(proportional_chi2(pts, True), "1.9", "with gammadot_b's two-wall error"),
             "", "ln(|gammadot_m|/gammadot_b) fitted by a constant (2 dof), each point's error sqrt(own^2 + s^2):", "",
             "| errors | own = gammadot_m's | own = gammadot_m's and gammadot_b's two-wall error |", "| --- | --- | --- |"]
    for name, s in variants:
        lines.append(f"| {name} | {constant_verdict(property2_fit(pts, s, False))} | {constant_verdict(property2_fit(pts, s, True))} |")
    fit = property2_fit(pts, variants[1][1], True)
    verdict = f"{'consistent with' if fit.p >= P_TWO_SIGMA else 'not'} proportional (chi2/dof {fit.chi2 / fit.dof:.2f}, p = {fit.p:.2g}, both own errors and s)"
    fit_m = property2_fit(pts, variants[1][1], False)
    verdict += f"; with gammadot_m's error and s alone p = {fit_m.p:.2g}"
    return lines + ["", f"**Verdict (protocol's spread): {verdict}.**", ""], verdict


def section3(points: list[dict[str, Any]], paper: str, variants: list[tuple[str, float]]) -> tuple[list[str], str]:
    committed = {(float(r["friction"]), r["branch"]): r for r in csv.DictReader(
        line for line in open(os.path.join(paper, "decay_fits.csv")) if not line.startswith("#"))}
    lines = ["## 3. Property 3: exponential decay of |gammadot_m|/gammadot_b in 1 - |Y_m| (decay_fits.csv)", "",
             "Points and fit of `paper_figures.decay_fits` (H_b = 19 d, |gammadot_m| > 2 own errors, weights 1/sigma^2, "
             "covariance scaled by chi2/dof > 1); Eq. 5's k the same fit of Eq. 5 at those points, its band nu +- s.d.", ""]
    for d in decays(points, 0.0):
        c = committed.get((d.friction, d.branch))
        ok = c is not None and all(agrees(v, c[k]) for v, k in ((d.k, "k"), (d.k_err, "k_err"), (d.k_eq5, "k_eq5")))
        lines.append(f"- f = {d.friction:g}, {d.branch}: own errors k = {d.k:.4g} +- {d.k_err:.4g}, Eq. 5 {d.k_eq5:.4g}: "
                     f"committed decay_fits.csv {'reproduced' if ok else 'NOT reproduced'}")
    lines += ["- f = 0.4, Y_m>0: two resolved points only, no fit (as before)", "",
              "| branch | points | errors | k | line's chi2/dof (p) | Eq. 5's k [band] | k - Eq. 5 |", "| --- | ---: | --- | --- | --- | --- | --- |"]
    verdicts = []
    for name, s in variants:
        for d in decays(points, s):
            err = math.hypot(d.k_err, d.k_eq5_band)
            v = difference_verdict(d.k - d.k_eq5, err)
            lines.append(f"| f = {d.friction:g}, {d.branch} | {d.n} | {name} | {d.k:.2f} +- {d.k_err:.2f} | {d.chi2:.2f} ({line_p(d):.2g}) | "
                         f"{d.k_eq5:.2f} +- {d.k_eq5_band:.2f} | {d.k - d.k_eq5:+.2f} +- {err:.2f}: {v} |")
            if s == variants[1][1]:
                verdicts.append(f"f = {d.friction:g} {d.branch}: k = {d.k:.2f} +- {d.k_err:.2f} vs Eq. 5 {d.k_eq5:.2f} "
                                f"({v.split(':')[0]}; line p = {line_p(d):.2g})")
    verdict = "; ".join(verdicts)
    return lines + ["", f"**Verdict (protocol's spread): {verdict}.** (The line's p tests the exponential form.)", ""], verdict


def section4(points: list[dict[str, Any]], paper: str, variants: list[tuple[str, float]]) -> tuple[list[str], str]:
    groups = collapse_groups(points)
    com = read_series(os.path.join(paper, "fig3b_collapse.csv"))
    mine = [(r["yield_band_measured"], math.exp(ln_collapsed(r))) for g in groups.values() for r in (p["row"] for p in g)]
    committed = [v for k, rows in com.items() if k.startswith("collapsed_") for v in rows]
    ok = all(any(np.allclose(c[:2], m, rtol=1e-4) for c in committed) for m in mine)
    lines = ["## 4. Property 4: collapse by gammadot_B = gammadot_b exp(-H_b/ell) (Fig. 3b)", "",
             csv_line(ok, "fig3b_collapse.csv") + " (the groups used)"]
    for t, g in groups.items():
        vals = [math.exp(ln_collapsed(p["row"])) for p in g]
        kept = [math.exp(ln_collapsed(p["row"])) for p in without_outliers(g)]
        raw = [math.exp(ln_collapsed(p["row"], False)) for p in g]
        h_bs = ", ".join(f"{p['row']['h_b_target_d']:g}" for p in g)
        lines.append(f"- Y_m target {t:g}: H_b = {h_bs} d; raw spread "
                     f"{max(raw) / min(raw):.2f}x, collapsed {min(vals):.3f}-{max(vals):.3f}, without README's outliers "
                     f"{min(kept):.3f}-{max(kept):.3f}")
    lines += ["- earlier (README row 4): raw 6x (0.6) and 4x (-0.5); rescaled 0.137-0.201 (0.6, 4 H_b), 0.167-0.204 "
              "(-0.5, 3 H_b, without H_b = 7); set aside: " + "; ".join(f"H_b = {h:g}, Y_m = {y:g} ({w})" for (h, y), w in OUTLIERS.items()),
              "", "ln of the collapsed ratio fitted by one constant per group, errors sqrt(own^2 + s^2):", "",
              "| Y_m target | errors | all points | without the two set aside | raw (no collapse), all points |", "| --- | --- | --- | --- | --- |"]
    verdicts = []
    for name, s in variants:
        for t, g in groups.items():
            fa, fk, fr = collapse_fit(g, s), collapse_fit(without_outliers(g), s), collapse_fit(g, s, False)
            lines.append(f"| {t:g} | {name} | {constant_verdict(fa)} | {constant_verdict(fk)} | {constant_verdict(fr)} |")
            if s == variants[1][1]:
                verdicts.append(f"Y_m {t:g} {COLLAPSES[fa.p >= P_TWO_SIGMA]} with all points (chi2/dof {fa.chi2 / fa.dof:.2f}, "
                                f"p {fa.p:.2g}), {COLLAPSES[fk.p >= P_TWO_SIGMA]} without the set-aside ({fk.chi2 / fk.dof:.2f}, "
                                f"p {fk.p:.2g}); raw {fr.chi2 / fr.dof:.1f} (p {fr.p:.1g})")
    verdict = "; ".join(verdicts)
    return lines + ["", f"**Verdict (protocol's spread): {verdict}.** The two points set aside were set aside after the data.", ""], verdict


def section5(points: list[dict[str, Any]], paper: str, variants: list[tuple[str, float]]) -> tuple[list[str], str]:
    pairs = band_width_pairs(points)
    com = read_series(os.path.join(paper, "fig3c_band_width.csv"))
    committed = [v for k, rows in com.items() if k.startswith("data_Hm") for v in rows]
    used = [(p["row"]["yield_band_measured"], 1 / p["row"]["ratio_measured"]) for pr in pairs.values() for p in pr]
    ok = all(any(np.allclose(c[:2], u, rtol=1e-4) for c in committed) for u in used)
    lines = ["## 5. Property 5: a wider band decays faster (Fig. 3c)", "",
             csv_line(ok, "fig3c_band_width.csv") + " (the points used)"]
    quoted = {2.5: ("3.4", "1.6"), 7.5: ("6.9", "4.1"), 14.5: ("82", "12.8")}
    for h_m, (hi, lo) in pairs.items():
        f = fall(hi, lo, 0.0)
        q = quoted.get(h_m, ("?", "?"))
        lines.append(f"- H_m = {h_m:g} d: " + reproduced(math.exp(f.ln_fall), q[0], "fall") + "; "
                     + reproduced(math.exp(f.ln_eq5), q[1], "Eq. 5's") + ("" if f.steady else "; the Y_m ~ 0.58 point is not steady"))
    lines += ["", "ln fall = ln(|gammadot_m|/gammadot_b at Y_m ~ 0.88) - ln(at ~ 0.58), error of each point sqrt(own^2 + s^2); "
              "Eq. 5's band nu +- s.d.; 'wider' compares with H_m = 2.5 d:", "",
              "| H_m (d) | errors | fall | ln fall | Eq. 5 (ln) | vs Eq. 5 | vs H_m = 2.5 d |", "| ---: | --- | ---: | --- | --- | --- | --- |"]
    verdicts = []
    for name, s in variants:
        falls = [fall(hi, lo, s) for hi, lo in pairs.values()]
        for f in falls:
            vs = difference_verdict(f.ln_fall - f.ln_eq5, math.hypot(f.err, f.eq5_band))
            wide = (difference_verdict(f.ln_fall - falls[0].ln_fall, math.hypot(f.err, falls[0].err)) if f is not falls[0] else "")
            lines.append(f"| {f.h_m:g} | {name} | {math.exp(f.ln_fall):.3g}x | {f.ln_fall:.2f} +- {f.err:.2f} | "
                         f"{f.ln_eq5:.2f} +- {f.eq5_band:.2f} | {vs} | {wide} |")
            if s == variants[1][1]:
                verdicts.append(f"H_m {f.h_m:g}: {f.ln_fall:.2f} +- {f.err:.2f} vs Eq. 5 {f.ln_eq5:.2f} ({vs.split(':')[0]}"
                                + (f"; vs 2.5 d {wide.split(':')[0]}" if wide else "") + ")")
    verdict = "; ".join(verdicts)
    return lines + ["", f"**Verdict (protocol's spread): {verdict}.**", ""], verdict


def report(runs: list[dict[str, str]], points: list[dict[str, Any]], paper: str) -> str:
    per, pooled = measure_spread(runs)
    no_band = no_band_spread(points)
    variants = spreads(pooled["ln_r"].sd, no_band.sd)
    lines = ["# Properties 2-5 re-read with the decisive campaign's realization spread", "",
             "PROTOCOL.md section 5: properties 2-5 \"keep their earlier campaigns, re-read with the measured realization "
             "spread of section 2 as their error\". **That is what is done here: each earlier single-realization "
             "point's error in ln is replaced by sqrt(own_rel_err^2 + s^2), s the pooled s.d. of ln r across the "
             "decisive campaign's realizations**, and the earlier selections and fit forms "
             "(`studies.paper.paper_figures`) are applied again to the committed campaign directories. Rule: a difference "
             "is significant beyond 2 combined errors; a constant fails when its chi2 p-value < 0.0455 (the 2 s.d. "
             "tail). Pull: a point against the mean of the others, in their combined error.",
             "Generated by `PYTHONPATH=python /usr/bin/python3 -m studies.paper.reread`.", ""]
    lines += spread_section(per, pooled, no_band, runs)
    summary = []
    for n, section in ((2, section2), (3, section3), (4, section4), (5, section5)):
        text, verdict = section(points, paper, variants)
        lines += text
        summary.append(f"| {n} | {EARLIER_VERDICT[n]} | {verdict} |")
    return "\n".join(lines + ["## Summary (protocol's spread)", "", "| property | earlier (README, own errors) | re-read |",
                              "| --- | --- | --- |"] + summary) + "\n"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--paper", default=os.path.join("docs", "results", "paper"))
    parser.add_argument("--decisive", default=os.path.join("docs", "results", "campaigns", "decisive", "report"))
    parser.add_argument("--campaigns", default=None, help="the earlier campaigns (default: two levels above --decisive)")
    parser.add_argument("--out", default=os.path.join("docs", "results", "paper", "reread.md"))
    args = parser.parse_args(argv)
    campaigns = args.campaigns or os.path.dirname(os.path.dirname(os.path.abspath(args.decisive)))
    with open(os.path.join(args.decisive, "runs.csv")) as f:
        runs = list(csv.DictReader(f))
    text = report(runs, load_points(campaigns), args.paper)
    with open(args.out, "w") as f:
        f.write(text)
    print(text, end="")


if __name__ == "__main__":
    main()
