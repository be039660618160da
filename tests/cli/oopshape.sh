#!/bin/sh
# shape and energy over both planes (docs/out-of-plane.md): the columns
# dz,twist, the mode numbering over the merged list, the scaling, the
# in-plane modes unchanged, a torsion mode's twist against its sine, the
# finite element shapes and energies against the transfer matrix's; the
# out-of-plane energies' d ln f / d ln p against central differences of the
# frequencies of modified cases, and the merged listing; sweep --track over
# both planes through a crossing of an in-plane and an out-of-plane mode,
# frozen and under the preload of a speed; energy under a preload out of
# the plane; critical over both planes, frozen and with the preload.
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
# ---- shape --method fem out of the plane: the L grillage's first mode by the
# finite elements against the transfer matrix shape, the largest differences
# of dz and of the twist falling from 16 to 32 elements (dz like h^4, the
# twist like h^2: linear torsion elements; tests/test_oopfemshape.c).  At 32
# elements the twist within 1e-5 rad, twice its linear interpolation's bound
# h^2/8 max|phi''| = 4.6e-6 (arm a: |phi''| at most 0.42 rad/m^2 at this
# scale, by second differences of the transfer matrix shape); dz within 1e-6
# (cubic elements: the cantilever's shape error is 3.3 times its frequency's,
# here 5e-9 relative: 2e-8 expected)
"$TMFREQ" shape "$tmpd/L.csv" --mode 1 > "$tmpd/Lt" 2>/dev/null
fem_diff() { paste -d, "$tmpd/Lt" "$1" | awk -F, 'NR > 1 { d = $7 - $15; if (d < 0) d = -d; if (d > z) z = d
    d = $8 - $16; if (d < 0) d = -d; if (d > t) t = d } END { printf "%.6g %.6g\n", z, t }'; }
run "$TMFREQ" shape "$tmpd/L.csv" --mode 1 --method fem --plane both --elements 16
cp "$out" "$tmpd/Lf16"
run "$TMFREQ" shape "$tmpd/L.csv" --mode 1 --method fem --plane out --elements 32
"$TMFREQ" freq "$tmpd/L.csv" --method fem --elements 32 --modes 1 > "$tmpd/Lq" 2>/dev/null
fq=$(awk -F, 'NR == 2 { printf "%.12g", $2 }' "$tmpd/Lq")
set -- $(fem_diff "$tmpd/Lf16") $(fem_diff "$out")
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$out")" = "link,s,x,y,dx,dy,dz,twist" ] &&
   grep -q "mode 1: $fq Hz (out of plane)\$" "$err" &&
   awk -v z16="$1" -v t16="$2" -v z32="$3" -v t32="$4" \
       'BEGIN { exit !(z32 < 1e-6 && t32 < 1e-5 && z16 > 3 * z32 && t16 > 3 * t32) }'; then
    ok "shape --method fem --plane out: the L grillage's mode 1 at $fq Hz, against the tmm: dz $1 -> $3, twist $2 -> $4"
else bad "fem shape oop" "rc $rc ($fq) $* $(e)"; fi
# the mode numbering of shape --method fem: that of freq --method fem over
# the planes selected (the four-bar: out, in, out, in)
"$TMFREQ" freq cases/fourbar.csv --method fem --modes 4 > "$tmpd/fq4" 2>/dev/null
want=$(awk -F, 'NR > 1 { printf "%s %.12g %s;", $1, $2, $3 }' "$tmpd/fq4")
got=""
for k in 1 2 3 4; do
    got="$got$("$TMFREQ" shape cases/fourbar.csv --method fem --mode $k 2>&1 >/dev/null |
        sed -n 's/.*: mode \([0-9]*\): \([0-9.]*\) Hz (\([a-z]*\)[a-z ]* plane)$/\1 \2 \3;/p')"
done
run "$TMFREQ" shape cases/fourbar.csv --method fem --plane out --mode 2
f2=$(awk -F, '$3 == "out" { n++; if (n == 2) printf "%.12g", $2 }' "$tmpd/fq4")
if [ "$got" = "$want" ] && [ "$rc" -eq 0 ] && grep -q "mode 2: $f2 Hz (out of plane)\$" "$err"; then
    ok "shape --method fem --mode 1..4: the modes of freq --method fem ($want), --plane out --mode 2 the second out"
else bad "fem shape numbering" "$got vs $want; rc $rc $(e)"; fi
sed 's/^\(section, rod, 1.0e-4, 8.33e-10\),.*$/\1/' cases/fourbar.csv > "$tmpd/nodata.csv"
run "$TMFREQ" shape "$tmpd/nodata.csv" --mode 2 --plane out
if [ "$rc" -eq 1 ] && grep -q "needs the out-of-plane data" "$err"; then
    ok "shape --plane out without the data: a usage error naming the section"
