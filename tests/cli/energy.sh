#!/bin/sh
# tmfreq energy: each parameter's share of a mode's strain or kinetic energy
# and d ln f / d ln p, against closed forms and against central differences
# of the frequencies of modified cases.
. "$(dirname "$0")/lib.sh"

# Central differences: the parameter scaled by (1 +- h), h = 1e-4,
#   D = ln(f+ / f-) / ln((1 + h) / (1 - h)),
# differs from d ln f / d ln p by O(h^2) = 1e-8 times the third derivative
# of ln f in ln p over 6 (of order 1 away from a crossing: measured below
# 2e-9 on these cases); the frequencies are solved to 1e-14 and printed
# to 15 digits (1e-14 / 2h = 5e-11), the sensitivities to 10 digits.  So a
# tolerance of 1e-7 (10 h^2) on D.
h=1e-4
tol=1e-7

# mk TOKEN FACTOR < TEMPLATE: the case with every @NAME=VALUE@ replaced by
# VALUE, times FACTOR for NAME = TOKEN.
mk() {
    awk -v t="$1" -v f="$2" '{
        while (match($0, /@[A-Za-z0-9_]+=[^@]+@/)) {
            split(substr($0, RSTART + 1, RLENGTH - 2), kv, "=")
            v = kv[1] == t ? sprintf("%.17g", kv[2] * f) : kv[2]
            $0 = substr($0, 1, RSTART - 1) v substr($0, RSTART + RLENGTH)
        }
        print }'
}

# sums FILE: "mode strain_sum kinetic_sum" of an energy output, per mode
sums() {
    awk -F, 'NR > 1 { if ($4 ~ /^(mass|inertia|rhoA|rhoI|rhoIy|rhoIp)$/) k[$1] += $5; else s[$1] += $5; n = $1 }
             END { for (i = 1; i <= n; i++) print i, s[i], k[i] }' "$1"
}

# check_sums NAME FILE: both kinds of share add up to 1 in every mode
check_sums() {
    if [ -s "$2" ] && sums "$2" | awk '{ if ($2 < 1 - 1e-8 || $2 > 1 + 1e-8 || $3 < 1 - 1e-8 || $3 > 1 + 1e-8) bad = 1 }
                                   END { exit bad }'; then
        ok "$1: the strain shares and the kinetic shares each add up to 1 in every mode"
    else bad "$1 sums" "$(sums "$2" | tr '\n' ' ')"; fi
}

# params TOKEN TIMO: the parameters (item parameter ...) that scaling TOKEN scales
params() {
    n=${1#*_}
    case $1 in
    E_*) echo "$n EI $n EA" ;;
    I_*) if [ "$2" = 1 ]; then echo "$n EI $n rhoI"; else echo "$n EI"; fi ;;
    rho_*) if [ "$2" = 1 ]; then echo "$n rhoA $n rhoI"; else echo "$n rhoA"; fi ;;
    A_*) if [ "$2" = 1 ]; then echo "$n EA $n rhoA $n kGA"; else echo "$n EA $n rhoA"; fi ;;
    G_*) echo "$n kGA" ;;
    m_*) echo "$n mass" ;;
    J_*) echo "$n inertia" ;;
    kx_*) echo "$n kx" ;;
    ky_*) echo "$n ky" ;;
    k_drive) echo "drive k" ;;
    esac
}

