#!/usr/bin/python3
"""Copies the compact part of a `dem2d sweep` directory into another (the one committed under
docs/results/campaigns/), so that the sweep resumes from it and the analysis reruns on it.

Usage: /usr/bin/python3 scripts/compact_campaign.py SOURCE DESTINATION

Copied: plan.toml, campaign.csv, and for every point of campaign.csv whose summary.toml says
"completed" (the sweep's own test of done; campaign.csv is written when a sweep starts and ends, so
a running sweep's table may be behind; an interrupted or pending point is not a result) its
point.toml, profile.toml,
profiles.csv and summary.toml; for the last done point of each group that still has points to
run (where an unfinished continuation chain resumes from) its final.config too. Any other
final.config left in DESTINATION by an earlier copy is removed (only an unfinished chain's end is
needed, and each is ~0.3 MB). Nothing else (checkpoints, snapshots, time series) is copied."""
import csv
import os
import shutil
import sys
import tomllib

POINT_FILES = ("point.toml", "profile.toml", "profiles.csv", "summary.toml")


def completed(point_dir):
    summary = os.path.join(point_dir, "summary.toml")
    if not os.path.exists(summary):
        return False
    with open(summary, "rb") as f:
        return tomllib.load(f).get("status") == "completed"


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    source, destination = sys.argv[1], sys.argv[2]
    table = os.path.join(source, "campaign.csv")
    if not os.path.exists(os.path.join(source, "plan.toml")) or not os.path.exists(table):
        sys.exit(f"{source}: not a campaign directory with a campaign.csv (run or --status the sweep first)")
    os.makedirs(destination, exist_ok=True)
    for name in ("plan.toml", "campaign.csv"):
        shutil.copy2(os.path.join(source, name), os.path.join(destination, name))
    with open(table) as f:
        rows = list(csv.DictReader(f))
    last_done, unfinished, copied = {}, set(), 0
    for row in rows:
        src = os.path.join(source, row["group"], row["point"])
        if not completed(src):
            unfinished.add(row["group"])
            continue
        dst = os.path.join(destination, row["group"], row["point"])
        missing = [n for n in POINT_FILES if not os.path.exists(os.path.join(src, n))]
        if missing:
            sys.exit(f"{src}: listed as done but lacks {', '.join(missing)}")
        os.makedirs(dst, exist_ok=True)
        for name in POINT_FILES:
            shutil.copy2(os.path.join(src, name), os.path.join(dst, name))
        last_done[row["group"]] = row["point"]
        copied += 1
    for group, point in last_done.items():
        keep = point if group in unfinished else None
        for other in os.listdir(os.path.join(destination, group)):
            stale = os.path.join(destination, group, other, "final.config")
            if other != keep and os.path.exists(stale):
                os.remove(stale)
        if keep is None:
            continue
        shutil.copy2(os.path.join(source, group, point, "final.config"),
                     os.path.join(destination, group, point, "final.config"))
    print(f"{destination}: {copied} done point(s) of {len(rows)}; unfinished chains resume from "
          + (", ".join(f"{g}/{p}" for g, p in last_done.items() if g in unfinished) or "none"))


if __name__ == "__main__":
    main()
