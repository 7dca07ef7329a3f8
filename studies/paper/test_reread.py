"""Properties 2-5 re-read with the realization spread: the pooled s.d., the error inflation and the
verdicts, on synthetic input whose answer is known; and the committed decay fits reproduced."""
from __future__ import annotations

import csv
import math
import os
import random

import pytest

from studies.paper import paper_figures, reread


def run(ln_r: float, y_b: float = 0.9, y_m: float = -0.5, accepted: bool = True, group: str = "Yb_Ym_s12",
        n_c: float = 20.0, seed: int = 1) -> dict[str, str]:
    """A runs.csv row whose ln(gammadot_b / |gammadot_m|) is ln_r (gammadot_b = 0.03)."""
    gb = 0.03
    return {"run": f"{group}/yield_bulk{y_b}_yield_band{y_m}_seed{seed}", "Y_b": str(y_b), "Y_m": str(y_m),
            "Delta": "5.0", "line_width": "1.0", "n_c": str(n_c), "accepted": str(accepted),
            "gammadot_m": str(-gb / math.exp(ln_r)), "gammadot_m_err": "1e-5", "gammadot_b_Y1": str(gb)}


def test_pooled_sd_weights_variances_by_dof() -> None:
    # s.d. 0.1 (2 dof) and var 0.45 / 3 = 0.15 (3 dof): pooled var (2 * 0.01 + 3 * 0.15) / 5 = 0.094
    runs = [run(v, y_m=-0.5, seed=k) for k, v in enumerate([0.0, 0.1, 0.2])]
    runs += [run(v, y_m=0.9, seed=k) for k, v in enumerate([1.0, 1.3, 1.6, 1.9])]
    # none of these may count: rejected, another group, another n_c, a condition of two runs
    runs += [run(5.0, y_m=-0.5, accepted=False), run(9.0, y_m=-0.5, group="aging"), run(7.0, y_m=-0.5, n_c=50.0)]
    runs += [run(0.0, y_b=0.8, y_m=0.8), run(3.0, y_b=0.8, y_m=0.8, seed=2)]
    per, pooled = reread.measure_spread(runs)
    assert [c.n for c in per] == [3, 4]
    assert per[0].sd["ln_r"] == pytest.approx(0.1)
    assert pooled["ln_r"].dof == 5
    assert pooled["ln_r"].sd == pytest.approx(math.sqrt(0.094))
    assert pooled["ln_gb"].sd == pytest.approx(0.0, abs=1e-12)  # gammadot_b the same in every run
    assert reread.left_out(runs) == ["(0.8, 0.8): 2"]


def test_pooled_sd_recovers_a_known_spread() -> None:
    rng = random.Random(7)
    samples = [[rng.gauss(mean, 0.2) for _ in range(4)] for mean in range(300)]
    pooled = reread.pooled_sd(samples)
    assert pooled.dof == 900
    assert pooled.sd == pytest.approx(0.2, rel=0.1)
    lo, hi = pooled.interval()
    assert lo < 0.2 < hi


def test_error_inflation_adds_in_quadrature() -> None:
    assert reread.inflate(0.3, 0.4) == pytest.approx(0.5)
    assert reread.inflate(0.1, 0.0) == pytest.approx(0.1)
    # two points 1 apart, own errors 0.3 and spread 0.4: each 0.5, chi2 = 2 (0.5 / 0.5)^2
    fit = reread.constant_fit([0.0, 1.0], [reread.inflate(0.3, 0.4)] * 2)
    assert fit.chi2 == pytest.approx(2.0)
    assert fit.err == pytest.approx(0.5 / math.sqrt(2))


def test_constant_verdict_on_known_input() -> None:
    loose = reread.constant_fit([0.0, 1.0], [0.5, 0.5])  # chi2 2, 1 dof: p 0.157
    tight = reread.constant_fit([0.0, 1.0], [0.2, 0.2])  # chi2 12.5: p 4e-4
    assert loose.p == pytest.approx(math.erfc(1.0))
    assert loose.pulls == pytest.approx([-math.sqrt(2), math.sqrt(2)])
    assert reread.constant_verdict(loose).startswith("consistent")
    assert reread.constant_verdict(tight).startswith("not")
    assert "within 2" in reread.difference_verdict(0.7, 0.4)
    assert "beyond 2" in reread.difference_verdict(-1.0, 0.4)


def test_decay_line_recovers_its_rate() -> None:
    x = [0.1, 0.3, 0.5, 0.8]
    k, k_err, chi2 = paper_figures.weighted_line(x, [1.0 - 2.5 * v for v in x], [0.1] * 4)
    assert k == pytest.approx(2.5)
    assert chi2 == pytest.approx(0.0, abs=1e-12)
    # a larger error per point widens k's error in proportion (no chi2 scaling below 1)
    assert paper_figures.weighted_line(x, [1.0 - 2.5 * v for v in x], [0.2] * 4)[1] == pytest.approx(2 * k_err)


def test_agrees_rounds_at_the_quoted_precision() -> None:
    assert reread.agrees(6.946, "6.9") and reread.agrees(82.2, "82")
    assert not reread.agrees(6.96, "6.9")


def test_committed_decay_fits_reproduced(root: str) -> None:
    campaigns = os.path.join(root, "docs", "results", "campaigns")
    if not os.path.isdir(os.path.join(campaigns, "microrheometer_Ym")):
        pytest.skip("no committed microrheometer_Ym campaign")
    with open(os.path.join(root, "docs", "results", "paper", "decay_fits.csv")) as f:
        committed = list(csv.DictReader(line for line in f if not line.startswith("#")))
    mine = reread.decays(reread.load_points(campaigns), 0.0)
    assert len(mine) == len(committed)
    for d, c in zip(mine, committed):
        assert (d.friction, d.branch, d.n) == (float(c["friction"]), c["branch"], int(c["points"]))
        assert d.k == pytest.approx(float(c["k"]), rel=1e-3)
        assert d.k_err == pytest.approx(float(c["k_err"]), rel=1e-3)
