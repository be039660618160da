#!/bin/sh
# Input that catches unit slips: magnitudes no engineering material has are
# warned about (the likely slip named); the numbers are still computed and
# the exit status is 0.
. "$(dirname "$0")/lib.sh"
case_with() { # $1 E, $2 rho
printf 'material, m, %s, %s\nsection, r, 1e-4, 8.33e-10\njoint, A, 0, 0\njoint, B, 0.731, 0\nground, A\nlink, l, A, B, m, r, fixed, pin\nmodes, 1\n' "$1" "$2" > "$tmpd/c.csv"
}
case_with 71 2710
run "$TMFREQ" freq "$tmpd/c.csv"
if [ "$rc" -eq 0 ] && grep -q "c.csv:1: warning: material 'm': E = 71 Pa is implausibly small for a structural material: given in GPa?" "$err"; then
    ok "E in GPa: warned, at the material's line"
else bad "E in GPa" "rc $rc $(e)"; fi
case_with 71e3 2710
run "$TMFREQ" freq "$tmpd/c.csv"
if [ "$rc" -eq 0 ] && grep -q "given in MPa?" "$err"; then ok "E in MPa: warned"; else bad "E in MPa" "rc $rc $(e)"; fi
case_with 71e9 2.71
run "$TMFREQ" freq "$tmpd/c.csv"
if [ "$rc" -eq 0 ] && grep -q "rho = 2.71 kg/m^3 is implausibly small: given in g/cm^3" "$err"; then ok "rho in g/cm^3: warned"
else bad "rho in g/cm^3" "rc $rc $(e)"; fi
case_with 71e9 2710
run "$TMFREQ" freq "$tmpd/c.csv"
if [ "$rc" -eq 0 ] && [ ! -s "$err" ]; then ok "aluminium in SI: no warning"; else bad "plausible material" "$(e)"; fi
for c in cases/*.csv; do
    run "$TMFREQ" check "$c"
    if grep -q "implausibly\|than any material" "$err"; then bad "bundled $c" "$(e)"; fi
done
ok "no bundled case draws a magnitude warning"
# check: the links' lengths, masses and EI, the mass, a four-bar's Grashof class
run "$TMFREQ" check cases/fourbar.csv
want=$(awk -F, '/^material/ { rho = $4 } /^section/ { A = $3 } /^joint/ { x[$2] = $3; y[$2] = $4; m += $5 }
    /^link/ { dx = x[$3] - x[$4]; dy = y[$3] - y[$4]; L += sqrt(dx * dx + dy * dy) }
    END { printf "%.6g", rho * A * L + m }' cases/fourbar.csv)
got=$(sed -n 's/^mass: *\([0-9.e+-]*\) kg.*/\1/p' "$out")
if [ "$rc" -eq 0 ] && close "$got" "$want" 1e-5 && grep -q "four-bar:  Grashof crank-rocker" "$out" &&
   grep -q "coupler      0.232594 m" "$out"; then
    ok "check: link table, the mass ($got kg), Grashof crank-rocker"
else bad "check table" "rc $rc, mass $got want $want"; fi
run "$TMFREQ" check cases/nongrashof_fourbar.csv
if grep -q "four-bar:  non-Grashof" "$out"; then ok "check: a non-Grashof four-bar"; else bad "check non-Grashof" "$(o)"; fi
# a six-bar: each of its four-bar loops (Watt: two, in series through the
# ternary rocker; Stephenson: one, the other loop runs through its ternary
# coupler), the first one's sampled transmission angle against the closed
# form from its lengths (its extremes fall on the sampled crank angles 0, 180;
# printed to 6 digits)
run "$TMFREQ" check cases/watt_sixbar.csv
n4=$(grep -c "^four-bar:  loop" "$out")
l1=$(grep "^four-bar:  loop O2-A-B-O4 (crank, coupler1, tern_b): Grashof crank-rocker" "$out")
mu=$(grep -A1 "loop O2-A-B-O4" "$out" | awk '/^transmission/ { print $2, $4 }')
want=$(echo "$l1" | sed 's/.*input \([0-9.e-]*\), coupler \([0-9.e-]*\), output \([0-9.e-]*\), ground \([0-9.e-]*\) m/\1 \2 \3 \4/' |
       awk '{ a = $1; b = $2; c = $3; d = $4
              for (s = 1; s >= -1; s -= 2) { q = (b * b + c * c - a * a - d * d + 2 * a * d * s) / (2 * b * c)
                                              printf "%.9g ", atan2(sqrt(1 - q * q), q) * 180 / 3.14159265358979324 } }')
