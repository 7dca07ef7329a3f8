#!/usr/bin/env bash
# Builds the manual: the reference pages generated from the program (docs/reference/generate.py), then
# Sphinx (MyST, the Read the Docs theme) with warnings as errors, into docs/_build/html (open
# docs/_build/html/index.html from the file system). Not furo: Debian's furo ships furo.js as an
# unbundled ES module, which fails to load in the browser (tests/manual_browser.sh caught it).
# Usage: scripts/build_manual.sh [DEM2D] [OUT_DIR]   (default build/release/drivers/dem2d, docs/_build/html)
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dem2d=${1:-$root/build/release/drivers/dem2d}
out=${2:-$root/docs/_build/html}
[ -x "$dem2d" ] || { echo "build_manual: no program at $dem2d (build it first: cmake --build --preset release)" >&2; exit 2; }
/usr/bin/python3 "$root/docs/reference/generate.py" "$dem2d" "$root/docs/reference/generated"
/usr/bin/python3 -m sphinx -W --keep-going -q -b html -d "$out/../doctrees" "$root/docs" "$out"
echo "manual: $out/index.html"