else bad "no data" "rc $rc $(e)"; fi
# ---- energy out of the plane: central differences (as tests/cli/energy.sh:
# h = 1e-4, roots to 1e-14, tolerance 1e-7 on D = ln(f+/f-) / ln((1+h)/(1-h)))
h=1e-4
tol=1e-7
mk() {
    awk -v t="$1" -v f="$2" '{
        while (match($0, /@[A-Za-z0-9_]+=[^@]+@/)) {
            split(substr($0, RSTART + 1, RLENGTH - 2), kv, "=")
            v = kv[1] == t ? sprintf("%.17g", kv[2] * f) : kv[2]
            $0 = substr($0, 1, RSTART - 1) v substr($0, RSTART + RLENGTH)
        }
        print }'
}
# params TOKEN: the (item parameter) pairs that scaling TOKEN scales out of the plane
params() {
    n=${1#*_}
    case $1 in
    E_*) echo "$n EIy $n GJ" ;;   # G = E / 2.6
    Iy_*) echo "$n EIy" ;;
    J_*) echo "$n GJ" ;;
    Ip_*) echo "$n rhoIp" ;;
    A_*) echo "$n rhoA" ;;
    rho_*) echo "$n rhoA $n rhoIp" ;;
    m_*) echo "$n mass" ;;
    tk_*) echo "$n tilt_k" ;;
    tk2_*) echo "$n tilt_k2" ;;
    esac
}
cat > "$tmpd/fb.tpl" <<'CASE'
material, mcrank, @E_crank=2.06e11@, @rho_crank=7800@
material, mcoupler, @E_coupler=2.06e11@, @rho_coupler=7800@
material, mrocker, @E_rocker=2.06e11@, @rho_rocker=7800@
section, scrank, @A_crank=1.0e-4@, 8.33e-10, , @Iy_crank=8.33e-10@, @J_crank=1.40577e-9@, @Ip_crank=1.666e-9@
section, scoupler, @A_coupler=1.0e-4@, 8.33e-10, , @Iy_coupler=6.1e-10@, @J_coupler=1.1e-9@, @Ip_coupler=1.5e-9@
section, srocker, @A_rocker=1.0e-4@, 8.33e-10, , @Iy_rocker=9.2e-10@, @J_rocker=1.6e-9@, @Ip_rocker=1.8e-9@
joint, O2, 0.0, 0.0
joint, A, 0.05, 0.0, @m_A=0.02@
joint, B, 0.26, 0.10, @m_B=0.03@
joint, O4, 0.25, 0.0
ground, O2, O4
tilt, A, @tk_A=2e3@, @tk2_A=3e3@
tilt, O4, @tk_O4=1e3@, @tk2_O4=1.5e3@
link, crank, O2, A, mcrank, scrank, fixed, pin
link, coupler, A, B, mcoupler, scoupler
link, rocker, B, O4, mrocker, srocker
drive, crank, O2
angle, 40
modes, 4
CASE
mk none 1 < "$tmpd/fb.tpl" > "$tmpd/base.csv"
run "$TMFREQ" energy "$tmpd/base.csv" --plane out
cp "$out" "$tmpd/energy.csv"
if [ "$rc" -eq 0 ] && awk -F, 'NR > 1 { if ($4 ~ /^(mass|rhoA|rhoIp|rhoIy)$/) k[$1] += $5; else s[$1] += $5; n = $1 }
        END { for (i = 1; i <= n; i++) if (s[i] < 1 - 1e-8 || s[i] > 1 + 1e-8 || k[i] < 1 - 1e-8 || k[i] > 1 + 1e-8) exit 1; exit n != 4 }' "$out" &&
   ! grep -q 'warning' "$err" && grep -q ',A,tilt_k2,' "$out" && grep -q ',O4,tilt_k,' "$out" && ! grep -q ',EA,\|,EI,\|,O2,' "$out"; then
    ok "energy --plane out: EIy, GJ, rhoA, rhoIp, masses and tilts listed (no in-plane item), shares add up to 1, energies balanced"
