"""Properties 1 and 8 read from the decisive campaign's conditions (PROTOCOL.md section 5; issue 22).

Property 1 (section 5: "1: ell at Y_m = Y_b for three Y_b, with mu_ell"): the sinh fits' ell of the
cells without a band contrast (Y_m = Y_b), per condition with its realization error, against the
calibrated ell = sqrt(nu / (1 - Y)); the divergence exponent n of ell ~ (1 - Y_b)^(-n) from those
conditions; and mu_ell, where ell diverges, fitted free (ell = A (mu_ell - x)^(-n), x = tau/P_b =
Y_b mu_c) on these conditions and the `ell_of_Y` cells, as section 1 says.

Property 8 (section 5): R = |gammadot| outside the band's edge over inside (R_edge_outer_over_inner,
PHYSICS.md's convention; the paper's, inner over outer, shown beside it) per condition. R = 1 (the
gradient expansion) is reproduced at a condition if R is within 2 s.e. of 1; the fluidity theory's
R = Y_b/|Y_m| likewise; R > 1 at Y_m = +0.6 requires R - 1 > 2 s.e. The cells at Y_m = Y_b, where
R = 1 holds by construction, measure the estimator's own offset (a diagnostic, named as such).

The "within 2 errors" reading of property 1's exponent is section 5's rule for every other property,
carried over: section 5 names what property 1 is read from, not its threshold.
"""
from __future__ import annotations

import math
from typing import Any

import numpy as np

from dem2d import models
from studies.paper.mu_c_forms import EllPoint, fit_ell_divergence

MAIN = {"group": "Yb_Ym", "Delta": 5.0, "line_width": 1.0, "n_c": 20.0}


