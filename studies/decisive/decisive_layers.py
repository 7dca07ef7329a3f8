"""The decisive campaign's boundary-layer group (PROTOCOL.md section 2.2) read by section 5's rule,
coded before the group's first point finished: at Y_b = 0.9 and Y_m in {Y_b, -0.5}, the wall layers
Delta = 2.5 and 10 d (group `layers`) beside 2.1's Delta = 5 d.

"If the Y = 1 ratio at Delta = 2.5 is closer to Eq. 5 than at Delta = 10 (by 2 combined errors)
while the uniform-edge ratio does not depend on Delta, the gap is the ramp of Y inside the layers
(Eq. 5 assumes Y = Y_b up to the bulk boundary). If neither depends on Delta, the ramp is excluded
as the cause." The uniform-edge rate is section 3's diagnostic (gammadot where the averaged Y(z) last
lies within 0.02 of Y_b, going out from the band): here it enters a verdict, the one place the
protocol names it for.

Errors: the realization s.e. of each condition (sd/sqrt(n)), combined in quadrature between the two
Delta. Eq. 5's model band is left out of the "closer" test: it is one mu_c and nu for both Delta, at
the same nominal Y, so it moves both offsets together and cancels in their difference.
"""
from __future__ import annotations

import math
from typing import Any

from studies.paper.microrheometer_report import uniform_bulk_edge
from dem2d.runs import Run, RunError

LAYERS = (2.5, 5.0, 10.0)  # the thin and thick layers of 2.2 and 2.1's own
Y_B = 0.9
SERIES = (("Y_b", Y_B), ("-0.5", -0.5))


def uniform_edge_rate(run: Run, y_b: float) -> tuple[float, float]:
    """A run's |gammadot| at the edge of its uniform bulk (1/t0) and that edge's |z| - H_m (d): nan
    where the run has no profiles.csv or no slab beside the band within 0.02 of y_b (the run's
    measured Y_b, in the run's own mu_c like its profile's Y)."""
    try:
        p = run.profiles
        prof = {"z_d": list(p.z), **{k: list(p[k]) for k in ("Y", "gammadot_per_t0", "gammadot_per_t0_err")}}
    except (RunError, OSError):
        return math.nan, math.nan
    h_m, width = float(run.setting("shear_cell.h_m")), float(run.setting("shear_cell.line_width"))
    edge, rate, _ = uniform_bulk_edge(prof, h_m, width, y_b)
    return rate, edge - h_m


def ln_ratio(gb: float, gb_se: float, gm: float, gm_se: float) -> tuple[float, float]:
    """ln(gb / |gm|) and its error from the two relative errors in quadrature; nan where either rate
    is not resolved from 0 at 2 s.e. (section 3's rule for an unresolved band)."""
    if not all(map(math.isfinite, (gb, gb_se, gm, gm_se))) or gb <= 0 or abs(gm) < 2 * gm_se or abs(gb) < 2 * gb_se:
        return math.nan, math.nan
    return math.log(gb / abs(gm)), math.hypot(gb_se / gb, gm_se / gm)


def layer_rows(rows: list[dict[str, Any]], y_m: float) -> dict[float, dict[str, Any]]:
    """The conditions of one series by Delta: 2.2's (group layers) and 2.1's Delta = 5 (group Yb_Ym)."""
    out = {}
    for r in rows:
        if (r["group"] in ("layers", "Yb_Ym") and r["Y_b"] == Y_B and r["Y_m"] == y_m and r["Delta"] in LAYERS
                and r["line_width"] == 1.0 and r["n_c"] == 20.0 and (r["group"] == "Yb_Ym") == (r["Delta"] == 5.0)):
            out[r["Delta"]] = r
    return out


def describe(delta: float, r: dict[str, Any]) -> tuple[str, tuple[float, float], tuple[float, float], float]:
    """One Delta's line: the Y = 1 ratio against Eq. 5 and the uniform-edge ratio; returns the line,
    (ln r, err), (ln r_edge, err) and ln r - ln Eq. 5."""
    y1 = ln_ratio(r["gammadot_b_Y1"], r["gammadot_b_Y1_se"], r["gammadot_m"], r["gammadot_m_se"])
    edge = ln_ratio(r.get("gammadot_b_edge", math.nan), r.get("gammadot_b_edge_se", math.nan),
                    r["gammadot_m"], r["gammadot_m_se"])
    offset = y1[0] - math.log(r["eq5"]) if math.isfinite(y1[0]) and r["eq5"] > 0 else math.nan
    plain_y1 = r["gammadot_b_Y1"] / abs(r["gammadot_m"]) if r["gammadot_m"] else math.nan
    shown_offset = (offset if math.isfinite(offset) else
                    math.log(plain_y1 / r["eq5"]) if plain_y1 > 0 and r["eq5"] > 0 and r["accepted"] < 2 else math.nan)
    state = "decided" if r["decided"] else f"undecided ({r['accepted']} of {r['runs']} accepted)"
    h_edge = r.get("h_b_uniform", math.nan)

    def e(v: tuple[float, float], gb: float) -> str:
        if math.isfinite(v[0]):
            return f"{math.exp(v[0]):.3g} (ln {v[0]:.2f} ± {v[1]:.2f})"
        plain = gb / abs(r["gammadot_m"]) if r["gammadot_m"] else math.nan
        # one realization has no s.e.: its value, shown, is not resolved by section 3's rule
        return f"{plain:.3g} (no realization s.e.)" if math.isfinite(plain) and r["accepted"] < 2 else "— (a rate unresolved)"
    line = (f"  - Delta = {delta:g} d ({state}): r(Y = 1) = {e(y1, r['gammadot_b_Y1'])}, Eq. 5 {r['eq5']:.3g}, "
            f"ln offset {shown_offset:+.2f}; r(uniform edge) = {e(edge, r.get('gammadot_b_edge', math.nan))} "
            f"at H_b,uniform = {h_edge:.3g} d")
    return line, y1, edge, offset


