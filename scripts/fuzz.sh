#!/usr/bin/env bash
# Builds the fuzz targets (the `fuzz` preset: clang, libFuzzer, ASan + UBSan) and runs each for
# SECONDS (default 60, a new mutation seed each time) over the committed corpus (tests/fuzz/corpus) and regression inputs
# (tests/fuzz/regressions). A crashing, hanging or leaking input is written to
# build/fuzz/tests/fuzz/artifacts/<target>-*; keep it as a regression input once fixed.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(profile profile_schema campaign configuration lammps_data checkpoint resume profiles_csv)
./scripts/install_deps.sh --fuzz
cmake --preset fuzz -DDEM2D_FUZZ_SECONDS="$seconds" -DDEM2D_FUZZ_SEED=0 >/dev/null  # a new draw each run
cmake --build --preset fuzz -j "$(nproc)" >/dev/null
failed=0
for t in "${targets[@]}"; do
  log="build/fuzz/tests/fuzz/fuzz_${t}.log"
  if ctest --test-dir build/fuzz -R "^fuzz\.${t}\$" -V >"$log" 2>&1; then
    echo "fuzz ${t}: ${seconds} s, no finding ($(grep -ho 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo '?') runs)"
  else
    echo "fuzz ${t}: FINDING, see $log and build/fuzz/tests/fuzz/artifacts/"
    failed=1
  fi
done
exit $failed
