#!/bin/sh
# The running-speed preload (docs/speed.md) end to end, against closed forms
# and the independent finite element model:
#   - a crank alone at speed is the rotating cantilever (geometric stiffness
#     only): its first three frequencies are the flapwise Southwell values
#     (30-digit references of tests/test_beam.c, scripts/refs/beamcol_ref.py);
#   - a slider-crank with a heavy slider, a stiff crank and a nearly massless
#     rod buckles at its inner dead centre when the rod's compression
#     M r (1 - r/l) Omega^2 reaches its Euler load pi^2 EI / l^2;
#   - the FEM (its own static solve and consistent geometric stiffness)
#     converges onto the TMM like h^4, with speed, gravity and a load;
#   - shape --rpm: the rotating cantilever's first mode shape at lambda = 12
#     against an mpmath reference (scripts/refs/beamcol_ref.py shape);
#   - exit status 5 on a buckled configuration (a sweep before any row),
#     --rpm 0 is the frozen model bit for bit, and the case errors.
. "$(dirname "$0")/lib.sh"

# ---- the rotating cantilever ------------------------------------------------
# E = 2.385e11, rho = 7850, A = 1.9e-4, I = 3.1e-9, L = 0.731 (non-round)
cat > "$tmpd/spin.csv" <<'CASE'
material, steel, 2.385e11, 7850
section, s, 1.9e-4, 3.1e-9
joint, O, 0.0, 0.0
joint, T, 0.731, 0.0
ground, O
link, crank, O, T, steel, s, fixed, pin
drive, crank, O
CASE
# t = sqrt(rho A L^4 / (E I)): lambda = Omega t, omega = nondim / t
t=$(awk 'BEGIN { printf "%.17g", sqrt(7850 * 1.9e-4 * 0.731^4 / (2.385e11 * 3.1e-9)) }')
for lam in "4 5.5850014208848151189 24.273349394448702698 63.966760493114902231" \
           "12 13.170150487506176804 37.603112331191865581 79.614478489457206781"; do
    set -- $lam
    rpm=$(awk -v l="$1" -v t="$t" 'BEGIN { printf "%.17g", l / t * 60 / (2 * 3.14159265358979324) }')
    run "$TMFREQ" freq "$tmpd/spin.csv" --rpm "$rpm" --modes 3
    okall=$rc
    for k in 1 2 3; do
        ref=$(eval echo "\$$((k + 1))")
        want=$(awk -v w="$ref" -v t="$t" 'BEGIN { printf "%.17g", w / t / (2 * 3.14159265358979324) }')
        got=$(awk -F, -v k=$k 'NR == k + 1 { print $2 }' "$out")
        close "$got" "$want" 1e-10 || okall=1
    done
    if [ "$okall" -eq 0 ]; then ok "rotating cantilever lambda $1: Southwell frequencies to 1e-10"
    else bad "rotating cantilever lambda $1" "rc $rc, $(o) $(e)"; fi
done
# the preload itself: N(s) = rho A Omega^2 (L^2 - s^2) / 2 at the root and mid-span
run "$TMFREQ" preload "$tmpd/spin.csv" --rpm 1000
om=$(awk 'BEGIN { printf "%.17g", 1000 * 2 * 3.14159265358979324 / 60 }')
n0=$(awk -F, 'NR == 2 { print $3 }' "$out"); nm=$(awk -F, 'NR == 22 { print $3 }' "$out")
if close "$n0" "$(awk -v w="$om" 'BEGIN { printf "%.17g", 7850 * 1.9e-4 * w * w * 0.731^2 / 2 }')" 1e-12 &&
   close "$nm" "$(awk -v w="$om" 'BEGIN { printf "%.17g", 7850 * 1.9e-4 * w * w * (0.731^2 - 0.3655^2) / 2 }')" 1e-12; then
    ok "rotating cantilever: preload N(s) = rho A Omega^2 (L^2 - s^2)/2"