def boundary_layers(rows: list[dict[str, Any]]) -> list[str]:
    """Section 5's rule for 2.2, per Y_m series: lines of text, each Delta's values and the verdict."""
    out = []
    for label, y_m in SERIES:
        by_delta = layer_rows(rows, y_m)
        out.append(f"- Y_b = {Y_B:g}, Y_m = {label}:")
        parts = {d: describe(d, r) for d, r in sorted(by_delta.items())}
        out += [p[0] for p in parts.values()]
        thin, thick = by_delta.get(2.5), by_delta.get(10.0)
        if thin is None or thick is None or not (thin["decided"] and thick["decided"]):
            out.append("  - **undecided**: Delta = 2.5 and 10 both need >= 3 accepted realizations")
            continue
        (_, y1_thin, edge_thin, off_thin), (_, y1_thick, edge_thick, off_thick) = parts[2.5], parts[10.0]
        if not all(map(math.isfinite, (y1_thin[0], y1_thick[0], edge_thin[0], edge_thick[0]))):
            out.append("  - **undecided**: a rate of Delta = 2.5 or 10 not resolved from 0 at 2 s.e.")
            continue
        y1_err = math.hypot(y1_thin[1], y1_thick[1])
        edge_err = math.hypot(edge_thin[1], edge_thick[1])
        closer = abs(off_thick) - abs(off_thin)
        y1_moves = abs(y1_thin[0] - y1_thick[0]) > 2 * y1_err
        edge_moves = abs(edge_thin[0] - edge_thick[0]) > 2 * edge_err
        is_closer = closer > 2 * y1_err
        if is_closer and not edge_moves:
            verdict = "the gap is (in part) the ramp of Y inside the layers"
        elif not y1_moves and not edge_moves:
            verdict = "the ramp is excluded as the cause of the gap"
        else:
            # outcomes section 5 did not foresee: named, not forced into one of its two readings
            verdict = ("neither of section 5's readings: " +
                       ("the uniform-edge ratio depends on Delta too: the ramp is neither established nor excluded (an "
                        "interpretation, from the uniform edge, a diagnostic: the layers change the bulk itself)" if edge_moves
                        else "the Y = 1 ratio depends on Delta, but moves away from Eq. 5 as Delta shrinks"))
        out.append(f"  - Delta 2.5 against 10: ln r(Y = 1) {y1_thin[0] - y1_thick[0]:+.2f} ± {y1_err:.2f}, "
                   f"|offset| {abs(off_thin):.2f} against {abs(off_thick):.2f} (closer by {closer:+.2f}, "
                   f"{closer / y1_err:+.1f} combined errors); ln r(uniform edge) {edge_thin[0] - edge_thick[0]:+.2f} "
                   f"± {edge_err:.2f}: **{verdict}**")
    return out


def plot(rows: list[dict[str, Any]], runs: list[dict[str, Any]], path: str) -> str | None:
    """The two ratios of the rule against Delta, one panel per Y_m series: conditions with >= 2
    accepted realizations as their mean and s.e. (filled when decided), single accepted runs as
    diamonds, runs kept out as grey crosses, and Eq. 5 as a line. None where no layer run exists."""
    from dem2d.plotting import plt, save
    if not any(r["group"] == "layers" for r in rows):
        return None
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.8), sharex=True)
    for ax, (label, y_m) in zip(axes, SERIES):
        by_delta = layer_rows(rows, y_m)
        for offset, (key, name, colour) in ((-0.08, ("gammadot_b_Y1", "r at Y = 1", "C0")),
                                             (0.08, ("gammadot_b_edge", "r at the uniform edge", "C1"))):
            for delta, r in sorted(by_delta.items()):
                x = delta + 2 * offset
                ln, err = ln_ratio(r[key], r.get(key + "_se", math.nan), r["gammadot_m"], r["gammadot_m_se"])
                if math.isfinite(ln):
                    ax.errorbar(x, math.exp(ln), math.exp(ln) * err, fmt="o", color=colour,
                                mfc=colour if r["decided"] else "none", label=name if delta == 2.5 else None)
                elif r["accepted"] == 1 and r["gammadot_m"]:
                    ax.plot(x, r[key] / abs(r["gammadot_m"]), "D", color=colour, mfc="none", ms=5,
                            label=name if delta == 2.5 else None)
            kept_out = [q for q in runs if not q["accepted"] and q["run"].startswith("layers") and q["Y_m"] == y_m
                        and q["gammadot_m"]]
            for q in kept_out:
                ax.plot(q["Delta"] + 2 * offset, q[key] / abs(q["gammadot_m"]), "x", color="0.5")
        eq5 = sorted((d, r["eq5"]) for d, r in by_delta.items() if math.isfinite(r["eq5"]))
        if eq5:
            ax.plot([d for d, _ in eq5], [v for _, v in eq5], "k-", lw=1, label="Eq. 5 (H_b = 19 d)")
        ax.set(yscale="log", xlim=(1.5, 11), xlabel="wall layer Delta (d)", title=f"Y_b = {Y_B:g}, Y_m = {label}")
        ax.set_xticks(LAYERS, [f"{d:g}" for d in LAYERS])
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("gammadot_b / |gammadot_m|")
    axes[0].legend(fontsize=8)
    fig.suptitle("Decisive campaign 2.2, boundary layers (Delta = 5 is 2.1): filled decided, open undecided, "
                 "diamonds one realization, grey crosses not accepted", fontsize=8)
    return save(fig, path)
