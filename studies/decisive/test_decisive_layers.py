"""Section 5's boundary-layer rule (group 2.2), coded before the group's data: the uniform-edge rate
of a synthetic profile, and each of the rule's outcomes on synthetic conditions."""
from __future__ import annotations

import math
import os

import pytest

from studies.decisive import decisive_layers
from dem2d.runs import Run


def write_profile(directory: str, y_b: float) -> None:
    # slabs of 0.5 d: Y = y_b (within 0.01) out to |z| = 12, then a ramp of 0.1 per d; |gammadot|
    # = 1e-3 |z| so that the edge's mean rate is known in closed form
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "profiles.csv"), "w") as f:
        f.write("# synthetic\nz_d,Y,Y_err,gammadot_per_t0,gammadot_per_t0_err\n")
        for k in range(-40, 40):
            z = 0.25 + 0.5 * k
            y = y_b + (0.005 if abs(z) <= 12 else 0.1 * (abs(z) - 12) + 0.03)
            f.write(f"{z},{y},0.001,{-1e-3 * z},1e-5\n")


def layer_run(directory: str) -> Run:
    profile = {"shear_cell": {"h_m": 2.5, "line_width": 1.0}}
    return Run(directory, profile, {})


def test_the_uniform_edge_is_the_last_slab_within_0_02_of_y_b_and_its_rate_the_1_d_inside(tmp_path: "os.PathLike[str]") -> None:
    run_dir = os.path.join(tmp_path, "run")
    write_profile(run_dir, 0.9)
    rate, h_uniform = decisive_layers.uniform_edge_rate(layer_run(run_dir), 0.9)
    # the last slab within 0.02 is centred at |z| = 11.75; the 1 d inside it holds 11.25 and 11.75
    assert h_uniform == pytest.approx(11.75 - 2.5)
    assert rate == pytest.approx(1e-3 * 0.5 * (11.25 + 11.75))


def test_a_run_without_profiles_has_no_edge_rate(tmp_path: "os.PathLike[str]") -> None:
    rate, h_uniform = decisive_layers.uniform_edge_rate(layer_run(os.path.join(tmp_path, "none")), 0.9)
    assert math.isnan(rate) and math.isnan(h_uniform)


def condition(delta: float, ratio: float, edge_ratio: float, y_m: float = -0.5, accepted: int = 3,
              eq5: float = 26.0) -> dict[str, object]:
    # gammadot_m = -1e-4 at 3 % s.e.; gammadot_b(Y = 1) and the edge's rate at 3 % s.e.: ln errors of
    # 0.042 per ratio, 0.06 between two Delta
    gm = -1e-4
    return {"group": "Yb_Ym" if delta == 5.0 else "layers", "Y_b": 0.9, "Y_m": y_m, "Delta": delta,
            "line_width": 1.0, "n_c": 20.0, "decided": accepted >= 3, "accepted": accepted, "runs": 3,
            "gammadot_m": gm, "gammadot_m_se": 3e-6, "gammadot_b_Y1": ratio * 1e-4, "gammadot_b_Y1_se": 3e-2 * ratio * 1e-4,
            "gammadot_b_edge": edge_ratio * 1e-4, "gammadot_b_edge_se": 3e-2 * edge_ratio * 1e-4,
            "h_b_uniform": 17.0, "eq5": eq5}


def verdict(rows: list[dict[str, object]], label: str = "-0.5") -> str:
    lines = decisive_layers.boundary_layers(rows)
    start = lines.index(f"- Y_b = 0.9, Y_m = {label}:")
    return next(line for line in lines[start + 1:] if "**" in line)


def test_a_thin_layer_closer_to_eq5_with_a_flat_edge_ratio_is_the_ramp() -> None:
    rows = [condition(2.5, 40.0, 20.0), condition(5.0, 70.0, 20.5), condition(10.0, 120.0, 19.5)]
    assert "the ramp of Y inside the layers" in verdict(rows)


def test_no_dependence_on_delta_excludes_the_ramp() -> None:
    rows = [condition(2.5, 100.0, 20.0), condition(10.0, 104.0, 20.6)]  # 0.04 and 0.03 in ln: < 2 x 0.06
    assert "the ramp is excluded" in verdict(rows)


def test_an_edge_ratio_that_moves_with_delta_is_neither_reading() -> None:
    rows = [condition(2.5, 40.0, 12.0), condition(10.0, 120.0, 20.0)]
    line = verdict(rows)
    assert "neither of section 5's readings" in line and "neither established nor excluded" in line


def test_a_thin_layer_further_from_eq5_is_not_the_ramp() -> None:
    rows = [condition(2.5, 200.0, 20.0), condition(10.0, 100.0, 20.0)]
    assert "moves away from Eq. 5" in verdict(rows)


def test_the_rule_waits_for_three_accepted_realizations_at_both_layers() -> None:
    rows = [condition(2.5, 40.0, 20.0, accepted=2), condition(10.0, 120.0, 20.0)]
    assert "**undecided**" in verdict(rows)
    assert "**undecided**" in verdict(rows, "Y_b")  # the other series has no condition at all


def test_one_realization_is_shown_without_an_error_and_decides_nothing() -> None:
    one = dict(condition(2.5, 40.0, 20.0, accepted=1), gammadot_m_se=math.nan, gammadot_b_Y1_se=math.nan,
               gammadot_b_edge_se=math.nan)
    lines = decisive_layers.boundary_layers([one, condition(10.0, 120.0, 20.0)])
    assert any("r(Y = 1) = 40 (no realization s.e.)" in line and "r(uniform edge) = 20 (no realization s.e.)" in line
               for line in lines)
    assert "**undecided**" in verdict([one, condition(10.0, 120.0, 20.0)])


def test_the_figure_draws_the_layer_conditions_and_needs_one(tmp_path: "os.PathLike[str]") -> None:
    rows = [condition(2.5, 40.0, 20.0), condition(5.0, 70.0, 20.5), condition(10.0, 120.0, 19.5),
            dict(condition(2.5, 30.0, 15.0, y_m=0.9, accepted=1), gammadot_m_se=math.nan)]
    kept_out = [{"run": "layers/x", "accepted": False, "Y_m": 0.9, "Delta": 2.5, "gammadot_m": -1e-4,
                 "gammadot_b_Y1": 2e-3, "gammadot_b_edge": 1e-3}]
    out = decisive_layers.plot(rows, kept_out, os.path.join(tmp_path, "layers.png"))
    assert out is not None and os.path.getsize(out) > 0
    assert decisive_layers.plot([condition(5.0, 70.0, 20.5)], [], os.path.join(tmp_path, "none.png")) is None
