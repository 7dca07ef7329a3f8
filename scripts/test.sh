#!/usr/bin/env bash
# Quick start 2: set up, build (ci preset: warnings are errors) and run every test but the `slow` label.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
cmake --preset ci >/dev/null
cmake --build --preset ci -j "$(nproc)"
exec ctest --preset ci -j "$(nproc)"
