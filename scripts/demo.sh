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
"$bin" shape "$case" --mode 1 --angle 90 > out/fourbar-shape1.csv
"$bin" critical "$case" --rpm 0:60000 --harmonics 4 > out/fourbar-critical.csv
echo "critical speed bands (rev/min) -> out/fourbar-critical.csv:"
cat out/fourbar-critical.csv
if command -v gnuplot >/dev/null 2>&1; then
    sh scripts/plot-sweep.sh out/fourbar-sweep.csv out/fourbar-sweep.png "Four-bar linkage: natural frequencies over the crank cycle"
    sh scripts/plot-shape.sh out/fourbar-shape1.csv out/fourbar-shape1.png "Four-bar linkage at 90 deg: mode 1"
    sh scripts/plot-campbell.sh out/fourbar-sweep.csv out/fourbar-campbell.png 60000 4 "Four-bar linkage: Campbell diagram"
    echo "plots -> out/fourbar-sweep.png out/fourbar-shape1.png out/fourbar-campbell.png"
else
    echo "gnuplot not found: no plot (sh scripts/install-deps.sh installs it)" >&2
fi