else bad "rotating cantilever preload" "$(head -3 "$out" | tr '\n' ' ') $(e)"; fi

# ---- the slider-crank buckling closed form ------------------------------------
# crank r = 0.0537 (stiff), rod l = 0.2117, slider 2.31 kg at the guide;
# inner dead centre at crank angle 180 deg (the rod along the guide)
slider() { # $1 crank I, $2 rod density
cat > "$tmpd/sc.csv" <<CASE
material, steel, 2.06e11, 7800
material, light, 2.06e11, $2
section, crank, 1e-3, $1
section, rod, 1.3e-4, 1.1e-10
joint, O2, 0, 0
joint, A, 0.0537, 0
joint, C, 0.2654, 0, 2.31
ground, O2
slider, C, 0
link, crank, O2, A, steel, crank, fixed, pin
link, rod, A, C, light, rod
drive, crank, O2
CASE
}
want=$(awk 'BEGIN { pi = 3.14159265358979324; r = 0.0537; l = 0.2117; pe = pi * pi * 2.06e11 * 1.1e-10 / (l * l);
                     printf "%.17g", sqrt(pe / (2.31 * r * (1 - r / l))) * 60 / (2 * pi) }')
prev=1
for v in "1e-7 100" "1e-5 1"; do
    set -- $v
    slider "$1" "$2"
    run "$TMFREQ" buckling "$tmpd/sc.csv" --from 180 --to 180 --step 1
    got=$(awk -F, 'NR == 2 { print $2 }' "$out")
    dev=$(awk -v a="$got" -v b="$want" 'BEGIN { d = (a - b) / b; if (d < 0) d = -d; printf "%.3g", d }')
    if [ "$rc" -eq 0 ] && awk -v d="$dev" -v p="$prev" 'BEGIN { exit !(d < p && d < 1e-3) }'; then
        ok "slider-crank buckling: crank I $1, rod rho $2: $got rpm, $dev from the closed form $want"
    else bad "slider-crank buckling ($1, $2)" "rc $rc, $got against $want ($dev), $(e)"; fi
    prev=$dev
done
if awk -v d="$prev" 'BEGIN { exit !(d < 1e-5) }'; then ok "slider-crank buckling converges onto the closed form (< 1e-5)"
else bad "slider-crank buckling limit" "$prev"; fi

# ---- FEM onto TMM with speed, gravity and a load --------------------------------
{ grep -v '^speed' cases/aluminium_fourbar.csv; echo "speed, 250"; echo "gravity, 0, -9.81"; echo "load, B, 3.5, -2.2"; } > "$tmpd/al.csv"
run "$TMFREQ" compare "$tmpd/al.csv" --angle 37 --elements 8
d8=$(awk -F, 'NR == 2 { d = $5; if (d < 0) d = -d; print d }' "$out")
run "$TMFREQ" compare "$tmpd/al.csv" --angle 37 --elements 16
d16=$(awk -F, 'NR == 2 { d = $5; if (d < 0) d = -d; print d }' "$out")
if [ "$rc" -eq 0 ] && awk -v a="$d8" -v b="$d16" 'BEGIN { r = a / b; exit !(b > 0 && r > 12 && r < 20 && b < 1e-5) }'; then
    ok "compare with speed, gravity and load: FEM converges onto TMM like h^4 ($d8, $d16)"
else bad "compare with preload" "rc $rc, $d8 $d16, $(e)"; fi

# ---- buckling: exit 5, before any row ----------------------------------------------
run "$TMFREQ" sweep cases/aluminium_fourbar.csv --rpm 800
if [ "$rc" -eq 5 ] && [ ! -s "$out" ] && grep -q "rpm the linkage buckles under its preload (1 buckled mode)" "$err"; then
    ok "sweep at 800 rpm: exit 5 before any row, naming angle, speed and buckled modes"
