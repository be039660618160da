#!/bin/sh
# Campbell diagram: x the crank speed n (rev/min), y the frequency (Hz).
# Each mode's frequency range over the crank cycle, [min f_i, max f_i] over
# the angles, is a filled band against n; the running-speed harmonics
# f = k n / 60 are lines, one colour per harmonic.  Where line k is inside
# band i, harmonic k can excite mode i somewhere in the cycle: that stretch
# of the line is drawn thick (the bands of `tmfreq critical`, here between
# the sampled speeds, linearly).  Bands are pale, of no harmonic's colour:
# odd modes grey-blue, even modes tan and hatched, so that neighbouring bands
# that overlap stay apart; their labels sit right of the plot, level with
# the band's right end, spread so that they do not collide.  Only the modes
# that the highest harmonic reaches are shown.
#
# With --case the script sweeps the in-plane modes of the case (--plane in,
# the modes that carry the inertia preload) itself, each speed with its own
# inertia preload: `tmfreq sweep CASE --rpm n --step S` at 25 speeds from 0
# to RPM_MAX, or, when the case buckles below RPM_MAX (`tmfreq buckling`,
# the lowest over the cycle), at 23 speeds from 0 to 0.995 of that buckling
# speed, closer together near it (the frequencies fall fastest there); the
# bands stop there, and a vertical line marks the buckling speed (another,
# grey, the case's `speed` when it has one).  A speed
# at which a sampled angle buckles (exit 5) is left out.  --frozen: the
# frozen model (one sweep at 0 rpm, constant bands, no buckling).  The band
# table goes to OUT.csv beside OUT.png (OUT.png's name with .csv):
#   rpm,f1_min_hz,f1_max_hz,f2_min_hz,f2_max_hz,...
# From a sweep CSV (the first form) the bands are that sweep's, constant.
#
# RPM_MAX `auto`: 1.25 times the speed at which the first harmonic meets mode
# 1's highest frequency (of the sweep; with --case of the frozen model),
# rounded up to a round number (1, 1.5, 2, 2.5, 3, 4, 5, 6 or 8 times a power
# of ten), so that the band of mode 1 of every harmonic is in view; with
# --case at most twice the lowest buckling speed, rounded up the same way.
# Usage: sh scripts/plot-campbell.sh SWEEP.csv OUT.png RPM_MAX|auto [HARMONICS] [TITLE]
#        sh scripts/plot-campbell.sh --case CASE OUT.png [--rpm-max N|auto]
#               [--harmonics K] [--modes M] [--step S] [--frozen] [--title T]
#        sh scripts/plot-campbell.sh --auto-rpm SWEEP.csv    (prints that speed)
#        sh scripts/plot-campbell.sh --auto-rpm --case CASE  (prints that speed)
# Defaults of --case: auto, 4 harmonics, the case's modes, step 2 deg.
# TMFREQ names the binary (default build/tmfreq, else tmfreq on the PATH).
set -eu
# the shared line styles: beside this script, or installed as tmfreq-plot-palette
palette_sh=$(dirname "$0")/plot-palette.sh
[ -f "$palette_sh" ] || palette_sh=$(dirname "$0")/tmfreq-plot-palette
bin=${TMFREQ:-build/tmfreq}
[ -x "$bin" ] || bin=tmfreq
usage() {
    sed -n 's/^# Usage: /usage: /p; s/^#   *\(sh scripts\/plot-campbell.sh\)/       \1/p; s/^#   *\(\[--harm\)/           \1/p' "$0" >&2
    exit 1
}

