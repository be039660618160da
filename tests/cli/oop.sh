#!/bin/sh
# Out-of-plane modes (docs/out-of-plane.md): freq --plane in|out|both, the
# plane column, the notes, and the numbers against closed forms and the
# 30-digit reference of scripts/refs/oop_ref.py (lgrid); compare with the
# plane column; the preload of a speed out of plane and its buckling.
. "$(dirname "$0")/lib.sh"
# the L-shaped welded grillage of tests/test_oop.c
cat > "$tmpd/L.csv" <<'CASE'
material, steel, 2.06e11, 7800
rect, bar, 0.01, 0.01
joint, C, 0, 0, 0.1
joint, Ga, 0.3, 0
joint, Gb, 0, 0.2
ground, Ga, Gb
link, a, C, Ga, steel, bar, fixed, pin
link, b, C, Gb, steel, bar, fixed, pin
CASE
run "$TMFREQ" freq "$tmpd/L.csv"
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$out")" = "mode,freq_hz,plane" ] && [ "$(wc -l < "$out")" -eq 7 ]; then
    ok "freq: both planes by default when every section has the data"
else bad "freq both" "rc $rc, $(o) $(e)"; fi
f1=$(awk -F, 'NR == 2 && $3 == "out" { print $2 }' "$out")
if close "$f1" 119.19061695515171219 1e-10; then ok "L grillage: first mode out of plane, $f1 Hz (reference 119.190616955)"
else bad "L grillage f1" "$(o)"; fi
if [ "$(grep -c 'G = E/2.6' "$err")" -eq 1 ]; then ok "a material without G: one note on torsion"
else bad "G note" "$(e)"; fi
awk -F, 'NR > 1 && $3 == "in" { print $2 }' "$out" > "$tmpd/in_both"
run "$TMFREQ" freq "$tmpd/L.csv" --plane in --modes 3
if [ "$(head -n 1 "$out")" = "mode,freq_hz" ] && [ ! -s "$err" ] &&
   awk -F, 'NR > 1 { print $2 }' "$out" | cmp -s - "$tmpd/in_both"; then
    ok "--plane in: the in-plane modes of --plane both, no plane column, no note"
else bad "--plane in" "$(o) $(e)"; fi
run "$TMFREQ" freq "$tmpd/L.csv" --plane out --modes 4
n_out=$(awk -F, 'NR > 1 && $3 == "out"' "$out" | wc -l)
if [ "$n_out" -eq 4 ] && close "$(awk -F, 'NR == 5 { print $2 }' "$out")" 1387.8378059354859388 1e-10; then
    ok "--plane out: four out-of-plane modes, the fourth at the reference"
else bad "--plane out" "$(o)"; fi
# a round cantilever with G: torsion (2n - 1)/(4L) sqrt(G/rho) and bending
# with I (= Iy) interleaved; no note
cat > "$tmpd/rod.csv" <<'CASE'
material, steel, 2.06e11, 7800, 7.9e10
round, rod, 0.01
joint, O, 0, 0
joint, T, 0.3, 0.4
ground, O
link, r, O, T, steel, rod
CASE
run "$TMFREQ" freq "$tmpd/rod.csv" --plane out --fmax 4000
ft=$(awk 'BEGIN { printf "%.17g", 1 / (4 * 0.5) * sqrt(7.9e10 / 7800) }')
if [ "$rc" -eq 0 ] && [ ! -s "$err" ] &&
   awk -F, -v f="$ft" 'NR > 1 { d = ($2 - f) / f; if (d < 0) d = -d; if (d < 1e-9) n++ } END { exit !(n == 1) }' "$out"; then
    ok "round cantilever: torsion at (2n-1)/(4L) sqrt(G/rho) = $ft Hz (Timoshenko bending beside it)"
else bad "round torsion" "rc $rc, $(o) $(e)"; fi
# without out-of-plane data nothing changes: no plane column, nothing said
# (the bundled four-bar with its section's out-of-plane fields taken off)
sed 's/^\(section, rod, 1.0e-4, 8.33e-10\),.*$/\1/' cases/fourbar.csv > "$tmpd/nodata.csv"
run "$TMFREQ" freq "$tmpd/nodata.csv"
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$out")" = "mode,freq_hz" ] && [ ! -s "$err" ]; then
    ok "no out-of-plane data: the in-plane output, no note"
