#!/usr/bin/env bash
# A/B of two bench_step binaries in one run: REPS rounds in the order old new, new old, old new, ...
# (ABBA), so that a slow minute of a shared machine falls on both, and so does whatever favours the
# second of two processes run back to back (on this VM the second was 20-30 % faster in two plain
# alternations, both ways round). It prints each benchmark's median real time per binary and
# new/old. Pause any campaign first (scripts/decisive_campaign.sh pause).
# Usage: bench/ab_compare.sh OLD_BENCH NEW_BENCH REPS [bench_step arguments...]
#   e.g. bench/ab_compare.sh /tmp/bench_old build/release/bench/bench_step 4 --sizes=2000,32000 \
#        --threads=1,2 --benchmark_filter='BM_rebuild_live/'
set -euo pipefail
[ $# -ge 3 ] || { sed -n '2,9p' "$0"; exit 2; }
old=$1 new=$2 reps=$3
shift 3
[ $((reps % 2)) -eq 0 ] || echo "ab_compare: an odd number of rounds runs old first once more than new: the order effect is not cancelled" >&2
for binary in "$old" "$new"; do [ -x "$binary" ] || { echo "ab_compare: $binary is not an executable" >&2; exit 2; }; done
rows=$(mktemp)
trap 'rm -f "$rows" "$rows.one" "$rows.err"' EXIT
for rep in $(seq "$reps"); do
    order="old new"
    [ $((rep % 2)) -eq 0 ] && order="new old"
    for side in $order; do
        binary=$old
        [ "$side" = new ] && binary=$new
        # the context header goes to stderr; a binary that fails (or matches no benchmark) is named
        "$binary" "$@" --benchmark_format=csv > "$rows.one" 2> "$rows.err" ||
            { echo "ab_compare: $binary failed:" >&2; tail -n 5 "$rows.err" >&2; exit 1; }
        grep '^"BM' "$rows.one" | sed "s/^/$side,$rep,/" >> "$rows" ||
            echo "ab_compare: $binary ran no benchmark of this filter" >&2
    done
done
/usr/bin/python3 - "$rows" "$reps" <<'EOF'
import csv, statistics, sys
times = {}
for side, rep, name, iterations, real, *rest in csv.reader(open(sys.argv[1])):
    if name.endswith(("_mean", "_median", "_stddev", "_cv", "_min", "_max")) or not real:
        continue  # a repetition's statistics rows, or a benchmark that stopped with an error
    times.setdefault(name, {}).setdefault(side, []).append(float(real))
print(f"{'benchmark':60s} {'old (median)':>14s} {'new (median)':>14s} {'new/old':>8s}   (ABBA rounds: {sys.argv[2]}; real time, the benchmark's unit)")
for name, sides in times.items():
    old, new = (statistics.median(sides.get(s, [float('nan')])) for s in ("old", "new"))
    print(f"{name:60s} {old:14.1f} {new:14.1f} {new / old:8.3f}")
EOF
