"""mu_c from three fit forms: exact synthetic points are recovered, the systematic is half the range,
the protocol's f = 0 rule, and form (a) equals dem2d analyze's mu_c on the committed calibration."""
from __future__ import annotations

import math
import os

import numpy as np
import pytest

from studies.paper.mu_c_forms import FormFit, Point, fit_form, form_a, load_points, settle

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")
I_GRID = [0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001, 5e-4, 2e-4]


def synthetic(mu_c: float = 0.26, mu_2: float = 0.7, i_0: float = 0.3) -> list[Point]:
    return [Point(f"p{k}", 0.4, i, float(form_a(i, mu_c, mu_2, i_0)), 1e-3, True) for k, i in enumerate(I_GRID)]


def test_form_a_recovers_exact_points_and_the_others_differ() -> None:
    points = synthetic()
    a = fit_form("a", points)
    assert a is not None and abs(a.mu_c - 0.26) < 1e-6 and a.chi2_per_dof < 1e-6
    assert abs(a.params["I_0"] - 0.3) < 1e-4
    # the linear form on I <= 0.005 sees the curvature of (a): its intercept is off by a known amount
    c = fit_form("c", points)
    assert c is not None and c.points == 5
    i = np.array(I_GRID[4:])
    mu = np.array([p.mu for p in points[4:]])
    slope, intercept = np.polyfit(i, mu, 1)  # equal weights, as the synthetic errors are equal
    assert abs(c.mu_c - intercept) < 1e-9


def test_points_left_out_are_not_fitted() -> None:
    points = synthetic()
    points[0] = Point("bad", 0.4, 0.1, 5.0, 1e-3, False, "pressure not settled")
    a = fit_form("a", points)
    assert a is not None and a.points == 8 and abs(a.mu_c - 0.26) < 1e-6


def test_the_convention_and_its_systematic() -> None:
    fits = {"a": FormFit("a", 0.262, 0.001, 1.0, 9), "b": FormFit("b", 0.258, 0.002, 1.0, 9),
            "c": FormFit("c", 0.260, 0.002, 1.0, 4)}
    s = settle(fits, frictionless=False)
    assert s["form"] == "a" and s["mu_c"] == 0.262
    assert math.isclose(s["systematic"], 0.002)
    assert math.isclose(s["total_err"], math.hypot(0.001, 0.002))
    # f = 0: the smallest chi2/dof <= 2, else (b)
    fits["c"].chi2_per_dof, fits["a"].chi2_per_dof, fits["b"].chi2_per_dof = 0.5, 3.0, 1.5
    assert settle(fits, frictionless=True)["form"] == "c"
    for f in fits.values():
        f.chi2_per_dof = 5.0
    assert settle(fits, frictionless=True)["form"] == "b"


def test_form_a_equals_dem2d_analyze_on_the_committed_calibration() -> None:
    campaign = os.path.join(ROOT, "docs", "results", "campaigns", "calibration")
    if not os.path.isdir(campaign):
        pytest.skip("no committed calibration")
    points = [p for p in load_points(campaign) if p.friction == 0.4]
    a = fit_form("a", points)
    assert a is not None
    # analysis_f0.4/calibration.toml: mu_c = 0.262425 +- 0.00139 (its error chi2-scaled as here)
    assert abs(a.mu_c - 0.262425) < 2e-6
    assert abs(a.mu_c_err - 0.00139) < 1e-5


def test_the_ell_divergence_is_recovered_and_a_flat_ell_is_not_called_a_divergence() -> None:
    from studies.paper.mu_c_forms import EllPoint, ell_law, fit_ell_divergence
    xs = [0.13, 0.18, 0.21, 0.23, 0.245, 0.25]
    cells = [EllPoint(f"c{k}", 0.4, x, float(ell_law(x, 1.5, 0.262, 0.5)), 0.05) for k, x in enumerate(xs)]
    fit = fit_ell_divergence(cells)
    assert fit is not None and not fit["at_bound"]
    assert abs(fit["mu_ell"] - 0.262) < 1e-4 and abs(fit["n"] - 0.5) < 1e-3
    flat = [EllPoint(f"c{k}", 0.4, x, 6.5, 0.5) for k, x in enumerate(xs)]
    flat_fit = fit_ell_divergence(flat)
    assert flat_fit is None or flat_fit["at_bound"] or flat_fit["n"] < 0.05
