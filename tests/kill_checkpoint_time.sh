#!/usr/bin/env bash
# A run killed without warning (SIGKILL: a machine taken back, an out-of-memory kill) resumes from its
# last periodic checkpoint, and its summary's wall_time_s counts the time spent before the kill that
# the checkpoint covers: it must exceed the resumed session's own time.
set -u
dem2d=$1
profile=$2
dir=$3
rm -rf "$dir"
"$dem2d" run "$profile" --quiet --out "$dir" --set measure.duration=120.0 --set output.plots=false \
  --set output.checkpoint_interval=2000 > "$dir.log" 2>&1 &
pid=$!
# past the preparation and the first periodic checkpoints, then killed
for _ in $(seq 1 300); do
  [ -s "$dir/checkpoint.dem2d" ] && break
  sleep 0.1
done
sleep 1
kill -KILL "$pid"
wait "$pid" 2> /dev/null
[ -s "$dir/checkpoint.dem2d" ] || { echo "no periodic checkpoint before the kill"; cat "$dir.log"; exit 1; }
"$dem2d" resume "$dir" --quiet > "$dir.resume.log" 2>&1 || { echo "resume failed"; cat "$dir.resume.log"; exit 1; }
session=$(sed -n 's/.*, \([0-9.]*\) s this session.*/\1/p' "$dir.resume.log")
[ -n "$session" ] || { echo "the resumed run did not report its session time"; cat "$dir.resume.log"; exit 1; }
/usr/bin/python3 - "$dir/summary.toml" "$session" <<'PY'
import sys, tomllib
total = tomllib.load(open(sys.argv[1], "rb"))["wall_time_s"]
session = float(sys.argv[2])
# the first session ran >= 1 s before the kill, its checkpoints at most 2000 steps (~0.1 s) apart
if not total > session + 0.5:
    sys.exit(f"wall_time_s {total} s does not count the time before the kill (resumed session: {session} s)")
print(f"killed and resumed: wall_time_s {total:.2f} s, of which {session:.2f} s after the resume")
PY