else bad "oop energy listing" "rc $rc $(o) $(e)"; fi
# cd_check TOKENS ENERGY [ARGS...]: for each token of the template, the
# change of every out-of-plane frequency over a relative step h up and down
# against the shares d ln f / d ln p of the energy table ENERGY (freq ARGS
# --plane out); sets worst (the largest difference) and fails
cd_check() {
    toks=$1 etab=$2
    shift 2
    fargs="$*" # (set -- below takes the positional parameters)
    worst=0; fails=
    for tok in $toks; do
        mk "$tok" "$(awk -v h=$h 'BEGIN { printf "%.17g", 1 + h }')" < "$tmpd/fb.tpl" > "$tmpd/p.csv"
        mk "$tok" "$(awk -v h=$h 'BEGIN { printf "%.17g", 1 - h }')" < "$tmpd/fb.tpl" > "$tmpd/m.csv"
        # shellcheck disable=SC2086
        "$TMFREQ" freq "$tmpd/p.csv" --plane out --tol 1e-14 $fargs > "$tmpd/fp" 2>/dev/null
        # shellcheck disable=SC2086
        "$TMFREQ" freq "$tmpd/m.csv" --plane out --tol 1e-14 $fargs > "$tmpd/fm" 2>/dev/null
        r=$(paste -d, "$tmpd/fp" "$tmpd/fm" | awk -F, -v h=$h -v p="$(params "$tok")" -v e="$etab" '
            BEGIN { n = split(p, a, " "); for (i = 1; i < n; i += 2) want[a[i] "," a[i + 1]] = 1
                    while ((getline line < e) > 0) { split(line, f, ","); if ((f[3] "," f[4]) in want) pred[f[1]] += f[6] } }
            NR > 1 { d = log($2 / $5) / log((1 + h) / (1 - h)) - pred[$1]; if (d < 0) d = -d
                     if (d > w) w = d; m++ }
            END { printf "%.3g %d", w, m }')
        set -- $r
        if [ "$2" -ne 4 ] || awk -v d="$1" -v t=$tol 'BEGIN { exit !(d > t) }'; then fails="$fails $tok($1, $2 modes)"; fi
        if awk -v d="$1" -v w="$worst" 'BEGIN { exit !(d > w) }'; then worst=$1; fi
    done
}
cd_check "E_crank Iy_crank J_crank Ip_crank A_crank E_coupler Iy_coupler J_coupler Ip_coupler rho_coupler
          Iy_rocker J_rocker Ip_rocker A_rocker m_A m_B tk_A tk2_A tk_O4 tk2_O4" "$tmpd/energy.csv"
if [ -z "$fails" ]; then ok "four-bar out of plane, tilts: d ln f / d ln p of 20 parameters against central differences (worst $worst)"
else bad "oop central differences" "$fails"; fi
# both planes: the modes of energy are those of freq, each with its plane's items
run "$TMFREQ" energy "$tmpd/base.csv" --modes 5
"$TMFREQ" freq "$tmpd/base.csv" --modes 5 > "$tmpd/fq" 2>/dev/null
got=$(awk -F, 'NR > 1 && !($1 in s) { s[$1] = 1; print $1 "," $2 "," (($4 == "EI" || $4 == "EA") ? "in" : "out") }' "$out")
if [ "$rc" -eq 0 ] && [ "$got" = "$(tail -n +2 "$tmpd/fq")" ]; then
    ok "energy over both planes: modes, frequencies and planes those of freq, digit for digit"
else bad "energy both" "$got"; fi
# energy --method fem out of the plane: the same rows as the transfer
# matrix's, the frequencies those of freq --method fem, the shares within
# 2e-5 of the transfer matrix's at 32 elements (tests/test_oopfemshape.c:
# 5e-7 there for Euler-Bernoulli links, converging like h^4)
run "$TMFREQ" energy "$tmpd/base.csv" --method fem --plane out --elements 32
"$TMFREQ" freq "$tmpd/base.csv" --method fem --plane out --elements 32 > "$tmpd/fq" 2>/dev/null
got=$(awk -F, 'NR > 1 && !($1 in s) { s[$1] = 1; print $1 "," $2 ",out" }' "$out")
if [ "$rc" -eq 0 ] && [ "$got" = "$(tail -n +2 "$tmpd/fq")" ] &&
   [ "$(cut -d, -f1,3,4 "$out")" = "$(cut -d, -f1,3,4 "$tmpd/energy.csv")" ] &&
   paste -d, "$tmpd/energy.csv" "$out" | awk -F, 'NR > 1 { d = $5 - $11; if (d < 0) d = -d; if (d > w) w = d }
        END { exit !(w < 2e-5) }'; then
    ok "energy --method fem --plane out: the items of the tmm, frequencies of freq --method fem, shares within 2e-5"
else bad "energy fem" "rc $rc $(o) $(e)"; fi
run "$TMFREQ" energy "$tmpd/base.csv" --method fem --modes 5
"$TMFREQ" freq "$tmpd/base.csv" --method fem --modes 5 > "$tmpd/fq" 2>/dev/null
got=$(awk -F, 'NR > 1 && !($1 in s) { s[$1] = 1; print $1 "," $2 "," (($4 == "EI" || $4 == "EA") ? "in" : "out") }' "$out")
if [ "$rc" -eq 0 ] && [ "$got" = "$(tail -n +2 "$tmpd/fq")" ]; then
    ok "energy --method fem over both planes: modes, frequencies and planes those of freq --method fem"
else bad "energy fem both" "$got"; fi
# ---- --track over both planes: the square four-bar's second out-of-plane
# mode (647 -> 724 Hz) and its second in-plane one (988 -> 643 Hz) cross
# between 70 and 80 deg; tracked, column 3 stays the out-of-plane mode and
# column 4 the in-plane one (each within 1e-9 of its plane's own sweep)
cat > "$tmpd/sq.csv" <<'CASE'
material, steel, 2.06e11, 7800
section, rod, 1.0e-4, 8.33e-10, , 8.33e-10, 1.40577e-9
joint, O2, 0.0, 0.0
joint, A, 0.05, 0.0, 0.02
joint, B, 0.26, 0.10, 0.02
joint, O4, 0.25, 0.0
ground, O2, O4
link, crank, O2, A, steel, rod, fixed, pin
link, coupler, A, B, steel, rod
link, rocker, B, O4, steel, rod
drive, crank, O2
CASE
rng="--from 0 --to 90 --step 10"
"$TMFREQ" sweep "$tmpd/sq.csv" $rng --modes 2 --plane in > "$tmpd/pin" 2>/dev/null
"$TMFREQ" sweep "$tmpd/sq.csv" $rng --modes 2 --plane out > "$tmpd/pout" 2>/dev/null
"$TMFREQ" sweep "$tmpd/sq.csv" $rng --modes 4 > "$tmpd/sorted" 2>/dev/null
run "$TMFREQ" sweep "$tmpd/sq.csv" $rng --modes 4 --track --threads 1
cp "$out" "$tmpd/tr1"
if [ "$rc" -eq 0 ] && grep -q 'track: crossing of f3 and f4 between 70 and 80 deg' "$err" &&
   paste -d, "$tmpd/tr1" "$tmpd/pout" "$tmpd/pin" | awk -F, 'NR > 1 {
       d1 = ($4 - $8) / $8; d2 = ($5 - $11) / $11; d3 = ($2 - $7) / $7; d4 = ($3 - $10) / $10
       if (d1 * d1 > 1e-18 || d2 * d2 > 1e-18 || d3 * d3 > 1e-18 || d4 * d4 > 1e-18) bad = 1 } END { exit bad }' &&
   ! cmp -s "$tmpd/tr1" "$tmpd/sorted"; then
    ok "sweep --track over both planes: the in-plane and out-of-plane modes that cross keep their columns (each its plane's own sweep to 1e-9), the crossing named"
