#!/bin/bash
# The decisive campaign (issue 22; docs/results/paper/PROTOCOL.md section 2, its frictionless group 2.5
# from its own file) across sessions. Each session's machine may be fresh, so the campaign is rebuilt
# from what the repository holds -- the binary of its commit (b88faf9: a later build computes another
# plan and the sweep refuses it) and the compact copy of its finished points (their final.config is
# what start_from reads) -- and goes on in two lanes in the order of
# docs/results/campaigns/decisive/README.md (the Y_m = -0.5 column first). Points running when the
# session ends resume from their checkpoints if the machine kept RUNS_DIR, and are lost if it is
# fresh; finished ones are kept by `compact`.
#
# Usage: scripts/decisive_campaign.sh start [RUNS_DIR]    build and install b88faf9 if missing, seed
#                                                          RUNS_DIR (default /work/runs), start the lanes
#                                                          (the order is RUNS_DIR/queue: edit it to reorder)
#        scripts/decisive_campaign.sh seed [RUNS_DIR]     the same without starting the lanes
#        scripts/decisive_campaign.sh status [RUNS_DIR]   the points and what runs now
#        scripts/decisive_campaign.sh compact [RUNS_DIR]  the finished points into the repository and
#                                                          the protocol's report and reread.md refreshed
#        scripts/decisive_campaign.sh pause|resume [RUNS_DIR]   kill -STOP / -CONT the lanes (timing)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
command=${1:?usage: $0 start|seed|status|compact|pause|resume [RUNS_DIR]}
runs=${2:-/work/runs}
commit=b88faf9
commit_f0=ec3eb3f  # where profiles/campaigns/decisive_f0.toml was written, before the group's first run
prefix=${DECISIVE_PREFIX:-/work/prefix/dec}
dem2d=$prefix/bin/dem2d
committed=$root/docs/results/campaigns/decisive
committed_f0=$root/docs/results/campaigns/decisive_f0
py=/usr/bin/python3
# The README's order (its deviations section), as `dem2d sweep --task` numbers: the Y_m = -0.5 column
# over seeds 1-4 first; then Y_m = Y_b condition by condition, all four seeds of one before the
# next (0.80, 0.95, 0.90: a run the steady rule rejects leaves a condition short of three otherwise),
# the tier check (README: its deviation of 13:33 UTC), task 0's aging and line points; the Y_m = +0.6
# column the same way; the layers. Tasks 0-17 are seeds 1-2 and 18-35 seeds 3-4, each seed in the order
# Y_b = 0.9, 0.8, 0.95 with Y_m = Y_b, -0.5, +0.6 (task 0 also holds the aging and line points).
# Then the frictionless group 2.5, its own campaign file (profiles/campaigns/decisive_f0.toml, written
# after b88faf9 with f = 0's settled mu_c; run by the same binary on b88faf9's other profiles): its
# tasks as f0:<task>, seed 1's three Y_m first.
queue_order="4 10 16 22 28 34 7 13 19 25 31 1
3 12 21 30 6 15 24 33 9 18 27 48 49 0
5 14 23 32 8 17 26 35 2 11 20 29
36 37 38 39 40 41 42 43 44 45 46 47
f0:0 f0:1 f0:2 f0:3 f0:4 f0:5 f0:6 f0:7 f0:8"

install_binary() {
    [ -x "$dem2d" ] && return
    local tree
    tree=$(mktemp -d)
    git -C "$root" worktree add --detach "$tree" "$commit" >/dev/null
    (cd "$tree" && cmake --preset release >/dev/null && cmake --build --preset release -j "$(nproc)" --target dem2d >/dev/null &&
        cmake --install build/release --prefix "$prefix" >/dev/null)
    git -C "$root" worktree remove --force "$tree"
}

seed_runs() {
    mkdir -p "$runs"
    # the campaign's profiles as they were at its commit (the plan names them)
    [ -d "$runs/profiles_dec" ] || { mkdir -p "$runs/profiles_dec" && git -C "$root" archive "$commit" profiles |
        tar -x -C "$runs/profiles_dec" --strip-components=1; }
    # the frictionless group's file as it was written after the campaign's commit (see queue_order),
    # at its own commit: a later edit would change its plan and the sweep would refuse the directory
    [ -f "$runs/profiles_dec/campaigns/decisive_f0.toml" ] ||
        git -C "$root" show "$commit_f0:profiles/campaigns/decisive_f0.toml" > "$runs/profiles_dec/campaigns/decisive_f0.toml"
    seed_campaign "$committed" "$runs/decisive"
    [ ! -d "$committed_f0" ] || seed_campaign "$committed_f0" "$runs/decisive_f0"
}

