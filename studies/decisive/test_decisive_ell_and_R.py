"""Properties 1 and 8 of the decisive campaign: the exponent of ell(Y_b), the model comparison and
section 5's tests on R, on synthetic conditions whose answer is known."""
from __future__ import annotations

import math

import pytest

from dem2d import models
from studies.decisive.decisive_ell_and_R import exponent, property1, property8

MU_CS = (0.26145, 0.2627, 0.26395)
NUS = (4.55, 4.83, 5.11)


def condition(y_b: float, y_m: float, **values: float) -> dict[str, object]:
    row: dict[str, object] = {"group": "Yb_Ym", "Y_b": y_b, "Y_m": y_m, "Delta": 5.0, "line_width": 1.0, "n_c": 20.0,
                              "decided": True, "accepted": 4, "Y_b_measured": y_b, "Y_m_measured": y_m,
                              "mu_c_run": MU_CS[1], "ell_d": math.nan, "ell_d_se": math.nan,
                              "R_outer_over_inner": math.nan, "R_outer_over_inner_se": math.nan,
                              "R_inner_over_outer": math.nan, "R_inner_over_outer_se": math.nan,
                              "phi_jump": 0.0, "phi_jump_se": 0.001}
    row.update(values)
    return row


def test_exponent_recovers_a_power_law_and_its_error() -> None:
    ys = [0.8, 0.9, 0.95]
    ell = [2.0 * (1 - y) ** -0.5 for y in ys]
    n, err, chi2 = exponent(ys, ell, [0.01 * e for e in ell])
    assert n == pytest.approx(0.5, abs=1e-12)  # exact data: the power itself
    assert chi2 == pytest.approx(0.0, abs=1e-20)
    # two points at 1 % each: the error of a slope between ln(0.2) and ln(0.05), 0.01 sqrt(2) / ln 4
    n2, err2, _ = exponent([0.8, 0.95], ell[::2], [0.01 * e for e in ell[::2]])
    assert err2 == pytest.approx(0.01 * math.sqrt(2) / math.log(4), rel=1e-9)


def test_property1_the_calibrated_law_is_reproduced_and_a_slower_divergence_is_not() -> None:
    law = [condition(y, y, ell_d=models.ell_of(NUS[1], y), ell_d_se=0.05) for y in (0.8, 0.9, 0.95)]
    lines = property1(law, MU_CS, NUS)
    assert any("divergence reproduced" in line and "n = 0.500" in line for line in lines)
    slow = [condition(y, y, ell_d=3.0 * (1 - y) ** -0.34, ell_d_se=0.05) for y in (0.8, 0.95)]
    lines = property1(slow, MU_CS, NUS)
    assert any("divergence not reproduced" in line and "n = 0.340" in line for line in lines)


def test_property1_waits_for_two_conditions() -> None:
    lines = property1([condition(0.9, 0.9, ell_d=7.0, ell_d_se=0.1)], MU_CS, NUS)
    assert any("exponent: **undecided**" in line for line in lines)
    assert property1([condition(0.9, -0.5)], MU_CS, NUS) == ["- **undecided**: no Y_m = Y_b condition decided yet"]


def test_property8_tests_both_theories_and_treats_y_m_equal_y_b_as_a_control() -> None:
    rows = [condition(0.9, -0.5, R_outer_over_inner=1.05, R_outer_over_inner_se=0.1),
            condition(0.8, -0.5, R_outer_over_inner=1.6, R_outer_over_inner_se=0.1),
            condition(0.9, 0.6, R_outer_over_inner=1.5, R_outer_over_inner_se=0.1),
            condition(0.95, 0.95, R_outer_over_inner=1.06, R_outer_over_inner_se=0.01)]
    text = "\n".join(property8(rows))
    assert "Y_b = 0.9, Y_m = -0.5: R (outer/inner) = 1.05" in text and "**R = 1 reproduced" in text
    # at (0.8, -0.5) the fluidity theory's 1.6 holds and R = 1 does not
    line = next(line for line in property8(rows) if "Y_b = 0.8, Y_m = -0.5" in line)
    assert "R = 1 not reproduced" in line and "1.60 reproduced" in line
    line = next(line for line in property8(rows) if "Y_m = 0.6" in line)
    assert "R > 1 established" in line
    line = next(line for line in property8(rows) if "Y_m = 0.95" in line)
    assert "control" in line and "R = 1 fails (+6.0 s.e.)" in line and "reproduced" not in line
    # with its ell, a control is compared with a sinh profile's own R over the two windows
    rows[3]["ell_d"] = 8.07
    line = next(line for line in property8(rows) if "Y_m = 0.95" in line)
    assert "a sinh profile with this condition's ell" in line and "gives 1.12" in line


def test_a_sinh_profiles_edge_slopes_differ_by_the_referees_numbers() -> None:
    from studies.decisive.decisive_ell_and_R import sinh_slope_ratio

    # least-squares slopes of sinh(z / ell) over [3, 5] d and |z| < 2 d (section 3's windows at H_m = 2.5)
    assert sinh_slope_ratio(5.07) == pytest.approx(1.312, abs=2e-3)
    assert sinh_slope_ratio(8.07) == pytest.approx(1.120, abs=2e-3)
    assert sinh_slope_ratio(1e6) == pytest.approx(1.0, abs=1e-6)  # a straight line: no offset


def test_property8_skips_undecided_conditions() -> None:
    rows = [condition(0.9, -0.5, R_outer_over_inner=3.0, R_outer_over_inner_se=0.1, decided=False)]
    assert property8(rows) == ["- **undecided**: no condition of section 2.1 decided yet"]


def test_sinh_fit_recovers_ell_of_a_synthetic_profile() -> None:
    import numpy as np

    from studies.decisive.decisive_ell_and_R import sinh_fit_ell

    z = np.arange(-21.25, 21.5, 0.5)
    u = 0.01 + 0.02 * np.sinh((z - 0.3) / 7.5)
    assert sinh_fit_ell(z, u, np.full_like(z, 1e-4), 20.5) == pytest.approx(7.5, rel=1e-6)
    assert sinh_fit_ell(z, u, np.full_like(z, 1e-4), 13.0) == pytest.approx(7.5, rel=1e-6)  # a sinh: any window
    assert math.isnan(sinh_fit_ell(z, u, np.full_like(z, 1e-4), 1.0))  # fewer than 6 slabs


def test_the_python_sinh_fit_equals_the_runs_ell_at_the_estimators_window() -> None:
    # an independent implementation (scipy) of analysis/profile_fits.cpp's fit on every committed
    # Y_m = Y_b run; 1e-4: ell_d is written to 6 digits and the two minimizers stop at different points
    import glob
    import os

    from studies.decisive.decisive_ell_and_R import sinh_fit_ell
    from dem2d.runs import read_run

    root = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "results", "campaigns", "decisive")
    runs = [read_run(d) for d in sorted(glob.glob(os.path.join(root, "Yb_Ym_s*", "*_seed*")))]
    runs = [r for r in runs if "ell_d" in r.summary]
    if not runs:
        pytest.skip("no committed Y_m = Y_b run")
    for r in runs:
        p = r.profiles
        ell = sinh_fit_ell(p.z, p["ux_d_per_t0"], p["ux_d_per_t0_err"], r.summary["ell_fit_window_d"])
        assert ell == pytest.approx(r.summary["ell_d"], rel=1e-4), r.directory
