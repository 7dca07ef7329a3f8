"""The quick start's table and figure, from a finished `dem2d sweep profiles/campaigns/quick.toml`
directory analysed by `dem2d analyze` (scripts/run-default.sh does both):

    /usr/bin/python3 -m dem2d.plot_quick CAMPAIGN_DIR

prints mu(I) and phi(I) (Lees-Edwards), ell(Y_b) (shear cells) and the micro-rheometer ladder
(gammadot_m measured against Eq. 5 with the calibrated ell(Y), no adjustable parameter), and
draws CAMPAIGN_DIR/quick.png: |gammadot_m| / gammadot_b against Y_m, measured and predicted."""
from __future__ import annotations

import argparse
import glob
import math
import os
import sys

from typing import Any

from . import models
from .runs import read_toml
from .plotting import DPI, plt



def load(path: str) -> dict[str, Any]:
    return read_toml(path)


def eq5(y_b: float, y_m: float, h_b: float, h_m: float, nu: float) -> float:
    """Eq. 5 of the paper with the calibrated ell(Y)."""
    return models.eq5(h_b, h_m, models.ell_of(nu, y_b), models.ell_of(nu, y_m))


def plot_quick(directory: str) -> None:
    calibration = load(os.path.join(directory, "analysis", "calibration.toml"))
    mu = calibration.get("mu_of_I", {})
    nu = calibration.get("chi_of_kappa", {}).get("nu")
    print("\n== Lees-Edwards: mu(I) and phi(I) (reduced) ==")
    print(f"{'I':>8} {'mu':>16} {'phi':>18}")
    for run in sorted(glob.glob(os.path.join(directory, "mu_of_I", "*", "summary.toml"))):
        s = load(run)
        print(f"{s['inertial_number']:8.3g} {s['mu']:8.4f} +- {s['mu_err']:.4f} {s['packing_fraction']:9.4f} +- "
              f"{s['packing_fraction_err']:.4f}")
    if mu:
        print(f"fit mu(I) = mu_c + (mu_2 - mu_c) / (1 + I_0 / I): mu_c = {mu['mu_c']:.3f} +- {mu['mu_c_err']:.3f}, "
              f"mu_2 = {mu['mu_2']:.3f}, I_0 = {mu['I_0']:.3g}")
    print("\n== Shear cells: relaxation length ell(Y_b) ==")
    for run in sorted(glob.glob(os.path.join(directory, "ell_of_Y", "*", "analysis.toml"))):
        a = load(run)["measured"]
        if "ell_d" in a:
            print(f"Y_b = {a['yield_bulk']:.3f}: ell = {a['ell_d']:.2f} +- {a['ell_d_err']:.2f} d")
    if nu is not None:
        print(f"nu = {nu:.2f} (chi(kappa) = nu kappa, from these cells; the paper quotes ~8)")
    points = []
    for run in sorted(glob.glob(os.path.join(directory, "ladder", "*", "analysis.toml"))):
        a = load(run)
        m = a["measured"]
        steady = bool(load(os.path.join(os.path.dirname(run), "summary.toml")).get("steady_state", False))
        points.append((m["yield_band"], m["yield_bulk"], m["gammadot_m_per_t0"], m["gammadot_m_per_t0_err"],
                       m["gammadot_b_per_t0"], m["h_b_measured_d"],
                       a.get("linear_prediction", {}).get("shear_rate_ratio_eq5"), steady))
    points.sort()
    print("\n== Micro-rheometer ladder: the band's shear rate against Eq. 5 (no adjustable parameter) ==")
    print(f"{'Y_m':>7} {'Y_b':>6} {'gammadot_m (1/t0)':>24} {'|gdm|/gdb measured':>20} {'Eq. 5':>8}  steady")
    for y_m, y_b, g_m, g_err, g_b, h_b, ratio, steady in points:
        predicted = f"{1 / ratio:8.3g}" if ratio else "     n/a"
        resolved = "" if abs(g_m) > 2 * g_err else "  (not resolved: within 2 errors of 0)"
        print(f"{y_m:7.3f} {y_b:6.3f} {g_m:12.3g} +- {g_err:8.2g} {abs(g_m) / g_b:20.3g} {predicted}  "
              f"{'yes' if steady else 'no'}{resolved}")
    if not points:
        return
    hm = load(glob.glob(os.path.join(directory, "ladder", "*", "profile.toml"))[0])["shear_cell"]["h_m"]
    fig, ax = plt.subplots(figsize=(6, 4.2))
    # a rate within 2 errors of zero is drawn as its upper bound |g| + 2 s (an arrow down), an
    # unsteady point (summary steady_state = false) with an open marker
    for is_resolved in (True, False):
        for is_steady in (True, False):
            chosen = [p for p in points if (abs(p[2]) > 2 * p[3]) == is_resolved and p[7] == is_steady]
            if not chosen:
                continue
            label = ("DEM, this campaign" + ("" if is_resolved else ": upper bound (|g| + 2 errors)")
                     + ("" if is_steady else ", not steady"))
            face = "C0" if is_steady else "white"
            if is_resolved:
                ax.errorbar([p[0] for p in chosen], [abs(p[2]) / p[4] for p in chosen],
                            yerr=[p[3] / p[4] for p in chosen], fmt="o", color="C0", mfc=face, label=label)
            else:
                ax.plot([p[0] for p in chosen], [(abs(p[2]) + 2 * p[3]) / p[4] for p in chosen], "v", color="C0",
                        mfc=face, label=label)
    if nu is not None:
        y_b, h_b = sum(p[1] for p in points) / len(points), sum(p[5] for p in points) / len(points)
        ys = [-0.95 + 1.9 * k / 200 for k in range(201)]
        ax.plot(ys, [1 / eq5(y_b, y, h_b, hm, nu) for y in ys], "-", color="C1",
                label=f"Eq. 5, $\\nu$ = {nu:.2f}, $Y_b$ = {y_b:.2f}, $H_b$ = {h_b:.1f} d")
    ax.set_yscale("log")
    ax.set_xlabel(r"$Y_m$ (band yield parameter, reduced)")
    ax.set_ylabel(r"$|\dot\gamma_m| / \dot\gamma_b$")
    ax.set_title("micro-rheometer ladder (the quick campaign's short runs)")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(directory, "quick.png"), dpi=DPI)
    print(f"\nfigure: {os.path.join(directory, 'quick.png')}")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="The quick campaign's table and plot.")
    parser.add_argument("directory", nargs="?", default="runs/quick", help="the quick campaign's directory")
    plot_quick(parser.parse_args(argv).directory)


if __name__ == "__main__":
    main()