# central NAME TEMPLATE TIMO TOKEN...: for each TOKEN, d ln f / d ln p of
# the modes by central differences against the sum of the energy rows of
# the parameters it scales
central() {
    name=$1; tpl=$2; timo=$3; shift 3
    mk none 1 < "$tpl" > "$tmpd/base.csv"
    run "$TMFREQ" energy "$tmpd/base.csv"
    cp "$out" "$tmpd/energy.csv"
    check_sums "$name" "$tmpd/energy.csv"
    worst=0; fails=""
    for tok in "$@"; do
        mk "$tok" "$(awk -v h=$h 'BEGIN { printf "%.17g", 1 + h }')" < "$tpl" > "$tmpd/p.csv"
        mk "$tok" "$(awk -v h=$h 'BEGIN { printf "%.17g", 1 - h }')" < "$tpl" > "$tmpd/m.csv"
        "$TMFREQ" freq "$tmpd/p.csv" --tol 1e-14 > "$tmpd/fp" 2>/dev/null
        "$TMFREQ" freq "$tmpd/m.csv" --tol 1e-14 > "$tmpd/fm" 2>/dev/null
        r=$(paste -d, "$tmpd/fp" "$tmpd/fm" | awk -F, -v h=$h -v p="$(params "$tok" "$timo")" -v e="$tmpd/energy.csv" '
            BEGIN { n = split(p, a, " "); for (i = 1; i < n; i += 2) want[a[i] "," a[i + 1]] = 1
                    while ((getline line < e) > 0) { split(line, f, ","); if ((f[3] "," f[4]) in want) pred[f[1]] += f[6] } }
            NR > 1 { d = log($2 / $4) / log((1 + h) / (1 - h)) - pred[$1]; if (d < 0) d = -d
                     if (d > w) w = d; if (pred[$1] > big || -pred[$1] > big) big = pred[$1] < 0 ? -pred[$1] : pred[$1]; m++ }
            END { printf "%.3g %d %.3g", w, m, big }')
        set -- $r "$@"
        if [ "$2" -lt 3 ] || awk -v d="$1" -v t=$tol 'BEGIN { exit !(d > t) }'; then fails="$fails $tok($1, $2 modes)"; fi
        if awk -v d="$1" -v w="$worst" 'BEGIN { exit !(d > w) }'; then worst=$1; fi
        shift 3
    done
    if [ -z "$fails" ]; then ok "$name: d ln f / d ln p of $# parameters against central differences (worst $worst)"
    else bad "$name central differences" "$fails"; fi
}

# ---- closed form: a pinned-pinned beam's bending modes are all EI and rhoA
run "$TMFREQ" energy cases/beam_pinned_pinned.csv --plane in
if [ "$rc" -eq 0 ] && awk -F, 'NR > 1 { if ($4 == "EI" || $4 == "rhoA") { if ($5 < 1 - 1e-12) bad = 1; n++ }
                                        else if ($5 > 1e-12) bad = 1
                                        d = $6 - ($4 == "EI" ? 0.5 : $4 == "rhoA" ? -0.5 : 0); if (d * d > 1e-24) bad = 1 }
                               END { exit bad || n != 12 }' "$out"; then
    ok "pinned-pinned beam: every mode's EI and rhoA shares are 1, d ln f / d ln EI = 1/2, d ln f / d ln rhoA = -1/2"
else bad "pinned-pinned shares" "rc $rc $(o)"; fi
want=$(awk 'BEGIN { printf "%.12g", (3.14159265358979324 / 0.731)^2 * sqrt(2.06e11 * 1.28e-9 / (7800 * 2.4e-4)) / (2 * 3.14159265358979324) }')
if close "$(awk -F, 'NR == 2 { print $2 }' "$out")" "$want" 1e-10; then ok "pinned-pinned beam: f1 = (pi/L)^2 sqrt(EI/rho A)/(2 pi)"
else bad "pinned-pinned f1" "$(o)"; fi
check_sums "pinned-pinned beam" "$out"

# ---- the four-bar, every link with its own material and section
cat > "$tmpd/fourbar.tpl" <<'CASE'
material, mcrank, @E_crank=2.06e11@, @rho_crank=7800@
material, mcoupler, @E_coupler=2.06e11@, @rho_coupler=7800@
material, mrocker, @E_rocker=2.06e11@, @rho_rocker=7800@
section, scrank, @A_crank=1.0e-4@, @I_crank=8.33e-10@
section, scoupler, @A_coupler=1.0e-4@, @I_coupler=8.33e-10@
section, srocker, @A_rocker=1.0e-4@, @I_rocker=8.33e-10@
joint, O2, 0.0, 0.0
joint, A, 0.05, 0.0, @m_A=0.02@
joint, B, 0.26, 0.10, @m_B=0.02@
joint, O4, 0.25, 0.0
ground, O2, O4
link, crank, O2, A, mcrank, scrank, fixed, pin
link, coupler, A, B, mcoupler, scoupler
link, rocker, B, O4, mrocker, srocker
drive, crank, O2
angle, 40
modes, 3
CASE
central "four-bar" "$tmpd/fourbar.tpl" 0 E_crank I_crank rho_crank A_crank E_coupler I_coupler rho_coupler \
    A_coupler E_rocker I_rocker rho_rocker A_rocker m_A m_B

