#!/bin/sh
# shape and energy over both planes (docs/out-of-plane.md): the columns
# dz,twist, the mode numbering over the merged list, the scaling, the
# in-plane modes unchanged, a torsion mode's twist against its sine.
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
run "$TMFREQ" shape "$tmpd/L.csv" --mode 1
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$out")" = "link,s,x,y,dx,dy,dz,twist" ] &&
   grep -q 'mode 1: 119.190616955 Hz (out of plane)$' "$err" &&
   awk -F, 'NR > 1 { if ($5 != 0 || $6 != 0) bad = 1; z = $7 < 0 ? -$7 : $7; if (z > big) big = z; if ($7 == 1) one = 1 }
            END { exit !(!bad && big == 1 && one) }' "$out"; then
    ok "shape --mode 1 of the L grillage: out of plane (119.19 Hz), dx = dy = 0, the largest dz exactly 1"
else bad "shape oop" "rc $rc, $(o) $(e)"; fi
# welded corner: arm a's twist (about +x) is the slope of arm b along +y there,
# and arm b's twist (about +y) minus the slope of arm a along +x
awk -F, '$1 == "a" && $2 == 0 { print $8 } $1 == "b" && $2 == 0 { print $8 }' "$out" > "$tmpd/tw"
slope() { awk -F, -v l="$1" '$1 == l && NR > 1 { n++; s[n] = $2; z[n] = $7 } END {
    # one-sided second-order difference at s = 0
    h = s[2] - s[1]; printf "%.10g\n", (-3 * z[1] + 4 * z[2] - z[3]) / (2 * h) }' "$out"; }
ta=$(sed -n 1p "$tmpd/tw"); tb=$(sed -n 2p "$tmpd/tw"); sb=$(slope b); sa=$(slope a)
if close "$ta" "$sb" 2e-2 && close "$tb" "$(awk -v x="$sa" 'BEGIN { print -x }')" 2e-2; then
    ok "L grillage corner: twist of one arm = the slope of the other ($ta vs $sb, $tb vs -($sa))"
else bad "corner compatibility" "$ta $sb $tb $sa"; fi
run "$TMFREQ" shape "$tmpd/L.csv" --mode 2
cp "$out" "$tmpd/m2"
run "$TMFREQ" shape "$tmpd/L.csv" --mode 1 --plane in
if awk -F, 'NR > 1 && ($7 != 0 || $8 != 0) { exit 1 }' "$tmpd/m2" &&
   cut -d, -f1-6 "$tmpd/m2" | cmp -s - "$out" && [ "$(head -n 1 "$out")" = "link,s,x,y,dx,dy" ]; then
    ok "shape --mode 2 (the first in-plane mode): dz = twist = 0, dx, dy those of --plane in --mode 1 bit for bit"
else bad "in-plane mode of both" "$(head -n 3 "$tmpd/m2" | tr '\n' ' ')"; fi
run "$TMFREQ" shape "$tmpd/L.csv" --mode 2 --plane out
if [ "$rc" -eq 0 ] && grep -q 'mode 2: 468.473941597 Hz (out of plane)$' "$err"; then
    ok "shape --plane out --mode 2: the second out-of-plane mode (468.47 Hz)"
else bad "--plane out" "rc $rc $(e)"; fi
# a round cantilever with G: its first torsion mode twist sin(pi s / (2 L)),
# the largest twist 1 rad, no displacement
cat > "$tmpd/rod.csv" <<'CASE'
material, steel, 2.06e11, 7800, 7.9e10
round, rod, 0.01
joint, O, 0, 0
joint, T, 0.3, 0.4
ground, O
link, r, O, T, steel, rod
CASE
run "$TMFREQ" shape "$tmpd/rod.csv" --plane out --mode 5
ft=$(awk 'BEGIN { printf "%.17g", 1 / (4 * 0.5) * sqrt(7.9e10 / 7800) }')
fs=$(sed -n 's/.*mode 5: \([0-9.]*\) Hz (out of plane)$/\1/p' "$err")
if [ "$rc" -eq 0 ] && close "$fs" "$ft" 1e-9 &&
   awk -F, 'NR > 1 { r = sin(3.14159265358979324 * $2 / 1.0); d = $8 - r; if (d < 0) d = -d; if (d > w) w = d
                     z = $7 < 0 ? -$7 : $7; if (z > zz) zz = z }
            END { exit !(w < 1e-9 && zz < 1e-12) }' "$out"; then
    ok "round cantilever mode 5: torsion at $ft Hz, twist = sin(pi s / (2 L)) to 1e-9, |dz| < 1e-12"
else bad "torsion shape" "rc $rc $fs $(e)"; fi
run "$TMFREQ" shape "$tmpd/L.csv" --mode 1 --method fem --plane both
if [ "$rc" -eq 1 ] && grep -q 'finite element model is in plane only' "$err"; then
    ok "shape --method fem --plane both: a usage error"
else bad "fem plane" "rc $rc $(e)"; fi
run "$TMFREQ" shape cases/fourbar.csv --mode 2 --plane out
if [ "$rc" -eq 1 ] && grep -q "needs the out-of-plane data" "$err"; then
    ok "shape --plane out without the data: a usage error naming the section"
else bad "no data" "rc $rc $(e)"; fi
summary
