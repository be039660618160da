#!/bin/sh
# --track: sweep columns that follow each mode by its shape through crossings
# and veers; critical --track: a band per tracked mode.
# In plane (--plane in: the bundled cases carry out-of-plane data; --track
# follows in-plane modes).
. "$(dirname "$0")/lib.sh"

# ---- an exact crossing: the four-bar and a cantilever that does not touch it --
# The cantilever (clamped to the frame at G) is tuned so that its frequency
# equals the four-bar's f1 at crank angle 60 deg: the sweep meets a repeated
# root there, and the four-bar's f1 crosses the constant cantilever frequency
# several times over the cycle.
cant() {
cat > "$tmpd/cant.csv" <<CASE
material, steel, 2.06e11, 7800
section, rod, 1.0e-4, 8.33e-10
joint, G, 0.0, -0.3
joint, T, $1, -0.3
ground, G
link, cant, G, T, steel, rod, fixed, pin
modes, 1
CASE
}
f60=$("$TMFREQ" freq cases/fourbar.csv --plane in --angle 60 --modes 1 | awk -F, 'NR == 2 { print $2 }')
L=0.14
for i in 1 2 3; do # f ~ 1/L^2
    cant $L
    fc=$("$TMFREQ" freq "$tmpd/cant.csv" | awk -F, 'NR == 2 { print $2 }')
    L=$(awk -v L="$L" -v f="$fc" -v t="$f60" 'BEGIN { printf "%.17g", L * sqrt(f / t) }')
done
cant $L
fc=$("$TMFREQ" freq "$tmpd/cant.csv" | awk -F, 'NR == 2 { print $2 }')
grep -v '^#' cases/fourbar.csv | grep -v '^ground\|^modes\|^sweep' > "$tmpd/fc.csv"
cat >> "$tmpd/fc.csv" <<CASE
ground, O2, O4, G
joint, G, 0.0, -0.3
joint, T, $L, -0.3
link, cant, G, T, steel, rod, fixed, pin
modes, 3
sweep, 0, 360, 10
CASE
# the four-bar alone over the same angles: the reference of its modes
"$TMFREQ" sweep cases/fourbar.csv --plane in --modes 2 --from 0 --to 360 --step 10 > "$tmpd/fb.csv"

run "$TMFREQ" sweep "$tmpd/fc.csv" --plane in
cp "$out" "$tmpd/untracked.csv"
if [ "$rc" -eq 0 ] && awk -F, 'NR > 1 && $1 == 60 { d = ($3 - $2) / $2; exit !(d < 1e-9) }' "$out"; then
    ok "crossing case: a repeated root at 60 deg (the tuned cantilever)"
else bad "crossing case, repeated root" "rc $rc, $(o)"; fi
# untracked: ranked, so the cantilever's frequency moves between columns 1 and 2
swaps=$(awk -F, -v fc="$fc" 'NR > 1 { c = ($2 - fc) / fc; if (c < 0) c = -c; if (c < 1e-9) one++; else two++ }
        END { print one + 0, two + 0 }' "$out")
case $swaps in
    "0 "*|*" 0") bad "untracked columns swap" "cantilever in f1 / elsewhere: $swaps" ;;
    *) ok "untracked: the cantilever's frequency is in f1 at some angles, not at others ($swaps)" ;;
esac

# and without --track ranked as ever: each row the sorted union of the parts'
worst=$(paste -d, "$tmpd/untracked.csv" "$tmpd/fb.csv" | awk -F, -v fc="$fc" 'NR > 1 {
    a[1] = fc; a[2] = $6; a[3] = $7
    for (i = 1; i <= 3; i++) for (j = i + 1; j <= 3; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
    for (k = 1; k <= 3; k++) { c = ($(1 + k) - a[k]) / a[k]; if (c < 0) c = -c; if (c > w) w = c } }
    END { printf "%.3g", w }')
if awk -v w="$worst" 'BEGIN { exit !(w <= 1e-9) }'; then ok "untracked rows are the ranked frequencies of the two parts (to $worst)"
else bad "untracked ranking" "worst $worst"; fi

run "$TMFREQ" sweep "$tmpd/fc.csv" --plane in --track
cp "$out" "$tmpd/tracked.csv"; cp "$err" "$tmpd/tracked.err"
if [ "$rc" -eq 0 ] && [ "$(head -1 "$out")" = "angle_deg,f1_hz,f2_hz,f3_hz" ] &&
   [ "$(wc -l < "$out")" -eq 38 ]; then ok "sweep --track: header and rows"
else bad "sweep --track" "rc $rc, $(o) $(e)"; fi
worst=$(awk -F, -v fc="$fc" 'NR > 1 { c = ($2 - fc) / fc; if (c < 0) c = -c; if (c > w) w = c } END { printf "%.3g", w }' "$out")
if awk -v w="$worst" 'BEGIN { exit !(w <= 1e-9) }'; then
    ok "tracked f1 is the cantilever alone ($fc Hz) at every angle, to $worst"
else bad "tracked cantilever column constant" "worst $worst"; fi
worst=$(paste -d, "$out" "$tmpd/fb.csv" | awk -F, 'NR > 1 {
    for (k = 0; k < 2; k++) { c = ($(3 + k) - $(6 + k)) / $(6 + k); if (c < 0) c = -c; if (c > w) w = c } }
    END { printf "%.3g", w }')
if awk -v w="$worst" 'BEGIN { exit !(w <= 1e-9) }'; then
    ok "tracked f2, f3 are the four-bar's f1, f2 alone, to $worst"
else bad "tracked four-bar columns" "worst $worst"; fi
# the crossings said: where the four-bar's f1 and the cantilever change
# order (from the last angle where they were apart), from the four-bar alone
awk -F, -v fc="$fc" 'NR > 1 { d = $2 - fc; s = (d > 1e-6 * fc) ? 1 : (d < -1e-6 * fc) ? -1 : 0
    if (s != 0) { if (last != 0 && s != last) printf "crossing of f1 and f2 between %.10g and %.10g deg\n", at, $1
                  last = s; at = $1 } }' "$tmpd/fb.csv" > "$tmpd/want.err"
