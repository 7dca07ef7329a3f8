"""The model-side study's numbers recomputed from the committed CSVs (ctest -L paper): the verdicts and
the results page's first table, rows 2-5 against the re-reading that computes them, and the pieces
(the nu fit, the budget's verdict logic, the exponent, the amended acceptance) on known inputs."""
from __future__ import annotations

import csv
import math
import os
import re
import sys

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import model_side  # noqa: E402
import report  # noqa: E402
from studies.paper import reread  # noqa: E402
from dem2d.runs import Run  # noqa: E402

OUT = model_side.OUT


def committed_verdicts() -> list[dict[str, str]]:
    with open(os.path.join(OUT, "verdicts.csv"), newline="") as f:
        return list(csv.DictReader(f))


def test_verdicts_are_recomputed_from_the_committed_csvs() -> None:
    mine = report.verdicts(OUT)
    theirs = committed_verdicts()
    assert [str(v["property"]) for v in mine] == [t["property"] for t in theirs]
    for v, t in zip(mine, theirs):
        for key in ("verdict_word", "short", "number", "comparison", "deciding_part"):
            assert str(v[key]) == t[key], (v["property"], key)


def test_the_results_page_opens_with_the_generated_table() -> None:
    page = open(os.path.join(OUT, "..", "README.md")).read()
    assert report.readme_table(report.verdicts(OUT)) in page


def test_rows_2_to_5_quote_numbers_the_re_reading_computes(tmp_path: object) -> None:
    target = os.path.join(str(tmp_path), "reread.md")
    paper = os.path.join(model_side.ROOT, "docs/results/paper")
    reread.main(["--paper", paper, "--decisive", os.path.join(model_side.DECISIVE, "report"), "--out", target])
    text = open(target).read()
    for n, (_, number, _, _) in report.EARLIER.items():
        for token in re.findall(r"\d+\.\d+", number):
            assert token in text, (n, token)


def test_nu_fit_recovers_nu_from_exact_points() -> None:
    kappa = [0.02, 0.03, 0.05]
    nu, err, chi2 = model_side.fit_nu([4.7 * k for k in kappa], [0.002] * 3, kappa, [0.0005] * 3)
    assert nu == pytest.approx(4.7, rel=1e-12)
    assert chi2 == pytest.approx(0.0, abs=1e-20)
    assert err > 0


def test_a_verdict_is_fragile_when_one_part_at_one_end_flips_it() -> None:
    # d = 0.9, total 0.5: consistent (0.9 <= 1.0); the part of 0.3 at its end (d = 1.2 against 2 x 0.4) flips it
    b = report.Budget(0.9, {"statistical": 0.4, "nu": 0.3})
    assert b.consistent()
    assert b.deciding() == "nu"
    # far inside: no part flips it
    assert report.Budget(0.1, {"statistical": 0.4, "nu": 0.3}).deciding() == ""
    # the statistical part is never taken at an end
    assert report.Budget(0.9, {"statistical": 0.5}).deciding() == ""


def test_exponent_of_an_exact_power_law() -> None:
    ys = [0.8, 0.9, 0.95]
    n, err = report.exponent(ys, [3.0 * (1 - y) ** -0.42 for y in ys], [0.01, 0.01, 0.01])
    assert n == pytest.approx(0.42, rel=1e-10)


def test_amended_acceptance_takes_the_wall_stress_with_a_tolerance() -> None:
    summary = {"status": "completed", "yield_bulk_measured": 0.9, "yield_bulk_target": 0.9,
               "yield_band_measured": -0.5, "yield_band_target": -0.5, "steady_state": True,
               "wall_normal_stress_Pw": 0.99923, "wall_normal_stress_Pw_err": 0.00032}
    run = Run("r", {"scene": {"pressure": 1.0}}, summary)
    assert model_side.amended_acceptance(run) == (True, "")  # 2.4 errors off, 7.7e-4 within the tolerance
    run.summary = dict(summary, wall_normal_stress_Pw=0.997)
    assert not model_side.amended_acceptance(run)[0]
    run.summary = dict(summary, steady_state=False)
    assert not model_side.amended_acceptance(run)[0]