# ---- a Timoshenko four-bar on an elastic drive with a flywheel, a spring at B
cat > "$tmpd/timo.tpl" <<'CASE'
material, mcrank, @E_crank=2.06e11@, @rho_crank=7800@, @G_crank=7.92e10@
material, mcoupler, @E_coupler=2.06e11@, @rho_coupler=7800@, @G_coupler=7.92e10@
material, mrocker, @E_rocker=2.06e11@, @rho_rocker=7800@, @G_rocker=7.92e10@
section, scrank, @A_crank=1.0e-4@, @I_crank=8.33e-10@
section, scoupler, @A_coupler=4.0e-4@, @I_coupler=1.33e-8@
section, srocker, @A_rocker=2.5e-4@, @I_rocker=5.2e-9@
joint, O2, 0.0, 0.0, 0, @J_O2=1e-4@
joint, A, 0.05, 0.0, @m_A=0.02@
joint, B, 0.26, 0.10, @m_B=0.05@
joint, O4, 0.25, 0.0
ground, O2, O4
spring, B, @kx_B=2e5@, @ky_B=5e5@
link, crank, O2, A, mcrank, scrank, fixed, pin
link, coupler, A, B, mcoupler, scoupler
link, rocker, B, O4, mrocker, srocker
drive, crank, O2, @k_drive=500@
modes, 3
CASE
central "Timoshenko four-bar, elastic drive, flywheel, spring" "$tmpd/timo.tpl" 1 E_crank I_crank rho_crank \
    A_crank G_crank E_coupler I_coupler rho_coupler A_coupler G_coupler E_rocker I_rocker rho_rocker A_rocker \
    G_rocker J_O2 m_A m_B kx_B ky_B k_drive
if grep -q ',coupler,kGA,' "$tmpd/energy.csv" && grep -q ',O2,inertia,' "$tmpd/energy.csv" && grep -q ',drive,k,' "$tmpd/energy.csv" &&
   ! grep -q ',O4,' "$tmpd/energy.csv"; then
    ok "Timoshenko four-bar: kGA, rhoI, the flywheel and the drive are listed, the bare ground joint is not"
else bad "timo listing" "$(head -c 300 "$tmpd/energy.csv")"; fi