sed -n 's/^[^:]*: track: //p' "$tmpd/tracked.err" | grep '^crossing' > "$tmpd/got.err"
if [ -s "$tmpd/want.err" ] && cmp -s "$tmpd/want.err" "$tmpd/got.err"; then
    ok "the crossings on stderr: $(wc -l < "$tmpd/want.err") of them, between the right angles"
else bad "crossing notes" "want $(tr '\n' ';' < "$tmpd/want.err") got $(tr '\n' ';' < "$tmpd/got.err")"; fi

# a coarse root search (--tol 1e-5) merges the two roots at 60 deg into one
# value: the null vector there mixes the two modes, and only the shapes
# beside that angle tell the columns apart
run "$TMFREQ" sweep "$tmpd/fc.csv" --plane in --track --tol 1e-5
worst=$(paste -d, "$out" "$tmpd/fb.csv" | awk -F, -v fc="$fc" 'NR > 1 { c = ($2 - fc) / fc; if (c < 0) c = -c; if (c > w) w = c
    c = ($3 - $6) / $6; if (c < 0) c = -c; if (c > w) w = c } END { printf "%.3g", w }')
if [ "$rc" -eq 0 ] && awk -v w="$worst" 'BEGIN { exit !(w <= 1e-4) }' && ! grep -q lost "$err"; then
    ok "--tol 1e-5: the roots merged at 60 deg, each mode still in its own column (to $worst)"
else bad "merged roots" "rc $rc, worst $worst, $(e)"; fi

# critical --track --frozen: the cantilever's band is one speed; the four-bar's
# spans its f1 over the sampled angles
run "$TMFREQ" critical "$tmpd/fc.csv" --plane in --rpm 0:60000 --frozen --track --modes 2
want1=$(awk -v f="$fc" 'BEGIN { printf "%.17g", 60 * f }')
lo2=$(awk -F, 'NR > 1 { if (m == "" || $2 < m) m = $2 } END { printf "%.17g", 60 * m }' "$tmpd/fb.csv")
hi2=$(awk -F, 'NR > 1 { if ($2 > m) m = $2 } END { printf "%.17g", 60 * m }' "$tmpd/fb.csv")
b1=$(awk -F, '$1 == 1 && $2 == 1 { print $3, $4 }' "$out")
b2=$(awk -F, '$1 == 2 && $2 == 1 { print $3, $4 }' "$out")
if [ "$rc" -eq 0 ] && close "${b1% *}" "$want1" 1e-9 && close "${b1#* }" "$want1" 1e-9 &&
   close "${b2% *}" "$lo2" 1e-9 && close "${b2#* }" "$hi2" 1e-9; then
    ok "critical --track --frozen: the cantilever's band $b1, the four-bar's $b2"
else bad "critical --track" "rc $rc, $b1 (want $want1), $b2 (want $lo2 $hi2), $(e)"; fi

# critical --track with the inertia preload: the cantilever's band (one
# speed, 60 fc) lies above the four-bar's buckling speed, so only the
# four-bar's mode is left, its lower edge n the self-consistent speed where
# n = 60 min f(theta, n) over the sampled angles: checked by a sweep of the
# four-bar alone at that speed
run "$TMFREQ" critical "$tmpd/fc.csv" --plane in --rpm 0:30000 --track --modes 2 --from 0 --to 360 --step 30
nlo=$(awk -F, '$1 == 2 && $2 == 1 { print $3 }' "$out")
rows=$(awk 'END { print NR }' "$out")
fmin=$("$TMFREQ" sweep cases/fourbar.csv --plane in --rpm "$nlo" --from 0 --to 360 --step 30 --modes 1 2>/dev/null |
       awk -F, 'NR > 1 { if (m == "" || $2 < m) m = $2 } END { printf "%.17g", 60 * m }')
