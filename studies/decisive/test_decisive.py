"""The decisive campaign's protocol arithmetic: acceptance, conditions across seed groups, the
realization error, Eq. 5's band and the unresolved band rate as a limit."""
from __future__ import annotations

import math
import os
from typing import Any

import pytest

from dem2d import models
from studies.decisive import decisive
from studies.decisive.decisive import Condition, acceptance, condition_of, condition_row, eq5_band, mean_se
from dem2d.runs import Run


def cell(seed: int, **summary: object) -> Run:
    base = {"status": "completed", "yield_bulk_measured": 0.902, "yield_bulk_target": 0.9,
            "yield_band_measured": -0.495, "yield_band_target": -0.5, "steady_state": True,
            "wall_normal_stress_Pw": 1.0001, "wall_normal_stress_Pw_err": 0.0001, "mu_c": 0.2624}
    base.update(summary)
    profile = {"scene": {"type": "microrheometer", "pressure": 1.0}, "numerics": {"seed": seed, "n_c": 20.0},
               "contact": {"friction": 0.4},
               "shear_cell": {"yield_bulk": 0.9, "yield_band": -0.5, "layer_thickness": 5.0, "line_width": 1.0,
                              "h_b": 19.0, "h_m": 2.5}}
    return Run(f"run{seed}", profile, base)


def test_acceptance_names_the_failed_criterion() -> None:
    assert acceptance(cell(1)) == (True, "")
    assert "Y_m" in acceptance(cell(1, yield_band_measured=-0.485))[1]
    assert "steady" in acceptance(cell(1, steady_state=False))[1]
    assert "wall normal stress" in acceptance(cell(1, wall_normal_stress_Pw=1.0003))[1]  # 3 errors off
    assert "status" in acceptance(cell(1, status="checkpointed"))[1]


def test_seed_groups_of_one_condition_merge() -> None:
    assert condition_of("Yb_Ym_s12", cell(1)) == condition_of("Yb_Ym_s34", cell(3))
    assert condition_of("Yb_Ym_s12", cell(1)) != condition_of("layers", cell(1))


def test_mean_and_standard_error_across_realizations() -> None:
    mean, se = mean_se([1.0, 2.0, 3.0, math.nan])
    assert mean == 2.0 and se == pytest.approx(1 / math.sqrt(3))
    assert math.isnan(mean_se([1.0])[1])


def test_eq5_band_brackets_the_central_nu_and_rescales_y() -> None:
    low, mid, high = eq5_band(0.9, -0.5, 19.0, 2.5, mu_c_run=0.2627, mu_c=0.2627, nus=(4.5, 4.8, 5.1))
    assert low < mid < high
    assert mid == pytest.approx(models.eq5(19.0, 2.5, models.ell_of(4.8, 0.9), models.ell_of(4.8, -0.5)))
    # the same set point measured with a larger mu_c is a larger Y once re-expressed: a longer ell, a smaller r
    assert eq5_band(0.9, -0.5, 19.0, 2.5, mu_c_run=0.27, mu_c=0.2627, nus=(4.8,) * 3)[1] < mid


def rows_of(rates: list[float]) -> dict[str, Any]:
    c = Condition(("Yb_Ym", 0.9, -0.5, 5.0, 1.0, 20.0, 0.4))
    for k, g in enumerate(rates):
        c.runs.append({"accepted": True, "gammadot_m": g, "gammadot_m_err": 1e-5, "gammadot_b_Y1": 0.03,
                       "gammadot_b_edge": 0.01, "h_b_uniform": 17.0,
                       "R_outer_over_inner": 1.0, "R_inner_over_outer": 1.0, "phi_band": 0.83,
                       "phi_beside_band": 0.82, "phi_jump": 0.01, "phi_middle": 0.82, "Z_band": 3.5, "sliding_fraction_band": 0.1,
                       "band_layering": 0.1, "ell_d": math.nan, "ell_d_err": math.nan,
                       "R_outer_over_inner_err": 0.1, **{decisive.window_key(w): math.nan for w in decisive.WINDOW_SCAN},
                       "Y_b_measured": 0.9, "Y_m_measured": -0.5,
                       "mu_c_run": 0.2627})
    return condition_row(c, 19.0, 2.5)


