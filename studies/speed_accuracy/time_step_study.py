"""The time-step rows of the speed/accuracy study (issue 21) from a `dem2d sweep` of
profiles/campaigns/time_step.toml: for each scene, friction and inertial number, every n_c's
realization mean (over seeds) against the largest n_c's, with the combined error of the runs'
own (blocking) errors and, beside it, that of the seeds' spread (realization standard errors),
and the cost per t0.

usage: /usr/bin/python3 -m studies.speed_accuracy.time_step_study CAMPAIGN_DIR [--out docs/results/speed_accuracy/time_step]
Writes rows.csv (one row per scene, f, I, n_c and observable), tables.md and time_step.png.
"""
from __future__ import annotations

import argparse
import glob
import math
import os
from collections import defaultdict
from typing import Any

from dem2d.plotting import plt, save
from dem2d.runs import read_toml, write_rows

# observable -> (summary key of the value, key of its error, label with unit)
OBSERVABLES: dict[str, dict[str, tuple[str, str, str]]] = {
    "le": {"mu": ("blocking.mu", "blocking.mu_err", "mu"),
           "phi": ("blocking.packing_fraction", "blocking.packing_fraction_err", "phi")},
    "cell": {"ell": ("ell_d", "ell_d_err", "ell (d)")},
    "band": {"gammadot_m": ("blocking.gammadot_band_per_t0", "blocking.gammadot_band_per_t0_err",
                            "gammadot_m (1/t0)")},
}
FAMILY = {"lees_edwards": "le", "shear_cell": "cell", "microrheometer": "band"}


def lookup(table: dict[str, Any], dotted: str) -> Any:
    node: Any = table
    for part in dotted.split("."):
        if not isinstance(node, dict) or part not in node:
            return None
        node = node[part]
    return node


def load(directory: str) -> list[dict[str, Any]]:
    """Every finished point: its scene, friction, I, n_c, seed, cost and observables."""
    points = []
    for summary_path in sorted(glob.glob(os.path.join(directory, "*", "*", "summary.toml"))):
        point_dir = os.path.dirname(summary_path)
        s = read_toml(summary_path)
        if not str(s.get("status", "")).startswith("completed"):
            continue
        p = read_toml(os.path.join(point_dir, "profile.toml"))
        family = FAMILY[p["scene"]["type"]]
        point: dict[str, Any] = {
            "family": family, "f": p["contact"]["friction"],
            "I": p["lees_edwards"]["inertial_number"] if family == "le" else 0.0,
            "n_c": p["numerics"]["n_c"], "kn": p["contact"]["kn"], "seed": p["numerics"]["seed"],
            "wall_seconds_per_t0": s.get("wall_seconds_per_t0"), "steady": s.get("steady_state"),
        }
        for name, (key, err, _) in OBSERVABLES[family].items():
            point[name], point[name + "_err"] = lookup(s, key), lookup(s, err)
        points.append(point)
    return points