else bad "track both planes" "rc $rc $(e) $(tail -n 3 "$tmpd/tr1" | tr '\n' ' ')"; fi
run "$TMFREQ" sweep "$tmpd/sq.csv" $rng --modes 4 --track --threads 2
if [ "$rc" -eq 0 ] && cmp -s "$out" "$tmpd/tr1"; then ok "sweep --track over both planes: the same rows on 1 and 2 threads"
else bad "track threads" "$(e)"; fi
run "$TMFREQ" sweep "$tmpd/sq.csv" $rng --modes 2 --track --plane out
if [ "$rc" -eq 0 ] && paste -d, "$out" "$tmpd/pout" | awk -F, 'NR > 1 { d = ($2 - $5) / $5; e = ($3 - $6) / $6; if (d * d > 1e-18 || e * e > 1e-18) bad = 1 } END { exit bad }'; then
    ok "sweep --track --plane out: the out-of-plane modes followed (no crossing among them here)"
else bad "track out" "rc $rc $(e)"; fi
# ---- critical over both planes: the frozen bands of the square four-bar;
# mode 1 is out of the plane, its band [60 min f1, 60 max f1] over the
# cycle with both planes merged: the refined extremes against a sweep at
# 0.25 deg steps (at most 1e-6 relative beyond it, never inside it by more)
run "$TMFREQ" critical "$tmpd/sq.csv" --rpm 0:40000 --frozen --modes 3
cp "$out" "$tmpd/crit"
"$TMFREQ" sweep "$tmpd/sq.csv" --from 0 --to 360 --step 0.25 --modes 3 2>/dev/null |
    awk -F, 'NR > 1 { for (k = 2; k <= 4; k++) { if (!(k in lo) || $k < lo[k]) lo[k] = $k; if ($k > hi[k]) hi[k] = $k } }
             END { print "lo,hi"; for (k = 2; k <= 4; k++) printf "%.15g,%.15g\n", 60 * lo[k], 60 * hi[k] }' > "$tmpd/ext"
"$TMFREQ" critical "$tmpd/sq.csv" --rpm 0:40000 --frozen --modes 3 --plane in > "$tmpd/crit_in" 2>/dev/null
if [ "$rc" -eq 0 ] && [ "$(wc -l < "$tmpd/crit")" -eq 4 ] &&
   paste -d, "$tmpd/crit" - < "$tmpd/ext" | awk -F, 'NR == 2 || NR == 3 { lo = ($3 - $5) / $5; hi = ($4 - $6) / $6
       if (lo > 1e-12 || lo < -1e-6 || hi < -1e-12 || hi > 1e-6) bad = 1 } END { exit bad }' - &&
   awk -F, 'NR == 2 { print $4 }' "$tmpd/crit" > "$tmpd/hi1" &&
   [ "$(awk -F, 'NR == 2 { print ($4 < $3 ? 1 : 0) }' "$tmpd/crit_in")" = 0 ] &&
   awk -F, -v h="$(cat "$tmpd/hi1")" 'NR == 2 { exit !(h < $3) }' "$tmpd/crit_in"; then
    ok "critical --frozen over both planes: mode 1 out of the plane, below the first in-plane band; bands within 1e-6 of a 0.25 deg sweep's extremes"
else bad "critical both" "rc $rc $(o) $(e) $(cat "$tmpd/ext" | tr '\n' ' ')"; fi
run "$TMFREQ" critical "$tmpd/sq.csv" --rpm 0:40000 --frozen --modes 3 --track
if [ "$rc" -eq 0 ] && [ "$(wc -l < "$out")" -eq 4 ] && [ "$(sed -n 2p "$out" | cut -d, -f1,2)" = "1,1" ]; then
    ok "critical --frozen --track over both planes: a band per tracked mode"