def test_a_resolved_condition_has_a_ratio_and_an_unresolved_one_a_lower_limit() -> None:
    resolved = rows_of([-3e-4, -2.5e-4, -3.5e-4])
    assert resolved["decided"] and resolved["resolved"]
    assert resolved["ratio"] == pytest.approx(0.03 / 3e-4)
    unresolved = rows_of([-3e-4, 2e-4, 1e-4])  # the mean is within 2 s.e. of zero
    assert not unresolved["resolved"] and math.isnan(unresolved["ratio"])
    mean, se = mean_se([-3e-4, 2e-4, 1e-4])
    assert unresolved["ratio_lower_limit"] == pytest.approx(0.03 / (abs(mean) + 2 * se))
    assert not rows_of([-3e-4, -2.5e-4])["decided"]  # two realizations decide nothing


def test_the_aging_figure_reads_each_runs_blocks(tmp_path: "os.PathLike[str]") -> None:


    from studies.decisive.decisive import plot_aging, read_blocks
    run = os.path.join(tmp_path, "aging", "yield_band-0.5")
    os.makedirs(run)
    with open(os.path.join(run, "blocks.csv"), "w") as f:
        f.write("# per-block estimators\nblock,t_start_t0,t_end_t0,phi_band,gammadot_m_core_per_t0,Z_band,sliding_fraction_band\n")
        f.write("0,0,500,0.835,-7e-4,2.7,0.08\n1,500,1000,0.836,-2e-4,2.85,0.07\n")
    blocks = read_blocks(os.path.join(run, "blocks.csv"))
    assert blocks["gammadot_m_core_per_t0"] == [-7e-4, -2e-4]
    out = plot_aging(str(tmp_path), os.path.join(tmp_path, "aging.png"))
    assert out is not None and os.path.getsize(out) > 0
    assert plot_aging(os.path.join(tmp_path, "nothing"), os.path.join(tmp_path, "x.png")) is None


def test_cpu_time_is_summed_per_group_and_in_all() -> None:
    runs = [{"run": "Yb_Ym_s12/a", "cpu_time_s": 1800.0}, {"run": "Yb_Ym_s34/b", "cpu_time_s": 3600.0},
            {"run": "Yb_Ym_s12/c", "cpu_time_s": 1800.0}, {"run": "aging/d", "cpu_time_s": math.nan}]
    table = dict(decisive.cpu_time_by_group(runs))
    assert table["Yb_Ym_s12"] == [1800.0, 1800.0]
    assert table["Yb_Ym_s34"] == [3600.0]
    assert "aging" not in table  # no recorded time: not counted as zero
    assert sum(table["all"]) == 7200.0


def series_row(y_b: float, ratio: float, eq5: float, rel_err: float = 0.05) -> dict[str, object]:
    # a decided, resolved condition of section 2.1 at Y_m = -0.5 with Eq. 5's nu band at +-5 %
    return {"group": "Yb_Ym", "Y_b": y_b, "Y_m": -0.5, "Delta": 5.0, "line_width": 1.0, "n_c": 20.0,
            "decided": True, "resolved": True, "ratio": ratio, "ratio_rel_err": rel_err,
            "eq5": eq5, "eq5_low": 0.95 * eq5, "eq5_high": 1.05 * eq5, "eq5_first_nu": 1.05 * eq5, "eq5_last_nu": 0.95 * eq5}


EQ5 = {0.8: 68.0, 0.9: 26.0, 0.95: 15.0}  # PROTOCOL.md section 5's r at Y_m = -0.5


def verdict(rows: list[dict[str, object]]) -> str:
    return next(line for line in decisive.property7(rows) if line.startswith("- Y_m = -0.5: ln r(0.80)"))


def test_property7_agreement_within_errors_is_reproduction() -> None:
    rows = [series_row(y, 1.03 * r, r) for y, r in EQ5.items()]
    assert "reproduced with no adjustable parameter" in verdict(rows)


def test_property7_a_common_factor_is_an_amplitude_gap_not_agreement() -> None:
    rows = [series_row(y, 6.5 * r, r) for y, r in EQ5.items()]
    line = verdict(rows)
    assert "amplitude gap" in line and "6.5 x Eq. 5" in line and "systematic gap" in line


