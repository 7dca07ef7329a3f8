"""Plots of a dem2d run directory: profiles.png (velocity, shear rate, stresses, packing fraction, Y,
I against z, with block error bars) and timeseries.png.

usage: /usr/bin/python3 -m dem2d.plot_profiles RUN_DIR
"""
from __future__ import annotations

import argparse
import os

import numpy as np

from .plotting import plt, save
from .runs import read_csv_columns

PROFILE_PANELS = [
    ("ux_d_per_t0", "$u_x$ ($d/t_0$)"),
    ("gammadot_per_t0", r"$\dot\gamma$ ($1/t_0$)"),
    ("P_Pw", "$P$, $\\tau$ ($P_w$)"),
    ("phi", r"$\phi$"),
    ("Y", r"$\mathcal{Y} = \tau/(\mu_c P)$"),
    ("I", "$I$"),
]
TIMESERIES = [
    ("wall_normal_stress_Pw", "wall normal stress ($P_w$)"),
    ("wall_shear_stress_Pw", "wall shear stress ($P_w$)"),
    ("gap_d", "gap ($d$)"),
    ("kinetic_energy_per_grain_Pwd2", "kinetic energy / grain ($P_w d^2$)"),
    ("pressure_Pw", "pressure ($P_w$)"),
    ("shear_stress_box_Pw", "box shear stress ($P_w$)"),
]


def plot_profiles(run_dir: str) -> str:
    data = read_csv_columns(os.path.join(run_dir, "profiles.csv"))
    z = data["z_d"]
    fig, axes = plt.subplots(1, len(PROFILE_PANELS), figsize=(3.0 * len(PROFILE_PANELS), 4.5), sharey=True)
    for ax, (name, label) in zip(axes, PROFILE_PANELS):
        ax.errorbar(data[name], z, xerr=data[name + "_err"], fmt=".", ms=3, lw=0.6, label=name.split("_")[0])
        if name == "P_Pw":
            ax.errorbar(data["tau_Pw"], z, xerr=data["tau_Pw_err"], fmt=".", ms=3, lw=0.6, label="tau")
            ax.legend(fontsize=8)
        if name == "Y":
            ax.axvline(1.0, color="grey", lw=0.6, ls="--")
        if name == "I":
            ax.set_xscale("log")
        ax.set_xlabel(label)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("$z$ from the cell middle ($d$)")
    fig.suptitle(os.path.basename(os.path.normpath(run_dir)) + " (reduced units)")
    return save(fig, os.path.join(run_dir, "profiles.png"))


def plot_timeseries(run_dir: str) -> str:
    data = read_csv_columns(os.path.join(run_dir, "timeseries.csv"))
    t = data["time_t0"]
    present = [(n, label) for n, label in TIMESERIES if n in data and np.isfinite(data[n]).any()]
    fig, axes = plt.subplots(len(present), 1, figsize=(7, 1.8 * len(present)), sharex=True, squeeze=False)
    for ax, (name, label) in zip(axes[:, 0], present):
        ax.plot(t, data[name], lw=0.7)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("time ($t_0$)")
    return save(fig, os.path.join(run_dir, "timeseries.png"))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Plot a dem2d run directory's profiles and time series.")
    parser.add_argument("run", help="a run directory")
    a = parser.parse_args(argv)
    if os.path.exists(os.path.join(a.run, "profiles.csv")):
        plot_profiles(a.run)
    if os.path.exists(os.path.join(a.run, "timeseries.csv")):
        plot_timeseries(a.run)


if __name__ == "__main__":
    main()