else bad "sweep buckled" "rc $rc, $(o) $(e)"; fi
run "$TMFREQ" freq cases/aluminium_fourbar.csv --rpm 800 --angle 22.9
if [ "$rc" -eq 5 ] && [ ! -s "$out" ]; then ok "freq on a buckled configuration: exit 5"; else bad "freq buckled" "rc $rc $(e)"; fi
run "$TMFREQ" buckling cases/aluminium_fourbar.csv --from 0 --to 360 --step 10
low=$(sed -n 's/.*lowest buckling speed \([0-9.e+]*\) rpm.*/\1/p' "$err")
min=$(awk -F, 'NR > 1 && $2 != "" { if (m == "" || $2 < m) m = $2 } END { print m }' "$out")
if [ "$rc" -eq 0 ] && awk -v l="$low" -v m="$min" 'BEGIN { exit !(l > 0 && l <= m && l < 1000) }'; then
    ok "buckling: the refined lowest speed ($low rpm) is at or below the sampled ($min) and below 1000 rpm"
else bad "buckling lowest" "rc $rc, $low $min, $(e)"; fi

# ---- mode shapes at speed: the TMM's against the FEM's ------------------------------
run "$TMFREQ" shape cases/aluminium_fourbar.csv --mode 1 --angle 40 --plane in; cp "$out" "$tmpd/s1"; cp "$err" "$tmpd/e1"
run "$TMFREQ" shape cases/aluminium_fourbar.csv --mode 1 --angle 40 --method fem --elements 32 --plane in
mac=$(paste -d, "$tmpd/s1" "$out" | awk -F, 'NR > 1 { ab += $5 * $11 + $6 * $12; aa += $5 * $5 + $6 * $6; bb += $11 * $11 + $12 * $12 }
    END { printf "%.12f", ab * ab / (aa * bb) }')
ft=$(sed -n 's/.*mode 1: \([0-9.]*\) Hz.*/\1/p' "$tmpd/e1"); ff=$(sed -n 's/.*mode 1: \([0-9.]*\) Hz.*/\1/p' "$err")
if [ "$rc" -eq 0 ] && awk -v m="$mac" 'BEGIN { exit !(m > 0.99999) }' && close "$ff" "$ft" 1e-6; then
    ok "shape at 300 rpm: TMM and FEM (32 elements) shapes agree (MAC $mac), frequencies to 1e-6"
else bad "shape at speed" "rc $rc, MAC $mac, $ft $ff"; fi

# ---- shape --rpm: the rotating cantilever's first mode against mpmath ----------------
# lambda = 12 (the crank of spin.csv, no speed record: the speed is --rpm's);
# w(s)/w(L) at s = i L/40 from python3 scripts/refs/beamcol_ref.py shape
# (30 digits, the null vector of the determinant at its root
# 13.170150487506176804), printed to 15 digits
ref='0.0 0.00265732065209527 0.00994713532862192 0.020996082561712 0.0350997774266949
0.0516903171055855 0.0703099166114368 0.0905895537509898 0.11223169735148 0.134996356476273
0.158689825104295 0.183155610454515 0.208267127283471 0.233921818137784 0.260036423372475
0.286543177047371 0.313386747550458 0.340521776632121 0.367910898869053 0.395523146584692
0.423332663912136 0.451317668806743 0.479459614069059 0.507742508375405 0.536152366384909
0.564676763565844 0.593304476758488 0.622025195905121 0.650829296018521 0.679707661473751
0.708651557201719 0.737652543411145 0.766702432112404 0.795793284979368 0.824917452956538
0.854067658469973 0.88323712108605 0.912419726924134 0.941610241005354 0.970804559952044 1.0'
rpm=$(awk -v t="$t" 'BEGIN { printf "%.17g", 12 / t * 60 / (2 * 3.14159265358979324) }')
dev() { # the largest |dy/dy(tip) - ref| over the 41 points of $out
    awk -F, 'NR > 1 { print $6 }' "$out" | awk -v r="$ref" '{ y[NR] = $1 } END {
        n = split(r, w, " "); if (NR != n) { print "rows"; exit }
        for (i = 1; i <= n; i++) { d = y[i] / y[n] - w[i]; if (d < 0) d = -d; if (d > m) m = d }
        printf "%.3g", m }'
}
run "$TMFREQ" shape "$tmpd/spin.csv" --mode 1 --rpm "$rpm"; d12=$(dev); r12=$rc
run "$TMFREQ" shape "$tmpd/spin.csv" --mode 1; d0=$(dev)
if [ "$r12" -eq 0 ] && awk -v a="$d12" -v b="$d0" 'BEGIN { exit !(a < 1e-9 && b > 1e-2) }'; then
    ok "shape --rpm: rotating cantilever mode 1 at lambda 12 within $d12 of mpmath (frozen: $d0 off)"
