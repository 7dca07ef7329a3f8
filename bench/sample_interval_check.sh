#!/usr/bin/env bash
# Does sampling less often move a measured value? Continues the committed decisive-campaign state
# (0.9, 0.9, seed 1; bench/states) for DURATION t0 twice, with a profile sample every 50 steps and
# every SPARSE steps: one trajectory (the sampling only observes), so every difference between the two
# runs' profiles and summaries is which instants they read. Prints the comparison (studies.speed_accuracy.sample_interval).
# Usage: bench/sample_interval_check.sh [DEM2D] [DURATION_t0] [SPARSE] [OUT_DIR]
#   (defaults build/release/drivers/dem2d, 1000, 200, a temporary directory)
set -euo pipefail
cd "$(dirname "$0")/.."
dem2d=${1:-build/release/drivers/dem2d}
duration=${2:-1000}
sparse=${3:-200}
source bench/campaign_state.sh
if [ -n "${4:-}" ]; then work=$4; mkdir -p "$work"; else work=$(mktemp -d); trap 'rm -rf "$work"' EXIT; fi
run() {  # interval, directory
    continue_campaign_state "$dem2d" "$2" --set measure.transient=1 --set measure.duration="$duration" \
        --set measure.max_duration="$duration" --set measure.blocks=20 --set measure.sample_interval="$1"
}
run 50 "$work/dense" & dense=$!
run "$sparse" "$work/sparse" & sparse_pid=$!
wait "$dense" && wait "$sparse_pid"
PYTHONPATH=python /usr/bin/python3 -m studies.speed_accuracy.sample_interval "$work/dense" "$work/sparse" --out "$work/comparison.md"
