#!/usr/bin/python3
"""The micro-rheometer campaign's table and Fig. 3d-like plot (issue 13).

Usage: /usr/bin/python3 scripts/microrheometer_report.py CAMPAIGN_DIR [--out DIR]

Reads every point of a `dem2d sweep` directory that has a summary.toml and an analysis.toml
(from `dem2d analyze POINTS... --calibration FILE`), and writes into DIR (default: the campaign
directory):
  points.csv      one row per point: targets, measured Y_b and Y_m, averaging time, the band's
                  strain and steadiness, gammadot_b, gammadot_m, the measured ratio and the
                  model ratios (Eq. 5, the exact finite-H_b form, its fluidity variant, the
                  non-local solver on the measured Y(z) and P(z)), R, and the packing fraction of
                  the band and of the bulk beside it;
  ratio_vs_Ym.png gammadot_b / |gammadot_m| against Y_m per group, with the models.
All quantities reduced (d, t0, P_w). The ratio's error is the band fit's error of gammadot_m
alone (gammadot_b's is much smaller)."""
import argparse
import csv
import math
import os
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dem2d_csv import read_csv  # noqa: E402


def load(path):
    with open(path, "rb") as f:
        return tomllib.load(f)


def slab_mean(profile, lo, hi):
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


def point_row(directory, group):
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
    return {
        "group": group,
        "friction": profile["contact"]["friction"],
        "yield_band_target": cell["yield_band"],
        "yield_bulk_target": cell["yield_bulk"],
        "yield_bulk_measured": summary.get("yield_bulk_measured", math.nan),
        "yield_bulk_measured_err": summary.get("yield_bulk_measured_err", math.nan),
        "yield_band_measured": summary.get("yield_band_measured", math.nan),
        "yield_band_measured_err": summary.get("yield_band_measured_err", math.nan),
        "started_from": summary.get("started_from", ""),
        "averaged_t0": adaptive.get("measured_time_t0", summary.get("time_t0", math.nan)),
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


def collect(campaign):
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


def write_csv(rows, path):
    with open(path, "w", newline="") as f:
        f.write("# micro-rheometer campaign points (scripts/microrheometer_report.py); reduced units (d, t0, P_w); "
                "ratio = gammadot_b / |gammadot_m|; R outer / inner\n")
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        for r in rows:
            writer.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


def plot(rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.8))
    markers = {"f0.4": "o", "f0.0": "s", "rest": "^", "from_bulk": "v"}
    for group in sorted({r["group"] for r in rows}):
        pts = sorted((r for r in rows if r["group"] == group), key=lambda r: r["yield_band_measured"])
        x = [r["yield_band_measured"] for r in pts]
        ax.errorbar(x, [r["ratio_measured"] for r in pts], yerr=[r["ratio_measured_err"] for r in pts],
                    fmt=markers.get(group, "o"), capsize=3, label=f"DEM, {group}")
        ax.plot(x, [r["ratio_eq5"] for r in pts], "--", lw=1, label=f"Eq. 5 (calibrated ell), {group}")
        ax.plot(x, [r["ratio_nonlocal_solver"] for r in pts], ":", marker="x", lw=1,
                label=f"non-local solver on measured Y(z), {group}")
    ax.set_yscale("log")
    ax.set_xlabel("Y_m (measured, reduced)")
    ax.set_ylabel("gammadot_b / |gammadot_m| (reduced)")
    ax.set_title("Micro-rheometer, Y_b = 0.9, H_b = 19 d, 2H_m = 5 d")
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    fig.tight_layout()
    fig.savefig(path, dpi=130)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("campaign")
    parser.add_argument("--out", default=None)
    parser.add_argument("--no-plot", action="store_true")
    args = parser.parse_args()
    rows = collect(args.campaign)
    if not rows:
        sys.exit(f"{args.campaign}: no point with summary.toml and analysis.toml (run dem2d analyze on the points)")
    out = args.out or args.campaign
    os.makedirs(out, exist_ok=True)
    write_csv(rows, os.path.join(out, "points.csv"))
    if not args.no_plot:
        plot(rows, os.path.join(out, "ratio_vs_Ym.png"))
    for r in rows:
        print(f"{r['group']:10s} Y_m {r['yield_band_measured']:+.3f} Y_b {r['yield_bulk_measured']:.3f} "
              f"ratio {r['ratio_measured']:.1f} +- {r['ratio_measured_err']:.1f} eq5 {r['ratio_eq5']:.1f} "
              f"solver {r['ratio_nonlocal_solver']:.1f} phi band {r['phi_band']:.4f} beside {r['phi_beside_band']:.4f} "
              f"strain {r['band_strain']}")


if __name__ == "__main__":
    main()
