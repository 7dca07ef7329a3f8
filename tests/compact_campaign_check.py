#!/usr/bin/python3
"""scripts/compact_campaign.py on a made-up sweep directory: copies exactly the completed points' four
files, keeps final.config only at an unfinished chain's last done point, removes a stale one,
and refuses a directory that is not a campaign. Usage: compact_campaign_check.py SCRIPT WORKDIR"""
import os
import shutil
import subprocess
import sys

script, work = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
src, dst = os.path.join(work, "runs"), os.path.join(work, "committed")
# (group, point, status in campaign.csv, status in summary.toml): q2 finished after the table was
# written (a running sweep's table is behind), p3 was interrupted
rows = [("chain", "p1", "done", "completed"), ("chain", "p2", "done", "completed"),
        ("chain", "p3", "checkpointed", "interrupted by signal 15 at step 100"),
        ("whole", "q1", "done", "completed"), ("whole", "q2", "pending", "completed")]
for group, point, _, summary in rows:
    d = os.path.join(src, group, point)
    os.makedirs(d)
    for name in ("point.toml", "profile.toml", "profiles.csv", "final.config", "checkpoint.dem2d"):
        with open(os.path.join(d, name), "w") as f:
            f.write(f"{group}/{point}/{name}\n")
    with open(os.path.join(d, "summary.toml"), "w") as f:
        f.write(f"status = '{summary}'\n")
with open(os.path.join(src, "plan.toml"), "w") as f:
    f.write("name = 'made-up'\n")
with open(os.path.join(src, "campaign.csv"), "w") as f:
    f.write("group,point,status,detail\n" + "".join(f"{g},{p},{s},\n" for g, p, s, _ in rows))
# a stale final.config from an earlier copy, at a point that is no longer the chain's end
os.makedirs(os.path.join(dst, "chain", "p1"))
with open(os.path.join(dst, "chain", "p1", "final.config"), "w") as f:
    f.write("stale\n")

failures = []
def check(condition, what):
    if not condition:
        failures.append(what)

run = subprocess.run([sys.executable, script, src, dst], capture_output=True, text=True)
check(run.returncode == 0, f"exit status {run.returncode}: {run.stderr}")
for group, point, _, summary in rows:
    d = os.path.join(dst, group, point)
    for name in ("point.toml", "profile.toml", "profiles.csv", "summary.toml"):
        check(os.path.exists(os.path.join(d, name)) == (summary == "completed"), f"{group}/{point}/{name}")
    check(not os.path.exists(os.path.join(d, "checkpoint.dem2d")), f"{group}/{point}: checkpoint copied")
check(os.path.exists(os.path.join(dst, "chain", "p2", "final.config")), "unfinished chain's end lacks final.config")
check(not os.path.exists(os.path.join(dst, "chain", "p1", "final.config")), "stale final.config kept")
check(not any(os.path.exists(os.path.join(dst, "whole", p, "final.config")) for p in ("q1", "q2")),
      "a finished chain kept a final.config")
check(os.path.exists(os.path.join(dst, "campaign.csv")) and os.path.exists(os.path.join(dst, "plan.toml")),
      "plan.toml or campaign.csv not copied")
refused = subprocess.run([sys.executable, script, os.path.join(src, "chain"), dst], capture_output=True, text=True)
check(refused.returncode != 0 and "not a campaign directory" in refused.stderr, "a non-campaign directory accepted")
if failures:
    sys.exit("FAILED: " + "; ".join(failures))
print("compact_campaign: done points copied, final.config only at the unfinished chain's end")
