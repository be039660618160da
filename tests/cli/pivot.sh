#!/bin/sh
# Bell cranks: `pivot, JOINT` welds the fixed ends at a ground joint to each
# other, turning together on a hinge to the frame.
. "$(dirname "$0")/lib.sh"
# Two stiff arms welded at a pivot held by a torsional spring kt, tip masses:
# the first mode is the rigid rotation, f = sqrt(kt / J) / (2 pi) with
# J = sum rho A L^3 / 3 + m L^2, approached like 1/E as the arms stiffen.
bell() {
cat > "$tmpd/bell.csv" <<CASE
material, stiff, $1, 7800
section, arm, 1.1e-4, 9.3e-10
joint, O, 0, 0
joint, A, 0.213, 0, 0.37
joint, B, -0.0421, 0.1573, 0.21
ground, O
pivot, O
spring, O, 0, 0, 1234.5
link, a1, O, A, stiff, arm, fixed, pin
link, a2, O, B, stiff, arm, fixed, pin
modes, 1
CASE
}
want=$(awk 'BEGIN { r = 7800 * 1.1e-4; L1 = 0.213; L2 = sqrt(0.0421^2 + 0.1573^2)
                    J = r * L1^3 / 3 + r * L2^3 / 3 + 0.37 * L1^2 + 0.21 * L2^2
                    printf "%.17g", sqrt(1234.5 / J) / (2 * 3.14159265358979324) }')
prev=1
for E in 2.06e13 2.06e15; do
    bell $E
    run "$TMFREQ" freq "$tmpd/bell.csv"
    got=$(awk -F, 'NR == 2 { print $2 }' "$out")
    dev=$(awk -v a="$got" -v b="$want" 'BEGIN { d = (a - b) / b; if (d < 0) d = -d; printf "%.3g", d }')
    if [ "$rc" -eq 0 ] && awk -v d="$dev" -v p="$prev" 'BEGIN { exit !(d < p / 50) }'; then
        ok "bell crank on a sprung pivot, E $E: $got Hz, $dev from sqrt(kt/J)"
    else bad "bell crank E $E" "rc $rc, $got against $want ($dev), $(e)"; fi
    prev=$dev
done
run "$TMFREQ" freq "$tmpd/bell.csv" --method fem --elements 16
if close "$(awk -F, 'NR == 2 { print $2 }' "$out")" "$got" 1e-9; then ok "bell crank: the FEM agrees"; else bad "bell fem" "$(o)"; fi
# without the pivot record the two arms are clamped: a warning that names the fix
grep -v '^pivot' "$tmpd/bell.csv" > "$tmpd/clamped.csv"
run "$TMFREQ" check "$tmpd/clamped.csv"
if [ "$rc" -eq 0 ] && grep -q "clamped.csv:3: warning: 2 fixed ends are clamped together to the frame at ground joint 'O'; for a bell crank (a ternary link turning on a hinge there) write \`pivot, O\`" "$err"; then
    ok "fixed ends clamped together at a ground joint: warned, the pivot record named"
