"""The micro-rheometer campaign's table and Fig. 3d-like plot (issue 13).

usage: /usr/bin/python3 -m studies.paper.microrheometer_report CAMPAIGN_DIR [--out DIR]

Reads every point of a `dem2d sweep` directory that has a summary.toml and an analysis.toml
(from `dem2d analyze POINTS... --calibration FILE`), and writes into DIR (default: the campaign
directory):
  points.csv      one row per point: targets, measured Y_b and Y_m, averaging time, the band's
                  strain and steadiness, gammadot_b, gammadot_m, the measured ratio and the
                  model ratios (Eq. 5, the exact finite-H_b form, its fluidity variant, the
                  non-local solver on the measured Y(z) and P(z)), R, and the packing fraction of
                  the band and of the bulk beside it; and the same ratio taken at the edge of the
                  bulk's uniform Y (where the boundary layer's ramp to Y > 1 begins, H_b_uniform
                  from the band's edge) with Eq. 5 at that H_b: the linear model assumes Y = Y_b
                  up to the bulk boundary, which the ramp of the boundary layers does not give;
  table.md        the same, the columns a reader needs, as a Markdown table;
  ratio_vs_Ym.png gammadot_b / |gammadot_m| against Y_m per group, with the models.
All quantities reduced (d, t0, P_w). The ratio's error is the band fit's error of gammadot_m
alone (gammadot_b's is much smaller)."""
from __future__ import annotations

from typing import Any

import argparse
import csv
import math
import os
import sys

from dem2d.runs import read_csv_lists as read_csv
from dem2d.runs import read_toml
from dem2d.models import eq5
from dem2d.plotting import plt, save


def load(path: str) -> dict[str, Any]:
    return read_toml(path)


def slab_mean(profile: Any, lo: Any, hi: Any) -> Any:
    """Mean and standard error of phi over the slabs with lo <= |z| < hi (slab errors combined
    as independent: a lower bound, neighbouring slabs are correlated)."""
    values, errors = [], []
    for z, phi, err in zip(profile["z_d"], profile["phi"], profile["phi_err"]):
        if lo <= abs(z) < hi and math.isfinite(phi):
            values.append(phi)
            errors.append(err)
    if not values:
        return math.nan, math.nan
    n = len(values)
    return sum(values) / n, math.sqrt(sum(e * e for e in errors)) / n


def uniform_bulk_edge(prof: Any, h_m: Any, width: Any, y_b: Any) -> Any:
    """Where the bulk's uniform yield parameter ends: on each side, the last slab outward from the
    band's line whose Y is within 0.02 of Y_b (beyond it, the boundary layer's ramp to Y > 1).
    Returns (mean |z| of the two edges, mean |gammadot| over the 1 d inside each edge and its
    error), or NaNs."""
    z, y, g, ge = prof["z_d"], prof["Y"], prof["gammadot_per_t0"], prof["gammadot_per_t0_err"]
    edges, rates, errors = [], [], []
    for sign in (+1, -1):
        side = sorted((k for k in range(len(z)) if sign * z[k] > h_m + 0.5 * width), key=lambda k: abs(z[k]))
        last = None
        for k in side:
            if math.isfinite(y[k]) and abs(y[k] - y_b) < 0.02:
                last = k
            else:
                break
        if last is None:
            return math.nan, math.nan, math.nan
        edge = abs(z[last])
        inside = [k for k in side if edge - 1.0 < abs(z[k]) <= edge and math.isfinite(g[k])]
        edges.append(edge)
        rates.append(sum(abs(g[k]) for k in inside) / len(inside))
        errors.append(math.sqrt(sum(ge[k] ** 2 for k in inside)) / len(inside))
    return sum(edges) / 2, sum(rates) / 2, math.sqrt(errors[0] ** 2 + errors[1] ** 2) / 2


def nu_error(analysis: Any, campaign: Any) -> Any:
    """nu's error from the calibration file the analysis names (where it does): its path is as
    `dem2d analyze` was given it, from the directory it ran in (the campaign's, or any)."""
    source = analysis.get("nu_source", "")
    if source.startswith("file "):
        path = source[len("file "):]
        if not os.path.isabs(path) and not os.path.exists(path):
            path = os.path.join(campaign, path)
        if os.path.exists(path):
            cal = load(path)
            for table in cal.values():
                if isinstance(table, dict) and "nu_err" in table:
                    return table["nu_err"]
    return math.nan


