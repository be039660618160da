#!/bin/sh
# Draw a `tmfreq shape` CSV: the undeformed linkage (grey) and the mode shape
# (red).  A mode shape has no absolute size: the displacements (scaled by
# tmfreq so that the largest is 1) are magnified so that the largest is drawn
# as 12 % of the linkage's extent, and the plot says so.  With the case file
# (--case) the joints are drawn too: hinges (open circles), welded joints
# (filled squares), ground joints (triangles; the drive joint named), clamped
# ends (black squares), slider guides (dashed line with a block), springs
# (stars) and lumped masses (discs, labelled in g or kg), with their names.
# The title gives the mode, its frequency and the crank angle when known:
# --mode, --freq, --angle, or --log FILE, the stderr of `tmfreq shape`
# ("CASE: mode K: F Hz").  The legend sits outside, right of the linkage.
# An out-of-plane mode (columns dz,twist: `shape` with out-of-plane data)
# is drawn in an oblique view: dz along the diagonal up and right, the
# title says so (the twist is not drawn).
# Usage: sh scripts/plot-shape.sh [--case CASE.csv] [--mode K] [--freq HZ]
#            [--angle DEG] [--log FILE] SHAPE.csv OUT.png [TITLE]
set -eu
usage() {
    echo "usage: sh scripts/plot-shape.sh [--case CASE.csv] [--mode K] [--freq HZ] [--angle DEG] [--log FILE] SHAPE.csv OUT.png [TITLE]" >&2
    exit 1
}
case_csv=; mode=; freq=; angle=
while [ $# -gt 0 ]; do
    case $1 in
        --case) [ $# -ge 2 ] || usage; case_csv=$2; shift 2 ;;
        --mode) [ $# -ge 2 ] || usage; mode=$2; shift 2 ;;
        --freq) [ $# -ge 2 ] || usage; freq=$2; shift 2 ;;
        --angle) [ $# -ge 2 ] || usage; angle=$2; shift 2 ;;
        --log) [ $# -ge 2 ] || usage
               line=$(sed -n 's/.*: mode \([0-9][0-9]*\): \([0-9.eE+-]*\) Hz\( (.* plane)\)\{0,1\}$/\1 \2/p' "$2" | tail -n 1)
               if [ -n "$line" ]; then mode=${line% *}; freq=${line#* }; fi
               shift 2 ;;
        --) shift; break ;;
        -*) usage ;;
        *) break ;;
    esac