else bad "clamped warning" "$(e)"; fi
# a four-bar with a bell-crank rocker: mobility 1, swept; the FEM converges onto the TMM
run "$TMFREQ" check cases/bellcrank_fourbar.csv
if grep -q "mobility:  1" "$out" && grep -q "bodies:    3" "$out"; then ok "bell-crank four-bar: 3 bodies, mobility 1"; else bad "bell check" "$(o)"; fi
run "$TMFREQ" compare cases/bellcrank_fourbar.csv --plane in --from 0 --to 90 --step 30 --elements 8
cp "$out" "$tmpd/c8"
run "$TMFREQ" compare cases/bellcrank_fourbar.csv --plane in --from 0 --to 90 --step 30 --elements 16
r=$(paste -d, "$tmpd/c8" "$out" | awk -F, 'NR > 1 && $2 == 1 { a = $5; b = $10; if (a < 0) a = -a; if (b < 0) b = -b; r = a / b; if (m == "" || r < m) m = r } END { print m }')
# (mode 1 carries axial motion: the linear axial elements converge like h^2, bending like h^4)
if [ "$rc" -eq 0 ] && awk -v r="$r" 'BEGIN { exit !(r > 3.5) }'; then ok "bell-crank four-bar: the FEM converges onto the TMM (error ratio per halving >= $r)"
else bad "bell compare" "rc $rc ratio $r"; fi
# An elastic ground bearing: the bell crank's pivot O4 on a spring instead of
# ground.  The spring is elastic, not a rigid-body freedom: the position
# analysis holds O4 and the crank still turns fully; as the bearing stiffens
# the frequencies converge onto the pivoted (ground) bell crank's, like 1/k.
# (In plane: a spring acts in the plane only, so out of the plane O4 is free.)
sprung() {
    sed -e 's/^ground, O2, O4/ground, O2/' -e 's/^pivot, O4/spring, O4, '"$1, $1"'/' \
        cases/bellcrank_fourbar.csv > "$tmpd/sprung.csv"
}
sprung 1e8
run "$TMFREQ" check "$tmpd/sprung.csv"
if [ "$rc" -eq 0 ] && grep -q "^held:      'O4' x, y by its spring in the position analysis (without: mobility 3)" "$out" &&
   grep -q "mobility:  1 " "$out" && grep -q "the crank turns fully" "$out"; then ok "sprung pivot: held in the position analysis, the crank turns fully"
else bad "sprung check" "$(o) $(e)"; fi
run "$TMFREQ" sweep cases/bellcrank_fourbar.csv --from 0 --to 180 --step 60 --modes 3 --plane in
cp "$out" "$tmpd/ground"
prev=1
for k in 1e10 1e12; do
    sprung $k
    run "$TMFREQ" sweep "$tmpd/sprung.csv" --from 0 --to 180 --step 60 --modes 3 --plane in
    dev=$(paste -d, "$tmpd/ground" "$out" | awk -F, 'NR > 1 { for (i = 2; i <= 4; i++) { d = ($(i + 4) - $i) / $i; if (d < 0) d = -d; if (d > m) m = d } } END { printf "%.3g", m }')
    if [ "$rc" -eq 0 ] && awk -v d="$dev" -v p="$prev" 'BEGIN { exit !(d < p / 30 && d > 0) }'; then
        ok "sprung pivot k $k swept: $dev from the ground pivot"
    else bad "sprung sweep k $k" "rc $rc dev $dev prev $prev $(e)"; fi
    prev=$dev
done
# a spring where the rigid constraints already determine the configuration
# holds nothing: the four-bar with a spring at its coupler pin
sed 's/^drive, crank, O2/drive, crank, O2\nspring, B, 3e5, 3e5/' cases/fourbar.csv > "$tmpd/sprB.csv"
run "$TMFREQ" check "$tmpd/sprB.csv"
if [ "$rc" -eq 0 ] && ! grep -q "^held:" "$out" && grep -q "the crank turns fully" "$out"; then ok "a spring on a moving joint of a determined linkage holds nothing"
else bad "sprB" "$(o)"; fi
# holds that cannot make the crank angle determine the configuration: none
# kept (a free dyad on an unsprung joint stays free)
sed -e 's/^ground, O2, O4/ground, O2, O4\njoint, E, 0.4, 0.05\njoint, F, 0.45, 0.12\nspring, F, 1e6, 0/' \
    -e 's/^drive, crank, O2/drive, crank, O2\nlink, d1, O4, E, steel, rod\nlink, d2, E, F, steel, rod/' cases/fourbar.csv > "$tmpd/dyad.csv"
run "$TMFREQ" check "$tmpd/dyad.csv"
if [ "$rc" -eq 0 ] && ! grep -q "^held:" "$out" && grep -q "does not determine the configuration" "$out"; then ok "holds that cannot determine the configuration are not kept"
else bad "dyad" "$(o) $(e)"; fi
summary
