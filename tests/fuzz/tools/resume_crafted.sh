#!/usr/bin/env bash
# Resumes every crafted checkpoint of tests/fuzz/regressions/resume (crafted-*) with each given dem2d,
# each wrapped into a checkpoint file (header and checksum) in a scratch run directory, and prints
# the exit codes side by side: a build that judges restored state refuses each with 5; issue 39's
# finding (8) was a build that ran them to 0 (or crashed, 139).
# Usage: tests/fuzz/tools/resume_crafted.sh DEM2D [DEM2D ...]
set -u
cd "$(dirname "$0")/../../.."
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
for input in tests/fuzz/regressions/resume/crafted-*; do
    line=$(basename "$input")
    for k in $(seq 1 $#); do
        dem2d=${!k}
        dir="$work/$k/$(basename "$input")"
        mkdir -p "$dir"
        /usr/bin/python3 - "$input" "$dir/checkpoint.dem2d" <<'PY'
import struct, sys
payload = open(sys.argv[1], "rb").read()
h = 0xcbf29ce484222325
for c in payload:
    h = ((h ^ c) * 0x100000001b3) & 0xffffffffffffffff
open(sys.argv[2], "wb").write(b"DEM2DCHK" + struct.pack("<IQ", 2, len(payload)) + payload + struct.pack("<Q", h))
PY
        timeout 120 "$dem2d" resume "$dir" --quiet > "$dir.log" 2>&1
        line="$line $?"
    done
    echo "$line"
done