def test_property7_a_flat_ratio_does_not_reproduce_the_dependence() -> None:
    rows = [series_row(y, 150.0, r) for y, r in EQ5.items()]  # no fall with Y_b where Eq. 5 falls 4.5x
    assert "not reproduced" in verdict(rows)


def test_property7_waits_for_both_ends() -> None:
    rows = [series_row(0.9, 150.0, 26.0)]
    assert any("Y_m = -0.5: **undecided**" in line for line in decisive.property7(rows))


def test_cpu_time_of_a_resumed_run_counts_all_its_steps() -> None:
    # 1000 grains x 1e6 steps at 50 ns: 50 s. A run whose wall_time_s covers only its resumed session
    # (10 s) is counted at its rate times all its steps; a complete record is kept as it is
    resumed = cell(1, wall_time_s=10.0, ns_per_particle_step=50.0, grains=1000, steps=1_000_000)
    assert decisive.cpu_time(resumed) == pytest.approx(50.0)
    whole = cell(2, wall_time_s=55.0, ns_per_particle_step=50.0, grains=1000, steps=1_000_000)
    assert decisive.cpu_time(whole) == 55.0
    assert decisive.cpu_time(cell(3, wall_time_s=12.0)) == 12.0  # no rate recorded: the wall time


def test_common_offset_keeps_the_shared_model_error() -> None:
    # no model band: the inverse-variance mean of independent errors
    mean, err = decisive.common_offset([1.0, 2.0], [0.1, 0.2], [0.0, 0.0])
    assert mean == pytest.approx((1 / 0.01 + 2 / 0.04) / (1 / 0.01 + 1 / 0.04))
    assert err == pytest.approx(1 / math.sqrt(1 / 0.01 + 1 / 0.04))
    # a band shared by both (one nu for all): averaging cannot shrink it. C = [[1.01, 1], [1, 1.01]],
    # so the error is sqrt(1.005), where treating the errors as independent would give 0.71
    mean, err = decisive.common_offset([1.0, 2.0], [0.1, 0.1], [1.0, 1.0])
    assert mean == pytest.approx(1.5)
    assert err == pytest.approx(math.sqrt(1.005))


def test_eq5_band_moves_mu_c_with_nu() -> None:
    one = decisive.eq5_values(0.9, -0.5, 19.0, 2.5, 0.2624, 0.2627, (4.6, 4.8, 5.0))
    same = decisive.eq5_values(0.9, -0.5, 19.0, 2.5, 0.2624, 0.2627, (4.6, 4.8, 5.0), (0.2627,) * 3)
    assert one == same
    # a larger mu_c lowers every Y (Y ~ 1/mu_c) and Eq. 5's r rises at the same nu; the centre stays
    moved = decisive.eq5_values(0.9, -0.5, 19.0, 2.5, 0.2624, 0.2627, (4.6, 4.8, 5.0), (0.2614, 0.2627, 0.2640))
    assert moved[1] == one[1]
    assert moved[0] < one[0] and moved[2] > one[2]


def test_a_run_kept_out_as_not_steady_says_which_test_failed() -> None:
    why = "gammadot_band_per_t0: it drifts by -0.644 of its mean over the measurement (-2.1 sigma)"
    ok, reason = acceptance(cell(1, steady_state=False, steady_state_failed=why))
    assert not ok and why in reason


def tier_row(group: str, n_c: float, rate: float, se: float, accepted: int = 3) -> dict[str, object]:
    return {"group": group, "Y_b": 0.9, "Y_m": -0.5, "Delta": 5.0, "line_width": 1.0, "n_c": n_c, "accepted": accepted, "runs": accepted,
            "gammadot_m": rate, "gammadot_m_se": se, "gammadot_b_Y1": 0.031, "gammadot_b_Y1_se": 0.0005}


def tier_runs(rates: dict[int, float], group: str, n_c: float) -> list[dict[str, object]]:
    return [{"run": f"{group}/seed{seed}", "seed": seed, "accepted": True, "Y_b": 0.9, "Y_m": -0.5, "Delta": 5.0,
             "n_c": n_c, "gammadot_m": rate} for seed, rate in rates.items()]


