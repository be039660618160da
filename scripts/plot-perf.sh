#!/bin/sh
# Plot error against run time from the benchmark table (scripts/bench-report.sh).
# Usage: sh scripts/plot-perf.sh PERF.csv OUT.png
# One panel per case: relative error of mode 6 (solid) and the worst of modes
# 1-6 (thin, dotted) against the CPU time of a 360-angle sweep, log-log, for
# the transfer matrix method (labels: every other tolerance) and the finite
# elements (labels: elements per link; the sweep times of the fine meshes are
# extrapolated from the median time per configuration: column sweep_time).  The reference row (error 0 by
# construction) is not plotted.  The line at 1e-6 is the accuracy at which
# docs/performance.md compares the methods.
set -eu
csv=$1; png=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# column numbers from the header
col() { head -n 1 "$csv" | tr ',' '\n' | grep -n -x "$1" | cut -d: -f1; }
cc=$(col case); cm=$(col method); ct=$(col tol); ce=$(col elements)
cs=$(col sweep_s); c6=$(col err6); cx=$(col err_max)
cases=$(awk -F, -v c="$cc" 'NR > 1 && !seen[$c]++ { print $c }' "$csv")
n=0
plots=""
for k in $cases; do
    n=$((n + 1))
    for meth in tmm fem; do
        awk -F, -v c="$cc" -v m="$cm" -v k="$k" -v want="$meth" -v t="$ct" -v e="$ce" \
            -v s="$cs" -v e6="$c6" -v ex="$cx" \
            'NR > 1 && $c == k && $m == want && $e6 + 0 > 0 {
                 x = int(-log($t) / log(10) + 0.5)   # TMM: label every other tolerance
                 lab = want == "tmm" ? (x % 2 == 0 ? sprintf("%g", $t) : "") : sprintf("%d", $e)
                 printf "%s %s %s \"%s\"\n", $s, $e6, $ex, lab }' "$csv" > "$tmp/$n.$meth"
    done
done
ncase=$n
rows=$(( (ncase + 1) / 2 ))
{
    echo 'set terminal pngcairo size 1400,'$((rows * 520))' font ",10" noenhanced'
    echo "set output \"$png\""
    echo "set multiplot layout $rows,2 title \"tmfreq: relative error against CPU time of a 360-angle sweep (CPU-time medians; FEM sweep times of the fine meshes extrapolated)\""
    echo 'set logscale xy'
    echo 'set format x "%.0e"; set format y "%.0e"'
    echo 'set grid'
    echo 'set offsets graph 0.04, graph 0.04, 0, 0'
    echo 'set xlabel "CPU time per 360-angle sweep (s)"'
    echo 'set ylabel "relative error"'
    echo 'set key at graph 0.98, graph 0.42 right top box opaque'
    echo 'set yrange [1e-16:10]'
    n=0
    for k in $cases; do
        n=$((n + 1))
        name=$(basename "$k" .csv)
        echo "set title \"$name\""
        echo "plot 1e-6 with lines lc rgb 'gray40' dt 2 title '1e-6', \\"
        echo "  '$tmp/$n.tmm' using 1:2 with linespoints lw 2 pt 7 lc rgb '#1f77b4' title 'TMM mode 6 (label: tol)', \\"
        echo "  '$tmp/$n.tmm' using 1:3 with linespoints lw 1 dt 3 pt 6 lc rgb '#1f77b4' title 'TMM worst of 1-6', \\"
        echo "  '$tmp/$n.tmm' using 1:2:4 with labels offset char 0,0.8 font ',7' tc rgb '#1f77b4' notitle, \\"
        echo "  '$tmp/$n.fem' using 1:2 with linespoints lw 2 pt 5 lc rgb '#d62728' title 'FEM mode 6 (label: elements/link)', \\"
        echo "  '$tmp/$n.fem' using 1:3 with linespoints lw 1 dt 3 pt 4 lc rgb '#d62728' title 'FEM worst of 1-6', \\"
        echo "  '$tmp/$n.fem' using 1:2:4 with labels offset char 0,-0.9 font ',8' tc rgb '#d62728' notitle"
    done
    echo 'unset multiplot'
} > "$tmp/plot.gp"
gnuplot "$tmp/plot.gp"
