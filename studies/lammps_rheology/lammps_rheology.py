"""mu(I) and phi(I) of the Hertz law side by side with LAMMPS (issue 27): reads the directory that
tests/lammps_rheology.sh wrote -- per inertial number I, P<I>/ (dem2d at the imposed pressure), V<I>/
(dem2d at fixed volume from P<I>'s final state) and L<I>.blocks (LAMMPS at fixed volume from the same
state, block means of P and mu) -- and writes lammps_rheology.csv, lammps_rheology.md and
lammps_rheology.png there (or under --out).

At a common packing fraction the two codes agree on the state when they agree on the pressure (so
on I = gammadot d / sqrt(P / rho)) and on mu; the judgement is |dem2d - LAMMPS| < 3 combined errors
for both (each code's own error: dem2d's blocking error, LAMMPS's standard error of its block means,
the blocks being several strain units long). Exits 1 when a comparison fails.

The state both codes start from is the servo run's last one with its height scaled to the servo
run's mean packing fraction (`rescale`): a single snapshot's phi is off its mean by ~ 0.3 % at 400
grains, and at fixed volume near jamming that moves the pressure several-fold (measured: the last
state of the I = 0.01 run, 0.0038 denser than its mean, sheared at P ~ 50 instead of 1).

usage: /usr/bin/python3 -m studies.lammps_rheology.lammps_rheology report WORK_DIR --inertial 0.1 0.03 0.01 [--out DIR]
       /usr/bin/python3 -m studies.lammps_rheology.lammps_rheology rescale SOURCE.data TARGET.data --packing-fraction PHI --shear-rate G
"""
from __future__ import annotations

import argparse
import math
import os
import sys
import tomllib
from typing import Any

from dem2d.plotting import plt, save
from dem2d.runs import write_rows
from dem2d.stats import mean_se

TOLERANCE_SIGMAS = 3.0  # two codes, each a statistical estimate: 3 combined errors, six comparisons


def read_summary(path: str) -> dict[str, Any]:
    with open(os.path.join(path, "summary.toml"), "rb") as f:
        return tomllib.load(f)


def read_blocks(path: str) -> tuple[list[float], list[float]]:
    """LAMMPS's fix ave/time file: per block, the mean pressure and the mean mu."""
    pressures, mus = [], []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            _, p, mu = line.split()
            pressures.append(float(p))
            mus.append(float(mu))
    if len(pressures) < 4:
        raise SystemExit(f"{path}: {len(pressures)} blocks, fewer than the 4 an error needs")
    return pressures, mus


def row_of(work: str, inertial: float) -> dict[str, Any]:
    tag = f"{inertial:g}"
    servo = read_summary(os.path.join(work, "P" + tag))
    fixed = read_summary(os.path.join(work, "V" + tag))
    lammps_p, lammps_mu = read_blocks(os.path.join(work, f"L{tag}.blocks"))
    p_l, p_l_err = mean_se(lammps_p)
    mu_l, mu_l_err = mean_se(lammps_mu)
    p_d, p_d_err = fixed["pressure_box_Pw"], fixed["pressure_box_Pw_err"]
    mu_d, mu_d_err = fixed["mu"], fixed["mu_err"]
    # I = gammadot d / sqrt(P / rho): the same gammadot and rho on both sides
    i_d = fixed["inertial_number"]
    i_l = i_d * math.sqrt(p_d / p_l)
    return {
        "inertial_number_imposed": inertial,
        "servo_mu": servo["mu"], "servo_mu_err": servo["mu_err"],
        "servo_phi": servo["packing_fraction"], "servo_phi_err": servo["packing_fraction_err"],
        "phi_fixed": fixed["packing_fraction"],
        "strain_fixed": fixed["strain_measured"],
        "dem2d_P_Pw": p_d, "dem2d_P_err": p_d_err, "lammps_P_Pw": p_l, "lammps_P_err": p_l_err,
        "P_difference_sigmas": (p_d - p_l) / math.hypot(p_d_err, p_l_err),
        "dem2d_I": i_d, "lammps_I": i_l,
        "dem2d_mu": mu_d, "dem2d_mu_err": mu_d_err, "lammps_mu": mu_l, "lammps_mu_err": mu_l_err,
        "mu_difference_sigmas": (mu_d - mu_l) / math.hypot(mu_d_err, mu_l_err),
        "blocks": len(lammps_p),
    }


