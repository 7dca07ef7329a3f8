#!/usr/bin/env bash
# Quick start 2: set up, build (ci preset: warnings are errors) and run every test but the `slow`
# label (the manual is built and its tutorials run among them); the determinism and thread-team tests
# under ThreadSanitizer (tsan preset); then build the fuzz targets (clang, libFuzzer, ASan + UBSan) and run each for a few
# seconds (a fixed mutation seed) over the committed corpus and regression inputs (scripts/fuzz.sh runs them longer).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh --fuzz
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$(nproc)"
status=0
ctest --preset ci -j "$(nproc)" || status=1
# the determinism and thread-team tests under ThreadSanitizer (clang, libomp's Archer tool)
cmake --preset tsan >/dev/null
cmake --build --preset tsan -j "$(nproc)"
ctest --preset tsan -j "$(nproc)" || status=1
cmake --preset fuzz -DDEM2D_FUZZ_SECONDS=10 -DDEM2D_FUZZ_SEED=1 >/dev/null  # the same draw every time
cmake --build --preset fuzz -j "$(nproc)"
ctest --preset fuzz -j "$(nproc)" || status=1
exit $status
