"""The stability map (issue 12): short Lees-Edwards runs over slices of (n_c, k_n/P, e, f, I)
up to where they fail, each cell classified as

  clean     ran to the end and passes the garbage checks below;
  guard     stopped by a guard (which one, at which step: summary.toml's stopped_by, stopped_at_step);
  refused   the profile loader refused it (its message, e.g. the time-step bound);
  flagged   finished with a result that is not the asked-for state, and its summary.toml says so
            (pressure_settled = false: the height servo did not reach the imposed pressure);
  garbage   finished with a result that is not a valid state, unreported -- the failure to rule out:
            a non-finite number in summary.toml, an overlap beyond the guard's limit
            (overlap_peak > guards.max_overlap_fraction), the box pressure more than 25 %
            off the imposed one (the servo lost the state), or a kinetic energy per grain
            more than 10x the mean flow's (gammadot lz)^2 / 24 + 1e-3 (a heating the
            kinetic-energy guard, at 1e3, would not catch).

Every cell starts from one prepared 400-grain packing (so the map tests the numerics of the
flow, not the preparation) and runs max(20 t0, strain 2). Resumable: a cell with its
outcome.json is not rerun. Writes DIR/stability_map.csv and DIR/stability_map.png.

usage: /usr/bin/python3 -m studies.speed_accuracy.stability_map [--dem2d BIN] [--out DIR] [--jobs N] [--slices A,B,C]
"""
from __future__ import annotations

from typing import Any

import argparse
import concurrent.futures
import csv
import json
import math
import os
import subprocess
import sys
from dem2d.plotting import DPI, plt
from dem2d.runs import read_toml

ROOT = os.getcwd()  # the repository root: the defaults are its directories
BASE = os.path.join(ROOT, "profiles", "lees_edwards.toml")
COMMON = ["scene.grains=400", "scene.lx=26", "scene.lz=26", "output.plots=false", "output.lammps_data=false",
          "measure.transient=0", "measure.sample_interval=50", "output.checkpoint_interval=0"]
DEFAULT = {"n_c": 20, "kn": 1e4, "e": 0.9, "f": 0.4, "I": 0.1}

# each slice varies two knobs around DEFAULT
SLICES: dict[str, tuple[str, list[float], str, list[float]]] = {
    "A": ("n_c", [4, 5, 6, 7, 8, 10, 15, 20, 30, 50, 100, 200], "e", [0.01, 0.1, 0.3, 0.5, 0.9, 1.0]),
    "B": ("kn", [10.0, 30.0, 100.0, 300.0, 1e3, 1e4, 1e5], "I", [0.01, 0.1, 0.3, 1.0]),
    "C": ("n_c", [4, 5, 6, 7, 8, 10, 15], "f", [0.0, 0.1, 0.4, 1.0, 10.0]),
    # the Hertz law (issue 27) at the k_n whose stiffness at the unit force is slice A's 1e4
    "H": ("n_c", [4, 5, 6, 8, 10, 20, 50], "e", [0.1, 0.5, 0.9, 1.0]),
}
# what a slice sets beyond its two knobs: its own fixed knobs and profile keys
SLICE_DEFAULTS: dict[str, dict[str, float]] = {"H": {"kn": (1e4 / (0.75 * 2 ** (1 / 3))) ** 1.5}}
SLICE_SETS: dict[str, list[str]] = {"H": ["contact.law=hertz"]}
KEYS = {"n_c": "numerics.n_c", "kn": "contact.kn", "e": "contact.restitution", "f": "contact.friction",
        "I": "lees_edwards.inertial_number"}
GUARD_OVERLAP = 0.1  # guards.max_overlap_fraction of defaults.toml


def cell_name(knobs: Any) -> Any:
    return "_".join(f"{k}{knobs[k]:g}" for k in ("n_c", "kn", "e", "f", "I"))


def shear_rate(inertial: Any) -> Any:
    return inertial * math.sqrt(1.0 / (1.0 / (math.pi / 4)))  # P = 1, rho = m / (pi d^2 / 4), m = d = 1


