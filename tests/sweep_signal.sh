#!/usr/bin/env bash
# A campaign stopped by SIGTERM in the middle resumes with the same command and ends with the same
# campaign.csv as an uninterrupted sweep (timings aside: resume is bitwise, chains start from the
# same final states). Usage: sweep_signal.sh DEM2D CAMPAIGN WORK_DIR
set -u
dem2d=$1
campaign=$2
work=$3
rm -rf "$work" && mkdir -p "$work"
longer=(--set measure.duration=40.0)
"$dem2d" sweep "$campaign" --out "$work/whole" --quiet "${longer[@]}" || { echo "uninterrupted sweep failed"; exit 1; }
"$dem2d" sweep "$campaign" --out "$work/split" --jobs 2 "${longer[@]}" > "$work/split.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  grep -q "done in" "$work/split.log" 2>/dev/null && break
  sleep 0.1
done
sleep 0.5
kill -TERM "$pid"
wait "$pid"
code=$?
[ "$code" -eq 143 ] || { echo "expected exit code 143 after SIGTERM, got $code"; cat "$work/split.log"; exit 1; }
grep -q "checkpointed" "$work/split.log" || { echo "the driver did not report the checkpointed points"; exit 1; }
ls "$work"/split/*/*/checkpoint.dem2d > /dev/null 2>&1 || { echo "no point was left with a checkpoint"; exit 1; }
"$dem2d" sweep "$campaign" --out "$work/split" --quiet "${longer[@]}" || { echo "the resumed sweep failed"; exit 1; }
/usr/bin/python3 - "$work/whole/campaign.csv" "$work/split/campaign.csv" <<'PY'
import csv, sys
drop = {"wall_time_s", "ns_per_particle_step", "detail"}
def rows(path):
    with open(path) as f:
        return [{k: v for k, v in r.items() if k not in drop} for r in csv.DictReader(f)]
whole, split = rows(sys.argv[1]), rows(sys.argv[2])
if whole != split:
    for a, b in zip(whole, split):
        for k in a:
            if a[k] != b.get(k):
                print(f"{a['group']}/{a['point']}: {k}: {a[k]} (uninterrupted) vs {b.get(k)} (resumed)")
    sys.exit("campaign.csv differs after the interrupted sweep resumed")
print(f"SIGTERM and resume: {len(whole)} points, campaign.csv identical")
PY