def table(rows: list[dict[str, Any]]) -> str:
    lines = [
        "| I imposed | servo: mu, phi (dem2d) | phi fixed | P dem2d / LAMMPS (P_w) | diff. (s) "
        "| I dem2d / LAMMPS | mu dem2d / LAMMPS | diff. (s) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for r in rows:
        lines.append(
            f"| {r['inertial_number_imposed']:g} | {r['servo_mu']:.4f} ± {r['servo_mu_err']:.4f}, "
            f"{r['servo_phi']:.4f} | {r['phi_fixed']:.4f} | {r['dem2d_P_Pw']:.4f} ± {r['dem2d_P_err']:.4f} / "
            f"{r['lammps_P_Pw']:.4f} ± {r['lammps_P_err']:.4f} | {r['P_difference_sigmas']:+.2f} | "
            f"{r['dem2d_I']:.4g} / {r['lammps_I']:.4g} | {r['dem2d_mu']:.4f} ± {r['dem2d_mu_err']:.4f} / "
            f"{r['lammps_mu']:.4f} ± {r['lammps_mu_err']:.4f} | {r['mu_difference_sigmas']:+.2f} |")
    return "\n".join(lines) + "\n"


def plot(rows: list[dict[str, Any]], path: str) -> str:
    fig, (ax_mu, ax_phi) = plt.subplots(1, 2, figsize=(9, 3.6))
    servo_i = [r["inertial_number_imposed"] for r in rows]
    ax_mu.errorbar(servo_i, [r["servo_mu"] for r in rows], [r["servo_mu_err"] for r in rows], fmt="k-o",
                   mfc="none", label="dem2d, imposed P (servo)")
    ax_mu.errorbar([r["dem2d_I"] for r in rows], [r["dem2d_mu"] for r in rows], [r["dem2d_mu_err"] for r in rows],
                   fmt="s", color="C0", label="dem2d, fixed volume")
    ax_mu.errorbar([r["lammps_I"] for r in rows], [r["lammps_mu"] for r in rows], [r["lammps_mu_err"] for r in rows],
                   fmt="^", color="C3", label="LAMMPS, fixed volume")
    ax_mu.set(xscale="log", xlabel="inertial number I", ylabel="mu = tau / P", title="mu(I), Hertz law")
    ax_mu.legend(fontsize=8)
    ax_phi.errorbar(servo_i, [r["servo_phi"] for r in rows], [r["servo_phi_err"] for r in rows], fmt="k-o",
                    mfc="none", label="dem2d, imposed P (servo)")
    ax_phi.plot([r["dem2d_I"] for r in rows], [r["phi_fixed"] for r in rows], "s", color="C0", label="dem2d, fixed volume")
    ax_phi.plot([r["lammps_I"] for r in rows], [r["phi_fixed"] for r in rows], "^", color="C3", mfc="none",
                label="LAMMPS, fixed volume")
    ax_phi.set(xscale="log", xlabel="inertial number I", ylabel="packing fraction phi", title="phi(I), Hertz law")
    ax_phi.legend(fontsize=8)
    return save(fig, path)


def rescale(source: str, target: str, packing_fraction: float, shear_rate: float) -> float:
    """Writes SOURCE (a 2D LAMMPS data file dem2d wrote: Atoms id type diameter density x y z,
    Velocities id vx vy vz ...) with its height scaled affinely so that its packing fraction is
    PACKING_FRACTION; the streaming profile shear_rate (y - y_centre) of the velocities follows the
    scaled heights. Returns the scale factor."""
    with open(source) as f:
        lines = f.read().split("\n")
    section, atoms, heights = "", 0.0, {}
    for line in lines:
        words = line.split()
        if line.endswith("xlo xhi"):
            lx = float(words[1]) - float(words[0])
        elif line.endswith("ylo yhi"):
            ylo, yhi = float(words[0]), float(words[1])
        elif words and words[0] in ("Atoms", "Velocities"):
            section = words[0]
        elif section == "Atoms" and len(words) >= 7:
            atoms += math.pi * float(words[2]) ** 2 / 4
            heights[words[0]] = float(words[5])
    now = atoms / (lx * (yhi - ylo))
    scale = now / packing_fraction
    centre, new_centre = 0.5 * (ylo + yhi), ylo + scale * 0.5 * (yhi - ylo)
    out, section = [], ""
    for line in lines:
        words = line.split()
        if line.endswith("ylo yhi"):
            line = f"{ylo!r} {ylo + scale * (yhi - ylo)!r} ylo yhi"
        elif words and words[0] in ("Atoms", "Velocities"):
            section = words[0]
        elif section == "Atoms" and len(words) >= 7:
            words[5] = repr(ylo + scale * (float(words[5]) - ylo))
            line = " ".join(words)
        elif section == "Velocities" and len(words) >= 4:
            y = heights[words[0]]
            new_y = ylo + scale * (y - ylo)
            words[1] = repr(float(words[1]) + shear_rate * ((new_y - new_centre) - (y - centre)))
            line = " ".join(words)
        out.append(line)
    with open(target, "w") as f:
        f.write("\n".join(out))
    return scale


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    report = commands.add_parser("report", help="tabulate, plot and judge a directory of runs")
    report.add_argument("work", help="the directory tests/lammps_rheology.sh wrote")
    report.add_argument("--inertial", type=float, nargs="+", required=True, help="the imposed inertial numbers")
    report.add_argument("--out", default=None, help="where to write the table and figure (default: WORK)")
    scaled = commands.add_parser("rescale", help="a data file's height scaled to a packing fraction")
    scaled.add_argument("source")
    scaled.add_argument("target")
    scaled.add_argument("--packing-fraction", type=float, required=True)
    scaled.add_argument("--shear-rate", type=float, required=True, help="of the state's streaming profile (1/t0)")
    args = parser.parse_args(argv)
    if args.command == "rescale":
        factor = rescale(args.source, args.target, args.packing_fraction, args.shear_rate)
        print(f"{args.target}: height scaled by {factor:.6f} to packing fraction {args.packing_fraction:.6f}")
        return 0
    out = args.out or args.work
    os.makedirs(out, exist_ok=True)
    rows = [row_of(args.work, inertial) for inertial in args.inertial]
    write_rows(os.path.join(out, "lammps_rheology.csv"), rows)
    text = table(rows)
    with open(os.path.join(out, "lammps_rheology.md"), "w") as f:
        f.write(text)
    plot(rows, os.path.join(out, "lammps_rheology.png"))
    print(text, end="")
    failed = [f"I = {r['inertial_number_imposed']:g}: {name} differs by {r[name + '_difference_sigmas']:+.2f} s"
              for r in rows for name in ("P", "mu") if abs(r[name + "_difference_sigmas"]) >= TOLERANCE_SIGMAS]
    for line in failed:
        print(f"dem2d and LAMMPS disagree ({TOLERANCE_SIGMAS:g} combined errors): {line}", file=sys.stderr)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
