#!/usr/bin/env bash
# What a profile sample costs against a step, in instructions (callgrind: exact and unmoved by a
# campaign beside it, where timings on a shared machine are not; this VM has no hardware counters).
# Continues the committed decisive-campaign state (0.9, 0.9, seed 1) for 2.5 t0 with its own
# sample_interval, then reads the inclusive counts of takeSample (run/run_sampling.cpp) and Simulation::step().
# Usage: bench/sample_cost.sh [DEM2D]   (default build/release/drivers/dem2d; needs valgrind)
set -euo pipefail
cd "$(dirname "$0")/.."
dem2d=${1:-build/release/drivers/dem2d}
command -v valgrind >/dev/null || { echo "sample_cost: valgrind is not installed (apt-get install valgrind)"; exit 77; }
source bench/campaign_state.sh
point=$campaign_point state=$campaign_state
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
valgrind --tool=callgrind --callgrind-out-file="$work/cg.out" "$dem2d" run "$point/point.toml" \
  --set scene.initial_configuration="$state" --set measure.transient=0.5 --set measure.duration=2 \
  --set measure.max_duration=2 --set output.lammps_data=false --out "$work/run" -q > "$work/log" 2>&1
interval=$(sed -n 's/^sample_interval = \([0-9]*\).*/\1/p' "$point/point.toml")
read -r transient_end measure_end <<< "$(sed -n 's/.*transient to step \([0-9]*\), measurement to step \([0-9]*\).*/\1 \2/p' "$work/log")"
callgrind_annotate --inclusive=yes --threshold=100 "$work/cg.out" 2>/dev/null | /usr/bin/python3 -c '
import re, sys
interval, transient_end, steps = int(sys.argv[1]), int(sys.argv[2]), int(sys.argv[3])
counts, calls = {}, {}
text = sys.stdin.read()
for name in ("takeSample(dem2d::RunState", "Simulation::step()", "SlabProfiles::addSample", "sampleContacts",
             "MicrorheometerScene::sample", "contactOverlaps"):
    m = re.search(r"^\s*([\d,]+) \([^)]*\)\s+\S*dem2d::" + re.escape(name), text, re.M)
    counts[name] = int(m.group(1).replace(",", "")) if m else 0
samples = (steps - transient_end) // interval  # a sample every interval steps of the measurement
step = counts["Simulation::step()"] / steps
sample = counts["takeSample(dem2d::RunState"] / samples
print(f"a step: {step / 1e3:.0f} k instructions; a sample: {sample / 1e6:.2f} M (every {interval} steps)")
for name in ("SlabProfiles::addSample", "sampleContacts", "MicrorheometerScene::sample", "contactOverlaps"):
    print(f"  {name}: {counts[name] / samples / 1e6:.2f} M")
print(f"sampling costs {100 * sample / (interval * step):.1f} % of the step (in instructions)")
' "$interval" "$transient_end" "$measure_end"