seed_campaign() { # COMMITTED RUN_DIR: the finished points of a compact copy back into a campaign directory
    mkdir -p "$2"
    [ ! -f "$1/plan.toml" ] || [ -f "$2/plan.toml" ] || cp "$1/plan.toml" "$2/"
    local summary point
    for summary in "$1"/*/*/summary.toml; do
        [ -f "$summary" ] || continue
        point=$(dirname "${summary#"$1"/}")
        [ -f "$2/$point/summary.toml" ] || { mkdir -p "$2/$point" && cp "$1/$point"/* "$2/$point/"; }
    done
}

lane_script() {
    cat <<EOF
#!/bin/bash
# one lane of the decisive campaign: the next task from queue (taken under a lock, so that two lanes
# never take the same one) until the queue is empty, one point at a time; the sweep skips a done point
# and resumes a checkpointed one. Editing queue reorders what has not started.
# Usage: lane.sh [PID]   first wait for process PID (a point an earlier lane left running)
cd "$runs"
[ -z "\${1:-}" ] || while kill -0 "\$1" 2>/dev/null; do sleep 20; done
while t=\$(flock queue.lock sh -c 'head -n 1 queue; sed -i 1d queue') && [ -n "\$t" ]; do
  echo "\$(date -u +%FT%TZ) task \$t start"
  case "\$t" in
    f0:*) campaign=decisive_f0 task=\${t#f0:} ;;
    *) campaign=decisive task=\$t ;;
  esac
  "$dem2d" sweep profiles_dec/campaigns/\$campaign.toml --out \$campaign --jobs 1 --task "\$task" || echo "task \$t failed rc=\$?"
done
echo "\$(date -u +%FT%TZ) queue empty"
EOF
}

start_lane() { # LOG [PID]
    (cd "$runs" && nohup setsid nice -n 5 "$runs/lane.sh" "${@:2}" >> "$1" 2>&1 < /dev/null &)
}

# the lanes and any point an earlier lane left running (its own process group)
lane_groups() { pgrep -f "$runs/lane.sh|$dem2d (sweep|run|resume)" | xargs -r -n1 ps -o pgid= -p | sort -u | tr -d ' '; }

case "$command" in
    start)
        [ -z "$(lane_groups)" ] || { echo "lanes already running under $runs"; exit 1; }
        install_binary
        seed_runs
        lane_script > "$runs/lane.sh"
        chmod +x "$runs/lane.sh"
        # the whole order every time: the sweep skips a done task in a second, and a task that was
        # running when the last session ended (taken from the queue, left checkpointed) comes back
        tr ' ' '\n' <<< "$queue_order" > "$runs/queue"
        start_lane laneA.out
        start_lane laneB.out
        echo "lanes started under $runs (logs laneA.out, laneB.out; order in queue); $("$dem2d" --version)"
        ;;
    seed)
        install_binary
        seed_runs
        "$dem2d" sweep --status "$runs/decisive" | grep -vc pending | xargs echo "points done or begun:"
        ;;
    status)
        "$dem2d" sweep --status "$runs/decisive" | grep -v pending || true
        [ ! -f "$runs/decisive_f0/plan.toml" ] || "$dem2d" sweep --status "$runs/decisive_f0" | grep -v pending || true
        pgrep -af "dem2d (run|resume)" || echo "no point running"
        [ ! -s "$runs/queue" ] || echo "queued next: $(head -n 6 "$runs/queue" | tr '\n' ' ')..."
        ;;
    compact)
        PYTHONPATH=$root/python $py -m dem2d.compact "$runs/decisive" "$committed"
        # the sweep writes campaign.csv once a point of it ends: until then there is nothing to compact
        [ ! -f "$runs/decisive_f0/campaign.csv" ] || PYTHONPATH=$root/python $py -m dem2d.compact "$runs/decisive_f0" "$committed_f0"
        PYTHONPATH=$root/python:$root $py -m studies.decisive.decisive "$committed" --out "$committed/report" > /dev/null
        # properties 2-5 re-read with the realization spread measured so far (PROTOCOL.md section 5)
        PYTHONPATH=$root/python:$root $py -m studies.paper.reread --paper "$root/docs/results/paper" --campaigns "$(dirname "$committed")" \
            --decisive "$committed/report" --out "$root/docs/results/paper/reread.md" > /dev/null
        echo "compact copy and report refreshed under $committed (update its README's status)"
        ;;
    pause|resume)
        signal=$([ "$command" = pause ] && echo STOP || echo CONT)
        for group in $(lane_groups); do kill -"$signal" -- -"$group"; done
        ;;
    *)
        echo "unknown command $command" >&2
        exit 2
        ;;
esac
