#!/usr/bin/env bash
# Quick start 1: set up, build (release) and run the default profile. Extra arguments go to `dem2d run`.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)"
exec ./build/release/drivers/dem2d run profiles/default.toml "$@"
