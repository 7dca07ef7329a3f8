#!/usr/bin/env bash
# A sweep never removes what it did not write (issue 39): hostile group names are refused with nothing
# touched outside --out; a second sweep on the same --out is refused naming the first's pid; kill -9 of
# a sweep takes its points down (each checkpoints) and the same command resumes them; a directory
# without the campaign's mark is left alone; a damaged point and a finished point with a broken
# summary keep the user's files (moved aside, never deleted); a refused checkpoint (exit 5) is moved
# aside with its directory; a resume that fails on I/O (a full disk: a tmpfs, where this user may
# mount one) keeps its checkpoint and resumes once there is room.
# `--status` shows a point whose run is alive as running (with its progress and the campaign's remaining
# time), and the same point once its sweep was killed as checkpointed.
# Usage: sweep_safety.sh DEM2D CAMPAIGN_DIR WORK_DIR
set -u
dem2d=$1
campaigns=$2
work=$3
rm -rf "$work" && mkdir -p "$work"
cp "$campaigns/le.toml" "$work/"
fail() { echo "FAIL: $*"; exit 1; }

# 1. hostile names: refused as bad input (exit 1), nothing created or removed outside --out
mkdir -p "$work/victim" && echo keep > "$work/victim/data.txt"
for name in '../victim' '' '/tmp/victim-abs' '..' 'a/b' '.hidden'; do
  cat > "$work/hostile.toml" <<EOF
[campaign]
name = "hostile"
[[group]]
name = "$name"
base = "le.toml"
EOF
  "$dem2d" sweep "$work/hostile.toml" --out "$work/hostile-out" --quiet > "$work/hostile.log" 2>&1
  code=$?
  [ "$code" -eq 1 ] || fail "group name '$name': exit $code, expected 1 (bad input)"
  grep -q "name '$name'" "$work/hostile.log" || fail "group name '$name': the refusal does not name it"
  [ ! -e "$work/hostile-out" ] || fail "group name '$name': --out was created"
done
[ "$(cat "$work/victim/data.txt")" = keep ] || fail "a file outside --out changed"
[ ! -e /tmp/victim-abs ] || fail "an absolute group name created a directory"

# a one-point campaign, a few seconds long
cat > "$work/one.toml" <<'EOF'
[campaign]
name = "one"
set = { "output.plots" = false, "output.lammps_data" = false, "measure.duration" = 400.0, "output.checkpoint_interval" = 20000 }
[[group]]
name = "le"
base = "le.toml"
EOF
point="$work/out/le/point"
wait_for_checkpoint() {  # a running point with a checkpoint on the disk
  for _ in $(seq 1 300); do
    [ -s "$1/checkpoint.dem2d" ] && return 0
    sleep 0.1
  done
  fail "no checkpoint appeared in $1"
}

# 2. two sweeps on one --out: the second is refused (exit 7, the first's pid), the first goes on
"$dem2d" sweep "$work/one.toml" --out "$work/out" --quiet > "$work/first.log" 2>&1 &
first=$!
wait_for_checkpoint "$point"
"$dem2d" sweep "$work/one.toml" --out "$work/out" > "$work/second.log" 2>&1
code=$?
[ "$code" -eq 7 ] || { cat "$work/second.log"; fail "second sweep: exit $code, expected 7 (busy)"; }
grep -q "pid $first" "$work/second.log" || { cat "$work/second.log"; fail "the refusal does not name pid $first"; }
kill -0 "$first" 2> /dev/null || fail "the first sweep did not survive the second"
# --status tells the running point (its run's pid is alive and names it) from a resumable one
"$dem2d" sweep --status "$work/out" > "$work/status-running.log" 2>&1
grep -q "^le/point  *running  *[0-9]* % (step" "$work/status-running.log" ||
  { cat "$work/status-running.log"; fail "--status does not show the running point as running"; }
grep -q "^remaining: ~.* core-h at the measured" "$work/status-running.log" ||
  { cat "$work/status-running.log"; fail "--status gives no remaining time"; }

# 3. kill -9 of the sweep: its point gets SIGTERM, checkpoints and ends; the same command resumes it
child=$(pgrep -f "dem2d run le/point/point.toml" | head -1)
[ -n "$child" ] || fail "no running point found"
kill -9 "$first"
for _ in $(seq 1 100); do
  kill -0 "$child" 2> /dev/null || break
  sleep 0.1
done
kill -0 "$child" 2> /dev/null && fail "the point (pid $child) outlived its sweep killed by SIGKILL"
grep -q "interrupted by signal 15" "$point/run.log" || fail "the orphaned point did not checkpoint on SIGTERM"
"$dem2d" sweep --status "$work/out" > "$work/status-killed.log" 2>&1
grep -q "^le/point  *checkpointed" "$work/status-killed.log" ||
  { cat "$work/status-killed.log"; fail "--status shows the point of a killed sweep as other than checkpointed"; }
checkpoint_step=$(grep -o "interrupted by signal 15 at step [0-9]*" "$point/run.log" | tail -1 | grep -o "[0-9]*$")

