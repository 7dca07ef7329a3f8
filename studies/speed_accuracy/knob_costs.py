"""Cost of each speed/accuracy knob per step, measured cleanly: the same sheared 1000-grain
Lees-Edwards state (I = 0.1, f = 0.4 unless the case says otherwise) run for 100 000 steps per
case with `dem2d run`, every case repeated (alternating, so that a slow phase of the machine
hits all cases alike), the median ns/particle-step kept. The work per t0 (steps per unit of
simulated time, exact) times this is what a campaign pays per t0.

usage: /usr/bin/python3 bench/knob_costs.py [--dem2d BIN] [--repetitions 3] [--out bench/results/knob_costs.json]
"""
from __future__ import annotations

from typing import Any

import argparse
import datetime
import json
import math
import os
import platform
import statistics
import subprocess
import tempfile
from dem2d.runs import read_toml

ROOT = os.getcwd()  # the repository root: the defaults are its directories
PROFILE = os.path.join(ROOT, "profiles", "lees_edwards.toml")
COLLISION_TIME_KN1E4 = 0.022227087547237317  # t0, e = 0.9, equal masses (summary.toml [contact])
STEPS = 100000
CASES = {
    "default": {},
    "n_c = 10": {"numerics.n_c": 10},
    "n_c = 30": {"numerics.n_c": 30},
    "n_c = 200": {"numerics.n_c": 200},
    "k_n/P = 1e3": {"contact.kn": 1e3},
    "k_n/P = 1e5": {"contact.kn": 1e5},
    "reference tier (n_c = 200, k_n/P = 1e5)": {"numerics.n_c": 200, "contact.kn": 1e5},
    "skin = 0.1": {"numerics.skin": 0.1},
    "skin = 0.2": {"numerics.skin": 0.2},
    "skin = 0.4": {"numerics.skin": 0.4},
    "skin = 0.5": {"numerics.skin": 0.5},
    "precision mixed": {"numerics.precision": "mixed"},
    "precision float": {"numerics.precision": "float"},
    "sample every 10 steps": {"measure.sample_interval": 10},
    "sample every 1000 steps": {"measure.sample_interval": 1000},
    "f = 0": {"contact.friction": 0.0},
}


def run(binary: Any, start: Any, overrides: Any, out: Any) -> Any:
    n_c = overrides.get("numerics.n_c", 50)
    kn = overrides.get("contact.kn", 1e4)
    dt = COLLISION_TIME_KN1E4 * math.sqrt(1e4 / kn) / n_c
    sets = {"scene.initial_configuration": start, "measure.transient": 0.0, "measure.duration": STEPS * dt,
            "output.plots": "false", "output.lammps_data": "false", "output.checkpoint_interval": 0,
            "numerics.kernel": "simd", **overrides}
    cmd = [binary, "run", PROFILE, "--quiet", "--out", out]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    subprocess.run(cmd, check=True, capture_output=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    s = read_toml(os.path.join(out, "summary.toml"))
    return s["ns_per_particle_step"], s["wall_seconds_per_t0"], n_c * math.sqrt(kn / 1e4) / 50


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--dem2d", default=os.path.join(ROOT, "build", "release", "drivers", "dem2d"))
    ap.add_argument("--repetitions", type=int, default=3)
    ap.add_argument("--out", default=os.path.join(ROOT, "bench", "results", "knob_costs.json"))
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        # one sheared state for every case: prepared, then sheared for strain 2 at I = 0.1
        subprocess.run([args.dem2d, "run", PROFILE, "--quiet", "--out", os.path.join(tmp, "start"),
                        "--set", "measure.transient=0.0", "--set", "measure.duration=23.0",
                        "--set", "output.plots=false", "--set", "numerics.kernel=simd"], check=True, capture_output=True)
        start = os.path.join(tmp, "start", "final.config")
        times: dict[str, list[float]] = {name: [] for name in CASES}
        work = {}
        for rep in range(args.repetitions):
            for name, overrides in CASES.items():
                ns, _, w = run(args.dem2d, start, overrides, os.path.join(tmp, f"case{rep}"))
                times[name].append(ns)
                work[name] = w
                print(f"[{rep + 1}/{args.repetitions}] {name}: {ns:.2f} ns/particle-step", flush=True)
    default = statistics.median(times["default"])
    result = {
        "date": datetime.date.today().isoformat(),
        "cpu": next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")),
                    platform.processor()),
        "git": subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True).stdout.strip(),
        "state": "1000 grains, Lees-Edwards I = 0.1, f = 0.4 (unless the case says), 1 thread, 100000 steps per case",
        "repetitions": args.repetitions,
        "cases": {name: {"ns_per_particle_step_median": statistics.median(t), "ns_per_particle_step_all": t,
                         "work_per_t0_vs_default": work[name],
                         "cost_per_t0_vs_default": work[name] * statistics.median(t) / default}
                  for name, t in times.items()},
    }
    os.makedirs(os.path.dirname(args.out), exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(result, f, indent=1)
    print(f"{'case':42s} {'ns/particle-step':>17s} {'work/t0':>8s} {'cost/t0':>8s}")
    for name, c in result["cases"].items():
        print(f"{name:42s} {c['ns_per_particle_step_median']:17.2f} {c['work_per_t0_vs_default']:8.3g} "
              f"{c['cost_per_t0_vs_default']:8.3g}")
    print("->", args.out)


if __name__ == "__main__":
    main()