else bad "critical track both" "rc $rc $(o) $(e)"; fi
# shape with the preload of a speed out of the plane: the square four-bar's
# mode 1 at 15000 rpm is out of the plane at the frequency of freq --plane
# out (the same root) and within 1e-5 of the finite elements' (compare);
# its mode 2 is in plane, the shape of shape --plane in's mode 1
run "$TMFREQ" shape cases/fourbar.csv --mode 1 --rpm 15000
f1=$(sed -n 's/.*mode 1: \([0-9.e+]*\) Hz (out of plane).*/\1/p' "$err")
cp "$out" "$tmpd/shp1"
"$TMFREQ" shape cases/fourbar.csv --mode 1 --rpm 0 > "$tmpd/shp0" 2>/dev/null
fo=$("$TMFREQ" freq cases/fourbar.csv --rpm 15000 --plane out --modes 1 2>/dev/null | awk -F, 'NR == 2 { print $2 }')
ff=$("$TMFREQ" compare cases/fourbar.csv --rpm 15000 --modes 1 --from 0 --to 0 --step 5 --plane out 2>/dev/null | awk -F, 'NR == 2 { print $4 }')
if [ "$rc" -eq 0 ] && [ -n "$f1" ] && close "$f1" "$fo" 1e-11 && close "$f1" "$ff" 1e-5 &&
   ! grep -q 'not computed' "$err" && ! cmp -s "$tmpd/shp1" "$tmpd/shp0" &&
   awk -F, 'NR > 1 && ($7 * $7 + $8 * $8 > 0) { n++ } END { exit !(n > 0) }' "$tmpd/shp1"; then
    ok "shape --rpm out of the plane: $f1 Hz, freq --plane out's, FEM $ff"
else bad "shape preload out" "rc $rc f1 $f1 freq $fo fem $ff $(e)"; fi
run "$TMFREQ" shape cases/fourbar.csv --mode 2 --rpm 15000
"$TMFREQ" shape cases/fourbar.csv --mode 1 --rpm 15000 --plane in 2>/dev/null > "$tmpd/shpin"
if [ "$rc" -eq 0 ] && grep -q '(in plane)' "$err" && cut -d, -f1-6 "$out" | tail -n +2 | cmp -s - "$(tail -n +2 "$tmpd/shpin" > "$tmpd/shpin2"; echo "$tmpd/shpin2")"; then
    ok "shape --rpm over both planes: the in-plane mode 2 is shape --plane in's mode 1"
else bad "shape preload in" "rc $rc $(e)"; fi
# ---- energy under the preload of a speed, out of the plane: the preload
# is the in-plane static solution's, which Iy, J, Ip and the tilts do not
# change, so d ln f / d ln p of those (Rayleigh at the fixed preload) is the
# derivative of the frequency itself: against central differences (as
# above) at 12000 rpm, where the preload rows hold up to a third of the
# strain energy; d ln f / d ln rpm = 2 sum of the preload rows (no gravity,
# no loads); both planes listed as freq lists them, no imbalance warning
rpm=12000
run "$TMFREQ" energy "$tmpd/base.csv" --plane out --rpm $rpm
cp "$out" "$tmpd/epre.csv"
big=$(awk -F, '$4 == "preload" { v = $5 < 0 ? -$5 : $5; if (v > b) b = v } END { printf "%.3g", b }' "$tmpd/epre.csv")
if [ "$rc" -eq 0 ] && ! grep -q 'warning\|not computed' "$err" &&
   awk -F, 'NR > 1 { if ($4 ~ /^(mass|rhoA|rhoIp|rhoIy)$/) k[$1] += $5; else s[$1] += $5; n = $1 }
        END { for (i = 1; i <= n; i++) if (s[i] < 1 - 1e-8 || s[i] > 1 + 1e-8 || k[i] < 1 - 1e-8 || k[i] > 1 + 1e-8) exit 1; exit n != 4 }' "$out" &&
   awk -v b="$big" 'BEGIN { exit !(b > 0.1) }'; then
    ok "energy --plane out at $rpm rpm: preload rows (largest share $big), shares add up to 1, energies balanced"
else bad "oop energy preload" "rc $rc $(o) $(e)"; fi
cd_check "Iy_crank J_crank Ip_crank Iy_coupler J_coupler Ip_coupler Iy_rocker J_rocker tk_A tk2_A tk_O4 tk2_O4" \
    "$tmpd/epre.csv" --rpm "$rpm"