else bad "no data" "$(o) $(e)"; fi
# some sections with the data, not all: in plane, with a note
sed 's/^section, rod, 1.0e-4, 8.33e-10$/&\nrect, bar, 0.01, 0.01/; s/^link, coupler, A, B, steel, rod/link, coupler, A, B, steel, bar/' \
    "$tmpd/nodata.csv" > "$tmpd/part.csv"
run "$TMFREQ" freq "$tmpd/part.csv"
if [ "$rc" -eq 0 ] && grep -q "note: out-of-plane modes not computed: section 'rod' has no out-of-plane data" "$err" &&
   [ "$(head -n 1 "$out")" = "mode,freq_hz" ]; then
    ok "partial data: in plane, a note names a section without the data"
else bad "partial" "$(o) $(e)"; fi
run "$TMFREQ" freq "$tmpd/part.csv" --plane out
if [ "$rc" -eq 1 ] && grep -q "section 'rod' (line" "$err" && [ ! -s "$out" ]; then ok "--plane out without the data: usage error"
else bad "--plane out without data" "rc $rc, $(e)"; fi
for args in "freq --plane sideways" "sweep --plane both --method fem"; do
    # shellcheck disable=SC2086
    run "$TMFREQ" $args "$tmpd/L.csv"
    if [ "$rc" -eq 1 ] && [ ! -s "$out" ]; then ok "usage error: $args"; else bad "usage $args" "rc $rc, $(e)"; fi
done
# tilt: the square-bar four-bar's first out-of-plane mode drops with
# elastic pins (docs/out-of-plane.md), and a tilt at a joint with a single
# rotation group warns and changes nothing
sed 's/^section, rod, 1.0e-4, 8.33e-10$/section, rod, 1.0e-4, 8.33e-10, , 8.33e-10, 1.40577e-9/' "$tmpd/nodata.csv" > "$tmpd/sq.csv"
run "$TMFREQ" freq "$tmpd/sq.csv" --plane out --modes 1
w1=$(awk -F, 'NR == 2 { print $2 }' "$out")
{ cat "$tmpd/sq.csv"; printf 'tilt, A, 2e3\ntilt, B, 2e3\ntilt, O4, 1e3\n'; } > "$tmpd/sqt.csv"
run "$TMFREQ" freq "$tmpd/sqt.csv" --plane out --modes 1
t1=$(awk -F, 'NR == 2 { print $2 }' "$out")
if [ "$rc" -eq 0 ] && awk -v a="$t1" -v b="$w1" 'BEGIN { exit !(a < 0.5 * b) }'; then
    ok "tilt: elastic pins halve the first out-of-plane mode ($w1 -> $t1 Hz)"
else bad "tilt" "rc $rc, $w1 -> $t1, $(e)"; fi
sed 's/^link, crank, O2, A, steel, rod, fixed, pin$/link, crank, O2, A, steel, rod, fixed, fixed/; s/^link, coupler, A, B, steel, rod$/link, coupler, A, B, steel, rod, fixed/' \
    "$tmpd/sq.csv" > "$tmpd/sqw.csv"
run "$TMFREQ" freq "$tmpd/sqw.csv" --plane out
cp "$out" "$tmpd/welded"
{ cat "$tmpd/sqw.csv"; printf 'tilt, A, 1e3\n'; } > "$tmpd/sqw1.csv"
run "$TMFREQ" freq "$tmpd/sqw1.csv" --plane out
if cmp -s "$out" "$tmpd/welded" && grep -q "tilt at joint 'A' has no effect" "$err"; then
    ok "tilt at a single rotation group: a warning, the same numbers"
else bad "tilt single group" "$(e)"; fi
# sweep --plane: the lowest N of the planes selected at each angle
run "$TMFREQ" sweep "$tmpd/sq.csv" --from 0 --to 90 --step 30 --modes 5
cp "$out" "$tmpd/sw_both"
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$out")" = "angle_deg,f1_hz,f2_hz,f3_hz,f4_hz,f5_hz" ] &&
   [ "$(grep -c 'G = E/2.6' "$err")" -eq 1 ]; then ok "sweep: both planes by default, one note on torsion"
