#!/bin/sh
# Plot a `tmfreq sweep` CSV: every frequency column against the crank angle.
# The frequency axis is linear when the plotted frequencies span less than a
# decade (a 19 % swing of one mode stays visible), logarithmic otherwise.
# The legend sits outside the plot, to the right of the curves.
# A `tmfreq sweep --track` CSV plots the same way: each curve is one tracked
# mode (the k-th lowest at the first angle, followed by its shape).
# Usage: sh scripts/plot-sweep.sh SWEEP.csv OUT.png [TITLE]
set -eu
# the shared line styles: beside this script, or installed as tmfreq-plot-palette
palette_sh=$(dirname "$0")/plot-palette.sh
[ -f "$palette_sh" ] || palette_sh=$(dirname "$0")/tmfreq-plot-palette
if [ $# -lt 2 ]; then
    echo "usage: sh scripts/plot-sweep.sh SWEEP.csv OUT.png [TITLE]" >&2
    exit 1
fi
csv=$1; png=$2; title=${3:-Natural frequencies over the crank cycle}
# columns, smallest and largest frequency, first and last angle
set -- $(awk -F, 'NR == 1 { nc = NF; next }
    { if (NR == 2) a0 = $1; a1 = $1
      for (i = 2; i <= NF; i++) if ($i != "") {
          if (lo == "" || $i + 0 < lo) lo = $i + 0
          if (hi == "" || $i + 0 > hi) hi = $i + 0 } }
    END { if (lo == "" || lo <= 0) { print "bad"; exit }
          print nc, lo, hi, a0, a1 }' "$csv")
if [ "$1" = bad ] || [ $# -ne 5 ]; then
    echo "plot-sweep.sh: $csv: no positive frequency to plot" >&2
    exit 1
fi
ncol=$1; lo=$2; hi=$3; a0=$4; a1=$5
# legend entries: "MODE  LOW-HIGH Hz (swing %)", one per column
titles=$(awk -F, 'NR == 1 { nc = NF; next }
    { for (i = 2; i <= NF; i++) if ($i != "") {
          if (!(i in lo) || $i + 0 < lo[i]) lo[i] = $i + 0
          if (!(i in hi) || $i + 0 > hi[i]) hi[i] = $i + 0 } }
    END { for (i = 2; i <= nc; i++)
              if (i in lo) printf "%s\"%d  %.4g-%.4g Hz (%.1f %%)\"", (i > 2 ? " " : ""), i - 1, lo[i], hi[i], 100 * (hi[i] - lo[i]) / lo[i]
              else printf "%s\"%d  (none)\"", (i > 2 ? " " : ""), i - 1 }' "$csv")
# y axis: linear below a decade (with 5 % margins), log otherwise; x tics
# every 30 deg over a full turn, else gnuplot's choice
axes=$(awk -v lo="$lo" -v hi="$hi" -v a0="$a0" -v a1="$a1" 'BEGIN {
    if (hi / lo < 10) {
        m = (hi - lo) * 0.05; if (m == 0) m = 0.05 * hi
        printf "unset logscale y\nset yrange [%.10g:%.10g]\n", lo - m < 0 ? 0 : lo - m, hi + m
        printf "set ylabel \"natural frequency (Hz, linear axis)\"\n"
    } else {
        printf "set logscale y\nset yrange [%.10g:%.10g]\n", lo / 1.15, hi * 1.15
        # tics at 1, 2 and 5 times the powers of ten in range
        printf "set ytics ("; sep = ""
        for (p = 10 ^ int(log(lo / 1.15) / log(10) - 1); p <= hi * 1.15; p *= 10)
            for (j = 1; j <= 3; j++) { v = p * (j == 1 ? 1 : j == 2 ? 2 : 5)
                if (v >= lo / 1.15 && v <= hi * 1.15) { printf "%s%.10g", sep, v; sep = ", " } }
        printf ")\n"
        printf "set ylabel \"natural frequency (Hz, logarithmic axis)\"\n"
    }
    span = a1 - a0; if (span < 0) span = -span
    if (span >= 180) printf "set xtics 30\n"
}')
gnuplot <<GP
set terminal pngcairo size 1100,600 font ",11" noenhanced
set output "$png"
set datafile separator ","
set key outside right top vertical Left reverse title "mode  range over the sweep (swing)" box
$(sh "$palette_sh")
array T[$((ncol - 1))] = [$(echo "$titles" | sed 's/" "/", "/g')]
set title "$title"
set xlabel "crank angle (deg, counter-clockwise from +x)"
$axes
set grid xtics ytics mytics
set autoscale xfix
set format y "%g"
set lmargin 10
plot for [i=2:$ncol] "$csv" using 1:i skip 1 with linespoints ls (i-2)%20+1 title T[i-1]
GP
