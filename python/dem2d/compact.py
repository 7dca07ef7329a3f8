"""Copies the compact part of a `dem2d sweep` directory into another (the one committed under
docs/results/campaigns/), so that the sweep resumes from it and the analysis reruns on it.

usage: /usr/bin/python3 -m dem2d.compact SOURCE DESTINATION

Copied: plan.toml, campaign.csv, and for every point of campaign.csv whose summary.toml says
"completed" (the sweep's own test of done; campaign.csv is written when a sweep starts and ends, so
a running sweep's table may be behind; an interrupted or pending point is not a result) its
point.toml, profile.toml,
profiles.csv and summary.toml; the final.config of every done point that an unfinished point starts
from (plan.toml's starts_from; for plans written before it, the last done point of each group that
still has points to run: where an unfinished continuation chain resumes from). Any other
final.config left in DESTINATION by an earlier copy is removed (each is ~0.3 MB). A point's
time-resolved profiles (profiles_blocks.csv, MBs) are not copied: blocks.csv, the per-block band
and bulk estimators derived from them (python -m dem2d.time_resolved), is. Nothing else (checkpoints, snapshots,
time series) is copied."""
from __future__ import annotations

import argparse
import csv
import os
import shutil
import sys

from . import time_resolved
from .runs import read_toml

POINT_FILES = ("point.toml", "profile.toml", "profiles.csv", "summary.toml")


def completed(point_dir: str) -> bool:
    summary = os.path.join(point_dir, "summary.toml")
    if not os.path.exists(summary):
        return False
    return read_toml(summary).get("status") == "completed"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description="Copy a campaign directory's compact part (it resumes from it).")
    parser.add_argument("source", help="a dem2d sweep directory")
    parser.add_argument("destination", help="where the compact copy goes (e.g. docs/results/campaigns/NAME)")
    a = parser.parse_args(argv)
    source, destination = a.source, a.destination
    table = os.path.join(source, "campaign.csv")
    if not os.path.exists(os.path.join(source, "plan.toml")) or not os.path.exists(table):
        sys.exit(f"{source}: not a campaign directory with a campaign.csv (run or --status the sweep first)")
    os.makedirs(destination, exist_ok=True)
    for name in ("plan.toml", "campaign.csv"):
        shutil.copy2(os.path.join(source, name), os.path.join(destination, name))
    with open(table) as f:
        rows = list(csv.DictReader(f))
    pairs = read_toml(os.path.join(source, "plan.toml")).get("starts_from")  # [point, the point it starts from]
    starts_from = None if pairs is None else dict(pairs)
    last_done: dict[str, str] = {}
    unfinished: set[str] = set()
    pending: set[str] = set()
    copied = 0
    for row in rows:
        src = os.path.join(source, row["group"], row["point"])
        if not completed(src):
            unfinished.add(row["group"])
            pending.add(f"{row['group']}/{row['point']}")
            continue
        dst = os.path.join(destination, row["group"], row["point"])
        missing = [n for n in POINT_FILES if not os.path.exists(os.path.join(src, n))]
        if missing:
            sys.exit(f"{src}: listed as done but lacks {', '.join(missing)}")
        os.makedirs(dst, exist_ok=True)
        for name in POINT_FILES:
            shutil.copy2(os.path.join(src, name), os.path.join(dst, name))
        blocks = os.path.join(src, "profiles_blocks.csv")
        if os.path.exists(blocks):
            write_block_estimators(src, os.path.join(dst, "blocks.csv"))
        last_done[row["group"]] = row["point"]
        copied += 1
    if starts_from is not None:
        keep = {starts_from[p] for p in pending if p in starts_from}
    else:
        keep = {f"{g}/{p}" for g, p in last_done.items() if g in unfinished}
    for group in {row["group"] for row in rows}:
        group_dir = os.path.join(destination, group)
        if not os.path.isdir(group_dir):
            continue
        for other in os.listdir(group_dir):
            stale = os.path.join(group_dir, other, "final.config")
            if f"{group}/{other}" not in keep and os.path.exists(stale):
                os.remove(stale)
    for path in sorted(keep):
        src = os.path.join(source, path, "final.config")
        if os.path.exists(src):
            shutil.copy2(src, os.path.join(destination, path, "final.config"))
    print(f"{destination}: {copied} done point(s) of {len(rows)}; unfinished points resume from "
          + (", ".join(sorted(keep)) or "none"))


def write_block_estimators(run_dir: str, path: str) -> None:
    """blocks.csv of a run: its per-block estimators (python -m dem2d.time_resolved)."""
    time_resolved.write_blocks_csv(run_dir, path)


if __name__ == "__main__":
    main()