else bad "sweep both" "rc $rc, $(o) $(e)"; fi
nbad=0
for a in 0 30 60 90; do
    run "$TMFREQ" freq "$tmpd/sq.csv" --plane both --angle $a --modes 5
    cp "$out" "$out.freq"
    awk -F, 'NR > 1 { print $2 }' "$out" > "$tmpd/fq"
    awk -F, -v a=$a 'NR > 1 && $1 == a { for (j = 2; j <= NF; j++) print $j }' "$tmpd/sw_both" > "$tmpd/sq_row"
    # the sweep's positions and roots continue from the previous angle: the
    # same numbers to the root tolerance
    paste -d, "$tmpd/fq" "$tmpd/sq_row" | awk -F, '{ d = ($1 - $2) / $1; if (d < 0) d = -d; if (d > 1e-10) b++; n++ }
        END { exit !(n == 5 && b == 0) }' || nbad=$((nbad + 1))
    # a sweep of one angle: positions from the reference angle and fresh
    # root searches, as freq: the same numbers, digit for digit
    run "$TMFREQ" sweep "$tmpd/sq.csv" --from $a --to $a --step 1 --modes 5
    awk -F, 'NR == 2 { for (j = 2; j <= NF; j++) print $j }' "$out" | cmp -s - "$tmpd/fq" || nbad=$((nbad + 1))
done
if [ "$nbad" -eq 0 ] && [ "$(awk -F, '$3 == "in"' "$out.freq" | wc -l)" -eq 2 ]; then
    ok "sweep --plane both matches freq --plane both at every angle (a one-angle sweep digit for digit)"