def rows_of(points: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Realization means per (family, f, I, n_c) and their difference from the largest n_c."""
    groups: dict[tuple[str, float, float, float], list[dict[str, Any]]] = defaultdict(list)
    for p in points:
        groups[(p["family"], p["f"], p["I"], p["n_c"])].append(p)
    means: dict[tuple[str, float, float, float, str], dict[str, Any]] = {}
    for (family, f, inertial, nc), members in groups.items():
        for name in OBSERVABLES[family]:
            values = [(m[name], m[name + "_err"]) for m in members if m[name] is not None and m[name + "_err"] is not None]
            if not values:
                continue
            n = len(values)
            mean = sum(v for v, _ in values) / n
            own = math.sqrt(sum(e * e for _, e in values)) / n
            spread = (math.sqrt(sum((v - mean) ** 2 for v, _ in values) / (n - 1)) / math.sqrt(n)) if n >= 2 else math.nan
            cost = [m["wall_seconds_per_t0"] for m in members if m["wall_seconds_per_t0"]]
            means[(family, f, inertial, nc, name)] = {
                "family": family, "f": f, "I": inertial, "n_c": nc, "observable": name, "seeds": n,
                "mean": mean, "own_err": own, "realization_sem": spread,
                "wall_seconds_per_t0": sum(cost) / len(cost) if cost else math.nan}
    rows = []
    for key, r in sorted(means.items()):
        family, f, inertial, _, name = key
        reference_nc = max(k[3] for k in means if k[:3] == (family, f, inertial) and k[4] == name)
        ref = means[(family, f, inertial, reference_nc, name)]
        d = r["mean"] - ref["mean"]
        s = math.hypot(r["own_err"], ref["own_err"])
        # the same difference against the seeds' spread (the rule of PROTOCOL.md section 0 for the cells)
        s_real = math.hypot(r["realization_sem"], ref["realization_sem"])
        rows.append(dict(r, reference_n_c=reference_nc, difference=d, difference_err=s,
                         sigmas=d / s if s > 0 else math.nan,
                         difference_err_realization=s_real,
                         sigmas_realization=d / s_real if s_real > 0 else math.nan,
                         relative=d / ref["mean"] if ref["mean"] else math.nan,
                         bound=abs(d) + 2 * s, work_vs_n_c50=r["n_c"] / 50))
    return rows


def fmt(v: Any, digits: int = 4) -> str:
    if isinstance(v, float):
        return "" if math.isnan(v) else f"{v:.{digits}g}"
    return str(v)


def tables(rows: list[dict[str, Any]]) -> str:
    out = ["| scene | f | I | n_c | seeds | observable | mean ± own error | realization s.e. | "
           "d from the largest n_c ± s | d / s | d / s (realization) | wall s per t0 |", "|" + "---|" * 12]
    for r in rows:
        d = f"{fmt(r['difference'], 2)} ± {fmt(r['difference_err'], 2)}"
        strong = abs(r["sigmas"]) >= 2 if not math.isnan(r["sigmas"]) else False
        out.append(f"| {r['family']} | {r['f']:g} | {fmt(r['I'])} | {r['n_c']:g} | {r['seeds']} | {r['observable']} | "
                   f"{fmt(r['mean'], 4)} ± {fmt(r['own_err'], 2)} | {fmt(r['realization_sem'], 2)} | "
                   f"{'**' + d + '**' if strong else d} | {fmt(r['sigmas'], 2)} | {fmt(r['sigmas_realization'], 2)} | "
                   f"{fmt(r['wall_seconds_per_t0'], 3)} |")
    return "\n".join(out) + "\n"


def plot(rows: list[dict[str, Any]], path: str) -> None:
    panels = sorted({(r["family"], r["observable"]) for r in rows})
    fig, axes = plt.subplots(1, len(panels), figsize=(4.2 * len(panels), 3.8), squeeze=False)
    for ax, (family, name) in zip(axes[0], panels):
        for (f, inertial), colour in zip(sorted({(r["f"], r["I"]) for r in rows if r["family"] == family}),
                                        ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e", "#e6ab02"]):
            sel = sorted((r for r in rows if r["family"] == family and r["observable"] == name and r["f"] == f
                          and r["I"] == inertial), key=lambda r: r["n_c"])
            label = f"f = {f:g}" + (f", I = {inertial:g}" if family == "le" else "")
            ax.errorbar([r["n_c"] for r in sel], [r["relative"] for r in sel],
                        yerr=[r["difference_err"] / abs(r["mean"] - r["difference"]) for r in sel],
                        fmt="o-", ms=4, lw=0.8, capsize=2, color=colour, label=label)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_xscale("log")
        ax.set_xlabel("steps per collision n_c")
        ax.set_ylabel(f"({name} - {name}_ref) / {name}_ref")
        ax.set_title({"le": "Lees-Edwards", "cell": "shear cell, Y_b = 0.9",
                      "band": "micro-rheometer, Y_m = -0.5"}[family], fontsize=9)
        ax.legend(fontsize=6)
    fig.suptitle("time step: seed means against the largest n_c (ref); errors: the runs' own, combined "
                 "(a band rate is negative: below 0 is a slower band)", fontsize=9)
    fig.tight_layout()
    save(fig, path)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="The time-step rows of the speed/accuracy study.")
    ap.add_argument("campaign")
    ap.add_argument("--out", default="docs/results/speed_accuracy/time_step")
    a = ap.parse_args(argv)
    rows = rows_of(load(a.campaign))
    if not rows:
        raise SystemExit(f"{a.campaign}: no finished points")
    os.makedirs(a.out, exist_ok=True)
    write_rows(os.path.join(a.out, "rows.csv"), rows)
    with open(os.path.join(a.out, "tables.md"), "w") as f:
        f.write(tables(rows))
    plot(rows, os.path.join(a.out, "time_step.png"))
    print(f"time_step_study: {len(rows)} rows -> {a.out}")


if __name__ == "__main__":
    main()
