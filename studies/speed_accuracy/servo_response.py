"""The Lees-Edwards height servo's answer to a step in its target (issue 21).

A sheared packing at P = 1 (I = 0.01, f = 0.4, 1000 grains) is restarted with the target raised to
P = 1.2 (the inertial number lowered by sqrt(1.2) so that the shear rate stays the same) at
n_c = 10, 20 and 50; sigma_zz is written at every step. Plots sigma_zz / P against t / t_c.

usage: /usr/bin/python3 -m studies.speed_accuracy.servo_response DEM2D WORK_DIR [--out docs/results/servo]
Writes servo_response.csv (series,t_over_tc,sigma_zz_over_P) and servo_response.png into --out.
"""
from __future__ import annotations

from typing import Any

import argparse
import csv
import math
import os
import subprocess
from dem2d.plotting import DPI, plt
from dem2d.runs import read_toml

STEP = 1.2
STEPS_PER_COLLISION = (10, 20, 50)


def run(dem2d: Any, args: Any) -> Any:
    subprocess.run([dem2d, "run", *args, "--quiet"], check=True)


def series(run_dir: Any) -> Any:
    with open(os.path.join(run_dir, "timeseries.csv")) as f:
        rows = list(csv.DictReader(f))
    return [float(r["time_t0"]) for r in rows], [float(r["pressure_Pw"]) for r in rows]


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("dem2d")
    parser.add_argument("work")
    parser.add_argument("--out", default="docs/results/servo")
    a = parser.parse_args(argv)
    root = os.getcwd()  # the repository root
    profile = os.path.join(root, "profiles", "lees_edwards.toml")
    os.makedirs(a.out, exist_ok=True)
    base = os.path.join(a.work, "sheared")
    quiet = ["--set", "output.plots=false", "--set", "output.lammps_data=false", "--kernel", "simd"]
    if not os.path.exists(os.path.join(base, "final.config")):
        run(a.dem2d, [profile, "--out", base, *quiet, "--set", "lees_edwards.inertial_number=0.01",
                      "--set", "measure.transient=20", "--set", "measure.duration=20"])
    curves = {}
    for nc in STEPS_PER_COLLISION:
        out = os.path.join(a.work, f"step_nc{nc}")
        run(a.dem2d, [profile, "--out", out, *quiet, "--set", f"scene.initial_configuration={base}/final.config",
                      "--set", f"scene.pressure={STEP}", "--set", f"lees_edwards.inertial_number={0.01 / math.sqrt(STEP)}",
                      "--set", f"numerics.n_c={nc}", "--set", "output.thermo_interval=1",
                      "--set", "measure.transient=0", "--set", "measure.duration=1.0"])
        summary = read_toml(os.path.join(out, "summary.toml"))
        tc = summary["contact"]["collision_time_t0"]
        t, p = series(out)
        curves[nc] = ([(x - t[0]) / tc for x in t], [y / STEP for y in p])
    with open(os.path.join(a.out, "servo_response.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["series", "t_over_tc", "sigma_zz_over_P"])
        for nc, (t, p) in curves.items():
            for x, y in zip(t, p):
                w.writerow([f"n_c={nc}", f"{x:.6g}", f"{y:.6g}"])
    fig, ax = plt.subplots(figsize=(6.4, 3.6))
    for nc, (t, p) in curves.items():
        ax.plot(t, p, lw=0.8, label=f"n_c = {nc}")
    ax.axhline(1.0, color="k", lw=0.5)
    ax.axhline(1 / STEP, color="k", lw=0.5, ls=":")
    ax.set_xlabel("time since the step in the target, t / t_c")
    ax.set_ylabel("-sigma_zz / P_target")
    ax.set_title(f"height servo: target raised from P to {STEP} P (I = 0.01, f = 0.4)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(a.out, "servo_response.png"), dpi=DPI)


if __name__ == "__main__":
    main()
