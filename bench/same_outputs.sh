#!/usr/bin/env bash
# Is a change made for speed bitwise neutral? Continues the committed decisive-campaign state
# (0.9, 0.9, seed 1; bench/states) for DURATION t0 with two builds, every profile sample and
# output on, and compares what they wrote byte for byte: final.config, final.xyz, final.vtp, both
# profile files and timeseries.csv whole, summary.toml without the lines that name the build, the host or
# time the run (git, host, version, ns_per_particle_step, wall_*). Exits 0 when every file is the same, 1 otherwise (and names the
# files that differ). With one binary and two thread counts it checks that the thread count
# changes no output (the ctest bench.same-outputs-smoke).
# Usage: bench/same_outputs.sh OLD_DEM2D NEW_DEM2D [DURATION_t0] [OLD_THREADS] [NEW_THREADS]
#   (defaults 20 t0, 1 thread each)
set -euo pipefail
cd "$(dirname "$0")/.."
usage="usage: $0 OLD_DEM2D NEW_DEM2D [DURATION_t0] [OLD_THREADS] [NEW_THREADS]"
old=${1:?$usage}
new=${2:?$usage}
duration=${3:-20}
old_threads=${4:-1}
new_threads=${5:-1}
source bench/campaign_state.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {  # binary, directory, threads
    OMP_NUM_THREADS=$3 continue_campaign_state "$1" "$2" --set measure.transient=1 \
        --set measure.duration="$duration" --set measure.max_duration="$duration" > "$2.log" 2>&1
}
run "$old" "$work/old" "$old_threads" & old_pid=$!
run "$new" "$work/new" "$new_threads" & new_pid=$!
for side in old new; do
    pid=$old_pid
    [ "$side" = new ] && pid=$new_pid
    wait "$pid" || { echo "same_outputs: the $side run failed:" >&2; tail -n 5 "$work/$side.log" >&2; exit 2; }
done
# what names the build or times the run: it differs between any two builds or runs
untimed() { grep -Ev '^(git|host|version|ns_per_particle_step|wall_seconds_per_t0|wall_time_s) = ' "$1"; }
differ=0
for file in final.config final.xyz final.vtp profiles.csv profiles_blocks.csv timeseries.csv; do
    cmp -s "$work/old/$file" "$work/new/$file" || { echo "differs: $file"; differ=1; }
done
cmp -s <(untimed "$work/old/summary.toml") <(untimed "$work/new/summary.toml") ||
    { echo "differs: summary.toml"; diff <(untimed "$work/old/summary.toml") <(untimed "$work/new/summary.toml") | head -n 20; differ=1; }
[ "$differ" = 0 ] && echo "same outputs: $(ls "$work/new" | wc -l) files over $duration t0 (threads $old_threads and $new_threads), $("$new" --version) against $("$old" --version)"
exit "$differ"