def main_series(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The conditions of section 2.1 (Delta = 5, line 1, n_c = 20), decided ones only."""
    return [r for r in rows if all(r[k] == v for k, v in MAIN.items()) and r["decided"]]


def settled_y(row: dict[str, Any], mu_c: float) -> float:
    """The condition's measured Y_b re-expressed with mu_c (Y ~ 1/mu_c)."""
    return float(row["Y_b_measured"] * row["mu_c_run"] / mu_c)


def exponent(y: list[float], ell: list[float], ell_se: list[float]) -> tuple[float, float, float]:
    """n of ell = A (1 - Y)^(-n) by weighted least squares on ln ell: (n, its error, chi2/dof).
    With more than two points and chi2/dof > 1 the error is scaled by sqrt(chi2/dof)."""
    u = np.log(1 - np.asarray(y))
    v = np.log(np.asarray(ell))
    w = (np.asarray(ell) / np.asarray(ell_se)) ** 2  # 1 / (error of ln ell)^2
    design = np.vstack([np.ones_like(u), u]).T
    cov = np.linalg.inv(design.T @ (design * w[:, None]))
    a, b = cov @ (design.T @ (w * v))
    dof = len(u) - 2
    chi2 = float(np.sum(w * (v - a - b * u) ** 2))
    scale = max(1.0, math.sqrt(chi2 / dof)) if dof > 0 else 1.0
    return float(-b), float(math.sqrt(cov[1, 1]) * scale), chi2 / dof if dof > 0 else math.nan


# Section 3's diagnostic window for ell: the sinh fit over |z| <= 13 d besides the estimator's
# |z| <= H_b + H_m - 1 (the earlier campaigns saw ell(0.90) rise from 6.5 to 8.0 d as it narrowed).
# The scan around it was added after the data (a referee's reading), as a diagnostic: every window
# lies where Y is uniform (the wall layers start at |z| = 21.5 d)
DIAGNOSTIC_WINDOW = 13.0
WINDOW_SCAN = (10.0, DIAGNOSTIC_WINDOW, 16.5, 18.5)


def window_key(window: float) -> str:
    """The run and condition key of ell over |z| <= window."""
    return f"ell_d_w{window:g}"


def sinh_slope_ratio(ell: float, h_m: float = 2.5, line_width: float = 1.0) -> float:
    """R_edge's value for u ~ sinh(z / ell) (no band): the least-squares slope over section 3's
    outer window [H_m + w/2, H_m + w/2 + 2 d] over that of the core |z| < H_m - w/2. A sinh's
    slope grows away from its centre, so R > 1 without any band."""
    def slope(a: float, b: float) -> float:
        z = np.linspace(a, b, 801)
        return float(np.polyfit(z, np.sinh(z / ell), 1)[0])
    inner = h_m - line_width / 2
    return slope(h_m + line_width / 2, h_m + line_width / 2 + 2.0) / slope(-inner, inner)


def sinh_fit_ell(z: Any, u: Any, u_err: Any, window: float) -> float:
    """ell of u = u0 + A sinh((z - z0) / ell) over |z| <= window, weighted by the slabs' errors: the
    fit the C++ makes (analysis/profile_fits.cpp), best of the same five starting lengths; nan if
    none converges."""
    from scipy.optimize import curve_fit

    keep = (np.abs(z) <= window) & np.isfinite(u) & np.isfinite(u_err) & (u_err > 0)
    zs, us, es = z[keep], u[keep], u_err[keep]
    if len(zs) < 6:
        return math.nan
    half = 0.5 * (zs.max() - zs.min())
    slope = (us[-1] - us[0]) / (zs[-1] - zs[0])
    def model(x: Any, u0: float, a: float, z0: float, ell: float) -> Any:
        return u0 + a * np.sinh((x - z0) / ell)
    best, best_chi2 = math.nan, math.inf
    for start in (0.25 * half, 0.5 * half, half, 2 * half, 8 * half):
        try:
            p, _ = curve_fit(model, zs, us, p0=[0.5 * (us[0] + us[-1]), slope * start, 0.0, start], sigma=es,
                             absolute_sigma=True, maxfev=20000)
        except (RuntimeError, ValueError):
            continue
        chi2 = float(np.sum(((us - model(zs, *p)) / es) ** 2))
        if chi2 < best_chi2:
            best, best_chi2 = abs(float(p[3])), chi2
    return best


def property1(rows: list[dict[str, Any]], mu_cs: tuple[float, ...], nus: tuple[float, ...],
              ell_of_y_cells: list[EllPoint] | None = None) -> list[str]:
    """Lines of text: ell per decided Y_m = Y_b condition against the calibrated law, the exponent,
    and mu_ell."""
    cells = sorted((r for r in main_series(rows) if r["Y_m"] == r["Y_b"] and math.isfinite(r["ell_d_se"])),
                   key=lambda r: r["Y_b"])
    if not cells:
        return ["- **undecided**: no Y_m = Y_b condition decided yet"]
    out = []
    for r in cells:
        y = settled_y(r, mu_cs[1])
        model = [models.ell_of(nu, settled_y(r, m)) for nu, m in zip(nus, mu_cs)]
        low, high = min(model), max(model)
        err = math.hypot(r["ell_d_se"], 0.5 * (high - low))
        z = (r["ell_d"] - model[1]) / err
        out.append(f"- Y_b = {r['Y_b']:g} (measured {y:.3f} with the settled mu_c; {r['accepted']} realizations): "
                   f"ell = {r['ell_d']:.2f} ± {r['ell_d_se']:.2f} d against sqrt(nu/(1 - Y)) = {model[1]:.2f} "
                   f"[{low:.2f}, {high:.2f}] d ({z:+.1f} combined errors)")
    if len(cells) < 2:
        out.append("- exponent: **undecided** (one Y_b decided)")
    else:
        by_mu = [exponent([settled_y(r, m) for r in cells], [r["ell_d"] for r in cells], [r["ell_d_se"] for r in cells])
                 for m in mu_cs]
        n, n_err, chi2 = by_mu[1]
        systematic = 0.5 * (max(b[0] for b in by_mu) - min(b[0] for b in by_mu))
        total = math.hypot(n_err, systematic)
        verdict = ("the (1 - Y_b)^(-1/2) divergence reproduced" if abs(n - 0.5) <= 2 * total
                   else "the (1 - Y_b)^(-1/2) divergence not reproduced")
        quality = f"chi2/dof {chi2:.2g}" if math.isfinite(chi2) else "two points, no dof"
        over = ", ".join(f"{r['Y_b']:g}" for r in cells)
        out.append(f"- exponent over Y_b = {over}: n = {n:.3f} ± {n_err:.3f} "
                   f"(realizations) ± {systematic:.3f} (mu_c's band), {quality}; 1/2 is {(n - 0.5) / total:+.1f} "
                   f"combined errors away: **{verdict}**")
    if len(cells) >= 2:
        floors = [max(r["ell_d_se"], r.get("ell_d_own", 0.0)) for r in cells]
        n_f, n_f_err, _ = exponent([settled_y(r, mu_cs[1]) for r in cells], [r["ell_d"] for r in cells], floors)
        out.append(f"- with the runs' own errors as a floor under each realization s.e. (a diagnostic: the s.e. "
                   f"rests on 2-3 dof): n = {n_f:.3f} ± {n_f_err:.3f}, {(n_f - 0.5) / n_f_err:+.1f} errors from 1/2")
        out.append(f"- the model comparison above carries mu_c's band alone (section 1); nu's own fit error "
                   f"(± 0.76, about 8 % in ell) is not in it. The exponent does not depend on nu.")
        scan = []
        for w in WINDOW_SCAN:
            key = window_key(w)
            if all(math.isfinite(r.get(key + "_se", math.nan)) for r in cells):
                n_w, n_w_err, _ = exponent([settled_y(r, mu_cs[1]) for r in cells], [r[key] for r in cells],
                                           [r[key + "_se"] for r in cells])
                ells = ", ".join(f"{r[key]:.2f}" for r in cells)
                scan.append(f"|z| <= {w:g} d: ell = {ells} d, n = {n_w:.3f} ± {n_w_err:.3f}")
        if scan:
            out.append("- diagnostic, the same sinh fit over narrower windows (13 d is section 3's; the others were added "
                       "after the data; all lie where Y is uniform): " + "; ".join(scan) + ". ell and n depend on the "
                       "window: the profile is not one sinh across the uniform bulk")
    points = [EllPoint(f"decisive {r['Y_b']:g}", 0.4, r["Y_b_measured"] * r["mu_c_run"], r["ell_d"], r["ell_d_se"])
              for r in cells] + [c for c in ell_of_y_cells or [] if c.friction == 0.4]
    fit = fit_ell_divergence(points)
    if fit is None:
        out.append(f"- mu_ell: no fit ({len(points)} cells, 4 needed)")
    else:
        where = " (on its bound, just above the largest x: no divergence resolved)" if fit["at_bound"] else ""
        out.append(f"- mu_ell (ell = A (mu_ell - x)^(-n) free, x = tau/P_b; {fit['cells']} cells: these conditions and "
                   f"`ell_of_Y`'s f = 0.4 cells) = {fit['mu_ell']:.4f} ± {fit['mu_ell_err']:.4f}{where}, "
                   f"n = {fit['n']:.2f} ± {fit['n_err']:.2f}, chi2/dof {fit['chi2_per_dof']:.2g}; "
                   f"mu_c(a) = {mu_cs[1]} (a comparison, not the convention). It mixes realization errors with "
                   f"single-run ones and fit windows of 20.5 and 21.5 d; its n differs from the exponent above, and "
                   f"chi2/dof > 1: the two datasets are not on one law")
    return out


def property8(rows: list[dict[str, Any]]) -> list[str]:
    """Lines of text: R in both conventions per decided condition of section 2.1, section 5's tests
    on the realization s.e. and (in brackets, a diagnostic) with the runs' own errors of the mean as a
    floor, the controls against a sinh profile's own R, and the phi jump at the band's edge."""
    out = []
    for r in sorted(main_series(rows), key=lambda r: (r["Y_m"] == r["Y_b"], r["Y_m"], r["Y_b"])):
        R, se = r["R_outer_over_inner"], r["R_outer_over_inner_se"]
        if not (math.isfinite(R) and math.isfinite(se) and se > 0):
            continue
        floor = max(se, r.get("R_outer_over_inner_own", math.nan)) if math.isfinite(r.get("R_outer_over_inner_own", math.nan)) else se
        fluidity = r["Y_b_measured"] / abs(r["Y_m_measured"])
        jump = f"phi_band - phi_beside = {r['phi_jump']:+.4f} ± {r['phi_jump_se']:.4f}"
        head = (f"- Y_b = {r['Y_b']:g}, Y_m = {r['Y_m']:g}: R (outer/inner) = {R:.3g} ± {se:.2g} [own {floor:.2g}], "
                f"paper's inner/outer {r['R_inner_over_outer']:.3g} ± {r['R_inner_over_outer_se']:.2g}; {jump}")
        if r["Y_m"] == r["Y_b"]:
            sinh = [sinh_slope_ratio(r[k]) for k in ("ell_d", window_key(DIAGNOSTIC_WINDOW)) if math.isfinite(r.get(k, math.nan))]
            expect = (f"; a sinh profile with this condition's ell (wide window, then 13 d) gives "
                      f"{' and '.join(f'{v:.3g}' for v in sinh)} over these windows ({(R - sinh[0]) / se:+.1f} s.e. "
                      "from the first)") if sinh else ""
            out.append(f"{head}. A control (no band contrast): R = 1 {'holds' if abs(R - 1) <= 2 * se else 'fails'} "
                       f"({(R - 1) / se:+.1f} s.e.){expect}")
            continue

        def test(target: float, name: str) -> str:
            ok, ok_floor = abs(R - target) <= 2 * se, abs(R - target) <= 2 * floor
            fragile = "" if ok == ok_floor else ", fragile: not so with the own-error floor"
            return (f"{name} {'reproduced' if ok else 'not reproduced'} ({(R - target) / se:+.1f} s.e. "
                    f"[{(R - target) / floor:+.1f}]{fragile})")
        tests = [test(1.0, "R = 1"), test(fluidity, f"the fluidity theory's Y_b/|Y_m| = {fluidity:.2f}")]
        if r["Y_m"] > 0:
            tests.append(f"R > 1 {'established' if R - 1 > 2 * se else 'not established'}")
        out.append(f"{head}: **{'; '.join(tests)}**")
    return out or ["- **undecided**: no condition of section 2.1 decided yet"]

def plot(rows: list[dict[str, Any]], path: str, mu_cs: tuple[float, ...], nus: tuple[float, ...]) -> str:
    """Two panels: ell against 1 - Y_b (log-log) with the calibrated law's band; R (outer/inner)
    against Y_b per Y_m with R = 1 and the fluidity theory's Y_b/|Y_m|. Filled: decided conditions."""
    from dem2d.plotting import plt, save

    main = [r for r in rows if all(r[k] == v for k, v in MAIN.items())]
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    cells = sorted((r for r in main if r["Y_m"] == r["Y_b"] and math.isfinite(r["ell_d"])), key=lambda r: r["Y_b"])
    if cells:
        grid = np.linspace(0.03, 0.25, 50)
        # each end of the band: Y (settled, 1 - g) re-expressed with its own mu_c
        laws = [[models.ell_of(nu, (1 - g) * mu_cs[1] / m) for g in grid] for nu, m in zip(nus, mu_cs)]
        left.fill_between(grid, np.min(laws, axis=0), np.max(laws, axis=0), color="C0", alpha=0.2)
        left.plot(grid, laws[1], "-", color="C0", label="sqrt(nu / (1 - Y)), calibrated (mu_c's band)")
        for r in cells:
            one_minus_y = 1 - settled_y(r, mu_cs[1])
            se = r["ell_d_se"] if math.isfinite(r["ell_d_se"]) else 0.0
            left.errorbar(one_minus_y, r["ell_d"], se, fmt="o", color="C1", mfc="C1" if r["decided"] else "none",
                          label="sinh fit, |z| <= 20.5 d (the estimator)" if r is cells[0] else None)
            narrow = r.get(window_key(DIAGNOSTIC_WINDOW), math.nan)
            if math.isfinite(narrow):
                left.plot(one_minus_y, narrow, "s", color="C2", mfc="none",
                          label=f"|z| <= {DIAGNOSTIC_WINDOW:g} d (diagnostic)" if r is cells[0] else None)
        decided = [r for r in cells if r["decided"]]
        if len(decided) >= 2:
            n, _, _ = exponent([settled_y(r, mu_cs[1]) for r in decided], [r["ell_d"] for r in decided],
                               [r["ell_d_se"] for r in decided])
            u = np.array([1 - settled_y(r, mu_cs[1]) for r in decided])
            amplitude = float(np.exp(np.mean(np.log([r["ell_d"] for r in decided]) + n * np.log(u))))
            left.plot(grid, amplitude * grid ** -n, "--", color="C1", lw=1, label=f"power law fitted, n = {n:.2f}")
    left.set(xscale="log", yscale="log", xlabel="1 - Y_b (Y re-expressed with the settled mu_c)", ylabel="ell (d)",
             title="Property 1: ell at Y_m = Y_b (open: undecided)")
    left.legend(fontsize=8)
    for k, (label, member) in enumerate((("Y_m = -0.5", lambda r: r["Y_m"] == -0.5),
                                         ("Y_m = +0.6", lambda r: r["Y_m"] == 0.6),
                                         ("Y_m = Y_b (control)", lambda r: r["Y_m"] == r["Y_b"]))):
        pick = sorted((r for r in main if member(r) and math.isfinite(r["R_outer_over_inner"])), key=lambda r: r["Y_b"])
        for n, r in enumerate(pick):
            se = r["R_outer_over_inner_se"] if math.isfinite(r["R_outer_over_inner_se"]) else 0.0
            right.errorbar(r["Y_b"] + 0.003 * (k - 1), r["R_outer_over_inner"], se, fmt="o", color=f"C{k}",
                           mfc=f"C{k}" if r["decided"] else "none", label=label if n == 0 else None)
            if r["Y_m"] != r["Y_b"]:
                right.plot(r["Y_b"] + 0.003 * (k - 1), r["Y_b_measured"] / abs(r["Y_m_measured"]), "_", ms=14,
                           color=f"C{k}")
            elif math.isfinite(r["ell_d"]):  # a control: what a sinh profile gives over the two windows
                right.plot(r["Y_b"] + 0.003 * (k - 1), sinh_slope_ratio(r["ell_d"]), "*", ms=9, color=f"C{k}",
                           label="control: a sinh profile's R (its ell)" if n == 0 else None)
    right.axhline(1.0, color="0.4", lw=1, label="R = 1 (gradient expansion)")
    right.plot([], [], "_", ms=14, color="0.2", label="Y_b / |Y_m| (fluidity theory), per condition")
    right.set(xlabel="Y_b (set point)", ylabel="R = |gammadot| outside / inside the band edge",
              title="Property 8: R (open: undecided)")
    # the legend takes the top of the panel: the points are kept below it (it covered one of them)
    bottom, top = right.get_ylim()
    right.set_ylim(bottom, bottom + (top - bottom) / 0.58)
    right.legend(fontsize=8, loc="upper left")
    return save(fig, path)
