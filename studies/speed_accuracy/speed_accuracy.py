"""The speed/accuracy study's tables and plot from a `dem2d sweep` of
profiles/campaigns/speed_accuracy.toml (and of profiles/campaigns/tiers.toml).

For every point: its knobs (read from the point's resolved profile.toml), its cost
(ns/particle-step, wall seconds per t0, both as the run measured them) and its observables
with their blocking errors (summary.toml). Each point is compared with the reference of its
knob -- the converged end of that knob with everything else at the default tier:
  n_c:                      n_c = 200 (k_n/P = 1e4)
  k_n/P:                    k_n/P = 1e5 (n_c = 50)
  precision, skin, sampling: the default point (double, skin 0.3, every 50 steps): these do
                            not change the model, so any difference is the error itself
The difference d = x - x_ref has the error s = sqrt(s_x^2 + s_ref^2) (independent runs);
"no measurable change" is |d| < 2 s, and the bound given is |d| + 2 s.

usage: /usr/bin/python3 -m studies.speed_accuracy.speed_accuracy CAMPAIGN_DIR... [--out docs/results/speed_accuracy]
Writes points.csv, errors.csv, tables.md and speed_accuracy.png into --out.
"""
from __future__ import annotations

from typing import Any

import argparse
import glob
import math
import os
import sys
from dem2d.plotting import DPI, plt
from dem2d.runs import read_toml, write_rows

DEFAULT = {"n_c": 50, "kn": 1e4, "precision": "double", "skin": 0.3, "sample_interval": 50}
REFERENCE = {"n_c": 200, "kn": 1e5}
# observable -> (summary key, error key, label)
OBSERVABLES = {
    "mu": ("blocking.mu", "blocking.mu_err", "mu"),
    "phi": ("blocking.packing_fraction", "blocking.packing_fraction_err", "phi"),
    "overlap_mean": ("blocking.overlap_mean", "blocking.overlap_mean_err", "mean overlap / d"),
    "overlap_peak": ("overlap_peak", None, "largest overlap / d"),
    "ell": ("ell_d", "ell_d_err", "ell (d)"),
    "gammadot_m": ("blocking.gammadot_band_per_t0", "blocking.gammadot_band_per_t0_err", "gammadot_m in the band (1/t0)"),
}


def lookup(table: Any, dotted: Any) -> Any:
    for part in dotted.split("."):
        if not isinstance(table, dict) or part not in table:
            return None
        table = table[part]
    return table


def load_points(directories: Any) -> Any:
    points = []
    for directory in directories:
        for summary_path in sorted(glob.glob(os.path.join(directory, "*", "*", "summary.toml"))):
            point_dir = os.path.dirname(summary_path)
            s = read_toml(summary_path)
            p = read_toml(os.path.join(point_dir, "profile.toml"))
            scene = p["scene"]["type"]
            family = {"lees_edwards": "le", "shear_cell": "cell", "microrheometer": "band"}[scene]
            point = {
                "campaign": os.path.basename(os.path.normpath(directory)),
                "group": os.path.basename(os.path.dirname(point_dir)),
                "point": os.path.basename(point_dir),
                "family": family,
                "f": p["contact"]["friction"],
                "I": p["lees_edwards"]["inertial_number"] if family == "le" else None,
                "n_c": p["numerics"]["n_c"],
                "kn": p["contact"]["kn"],
                "precision": p["numerics"]["precision"],
                "skin": p["numerics"]["skin"],
                "sample_interval": p["measure"]["sample_interval"],
                "status": s.get("status", ""),
                "ns_per_particle_step": s.get("ns_per_particle_step"),
                "wall_seconds_per_t0": s.get("wall_seconds_per_t0"),
                "grains": s.get("grains"),
            }
            for name, (key, err, _) in OBSERVABLES.items():
                point[name] = lookup(s, key)
                point[name + "_err"] = lookup(s, err) if err else None
            points.append(point)
    return points


def knobs_off_default(pt: Any) -> Any:
    return [k for k, v in DEFAULT.items() if pt[k] != v]


def same_setting(a: Any, b: Any) -> Any:
    return a["family"] == b["family"] and a["f"] == b["f"] and a["I"] == b["I"]


