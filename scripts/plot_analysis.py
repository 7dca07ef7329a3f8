#!/usr/bin/python3
"""Plots of `dem2d analyze`: `plot_analysis.py calibration OUT_DIR` draws calibration.png (mu(I),
phi(I), ell(Y), chi(kappa) with the fitted curves); `plot_analysis.py run RUN_DIR` draws
analysis.png (measured u_x, |gammadot| and Y against the non-local model and, for a
micro-rheometer, the linear predictions). Uses Debian's numpy and matplotlib."""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from dem2d_csv import read_csv  # noqa: E402


def plot_calibration(out_dir):
    points = read_csv(os.path.join(out_dir, "mu_phi_points.csv"), missing_ok=True)
    model = read_csv(os.path.join(out_dir, "mu_phi_model.csv"), missing_ok=True)
    ells = read_csv(os.path.join(out_dir, "ell_points.csv"), missing_ok=True)
    ell_model = read_csv(os.path.join(out_dir, "ell_model.csv"), missing_ok=True)
    fig, ax = plt.subplots(1, 4, figsize=(16, 4))
    if points:
        ax[0].errorbar(points["I"], points["mu"], yerr=points["mu_err"], fmt="o", label="Lees-Edwards")
        ax[1].errorbar(points["I"], points["phi"], yerr=points["phi_err"], fmt="o")
    if model:
        ax[0].plot(model["I"], model["mu_model"], "-", label="fit")
        ax[1].plot(model["I"], model["phi_model"], "-")
    ax[0].set_xscale("log")
    ax[0].set_xlabel("$I$")
    ax[0].set_ylabel(r"$\mu = \tau / P$")
    ax[0].legend()
    ax[1].set_xscale("log")
    ax[1].set_xlabel("$I$")
    ax[1].set_ylabel(r"$\phi$")
    if ells:
        ax[2].errorbar(ells["Y_b"], ells["ell_d"], xerr=ells["Y_b_err"], yerr=ells["ell_d_err"], fmt="o", label="shear cells")
        ax[3].errorbar(ells["kappa"], ells["chi"], xerr=ells["kappa_err"], yerr=ells["chi_err"], fmt="o")
    if ell_model:
        ax[2].plot(ell_model["Y"], ell_model["ell_nu_law_d"], "-", label=r"$\sqrt{\nu/(1-Y)}$")
        ax[2].plot(ell_model["Y"], ell_model["ell_near_yield_fit_d"], "--", label="near-yield fit")
        kappa_max = 1.5 * max(ells["kappa"]) if ells else 1.0
        line = [(1 / e**2, 1 - y) for y, e in zip(ell_model["Y"], ell_model["ell_nu_law_d"])
                if e == e and e > 0 and 1 / e**2 <= kappa_max]
        ax[3].plot([p[0] for p in line], [p[1] for p in line], "-", label=r"$\nu \kappa$")
    ax[2].set_xlabel(r"$Y_b$")
    ax[2].set_ylabel(r"$\ell$ ($d$)")
    ax[2].legend()
    ax[3].set_xlabel(r"$\kappa = d^2/\ell^2$")
    ax[3].set_ylabel(r"$\chi = 1 - |Y_b|$")
    fig.tight_layout()
    fig.savefig(os.path.join(out_dir, "calibration.png"), dpi=110)


def plot_run(run_dir):
    data = read_csv(os.path.join(run_dir, "profiles.csv"))
    model = read_csv(os.path.join(run_dir, "model_profiles.csv"), missing_ok=True)
    fig, ax = plt.subplots(1, 3, figsize=(12, 4.5), sharey=True)
    z = data["z_d"]
    ax[0].errorbar(data["ux_d_per_t0"], z, xerr=data["ux_d_per_t0_err"], fmt=".", label="DEM")
    ax[1].plot([abs(g) for g in data["gammadot_per_t0"]], z, ".", label="DEM")
    ax[2].plot(data["Y"], z, ".", label="DEM (profile $\\mu_c$)")
    if model:
        ax[0].plot(model["ux_model_d_per_t0"], model["z_d"], "-", label="non-local model")
        ax[1].plot([abs(g) for g in model["gammadot_model_per_t0"]], model["z_d"], "-", label="non-local model")
        ge = [abs(g) for g in model["gammadot_linear_ge_per_t0"]]
        if any(g == g for g in ge):
            ax[1].plot(ge, model["z_d"], "--", label="linear, gradient expansion")
            ax[1].plot([abs(g) for g in model["gammadot_linear_fluidity_per_t0"]], model["z_d"], ":",
                       label="linear, fluidity")
        ax[2].plot(model["Y_input"], model["z_d"], "-", label="model input (fitted $\\mu_c$)")
    ax[0].set_xlabel("$u_x$ ($d/t_0$)")
    ax[0].set_ylabel("$z$ ($d$, from the middle)")
    ax[1].set_xscale("log")
    ax[1].set_xlabel(r"$|\dot\gamma|$ ($1/t_0$)")
    ax[2].set_xlabel("$Y$")
    for a in ax:
        a.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "analysis.png"), dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] not in ("calibration", "run"):
        sys.exit("usage: plot_analysis.py calibration OUT_DIR | run RUN_DIR")
    (plot_calibration if sys.argv[1] == "calibration" else plot_run)(sys.argv[2])
