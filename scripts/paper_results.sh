#!/bin/bash
# The committed micro-rheometer results and the paper's figures from the campaigns' run directories
# (issue 13): compact copy into docs/results/campaigns/<name>/, dem2d analyze of every done point
# with its friction's calibration (no adjustable parameter), the campaign tables, the figures.
#
# Usage: scripts/paper_results.sh RUNS_DIR [DEM2D]
#   RUNS_DIR holds microrheometer_Ym/, _Hb/, _Hm/, _linearity/, _linearity_controlled/, _seed2/ (each
#   `dem2d sweep ... --out RUNS_DIR/<name>`; a missing one is skipped); DEM2D defaults to the
#   release build. Rerunning it on the committed directories themselves (RUNS_DIR =
#   docs/results/campaigns) redoes the analysis and figures only.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
runs=$(cd "$1" && pwd)
dem2d=${2:-$root/build/release/drivers/dem2d}
py=/usr/bin/python3
results=$root/docs/results/campaigns
cal4=../ell_of_Y/analysis_f0.4/calibration.toml
cal0=../ell_of_Y/analysis_f0.0/calibration.toml
for name in microrheometer_Ym microrheometer_Hb microrheometer_Hm microrheometer_linearity microrheometer_linearity_controlled microrheometer_seed2; do
    [ -f "$runs/$name/campaign.csv" ] || { echo "$name: no campaign.csv under $runs, skipped"; continue; }
    if [ "$runs/$name" != "$results/$name" ]; then
        PYTHONPATH="$root/python" $py -m dem2d.compact "$runs/$name" "$results/$name"
    fi
    cd "$results/$name"
    # every done point by friction (the calibration file paths are relative to this directory)
    f4=() f0=()
    for d in */*/; do
        [ -f "$d/summary.toml" ] || continue
        case $(grep -A3 '^\[contact\]' "$d/profile.toml" | grep '^friction' | tr -d ' ') in
            friction=0.0|friction=0) f0+=("${d%/}") ;;
            *) f4+=("${d%/}") ;;
        esac
    done
    [ ${#f4[@]} -gt 0 ] && "$dem2d" analyze "${f4[@]}" --calibration $cal4 --out analysis_f0.4 --no-plots -q
    [ ${#f0[@]} -gt 0 ] && "$dem2d" analyze "${f0[@]}" --calibration $cal0 --out analysis_f0.0 --no-plots -q
    PYTHONPATH="$root/python:$root" $py -m studies.paper.microrheometer_report . > /dev/null
    echo "$name: ${#f4[@]} point(s) at f = 0.4, ${#f0[@]} at f = 0 analysed; table.md, points.csv, ratio_vs_Ym.png"
    cd "$root"
done
PYTHONPATH="$root/python:$root" $py -m studies.paper.paper_figures --campaigns "$results" --out "$root/docs/results/paper"
# properties 2-5 re-read with the decisive campaign's realization spread (PROTOCOL.md section 5)
PYTHONPATH="$root/python:$root" $py -m studies.paper.reread --paper "$root/docs/results/paper" --campaigns "$results" \
    --decisive "$results/decisive/report" --out "$root/docs/results/paper/reread.md" > /dev/null
