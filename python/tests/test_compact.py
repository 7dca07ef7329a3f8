"""dem2d.compact on a made-up sweep directory: exactly the completed points' files are copied, a
final.config only where an unfinished point starts from it, a stale one removed, a directory that is
not a campaign refused."""
from __future__ import annotations

import os

import pytest

from dem2d import compact

# (group, point, status in campaign.csv, status in summary.toml): q2 finished after the table was
# written (a running sweep's table is behind), p3 was interrupted
ROWS = [("chain", "p1", "done", "completed"), ("chain", "p2", "done", "completed"),
        ("chain", "p3", "checkpointed", "interrupted by signal 15 at step 100"),
        ("whole", "q1", "done", "completed"), ("whole", "q2", "pending", "completed")]


def make_sweep(src: str, starts_from: list[tuple[str, str]] | None) -> None:
    for group, point, _, summary in ROWS:
        d = os.path.join(src, group, point)
        os.makedirs(d)
        for name in ("point.toml", "profile.toml", "profiles.csv", "final.config", "checkpoint.dem2d"):
            with open(os.path.join(d, name), "w") as f:
                f.write(f"{group}/{point}/{name}\n")
        with open(os.path.join(d, "summary.toml"), "w") as f:
            f.write(f"status = '{summary}'\n")
    with open(os.path.join(src, "plan.toml"), "w") as f:
        f.write("name = 'made-up'\n")
        if starts_from is not None:
            f.write("starts_from = [" + ", ".join(f"['{a}', '{b}']" for a, b in starts_from) + "]\n")
    with open(os.path.join(src, "campaign.csv"), "w") as f:
        f.write("group,point,status,detail\n" + "".join(f"{g},{p},{s},\n" for g, p, s, _ in ROWS))


@pytest.mark.parametrize("plan_lists_starts", [False, True])
def test_compact_copy(tmp_path: object, plan_lists_starts: bool) -> None:
    work = str(tmp_path)
    src, dst = os.path.join(work, "runs"), os.path.join(work, "committed")
    # with the plan's record, p3 starts from p2 and q2 from q1 (q2 is done: nothing needs q1's state)
    make_sweep(src, [("chain/p2", "chain/p1"), ("chain/p3", "chain/p2")] if plan_lists_starts else None)
    # a stale final.config from an earlier copy, at a point that is no longer where anything resumes
    os.makedirs(os.path.join(dst, "chain", "p1"))
    with open(os.path.join(dst, "chain", "p1", "final.config"), "w") as f:
        f.write("stale\n")
    compact.main([src, dst])
    for group, point, _, summary in ROWS:
        d = os.path.join(dst, group, point)
        for name in ("point.toml", "profile.toml", "profiles.csv", "summary.toml"):
            assert os.path.exists(os.path.join(d, name)) == (summary == "completed"), f"{group}/{point}/{name}"
        assert not os.path.exists(os.path.join(d, "checkpoint.dem2d"))
    assert os.path.exists(os.path.join(dst, "chain", "p2", "final.config")), "the state p3 resumes from"
    assert not os.path.exists(os.path.join(dst, "chain", "p1", "final.config")), "a stale final.config kept"
    assert not any(os.path.exists(os.path.join(dst, "whole", p, "final.config")) for p in ("q1", "q2"))
    assert os.path.exists(os.path.join(dst, "campaign.csv")) and os.path.exists(os.path.join(dst, "plan.toml"))


def test_a_directory_that_is_not_a_campaign_is_refused(tmp_path: object) -> None:
    src = os.path.join(str(tmp_path), "runs")
    make_sweep(src, None)
    with pytest.raises(SystemExit, match="not a campaign directory"):
        compact.main([os.path.join(src, "chain"), os.path.join(str(tmp_path), "out")])


def test_a_campaign_directory_reads_into_its_plan_table_and_runs() -> None:
    import os

    import numpy as np

    from dem2d.runs import read_campaign
    root = os.path.join(os.path.dirname(__file__), "..", "..", "docs", "results", "campaigns", "calibration")
    c = read_campaign(root)
    assert len(c.runs) == 16 and len(c.table) == 16
    # campaign.csv's mu is each run's summary mu, point by point
    for row, mu in zip(c.table, c.column("mu")):
        run = c.runs[f"{row['group']}/{row['point']}"]
        assert np.isclose(mu, run.number("mu"))
    frictional = c.where(contact__friction=0.4)
    assert len(frictional) == 8 and all(r.setting("contact.friction") == 0.4 for r in frictional)