def test_tier_check_reads_a_systematic_only_beyond_two_combined_errors() -> None:
    base = tier_runs({1: -2.0e-4, 2: -2.4e-4, 4: -2.2e-4}, "Yb_Ym_s12", 20.0)
    rows = [tier_row("tier_check", 50.0, -2.4e-4, 2e-5, 2), tier_row("Yb_Ym", 20.0, -2.2e-4, 1.15e-5)]
    same = decisive.tier_check(rows, base + tier_runs({1: -2.2e-4, 2: -2.6e-4}, "tier_check", 50.0))
    assert "tiers agree" in same[-1] and "a quarter of draws" in same[-1]
    assert any("seeds 1-2 (the tier check's)" in line for line in same)
    assert any(line.startswith("- seed 1: n_c = 50 / n_c = 20 = 1.1") for line in same)
    # 1.7x faster at n_c = 50, far beyond the errors: ln 1.7 = 0.53 moves every gammadot_m
    rows = [tier_row("tier_check", 50.0, -3.74e-4, 2e-5, 2), tier_row("Yb_Ym", 20.0, -2.2e-4, 1.15e-5)]
    apart = decisive.tier_check(rows, base)
    assert "tiers differ" in apart[-1] and "+0.53 in ln" in apart[-1] and "move by -0.53" in apart[-1]
    waiting = decisive.tier_check([tier_row("tier_check", 50.0, -3e-4, math.nan, 1), rows[1]], base)
    assert waiting[0].startswith("- **undecided**: 1 of 2 n_c = 50 runs accepted so far")
    assert decisive.tier_check([rows[1]], base) == ["- **undecided**: no n_c = 50 run read yet"]


def test_tier_check_shows_the_cross_check_estimator_where_the_runs_have_it() -> None:
    base = tier_runs({1: -2.0e-4, 2: -2.4e-4, 4: -2.2e-4}, "Yb_Ym_s12", 20.0)
    check = tier_runs({1: -2.2e-4, 2: -2.6e-4}, "tier_check", 50.0)
    for r, core in zip(base + check, (-2.0e-4, -2.4e-4, -2.2e-4, -3.0e-4, -3.4e-4)):
        r["gammadot_m_core_blocks"] = core
    rows = [tier_row("tier_check", 50.0, -2.4e-4, 2e-5, 2), tier_row("Yb_Ym", 20.0, -2.2e-4, 1.15e-5)]
    line = next(line for line in decisive.tier_check(rows, base + check) if "cross-check" in line)
    # means -3.2e-4 +- 2e-5 against -2.2e-4 +- 1.15e-5: ratio 1.45, (-1e-4) / 2.31e-5 = -4.3 errors
    assert "ratio 1.45" in line and "-4.3 combined" in line


def estimator_run(name: str, rate: float, core: float, err: float = 1e-5) -> dict[str, object]:
    return {"run": name, "gammadot_m": rate, "gammadot_m_err": err, "gammadot_m_core_blocks": core,
            "gammadot_m_core_blocks_err": err}


def test_estimator_check_gives_the_ratio_spread_and_names_runs_apart() -> None:
    runs = [estimator_run("Yb_Ym_s12/a", -2e-4, -2e-4), estimator_run("Yb_Ym_s34/b", -2e-4, -2.2e-4),
            estimator_run("aging/c", 3e-4, 2.8e-4), estimator_run("lines/d", -1e-4, -1.5e-4)]
    lines = decisive.estimator_check(runs)
    # ratios 1.0, 1.1, 0.933, 1.5: median 1.05; only d is apart (5e-5 against 1.41e-5: -3.5 errors; c 1.4)
    assert "4 runs" in lines[0] and "median 1.05" in lines[0]
    assert "in 1 run(s): `lines/d` (1.50, -3.5)" in lines[0]
    assert lines[1] == "- median by group: Yb_Ym 1.05 (2), aging 0.933 (1), lines 1.5 (1)"
    assert decisive.estimator_check(runs[:2]) == ["- fewer than 3 runs with both estimators"]


