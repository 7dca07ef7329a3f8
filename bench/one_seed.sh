#!/usr/bin/env bash
# Time to science (issue 42): the wall time of one seed of the paper's study on this machine, from a
# measured fraction of it. The study is the decisive campaign's 16 seed-1 conditions (the 9 (Y_b, Y_m)
# points, the 4 wall-layer points, the 2 aging points and the second line width; their grains and steps
# from the committed summaries, docs/results/campaigns/decisive/). Measured: two campaign points run at
# once, as `dem2d sweep` runs them on two cores (the committed campaign state, bench/states, continued
# for DURATION t0 with the campaign's sampling and outputs), their step loop's ns/particle-step and
# their fixed cost (start and outputs); the study's wall time is the 16 points' cost laid on two
# cores longest first, as the sweep orders them. Nothing else may run beside it.
# Usage: bench/one_seed.sh [DEM2D] [DURATION_t0]   (defaults build/release/drivers/dem2d, 300)
# Results: bench/results/one_seed.json and one_seed.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
dem2d=${1:-build/release/drivers/dem2d}
duration=${2:-300}
source bench/campaign_state.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
run() {  # directory: the point, its process's wall time beside it (start and outputs included)
    local begin
    begin=$(date +%s.%N)
    OMP_NUM_THREADS=1 continue_campaign_state "$dem2d" "$1" --set measure.transient=1 \
        --set measure.duration="$duration" --set measure.max_duration="$duration" > "$1.log" 2>&1
    echo "$(date +%s.%N) - $begin" | bc > "$1.seconds"
}
run "$work/a" & a=$!
run "$work/b" & b=$!
wait "$a" && wait "$b"
/usr/bin/python3 - "$work/a" "$work/b" "$("$dem2d" --version | head -1)" "$duration" <<'PY'
import csv, json, os, sys, tomllib

measured = [tomllib.load(open(os.path.join(d, "summary.toml"), "rb")) for d in sys.argv[1:3]]
seconds = [float(open(d + ".seconds").read()) for d in sys.argv[1:3]]
ns = max(m["ns_per_particle_step"] for m in measured)  # the slower of the two lanes
# a point's fixed cost: its process's wall time less its step loop's (reading the state, writing the outputs)
fixed = max(t - m["wall_time_s"] for t, m in zip(seconds, measured))
campaign = "docs/results/campaigns/decisive"
rows = list(csv.DictReader(open(os.path.join(campaign, "campaign.csv"))))
study = [r for r in rows if (r["group"] == "Yb_Ym_s12" and r["point"].endswith("_seed1"))
         or (r["group"] == "layers" and r["point"].endswith("_seed1")) or r["group"] == "aging"
         or (r["group"] == "lines" and r["point"] == "line_width2.0")]
points = []
for r in study:
    s = tomllib.load(open(os.path.join(campaign, r["group"], r["point"], "summary.toml"), "rb"))
    cost = s["grains"] * s["steps"] * ns * 1e-9 + fixed
    points.append((r["group"] + "/" + r["point"], s["grains"], s["steps"], cost))
lanes = [0.0, 0.0]
for name, grains, steps, cost in sorted(points, key=lambda p: -p[3]):  # longest first (the sweep's order)
    lanes[lanes.index(min(lanes))] += cost
core_h = sum(p[3] for p in points) / 3600
wall_h = max(lanes) / 3600
lines = [f"one seed of the paper's study: {len(points)} points, {core_h:.2f} core-h, {wall_h:.2f} h of wall time on two cores",
         f"  measured: two campaign points at once for {sys.argv[4]} t0 each: {ns:.2f} ns/particle-step (the slower lane; "
         f"sampling and outputs on), {fixed:.1f} s fixed per point; {sys.argv[3]}",
         "  point                                                   grains      steps   cost (s)"]
lines += [f"  {name:55s} {grains:6d} {steps:10d} {cost:10.0f}" for name, grains, steps, cost in points]
text = "\n".join(lines)
print(text)
open("bench/results/one_seed.txt", "w").write(text + "\n")
json.dump({"points": len(points), "core_hours": core_h, "wall_hours_two_cores": wall_h, "ns_per_particle_step": ns,
           "fixed_seconds_per_point": fixed, "dem2d": sys.argv[3]}, open("bench/results/one_seed.json", "w"), indent=1)
PY
