"""studies.speed_accuracy.sample_interval: the trajectory check and the shifts in dense errors, on synthetic runs."""
from __future__ import annotations

import os

import pytest

from studies.speed_accuracy import sample_interval


def write_run(directory: str, interval: int, phi: list[float], phi_err: list[float], state: str = "same state\n",
              rate: float = 1.0e-3, rate_err: float = 1.0e-4) -> str:
    os.makedirs(directory, exist_ok=True)
    with open(os.path.join(directory, "profile.toml"), "w") as f:
        f.write(f"[measure]\nsample_interval = {interval}\n")
    with open(os.path.join(directory, "final.config"), "w") as f:
        f.write(state)
    with open(os.path.join(directory, "profiles.csv"), "w") as f:
        f.write("# synthetic\nz_d,phi,phi_err,ux_d_per_t0,ux_d_per_t0_err\n")
        for k, (p, e) in enumerate(zip(phi, phi_err)):
            f.write(f"{k - 1.5},{p},{e},nan,nan\n")
    with open(os.path.join(directory, "summary.toml"), "w") as f:
        f.write(f"status = 'completed'\n[blocking]\ngammadot_band_per_t0 = {rate}\ngammadot_band_per_t0_err = {rate_err}\n")
    return directory


def test_one_trajectory_read_at_fewer_instants_passes_and_reports_each_shift(tmp_path: "os.PathLike[str]") -> None:
    dense = write_run(os.path.join(tmp_path, "dense"), 50, [0.82, 0.83, 0.84, 0.83], [0.01] * 4)
    sparse = write_run(os.path.join(tmp_path, "sparse"), 200, [0.82, 0.835, 0.84, 0.83], [0.011] * 4,
                       rate=1.02e-3, rate_err=1.1e-4)
    ok, text = sample_interval.compare(dense, sparse, max_shift=1.0)
    assert ok
    assert "every 200 steps against every 50" in text and "byte-identical (the sampling did not feed back): **True**" in text
    (phi,) = [p for p in sample_interval.profile_shifts(
        *(sample_interval.read_csv_columns(os.path.join(d, "profiles.csv")) for d in (dense, sparse)))]
    # ux is nan in every slab: no row; phi moved by 0.005 in one slab of error 0.01
    assert phi["column"] == "phi" and phi["slabs"] == 4
    assert phi["max_shift"] == pytest.approx(0.5) and phi["error_ratio"] == pytest.approx(1.1)
    (rate,) = sample_interval.summary_shifts(*(sample_interval.read_toml(os.path.join(d, "summary.toml")) for d in (dense, sparse)))
    assert rate["shift"] == pytest.approx(0.2) and rate["error_ratio"] == pytest.approx(1.1)


def test_a_moved_value_or_another_trajectory_fails(tmp_path: "os.PathLike[str]") -> None:
    dense = write_run(os.path.join(tmp_path, "dense"), 50, [0.82, 0.83], [0.01] * 2)
    moved = write_run(os.path.join(tmp_path, "moved"), 200, [0.82, 0.86], [0.01] * 2)
    assert not sample_interval.compare(dense, moved, max_shift=1.0)[0]  # 3 errors
    other = write_run(os.path.join(tmp_path, "other"), 200, [0.82, 0.83], [0.01] * 2, state="another state\n")
    ok, text = sample_interval.compare(dense, other, max_shift=1.0)
    assert not ok and "**False**" in text
