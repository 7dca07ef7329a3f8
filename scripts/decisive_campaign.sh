#!/bin/bash
# The decisive campaign (issue 22; docs/results/paper/PROTOCOL.md section 2) across sessions: each
# session's machine is fresh, so the campaign is rebuilt from what the repository holds -- the
# binary of its commit (b88faf9: a later build computes another plan and the sweep refuses it) and
# the compact copy of its finished points (their final.config is what start_from reads) -- and goes
# on in two lanes in the order of docs/results/campaigns/decisive/README.md (the Y_m = -0.5 column
# first). Points running when the session ends are lost; finished ones are kept by `compact`.
#
# Usage: scripts/decisive_campaign.sh start [RUNS_DIR]    build and install b88faf9 if missing, seed
#                                                          RUNS_DIR (default /work/runs), start the lanes
#        scripts/decisive_campaign.sh seed [RUNS_DIR]     the same without starting the lanes
#        scripts/decisive_campaign.sh status [RUNS_DIR]   the points and what runs now
#        scripts/decisive_campaign.sh compact [RUNS_DIR]  the finished points into the repository and
#                                                          the protocol's report refreshed
#        scripts/decisive_campaign.sh pause|resume [RUNS_DIR]   kill -STOP / -CONT the lanes (timing)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
command=${1:?usage: $0 start|seed|status|compact|pause|resume [RUNS_DIR]}
runs=${2:-/work/runs}
commit=b88faf9
prefix=${DECISIVE_PREFIX:-/work/prefix/dec}
dem2d=$prefix/bin/dem2d
committed=$root/docs/results/campaigns/decisive
py=/usr/bin/python3
# the README's order: the Y_m = -0.5 column over seeds 1-4 first, then the rest in the plan's order
lane_a="4 10 16 22 28 34 0 3 6 9 12 15 18 21 24 27 30 33 36 38 40 42 44 46 48"
lane_b="7 13 19 25 31 1 2 5 8 11 14 17 20 23 26 29 32 35 37 39 41 43 45 47 49"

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
    mkdir -p "$runs/decisive"
    [ -f "$runs/decisive/plan.toml" ] || cp "$committed/plan.toml" "$runs/decisive/"
    local summary point
    for summary in "$committed"/*/*/summary.toml; do
        point=$(dirname "${summary#"$committed"/}")
        [ -f "$runs/decisive/$point/summary.toml" ] || { mkdir -p "$runs/decisive/$point" &&
            cp "$committed/$point"/* "$runs/decisive/$point/"; }
    done
}

lane_script() {
    cat <<EOF
#!/bin/bash
# one lane of the decisive campaign: the listed tasks in order, one point at a time (resumable)
cd "$runs"
for t in "\$@"; do
  echo "\$(date -u +%FT%TZ) task \$t start"
  "$dem2d" sweep profiles_dec/campaigns/decisive.toml --out decisive --jobs 1 --task "\$t" || echo "task \$t failed rc=\$?"
done
EOF
}

lane_groups() { pgrep -f "$runs/lane.sh" | xargs -r -n1 ps -o pgid= -p | sort -u | tr -d ' '; }

case "$command" in
    start)
        [ -z "$(lane_groups)" ] || { echo "lanes already running under $runs"; exit 1; }
        install_binary
        seed_runs
        lane_script > "$runs/lane.sh"
        chmod +x "$runs/lane.sh"
        # shellcheck disable=SC2086  # the lists are words
        (cd "$runs" && nohup setsid nice -n 5 "$runs/lane.sh" $lane_a >> laneA.out 2>&1 &)
        # shellcheck disable=SC2086
        (cd "$runs" && nohup setsid nice -n 5 "$runs/lane.sh" $lane_b >> laneB.out 2>&1 &)
        echo "lanes started under $runs (logs laneA.out, laneB.out); $("$dem2d" --version)"
        ;;
    seed)
        install_binary
        seed_runs
        "$dem2d" sweep --status "$runs/decisive" | grep -vc pending | xargs echo "points done or begun:"
        ;;
    status)
        "$dem2d" sweep --status "$runs/decisive" | grep -v pending || true
        pgrep -af "dem2d run" || echo "no point running"
        ;;
    compact)
        PYTHONPATH=$root/python $py -m dem2d.compact "$runs/decisive" "$committed"
        PYTHONPATH=$root/python $py -m dem2d.decisive "$committed" --out "$committed/report" > /dev/null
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
