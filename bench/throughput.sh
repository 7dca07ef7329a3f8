#!/usr/bin/env bash
# Campaign throughput on this machine: grain-steps per second of one single-thread run alone, of
# two single-thread runs at once (what a sweep does: `dem2d sweep` runs one point per core), and
# of one run on two threads, for the paper's cell and for 32k sheared grains (bench_step's
# BM_step_cell and BM_step/32000, the fastest double SIMD variant). Repetitions alternate; medians.
# Usage: bench/throughput.sh [repetitions]   Results: bench/results/throughput.json
set -euo pipefail
cd "$(dirname "$0")/.."
reps=${1:-3}
cmake --preset release >/dev/null && cmake --build --preset release -j "$(nproc)" --target bench_step dem2d >/dev/null
bench=$PWD/build/release/bench/bench_step
kernel=$(./build/release/drivers/dem2d kernels | awk '/^hooke f > 0 double/ {print $NF}')
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {  # filter threads output: one bench_step run, its ns/particle-step
  OMP_NUM_THREADS=$2 OMP_WAIT_POLICY=passive $bench --sizes=32000 --threads="$2" --benchmark_filter="$1" \
    --benchmark_min_time=2 --benchmark_format=json > "$3" 2>/dev/null
}
declare -A ns
for rep in $(seq "$reps"); do
  for case in "cell:BM_step_cell/$kernel/threads" "32k:BM_step/$kernel/32000/threads"; do
    name=${case%%:*}; filter=${case#*:}
    run "$filter:1/" 1 "$work/one.json"
    run "$filter:1/" 1 "$work/a.json" & run "$filter:1/" 1 "$work/b.json" & wait
    run "$filter:2/" 2 "$work/two.json"
    ns[$name]+=$(/usr/bin/python3 -c '
import json, sys
ns = [json.load(open(f))["benchmarks"][0]["ns_per_particle_step"] for f in sys.argv[1:]]
print(f"{ns[0]},{ns[1]},{ns[2]},{ns[3]}")' "$work/one.json" "$work/a.json" "$work/b.json" "$work/two.json")" "
  done
done
/usr/bin/python3 - "$kernel" "$reps" "${ns[cell]}" "${ns[32k]}" <<'PY'
import datetime, json, platform, statistics, subprocess, sys
kernel, reps = sys.argv[1], int(sys.argv[2])
cpu = next((l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name")), "?")
out = {"date": datetime.date.today().isoformat(), "cpu": cpu, "host": platform.node(), "kernel": kernel,
       "repetitions": reps, "cores": 2,
       "git": subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()}
for name, text in zip(["paper's cell (2000 grains)", "32k sheared grains"], sys.argv[3:5]):
    rows = [[float(v) for v in r.split(",")] for r in text.split()]
    one = statistics.median(1e9 / r[0] for r in rows)                   # grain-steps/s, one run alone
    concurrent = statistics.median(1e9 / r[1] + 1e9 / r[2] for r in rows)  # two single-thread runs at once
    threads = statistics.median(1e9 / r[3] for r in rows)               # one run on two threads
    out[name] = {"grain_steps_per_s_one_run": one, "grain_steps_per_s_two_concurrent_runs": concurrent,
                 "grain_steps_per_s_two_threads": threads, "concurrent_over_one": concurrent / one,
                 "two_threads_over_one": threads / one, "ns_per_particle_step": rows}
json.dump(out, open("bench/results/throughput.json", "w"), indent=1)
for name in ["paper's cell (2000 grains)", "32k sheared grains"]:
    r = out[name]
    print(f"{name}: one run {r['grain_steps_per_s_one_run']:.3g} grain-steps/s; two concurrent single-thread runs "
          f"{r['grain_steps_per_s_two_concurrent_runs']:.3g} ({r['concurrent_over_one']:.2f}x); one run on two "
          f"threads {r['grain_steps_per_s_two_threads']:.3g} ({r['two_threads_over_one']:.2f}x)")
PY