# ---- a preload: the geometric stiffness is its own row; the inertia preload
# grows like rpm^2, so d ln f / d ln rpm = 2 sum over the links of
# d ln f / d ln (preload) (the sensitivities hold the preload field fixed);
# over both planes where the case has the out-of-plane data (the bundled
# four-bar: modes numbered as freq numbers them, out-of-plane ones with
# their own preload rows)
# preload NAME CASE RPM: the check at crank speed RPM
preload() {
    run "$TMFREQ" energy "$2" --rpm "$3" --modes 3
    cp "$out" "$tmpd/pre.csv"
    check_sums "$1 at $3 rpm" "$tmpd/pre.csv"
    "$TMFREQ" freq "$2" --modes 3 --tol 1e-14 --rpm "$(awk -v r="$3" -v h=$h 'BEGIN { printf "%.17g", r * (1 + h) }')" > "$tmpd/fp" 2>/dev/null
    "$TMFREQ" freq "$2" --modes 3 --tol 1e-14 --rpm "$(awk -v r="$3" -v h=$h 'BEGIN { printf "%.17g", r * (1 - h) }')" > "$tmpd/fm" 2>/dev/null
    cut -d, -f1,2 "$tmpd/fm" > "$tmpd/fm2" # mode,freq_hz (and plane over both planes)
    r=$(cut -d, -f1,2 "$tmpd/fp" | paste -d, - "$tmpd/fm2" | awk -F, -v h=$h -v e="$tmpd/pre.csv" '
        BEGIN { while ((getline line < e) > 0) { split(line, f, ","); if (f[4] == "preload") p[f[1]] += 2 * f[6] } }
        NR > 1 { d = log($2 / $4) / log((1 + h) / (1 - h)) - p[$1]; if (d < 0) d = -d; if (d > w) w = d
                 if (p[$1] > big) big = p[$1]; n++ }
        END { printf "%.3g %d %.3g", w, n, big }')
    set -- "$1" "$3" $r
    if [ "$rc" -eq 0 ] && [ "$4" -eq 3 ] && awk -v d="$3" -v b="$5" -v t=$tol 'BEGIN { exit !(d <= t && b > 1e-3) }'; then
        ok "$1 at $2 rpm: d ln f / d ln rpm = 2 sum d ln f / d ln preload (worst $3, largest $5)"
    else bad "$1 preload rpm" "rc $rc: $r"; fi
}
preload "four-bar" cases/fourbar.csv 6000
mk none 1 < "$tmpd/timo.tpl" > "$tmpd/timo.csv"
preload "Timoshenko four-bar" "$tmpd/timo.csv" 3000
if grep -q "note: crank angle 0 deg: the neglected rotating-frame terms" "$err"; then ok "energy at a speed: the neglected terms noted"
else bad "neglected note" "$(e)"; fi

# ---- a repeated frequency: two identical beams that do not interact
cat > "$tmpd/twin.csv" <<'CASE'
material, steel, 2.06e11, 7800
section, flat, 2.4e-4, 1.28e-9
joint, A, 0.0, 0.0
joint, B, 0.731, 0.0
joint, C, 0.0, 1.0
joint, D, 0.731, 1.0
ground, A, B, C, D
link, b1, A, B, steel, flat, pin, pin
link, b2, C, D, steel, flat, pin, pin
CASE
run "$TMFREQ" energy "$tmpd/twin.csv" --modes 2
if [ "$rc" -eq 0 ] && grep -q "note: mode 1 (34.8875760[0-9]* Hz) is a repeated frequency (multiplicity 2): the shares of each of its modes are those of one arbitrary vector of its eigenspace" "$err" &&
   [ "$(grep -c 'repeated' "$err")" -eq 1 ]; then
    ok "a repeated frequency is flagged once, with its multiplicity"
else bad "repeated" "rc $rc $(e)"; fi
check_sums "two identical beams" "$out"
run "$TMFREQ" energy cases/fourbar.csv --plane in --modes 2
if [ "$rc" -eq 0 ] && [ ! -s "$err" ]; then ok "simple modes: no note"; else bad "simple modes note" "$(e)"; fi

# ---- the finite element energies (eigenvectors, element by element)
# converge onto the transfer matrix ones: on the four-bar's five modes the
# largest share difference falls from 6.5e-4 (8 elements) to 6.9e-6 (32;
# the axial elements converge like h^2)
run "$TMFREQ" energy cases/fourbar.csv --plane in
cp "$out" "$tmpd/tmm.csv"
maxdiff() {
    paste -d, "$tmpd/tmm.csv" "$1" | awk -F, 'NR > 1 { if ($3 != $9 || $4 != $10) bad = 1; d = $5 - $11; if (d < 0) d = -d; if (d > w) w = d }
                                           END { if (bad || NR < 2) print 1; else printf "%.3g", w }'
}
run "$TMFREQ" energy cases/fourbar.csv --plane in --method fem --elements 8
cp "$out" "$tmpd/fem8.csv"
check_sums "four-bar, fem" "$tmpd/fem8.csv"
run "$TMFREQ" energy cases/fourbar.csv --plane in --method fem --elements 32
d8=$(maxdiff "$tmpd/fem8.csv"); d32=$(maxdiff "$out")
if [ "$rc" -eq 0 ] && awk -v a="$d8" -v b="$d32" 'BEGIN { exit !(b < 2e-5 && b < a / 16) }'; then
    ok "four-bar: the finite element shares converge onto the transfer matrix ones ($d8 at 8 elements, $d32 at 32)"
else bad "fem shares" "rc $rc: $d8 $d32 $(e)"; fi
if [ ! -s "$err" ]; then ok "fem energies: strain and kinetic balance (no warning)"; else bad "fem balance" "$(e)"; fi
# with a preload and Timoshenko elements (converging like h^2)
run "$TMFREQ" energy "$tmpd/timo.csv" --rpm 3000
cp "$out" "$tmpd/tmm.csv"
run "$TMFREQ" energy "$tmpd/timo.csv" --rpm 3000 --method fem --elements 32
d32=$(maxdiff "$out")
if [ "$rc" -eq 0 ] && awk -v b="$d32" 'BEGIN { exit !(b < 2e-5) }' && ! grep -q "differ" "$err"; then
    ok "Timoshenko four-bar at 3000 rpm: fem and tmm shares within $d32, preload rows included, energies balanced"
else bad "fem timo preload" "rc $rc: $d32 $(e)"; fi

# ---- bad usage: exit 1 with a message
for a in "--mode 1" "--fmax 100" "--from 0 --to 10 --step 5" "--modes 0" "--bogus" "--reachable"; do
    # shellcheck disable=SC2086
    run "$TMFREQ" energy cases/fourbar.csv --plane in $a
    if [ "$rc" -eq 1 ] && [ ! -s "$out" ] && grep -q "^tmfreq: " "$err"; then ok "energy $a: usage error"
    else bad "energy $a" "rc $rc $(e)"; fi
done
run "$TMFREQ" energy
if [ "$rc" -eq 1 ] && grep -q "energy needs a CASE" "$err"; then ok "energy without a case: usage error"; else bad "energy no case" "rc $rc $(e)"; fi
summary