if [ "$rc" -eq 0 ] && [ "$rows" -eq 2 ] && close "$nlo" "$fmin" 1e-8 && grep -q 'buckling speed' "$err" &&
   grep -q 'track: crossing of f1 and f2 between 30 and 90 deg' "$err"; then
    ok "critical --track at speed: the four-bar's band starts at $nlo rpm = 60 min f1 there; no band for the cantilever above buckling"
else bad "critical --track at speed" "rc $rc, rows $rows, $nlo against $fmin, $(e)"; fi

# ---- the slider-crank's modes 2 and 3 veer near the dead centres ------------------
run "$TMFREQ" sweep cases/slider_crank.csv --plane in --modes 3 --from 150 --to 210 --step 5 --track
if [ "$rc" -eq 0 ] && grep -q 'track: veer of f2 and f3 between 175 and 180 deg' "$err" &&
   grep -q 'track: veer of f2 and f3 between 180 and 185 deg' "$err" && ! grep -q crossing "$err"; then
    ok "slider-crank: the veer of f2 and f3 at 180 deg is said, no crossing"
else bad "slider-crank veer" "rc $rc, $(e)"; fi
# independent: the shape of each tracked column at neighbouring angles 1 deg
# apart (its rank found in the untracked sweep) has a MAC above 0.8 with
# itself and below it with the other columns' (so a swap would show)
"$TMFREQ" sweep cases/slider_crank.csv --plane in --modes 3 --from 172 --to 188 --step 2 --track > "$tmpd/sct.csv" 2>/dev/null
"$TMFREQ" sweep cases/slider_crank.csv --plane in --modes 3 --from 172 --to 188 --step 2 > "$tmpd/scu.csv"
mac() { paste -d, "$1" "$2" | awk -F, 'NR > 1 { ab += $5 * $11 + $6 * $12; aa += $5 * $5 + $6 * $6; bb += $11 * $11 + $12 * $12 }
        END { printf "%.6f", ab * ab / (aa * bb) }'; }
# rank of each tracked value at each angle: "angle k rank"
paste -d, "$tmpd/sct.csv" "$tmpd/scu.csv" | awk -F, 'NR > 1 { for (k = 2; k <= 4; k++) for (j = 6; j <= 8; j++) {
    d = ($k - $j) / $j; if (d < 0) d = -d; if (d < 1e-9) print $1, k - 1, j - 5 } }' > "$tmpd/ranks"
nbadmac=0; nmac=0; minself=1; maxother=0
for a in 172 174 176 178 180 182 184 186 188; do
    for k in 1 2 3; do
        r=$(awk -v a=$a -v k=$k '$1 == a && $2 == k { print $3; exit }' "$tmpd/ranks")
        "$TMFREQ" shape cases/slider_crank.csv --plane in --mode "$r" --angle $a > "$tmpd/s$a-$k.csv" 2>/dev/null
    done
done
prev=""
for a in 172 174 176 178 180 182 184 186 188; do
    if [ -n "$prev" ]; then
        for k in 1 2 3; do
            for q in 1 2 3; do
                v=$(mac "$tmpd/s$prev-$k.csv" "$tmpd/s$a-$q.csv")
                nmac=$((nmac + 1))
                if [ "$k" = "$q" ]; then
                    minself=$(awk -v a="$v" -v b="$minself" 'BEGIN { print (a < b) ? a : b }')
                else
                    maxother=$(awk -v a="$v" -v b="$maxother" 'BEGIN { print (a > b) ? a : b }')
                fi
            done
        done
    fi
    prev=$a
done
if [ "$(wc -l < "$tmpd/ranks")" -eq 27 ] && awk -v s="$minself" -v o="$maxother" 'BEGIN { exit !(s > 0.8 && o < 0.8) }'; then
    ok "slider-crank tracked columns: MAC of neighbours (shape, 2 deg apart) >= $minself, across columns <= $maxother"
else bad "slider-crank shape continuity" "ranks $(wc -l < "$tmpd/ranks"), self $minself, other $maxother"; fi

# ---- usage ---------------------------------------------------------------------
run "$TMFREQ" freq cases/fourbar.csv --plane in --track
if [ "$rc" -eq 1 ] && grep -q 'track is an option of sweep and critical' "$err"; then ok "freq --track: usage error"
else bad "freq --track" "rc $rc, $(e)"; fi
run "$TMFREQ" sweep cases/fourbar.csv --plane in --track --fmax 2000
if [ "$rc" -eq 1 ] && grep -q 'not --fmax' "$err"; then ok "sweep --track --fmax: usage error"
else bad "--track --fmax" "rc $rc, $(e)"; fi
summary