if [ "$n4" -eq 2 ] && [ -n "$l1" ] && close "${mu% *}" "$(echo $want | cut -d' ' -f1)" 5e-6 && close "${mu#* }" "$(echo $want | cut -d' ' -f2)" 5e-6; then
    ok "check: the Watt six-bar's two four-bar loops, transmission $mu against $want"
else bad "check six-bar loops" "$n4 loops, '$mu' against '$want': $(o)"; fi
run "$TMFREQ" check cases/stephenson_sixbar.csv
if [ "$(grep -c '^four-bar:  loop' "$out")" -eq 1 ]; then ok "check: the Stephenson six-bar has one four-bar loop"; else bad "Stephenson loops" "$(o)"; fi
# --reachable: a non-Grashof linkage swept limit to limit without computing the range by hand
run "$TMFREQ" check cases/nongrashof_fourbar.csv
lo=$(sed -n 's/^range: *the crank moves between \([-0-9.e+]*\) and .*/\1/p' "$out")
hi=$(sed -n 's/^range: *the crank moves between [-0-9.e+]* and \([-0-9.e+]*\) deg.*/\1/p' "$out")
run "$TMFREQ" sweep cases/nongrashof_fourbar.csv --reachable --step 7
res=$(awk -F, -v lo="$lo" -v hi="$hi" 'NR == 2 { a = $1 } NR == 3 { st = $1 - a } NR > 1 { z = $1; n++ }
    END { d1 = a - lo; d2 = z - hi; if (d1 < 0) d1 = -d1; if (d2 < 0) d2 = -d2
          printf "%d", (d1 < 1e-6 && d2 < 1e-6 && st <= 7 && st > 6.5 && n == int((hi - lo) / 7) + 2) }' "$out")
if [ "$rc" -eq 0 ] && [ "$res" = 1 ]; then ok "sweep --reachable: limit to limit ($lo to $hi deg) in equal steps of at most 7 deg"
else bad "sweep --reachable" "rc $rc, $lo $hi, $(head -3 "$out" | tr '\n' ' ')"; fi
run "$TMFREQ" critical cases/nongrashof_fourbar.csv --rpm 0:60000 --reachable --frozen
if [ "$rc" -eq 0 ] && [ "$(wc -l < "$out")" -gt 1 ]; then ok "critical --reachable"; else bad "critical --reachable" "rc $rc $(e)"; fi
# check's transmission angle against the positions the kinematics gives
# (shape output: the coupler's and rocker's end points) at crank angles 5 deg
# apart, the four-bar turned by 30 deg so that the extremes (at crank angles
# 30 and 210 deg, on the ground line) are among the samples
awk -F, 'BEGIN { OFS = ", "; c = cos(30 * 3.14159265358979 / 180); s = sin(30 * 3.14159265358979 / 180) }
         $1 == "joint" { x = $3; y = $4; $3 = sprintf("%.17g", x * c - y * s); $4 = sprintf("%.17g", x * s + y * c) } { print }' \
    cases/fourbar.csv > "$tmpd/turned.csv"
run "$TMFREQ" check "$tmpd/turned.csv"
line=$(grep "^transmission:" "$out")
rep=$(echo "$line" | awk '{ print $2, $4 }')
: > "$tmpd/mu"
a=0
while [ $a -lt 360 ]; do
    "$TMFREQ" shape "$tmpd/turned.csv" --mode 1 --angle $a 2>/dev/null | awk -F, -v a=$a '
        $1 == "coupler" { if (!ca) { ax = $3; ay = $4; ca = 1 } bx = $3; by = $4 }
        $1 == "rocker" { ox = $3; oy = $4 }
        END { ux = ax - bx; uy = ay - by; vx = ox - bx; vy = oy - by
              print a, atan2(ux * vy - uy * vx < 0 ? -(ux * vy - uy * vx) : ux * vy - uy * vx, ux * vx + uy * vy) * 180 / 3.14159265358979 }' >> "$tmpd/mu"
    a=$((a + 5))
done
sam=$(awk 'NR == 1 || $2 < lo { lo = $2 } NR == 1 || $2 > hi { hi = $2 } END { print lo, hi }' "$tmpd/mu")
if [ "$rc" -eq 0 ] && [ -n "$line" ] && close "${rep% *}" "${sam% *}" 1e-6 && close "${rep#* }" "${sam#* }" 1e-6 &&
   echo "$line" | grep -q "at crank 30 deg.* at 210 deg"; then
    ok "check: transmission angle $rep deg, the kinematics' extremes $sam over the cycle"
else bad "transmission" "check '$line', samples $sam"; fi
# parts: A in mm^2, I in mm^4, A and I in different units, lengths in mm,
# a link shorter than deep, a joint mass in g; the numbers are still computed
part_case() { # $1 A, $2 I, $3 length, $4 tip mass
printf 'material, m, 2.06e11, 7800\nsection, r, %s, %s\njoint, A, 0, 0\njoint, B, %s, 0, %s\nground, A\nlink, l, A, B, m, r, fixed, pin\nmodes, 1\n' "$1" "$2" "$3" "$4" > "$tmpd/p.csv"
}
part_check() { # $1 name, $2 expected message
    run "$TMFREQ" freq "$tmpd/p.csv"
    if [ "$rc" -eq 0 ] && [ "$(wc -l < "$out")" -eq 2 ] && grep -qF "$2" "$err"; then ok "$1: warned"
    else bad "$1" "rc $rc $(e)"; fi
}
part_case 100 8.33e-10 0.731 0
part_check "A in mm^2" "p.csv:2: warning: section 'r': A = 100 m^2 is larger than any machine part: given in mm^2 or cm^2?"
part_case 1e-4 833 0.731 0
# (I in mm^4 on a link of ordinary length is beyond the case limits: an error)
run "$TMFREQ" freq "$tmpd/p.csv"
if [ "$rc" -eq 2 ] && [ ! -s "$out" ] && grep -qF "p.csv:6: link 'l': slenderness L/r = 0.000253" "$err" && grep -q "not a beam (check A and I)" "$err"; then
    ok "I in mm^4: a case error naming the link and A, I"
else bad "I in mm^4" "rc $rc $(e)"; fi
part_case 1e-2 833 500 0
part_check "I in mm^4 on a long member" "p.csv:2: warning: section 'r': I = 833 m^4 is larger than any machine part: given in mm^4 or cm^4?"
part_case 1e-4 8.33e-4 0.731 0
part_check "I in cm^4 with A in m^2" "p.csv:2: warning: section 'r': I / A^2 = 83300 is outside what real sections have"
part_case 1e-4 8.33e-10 731 0
part_check "lengths in mm" "p.csv:6: warning: link 'l': slenderness L/r = 2.53e+05 is beyond any machine link"
part_case 1e-4 8.33e-10 0.005 0
part_check "a link shorter than deep" "p.csv:6: warning: link 'l': slenderness L/r = 1.73: shorter than it is deep"
part_case 1e-4 8.33e-10 0.731 2000
part_check "a joint mass in g" "p.csv:4: warning: joint 'B': mass 2000 kg is 3.51e+03 times the links' total mass: given in g?"
for c in cases/*.csv; do
    run "$TMFREQ" check "$c"
    if grep -q "machine part\|machine link\|real sections\|than it is deep\|given in g?" "$err"; then bad "bundled parts $c" "$(e)"; fi
done
ok "no bundled case (outside cases/extreme) draws a part warning"
summary
