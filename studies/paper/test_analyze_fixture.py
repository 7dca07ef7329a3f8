"""The built `dem2d analyze` on small committed fixture runs (docs/results/microrheometer, a
micro-rheometer at Y_m = -0.5, and docs/results/shear_cell_Yb0.9) with a fixed calibration, against
the package's own implementations: Eq. 5 and its exact form (dem2d.models), the band and side fits of
R and gammadot_m (studies.paper.paper_figures.side_fits, numpy least squares), and the sinh fit of ell
(scipy). A regression of the C++ analysis fails here, not only in the committed numbers."""
from __future__ import annotations

import math
import os
import shutil
import subprocess
import tomllib
from typing import Any

import numpy as np
import pytest

from dem2d import models
from studies.paper import paper_figures
from dem2d.runs import read_csv_lists

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CALIBRATION = ["--mu-c", "0.262", "--mu-2", "0.7", "--i0", "0.3", "--nu", "4.8"]


@pytest.fixture(scope="module")
def analysed(tmp_path_factory: pytest.TempPathFactory) -> str:
    binary = os.environ.get("DEM2D_BINARY")
    if not binary or not os.path.exists(binary):
        pytest.skip("DEM2D_BINARY (the built dem2d) is not set: run through ctest")
    work = str(tmp_path_factory.mktemp("analyze"))
    for run in ("microrheometer", "shear_cell_Yb0.9"):
        shutil.copytree(os.path.join(ROOT, "docs", "results", run), os.path.join(work, run))
    subprocess.run([binary, "analyze", os.path.join(work, "microrheometer"), os.path.join(work, "shear_cell_Yb0.9"),
                    *CALIBRATION, "--no-plots", "--quiet", "--out", os.path.join(work, "analysis")], check=True)
    return work


def load(path: str) -> dict[str, Any]:
    with open(path, "rb") as f:
        return tomllib.load(f)


def test_the_band_and_its_models(analysed: str) -> None:
    d = os.path.join(analysed, "microrheometer")
    a = load(os.path.join(d, "analysis.toml"))
    m, lin = a["measured"], a["linear_prediction"]
    cell = load(os.path.join(d, "profile.toml"))["shear_cell"]
    assert a["nu"] == 4.8 and a["mu_c"] == 0.262
    y_b, y_m = m["yield_bulk"], m["yield_band"]
    ell, ell_m = models.ell_of(4.8, y_b), models.ell_of(4.8, y_m)
    assert lin["ell_bulk_d"] == pytest.approx(ell, rel=2e-5)  # 6 significant digits, and Y_b through them
    assert lin["shear_rate_ratio_eq5"] == pytest.approx(models.eq5(m["h_b_measured_d"], cell["h_m"], ell, ell_m), rel=2e-5)
    assert lin["shear_rate_ratio_exact"] == pytest.approx(models.ratio_exact(m["h_b_measured_d"], cell["h_m"], ell, ell_m),
                                                          rel=2e-5)
    point = {"profiles": read_csv_lists(os.path.join(d, "profiles.csv")), "analysis": a, "cell": cell}
    fits = paper_figures.side_fits(point)
    # the same weighted least squares written twice (C++ LinearCombinationFit, numpy lstsq): 1e-3, as the
    # inputs (ell, the bulk boundaries) pass through analysis.toml's 6 significant digits
    assert fits["gammadot_m"] == pytest.approx(m["gammadot_m_per_t0"], rel=1e-3)
    assert fits["R_top"] == pytest.approx(m["R_top"], rel=1e-3)
    assert fits["R_bottom"] == pytest.approx(m["R_bottom"], rel=1e-3)
    assert m["gammadot_m_per_t0"] < 0  # Y_m < 0: the band is sheared against the bulk


def test_the_bulk_relaxation_length(analysed: str) -> None:
    from scipy.optimize import curve_fit
    d = os.path.join(analysed, "shear_cell_Yb0.9")
    a = load(os.path.join(d, "analysis.toml"))["measured"]
    p = read_csv_lists(os.path.join(d, "profiles.csv"))
    assert p is not None
    z, u, e = (np.array(p[k]) for k in ("z_d", "ux_d_per_t0", "ux_d_per_t0_err"))
    window = a["ell_fit_window_d"]
    keep = (np.abs(z) <= window) & np.isfinite(u)

    def model(x: Any, u0: float, amp: float, z0: float, ell: float) -> Any:
        return u0 + amp * np.sinh((x - z0) / ell)

    start = (0.0, float(u[keep][-1]) / math.sinh(window / 6.0), 0.0, 6.0)
    popt, pcov = curve_fit(model, z[keep], u[keep], p0=start, sigma=e[keep], absolute_sigma=True, maxfev=20000)
    # two minimisers of one weighted least squares: the same minimum to well inside its error
    assert popt[3] == pytest.approx(a["ell_d"], rel=1e-4)
    assert abs(popt[3] - a["ell_d"]) < 0.01 * a["ell_d_err"]
