"""Per-block estimators of a shear cell or micro-rheometer run, from its time-resolved profiles
(profiles_blocks.csv): the band core's shear rate, the rate beside the band, the packing fraction,
Z and sliding fraction in the core, beside it and in the bulk's middle, gammadot where Y crosses 1.
The same windows as the run's summary.toml (shear_cell_scene.cpp, microrheometer_scene.cpp).

usage: /usr/bin/python3 -m dem2d.time_resolved RUN_DIR [--out RUN_DIR/blocks.csv]
"""
from __future__ import annotations

import argparse
import csv
import math
import os

import numpy as np
from typing import Any

from .runs import Array, BlockProfiles, Run, read_run

BESIDE_WIDTH = 2.0  # d: the window just outside each line (as microrheometer_scene.cpp)


def window(z: Array, low: float, high: float) -> "np.ndarray[Any, np.dtype[np.bool_]]":
    """Slabs whose |z| lies in [low, high)."""
    return (np.abs(z) >= low) & (np.abs(z) < high)


def window_mean(b: BlockProfiles, name: str, low: float, high: float) -> Array:
    """Per block: the mean of a column over the window's slabs (NaN where none is finite)."""
    values = np.where(window(b.z, low, high), b[name], np.nan)
    with np.errstate(invalid="ignore"):
        return np.asarray(np.nanmean(values, axis=1) if values.size else np.full(b.blocks, np.nan))


def window_slope(b: BlockProfiles, name: str, low: float, high: float) -> Array:
    """Per block: the least-squares slope of a column against z over the window, each side of
    z = 0 with its own intercept (one line when the window starts at 0)."""
    out = np.full(b.blocks, np.nan)
    sides = [np.ones_like(b.z, dtype=bool)] if low <= 0 else [b.z > 0, b.z < 0]
    for k in range(b.blocks):
        szz = szu = 0.0
        for side in sides:
            mask = window(b.z, low, high) & side & np.isfinite(b[name][k])
            if mask.sum() < 2:
                continue
            zz, uu = b.z[mask], b[name][k][mask]
            szz += float(np.sum((zz - zz.mean()) ** 2))
            szu += float(np.sum((zz - zz.mean()) * (uu - uu.mean())))
        if szz > 0:
            out[k] = szu / szz
    return out


def crossing(z: Array, value: Array, y: Array, start: float, stop: float) -> float:
    """value where Y first crosses 1 scanning from z = start toward stop (linear interpolation)."""
    order = np.argsort(z) if stop > start else np.argsort(-z)
    zs, vs, ys = z[order], value[order], y[order]
    inside = (zs <= max(start, stop)) & (zs >= min(start, stop))
    zs, vs, ys = zs[inside], vs[inside], ys[inside]
    for k in range(1, len(zs)):
        if np.isfinite(ys[k - 1]) and np.isfinite(ys[k]) and (ys[k - 1] - 1) * (ys[k] - 1) <= 0 and ys[k] != ys[k - 1]:
            f = (1 - ys[k - 1]) / (ys[k] - ys[k - 1])
            return float(vs[k - 1] + f * (vs[k] - vs[k - 1]))
    return math.nan


def block_estimators(run: Run) -> dict[str, Array]:
    """Every per-block estimator of the run, by name (units after the last underscore)."""
    b = run.blocks
    h_b, h_m = float(run.setting("shear_cell.h_b")), float(run.setting("shear_cell.h_m"))
    width = float(run.setting("shear_cell.line_width"))
    core, outside = h_m - 0.5 * width, h_m + 0.5 * width
    band_edge = h_m + width if h_m > 0 else 0.0  # as shear_cell_scene.cpp: the bulk starts a line width out
    out: dict[str, Array] = {"t_start_t0": b.t_start, "t_end_t0": b.t_end}
    out["phi_middle"] = window_mean(b, "phi", band_edge, 0.5 * (h_b + h_m) + h_m)
    top, bottom = float(b.z.max()), float(b.z.min())
    out["gammadot_b_top_per_t0"] = np.array([crossing(b.z, b["gammadot_per_t0"][k], b["Y"][k], top - 1.0, 0.0)
                                             for k in range(b.blocks)])
    out["gammadot_b_bottom_per_t0"] = np.array([crossing(b.z, b["gammadot_per_t0"][k], b["Y"][k], bottom + 1.0, 0.0)
                                                for k in range(b.blocks)])
    if h_m > 0:
        out["gammadot_m_core_per_t0"] = window_slope(b, "ux_d_per_t0", 0.0, core)
        out["gammadot_beside_band_per_t0"] = window_slope(b, "ux_d_per_t0", outside, outside + BESIDE_WIDTH)
        for name in ("phi", "Z", "sliding_fraction"):
            out[f"{name}_band"] = window_mean(b, name, 0.0, core)
            out[f"{name}_beside_band"] = window_mean(b, name, outside, outside + BESIDE_WIDTH)
    return out


def write_blocks_csv(run_dir: str, path: str) -> None:
    """blocks.csv: one row per block, one column per estimator."""
    estimators = block_estimators(read_run(run_dir))
    names = list(estimators)
    with open(path, "w", newline="") as f:
        f.write("# dem2d per-block estimators from profiles_blocks.csv (python -m dem2d.time_resolved); "
                "units after the last underscore\n")
        w = csv.writer(f)
        w.writerow(["block", *names])
        for k in range(len(estimators["t_start_t0"])):
            w.writerow([k, *(repr(float(estimators[n][k])) for n in names)])


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Per-block estimators of a shear-cell run (blocks.csv).")
    parser.add_argument("run", help="a run directory with profiles_blocks.csv")
    parser.add_argument("--out", help="output file (default RUN/blocks.csv)")
    a = parser.parse_args(argv)
    write_blocks_csv(a.run, a.out or os.path.join(a.run, "blocks.csv"))


if __name__ == "__main__":
    main()