if [ -z "$fails" ]; then ok "four-bar out of plane at $rpm rpm: d ln f / d ln p of Iy, J, Ip and the tilts (12 parameters) against central differences (worst $worst)"
else bad "oop preload central differences" "$fails"; fi
"$TMFREQ" freq "$tmpd/base.csv" --plane out --tol 1e-14 --rpm "$(awk -v h=$h -v r=$rpm 'BEGIN { printf "%.17g", r * (1 + h) }')" > "$tmpd/fp" 2>/dev/null
"$TMFREQ" freq "$tmpd/base.csv" --plane out --tol 1e-14 --rpm "$(awk -v h=$h -v r=$rpm 'BEGIN { printf "%.17g", r * (1 - h) }')" > "$tmpd/fm" 2>/dev/null
r=$(paste -d, "$tmpd/fp" "$tmpd/fm" | awk -F, -v h=$h -v e="$tmpd/epre.csv" '
    BEGIN { while ((getline line < e) > 0) { split(line, f, ","); if (f[4] == "preload") p[f[1]] += 2 * f[6] } }
    NR > 1 { d = log($2 / $5) / log((1 + h) / (1 - h)) - p[$1]; if (d < 0) d = -d; if (d > w) w = d; n++ }
    END { printf "%.3g %d", w, n }')
set -- $r
if [ "$2" -eq 4 ] && awk -v d="$1" -v t=$tol 'BEGIN { exit !(d <= t) }'; then
    ok "four-bar out of plane at $rpm rpm: d ln f / d ln rpm = 2 sum of the preload rows (worst $1)"
else bad "oop preload rpm" "$r"; fi
run "$TMFREQ" energy "$tmpd/base.csv" --modes 6 --rpm $rpm
"$TMFREQ" freq "$tmpd/base.csv" --modes 6 --rpm $rpm > "$tmpd/fq" 2>/dev/null
got=$(awk -F, 'NR > 1 && !($1 in s) { s[$1] = 1; print $1 "," $2 "," (($4 == "EI" || $4 == "EA") ? "in" : "out") }' "$out")
nin=$(awk -F, '$3 == "in"' "$tmpd/fq" | wc -l)
if [ "$rc" -eq 0 ] && [ "$got" = "$(tail -n +2 "$tmpd/fq")" ] && [ "$nin" -ge 1 ] && [ "$nin" -le 5 ] &&
   grep -q 'neglected rotating-frame terms' "$err" && ! grep -q 'not computed\|warning' "$err" &&
   [ "$(grep -c ',preload,' "$out")" -eq 18 ]; then
    ok "energy over both planes at $rpm rpm: modes, frequencies and planes those of freq ($nin in plane), every mode with its preload rows"
else bad "energy both preload" "rc $rc $got $(e)"; fi
# ---- sweep --track under the preload of a speed over both planes: the
# square four-bar at 15000 rpm (its lowest buckling speed 19273 rpm), where
# the preload moves the modes by up to 20 %; its second out-of-plane mode
# and second in-plane one cross between 70 and 80 deg.  Tracked: each row
# a permutation of the ranked sweep's (to 1e-12), column 3 the
# out-of-plane mode and column 4 the in-plane one throughout (each its own
# plane's preloaded sweep to 1e-9), the crossing named
rpm=15000
rng="--from 40 --to 90 --step 10 --rpm $rpm"
"$TMFREQ" sweep "$tmpd/sq.csv" $rng --modes 2 --plane in > "$tmpd/pin" 2>/dev/null
"$TMFREQ" sweep "$tmpd/sq.csv" $rng --modes 2 --plane out > "$tmpd/pout" 2>/dev/null
"$TMFREQ" sweep "$tmpd/sq.csv" $rng --modes 4 > "$tmpd/sorted" 2>/dev/null
"$TMFREQ" sweep "$tmpd/sq.csv" --from 40 --to 90 --step 10 --modes 4 --rpm 0 > "$tmpd/frozen" 2>/dev/null
run "$TMFREQ" sweep "$tmpd/sq.csv" $rng --modes 4 --track --threads 1
cp "$out" "$tmpd/trp"
moved=$(paste -d, "$tmpd/sorted" "$tmpd/frozen" | awk -F, 'NR > 1 { for (k = 2; k <= 5; k++) { d = ($k - $(k + 5)) / $(k + 5); if (d < 0) d = -d; if (d > w) w = d } } END { printf "%.3g", w }')
if [ "$rc" -eq 0 ] && grep -q 'track: crossing of f3 and f4 between 70 and 80 deg' "$err" && ! grep -q 'not computed' "$err" &&
   paste -d, "$tmpd/trp" "$tmpd/sorted" | awk -F, 'NR > 1 {
       for (k = 2; k <= 5; k++) { a[k - 1] = $k; b[k - 1] = $(k + 5) }
       for (i = 1; i <= 4; i++) for (j = i + 1; j <= 4; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
       for (i = 1; i <= 4; i++) { d = (a[i] - b[i]) / b[i]; if (d * d > 1e-24) bad = 1 } } END { exit bad }' &&
   paste -d, "$tmpd/trp" "$tmpd/pout" "$tmpd/pin" | awk -F, 'NR > 1 {
       d1 = ($4 - $8) / $8; d2 = ($5 - $11) / $11; d3 = ($2 - $7) / $7; d4 = ($3 - $10) / $10
       if (d1 * d1 > 1e-18 || d2 * d2 > 1e-18 || d3 * d3 > 1e-18 || d4 * d4 > 1e-18) bad = 1 } END { exit bad }' &&
   ! cmp -s "$tmpd/trp" "$tmpd/sorted" && awk -v m="$moved" 'BEGIN { exit !(m > 0.05) }'; then
    ok "sweep --track --rpm $rpm over both planes: rows permutations of the ranked sweep's, the crossing in-plane and out-of-plane modes keep their columns (each its plane's preloaded sweep), the preload moving them by up to $moved"