def test_the_committed_model_numbers_are_what_the_program_computes(tmp_path: object) -> None:
    # the first step again (dem2d analyze on every decisive run, every variant): model_runs.csv must not
    # be stale against the program that ctest built
    binary = os.environ.get("DEM2D_BINARY")
    if not binary:
        pytest.skip("DEM2D_BINARY (the built dem2d) is not set: run through ctest")
    out = str(tmp_path)
    model_side.compute(binary, out)
    for name in ("model_runs.csv", "nu_refit.csv", "f0_acceptance.csv"):
        with open(os.path.join(out, name), newline="") as f:
            mine = list(csv.DictReader(f))
        with open(os.path.join(OUT, name), newline="") as f:
            theirs = list(csv.DictReader(f))
        assert len(mine) == len(theirs), name
        for a, b in zip(mine, theirs):
            for key in b:
                x, y = a[key], b[key]
                try:
                    fx, fy = float(x), float(y)
                except ValueError:
                    assert x == y, (name, key)
                    continue
                assert (math.isnan(fx) and math.isnan(fy)) or fx == pytest.approx(fy, rel=1e-9), (name, key, x, y)


def test_the_experiments_page_is_the_one_the_committed_runs_give(tmp_path: object) -> None:
    import experiments
    committed = open(os.path.join(OUT, "experiments.md")).read()
    page = os.path.join(str(tmp_path), "experiments.md")
    experiments.report(page)  # from experiments_runs.csv, outside the repository
    assert open(page).read() == committed


def test_the_drive_rule_on_known_blocks(tmp_path: object) -> None:
    import experiments
    path = os.path.join(str(tmp_path), "blocks.csv")
    with open(path, "w") as f:
        f.write("block,gammadot_b_top_per_t0,gammadot_b_bottom_per_t0\n")
        for k, v in enumerate([1.0, 1.01, 0.99, 1.0, 1.3, 1.31, 1.29, 1.3]):
            f.write(f"{k},{v},{v}\n")
    stationary, change = experiments.drive_stationary(path)
    assert not stationary and change == pytest.approx(0.3)


def test_the_time_step_systematic_is_c2s_paired_shift_with_its_error_once_three_seeds_are_paired() -> None:
    import experiments

    def row(seed: int, n_c: float, g_m: float, g_b: float, r_edge: float, accepted: str = "True") -> dict[str, str]:
        return {"group": f"c2_Ym-0.5_seed{seed}", "n_c": str(n_c), "accepted": accepted, "gammadot_m": str(g_m),
                "gammadot_b": str(g_b), "R_edge": str(r_edge)}

    rows = []
    shifts = [0.10, 0.20, 0.30]  # ln r(200) - ln r(20) per seed: gammadot_m falls by e^-shift, gammadot_b held
    for seed, s in zip((1, 2, 3), shifts):
        rows += [row(seed, 20.0, -1e-4, 0.02, 3.0), row(seed, 200.0, -1e-4 * math.exp(-s), 0.02, 3.0 * math.exp(0.05))]
    got = experiments.time_step_systematic(rows, -0.5)
    assert got is not None
    mean, se = 0.2, 0.1 / math.sqrt(3)  # the s.e. of 0.1, 0.2, 0.3
    assert got["ln_r"] == pytest.approx(math.hypot(mean, se), rel=1e-9)
    assert got["ln_R_edge"] == pytest.approx(0.05, rel=1e-9)  # the same shift on every seed: no spread
    # a seed whose n_c = 20 twin is not accepted pairs nothing: two seeds decide nothing
    rows[4]["accepted"] = "False"
    assert experiments.time_step_systematic(rows, -0.5) is None
