#!/bin/sh
# Command-line tests of the position analysis and of the bundled cases:
# sweeps keep the assembly branch (a full turn gives back the first row),
# unreachable crank angles are case errors naming the reachable range,
# structures ignore --angle, models of mobility 2 only have their reference
# configuration, and the bundled beams give their closed-form frequencies
# (the values written in their headers).  From any directory:
#   TMFREQ=build/tmfreq sh tests/cli/kinematics.sh
. "$(dirname "$0")/lib.sh"
cases=cases

# every bundled case: check and freq succeed, nothing on stdout but CSV
for f in "$cases"/*.csv; do
    n=$(basename "$f" .csv)
    run "$TMFREQ" check "$f"
    if [ "$rc" -eq 0 ]; then ok "check $n"; else bad "check $n" "exit $rc: $(head -c 300 "$err")"; fi
    run "$TMFREQ" freq "$f" --plane in
    if [ "$rc" -ne 0 ]; then
        bad "freq $n" "exit $rc: $(head -c 300 "$err")"
    elif [ "$(head -n 1 "$out")" != "mode,freq_hz" ] || [ "$(wc -l <"$out")" -lt 2 ]; then
        bad "freq $n" "unexpected output: $(head -c 200 "$out")"
    else
        ok "freq $n"
    fi
    # every bundled case has its sections' out-of-plane data
    run "$TMFREQ" freq "$f" --plane out --rpm 0 --modes 2
    if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$out")" = "mode,freq_hz,plane" ] &&
       [ "$(awk -F, 'NR > 1 && $3 == "out"' "$out" | wc -l)" -eq 2 ]; then
        ok "freq --plane out $n"
    else
        bad "freq --plane out $n" "exit $rc: $(head -c 200 "$out") $(head -c 300 "$err")"
    fi
done

# closed forms written in the headers of the bundled beams (mode, Hz)
check_freqs() { # NAME MODE=HZ ...
    n=$1; shift
    run "$TMFREQ" freq "$cases/$n.csv" --modes 6 --plane in
    if [ "$rc" -ne 0 ]; then bad "closed form $n" "exit $rc: $(head -c 300 "$err")"; return; fi
    for mf in "$@"; do
        mode=${mf%%=*}; hz=${mf#*=}
        got=$(awk -F, -v k="$mode" 'NR > 1 && $1 == k { print $2 }' "$out")
        if [ -n "$got" ] && close "$got" "$hz" 1e-8; then
            ok "closed form $n mode $mode"
        else
            bad "closed form $n mode $mode" "got '$got', expected $hz"
        fi
    done
}
check_freqs beam_pinned_pinned 1=34.8875760278 2=139.550304111 3=313.988184250 6=1255.952737
check_freqs beam_clamped_clamped 1=79.0862191978 2=218.004208600 6=1474.00008678
check_freqs beam_cantilever 1=24.7225998229 2=154.933888409 5=1405.29741953 6=2099.27100805
check_freqs beam_cantilever_tipmass 1=15.7335688367 2=121.743425702 5=1271.04873069 6=1848.05866408
check_freqs star_cantilevers 1=38.9930870294 3=38.9930870294 4=244.365505158 6=244.365505158

# both planes of the bundled beams (their headers): out-of-plane bending with
# Iy = 1.8e-8 m^4, torsion with G = E/2.6, J = 4.259513305e-9 m^4 and
# rho Ip = rho (I + Iy), in closed form; the merged list in order, labelled
#   check_planes NAME L SUPPORT N [MU [MULT]]:  SUPPORT cf (clamped-free),
#   cc, or pp (pinned-pinned in the plane: its ground joints clamp it out of
#   the plane); the lowest N modes of freq --plane both against the union of
#   the in-plane bending (I = 1.28e-9), the out-of-plane bending (Iy) and the
#   torsion, each MULT times (identical arms)
check_planes() {
    n=$1; len=$2; sup=$3; nm=$4; mu=${5:-0}; mult=${6:-1}
    run "$TMFREQ" freq "$cases/$n.csv" --modes "$nm" --plane both
    if [ "$rc" -ne 0 ] || [ "$(head -n 1 "$out")" != "mode,freq_hz,plane" ]; then
        bad "both planes $n" "exit $rc: $(head -c 300 "$out") $(head -c 300 "$err")"; return
    fi
    # lambda L of the bending modes (cos cosh = -1 clamped-free, = 1
    # clamped-clamped; with a tip mass ratio mu, 1 + cos cosh + mu l (cos sinh
    # - sin cosh) = 0), by bisection on the brackets ((k - 1/2) pi, k pi + 1)
    awk -v L="$len" -v sup="$sup" -v nm="$nm" -v mu="$mu" -v mult="$mult" -v pl="$(awk -F, 'NR > 1 { printf "%s ", $3 }' "$out")" '
        function ch(x) { return (exp(x) + exp(-x)) / 2 }
        function sh(x) { return (exp(x) - exp(-x)) / 2 }
        function g(x) { return sup == "cf" ? 1 + cos(x) * ch(x) + mu * x * (cos(x) * sh(x) - sin(x) * ch(x)) : cos(x) * ch(x) - 1 }
        function root(a, b,   m, i) { for (i = 0; i < 200; i++) { m = (a + b) / 2; if ((g(a) < 0) == (g(m) < 0)) a = m; else b = m } return (a + b) / 2 }
        BEGIN {
            pi = atan2(0, -1); E = 2.06e11; rho = 7800; A = 2.4e-4; I = 1.28e-9; Iy = 1.8e-8; J = 4.259513305e-9
            ct = sqrt(E / 2.6 * J / (rho * (I + Iy)))
            n = 0
            for (k = 1; k <= nm; k++) {
                lo = sup == "cf" ? (k - 0.5) * pi - 1 : k * pi; if (lo < 0.1) lo = 0.1
                l = root(lo, lo + pi - 0.2 + (sup == "cf" ? 0 : 1.2))
                fb = (l / L)^2 / (2 * pi); fi = sup == "pp" ? (k * pi / L)^2 / (2 * pi) : fb
                for (r = 0; r < mult; r++) {
                    f[++n] = fi * sqrt(E * I / (rho * A)); p[n] = "in"
                    f[++n] = fb * sqrt(E * Iy / (rho * A)); p[n] = "out"
                    f[++n] = (sup == "cf" ? (2 * k - 1) / (4 * L) : k / (2 * L)) * ct; p[n] = "out"
                }
            }
            for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (f[j] < f[i]) { t = f[i]; f[i] = f[j]; f[j] = t; t = p[i]; p[i] = p[j]; p[j] = t }
            split(pl, got, " ")
            for (i = 1; i <= nm; i++) { printf "%d %.15g %s %s\n", i, f[i], p[i], got[i] }
        }' > "$tmpd/planes.ref"
    bad_rows=$(awk -F, 'NR == FNR { f[$1] = $2; next } { d = ($2 - f[$1]) / $2; if (d < 0) d = -d; if (d > 1e-8 || $3 != $4) printf "mode %s %s Hz %s, closed form %s %s; ", $1, f[$1], $4, $2, $3 }' \
        FS=, "$out" FS=' ' "$tmpd/planes.ref")
    if [ -z "$bad_rows" ] && [ "$(wc -l < "$tmpd/planes.ref")" -eq "$nm" ]; then
        ok "both planes $n: $nm modes and their planes as the closed forms give"
    else
        bad "both planes $n" "$bad_rows"
    fi
}
check_planes beam_cantilever 0.5183 cf 8
check_planes beam_cantilever_tipmass 0.5183 cf 8 0.360728944561
check_planes beam_clamped_clamped 0.731 cc 8
check_planes beam_pinned_pinned 0.731 pp 8
check_planes star_cantilevers 0.4127 cf 12 0 3

# a full turn gives back the first row (same configuration, same branch)
for n in fourbar fourbar_arm slider_crank watt_sixbar stephenson_sixbar; do
    run "$TMFREQ" sweep "$cases/$n.csv" --modes 3
    rows=$(($(wc -l <"$out") - 1))
    first=$(sed -n 2p "$out" | cut -d, -f2-)
    last=$(tail -n 1 "$out" | cut -d, -f2-)
    a0=$(sed -n 2p "$out" | cut -d, -f1)
    a1=$(tail -n 1 "$out" | cut -d, -f1)
    if [ "$rc" -ne 0 ]; then
        bad "sweep $n" "exit $rc: $(head -c 300 "$err")"
    elif [ "$rows" -ne 73 ] || [ "$a0" != 0 ] || [ "$a1" != 360 ]; then
        bad "sweep $n" "$rows rows from $a0 to $a1, expected 73 from 0 to 360"
    else
        okk=1
        i=1
        for v in $(echo "$first" | tr , ' '); do
            w=$(echo "$last" | cut -d, -f$i)
            close "$w" "$v" 1e-9 || okk=0
            i=$((i + 1))
        done
        if [ "$okk" -eq 1 ]; then ok "sweep $n returns after a turn"; else bad "sweep $n" "0 deg: $first, 360 deg: $last"; fi
    fi
done

# the non-Grashof four-bar: its sweep record is reachable, 170 deg is not
run "$TMFREQ" sweep "$cases/nongrashof_fourbar.csv" --modes 2
if [ "$rc" -eq 0 ] && [ "$(wc -l <"$out")" -eq 52 ]; then ok "sweep nongrashof"; else bad "sweep nongrashof" "exit $rc, $(wc -l <"$out") lines: $(head -c 300 "$err")"; fi
run "$TMFREQ" freq "$cases/nongrashof_fourbar.csv" --angle 170
if [ "$rc" -ne 2 ]; then
    bad "nongrashof 170" "exit $rc, expected 2"
elif [ -s "$out" ]; then
    bad "nongrashof 170" "stdout not empty"
elif ! grep -q 'cannot assemble at crank angle 170 deg: the crank moves only between -127.5257 and 127.5257 deg' "$err"; then
    bad "nongrashof 170" "stderr: $(head -c 300 "$err")"
else
    ok "nongrashof 170 is a case error naming the range"
fi
run "$TMFREQ" freq "$cases/nongrashof_fourbar.csv" --angle -127.5
if [ "$rc" -eq 0 ]; then ok "nongrashof -127.5 reachable"; else bad "nongrashof -127.5" "exit $rc: $(head -c 300 "$err")"; fi
run "$TMFREQ" check "$cases/nongrashof_fourbar.csv"
if grep -q 'between -127.52565' "$out"; then ok "check names the range"; else bad "check nongrashof" "$(cat "$out")"; fi

# a structure: --angle is ignored with a warning, sweep is a usage error
run "$TMFREQ" freq "$cases/portal_frame.csv"
cp "$out" "$tmpd/ref"
run "$TMFREQ" freq "$cases/portal_frame.csv" --angle 33
if [ "$rc" -eq 0 ] && [ -s "$err" ] && cmp -s "$out" "$tmpd/ref"; then ok "structure ignores --angle"; else bad "structure --angle" "exit $rc: $(head -c 300 "$err")"; fi
run "$TMFREQ" sweep "$cases/portal_frame.csv"
if [ "$rc" -eq 1 ] && [ ! -s "$out" ]; then ok "structure sweep is a usage error"; else bad "structure sweep" "exit $rc"; fi

# a five-bar (mobility 2): its reference configuration only
cat >"$tmpd/fivebar.csv" <<'EOF'
title, Five-bar (mobility 2)
material, steel, 2.06e11, 7800
section, rod, 1e-4, 8.33e-10
joint, O1, 0, 0
joint, A, 0.043, 0.061
joint, B, 0.151, 0.173
joint, C, 0.262, 0.088
joint, O5, 0.297, 0
ground, O1, O5
link, crank, O1, A, steel, rod, fixed, pin
link, l2, A, B, steel, rod
link, l3, B, C, steel, rod
link, l4, C, O5, steel, rod
drive, crank, O1
EOF
run "$TMFREQ" freq "$tmpd/fivebar.csv" --modes 2
if [ "$rc" -eq 0 ] && [ "$(wc -l <"$out")" -eq 3 ]; then ok "five-bar reference"; else bad "five-bar reference" "exit $rc: $(head -c 300 "$err")"; fi
run "$TMFREQ" freq "$tmpd/fivebar.csv" --angle 80
if [ "$rc" -eq 2 ] && grep -q 'fivebar.csv:[0-9]*: the crank angle does not determine the configuration (mobility 2)' "$err" && [ ! -s "$out" ]; then ok "five-bar other angle is a case error"; else bad "five-bar --angle" "exit $rc: $(head -c 300 "$err")"; fi

# a parallelogram four-bar through its change points (0 and 180 deg: all links
# collinear, where it could fold into an antiparallelogram): the sweep keeps
# the parallelogram, whose frequencies repeat at -t, 180-t and 180+t (mirror
# images of the same structure), and at a change point it reports the extra
# zero-frequency mode and the dead-centre warning
cat >"$tmpd/para.csv" <<'EOF'
title, Parallelogram four-bar
material, steel, 2.06e11, 7800
section, rod, 1.0e-4, 8.33e-10
joint, O2, 0.0, 0.0
joint, A, 0.07071067811865475, 0.07071067811865475
joint, B, 0.37071067811865475, 0.07071067811865475
joint, O4, 0.3, 0.0
ground, O2, O4
link, crank, O2, A, steel, rod
link, coupler, A, B, steel, rod
link, rocker, O4, B, steel, rod
drive, crank, O2
EOF
run "$TMFREQ" sweep "$tmpd/para.csv" --from -30 --to 390 --step 1 --modes 2
if [ "$rc" -eq 0 ]; then
    why=$(awk -F, 'NR > 1 { a = $1 % 360; if (a < 0) a += 360; f[a] = $2; g[a] = $3 }
        END {
            for (a in f) {
                split((360 - a) % 360 " " (540 - a) % 360 " " (a + 180) % 360, b, " ")
                for (i = 1; i <= 3; i++) {
                    if (!(b[i] in f)) continue
                    d = f[a] - f[b[i]]; if (d < 0) d = -d
                    e = g[a] - g[b[i]]; if (e < 0) e = -e
                    if ((d > 1e-9 * f[a] || e > 1e-9 * g[a]) && !w) w = sprintf("%g deg: %s, %s; %g deg: %s, %s", a, f[a], g[a], b[i], f[b[i]], g[b[i]])
                }
            }
            print w
        }' "$out")
    if [ -z "$why" ]; then ok "parallelogram keeps its branch through change points"; else bad "parallelogram keeps its branch" "$why"; fi
    if grep -q "note: 1 zero-frequency mode" "$err" && grep -q "dead centre" "$err"; then
        ok "parallelogram change point: zero-frequency mode and warning"
    else
        bad "parallelogram change point: zero-frequency mode and warning" "$(head -c 300 "$err")"
    fi
else
    bad "parallelogram sweep" "exit $rc: $(head -c 300 "$err")"
fi

summary