else bad "shape --rpm rotating cantilever" "rc $r12, $d12 (frozen $d0), $(e)"; fi
# --rpm overrides the case's speed: the same shape as the case with that speed
grep -v '^speed' cases/aluminium_fourbar.csv > "$tmpd/al250.csv"; echo "speed, 250" >> "$tmpd/al250.csv"
run "$TMFREQ" shape "$tmpd/al250.csv" --mode 2 --angle 40; cp "$out" "$tmpd/s250"
run "$TMFREQ" shape cases/aluminium_fourbar.csv --mode 2 --angle 40; cp "$out" "$tmpd/s300"
run "$TMFREQ" shape cases/aluminium_fourbar.csv --mode 2 --angle 40 --rpm 250
if [ "$rc" -eq 0 ] && cmp -s "$out" "$tmpd/s250" && ! cmp -s "$out" "$tmpd/s300"; then
    ok "shape --rpm 250 overrides the case's speed (300): the shape of the case at 250 rpm"
else bad "shape --rpm override" "rc $rc $(e)"; fi

# ---- no speed: the frozen model, bit for bit -----------------------------------------
grep -v '^speed' cases/aluminium_fourbar.csv > "$tmpd/frozen.csv"
run "$TMFREQ" sweep "$tmpd/frozen.csv"; cp "$out" "$tmpd/f0"
run "$TMFREQ" sweep cases/aluminium_fourbar.csv --rpm 0
if cmp -s "$out" "$tmpd/f0"; then ok "--rpm 0 is the frozen model bit for bit"; else bad "--rpm 0" "differs"; fi

# ---- errors ----------------------------------------------------------------------------
printf 'material, s, 2e11, 7800\nsection, r, 1e-4, 8e-10\njoint, A, 0, 0\njoint, B, 1, 0\nground, A\nlink, l, A, B, s, r, fixed, pin\nspeed, 100\n' > "$tmpd/nodrive.csv"
run "$TMFREQ" freq "$tmpd/nodrive.csv"
if [ "$rc" -eq 2 ] && grep -q "nodrive.csv:7: a speed needs a drive" "$err"; then ok "a speed without a drive: exit 2 at the speed record"
else bad "speed without drive" "rc $rc $(e)"; fi
grep -v '^drive\|^speed' cases/aluminium_fourbar.csv | sed 's/fixed, pin/pin, pin/' > "$tmpd/mech.csv"
echo "gravity, 0, -9.81" >> "$tmpd/mech.csv"
run "$TMFREQ" freq "$tmpd/mech.csv"
if [ "$rc" -eq 2 ] && grep -q "the preload needs a model with no zero-frequency mode" "$err"; then ok "gravity on a mechanism: exit 2"
else bad "preload on a mechanism" "rc $rc $(e)"; fi
run "$TMFREQ" freq cases/aluminium_fourbar.csv --rpm -5
if [ "$rc" -eq 1 ]; then ok "--rpm -5: usage error"; else bad "--rpm -5" "rc $rc"; fi
summary
