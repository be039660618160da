#!/bin/sh
# Draw a `tmfreq shape` CSV: the undeformed linkage (grey) and the mode shape
# (displacements magnified to 12% of the largest extent of the linkage).
# Usage: sh scripts/plot-shape.sh SHAPE.csv OUT.png [TITLE]
set -eu
csv=$1; png=$2; title=${3:-Mode shape}
tmp=$(mktemp); trap 'rm -f "$tmp"' EXIT
# one gnuplot data block per link: x y xdef ydef (blank line between links)
awk -F, 'NR == 1 { next }
         { n++; L[n] = $1; X[n] = $3; Y[n] = $4; DX[n] = $5; DY[n] = $6
           if (n == 1 || $3 < xmin) xmin = $3; if (n == 1 || $3 > xmax) xmax = $3
           if (n == 1 || $4 < ymin) ymin = $4; if (n == 1 || $4 > ymax) ymax = $4 }
         END { ext = xmax - xmin; if (ymax - ymin > ext) ext = ymax - ymin; a = 0.12 * ext
               for (i = 1; i <= n; i++) {
                   if (i > 1 && L[i] != L[i - 1]) printf "\n"
                   printf "%.10g %.10g %.10g %.10g\n", X[i], Y[i], X[i] + a * DX[i], Y[i] + a * DY[i] } }' \
    "$csv" > "$tmp"
gnuplot <<GP
set terminal pngcairo size 900,700 font ",11" noenhanced
set output "$png"
set title "$title"
set xlabel "x (m)"
set ylabel "y (m)"
set size ratio -1
set grid
set key bottom right
plot "$tmp" using 1:2 with lines lw 3 lc rgb "#999999" title "undeformed", \
     "$tmp" using 3:4 with lines lw 2 lc rgb "#c0392b" title "mode shape (magnified)"
GP
