#!/bin/sh
# The main job on a bundled case: check the four-bar, sweep it over the crank
# cycle, and plot its natural frequencies against the crank angle.
# Usage: sh scripts/demo.sh [build/tmfreq]      Writes out/fourbar-sweep.{csv,png}
set -eu
bin=${1:-build/tmfreq}
case=cases/fourbar.csv
mkdir -p out
"$bin" check "$case"
echo
echo "sweeping $case over its crank cycle ..."
"$bin" sweep "$case" > out/fourbar-sweep.csv
head -n 4 out/fourbar-sweep.csv
echo "... ($(($(wc -l < out/fourbar-sweep.csv) - 1)) angles) -> out/fourbar-sweep.csv"
if command -v gnuplot >/dev/null 2>&1; then
    sh scripts/plot-sweep.sh out/fourbar-sweep.csv out/fourbar-sweep.png "Four-bar linkage: natural frequencies over the crank cycle"
    echo "plot -> out/fourbar-sweep.png"
else
    echo "gnuplot not found: no plot (sh scripts/install-deps.sh installs it)" >&2
fi
