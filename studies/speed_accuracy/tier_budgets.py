"""Each tier's error budget (issue 21): its Lees-Edwards mu and phi against the reference tier's own
runs (profiles/campaigns/reference_tier.toml: n_c = 200, k_n/P = 1e5), at I = 0.1 and 0.01, f = 0.4
and 0, seed means of the time-step rows (profiles/campaigns/time_step.toml) at the tier's n_c and
k_n. The budget of an observable is the largest bound |d| + 2 s over those settings, s the runs'
own errors combined (the seeds' spread is reported beside it).

usage: /usr/bin/python3 -m studies.speed_accuracy.tier_budgets TIME_STEP_DIR REFERENCE_TIER_DIR [--out docs/results/speed_accuracy/tiers]
Writes budgets.csv (one row per tier, f, I and observable) and budgets.md, and prints each tier's
[budget] section for profiles/tiers/<tier>.toml.
"""
from __future__ import annotations

import argparse
import math
import os
from typing import Any

from dem2d.runs import write_rows
from .time_step_study import load

TIERS = {"fast": (20, 1e4), "default": (50, 1e4)}  # name -> (n_c, k_n/P), as profiles/tiers/*.toml
REFERENCE = (200, 1e5)
SETTINGS = [(f, inertial) for f in (0.4, 0.0) for inertial in (0.1, 0.01)]
OBSERVABLES = {"mu": "mu", "phi": "packing_fraction"}  # time_step_study's name -> the budget's key


def seed_mean(points: list[dict[str, Any]], name: str) -> tuple[float, float, float, int]:
    """Mean over seeds, the runs' own errors combined, the seeds' standard error, the seed count."""
    values = [(p[name], p[name + "_err"]) for p in points if p[name] is not None and p[name + "_err"] is not None]
    n = len(values)
    if n == 0:
        return math.nan, math.nan, math.nan, 0
    mean = sum(v for v, _ in values) / n
    own = math.sqrt(sum(e * e for _, e in values)) / n
    spread = math.sqrt(sum((v - mean) ** 2 for v, _ in values) / (n - 1) / n) if n >= 2 else math.nan
    return mean, own, spread, n


def rows_of(points: list[dict[str, Any]]) -> list[dict[str, Any]]:
    def select(nc: float, kn: float, f: float, inertial: float) -> list[dict[str, Any]]:
        return [p for p in points if p["family"] == "le" and p["n_c"] == nc and p["kn"] == kn and p["f"] == f
                and abs(p["I"] - inertial) < 1e-12]

    rows = []
    for tier, (nc, kn) in TIERS.items():
        for f, inertial in SETTINGS:
            mine, ref = select(nc, kn, f, inertial), select(*REFERENCE, f, inertial)
            for name in OBSERVABLES:
                m, me, ms, mn = seed_mean(mine, name)
                r, re, rs, rn = seed_mean(ref, name)
                if mn == 0 or rn == 0:
                    continue
                d, s = m - r, math.hypot(me, re)
                rows.append({"tier": tier, "f": f, "I": inertial, "observable": name, "seeds": mn, "reference_seeds": rn,
                             "tier_mean": m, "reference_mean": r, "difference": d, "difference_err": s,
                             "difference_err_realization": math.hypot(ms, rs), "bound": abs(d) + 2 * s})
    return rows


def budgets(rows: list[dict[str, Any]]) -> dict[str, dict[str, float]]:
    out: dict[str, dict[str, float]] = {}
    for r in rows:
        key = OBSERVABLES[r["observable"]]
        out.setdefault(r["tier"], {})[key] = max(out.get(r["tier"], {}).get(key, 0.0), r["bound"])
    return out


def markdown(rows: list[dict[str, Any]]) -> str:
    lines = ["| tier | f | I | observable | tier (seed mean) | reference tier | d ± s (own) | s (seeds) | |d| + 2 s |",
             "|" + "---|" * 9]
    for r in rows:
        lines.append(f"| {r['tier']} | {r['f']:g} | {r['I']:g} | {r['observable']} | {r['tier_mean']:.5g} | "
                     f"{r['reference_mean']:.5g} | {r['difference']:+.2g} ± {r['difference_err']:.2g} | "
                     f"{r['difference_err_realization']:.2g} | {r['bound']:.2g} |")
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description="Each tier's error budget against the reference tier.")
    ap.add_argument("time_step")
    ap.add_argument("reference_tier")
    ap.add_argument("--out", default="docs/results/speed_accuracy/tiers")
    a = ap.parse_args(argv)
    rows = rows_of(load(a.time_step) + load(a.reference_tier))
    if not rows:
        raise SystemExit(f"{a.time_step}, {a.reference_tier}: no tier and reference points at the same settings")
    os.makedirs(a.out, exist_ok=True)
    write_rows(os.path.join(a.out, "budgets.csv"), rows)
    with open(os.path.join(a.out, "budgets.md"), "w") as f:
        f.write(markdown(rows))
    for tier, b in budgets(rows).items():
        print(f"# profiles/tiers/{tier}.toml\n[budget]")
        for key, value in sorted(b.items()):
            print(f"{key} = {float(f'{value:.2g}')}")


if __name__ == "__main__":
    main()