else bad "track both planes preload" "rc $rc $(e) $(tail -n 3 "$tmpd/trp" | tr '\n' ' ')"; fi
run "$TMFREQ" sweep "$tmpd/sq.csv" $rng --modes 4 --track --threads 2
if [ "$rc" -eq 0 ] && cmp -s "$out" "$tmpd/trp"; then ok "sweep --track --rpm over both planes: the same rows on 1 and 2 threads"
else bad "track threads preload" "$(e)"; fi
# the bundled aluminium four-bar at its own 300 rpm (f1 moved by up to
# 6 % by the preload): its first out-of-plane mode (column 4 at 0 deg)
# crosses the third in-plane one twice over the cycle; tracked over 6
# columns each row is a permutation of the ranked sweep's (to 1e-12) and
# column 4 is --plane out's f1 at every angle (to 1e-9)
c=cases/aluminium_fourbar.csv
"$TMFREQ" sweep "$c" --modes 6 > "$tmpd/arank" 2>/dev/null
"$TMFREQ" sweep "$c" --modes 6 --rpm 0 > "$tmpd/afroz" 2>/dev/null
"$TMFREQ" sweep "$c" --modes 1 --plane out > "$tmpd/aout" 2>/dev/null
run "$TMFREQ" sweep "$c" --modes 6 --track
moved=$(paste -d, "$tmpd/arank" "$tmpd/afroz" | awk -F, 'NR > 1 { for (k = 2; k <= 7; k++) { d = ($k - $(k + 7)) / $(k + 7); if (d < 0) d = -d; if (d > w) w = d } } END { printf "%.3g", w }')
if [ "$rc" -eq 0 ] && grep -q 'track: crossing of f3 and f4 between 5 and 10 deg' "$err" &&
   [ "$(wc -l < "$out")" -eq "$(wc -l < "$tmpd/arank")" ] &&
   paste -d, "$out" "$tmpd/arank" | awk -F, 'NR > 1 {
       for (k = 2; k <= 7; k++) { a[k - 1] = $k; b[k - 1] = $(k + 7) }
       for (i = 1; i <= 6; i++) for (j = i + 1; j <= 6; j++) if (a[j] < a[i]) { t = a[i]; a[i] = a[j]; a[j] = t }
       for (i = 1; i <= 6; i++) { d = (a[i] - b[i]) / b[i]; if (d * d > 1e-24) bad = 1 } } END { exit bad }' &&
   paste -d, "$out" "$tmpd/aout" | awk -F, 'NR > 1 { d = ($5 - $9) / $9; if (d * d > 1e-18) bad = 1 } END { exit bad }' &&
   ! cmp -s "$out" "$tmpd/arank" && awk -v m="$moved" 'BEGIN { exit !(m > 0.03) }'; then
    ok "sweep --track of $c at its 300 rpm over both planes: rows permutations of the ranked sweep's, the out-of-plane mode in its column through its crossings (the preload moving the modes by up to $moved)"
