#!/bin/sh
# The plot scripts and the README's picture.
#   - the images that README.md shows exist, are small (< 100 kB) and are
#     not gitignored;
#   - `sh scripts/demo.sh --readme` regenerates the README's picture (same
#     size in pixels) when gnuplot is there;
#   - the gnuplot programs the scripts write (captured by a stand-in gnuplot
#     on PATH): the sweep axis is linear below a decade of frequencies and
#     logarithmic above; the shape plot is titled with mode, frequency and
#     crank angle, states its magnification and draws the case's ground,
#     drive, hinges, welds, clamps, slider and masses; the Campbell diagram
#     gives every harmonic its own colour and keeps its band labels apart;
#   - plot-campbell.sh --auto-rpm: the smallest round speed (1, 1.5, 2, 2.5,
#     3, 4, 5, 6, 8 times a power of ten) at or above 1.25 * 60 * max f1;
#   - plot-campbell.sh --case (the aluminium four-bar, which buckles inside
#     the range): its band table starts at 0 rpm with the frozen sweep's
#     extremes, rises, and stops between 0.99 and 1 of the lowest buckling
#     speed of `tmfreq buckling`; the diagram marks that speed, draws a band
#     per shown mode, and every thick stretch lies on a harmonic line
#     f = k n / 60 below the buckling speed; --frozen gives constant bands.
. "$(dirname "$0")/lib.sh"

# images referenced by the README
for doc in README.md; do
    for img in $(sed -n 's/.*!\[[^]]*\](\([^)#]*\)).*/\1/p' "$doc"); do
        case $img in http*) continue ;; esac
        f=$(dirname "$doc")/$img
        if [ ! -f "$f" ]; then bad "image $doc: $img" "no such file"; continue; fi
        size=$(wc -c < "$f")
        if [ "$size" -ge 100000 ]; then bad "image $doc: $img" "$size bytes (at most 100 kB)"; continue; fi
        if command -v git >/dev/null 2>&1 && git rev-parse --git-dir >/dev/null 2>&1 &&
           git check-ignore -q "$f"; then
            bad "image $doc: $img" "gitignored: a clone would not have it"; continue
        fi
        ok "image $doc: $img"
    done
done

# png_size FILE: "WIDTH HEIGHT" from the PNG header
png_size() { od -An -tu1 -j16 -N8 "$1" | awk '{ print $1 * 16777216 + $2 * 65536 + $3 * 256 + $4, $5 * 16777216 + $6 * 65536 + $7 * 256 + $8 }'; }
if command -v gnuplot >/dev/null 2>&1; then
    if README_PNG=$tmpd/readme.png sh scripts/demo.sh --readme "$TMFREQ" >/dev/null 2>"$tmpd/demo.err" &&
       [ "$(png_size "$tmpd/readme.png")" = "$(png_size docs/fourbar-sweep.png)" ]; then
        ok "demo.sh --readme regenerates docs/fourbar-sweep.png"
    else
        bad "demo.sh --readme regenerates docs/fourbar-sweep.png" "$(head -c 200 "$tmpd/demo.err")"
    fi
else
    skip "demo.sh --readme regenerates docs/fourbar-sweep.png" "no gnuplot"
fi

# a stand-in gnuplot that keeps the program it is given
mkdir -p "$tmpd/stub"
printf '#!/bin/sh\ncat > "%s/gp.txt"\n' "$tmpd" > "$tmpd/stub/gnuplot"
chmod +x "$tmpd/stub/gnuplot"
gp() { PATH=$tmpd/stub:$PATH "$@" >/dev/null 2>"$tmpd/gp.err"; }

