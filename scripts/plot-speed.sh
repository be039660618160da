#!/bin/sh
# The first natural frequency against the crank speed (docs/speed.md): for
# about twenty speeds n from 0 up to just below the lowest buckling speed of
# the case, `tmfreq sweep CASE --rpm n` over the case's sweep range, and the
# smallest and largest f1 over those angles; drawn as a band (min to max of
# f1 over the cycle) against n, with the frozen model's band (n = 0) as
# dashed lines, the lowest buckling speed (`tmfreq buckling`, refined
# between the angles) as a vertical line, and the case's `speed` if it has
# one.  f1 is the in-plane problem's (--plane in: the modes that carry the
# preload).
# The table goes to OUT.csv beside OUT.png (OUT.png's name with .csv):
#   rpm,f1_min_hz,f1_max_hz,angle_min_deg,angle_max_deg
# Usage: sh scripts/plot-speed.sh CASE OUT.png [TITLE [RPM_MAX]]
#   CASE needs a drive and a sweep range (its `sweep` record); RPM_MAX is the
#   top speed when the case buckles at no speed (default: twice the case's
#   `speed`, else 1000).  TMFREQ names the binary (default build/tmfreq, else
#   tmfreq on the PATH).
set -eu
# the shared line styles: beside this script, or installed as tmfreq-plot-palette
palette_sh=$(dirname "$0")/plot-palette.sh
[ -f "$palette_sh" ] || palette_sh=$(dirname "$0")/tmfreq-plot-palette
if [ $# -lt 2 ]; then
    echo "usage: sh scripts/plot-speed.sh CASE OUT.png [TITLE [RPM_MAX]]" >&2
    exit 1
fi
case_file=$1; png=$2; title=${3:-First natural frequency against crank speed}; rpmmax=${4:-}
bin=${TMFREQ:-build/tmfreq}
[ -x "$bin" ] || bin=tmfreq
csv=${png%.png}.csv
tmp=$(mktemp); trap 'rm -f "$tmp"' EXIT

# the lowest buckling speed over the cycle and its angle (stderr of buckling)
"$bin" buckling "$case_file" > /dev/null 2> "$tmp"
set -- $(sed -n 's/.*lowest buckling speed \([0-9.e+-]*\) rpm at crank angle \([0-9.e+-]*\) deg.*/\1 \2/p' "$tmp")
nb=${1:-}; nb_deg=${2:-}
if [ -n "$nb" ]; then
    top=$nb
else
    top=${rpmmax:-$(sed -n 's/^[ \t]*speed[ \t]*,[ \t]*\([0-9.eE+]*\).*/\1/p' "$case_file" | awk 'NR == 1 && $1 > 0 { print 2 * $1 }')}
    top=${top:-1000}
fi

# f1's extremes over the cycle at each speed: 0, 5 %, ..., 90 % of the top
# speed, then 95, 98 and 99 % (f1 falls fastest near the buckling speed); a
# speed at which a sampled angle buckles (exit 5) is left out
echo "rpm,f1_min_hz,f1_max_hz,angle_min_deg,angle_max_deg" > "$csv"
for pc in 0 5 10 15 20 25 30 35 40 45 50 55 60 65 70 75 80 85 90 95 98 99; do
    n=$(awk -v t="$top" -v p="$pc" 'BEGIN { printf "%.6g", t * p / 100 }')
    if "$bin" sweep "$case_file" --rpm "$n" --modes 1 --plane in > "$tmp" 2> /dev/null; then
        awk -F, -v n="$n" 'NR > 1 && $2 != "" {
                if (lo == "" || $2 + 0 < lo) { lo = $2 + 0; alo = $1 }
                if (hi == "" || $2 + 0 > hi) { hi = $2 + 0; ahi = $1 } }
            END { if (lo != "") printf "%s,%.15g,%.15g,%s,%s\n", n, lo, hi, alo, ahi }' "$tmp" >> "$csv"
    fi
done
if [ "$(wc -l < "$csv")" -lt 3 ]; then
    echo "plot-speed.sh: $case_file: fewer than two speeds could be swept" >&2
    exit 1
fi
# the frozen band, the axis ranges, the buckling line
set -- $(awk -F, 'NR == 2 { f0 = $2; f1 = $3 } NR > 1 { if ($3 > hi) hi = $3 }
    END { printf "%.10g %.10g %.10g\n", f0, f1, hi }' "$csv")
flo=$1; fhi=$2; ymax=$3
gp_buck=
if [ -n "$nb" ]; then
    gp_buck=$(printf 'set arrow from %s, graph 0 to %s, graph 1 nohead ls 2 lw 2\nset label "lowest buckling speed %.0f rpm\\n(crank angle %.1f deg)" at %s, graph 0.72 right offset -1, 0 tc rgb "#d62728"' \
        "$nb" "$nb" "$nb" "$nb_deg" "$nb")
fi
# the case's own running speed, marked when it is in range
run=$(sed -n 's/^[ \t]*speed[ \t]*,[ \t]*\([0-9.eE+]*\).*/\1/p' "$case_file" | head -n 1)
gp_run=
if [ -n "$run" ] && awk -v r="$run" -v t="$top" 'BEGIN { exit !(r > 0 && r < t) }'; then
    gp_run=$(printf 'set arrow from %s, graph 0 to %s, graph 1 nohead ls 19 lw 1\nset label "case speed %s rpm" at %s, graph 0.97 left offset 0.5, 0 tc rgb "#555555"' \
        "$run" "$run" "$run" "$run")
fi
xmax=$(awk -v t="$top" 'BEGIN { printf "%.10g", t * 1.04 }')

gnuplot <<GP
set terminal pngcairo size 1000,600 font ",11" noenhanced
set output "$png"
set datafile separator ","
$(sh "$palette_sh")
set title "$title"
set xlabel "crank speed (rev/min)"
set ylabel "first natural frequency f1 (Hz)"
set xrange [0:$xmax]
set yrange [0:$ymax * 1.1]
set grid xtics ytics
set key left bottom box opaque
$gp_buck
$gp_run
set style fill transparent solid 0.25 noborder
plot "$csv" using 1:2:3 skip 1 with filledcurves ls 1 title "f1 over the crank cycle (min to max)", \
     "" using 1:3 skip 1 with linespoints ls 1 title sprintf("largest f1 over the cycle"), \
     "" using 1:2 skip 1 with linespoints ls 3 title sprintf("smallest f1 over the cycle"), \
     $flo with lines ls 19 lw 1 title sprintf("frozen model (0 rpm): %.2f to %.2f Hz", $flo, $fhi), \
     $fhi with lines ls 19 lw 1 notitle
GP