def f0_row(y_m: float, ratio: float, rel_err: float, accepted: int = 3, R: float = 1.05, R_se: float = 0.1) -> dict[str, object]:
    return {"group": "frictionless", "f": 0.0, "Y_b": 0.9, "Y_m": y_m, "runs": accepted, "accepted": accepted,
            "decided": accepted >= 3, "resolved": True, "ratio": ratio, "ratio_rel_err": rel_err,
            "ratio_lower_limit": math.nan, "R_outer_over_inner": R, "R_outer_over_inner_se": R_se,
            "Y_b_measured": 0.9, "Y_m_measured": y_m}


def test_property6_reads_the_symmetry_on_ln_r_within_two_combined_errors() -> None:
    # on r, as section 5 words it: 30 +- 3 against 25 +- 2.5, +5 / 3.9 = +1.3 combined errors: symmetric
    same = decisive.property6([f0_row(0.9, 4.0, 0.05), f0_row(0.6, 30.0, 0.1), f0_row(-0.6, 25.0, 0.1)])
    assert same[-1] == ("- symmetry: r(+0.6) - r(-0.6) = +5 ± 3.9 (+1.3 combined errors): "
                        "**symmetric: property 6 reproduced**; on ln r (a diagnostic) +0.18 ± 0.14 (+1.3): the same reading")
    # 60 +- 6 against 25 +- 2.5: +5.4, not symmetric; R = 1.5 +- 0.1 fails R = 1 and meets Y_b/|Y_m| = 1.5 at +0.6
    apart = decisive.property6([f0_row(0.6, 60.0, 0.1, R=1.5), f0_row(-0.6, 25.0, 0.1)])
    assert "not symmetric: property 6 not reproduced" in apart[-1]
    assert "**R = 1 not reproduced** (+5.0 s.e.)" in apart[1] and "**R = 1 reproduced** (+0.5 s.e.)" in apart[0]
    assert "**the fluidity theory Y_b/|Y_m| = 1.50 reproduced** (+0.0 s.e.)" in apart[1]
    # where the two readings differ (30 +- 9 against 15 +- 1.5: +1.6 on r, +2.2 on ln r), r decides and says so
    split = decisive.property6([f0_row(0.6, 30.0, 0.3), f0_row(-0.6, 15.0, 0.1)])
    assert "**symmetric: property 6 reproduced**" in split[-1] and "the other reading" in split[-1]
    # the control at Y_m = Y_b gets no R test; a side with 2 runs leaves the symmetry undecided
    waiting = decisive.property6([f0_row(0.9, 4.0, 0.05), f0_row(0.6, 30.0, 0.1), f0_row(-0.6, 25.0, 0.1, accepted=2)])
    # lines in the order of Y_m: -0.6, +0.6, the control 0.9, then the symmetry
    assert "R =" not in waiting[2] and waiting[-1].startswith("- symmetry: **undecided**")
    assert "undecided (2 of 2 accepted)" in waiting[0] and "R =" not in waiting[0]
    assert decisive.property6([])[0].startswith("- **undecided**: no f = 0 run read yet")


def test_the_report_reexpresses_each_frictions_y_with_its_own_mu_c_and_lists_rejected_f0_runs() -> None:
    def f0_cell(seed: int, **summary: object) -> Run:
        run = cell(seed, mu_c=0.0893, yield_band_measured=0.6, yield_band_target=0.6, **summary)
        run.profile["contact"]["friction"] = 0.0
        run.profile["shear_cell"]["yield_band"] = 0.6
        return run
    runs = [decisive.run_row(f"frictionless/s{k}", f0_cell(k)) for k in (1, 2, 3)]
    runs.append(decisive.run_row("frictionless/s4", f0_cell(4, steady_state=False)))
    condition = Condition(condition_of("frictionless", f0_cell(1)), runs)
    row = condition_row(condition, 19.0, 2.5, decisive.F0_MU_C_BAND, decisive.F0_NU_BAND)
    text = decisive.markdown([], [], rows_f0=[row], runs_f0=runs)
    # measured 0.902, 0.6 with the run's mu_c, and the same with f = 0's settled 0.0893 (not f = 0.4's 0.2627)
    assert "| frictionless | 0.9 | 0.6 | 5 | 1 | 20 | 0.902, 0.600 / 0.902, 0.600 | 3/4 |" in text
    assert "- `frictionless/s4`: not steady" in text