# 4. (root only) a full disk during the resume: exit 6 with the system's reason, checkpoint kept
if [ "$(id -u)" -eq 0 ] && mkdir -p "$work/tmpfs" && mount -t tmpfs -o size=64m tmpfs "$work/tmpfs" 2> /dev/null; then
  trap 'umount "$work/tmpfs" 2> /dev/null' EXIT
  cp -a "$work/out" "$work/tmpfs/out"
  tpoint="$work/tmpfs/out/le/point"
  before=$(sha256sum "$tpoint/checkpoint.dem2d" | cut -d' ' -f1)
  # fill the disk but for ~100 kB: room for the sweep's own small files, not for the next checkpoint
  avail=$(df --output=avail -B1 "$work/tmpfs" | tail -1)
  dd if=/dev/zero of="$work/tmpfs/filler" bs=4096 count=$(( (avail - 100 * 1024) / 4096 )) 2> /dev/null
  "$dem2d" sweep "$work/one.toml" --out "$work/tmpfs/out" > "$work/full.log" 2>&1
  code=$?
  [ "$code" -eq 4 ] || { cat "$work/full.log"; fail "sweep on a full disk: exit $code, expected 4 (a failed point)"; }
  grep -q "exit 6: I/O failure" "$work/full.log" || { cat "$work/full.log"; fail "the point's I/O failure is not reported as exit 6"; }
  grep -q "checkpoint is kept" "$work/full.log" || fail "the sweep does not say the checkpoint is kept"
  [ "$(sha256sum "$tpoint/checkpoint.dem2d" | cut -d' ' -f1)" = "$before" ] || fail "the checkpoint changed on a full disk"
  [ ! -e "$work/tmpfs/out/.dem2d-superseded" ] || fail "an I/O failure made the sweep move the point aside"
  rm "$work/tmpfs/filler"
  "$dem2d" sweep "$work/one.toml" --out "$work/tmpfs/out" > "$work/freed.log" 2>&1 || { cat "$work/freed.log" "$tpoint/run.log"; fail "the resume after the disk was freed failed"; }
  grep -q "resuming .* at step $checkpoint_step" "$tpoint/run.log" || fail "the point did not resume from its checkpoint"
  umount "$work/tmpfs"
  trap - EXIT
else
  echo "skipped the full-disk case: needs root and a tmpfs mount"
fi

# finish the point here (it resumes from its checkpoint)
"$dem2d" sweep "$work/one.toml" --out "$work/out" --quiet || fail "the resumed sweep failed"
grep -q "resuming .* at step $checkpoint_step" "$point/run.log" || fail "the point did not resume from step $checkpoint_step"

# 5. a finished point whose summary.toml has a bad line: the user's files are kept
echo "my notes" > "$point/notes.txt"
echo "this is = = not toml" >> "$point/summary.toml"
"$dem2d" sweep "$work/one.toml" --out "$work/out" --quiet || fail "the sweep over a broken summary failed"
notes=$(find "$work/out" -name notes.txt)
[ -n "$notes" ] && [ "$(cat $notes)" = "my notes" ] || fail "the user's notes.txt was lost"
grep -q "status = 'completed'" "$point/summary.toml" || fail "the point was not finished again"

# 6. a damaged point (no summary, no checkpoint) is moved aside with the user's files, then redone
rm "$point/summary.toml" "$point/checkpoint.dem2d"
echo "more notes" > "$point/notes2.txt"
"$dem2d" sweep "$work/one.toml" --out "$work/out" > "$work/damaged.log" 2>&1 || { cat "$work/damaged.log"; fail "redoing a damaged point failed"; }
grep -q "moved aside to" "$work/damaged.log" || fail "the damaged point was not reported as moved aside"
[ "$(cat "$work"/out/.dem2d-superseded/le/point.*/notes2.txt | tail -1)" = "more notes" ] || fail "notes2.txt is not in the moved-aside copy"

# 7. a checkpoint that is refused (exit 5): the directory moved aside, the point redone
sed -i "s/status = 'completed'/status = 'running'/" "$point/summary.toml"
printf 'garbage' | dd of="$point/checkpoint.dem2d" bs=1 seek=100 conv=notrunc 2> /dev/null
"$dem2d" resume "$point" --quiet > /dev/null 2>&1
code=$?
[ "$code" -eq 5 ] || fail "resume of a corrupted checkpoint: exit $code, expected 5"
"$dem2d" sweep "$work/one.toml" --out "$work/out" > "$work/refused.log" 2>&1 || { cat "$work/refused.log"; fail "redoing a point with a refused checkpoint failed"; }
grep -q "its checkpoint was refused (exit 5" "$work/refused.log" || { cat "$work/refused.log"; fail "the refused checkpoint was not reported"; }
[ "$(ls -d "$work"/out/.dem2d-superseded/le/point.* | wc -l)" -ge 2 ] || fail "the refused checkpoint's directory was not kept"

# 8. a directory in the point's place that this campaign did not write: left alone, the point blocked
rm -rf "$work/out/le/point" && mkdir -p "$work/out/le/point" && echo "theirs" > "$work/out/le/point/theirs.txt"
"$dem2d" sweep "$work/one.toml" --out "$work/out" > "$work/foreign.log" 2>&1
code=$?
[ "$code" -eq 4 ] || { cat "$work/foreign.log"; fail "a foreign directory in a point's place: exit $code, expected 4"; }
grep -q "not written by this campaign" "$work/foreign.log" || fail "the foreign directory is not named as such"
[ "$(cat "$work/out/le/point/theirs.txt")" = theirs ] || fail "the foreign directory was touched"
echo "sweep safety: hostile names, two sweeps, kill -9, full disk, broken summary, damaged point, refused checkpoint, foreign directory: all hold"