def find(points: Any, like: Any, **knobs: Any) -> Any:
    want = dict(DEFAULT, **knobs)
    for p in points:
        if same_setting(p, like) and all(p[k] == v for k, v in want.items()) and p["campaign"] == like["campaign"]:
            return p
    for p in points:  # another campaign directory (e.g. the tiers) may hold it
        if same_setting(p, like) and all(p[k] == v for k, v in want.items()):
            return p
    return None


def work(p: Any) -> Any:
    """Particle-steps per t0 against the default tier's: dt = t_c / n_c and t_c ~ k_n^-1/2 (exact)."""
    return p["n_c"] / DEFAULT["n_c"] * math.sqrt(p["kn"] / DEFAULT["kn"])


def comparisons(points: Any) -> Any:
    rows = []
    for p in points:
        if not p["status"].startswith("completed"):
            continue
        off = knobs_off_default(p)
        if len(off) > 1:
            knob = "corner"  # the reference tier and the other tiers: compared with the corner below
            ref = None
        else:
            knob = off[0] if off else "default"
            if knob in ("n_c", "default"):
                ref = find(points, p, n_c=REFERENCE["n_c"])
            elif knob == "kn":
                ref = find(points, p, kn=REFERENCE["kn"])
            else:
                ref = find(points, p)
        default = find(points, p)
        corner = find(points, p, **REFERENCE)
        for reference_name, r in (("knob", ref), ("corner", corner)):
            if r is None or r is p:
                continue
            for name in OBSERVABLES:
                x, xr = p[name], r[name]
                if x is None or xr is None:
                    continue
                e, er = p[name + "_err"], r[name + "_err"]
                sigma = math.hypot(e, er) if e is not None and er is not None else None
                d = x - xr
                rows.append({
                    "family": p["family"], "f": p["f"], "I": p["I"], "knob": knob,
                    "value": p[knob] if knob not in ("default", "corner") else "",
                    "n_c": p["n_c"], "kn": p["kn"], "precision": p["precision"], "skin": p["skin"],
                    "sample_interval": p["sample_interval"], "against": reference_name,
                    "observable": name, "x": x, "x_err": e, "reference": xr, "reference_err": er,
                    "difference": d, "difference_err": sigma,
                    "relative": d / xr if xr else None,
                    "bound": abs(d) + 2 * sigma if sigma is not None else abs(d),
                    "measurable": bool(sigma is not None and abs(d) >= 2 * sigma),
                    "cost_per_t0_vs_default": (p["wall_seconds_per_t0"] / default["wall_seconds_per_t0"]
                                               if default and default["wall_seconds_per_t0"] else None),
                    "work_per_t0_vs_default": work(p),
                })
    return rows


def fmt(v: Any, digits: Any = 4) -> Any:
    if v is None or v == "":
        return ""
    if isinstance(v, float):
        return f"{v:.{digits}g}"
    return str(v)


def tables(points: Any, rows: Any) -> Any:
    out = []
    out.append("| family | f | I | n_c | k_n/P | precision | skin | sample | ns/particle-step | wall s per t0 | "
               "mu | phi | mean overlap | largest overlap | ell (d) | gammadot_m (1/t0) |")
    out.append("|" + "---|" * 16)
    for p in sorted(points, key=lambda p: (p["family"], p["f"], p["I"] or 0, p["n_c"], p["kn"], p["precision"],
                                           p["skin"], p["sample_interval"])):
        def pm(name: Any, digits: Any = 4) -> Any:
            if p[name] is None:
                return ""
            return fmt(p[name], digits) + (f" ± {fmt(p[name + '_err'], 2)}" if p[name + "_err"] is not None else "")
        out.append(f"| {p['family']} | {p['f']:g} | {fmt(p['I'])} | {p['n_c']} | {p['kn']:g} | {p['precision']} | "
                   f"{p['skin']:g} | {p['sample_interval']} | {fmt(p['ns_per_particle_step'], 3)} | "
                   f"{fmt(p['wall_seconds_per_t0'], 3)} | {pm('mu')} | {pm('phi', 5)} | {pm('overlap_mean', 3)} | "
                   f"{fmt(p['overlap_peak'], 3)} | {pm('ell', 3)} | {pm('gammadot_m', 3)} |")
    out.append("")
    out.append("Differences from each knob's reference (d ± s; **bold** where |d| >= 2 s):")
    out.append("")
    out.append("| family | f | I | knob | value | observable | d | s | d / reference | bound | work per t0 / default | "
               "measured wall time per t0 / default |")
    out.append("|" + "---|" * 12)
    for r in rows:
        if r["against"] != "knob" or r["observable"] == "overlap_peak":
            continue
        d = fmt(r["difference"], 2)
        out.append(f"| {r['family']} | {r['f']:g} | {fmt(r['I'])} | {r['knob']} | {fmt(r['value'])} | "
                   f"{r['observable']} | {'**' + d + '**' if r['measurable'] else d} | {fmt(r['difference_err'], 2)} | "
                   f"{fmt(r['relative'], 2)} | {fmt(r['bound'], 2)} | {fmt(r['work_per_t0_vs_default'], 3)} | "
                   f"{fmt(r['cost_per_t0_vs_default'], 3)} |")
    return "\n".join(out) + "\n"