else bad "sweep vs freq" "$nbad angles differ"; fi
run "$TMFREQ" sweep "$tmpd/sq.csv" --from 0 --to 90 --step 30 --modes 5 --plane in
cp "$out" "$tmpd/sw_in"
run "$TMFREQ" sweep "$tmpd/sq.csv" --from 0 --to 90 --step 30 --modes 5 --plane out
cp "$out" "$tmpd/sw_out"
merged=$(tail -n +2 "$tmpd/sw_in" | while IFS= read -r li; do
    a=${li%%,*}
    lo=$(awk -F, -v a="$a" '$1 == a' "$tmpd/sw_out")
    printf '%s\n' "$a,$( { echo "${li#*,}"; echo "${lo#*,}"; } | tr ',' '\n' | sort -g | head -n 5 | paste -sd, -)"
done)
if [ "$merged" = "$(tail -n +2 "$tmpd/sw_both")" ] && [ "$(wc -l < "$tmpd/sw_out")" -eq 5 ]; then
    ok "sweep --plane both: at each angle the lowest 5 of the --plane in and --plane out columns, digit for digit"
else bad "sweep merge" "$merged"; fi
run "$TMFREQ" sweep "$tmpd/nodata.csv" --from 0 --to 90 --step 30 --modes 5
if cmp -s "$out" "$tmpd/sw_in"; then ok "sweep --plane in: the sweep of the case without out-of-plane data, bit for bit"
else bad "sweep --plane in" "$(o)"; fi
run "$TMFREQ" sweep "$tmpd/sq.csv" --from 0 --to 90 --step 3 --modes 4 --threads 1
cp "$out" "$tmpd/sw_t1"
run "$TMFREQ" sweep "$tmpd/sq.csv" --from 0 --to 90 --step 3 --modes 4 --threads 2
if [ "$rc" -eq 0 ] && cmp -s "$out" "$tmpd/sw_t1"; then ok "sweep with out-of-plane modes: the same rows on 1 and 2 threads"
else bad "sweep threads" "$(e)"; fi
# a stiff tilt at the moving pin B converges onto the welded joint like 1/k
# (f_welded - f(k) ~ c/k: the differences at k and 10 k have ratio 10) up to
# the limit of 1e6 times the links' out-of-plane stiffness; beyond it a case
# error; a tilt to the frame (one-sided) of 1e300 is the rigid support
run "$TMFREQ" freq "$tmpd/sq.csv" --plane out --modes 1
fw=$(awk -F, 'NR == 2 { print $2 }' "$out")
for k in 1e7 1e8; do
    { cat "$tmpd/sq.csv"; printf 'tilt, B, %s\n' "$k"; } > "$tmpd/sqk.csv"
    run "$TMFREQ" freq "$tmpd/sqk.csv" --plane out --modes 1
    eval "fk_$(echo $k | tr -d e)=$(awk -F, 'NR == 2 { print $2 }' "$out")"
done
rat=$(awk -v w="$fw" -v a="$fk_17" -v b="$fk_18" 'BEGIN { printf "%.6f", (w - a) / (w - b) }')
if close "$rat" 10 1e-3; then ok "tilt at a moving pin: onto the welded joint like 1/k (ratio $rat of the gaps at 1e7, 1e8)"
else bad "tilt convergence" "welded $fw, 1e7 $fk_17, 1e8 $fk_18, ratio $rat"; fi
{ cat "$tmpd/sq.csv"; printf 'tilt, B, 1e15\n'; } > "$tmpd/sqk.csv"
run "$TMFREQ" freq "$tmpd/sqk.csv" --plane out
if [ "$rc" -eq 2 ] && grep -q "more than 1e+06 times the out-of-plane stiffness" "$err"; then ok "tilt beyond the limit: a case error"
else bad "tilt limit" "rc $rc, $(e)"; fi
{ cat "$tmpd/sq.csv"; printf 'tilt, O4, 1e300\n'; } > "$tmpd/sqk.csv"
run "$TMFREQ" freq "$tmpd/sqk.csv" --plane out --modes 1
if [ "$rc" -eq 0 ] && close "$(awk -F, 'NR == 2 { print $2 }' "$out")" "$fw" 1e-12; then ok "tilt of 1e300 to the frame: the rigid support"
else bad "ground tilt" "rc $rc, $(o) vs $fw"; fi
run "$TMFREQ" sweep "$tmpd/sq.csv" --from 0 --to 30 --step 30 --modes 3 --track
if [ "$rc" -eq 0 ] && ! grep -q 'not computed' "$err" && [ "$(sed -n 2p "$out")" = "$(sed -n 2p "$tmpd/sw_t1" | cut -d, -f1-4)" ]; then
    ok "sweep --track: both planes by default (tests/cli/oopshape.sh follows them)"
else bad "sweep --track" "rc $rc, $(e)"; fi
# compare: both planes by default, the plane column, each plane's finite
# element values paired with its own transfer matrix ones
run "$TMFREQ" compare "$tmpd/L.csv" --modes 6 --elements 16
cp "$out" "$tmpd/cmp_both"
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$out")" = "angle_deg,mode,tmm_hz,fem_hz,rel_diff,plane" ] &&
   close "$(awk -F, 'NR == 2 && $6 == "out" { print $3 }' "$out")" 119.19061695515171219 1e-10 &&
   awk -F, 'NR > 1 { if (!($5 > 0 && $5 < 1e-4)) bad++ } END { exit bad > 0 || NR != 7 }' "$out"; then
    ok "compare: both planes, the plane column, fem above tmm within 1e-4 at 16 elements"
else bad "compare both" "rc $rc, $(o) $(e)"; fi
run "$TMFREQ" compare "$tmpd/L.csv" --modes 6 --elements 16 --plane out
cp "$out" "$tmpd/cmp_out"
run "$TMFREQ" compare "$tmpd/L.csv" --modes 6 --elements 16 --plane in
cp "$out" "$tmpd/cmp_in"
merged=$( { awk -F, 'NR > 1 { print $3 "," $4 ",in" }' "$tmpd/cmp_in"; awk -F, 'NR > 1 { print $3 "," $4 "," $6 }' "$tmpd/cmp_out"; } |
          sort -t, -k1,1g | head -n 6)
if [ "$merged" = "$(awk -F, 'NR > 1 { print $3 "," $4 "," $6 }' "$tmpd/cmp_both")" ] &&
   [ "$(head -n 1 "$tmpd/cmp_in")" = "angle_deg,mode,tmm_hz,fem_hz,rel_diff" ]; then
    ok "compare --plane both: the rows of --plane in and --plane out merged by tmm_hz, pairs kept"
