#!/bin/sh
# Plot a `tmfreq sweep` CSV: every frequency column against the crank angle.
# Usage: sh scripts/plot-sweep.sh SWEEP.csv OUT.png [TITLE]
set -eu
csv=$1; png=$2; title=${3:-Natural frequencies over the crank cycle}
ncol=$(head -n 1 "$csv" | awk -F, '{print NF}')
gnuplot <<GP
set terminal pngcairo size 1000,650 font ",11" noenhanced
set output "$png"
set datafile separator ","
set key outside right top title "mode"
set title "$title"
set xlabel "crank angle (deg)"
set ylabel "natural frequency (Hz)"
set grid
set logscale y
set autoscale xfix
set format y "%g"
plot for [i=2:$ncol] "$csv" using 1:i skip 1 with lines lw 2 title sprintf("%d", i-1)
GP
