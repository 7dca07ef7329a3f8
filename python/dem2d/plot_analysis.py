"""Plots of `dem2d analyze`: calibration.png in its output directory (mu(I), phi(I), ell(Y),
chi(kappa) with the fitted curves), and analysis.png of a cell (measured u_x, |gammadot| and Y
against the non-local model and, for a micro-rheometer, the linear predictions).

usage: /usr/bin/python3 -m dem2d.plot_analysis calibration OUT_DIR | run RUN_DIR
"""
from __future__ import annotations

import argparse
import os

import numpy as np

from .plotting import plt, save
from .runs import Array, read_csv_columns


def _optional(path: str) -> dict[str, Array] | None:
    return read_csv_columns(path) if os.path.exists(path) else None


def plot_calibration(out_dir: str) -> str:
    points = _optional(os.path.join(out_dir, "mu_phi_points.csv"))
    model = _optional(os.path.join(out_dir, "mu_phi_model.csv"))
    ells = _optional(os.path.join(out_dir, "ell_points.csv"))
    ell_model = _optional(os.path.join(out_dir, "ell_model.csv"))
    fig, ax = plt.subplots(1, 4, figsize=(16, 4))
    if points:
        ax[0].errorbar(points["I"], points["mu"], yerr=points["mu_err"], fmt="o", label="Lees-Edwards")
        ax[1].errorbar(points["I"], points["phi"], yerr=points["phi_err"], fmt="o")
    if model:
        ax[0].plot(model["I"], model["mu_model"], "-", label="fit")
        ax[1].plot(model["I"], model["phi_model"], "-")
    for a, label in ((ax[0], r"$\mu = \tau / P$"), (ax[1], r"$\phi$")):
        a.set_xscale("log")
        a.set_xlabel("$I$")
        a.set_ylabel(label)
    ax[0].legend()
    if ells:
        ax[2].errorbar(ells["Y_b"], ells["ell_d"], xerr=ells["Y_b_err"], yerr=ells["ell_d_err"], fmt="o", label="shear cells")
        ax[3].errorbar(ells["kappa"], ells["chi"], xerr=ells["kappa_err"], yerr=ells["chi_err"], fmt="o")
    if ell_model:
        ax[2].plot(ell_model["Y"], ell_model["ell_nu_law_d"], "-", label=r"$\sqrt{\nu/(1-Y)}$")
        ax[2].plot(ell_model["Y"], ell_model["ell_near_yield_fit_d"], "--", label="near-yield fit")
        kappa_max = 1.5 * float(np.nanmax(ells["kappa"])) if ells else 1.0
        ell = ell_model["ell_nu_law_d"]
        ok = np.isfinite(ell) & (ell > 0)
        kappa = 1 / ell[ok] ** 2
        keep = kappa <= kappa_max
        ax[3].plot(kappa[keep], (1 - ell_model["Y"][ok])[keep], "-", label=r"$\nu \kappa$")
    ax[2].set_xlabel(r"$Y_b$")
    ax[2].set_ylabel(r"$\ell$ ($d$)")
    ax[2].legend()
    ax[3].set_xlabel(r"$\kappa = d^2/\ell^2$")
    ax[3].set_ylabel(r"$\chi = 1 - |Y_b|$")
    return save(fig, os.path.join(out_dir, "calibration.png"))


def plot_run(run_dir: str) -> str:
    data = read_csv_columns(os.path.join(run_dir, "profiles.csv"))
    model = _optional(os.path.join(run_dir, "model_profiles.csv"))
    fig, ax = plt.subplots(1, 3, figsize=(12, 4.5), sharey=True)
    z = data["z_d"]
    ax[0].errorbar(data["ux_d_per_t0"], z, xerr=data["ux_d_per_t0_err"], fmt=".", label="DEM")
    ax[1].plot(np.abs(data["gammadot_per_t0"]), z, ".", label="DEM")
    ax[2].plot(data["Y"], z, ".", label="DEM (profile $\\mu_c$)")
    if model:
        ax[0].plot(model["ux_model_d_per_t0"], model["z_d"], "-", label="non-local model")
        ax[1].plot(np.abs(model["gammadot_model_per_t0"]), model["z_d"], "-", label="non-local model")
        if np.isfinite(model["gammadot_linear_ge_per_t0"]).any():
            ax[1].plot(np.abs(model["gammadot_linear_ge_per_t0"]), model["z_d"], "--", label="linear, gradient expansion")
            ax[1].plot(np.abs(model["gammadot_linear_fluidity_per_t0"]), model["z_d"], ":", label="linear, fluidity")
        ax[2].plot(model["Y_input"], model["z_d"], "-", label="model input (fitted $\\mu_c$)")
    ax[0].set_xlabel("$u_x$ ($d/t_0$)")
    ax[0].set_ylabel("$z$ ($d$, from the middle)")
    ax[1].set_xscale("log")
    ax[1].set_xlabel(r"$|\dot\gamma|$ ($1/t_0$)")
    ax[2].set_xlabel("$Y$")
    for a in ax:
        a.legend(fontsize=7)
    return save(fig, os.path.join(run_dir, "analysis.png"))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Plot what dem2d analyze wrote.")
    parser.add_argument("what", choices=["calibration", "run"])
    parser.add_argument("directory", help="analyze's output directory (calibration) or a cell's run directory (run)")
    a = parser.parse_args(argv)
    (plot_calibration if a.what == "calibration" else plot_run)(a.directory)


if __name__ == "__main__":
    main()