else bad "compare merge" "$merged"; fi
run "$TMFREQ" compare "$tmpd/sq.csv" --angle 30 --plane in
cp "$out" "$tmpd/cmp_sq_in"
run "$TMFREQ" compare "$tmpd/nodata.csv" --angle 30
if [ "$rc" -eq 0 ] && cmp -s "$out" "$tmpd/cmp_sq_in"; then
    ok "compare --plane in: the output of the case without out-of-plane data, bit for bit"
else bad "compare in" "$(o)"; fi
run "$TMFREQ" freq "$tmpd/L.csv" --modes 6 --elements 16 --plane out --method fem
if [ "$rc" -eq 0 ] && [ "$(awk -F, 'NR > 1 { print $2 }' "$out")" = "$(awk -F, 'NR > 1 { print $4 }' "$tmpd/cmp_out")" ]; then
    ok "freq --method fem --plane out: compare's fem_hz column, digit for digit"
else bad "freq fem out" "rc $rc, $(o) $(e)"; fi
# a speed out of plane: the preload stiffens (or softens) the out-of-plane
# bending; both planes are the planes at that speed merged
run "$TMFREQ" freq "$tmpd/sq.csv" --plane out --modes 3 --rpm 3000
cp "$out" "$tmpd/sp_out"
run "$TMFREQ" freq "$tmpd/sq.csv" --plane out --modes 3 --rpm 0
if [ "$(wc -l < "$tmpd/sp_out")" -eq 4 ] && ! cmp -s "$out" "$tmpd/sp_out" &&
   close "$(awk -F, 'NR == 2 { print $2 }' "$tmpd/sp_out")" "$(awk -F, 'NR == 2 { print $2 }' "$out")" 0.01; then
    ok "freq --plane out --rpm 3000: the out-of-plane modes under the preload (moved, by under 1 %)"
else bad "speed out" "$(o) $(e)"; fi
run "$TMFREQ" freq "$tmpd/sq.csv" --plane in --modes 3 --rpm 3000
cp "$out" "$tmpd/sp_in"
run "$TMFREQ" freq "$tmpd/sq.csv" --modes 3 --rpm 3000
merged=$( { awk -F, 'NR > 1 { print $2 ",in" }' "$tmpd/sp_in"; awk -F, 'NR > 1 { print $2 ",out" }' "$tmpd/sp_out"; } | sort -t, -k1,1g | head -n 3)
if [ "$rc" -eq 0 ] && [ "$merged" = "$(awk -F, 'NR > 1 { print $2 "," $3 }' "$out")" ]; then
    ok "freq --rpm 3000: both planes by default, the lowest 3 of the two planes at that speed"
else bad "speed both" "$merged / $(o) $(e)"; fi
run "$TMFREQ" sweep "$tmpd/sq.csv" --from 0 --to 0 --step 5 --modes 3 --rpm 3000 --plane out
if [ "$rc" -eq 0 ] && [ "$(tail -n 1 "$out")" = "0,$(awk -F, 'NR > 1 { print $2 }' "$tmpd/sp_out" | paste -sd, -)" ]; then
    ok "sweep --plane out --rpm 3000: the row of freq at that speed"
else bad "sweep speed" "$(o) $(e)"; fi
run "$TMFREQ" compare "$tmpd/sq.csv" --rpm 3000 --from 0 --to 90 --step 3 --modes 4 --elements 4 --threads 1
cp "$out" "$tmpd/cmp_t1"
run "$TMFREQ" compare "$tmpd/sq.csv" --rpm 3000 --from 0 --to 90 --step 3 --modes 4 --elements 4 --threads 2
if [ "$rc" -eq 0 ] && cmp -s "$out" "$tmpd/cmp_t1" && [ "$(wc -l < "$out")" -eq 125 ]; then
    ok "compare with both planes at 3000 rpm: the same rows on 1 and 2 threads"