def point_row(directory: Any, group: Any) -> Any:
    summary = load(os.path.join(directory, "summary.toml"))
    analysis = load(os.path.join(directory, "analysis.toml"))
    profile = load(os.path.join(directory, "profile.toml"))
    cell = profile["shear_cell"]
    measured = analysis.get("measured", {})
    linear = analysis.get("linear_prediction", {})
    solver = analysis.get("nonlocal_solver", {})
    adaptive = summary.get("adaptive", {})
    prof = read_csv(os.path.join(directory, "profiles.csv"))
    h_m, width = cell["h_m"], cell["line_width"]
    phi_band = slab_mean(prof, 0.0, h_m - 0.5 * width)
    phi_beside = slab_mean(prof, h_m + 0.5 * width, h_m + 5.0)
    gm, gm_err = measured.get("gammadot_m_per_t0", math.nan), measured.get("gammadot_m_per_t0_err", math.nan)
    ratio = measured.get("shear_rate_ratio", math.nan)
    y_b = summary.get("yield_bulk_measured", cell["yield_bulk"])
    edge, g_edge, g_edge_err = uniform_bulk_edge(prof, h_m, width, y_b)
    ell_b, ell_m = linear.get("ell_bulk_d", math.nan), linear.get("ell_band_d", math.nan)
    h_b_uniform = edge - h_m
    ratio_uniform = g_edge / abs(gm) if gm else math.nan
    ratio_uniform_err = ratio_uniform * math.hypot(g_edge_err / g_edge, gm_err / gm) if gm and g_edge else math.nan
    eq5_uniform = eq5(h_b_uniform, h_m, ell_b, ell_m) if all(map(math.isfinite, (h_b_uniform, ell_b, ell_m))) else math.nan
    # Eq. 5's range from nu's calibration error (ell ~ sqrt(nu) in both zones)
    nu, dnu = analysis.get("nu", math.nan), nu_error(analysis, os.path.dirname(os.path.dirname(directory)))
    eq5_range = [eq5(h_b_uniform, h_m, ell_b * math.sqrt(v / nu), ell_m * math.sqrt(v / nu))
                 if math.isfinite(eq5_uniform) and math.isfinite(dnu) and v > 0 else math.nan for v in (nu + dnu, nu - dnu)]
    return {
        "group": group,
        "point": os.path.basename(os.path.normpath(directory)),
        "friction": profile["contact"]["friction"],
        "h_b_target_d": cell["h_b"],
        "h_m_d": h_m,
        "yield_band_target": cell["yield_band"],
        "yield_bulk_target": cell["yield_bulk"],
        "yield_bulk_measured": summary.get("yield_bulk_measured", math.nan),
        "yield_bulk_measured_err": summary.get("yield_bulk_measured_err", math.nan),
        "yield_band_measured": summary.get("yield_band_measured", math.nan),
        "yield_band_measured_err": summary.get("yield_band_measured_err", math.nan),
        "started_from": summary.get("started_from", ""),
        "averaged_t0": adaptive.get("measured_time_t0",
                                    summary.get("time_t0", math.nan) - profile["measure"]["transient"]),
        "band_strain": adaptive.get("region_strain", math.nan),
        "adaptive_met": adaptive.get("met", ""),
        "h_b_measured_d": measured.get("h_b_measured_d", math.nan),
        "gammadot_b_per_t0": measured.get("gammadot_b_per_t0", math.nan),
        "gammadot_m_per_t0": gm,
        "gammadot_m_per_t0_err": gm_err,
        "ratio_measured": ratio,
        "ratio_measured_err": ratio * gm_err / abs(gm) if gm else math.nan,
        "ratio_eq5": linear.get("shear_rate_ratio_eq5", math.nan),
        "ratio_exact": linear.get("shear_rate_ratio_exact", math.nan),
        "ratio_exact_fluidity": linear.get("shear_rate_ratio_exact_fluidity", math.nan),
        "ratio_nonlocal_solver": solver.get("shear_rate_ratio", math.nan),
        "h_b_uniform_d": h_b_uniform,
        "gammadot_uniform_edge_per_t0": g_edge,
        "ratio_uniform_edge": ratio_uniform,
        "ratio_uniform_edge_err": ratio_uniform_err,
        "ratio_eq5_uniform_edge": eq5_uniform,
        "ratio_eq5_uniform_edge_nu_plus": eq5_range[0],
        "ratio_eq5_uniform_edge_nu_minus": eq5_range[1],
        "ell_bulk_d": linear.get("ell_bulk_d", math.nan),
        "ell_band_d": linear.get("ell_band_d", math.nan),
        "R_top": measured.get("R_top", math.nan),
        "R_top_err": measured.get("R_top_err", math.nan),
        "R_bottom": measured.get("R_bottom", math.nan),
        "R_bottom_err": measured.get("R_bottom_err", math.nan),
        "phi_band": phi_band[0],
        "phi_band_err": phi_band[1],
        "phi_beside_band": phi_beside[0],
        "phi_beside_band_err": phi_beside[1],
    }