def finite_numbers(table: Any) -> Any:
    for v in table.values():
        if isinstance(v, dict):
            if not finite_numbers(v):
                return False
        elif isinstance(v, float) and not math.isfinite(v):
            return False
    return True


def classify(knobs: Any, cell: Any, rc: Any, stderr: Any) -> Any:
    summary_path = os.path.join(cell, "summary.toml")
    if not os.path.exists(summary_path):
        lines = [line for line in stderr.splitlines() if line.strip()]
        detail = lines[-1].strip() if lines else f"exit {rc}"
        return {"outcome": "refused" if rc == 1 else "error", "detail": detail}
    s = read_toml(summary_path)
    out = {"steps": s.get("steps"), "overlap_peak": s.get("overlap_peak"), "mu": s.get("mu"),
           "pressure": s.get("pressure_box_Pw"), "ns_per_particle_step": s.get("ns_per_particle_step")}
    if s.get("status", "").startswith("stopped"):
        out.update(outcome="guard", detail=s.get("stopped_by", "?"), step=s.get("stopped_at_step"))
        return out
    problems: list[str] = []
    reported: list[str] = []
    if not finite_numbers(s):
        problems.append("non-finite value in summary")
    if out["overlap_peak"] is not None and out["overlap_peak"] > GUARD_OVERLAP:
        problems.append(f"overlap_peak {out['overlap_peak']:.3g} beyond the guard")
    if out["pressure"] is not None and abs(out["pressure"] - 1) > 0.25:
        (reported if s.get("pressure_settled") is False else problems).append(
            f"box pressure {out['pressure']:.3g} P_w, imposed 1")
    with open(os.path.join(cell, "timeseries.csv")) as f:
        rows = list(csv.DictReader(f))
    kinetic = max(float(r["kinetic_energy_per_grain_Pwd2"]) for r in rows[len(rows) // 2:]) if rows else math.nan
    flow = (shear_rate(knobs["I"]) * 26) ** 2 / 24
    if not math.isfinite(kinetic) or kinetic > 10 * flow + 1e-3:
        problems.append(f"kinetic energy per grain {kinetic:.3g} against the mean flow's {flow:.3g}")
    out["kinetic_per_grain"] = kinetic
    # garbage: a wrong result the run did not report; flagged: the run's summary says so itself
    outcome = "garbage" if problems else "flagged" if reported else "clean"
    out.update(outcome=outcome, detail="; ".join(problems + reported))
    return out


def run_cell(binary: Any, start: Any, out_dir: Any, slice_name: Any, knobs: Any) -> Any:
    cell = os.path.join(out_dir, "cells", slice_name, cell_name(knobs))
    record_path = os.path.join(cell, "outcome.json")
    if os.path.exists(record_path):
        with open(record_path) as f:
            return json.load(f)
    os.makedirs(cell, exist_ok=True)
    duration = max(20.0, 2.0 / shear_rate(knobs["I"]))
    sets = COMMON + [f"scene.initial_configuration={start}", f"measure.duration={duration}"]
    sets += [f"{KEYS[k]}={v}" for k, v in knobs.items()] + SLICE_SETS.get(slice_name, [])
    cmd = [binary, "run", BASE, "--quiet", "--out", cell] + [a for s in sets for a in ("--set", s)]
    env = dict(os.environ, OMP_NUM_THREADS="1")
    p = subprocess.run(cmd, capture_output=True, text=True, env=env)
    record = {"slice": slice_name, **knobs, **classify(knobs, cell, p.returncode, p.stderr)}
    with open(record_path, "w") as f:
        json.dump(record, f)
    return record


def prepare_start(binary: Any, out_dir: Any) -> Any:
    """One relaxed 400-grain packing at the default contact law, shared by every cell."""
    start = os.path.join(out_dir, "start", "packing.config")
    if not os.path.exists(start):
        cmd = [binary, "run", BASE, "--quiet", "--out", os.path.join(out_dir, "start")]
        for s in COMMON + ["measure.duration=1"]:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True)
    return start


def plot(records: Any, path: Any) -> Any:
    colours = {"clean": "#4daf4a", "guard": "#ff7f00", "refused": "#999999", "flagged": "#377eb8",
               "garbage": "#e41a1c", "error": "#000000"}
    fig, axes = plt.subplots(1, len(SLICES), figsize=(5.2 * len(SLICES), 4.4))
    for ax, (name, (kx, xs, ky, ys)) in zip(axes, SLICES.items()):
        rs = [r for r in records if r["slice"] == name]
        for r in rs:
            i, j = xs.index(r[kx]), ys.index(r[ky])
            ax.add_patch(plt.Rectangle((i - 0.5, j - 0.5), 1, 1, color=colours[r["outcome"]]))
            label = {"guard": (r.get("detail") or "?")[:7], "refused": "ref.", "flagged": "P off", "garbage": "BAD"}.get(r["outcome"], "")
            ax.text(i, j, label, ha="center", va="center", fontsize=7)
        ax.set_xlim(-0.5, len(xs) - 0.5)
        ax.set_ylim(-0.5, len(ys) - 0.5)
        ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs])
        ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys])
        ax.set_xlabel({"n_c": "n_c (steps per collision)", "kn": "k_n / P (reduced)"}[kx])
        ax.set_ylabel({"e": "restitution e", "I": "inertial number I", "f": "friction f"}[ky])
        fixed = ", ".join(f"{k} = {v:.4g}" for k, v in dict(DEFAULT, **SLICE_DEFAULTS.get(name, {})).items()
                          if k not in (kx, ky))
        law = " (Hertz)" if name in SLICE_SETS else ""
        ax.set_title(f"slice {name}{law}: {fixed}", fontsize=9)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c) for c in colours.values()]
    fig.legend(handles, list(colours), loc="lower center", ncol=len(colours), frameon=False)
    fig.suptitle("dem2d stability map: 400-grain Lees-Edwards runs, max(20 t0, strain 2) each")
    fig.tight_layout(rect=(0, 0.07, 1, 0.95))
    fig.savefig(path, dpi=DPI)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dem2d", default=os.path.join(ROOT, "build", "release", "drivers", "dem2d"))
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "stability_map"))
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--slices", default=",".join(SLICES))
    args = ap.parse_args(argv)
    os.makedirs(args.out, exist_ok=True)
    start = prepare_start(args.dem2d, args.out)
    cells = []
    for name in args.slices.split(","):
        kx, xs, ky, ys = SLICES[name]
        for x in xs:
            for y in ys:
                cells.append((name, dict(DEFAULT, **SLICE_DEFAULTS.get(name, {}), **{kx: x, ky: y})))
    records = []
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(run_cell, args.dem2d, start, args.out, n, k) for n, k in cells]
        for done, fut in enumerate(concurrent.futures.as_completed(futures), 1):
            r = fut.result()
            records.append(r)
            print(f"[{done}/{len(cells)}] {r['slice']} {cell_name(r)}: {r['outcome']} {r.get('detail', '')}", flush=True)
    fields = ["slice", "n_c", "kn", "e", "f", "I", "outcome", "detail", "step", "steps", "overlap_peak", "mu",
              "pressure", "kinetic_per_grain", "ns_per_particle_step"]
    records.sort(key=lambda r: (r["slice"], r["n_c"], r["kn"], r["e"], r["f"], r["I"]))
    with open(os.path.join(args.out, "stability_map.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        w.writerows(records)
    plot(records, os.path.join(args.out, "stability_map.png"))
    counts = {o: sum(r["outcome"] == o for r in records) for o in ("clean", "guard", "refused", "flagged", "garbage", "error")}
    print("stability map:", ", ".join(f"{k} {v}" for k, v in counts.items()), "->", args.out)
    return 1 if counts["error"] else 0


if __name__ == "__main__":
    sys.exit(main())
