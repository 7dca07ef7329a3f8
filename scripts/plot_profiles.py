#!/usr/bin/python3
"""Plots a dem2d run directory: profiles.png (velocity, shear rate, stresses, packing, Y, I
against z, with block error bars) and timeseries.png. Uses Debian's numpy and matplotlib."""
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from dem2d_csv import read_csv  # noqa: E402


def plot_profiles(run_dir):
    data = read_csv(os.path.join(run_dir, "profiles.csv"))
    z = data["z_d"]
    panels = [
        ("ux_d_per_t0", "$u_x$ ($d/t_0$)"),
        ("gammadot_per_t0", r"$\dot\gamma$ ($1/t_0$)"),
        ("P_Pw", "$P$, $\\tau$ ($P_w$)"),
        ("phi", r"$\phi$"),
        ("Y", r"$\mathcal{Y} = \tau/(\mu_c P)$"),
        ("I", "$I$"),
    ]
    fig, axes = plt.subplots(1, len(panels), figsize=(3.0 * len(panels), 4.5), sharey=True)
    for ax, (name, label) in zip(axes, panels):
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
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "profiles.png"), dpi=110)
    plt.close(fig)


def plot_timeseries(run_dir):
    data = read_csv(os.path.join(run_dir, "timeseries.csv"))
    t = data["time_t0"]
    series = [
        ("wall_normal_stress_Pw", "wall normal stress ($P_w$)"),
        ("wall_shear_stress_Pw", "wall shear stress ($P_w$)"),
        ("gap_d", "gap ($d$)"),
        ("kinetic_energy_per_grain_Pwd2", "kinetic energy / grain ($P_w d^2$)"),
        ("pressure_Pw", "pressure ($P_w$)"),
        ("shear_stress_box_Pw", "box shear stress ($P_w$)"),
    ]
    present = [(n, l) for n, l in series if n in data and any(not math.isnan(v) for v in data[n])]
    fig, axes = plt.subplots(len(present), 1, figsize=(7, 1.8 * len(present)), sharex=True)
    if len(present) == 1:
        axes = [axes]
    for ax, (name, label) in zip(axes, present):
        ax.plot(t, data[name], lw=0.7)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time ($t_0$)")
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "timeseries.png"), dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_profiles.py RUN_DIR")
    run_dir = sys.argv[1]
    if os.path.exists(os.path.join(run_dir, "profiles.csv")):
        plot_profiles(run_dir)
    if os.path.exists(os.path.join(run_dir, "timeseries.csv")):
        plot_timeseries(run_dir)


if __name__ == "__main__":
    main()
