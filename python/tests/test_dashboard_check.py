"""dashboard --check: a slowed headline benchmark beyond the repetitions' spread fails, noise does not."""
from __future__ import annotations

import json
import os
from typing import Any

import pytest

from dem2d import dashboard

NAME = "BM_step/hooke.coulomb.simd-avx2/32000/threads:1"


def write_run(directory: str, commit: str, date: str, low: float, median: float, high: float,
              name: str = NAME) -> None:
    def entry(aggregate: str, value: float) -> dict[str, Any]:
        return {"name": f"{name}/real_time_{aggregate}", "run_name": f"{name}/real_time",
                "aggregate_name": aggregate, "ns_per_particle_step": value, "real_time": value}
    data = {"context": {"dem2d_version": "0.1.0", "date": date, "git_hash": commit},
            "benchmarks": [entry("median", median), entry("min", low), entry("max", high)]}
    with open(os.path.join(directory, f"bench_step-{commit}.json"), "w") as f:
        json.dump(data, f)


def check(directory: str) -> int:
    with pytest.raises(SystemExit) as exit_info:
        dashboard.main(["--results", directory, "--check"])
    return int(exit_info.value.code or 0)


def test_a_run_slower_beyond_the_spreads_fails(tmp_path: Any) -> None:
    write_run(str(tmp_path), "aaa", "2026-12-01T10:00:00", 20.0, 21.0, 22.0)
    write_run(str(tmp_path), "bbb", "2026-12-02T10:00:00", 30.0, 31.5, 33.0)  # 1.5x slower
    assert check(str(tmp_path)) == 1


def test_a_run_within_the_spreads_passes(tmp_path: Any) -> None:
    write_run(str(tmp_path), "aaa", "2026-12-01T10:00:00", 20.0, 21.0, 22.0)
    write_run(str(tmp_path), "bbb", "2026-12-02T10:00:00", 21.5, 22.5, 24.0)  # slower median, spreads overlap
    assert check(str(tmp_path)) == 0


def test_the_order_is_the_runs_dates_not_the_file_names(tmp_path: Any) -> None:
    # the slow run is the older one: no regression
    write_run(str(tmp_path), "zzz", "2026-12-01T10:00:00", 30.0, 31.5, 33.0)
    write_run(str(tmp_path), "aaa", "2026-12-02T10:00:00", 20.0, 21.0, 22.0)
    assert check(str(tmp_path)) == 0


def test_the_campaign_step_is_a_headline_benchmark(tmp_path: Any) -> None:
    # the sheared cell's step (what campaigns pay) is judged like the packings' steps
    name = "BM_step_campaign/hooke.coulomb.simd-avx2/threads:1"
    write_run(str(tmp_path), "aaa", "2026-12-01T10:00:00", 20.0, 21.0, 22.0, name)
    write_run(str(tmp_path), "bbb", "2026-12-02T10:00:00", 30.0, 31.5, 33.0, name)
    assert check(str(tmp_path)) == 1


def test_the_two_thread_targets_come_from_the_run_itself() -> None:
    # issue 23: 2 threads against 1 in one run; 32k at 20 -> 12.5 ns is 1.6x (missed), the cell 1.5x (met)
    def row(value: float) -> dict[str, float]:
        return {"ns_per_particle_step": value}
    rows = {"BM_step/hooke.coulomb.simd-avx2/32000/threads:1": row(20.0),
            "BM_step/hooke.coulomb.simd-avx2/32000/threads:2": row(12.5),
            "BM_step_campaign/hooke.coulomb.simd-avx2/threads:1": row(30.0),
            "BM_step_campaign/hooke.coulomb.simd-avx2/threads:2": row(20.0)}
    found = {q: (reached, met) for q, _, reached, _, met in dashboard.targets(rows, {}) if "2 threads" in q}
    reached, met = found["one run on 2 threads / 1 thread, 32k sheared grains, this run"]
    assert reached == pytest.approx(1.6) and not met
    reached, met = found["one run on 2 threads / 1 thread, paper's cell sheared (a campaign point), this run"]
    assert reached == pytest.approx(1.5) and met