def plot(rows: Any, path: Any) -> Any:
    panels = [("mu", "le"), ("phi", "le"), ("ell", "cell"), ("gammadot_m", "band")]
    # precision, skin and sampling do not change the work per t0: spread them sideways to be seen
    offsets = {"precision": 1.12, "skin": 0.9, "sample_interval": 0.8}
    knobs = {"n_c": ("o", "#1b9e77"), "kn": ("s", "#d95f02"), "precision": ("^", "#7570b3"),
             "skin": ("v", "#e7298a"), "sample_interval": ("D", "#66a61e"), "default": ("*", "#000000")}
    fig, axes = plt.subplots(1, len(panels), figsize=(4.6 * len(panels), 4.2))
    for ax, (obs, family) in zip(axes, panels):
        for knob, (marker, colour) in knobs.items():
            sel = [r for r in rows if r["observable"] == obs and r["family"] == family and r["knob"] == knob
                   and r["against"] == "knob"]
            if not sel:
                continue
            xs = [r["work_per_t0_vs_default"] * offsets.get(knob, 1.0) * (1.04 if r["f"] == 0 else 1.0) for r in sel]
            ys = [abs(r["relative"]) if r["relative"] is not None else 0 for r in sel]
            es = [r["difference_err"] / abs(r["reference"]) if r["difference_err"] else 0 for r in sel]
            ax.errorbar(xs, ys, yerr=es, fmt=marker, color=colour, label=knob, ms=5, capsize=2, lw=0.8)
            for r, x, y in zip(sel, xs, ys):
                ax.annotate(fmt(r["value"]), (x, y), fontsize=6, xytext=(3, 2), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_xlabel("cost: particle-steps per t0 / default tier's")
        ax.set_ylabel(f"|relative error| of {OBSERVABLES[obs][2]}")
        ax.set_title({"le": "Lees-Edwards (all f, I)", "cell": "shear cell, Y_b = 0.9",
                      "band": "micro-rheometer, Y_m = 0.5"}[family] + f": {obs}", fontsize=9)
        ax.axvline(1, color="#bbbbbb", lw=0.8)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(knobs), frameon=False)
    fig.suptitle("dem2d speed/accuracy: error against each knob's converged reference, with 1-sigma bars")
    fig.tight_layout(rect=(0, 0.08, 1, 0.94))
    fig.savefig(path, dpi=DPI)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("directories", nargs="+")
    ap.add_argument("--out", default="docs/results/speed_accuracy")
    args = ap.parse_args(argv)
    points = load_points(args.directories)
    if not points:
        sys.exit("speed_accuracy: no finished points (summary.toml) under " + ", ".join(args.directories))
    rows = comparisons(points)
    os.makedirs(args.out, exist_ok=True)
    write_rows(os.path.join(args.out, "points.csv"), points)
    if rows:
        write_rows(os.path.join(args.out, "errors.csv"), rows)
    with open(os.path.join(args.out, "tables.md"), "w") as f:
        f.write(tables(points, rows))
    plot(rows, os.path.join(args.out, "speed_accuracy.png"))
    print(f"speed_accuracy: {len(points)} points, {len(rows)} comparisons -> {args.out}")


if __name__ == "__main__":
    main()
