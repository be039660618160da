#!/bin/sh
# Campbell-style diagram from a `tmfreq sweep` CSV: each mode's frequency
# range over the crank cycle as a horizontal band, and the running-speed
# harmonics f = k n / 60 as lines; where a line crosses a band, harmonic k
# can excite that mode (the bands of `tmfreq critical`).
# Usage: sh scripts/plot-campbell.sh SWEEP.csv OUT.png RPM_MAX [HARMONICS] [TITLE]
set -eu
csv=$1; png=$2; rpmmax=$3; nh=${4:-4}; title=${5:-Campbell diagram (frozen-configuration model)}
objs=$(awk -F, -v rpm="$rpmmax" 'NR == 1 { nm = NF - 1; next }
    { for (i = 2; i <= NF; i++) { if ($i == "") continue
        if (!(i in lo) || $i < lo[i]) lo[i] = $i; if (!(i in hi) || $i > hi[i]) hi[i] = $i } }
    END { for (i = 2; i <= nm + 1; i++) {
            printf "set object %d rect from 0,%.10g to %.10g,%.10g fc rgb \"#3498db\" fs transparent solid 0.35 noborder\n", i, lo[i], rpm, hi[i]
            printf "set label %d \"mode %d\" at %.10g,%.10g front\n", i, i - 1, rpm * 0.01, (lo[i] + hi[i]) / 2 } }' "$csv")
fmax=$(awk -F, 'NR > 1 { for (i = 2; i <= NF; i++) if ($i != "" && $i > m) m = $i } END { print m * 1.1 }' "$csv")
gnuplot <<GP
set terminal pngcairo size 1000,700 font ",11" noenhanced
set output "$png"
set title "$title"
set xlabel "crank speed (rev/min)"
set ylabel "frequency (Hz)"
set xrange [0:$rpmmax]
set yrange [0:$fmax]
set grid
set key outside right top
$objs
plot for [k=1:$nh] k*x/60 with lines lw 2 title sprintf("harmonic %d", k)
GP