# round_up X: the smallest round number (1, 1.5, 2, 2.5, 3, 4, 5, 6, 8 times
# a power of ten) at or above X
round_up() {
    awk -v r="$1" 'BEGIN { p = 10 ^ int(log(r) / log(10))
              ns = split("1 1.5 2 2.5 3 4 5 6 8 10", s, " ")
              for (j = 1; j <= ns; j++) if (r <= s[j] * p * (1 + 1e-12)) break
              printf "%d\n", s[j] * p }'
}
# auto_rpm SWEEP.csv: 1.25 * 60 * (largest f1), rounded up
auto_rpm() {
    m=$(awk -F, 'NR > 1 && $2 != "" && $2 + 0 > m { m = $2 + 0 } END { if (m > 0) printf "%.17g", 1.25 * 60 * m }' "$1")
    [ -n "$m" ] || return 1
    round_up "$m"
}

# buckling CASE: sets nb and nb_deg, the lowest buckling speed over the cycle
# and its crank angle (stderr of `tmfreq buckling`), empty when none
buckling() {
    "$bin" buckling "$1" > /dev/null 2> "$tmp.b" || true
    set -- $(sed -n 's/.*lowest buckling speed \([0-9.e+-]*\) rpm at crank angle \([0-9.e+-]*\) deg.*/\1 \2/p' "$tmp.b")
    nb=${1:-}; nb_deg=${2:-}
}
# case_auto_rpm CASE: RPM_MAX auto of --case (needs buckling first)
case_auto_rpm() {
    "$bin" sweep "$1" --rpm 0 --plane in > "$tmp.s" 2> /dev/null
    r=$(auto_rpm "$tmp.s") || { echo "plot-campbell.sh: $1: no frequency" >&2; return 1; }
    if [ -n "$nb" ]; then
        c=$(round_up "$(awk -v b="$nb" 'BEGIN { printf "%.17g", 2 * b }')")
        [ "$c" -lt "$r" ] && r=$c
    fi
    echo "$r"
}

# sweep_bands SWEEP.csv RPM: one table row "RPM,f1_min,f1_max,..." (empty
# fields where a mode has no frequency at any angle)
sweep_bands() {
    awk -F, -v n="$2" 'NR == 1 { nm = NF - 1; next }
        { for (i = 2; i <= NF; i++) { if ($i == "") continue
            if (!(i in lo) || $i + 0 < lo[i]) lo[i] = $i + 0
            if (!(i in hi) || $i + 0 > hi[i]) hi[i] = $i + 0 } }
        END { printf "%s", n
              for (i = 2; i <= nm + 1; i++)
                  if (i in lo) printf ",%.15g,%.15g", lo[i], hi[i]; else printf ",,"
              printf "\n" }' "$1"
}
# bands_header SWEEP.csv: the table's header for that sweep's modes
bands_header() {
    head -n 1 "$1" | awk -F, '{ printf "rpm"; for (i = 2; i <= NF; i++) printf ",f%d_min_hz,f%d_max_hz", i - 1, i - 1; printf "\n" }'
}

