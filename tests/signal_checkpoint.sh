#!/usr/bin/env bash
# SIGTERM makes a run write a checkpoint and its outputs and exit with 128 + 15; resume finishes it.
set -u
dem2d=$1
profile=$2
dir=$3
rm -rf "$dir"
"$dem2d" run "$profile" --quiet --out "$dir" --set measure.duration=200.0 --set output.plots=false > "$dir.log" 2>&1 &
pid=$!
# wait until the run is past its preparation, then stop it
for _ in $(seq 1 100); do
  grep -q "transient to step" "$dir.log" 2>/dev/null && break
  sleep 0.1
done
sleep 0.5
kill -TERM "$pid"
wait "$pid"
code=$?
[ "$code" -eq 143 ] || { echo "expected exit code 143 after SIGTERM, got $code"; cat "$dir.log"; exit 1; }
[ -s "$dir/checkpoint.dem2d" ] || { echo "no checkpoint after SIGTERM"; exit 1; }
/usr/bin/python3 -c 'import sys, tomllib; sys.exit(0 if tomllib.load(open(sys.argv[1], "rb"))["status"].startswith("interrupted by signal 15") else 1)' "$dir/summary.toml" || { echo "summary does not say interrupted"; exit 1; }
"$dem2d" resume "$dir" --quiet --stop-after-step 1 > "$dir.resume.log" 2>&1 || { echo "resume failed"; cat "$dir.resume.log"; exit 1; }
grep -q "resuming" "$dir.resume.log" || { echo "resume did not resume"; exit 1; }
echo "SIGTERM checkpoint and resume: ok"