else bad "track aluminium preload" "rc $rc $(e)"; fi
# ---- critical with the preload of the speeds, out of the plane: each band
# of mode 1 against independent sweeps at single speeds (1 deg steps): in
# the middle of a band k n / 60 lies between min and max of f1 over the
# cycle, 1 % outside its ends it does not, and at an end k n / 60 is the
# extreme of a 0.1 deg sweep within 1e-6 (the upper end of the first
# harmonic excepted: the bands stop at the buckling speed there)
run "$TMFREQ" critical cases/fourbar.csv --rpm 0:30000 --modes 1 --harmonics 3 --plane out
cp "$out" "$tmpd/cpre"
nin=0; nend=0; nbad=0; nrow=$(($(wc -l < "$tmpd/cpre") - 1))
while IFS=, read -r k h lo hi; do
    [ "$k" = mode ] && continue
    for where in in below above; do
        case $where in
            in) n=$(awk -v a="$lo" -v b="$hi" 'BEGIN { printf "%.6f", (a + b) / 2 }') ;;
            below) n=$(awk -v a="$lo" 'BEGIN { printf "%.6f", a * 0.99 }') ;;
            above) [ "$h" -eq 1 ] && continue; n=$(awk -v b="$hi" 'BEGIN { printf "%.6f", b * 1.01 }') ;;
        esac
        r=$("$TMFREQ" sweep cases/fourbar.csv --rpm "$n" --plane out --modes 1 --step 1 2>/dev/null |
            awk -F, -v n="$n" -v h="$h" 'NR > 1 { if (m == "" || $2 < m) m = $2; if ($2 > x) x = $2 }
                END { w = h * n / 60; print (m != "" && w >= m && w <= x) ? "in" : "out" }')
        nin=$((nin + 1))
        if [ "$where" = in ] && [ "$r" != in ]; then nbad=$((nbad + 1)); fi
        if [ "$where" != in ] && [ "$r" != out ]; then nbad=$((nbad + 1)); fi
    done
    for end in lo hi; do # at an end 60 min f1 / k (lo) or 60 max f1 / k (hi) is the speed (0.1 deg sweep)
        [ "$end" = hi ] && [ "$h" -eq 1 ] && continue
        n=$lo; [ "$end" = hi ] && n=$hi
        r=$("$TMFREQ" sweep cases/fourbar.csv --rpm "$n" --plane out --modes 1 --step 0.1 2>/dev/null |
            awk -F, -v n="$n" -v h="$h" -v e="$end" 'NR > 1 { if (m == "" || $2 < m) m = $2; if ($2 > x) x = $2 }
                END { v = 60 * (e == "lo" ? m : x) / h; d = (v - n) / n; print (d * d < 1e-12) ? "ok" : "no" }')
        nend=$((nend + 1))
        [ "$r" = ok ] || nbad=$((nbad + 1))
    done
done < "$tmpd/cpre"
if [ "$rc" -eq 0 ] && [ "$nrow" -ge 3 ] && [ "$nbad" -eq 0 ] && ! grep -q 'not computed' "$err"; then
    ok "critical --plane out with the speeds' preload: $nrow bands of mode 1 agree with $nin single-speed sweeps, $nend ends within 1e-6 of 0.1 deg sweeps"
else bad "critical preload out" "rc $rc rows $nrow, $nbad of $nin speeds disagree $(e)"; fi
# the bands stop at the lower buckling speed of the planes: in plane here
# (as `buckling` says); with Iy / 4 out of plane (a thinner strip) below
# it, where freq --plane out at the critical angle buckles 1e-4 above it
bk=$(sed -n 's/.*lowest buckling speed \([0-9.e+]*\) rpm.*/\1/p' "$("$TMFREQ" buckling cases/fourbar.csv > /dev/null 2> "$tmpd/bk"; echo "$tmpd/bk")")
top=$(awk -F, 'NR > 1 && $4 > t { t = $4 } END { printf "%.15g", t }' "$tmpd/cpre")
sed 's/^section, rod, 1.0e-4, 8.33e-10, , 8.33e-10,/section, rod, 1.0e-4, 8.33e-10, , 2.0825e-10,/' cases/fourbar.csv > "$tmpd/thin.csv"
run "$TMFREQ" critical "$tmpd/thin.csv" --rpm 0:30000 --modes 2 --harmonics 2
tb=$(sed -n 's/.*lowest buckling speed, \([0-9.e+]*\) rpm (crank angle \([0-9.e+-]*\) deg.*/\1 \2/p' "$err")
set -- $tb
ttop=$(awk -F, 'NR > 1 && $4 > t { t = $4 } END { printf "%.15g", t }' "$out")
"$TMFREQ" freq "$tmpd/thin.csv" --angle "$2" --rpm "$(awk -v r="$1" 'BEGIN { printf "%.10g", r * 0.9999 }')" --plane out > /dev/null 2>&1
r1=$?
"$TMFREQ" freq "$tmpd/thin.csv" --angle "$2" --rpm "$(awk -v r="$1" 'BEGIN { printf "%.10g", r * 1.0001 }')" --plane out > /dev/null 2>&1
r2=$?
if [ -n "$bk" ] && close "$top" "$bk" 1e-8 && [ -n "$tb" ] && close "$ttop" "$1" 1e-8 &&
   awk -v a="$1" -v b="$bk" 'BEGIN { exit !(a < 0.8 * b) }' && [ "$r1" -eq 0 ] && [ "$r2" -eq 5 ]; then
    ok "critical with the preload: the bands stop at the lowest buckling speed of both planes ($bk rpm in plane; $1 rpm out of plane with Iy / 4)"
else bad "critical buckling limit" "top $top buckling $bk; thin $tb top $ttop, freq rc $r1 $r2"; fi
# critical --track with the preload of the speeds over both planes: mode 1
# (out of the plane over the whole cycle, crossing nothing) is the
# tracked mode 1 of --plane out, band for band, and the bands stop at the
# lowest buckling speed of both planes, as without --track
run "$TMFREQ" critical "$tmpd/sq.csv" --rpm 0:30000 --harmonics 2 --modes 3 --track
cp "$out" "$tmpd/ctr"
"$TMFREQ" critical "$tmpd/sq.csv" --rpm 0:30000 --harmonics 2 --modes 1 --track --plane out > "$tmpd/cout" 2>/dev/null
"$TMFREQ" critical "$tmpd/sq.csv" --rpm 0:30000 --harmonics 2 --modes 3 --track --plane in > "$tmpd/cin" 2>/dev/null
if [ "$rc" -eq 0 ] && ! grep -q 'not computed' "$err" && grep -q 'bands stop at the lowest buckling speed, 19272.8' "$err" &&
   [ "$(awk -F, 'NR > 1 && $1 == 1' "$tmpd/ctr" | wc -l)" -ge 1 ] &&
   awk -F, 'NR > 1 && $1 == 1' "$tmpd/ctr" | paste -d, - "$(awk -F, 'NR > 1' "$tmpd/cout" > "$tmpd/cout1"; echo "$tmpd/cout1")" |
       awk -F, '{ n++; if ($2 != $6) bad = 1; for (k = 3; k <= 4; k++) { d = ($k - $(k + 4)) / $(k + 4); if (d * d > 1e-18) bad = 1 } }
                END { exit bad || n == 0 }' &&
   ! cmp -s "$tmpd/ctr" "$tmpd/cin"; then
    ok "critical --track with the preload of the speeds over both planes: mode 1's bands those of --plane out's tracked mode 1, stopping at the buckling speed"
else bad "critical track preload" "rc $rc $(o) $(e) $(tr '\n' ' ' < "$tmpd/cout")"; fi
summary
