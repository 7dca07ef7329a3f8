#!/usr/bin/env bash
# Quick start 1: set up, build (release) and run the quick campaign (profiles/campaigns/quick.toml)
# on every core: Lees-Edwards mu(I), shear cells for ell(Y_b), a short micro-rheometer ladder; then
# the analysis, a table and runs/quick/quick.png. Extra arguments go to `dem2d sweep`. Running it
# again continues (finished points are kept).
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" --target dem2d
dem2d=build/release/drivers/dem2d
$dem2d sweep profiles/campaigns/quick.toml --out runs/quick "$@"
# the quick points are short: the analysis uses the unsteady ones too, each named as such, and the
# table and figure mark them (the paper's study, docs/results/paper, uses steady points only)
$dem2d analyze runs/quick/mu_of_I/* runs/quick/ell_of_Y/* runs/quick/ladder/* --out runs/quick/analysis --quiet --include-unsteady
PYTHONPATH=python exec /usr/bin/python3 -m dem2d.plot_quick runs/quick