else bad "compare threads" "rc $rc, $(e)"; fi
# a flat strip (3 mm out of plane, 20 mm in it) buckles out of its plane at
# a speed far below its in-plane buckling speed: exit 5 like in plane
sed 's/^section, rod, 1.0e-4, 8.33e-10.*$/rect, rod, 0.02, 0.003/' cases/fourbar.csv > "$tmpd/strip.csv"
run "$TMFREQ" freq "$tmpd/strip.csv" --rpm 20000 --plane in
rc_in=$rc
run "$TMFREQ" freq "$tmpd/strip.csv" --rpm 20000
if [ "$rc_in" -eq 0 ] && [ "$rc" -eq 5 ] && [ ! -s "$out" ] &&
   grep -q "at crank angle 0 deg and 20000 rpm the linkage buckles out of its plane under its preload (1 buckled mode)" "$err"; then
    ok "out-of-plane buckling at 20000 rpm (none in plane): exit 5, the message names angle, speed, modes"
else bad "buckling out" "rc_in $rc_in rc $rc, $(o) $(e)"; fi
run "$TMFREQ" sweep "$tmpd/strip.csv" --rpm 20000 --from 90 --to 0 --step -30
if [ "$rc" -eq 5 ] && [ ! -s "$out" ] && grep -q "at crank angle 0 deg .* buckles out of its plane" "$err"; then
    ok "sweep: the out-of-plane buckling at the last angle found before any row"
else bad "sweep buckling out" "rc $rc, $(o) $(e)"; fi
run "$TMFREQ" compare "$tmpd/strip.csv" --rpm 20000 --angle 0
if [ "$rc" -eq 5 ] && [ ! -s "$out" ]; then ok "compare: out-of-plane buckling exits 5"
else bad "compare buckling out" "rc $rc, $(o) $(e)"; fi
# buckling: the lower of the planes' speeds; the count changes there
run "$TMFREQ" buckling "$tmpd/strip.csv" --from 180 --to 180 --step 1 --plane in
b_in=$(awk -F, 'NR == 2 { print $2 }' "$out")
run "$TMFREQ" buckling "$tmpd/strip.csv" --from 180 --to 180 --step 1
b=$(awk -F, 'NR == 2 { print $2 }' "$out")
if [ "$rc" -eq 0 ] && grep -q "(out of the plane)" "$err" && awk -v a="$b" -v c="$b_in" 'BEGIN { exit !(a > 0 && a < 0.25 * c) }'; then
    ok "buckling: out of the plane at $b rpm, far below the in-plane $b_in rpm"
else bad "buckling planes" "rc $rc, $b / $b_in, $(e)"; fi
lo=$(awk -v b="$b" 'BEGIN { printf "%.10g", b * (1 - 1e-7) }')
hi=$(awk -v b="$b" 'BEGIN { printf "%.10g", b * (1 + 1e-7) }')
run "$TMFREQ" freq "$tmpd/strip.csv" --angle 180 --rpm "$lo" --plane out --modes 1
rc_lo=$rc
f_lo=$(awk -F, 'NR == 2 { print $2 }' "$out")
run "$TMFREQ" freq "$tmpd/strip.csv" --angle 180 --rpm "$hi" --plane out --modes 1
if [ "$rc_lo" -eq 0 ] && [ "$rc" -eq 5 ] && awk -v f="$f_lo" 'BEGIN { exit !(f < 0.1) }'; then
    ok "buckling speed out of plane: freq 1e-7 below it has f1 = $f_lo Hz, 1e-7 above it buckles (exit 5)"
else bad "buckling consistency" "rc $rc_lo $rc, f $f_lo, $(e)"; fi
# many modes over both planes: split between the planes by their counts
# (from 50 modes on, docs/out-of-plane.md); the same list as each plane's
# own 120 lowest merged, frequencies to 1e-9 and the plane of every mode
for c in cases/fourbar.csv cases/watt_sixbar.csv; do
    run "$TMFREQ" freq "$c" --modes 120
    rc_both=$rc; cp "$out" "$tmpd/both"
    run "$TMFREQ" freq "$c" --modes 120 --plane in
    awk -F, 'NR > 1 { print $2 ",in" }' "$out" >"$tmpd/merged"
    rc_in=$rc
    run "$TMFREQ" freq "$c" --modes 120 --plane out
    awk -F, 'NR > 1 { print $2 ",out" }' "$out" >>"$tmpd/merged"
    sort -t, -k1,1 -g "$tmpd/merged" | head -n 120 >"$tmpd/ms"
    if [ "$rc_both" -eq 0 ] && [ "$rc_in" -eq 0 ] && [ "$rc" -eq 0 ] && [ "$(wc -l <"$tmpd/both")" -eq 121 ] &&
        tail -n +2 "$tmpd/both" | cut -d, -f2,3 | paste -d, - "$tmpd/ms" |
        awk -F, '{ d = ($1 - $3) / $3; if (d < 0) d = -d; if (d > 1e-9 || $2 != $4) bad = 1 } END { exit bad }'; then
        ok "freq $c --modes 120 over both planes: each plane's own lowest, merged"
    else bad "freq $c --modes 120, both planes" "rc $rc_both $rc_in $rc, $(e)"; fi
