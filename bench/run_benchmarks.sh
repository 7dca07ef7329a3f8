#!/usr/bin/env bash
# Builds (release) and runs the benchmarks, 5 repetitions, keeping the JSON under bench/results/.
# Usage: bench/run_benchmarks.sh [extra Google Benchmark flags]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target bench_step
hash=$(git rev-parse --short HEAD 2>/dev/null || echo unknown)
out="bench/results/bench_step-${hash}.json"
./build/release/bench/bench_step --benchmark_repetitions=5 --benchmark_report_aggregates_only=true \
  --benchmark_out="$out" --benchmark_out_format=json "$@"
echo "results: $out"
