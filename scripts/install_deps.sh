#!/usr/bin/env bash
# Installs, from Debian's packages, whatever dem2d needs that is missing. Idempotent.
# --fuzz: also what the fuzz targets need (clang, its libFuzzer and sanitizer runtimes, libomp).
set -euo pipefail

packages=(
  g++ cmake make git pkg-config
  libeigen3-dev libxsimd-dev xtl-dev
  doctest-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev libfmt-dev
  python3-numpy python3-matplotlib python3-scipy
  python3-pytest mypy python3-ase python3-vtk9  # the Python package's tests (python/)
  chromium  # the dashboard's and the manual's browser tests
  python3-sphinx python3-myst-parser python3-sphinx-rtd-theme  # the manual (docs/, scripts/build_manual.sh)
)
if [ "${1:-}" = "--fuzz" ]; then
  packages+=(clang-14 libclang-rt-14-dev libomp-14-dev)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