done
[ $# -ge 2 ] || usage
csv=$1; png=$2; title=${3:-Mode shape}
info=
[ -n "$mode" ] && info="mode $mode"
[ -n "$freq" ] && info="${info:+$info, }$(awk -v f="$freq" 'BEGIN { printf "%.6g Hz", f }')"
[ -n "$angle" ] && info="${info:+$info, }crank angle $angle deg"
[ -n "$info" ] && title="$title\n$info"

tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
# The case (when given) first: joint masses, ground, sliders, springs, ends;
# then the shape.  Writes the data files of every layer into $tmp and the
# magnification a and extent on stdout.
set -- $(awk -F, -v t="$tmp" -v magf=0.12 '
    function trim(s) { gsub(/^[ \t"]+|[ \t"\r]+$/, "", s); return s }
    FNR == 1 { file++ }
    file == 1 && nfile == 2 { }
    FILENAME == CASEFILE {
        if ($0 ~ /^[ \t]*#/ || $0 ~ /^[ \t,]*$/) next
        for (i = 1; i <= NF; i++) f[i] = trim($i)
        r = f[1]
        if (r == "joint") { mass[f[2]] = (NF >= 5 && f[5] != "") ? f[5] + 0 : 0 }
        else if (r == "ground") { for (i = 2; i <= NF; i++) if (f[i] != "") ground[f[i]] = 1 }
        else if (r == "slider") guide[f[2]] = f[3] + 0
        else if (r == "spring") spring[f[2]] = 1
        else if (r == "drive") { drivelink = f[2]; drivejoint = f[3] }
        else if (r == "link") { ja[f[2]] = f[3]; jb[f[2]] = f[4]
            ea[f[2]] = (NF >= 7 && f[7] != "") ? f[7] : "pin"
            eb[f[2]] = (NF >= 8 && f[8] != "") ? f[8] : "pin" }
        next }
    FNR == 1 { next }   # the shape header
    { n++; L[n] = $1; X[n] = $3; Y[n] = $4; DX[n] = $5; DY[n] = $6
      if (NF >= 8 && $7 != 0) { hasz = 1; DX[n] += 0.7071067811865476 * $7; DY[n] += 0.7071067811865476 * $7 }
      if (n == 1 || $3 < xmin) xmin = $3; if (n == 1 || $3 > xmax) xmax = $3
      if (n == 1 || $4 < ymin) ymin = $4; if (n == 1 || $4 > ymax) ymax = $4 }
    function box(x, y) { if (x < bx0) bx0 = x; if (x > bx1) bx1 = x; if (y < by0) by0 = y; if (y > by1) by1 = y }
    # joint J of link l at point i (its first or last point)
    function at(j, i, l, e) {
        if (!(j in jx)) { nj++; jn[nj] = j; jx[j] = X[i]; jy[j] = Y[i]; jdx[j] = X[i] + a * DX[i]; jdy[j] = Y[i] + a * DY[i] }
        nends[j]++
        if (e == "fixed" && !(l == drivelink && j == drivejoint)) nfixed[j]++ }
    END {
        ext = xmax - xmin; if (ymax - ymin > ext) ext = ymax - ymin
        if (ext == 0) ext = 1
        a = magf * ext
        bx0 = bx1 = X[1]; by0 = by1 = Y[1]
        for (i = 1; i <= n; i++) { box(X[i], Y[i]); box(X[i] + a * DX[i], Y[i] + a * DY[i]) }
        for (i = 1; i <= n; i++) {
            if (i > 1 && L[i] != L[i - 1]) { printf "\n" > (t "/und"); printf "\n" > (t "/def") }
            printf "%.10g %.10g\n", X[i], Y[i] > (t "/und")
            printf "%.10g %.10g\n", X[i] + a * DX[i], Y[i] + a * DY[i] > (t "/def")
            if (L[i] in ja && (i == 1 || L[i] != L[i - 1])) at(ja[L[i]], i, L[i], ea[L[i]])
            if (L[i] in jb && (i == n || L[i] != L[i + 1])) at(jb[L[i]], i, L[i], eb[L[i]]) }
        for (k = 1; k <= nj; k++) { cx += jx[jn[k]] / nj; cy += jy[jn[k]] / nj }
        for (k = 1; k <= nj; k++) {
            j = jn[k]; x = jx[j]; y = jy[j]
            name = j
            if (j == drivejoint) name = j " (drive)"
            if (mass[j] > 0) name = name ", " (mass[j] < 1 ? sprintf("%.3g g", 1000 * mass[j]) : sprintf("%.3g kg", mass[j]))
            # the label away from the middle of the linkage, off its links
            # and away from a joint closer than 15 % of the extent
            ux = x - cx; uy = y - cy; r = sqrt(ux * ux + uy * uy)
            if (r > 0) { ux /= r; uy /= r }
            dmin = -1
            for (q = 1; q <= nj; q++) if (q != k) {
                d = sqrt((x - jx[jn[q]]) ^ 2 + (y - jy[jn[q]]) ^ 2)
                if (dmin < 0 || d < dmin) { dmin = d; nq = jn[q] } }
            if (dmin > 0 && dmin < 0.15 * ext) { ux += 1.5 * (x - jx[nq]) / dmin; uy += 1.5 * (y - jy[nq]) / dmin }
            r = sqrt(ux * ux + uy * uy)
            if (r == 0 || j in guide) { ux = 0.6; uy = 1; r = sqrt(1.36) }
            lx = x + 0.045 * ext * ux / r; ly = y + 0.045 * ext * uy / r
            printf "%.10g %.10g \"%s\"\n", lx, ly, name > (t (ux >= 0 ? "/names_l" : "/names_r"))
            printf "%.10g %.10g\n", jdx[j], jdy[j] > (t "/djoints")
            if (j in ground) {
                printf "%.10g %.10g\n", x, y - 0.035 * ext > (t "/ground")
                if (j == drivejoint) printf "%.10g %.10g\n", x, y > (t "/drive")
                else if (nfixed[j] > 0) printf "%.10g %.10g\n", x, y > (t "/clamp")
                else printf "%.10g %.10g\n", x, y > (t "/hinge")
            } else if (nfixed[j] >= 2) printf "%.10g %.10g\n", x, y > (t "/weld")
            else if (nends[j] >= 2 || j in guide) printf "%.10g %.10g\n", x, y > (t "/hinge")
            else printf "%.10g %.10g\n", x, y > (t "/tip")
            if (j in guide) {
                g = guide[j] * atan2(0, -1) / 180; h = 0.2 * ext
                printf "%.10g %.10g\n%.10g %.10g\n\n", x - h * cos(g), y - h * sin(g), x + h * cos(g), y + h * sin(g) > (t "/guide")
                printf "%.10g %.10g %.10g\n", x, y, guide[j] > (t "/block") }
            if (j in spring) printf "%.10g %.10g\n", x, y > (t "/spring")
            if (mass[j] > 0) printf "%.10g %.10g\n", x, y > (t "/mass")
        }
        printf "%.10g %.10g %.10g %.10g %.10g %.10g %d\n", a, ext, bx0, bx1, by0, by1, hasz }' CASEFILE="$case_csv" ${case_csv:+"$case_csv"} "$csv")
a=$1; ext=$2; hasz=$7
# ranges with margins for the symbols and labels; the canvas height from
# the linkage's aspect (x and y are drawn to the same scale)
set -- $(awk -v a="$a" -v e="$ext" -v x0="$3" -v x1="$4" -v y0="$5" -v y1="$6" 'BEGIN {
    mx = 0.24 * e; my = 0.12 * e
    x0 -= mx; x1 += mx; y0 -= my; y1 += my
    v = int(900 * (y1 - y0) / (x1 - x0) + 260); if (v < 380) v = 380; if (v > 1000) v = 1000
    printf "%.10g %.10g %.10g %.10g %d\n", x0, x1, y0, y1, v }')
xr="$1:$2"; yr="$3:$4"; height=$5
# one plot element per layer that has data
plot=
nkey=0
add() {
    if [ -s "$tmp/$1" ]; then
        plot="${plot:+$plot, }\"$tmp/$1\" $2"
        case $2 in *notitle) ;; *) nkey=$((nkey + 1)) ;; esac
    fi
}
add guide 'using 1:2 with lines dt 2 lw 1.5 lc rgb "#555555" title "slider guide"'
add und 'using 1:2 with lines lw 5 lc rgb "#b0b0b0" title "undeformed"'
add mass 'using 1:2 with points pt 7 ps 3.6 lc rgb "#ff7f0e" title "lumped mass (g, kg)"'
add def 'using 1:2 with lines lw 2.5 lc rgb "#c0392b" title "mode shape (magnified)"'
add djoints 'using 1:2 with points pt 7 ps 0.8 lc rgb "#c0392b" notitle'
add ground 'using 1:2 with points pt 9 ps 3.2 lc rgb "#333333" title "ground joint"'
add drive 'using 1:2 with points pt 13 ps 2.4 lc rgb "#000000" title "drive joint (crank held by the drive)"'
add clamp 'using 1:2 with points pt 5 ps 2.2 lc rgb "#000000" title "clamped (fixed end at ground)"'
add weld 'using 1:2 with points pt 5 ps 1.8 lc rgb "#1f4e9c" title "welded joint (fixed ends)"'
add hinge 'using 1:2 with points pt 6 ps 1.8 lw 2 lc rgb "#1f4e9c" title "hinge (pin)"'
add tip 'using 1:2 with points pt 7 ps 0.9 lc rgb "#1f4e9c" title "free end"'
add block 'using 1:2 with points pt 4 ps 3.4 lw 2 lc rgb "#555555" title "slider"'
add spring 'using 1:2 with points pt 3 ps 3 lw 2 lc rgb "#2ca02c" title "spring to ground"'
add names_l 'using 1:2:3 with labels left tc rgb "#1f4e9c" notitle'
add names_r 'using 1:2:3 with labels right tc rgb "#1f4e9c" notitle'
magn=$(awk -v a="$a" 'BEGIN { printf "displacements magnified: the largest drawn as %.3g m (12 %% of the linkage size)", a }')
[ "$hasz" = 1 ] && magn="$magn\nout of the plane: dz drawn along the diagonal (oblique view)"
gnuplot <<GP
set terminal pngcairo size 1000,$height font ",11" noenhanced
set output "$png"
set title "$title\n$magn"
set xlabel "x (m)"
set ylabel "y (m)"
set size ratio -1
set xrange [$xr]
set yrange [$yr]
set grid
set key at screen 0.5, screen 0.012 center bottom horizontal Left reverse box maxcols 2
set bmargin $(( (nkey + 1) / 2 + 6 ))
plot $plot
GP