# draw TABLE PNG RPM_MAX HARMONICS TITLE SUBTITLE: the diagram of a band
# table; $nb, $nb_deg: the buckling line, $run: the case's speed, when set
draw() {
    palette=$(sh "$palette_sh")
    # the palette's colours, for the harmonics
    colours=$(printf '%s\n' "$palette" | sed -n "s/^set style line \([0-9]*\) lc rgb '\(#[0-9a-f]*\)'.* dt 2$//; s/^set style line [0-9]* lc rgb '\(#[0-9a-f]*\)'.*/\1/p" | head -n 10 | tr '\n' ' ')
    gp=$(awk -F, -v rpm="$3" -v nh="$4" -v cols="$colours" -v nb="${nb:-}" -v nbdeg="${nb_deg:-}" -v run="${run:-}" -f /dev/stdin "$1" <<'AWK'
    NR == 1 { nm = (NF - 1) / 2; next }
    { nr++; n[nr] = $1 + 0
      for (m = 1; m <= nm; m++) {
          L[nr, m] = $(2 * m); H[nr, m] = $(2 * m + 1)
          if (L[nr, m] == "") continue
          if (!(m in lo) || L[nr, m] + 0 < lo[m]) lo[m] = L[nr, m] + 0
          if (!(m in hi) || H[nr, m] + 0 > hi[m]) hi[m] = H[nr, m] + 0
          last[m] = nr } }
    END {
        nc = split(cols, hc, " ")
        np = split("#8fa8c8 #c8a070", bc, " ")   # grey-blue solid, tan hatched
        ftop = nh * rpm / 60          # the highest harmonic at the top speed
        ymax = 0; shown = 0
        for (m = 1; m <= nm; m++) {
            if (!(m in lo)) break
            if (lo[m] > ftop && shown > 0) break
            shown++; if (hi[m] > ymax) ymax = hi[m] }
        if (ymax < ftop && shown > 0) ymax = ymax * 1.15
        if (ymax > ftop) ymax = ftop
        if (ymax <= 0) ymax = ftop
        printf "set yrange [0:%.10g]\nset xrange [0:%.10g]\n", ymax, rpm
        # the table as a data block: n, then min and max of each shown mode
        print "$bands << EOD"
        for (j = 1; j <= nr; j++) {
            printf "%.10g", n[j]
            for (m = 1; m <= shown; m++)
                printf " %s %s", (L[j, m] == "" ? "NaN" : L[j, m]), (H[j, m] == "" ? "NaN" : H[j, m])
            printf "\n" }
        print "EOD"
        # labels right of the plot, level with the band's right end, at
        # least 4.5 % of the height apart
        for (m = 1; m <= shown; m++) {
            j = last[m]; mid[m] = (L[j, m] + H[j, m]) / 2 / ymax; if (mid[m] > 1) mid[m] = 1
            lab[m] = sprintf("mode %d: %.4g-%.4g Hz", m, lo[m], hi[m]); col[m] = bc[(m - 1) % np + 1] }
        gap = 0.045
        for (m = 1; m <= shown; m++) { y[m] = mid[m]; if (m > 1 && y[m] < y[m - 1] + gap) y[m] = y[m - 1] + gap }
        if (shown > 0 && y[shown] > 1) { y[shown] = 1
            for (m = shown - 1; m >= 1; m--) if (y[m] > y[m + 1] - gap) y[m] = y[m + 1] - gap }
        for (m = 1; m <= shown; m++)
            printf "set label %d \"%s\" at graph 1.015, graph %.6f left tc rgb \"%s\" front\n", m, lab[m], y[m], darker(col[m])
        # the lowest buckling speed: a vertical line, the speeds above it grey
        if (nb != "" && nb + 0 < rpm) {
            printf "set object rect from %.10g, graph 0 to graph 1, graph 1 fc rgb \"#e4e4e4\" fs solid 1.0 noborder behind\n", nb
            printf "set arrow from %.10g, graph 0 to %.10g, graph 1 nohead lw 2 lc rgb \"#d62728\" dt 2 front\n", nb, nb
            printf "set label \"lowest buckling speed\\n%.0f rev/min\\n(crank angle %.1f deg):\\nabove it the linkage\\nbuckles in the cycle\" at %.10g, graph 0.97 left offset 0.8, 0 tc rgb \"#d62728\" front\n", nb, nbdeg, nb }
        # the case's own running speed
        if (run != "" && run + 0 > 0 && run + 0 < rpm) {
            printf "set arrow from %.10g, graph 0 to %.10g, graph 1 nohead lw 1 lc rgb \"#555555\" dt 2 back\n", run, run
            printf "set label \"case speed\\n%g rev/min\" at %.10g, graph 0.97 right offset -0.5, 0 tc rgb \"#555555\" front\n", run, run }
        # the critical stretches: line k inside band m, thick
        for (k = 1; k <= nh; k++) for (m = 1; m <= shown; m++) stretches(k, m)
        printf "plot "
        for (m = 1; m <= shown; m++) {
            c = bc[(m - 1) % np + 1]
            fs = (m % 2) ? "transparent solid 0.40" : "transparent pattern 4"
            printf "$bands using 1:%d:%d with filledcurves fc rgb \"%s\" fs %s border lc rgb \"%s\" notitle, ", 2 * m, 2 * m + 1, c, fs, c }
        for (k = 1; k <= nh; k++)
            printf "%s%d*x/60 with lines lw 2 lc rgb \"%s\" dt %d title \"%d x crank speed\"", (k > 1 ? ", " : ""), k, hc[(k - 1) % nc + 1], (k <= nc ? 1 : 2), k
        printf "\n" }
    # stretches(k, m): where k n / 60 is between the band edges of mode m,
    # each edge linear between the sampled speeds; one arrow per stretch
    function stretches(k, m,   j, a, b, open, x0, x1) {
        open = 0
        for (j = 1; j < nr; j++) {
            if (L[j, m] == "" || L[j + 1, m] == "") { open = flush(open, k, m, x0, x1); continue }
            a = n[j]; b = n[j + 1]; s = 0; e = 1
            clip(k * a / 60 - L[j, m], k * b / 60 - L[j + 1, m])
            clip(H[j, m] - k * a / 60, H[j + 1, m] - k * b / 60)
            if (s > e) { open = flush(open, k, m, x0, x1); continue }
            if (!(open && s == 0)) { open = flush(open, k, m, x0, x1); x0 = a + s * (b - a) }
            x1 = a + e * (b - a); open = 1
            if (e < 1) open = flush(open, k, m, x0, x1) }
        flush(open, k, m, x0, x1) }
    # clip(f0, f1): narrows [s, e] (globals, of stretches) to where the
    # linear f0 .. f1 is >= 0
    function clip(f0, f1,   t) {
        if (f0 >= 0 && f1 >= 0) return
        if (f0 < 0 && f1 < 0) { s = 1; e = 0; return }
        t = f0 / (f0 - f1)
        if (f0 < 0) { if (t > s) s = t } else if (t < e) e = t }
    function flush(open, k, m, x0, x1) {
        if (!open) return 0
        if (x1 - x0 < rpm * 0.002) x1 = x0 + rpm * 0.002
        printf "set arrow from %.10g,%.10g to %.10g,%.10g nohead lw 7 lc rgb \"%s\" front\n", x0, k * x0 / 60, x1, k * x1 / 60, hc[(k - 1) % nc + 1]
        return 0 }
    function darker(c,   r, g, b) {
        r = hex(substr(c, 2, 2)) * 0.6; g = hex(substr(c, 4, 2)) * 0.6; b = hex(substr(c, 6, 2)) * 0.6
        return sprintf("#%02x%02x%02x", r, g, b) }
    function hex(s,   i, v) { v = 0; for (i = 1; i <= 2; i++) v = v * 16 + index("0123456789abcdef", substr(s, i, 1)) - 1; return v }
AWK
)
    gnuplot <<GP
set terminal pngcairo size 1100,700 font ",11" noenhanced
set output "$2"
set title "$5\n$6"
set xlabel "crank speed n (rev/min)"
set ylabel "frequency (Hz)"
set rmargin 26
set grid front
set key below center horizontal box
set bmargin 6
set format x "%.0f"
set samples 400
$gp
GP
}