done
# a welded chain of 256 links (a 12 m cantilever, every joint only
# continuing the beam in and out of the plane: assembled as one member):
# its 8 lowest out-of-plane frequencies at the closed forms (7 bending
# lambda^2/(2 pi L^2) sqrt(E Iy/(rho A)), then torsion 1/(4 L)
# sqrt(G J/(rho Ip)), G = E/2.6, Ip = I + Iy), and the torsion mode's twist
# the sine of pi x/(2 L) with no dz
awk 'BEGIN { n = 256; print "material, steel, 2.06e11, 7800"; print "section, bar, 1.0e-3, 8.33e-7, , 5.1e-7, 1.2e-6"
             for (k = 0; k <= n; k++) printf "joint, J%d, %.17g, 0\n", k, 12 * k / n
             print "ground, J0"; for (k = 0; k < n; k++) printf "link, l%d, J%d, J%d, steel, bar, fixed, fixed\n", k, k, k + 1 }' \
    > "$tmpd/chain.csv"
run "$TMFREQ" freq "$tmpd/chain.csv" --plane out --modes 8 --tol 1e-13
worst=$(awk -F, 'BEGIN { split("1.8751040687119611 4.694091132974175 7.854757438237613 10.995540734875467 14.13716839104647 17.278759532088237 20.42035225104125", lam, " ")
                          pi = 3.14159265358979324; E = 2.06e11; rho = 7800; L = 12
                          for (i = 1; i <= 7; i++) ref[i] = lam[i]^2 / (2 * pi * L^2) * sqrt(E * 5.1e-7 / (rho * 1e-3))
                          ref[8] = 1 / (4 * L) * sqrt(E / 2.6 * 1.2e-6 / (rho * (8.33e-7 + 5.1e-7))) }
                 NR > 1 { d = $2 / ref[NR - 1] - 1; if (d < 0) d = -d; if (d > w) w = d; n++ }
                 END { if (n != 8) print 1; else printf "%.3g\n", w }' "$out")
if [ "$rc" -eq 0 ] && awk -v w="$worst" 'BEGIN { exit !(w < 1e-10) }'; then
    ok "welded chain of 256 links out of plane: 8 frequencies within $worst of the closed forms"
else bad "welded chain oop" "rc $rc, worst $worst, $(o) $(e)"; fi
run "$TMFREQ" shape "$tmpd/chain.csv" --plane out --mode 8
tw=$(awk -F, 'NR > 2 { a = $8 < 0 ? -$8 : $8; if (a > m) { m = a; sg = $8 < 0 ? -1 : 1 }; x[NR] = $3; t[NR] = $8; z[NR] = $7 }
              END { for (i in x) { d = t[i] * sg / m - sin(3.14159265358979324 * x[i] / 24); if (d < 0) d = -d
                                   if (d > w) w = d; a = z[i] < 0 ? -z[i] : z[i]; if (a > zm) zm = a }
                    printf "%.3g %.3g\n", w, zm / m }' "$out")
if [ "$rc" -eq 0 ] && awk -v t="$tw" 'BEGIN { split(t, a, " "); exit !(a[1] < 1e-9 && a[2] < 1e-9) }'; then
    ok "welded chain out of plane: the torsion mode's twist is the sine, no dz (differences $tw)"
else bad "welded chain oop shape" "rc $rc, $tw, $(e)"; fi
summary
