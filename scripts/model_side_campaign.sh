#!/bin/bash
# The experiments of issue 40 (docs/results/paper/PROTOCOL-2.md section C,
# profiles/campaigns/model_side.toml) in two lanes, from a copy of the program and of the profiles
# made by `start` (rebuilds and edits never change a running campaign). Lane A runs the time step's
# (0.9, -0.5) chains, then its (0.9, 0.9) ones; lane B the wide band, the wall speeds and the width.
# The sweep resumes each point from its checkpoint; `compact` copies the finished points into
# docs/results/campaigns/model_side/.
# `seed4` runs C.2's fourth (0.9, -0.5) seed (model_side_seed4.toml, PROTOCOL-2's deviation of 15:10
# UTC) into RUNS_DIR_seed4, after the lanes.
# Usage: scripts/model_side_campaign.sh start|seed4|status|compact|pause|resume [RUNS_DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
command=${1:?usage: $0 start|seed4|status|compact|pause|resume [RUNS_DIR]}
runs=${2:-/work/runs/model_side}
prefix=${MODEL_SIDE_PREFIX:-/work/prefix/model_side}
dem2d=$prefix/bin/dem2d
campaign=$prefix/profiles/campaigns/model_side.toml
lane_a="0 2 4 1 3 5"
lane_b="6 9 12 7 10 13 8 11 14 15 16 17 18 19 20 21 22 23 24 25 26"
lane() {  # the tasks of one lane, one after the other, nice'd below interactive work
    for task in "$@"; do
        nice -n 19 "$dem2d" sweep "$campaign" --out "$runs" --task "$task" --quiet || echo "task $task: exit $?"
    done
}
case $command in
start)
    if [ ! -x "$dem2d" ]; then
        cmake --install "$root/build/release" --prefix "$prefix" > /dev/null
        mkdir -p "$prefix/profiles" && cp -r "$root/profiles/." "$prefix/profiles/"
    fi
    # the plan first (a job file, nothing run), so that the two lanes find the directory a campaign's
    "$dem2d" sweep "$campaign" --out "$runs" --emit parallel > /dev/null
    (lane $lane_a > "$runs.lane_a.log" 2>&1 &)
    (lane $lane_b > "$runs.lane_b.log" 2>&1 &)
    echo "lanes started: $runs.lane_a.log, $runs.lane_b.log"
    ;;
seed4)
    cp "$root/profiles/campaigns/model_side_seed4.toml" "$prefix/profiles/campaigns/"
    (nice -n 19 "$dem2d" sweep "$prefix/profiles/campaigns/model_side_seed4.toml" --out "${runs}_seed4" --quiet \
        > "${runs}_seed4.log" 2>&1 &)
    echo "seed 4 started: ${runs}_seed4.log"
    ;;
status)
    "$dem2d" sweep --status "$runs"
    if [ -d "${runs}_seed4" ]; then "$dem2d" sweep --status "${runs}_seed4"; fi
    ;;
compact)
    PYTHONPATH="$root/python" /usr/bin/python3 -m dem2d.compact "$runs" "$root/docs/results/campaigns/model_side"
    if [ -f "${runs}_seed4/campaign.csv" ]; then
        PYTHONPATH="$root/python" /usr/bin/python3 -m dem2d.compact "${runs}_seed4" "$root/docs/results/campaigns/model_side_seed4"
    fi
    ;;
pause) pkill -STOP -f "$dem2d" || true ;;
resume) pkill -CONT -f "$dem2d" || true ;;
*) echo "unknown command $command" >&2; exit 2 ;;
esac
