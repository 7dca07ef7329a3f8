#!/usr/bin/env bash
# Builds (release) and runs the benchmarks, 5 repetitions, keeping the JSON under bench/results/.
# Usage: bench/run_benchmarks.sh [--laws] [extra Google Benchmark flags]
#   (default) the whole suite: bench/results/bench_step-<commit>.json, what the dashboard's summary,
#             targets and history read
#   --laws    Hooke and Hertz side by side (issue 27): the double SIMD step and pair kernel at 2000
#             and 32000 grains and the paper's cell, one thread, both frictions, the two laws'
#             repetitions alternating; bench/results/bench_laws-<commit>.json, the contact-law panel
set -euo pipefail
cd "$(dirname "$0")/.."
kind=step
args=()
if [ "${1:-}" = "--laws" ]; then
  shift
  kind=laws
  args=(--sizes=2000,32000 --threads=1 --benchmark_enable_random_interleaving=true
        "--benchmark_filter=^BM_(step|pairs)/h(ooke|ertz)\.(coulomb|frictionless)\.simd-avx2/(2000|32000)(/threads:1)?/real_time$|^BM_step_cell/h(ooke|ertz)\.coulomb\.simd-avx2/threads:1/real_time$")
fi
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target bench_step
hash=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
out="bench/results/bench_${kind}-${hash}.json"
./build/release/bench/bench_step --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$out" --benchmark_out_format=json "${args[@]}" "$@"
echo "results: $out"
