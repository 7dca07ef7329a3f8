"""The dashboard's contact-law comparison pairs each Hertz benchmark with its Hooke twin only."""
from __future__ import annotations

import pytest

from dem2d.dashboard import suite_runs
from dem2d.dashboard_page import law_ratios


def test_law_ratios_pair_hertz_with_the_same_hooke_benchmark() -> None:
    rows = {
        "BM_step/hooke.coulomb.simd-avx2/2000/threads:1": {"ns_per_particle_step": 20.0},
        "BM_step/hertz.coulomb.simd-avx2/2000/threads:1": {"ns_per_particle_step": 22.0},
        "BM_step/hooke.frictionless.simd-avx2/2000/threads:1": {"ns_per_particle_step": 18.0},  # no Hertz twin
        "BM_pairs/hooke.coulomb.simd-avx2/2000": {"real_time": 50.0},
        "BM_pairs/hertz.coulomb.simd-avx2/2000": {"real_time": 55.0},
        "BM_pairs/hertz.coulomb.simd-avx2/32000": {"real_time": 900.0},  # no Hooke twin
    }
    ratios = law_ratios(rows)
    assert set(ratios) == {"BM_step/coulomb.simd-avx2/2000/threads:1", "BM_pairs/coulomb.simd-avx2/2000"}
    hooke, hertz = ratios["BM_step/coulomb.simd-avx2/2000/threads:1"]
    assert hertz / hooke == pytest.approx(1.1)
    assert ratios["BM_pairs/coulomb.simd-avx2/2000"] == (50.0, 55.0)


def test_only_full_suite_runs_feed_the_summary() -> None:
    step = {"BM_step/hooke.coulomb.simd-avx2/2000/threads:1": {}}
    runs = [("bench_step-a.json", {}, step), ("bench_laws-b.json", {}, step), ("bench_stages-c.json", {}, {"BM_stages/x": {}})]
    assert [r[0] for r in suite_runs(runs)] == ["bench_step-a.json"]