tmp=$(mktemp); trap 'rm -f "$tmp" "$tmp.b" "$tmp.s"' EXIT
if [ "${1:-}" = --auto-rpm ]; then
    if [ $# -eq 3 ] && [ "$2" = --case ]; then
        buckling "$3"; case_auto_rpm "$3"; exit
    fi
    [ $# -eq 2 ] || usage
    auto_rpm "$2"; exit
fi

if [ "${1:-}" = --case ]; then
    [ $# -ge 3 ] || usage
    case_file=$2; png=$3; shift 3
    rpmmax=auto; nh=4; step=2; frozen=0; modes=; title="Campbell diagram"
    while [ $# -gt 0 ]; do
        case $1 in
            --rpm-max) [ $# -ge 2 ] || usage; rpmmax=$2; shift 2 ;;
            --harmonics) [ $# -ge 2 ] || usage; nh=$2; shift 2 ;;
            --modes) [ $# -ge 2 ] || usage; modes="--modes $2"; shift 2 ;;
            --step) [ $# -ge 2 ] || usage; step=$2; shift 2 ;;
            --title) [ $# -ge 2 ] || usage; title=$2; shift 2 ;;
            --frozen) frozen=1; shift ;;
            *) usage ;;
        esac
    done
    nb=; nb_deg=
    [ "$frozen" = 1 ] || buckling "$case_file"
    run=$(sed -n 's/^[ \t]*speed[ \t]*,[ \t]*\([0-9.eE+]*\).*/\1/p' "$case_file" | head -n 1)
    [ "$rpmmax" = auto ] && rpmmax=$(case_auto_rpm "$case_file")
    csv=${png%.png}.csv
    # the speeds: 25 up to RPM_MAX, or 23 up to 0.995 of the buckling speed
    if [ "$frozen" = 1 ]; then
        speeds=0
    elif [ -n "$nb" ] && awk -v b="$nb" -v r="$rpmmax" 'BEGIN { exit !(b < r) }'; then
        speeds=$(awk -v t="$nb" 'BEGIN { t *= 0.995
            n = split("0 5 10 15 20 25 30 35 40 45 50 55 60 65 70 75 80 85 90 94 97 98.5 100", p, " ")
            for (j = 1; j <= n; j++) printf "%.6g\n", t * p[j] / 100 }')
    else
        speeds=$(awk -v t="$rpmmax" 'BEGIN { for (j = 0; j <= 24; j++) printf "%.6g\n", t * j / 24 }')
    fi
    hdr=
    : > "$csv"
    for n in $speeds; do
        # shellcheck disable=SC2086
        if "$bin" sweep "$case_file" --rpm "$n" --step "$step" --plane in $modes > "$tmp" 2> "$tmp.s"; then
            [ -n "$hdr" ] || { hdr=1; bands_header "$tmp" > "$csv"; }
            sweep_bands "$tmp" "$n" >> "$csv"
        elif [ "$frozen" = 1 ]; then
            cat "$tmp.s" >&2; exit 1
        else
            echo "plot-campbell.sh: $case_file: left out $n rev/min (the sweep failed: $(tail -n 1 "$tmp.s"))" >&2
        fi
    done
    if [ "$frozen" = 1 ]; then
        sed -n '2s/^0,/'"$rpmmax"',/p' "$csv" >> "$csv"
        sub="bands: each mode's frequency range over the crank cycle, frozen model; thick: where harmonic k meets it"
    else
        sub="bands: each mode's range over the crank cycle with the inertia preload of each speed; thick: harmonic k in a band"
    fi
    if [ "$(wc -l < "$csv")" -lt 3 ]; then
        echo "plot-campbell.sh: $case_file: fewer than two speeds could be swept" >&2
        exit 1
    fi
    draw "$csv" "$png" "$rpmmax" "$nh" "$title" "$sub"
    exit
fi

[ $# -ge 3 ] || usage
csv=$1; png=$2; rpmmax=$3; nh=${4:-4}; title=${5:-Campbell diagram (frozen-configuration model)}
if [ "$rpmmax" = auto ]; then
    rpmmax=$(auto_rpm "$csv") || { echo "plot-campbell.sh: $csv: no frequency" >&2; exit 1; }
fi
# the sweep's bands, the same at every speed
{ bands_header "$csv"; sweep_bands "$csv" 0; sweep_bands "$csv" "$rpmmax"; } > "$tmp"
nb=; nb_deg=; run=
draw "$tmp" "$png" "$rpmmax" "$nh" "$title" \
    "bands: each mode's frequency range over the crank cycle; thick: where harmonic k meets it"
