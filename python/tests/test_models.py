"""dem2d.models equals the C++ (dem2d analyze's analysis.toml, written to 6 significant digits) on every
committed micro-rheometer and shear-cell point: Eq. 5, its exact form for both joins, R of both
theories, ell(Y) -- from the measured Y and H_b the same file gives, and the calibration's nu."""
from __future__ import annotations

import glob
import math
import os
import tomllib

import pytest

from dem2d import models


def analyses(root: str) -> list[str]:
    return sorted(glob.glob(os.path.join(root, "docs", "results", "**", "analysis.toml"), recursive=True))


def close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=2e-5, abs_tol=1e-12)


def test_models_equal_the_cpp_on_the_committed_points(root: str) -> None:
    checked = 0
    for path in analyses(root):
        with open(path, "rb") as f:
            a = tomllib.load(f)
        linear, measured, nu = a.get("linear_prediction", {}), a["measured"], a["nu"]
        if "ell_band_d" in linear:
            with open(os.path.join(os.path.dirname(path), "profile.toml"), "rb") as f:
                h_m = tomllib.load(f)["shear_cell"]["h_m"]
            y_b, y_m, h_b = measured["yield_bulk"], measured["yield_band"], measured["h_b_measured_d"]
            ell, ell_m = models.ell_of(nu, y_b), models.ell_of(nu, y_m)
            assert close(ell, linear["ell_bulk_d"]) and close(ell_m, linear["ell_band_d"]), path
            assert close(models.eq5(h_b, h_m, ell, ell_m), linear["shear_rate_ratio_eq5"]), path
            assert close(models.ratio_exact(h_b, h_m, ell, ell_m), linear["shear_rate_ratio_exact"]), path
            assert close(models.ratio_exact(h_b, h_m, ell, ell_m, y_b, y_m, fluidity=True),
                         linear["shear_rate_ratio_exact_fluidity"]), path
            assert close(models.r_fluidity(y_b, y_m), linear["R_fluidity"]), path
            assert close(models.r_gradient_expansion(), linear["R_gradient_expansion"]), path
            checked += 1
        elif "ell_d" in linear:
            assert close(models.ell_of(nu, measured["yield_bulk"]), linear["ell_d"]), path
            checked += 1
    assert checked >= 40, f"only {checked} committed analyses with linear predictions"


def test_mu_of_i_limits() -> None:
    assert models.mu_of_i(1e-12, 0.26, 0.7, 0.3) == pytest.approx(0.26, abs=1e-9)
    assert models.mu_of_i(1e12, 0.26, 0.7, 0.3) == pytest.approx(0.7, abs=1e-9)
    assert models.mu_of_i(0.3, 0.26, 0.7, 0.3) == pytest.approx(0.48)