def collect(campaign: Any) -> Any:
    rows = []
    for group in sorted(os.listdir(campaign)):
        gdir = os.path.join(campaign, group)
        if not os.path.isdir(gdir) or group.startswith("analysis"):
            continue
        for point in sorted(os.listdir(gdir)):
            pdir = os.path.join(gdir, point)
            if all(os.path.exists(os.path.join(pdir, f)) for f in ("summary.toml", "analysis.toml", "profile.toml")):
                rows.append(point_row(pdir, group))
    return rows


def write_csv(rows: Any, path: Any) -> Any:
    with open(path, "w", newline="") as f:
        f.write("# micro-rheometer campaign points (scripts/microrheometer_report.py); reduced units (d, t0, P_w); "
                "ratio = gammadot_b / |gammadot_m|; R outer / inner\n")
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def write_markdown(rows: Any, path: Any) -> Any:
    def num(v: Any, spec: Any = ".3g") -> Any:
        return "—" if not (isinstance(v, float) and math.isfinite(v)) else format(v, spec)

    lines = ["| group | f | Y_m target | Y_m measured | Y_b measured | averaged (t0) | band strain | steady | "
             "gammadot_b/|gammadot_m| at Y = 1 | Eq. 5 | solver | at the uniform edge | Eq. 5 there [nu +- s.d.] | "
             "phi band | phi beside |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for r in sorted(rows, key=lambda r: (r["group"], -r["yield_band_target"])):
        lo = min(r["ratio_eq5_uniform_edge_nu_plus"], r["ratio_eq5_uniform_edge_nu_minus"])
        hi = max(r["ratio_eq5_uniform_edge_nu_plus"], r["ratio_eq5_uniform_edge_nu_minus"])
        lines.append(
            f"| {r['group']} | {r['friction']} | {r['yield_band_target']} | {num(r['yield_band_measured'], '.3f')} ± "
            f"{num(r['yield_band_measured_err'], '.3f')} | {num(r['yield_bulk_measured'], '.3f')} | {num(r['averaged_t0'], '.0f')} | "
            f"{num(r['band_strain'])} | {'yes' if r['adaptive_met'] is True else 'no'} | "
            f"{num(r['ratio_measured'])} ± {num(r['ratio_measured_err'], '.2g')} | {num(r['ratio_eq5'])} | "
            f"{num(r['ratio_nonlocal_solver'])} | {num(r['ratio_uniform_edge'])} ± {num(r['ratio_uniform_edge_err'], '.2g')} | "
            f"{num(r['ratio_eq5_uniform_edge'])} [{num(lo)}, {num(hi)}] | {num(r['phi_band'], '.4f')} | "
            f"{num(r['phi_beside_band'], '.4f')} |")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def plot(rows: Any, path: Any) -> Any:
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.6), sharey=True)
    markers = {"f0.4": "o", "f0.0": "s", "rest": "^", "from_bulk": "v"}
    colours = {"f0.4": "C0", "f0.0": "C1", "rest": "C2", "from_bulk": "C3"}
    for ax, which in zip(axes, ("boundary", "uniform")):
        for group in sorted({r["group"] for r in rows}):
            pts = sorted((r for r in rows if r["group"] == group), key=lambda r: r["yield_band_measured"])
            x = [r["yield_band_measured"] for r in pts]
            c = colours.get(group, "C4")
            if which == "boundary":
                ax.errorbar(x, [r["ratio_measured"] for r in pts], yerr=[r["ratio_measured_err"] for r in pts],
                            fmt=markers.get(group, "o"), color=c, capsize=3, label=f"DEM, {group}")
                ax.plot(x, [r["ratio_eq5"] for r in pts], "--", color=c, lw=1, label=f"Eq. 5, {group}")
                ax.plot(x, [r["ratio_nonlocal_solver"] for r in pts], ":", marker="x", color=c, lw=1,
                        label=f"non-local solver on measured Y(z), {group}")
            else:
                ax.errorbar(x, [r["ratio_uniform_edge"] for r in pts], yerr=[r["ratio_uniform_edge_err"] for r in pts],
                            fmt=markers.get(group, "o"), color=c, capsize=3, label=f"DEM, {group}")
                lo = [min(r["ratio_eq5_uniform_edge_nu_plus"], r["ratio_eq5_uniform_edge_nu_minus"]) for r in pts]
                hi = [max(r["ratio_eq5_uniform_edge_nu_plus"], r["ratio_eq5_uniform_edge_nu_minus"]) for r in pts]
                ax.plot(x, [r["ratio_eq5_uniform_edge"] for r in pts], "--", color=c, lw=1, label=f"Eq. 5, {group}")
                ax.fill_between(x, lo, hi, color=c, alpha=0.15, lw=0)
        ax.set_yscale("log")
        ax.set_xlabel("Y_m (measured, reduced)")
        ax.grid(alpha=0.3, which="both")
    axes[0].set_ylabel("gammadot_b / |gammadot_m| (reduced)")
    axes[0].set_title("gammadot_b at the bulk boundary (Y = 1)")
    axes[1].set_title("gammadot_b at the uniform bulk's edge; band: nu +- 1 s.d.")
    axes[1].legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    axes[0].text(0.02, 0.02, "dashed: Eq. 5 (calibrated ell); dotted x: non-local solver on the measured Y(z), P(z)",
                 transform=axes[0].transAxes, fontsize=7)
    fig.suptitle("Micro-rheometer, Y_b = 0.9, H_b = 19 d, 2H_m = 5 d (no adjustable parameter)")
    save(fig, path)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("campaign")
    parser.add_argument("--out", default=None)
    parser.add_argument("--no-plot", action="store_true")
    args = parser.parse_args(argv)
    rows = collect(args.campaign)
    if not rows:
        sys.exit(f"{args.campaign}: no point with summary.toml and analysis.toml (run dem2d analyze on the points)")
    out = args.out or args.campaign
    os.makedirs(out, exist_ok=True)
    write_csv(rows, os.path.join(out, "points.csv"))
    write_markdown(rows, os.path.join(out, "table.md"))
    if not args.no_plot:
        plot(rows, os.path.join(out, "ratio_vs_Ym.png"))
    for r in rows:
        print(f"{r['group']:10s} Y_m {r['yield_band_measured']:+.3f} Y_b {r['yield_bulk_measured']:.3f} "
              f"ratio {r['ratio_measured']:.1f} +- {r['ratio_measured_err']:.1f} eq5 {r['ratio_eq5']:.1f} "
              f"solver {r['ratio_nonlocal_solver']:.1f} | uniform edge: H_b {r['h_b_uniform_d']:.2f} ratio "
              f"{r['ratio_uniform_edge']:.1f} +- {r['ratio_uniform_edge_err']:.1f} eq5 {r['ratio_eq5_uniform_edge']:.1f} "
              f"[{r['ratio_eq5_uniform_edge_nu_plus']:.1f}, {r['ratio_eq5_uniform_edge_nu_minus']:.1f}] | phi band {r['phi_band']:.4f} beside {r['phi_beside_band']:.4f} "
              f"strain {r['band_strain']}")


if __name__ == "__main__":
    main()