# sweep axis: four-bar f1..f5 span 408-4045 Hz (under a decade), the
# non-Grashof four-bar 122-3573 Hz (over one)
"$TMFREQ" sweep cases/fourbar.csv --plane in > "$tmpd/fb.csv" 2>/dev/null
"$TMFREQ" sweep cases/nongrashof_fourbar.csv --plane in > "$tmpd/ng.csv" 2>/dev/null
for c in fb:unset ng:set; do
    n=${c%%:*}; want=${c#*:}
    span=$(awk -F, 'NR > 1 { for (i = 2; i <= NF; i++) { if (lo == "" || $i < lo) lo = $i; if ($i > hi) hi = $i } }
                    END { print (hi / lo < 10) ? "unset" : "set" }' "$tmpd/$n.csv")
    if gp sh scripts/plot-sweep.sh "$tmpd/$n.csv" "$tmpd/x.png" && [ "$span" = "$want" ] &&
       grep -q "^$want logscale y" "$tmpd/gp.txt"; then
        ok "plot-sweep axis $n ($want logscale)"
    else
        bad "plot-sweep axis $n ($want logscale)" "span says $span; $(grep logscale "$tmpd/gp.txt" 2>/dev/null) $(head -c 200 "$tmpd/gp.err")"
    fi
done

# shape plots: title, magnification, the case's supports
"$TMFREQ" shape cases/fourbar.csv --plane in --mode 1 --angle 160 > "$tmpd/s.csv" 2> "$tmpd/s.log"
f1=$(sed -n 's/.*: mode 1: \([0-9.]*\) Hz$/\1/p' "$tmpd/s.log")
f1=$(awk -v f="$f1" 'BEGIN { printf "%.6g", f }')
if gp sh scripts/plot-shape.sh --case cases/fourbar.csv --log "$tmpd/s.log" --angle 160 "$tmpd/s.csv" "$tmpd/x.png" T &&
   grep -q "mode 1, $f1 Hz, crank angle 160 deg" "$tmpd/gp.txt" &&
   grep -q 'displacements magnified: the largest drawn as' "$tmpd/gp.txt"; then
    ok "plot-shape title and magnification"
else
    bad "plot-shape title and magnification" "$(grep '^set title' "$tmpd/gp.txt" 2>/dev/null) $(head -c 200 "$tmpd/gp.err")"
fi
for c in "fourbar:ground joint:drive joint:hinge (pin):lumped mass" \
         "slider_crank:slider guide:slider\":lumped mass:drive joint" \
         "portal_frame:clamped:welded joint" "fourbar_arm:welded joint:free end"; do
    name=${c%%:*}; rest=${c#*:}
    "$TMFREQ" shape "cases/$name.csv" --mode 1 > "$tmpd/s.csv" 2>/dev/null
    gp sh scripts/plot-shape.sh --case "cases/$name.csv" "$tmpd/s.csv" "$tmpd/x.png"
    miss=
    while [ -n "$rest" ]; do
        w=${rest%%:*}; case $rest in *:*) rest=${rest#*:} ;; *) rest= ;; esac
        grep -q "title \"$w" "$tmpd/gp.txt" || miss="$miss '$w'"
    done
    if [ -z "$miss" ]; then ok "plot-shape draws the supports of $name"; else bad "plot-shape draws the supports of $name" "missing:$miss"; fi
done

# an out-of-plane mode (columns dz,twist): drawn in an oblique view, said in the title
printf 'material, steel, 2.06e11, 7800\nrect, bar, 0.01, 0.01\njoint, C, 0, 0, 0.1\njoint, Ga, 0.3, 0\njoint, Gb, 0, 0.2\nground, Ga, Gb\nlink, a, C, Ga, steel, bar, fixed, pin\nlink, b, C, Gb, steel, bar, fixed, pin\n' > "$tmpd/L.csv"
"$TMFREQ" shape "$tmpd/L.csv" --mode 1 > "$tmpd/s.csv" 2> "$tmpd/s.log"
if gp sh scripts/plot-shape.sh --case "$tmpd/L.csv" --log "$tmpd/s.log" "$tmpd/s.csv" "$tmpd/x.png" T &&
   grep -q "mode 1, 119.191 Hz" "$tmpd/gp.txt" && grep -q 'dz drawn along the diagonal' "$tmpd/gp.txt"; then
    ok "plot-shape of an out-of-plane mode: its mode and frequency from the log, dz in an oblique view"
else
    bad "plot-shape out of plane" "$(grep '^set title' "$tmpd/gp.txt" 2>/dev/null) $(head -c 200 "$tmpd/gp.err")"
fi
# the same mode by the finite elements (shape --method fem: the same columns)
"$TMFREQ" shape "$tmpd/L.csv" --mode 1 --method fem --elements 16 > "$tmpd/s.csv" 2> "$tmpd/s.log"
if gp sh scripts/plot-shape.sh --case "$tmpd/L.csv" --log "$tmpd/s.log" "$tmpd/s.csv" "$tmpd/x.png" T &&
   grep -q "mode 1, 119.191 Hz" "$tmpd/gp.txt" && grep -q 'dz drawn along the diagonal' "$tmpd/gp.txt"; then
    ok "plot-shape of an out-of-plane finite element mode: dz in an oblique view"
else
    bad "plot-shape fem out of plane" "$(grep '^set title' "$tmpd/gp.txt" 2>/dev/null) $(head -c 200 "$tmpd/gp.err")"
fi

# Campbell: the speed range, one colour per harmonic, labels apart
rpm=$(sh scripts/plot-campbell.sh --auto-rpm "$tmpd/fb.csv")
if awk -F, -v r="$rpm" 'NR > 1 && $2 > m { m = $2 }
        END { need = 75 * m; p = 1; while (p * 10 <= need) p *= 10
              n = split("1 1.5 2 2.5 3 4 5 6 8 10", s, " ")
              for (i = 1; i <= n; i++) if (s[i] * p >= need) { want = s[i] * p; break }
              exit !(r + 0 == want) }' "$tmpd/fb.csv"; then
    ok "plot-campbell --auto-rpm ($rpm rev/min)"
else
    bad "plot-campbell --auto-rpm" "got $rpm"
fi
if gp sh scripts/plot-campbell.sh "$tmpd/fb.csv" "$tmpd/x.png" auto 6; then
    ncol=$(grep -o 'lc rgb "#[0-9a-f]*" dt [0-9]* title "[0-9]* x crank speed"' "$tmpd/gp.txt" | sed 's/ title.*//' | sort -u | wc -l)
    if [ "$ncol" -eq 6 ]; then ok "plot-campbell: 6 harmonics, 6 colours"; else bad "plot-campbell colours" "$ncol distinct styles for 6 harmonics"; fi
    if grep '^set label.*graph 1.015' "$tmpd/gp.txt" | sed 's/.*graph 1.015, graph \([0-9.-]*\).*/\1/' | sort -g |
       awk 'NR > 1 && $1 - p < 0.045 - 1e-9 { bad = 1 } { p = $1 } END { exit bad }'; then
        ok "plot-campbell labels apart"
    else
        bad "plot-campbell labels apart" "$(grep '^set label' "$tmpd/gp.txt" | tr '\n' ' ' | head -c 300)"
    fi
    if grep -q "set xrange \[0:$rpm\]" "$tmpd/gp.txt"; then ok "plot-campbell auto range"; else bad "plot-campbell auto range" "$(grep xrange "$tmpd/gp.txt")"; fi
else
    bad "plot-campbell" "$(head -c 200 "$tmpd/gp.err")"
fi

# Campbell from the case: the speed-dependent bands
al=cases/aluminium_fourbar.csv
"$TMFREQ" buckling "$al" 2>&1 >/dev/null | sed -n 's/.*lowest buckling speed \([0-9.e+-]*\) rpm.*/\1/p' > "$tmpd/nb"
nb=$(cat "$tmpd/nb")
"$TMFREQ" sweep "$al" --rpm 0 --step 2 > "$tmpd/al0.csv" 2>/dev/null
if [ -n "$nb" ] && TMFREQ=$TMFREQ gp sh scripts/plot-campbell.sh --case "$al" "$tmpd/al.png" --rpm-max 1500 --harmonics 4; then
    if awk -F, -v nb="$nb" -v f0="$(awk -F, 'NR > 1 { if (lo == "" || $2 < lo) lo = $2; if ($2 > hi) hi = $2 } END { printf "%.15g %.15g", lo, hi }' "$tmpd/al0.csv")" '
            BEGIN { split(f0, z, " ") }
            NR == 2 && ($1 != 0 || ($2 - z[1]) ^ 2 > 1e-18 * z[1] ^ 2 || ($3 - z[2]) ^ 2 > 1e-18 * z[2] ^ 2) { bad = 1 }
            NR > 2 && $1 + 0 <= p { bad = 1 }
            NR > 1 { p = $1 + 0; rows++ }
            END { exit !(!bad && rows >= 20 && p >= 0.99 * nb && p < nb) }' "$tmpd/al.csv"; then
        ok "plot-campbell --case: band table from 0 rpm to just below buckling ($nb rpm)"
    else
        bad "plot-campbell --case: band table" "$(cut -c1-40 "$tmpd/al.csv" | sed -n '1,3p;$p' | tr '\n' ' ')"
    fi
    nshown=$(grep -c '^set label [0-9]* "mode' "$tmpd/gp.txt")
    nfill=$(grep -o 'with filledcurves' "$tmpd/gp.txt" | wc -l)
    if grep -q "^set arrow from $nb, graph 0 to $nb, graph 1" "$tmpd/gp.txt" &&
       grep -q 'lowest buckling speed' "$tmpd/gp.txt" && [ "$nshown" -ge 1 ] && [ "$nfill" -eq "$nshown" ]; then
        ok "plot-campbell --case: buckling line, $nfill bands"
    else
        bad "plot-campbell --case: buckling line and bands" "$nshown labels, $nfill bands; $(grep -c "arrow from $nb" "$tmpd/gp.txt") buckling lines"
    fi
    if grep '^set arrow from .* lw 7' "$tmpd/gp.txt" | sed 's/^set arrow from \([^,]*\),\([^ ]*\) to \([^,]*\),\([^ ]*\) .*/\1 \2 \3 \4/' |
       awk -v nb="$nb" '{ n++; k = 60 * $4 / $3; if (k - int(k + 0.5) > 1e-6 || int(k + 0.5) - k > 1e-6 || k < 0.5 || k > 4.5 ||
                               (60 * $2 - int(k + 0.5) * $1) ^ 2 > 1e-12 * $3 ^ 2 || $1 >= $3 || $3 > nb) bad = 1 }
            END { exit !(n >= 4 && !bad) }'; then
        ok "plot-campbell --case: thick stretches on the harmonic lines, below buckling"
    else
        bad "plot-campbell --case: thick stretches" "$(grep '^set arrow from .* lw 7' "$tmpd/gp.txt" | head -n 3 | tr '\n' ' ')"
    fi
else
    bad "plot-campbell --case" "buckling speed '$nb'; $(head -c 200 "$tmpd/gp.err")"
fi
if TMFREQ=$TMFREQ gp sh scripts/plot-campbell.sh --case "$al" "$tmpd/alf.png" --frozen --rpm-max 1500 &&
   awk -F, 'NR == 2 { a = $0; sub(/^[^,]*,/, "", a) } NR == 3 { b = $0; sub(/^[^,]*,/, "", b); r = $1 } END { exit !(NR == 3 && a == b && r == 1500) }' "$tmpd/alf.csv" &&
   ! grep -q 'lowest buckling speed' "$tmpd/gp.txt"; then
    ok "plot-campbell --case --frozen: constant bands"
else
    bad "plot-campbell --case --frozen" "$(cut -c1-60 "$tmpd/alf.csv" 2>/dev/null | tr '\n' ' ') $(head -c 200 "$tmpd/gp.err")"
fi
summary
