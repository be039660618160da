#!/bin/sh
# Out-of-plane modes (docs/out-of-plane.md): freq --plane in|out|both, the
# plane column, the notes, and the numbers against closed forms and the
# 30-digit reference of scripts/refs/oop_ref.py (lgrid).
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
for args in "compare --plane out" "sweep --plane out --track" "sweep --plane both --rpm 100" "freq --plane sideways" "freq --plane both --method fem"; do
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
if [ "$rc" -eq 0 ] && grep -q 'note: out-of-plane modes not computed: --track follows in-plane modes only' "$err"; then
    ok "sweep --track: in plane, with a note"
else bad "sweep --track" "rc $rc, $(e)"; fi
summary
