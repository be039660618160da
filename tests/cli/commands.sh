#!/bin/sh
# End-to-end checks of the command line as a user meets it: help and version,
# usage errors (exit 1, a usage line on stderr, nothing on stdout), freq on
# every bundled case (CSV shape, mode count, ascending numbers, digits), the
# closed forms of the bundled beams, --modes / --fmax, reading the case from
# stdin, structures, sweep (angles, TO included, unreachable angles), compare
# (TMM against FEM), check, and agreement of sweep rows with freq --angle.
# From any directory:
#   TMFREQ=build/tmfreq sh tests/cli/commands.sh
. "$(dirname "$0")/lib.sh"
cases=cases

# ---- helpers -----------------------------------------------------------------

# usage_error NAME CMD...: exit 1, nothing on stdout, a usage line on stderr
usage_error() {
    name=$1; shift
    run "$@"
    if [ "$rc" -ne 1 ]; then
        bad "$name" "exit $rc, expected 1 ($(e))"
    elif [ -s "$out" ]; then
        bad "$name" "stdout not empty: $(o)"
    elif ! grep -q '^usage: tmfreq ' "$err"; then
        bad "$name" "no usage line on stderr: $(e)"
    else
        ok "$name"
    fi
}

# modes_of CASE: the number of frequencies freq lists by default
modes_of() {
    n=$(sed -n 's/^[[:space:]]*modes[[:space:]]*,[[:space:]]*\([0-9][0-9]*\).*/\1/p' "$1" | head -n 1)
    echo "${n:-6}"
}

# freq_table FILE N: "" if FILE is a freq table of N ascending positive
# frequencies (header mode,freq_hz, modes 1..N, nothing else), else why not
freq_table() {
    awk -F, -v n="$2" '
        NR == 1 { if ($0 != "mode,freq_hz") { print "header is \"" $0 "\""; exit } next }
        {
            if (NF != 2 || $1 != NR - 1) { print "line " NR " is \"" $0 "\""; exit }
            if ($2 !~ /^-?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/) { print "line " NR ": \"" $2 "\" is not a number"; exit }
            if ($2 + 0 <= 0) { print "line " NR ": frequency " $2 " is not positive"; exit }
            if (NR > 2 && $2 + 0 < prev) { print "line " NR ": " $2 " below " prev " (not ascending)"; exit }
            prev = $2 + 0
        }
        END { if (NR == 0) print "empty output"; else if (NR - 1 != n) print NR - 1 " rows, expected " n }
    ' "$1" | head -n 1
}

# sigdigits: for every field of stdin that is a number, its significant digits
sigdigits() {
    tr ',' '\n' | awk '/^-?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ {
        s = $0; sub(/^-/, "", s); sub(/[eE].*/, "", s); sub(/\./, "", s); sub(/^0+/, "", s)
        print length(s) }'
}

# ---- help, version -------------------------------------------------------------

run "$TMFREQ" --help
if [ "$rc" -eq 0 ] && grep -q '^usage: tmfreq COMMAND CASE' "$out" && [ ! -s "$err" ]; then
    ok "--help"
else
    bad "--help" "exit $rc, stdout: $(o) stderr: $(e)"
fi
run "$TMFREQ" -h
if [ "$rc" -eq 0 ] && grep -q '^usage: tmfreq COMMAND CASE' "$out" && [ ! -s "$err" ]; then
    ok "-h"
else
    bad "-h" "exit $rc: $(o)"
fi
run "$TMFREQ" help
if [ "$rc" -eq 0 ] && grep -q '^usage: tmfreq COMMAND CASE' "$out"; then ok "help"; else bad "help" "exit $rc: $(o)"; fi
run "$TMFREQ" --version
if [ "$rc" -eq 0 ] && grep -Eq '^tmfreq [0-9]+\.[0-9]+\.[0-9]+' "$out" && [ ! -s "$err" ]; then
    ok "--version"
else
    bad "--version" "exit $rc, stdout: $(o) stderr: $(e)"
fi
for c in freq sweep compare shape critical check; do
    run "$TMFREQ" help "$c"
    if [ "$rc" -eq 0 ] && head -n 1 "$out" | grep -q "^tmfreq $c CASE" && [ ! -s "$err" ]; then
        ok "help $c"
    else
        bad "help $c" "exit $rc, stdout: $(o) stderr: $(e)"
    fi
done
usage_error "help of an unknown command" "$TMFREQ" help nope

# ---- usage errors ----------------------------------------------------------------

fb="$cases/fourbar.csv"
usage_error "no command" "$TMFREQ"
usage_error "unknown command" "$TMFREQ" frequency "$fb"
usage_error "command without a case" "$TMFREQ" freq
usage_error "extra argument" "$TMFREQ" freq "$fb" "$fb"
usage_error "unknown option" "$TMFREQ" freq "$fb" --bogus
usage_error "unknown short option" "$TMFREQ" freq "$fb" -x
usage_error "missing option argument" "$TMFREQ" freq "$fb" --angle
usage_error "--angle abc" "$TMFREQ" freq "$fb" --angle abc
usage_error "--angle empty" "$TMFREQ" freq "$fb" --angle ''
usage_error "--angle 30deg" "$TMFREQ" freq "$fb" --angle 30deg
usage_error "--angle inf" "$TMFREQ" freq "$fb" --angle inf
usage_error "--angle nan" "$TMFREQ" freq "$fb" --angle nan
usage_error "--angle 0x10" "$TMFREQ" freq "$fb" --angle 0x10
usage_error "--angle 1e400" "$TMFREQ" freq "$fb" --angle 1e400
usage_error "--modes 0" "$TMFREQ" freq "$fb" --modes 0
usage_error "--modes -2" "$TMFREQ" freq "$fb" --modes -2
usage_error "--modes 2.5" "$TMFREQ" freq "$fb" --modes 2.5
usage_error "--tol 2" "$TMFREQ" freq "$fb" --tol 2
usage_error "--tol 0" "$TMFREQ" freq "$fb" --tol 0
usage_error "--method xyz" "$TMFREQ" freq "$fb" --method xyz
usage_error "--fmax 0" "$TMFREQ" freq "$fb" --fmax 0
usage_error "--fmax -100" "$TMFREQ" freq "$fb" --fmax -100
usage_error "--elements 0" "$TMFREQ" compare "$fb" --elements 0
usage_error "--step 0" "$TMFREQ" sweep "$fb" --from 0 --to 10 --step 0
usage_error "shape without --mode" "$TMFREQ" shape "$fb"
usage_error "critical without --rpm" "$TMFREQ" critical "$fb"
usage_error "--rpm without a colon" "$TMFREQ" critical "$fb" --rpm 3000
usage_error "--rpm FROM >= TO" "$TMFREQ" critical "$fb" --rpm 3000:1000

# a case file that cannot be opened: exit 1, "cannot open"
run "$TMFREQ" freq "$tmpd/no-such-case.csv"
if [ "$rc" -eq 1 ] && [ ! -s "$out" ] && grep -q "cannot open '$tmpd/no-such-case.csv'" "$err"; then
    ok "missing case file"
else
    bad "missing case file" "exit $rc, stdout: $(o) stderr: $(e)"
fi

# ---- freq on every bundled case ---------------------------------------------------

: >"$tmpd/allnums"
for f in "$cases"/*.csv; do
    n=$(basename "$f" .csv)
    want=$(modes_of "$f")
    run "$TMFREQ" freq "$f" --plane in
    why=$(freq_table "$out" "$want")
    if [ "$rc" -ne 0 ]; then
        bad "freq $n" "exit $rc: $(e)"
    elif [ -n "$why" ]; then
        bad "freq $n" "$why"
    else
        ok "freq $n ($want modes)"
    fi
    tail -n +2 "$out" | cut -d, -f2 >>"$tmpd/allnums"
done

# every bundled case has its out-of-plane data: freq lists both planes by
# default (at --rpm 0: no preload), the lowest modes of the union of
# --plane in and --plane out in ascending order, each labelled with its plane
for f in "$cases"/*.csv; do
    n=$(basename "$f" .csv)
    "$TMFREQ" freq "$f" --rpm 0 --modes 8 --plane in 2>/dev/null | awk -F, 'NR > 1 { print $2 ",in" }' >"$tmpd/u"
    "$TMFREQ" freq "$f" --rpm 0 --modes 8 --plane out 2>/dev/null | awk -F, 'NR > 1 { print $2 ",out" }' >>"$tmpd/u"
    run "$TMFREQ" freq "$f" --rpm 0 --modes 8
    diffs=$(sort -t, -k1,1g "$tmpd/u" | head -n 8 | awk -F, 'NR == FNR { f[FNR] = $1; p[FNR] = $2; next }
        FNR == 1 { if ($0 != "mode,freq_hz,plane") print "header " $0; next }
        { k = FNR - 1; d = ($2 - f[k]) / f[k]; if (d < 0) d = -d
          if ($1 != k || d > 1e-12 || ($3 != p[k] && f[k] != f[k + 1] && f[k] != f[k - 1])) print "row " $0 " vs " f[k] "," p[k] }
        END { if (FNR != 9) print FNR " lines" }' - "$out")
    if [ "$rc" -eq 0 ] && [ -z "$diffs" ]; then ok "freq $n: both planes by default, the merge of --plane in and out"
    else bad "freq $n both planes" "exit $rc: $diffs $(e)"; fi
done
# sweep: the lowest N of both planes at every angle
"$TMFREQ" sweep "$fb" --from 0 --to 60 --step 20 --modes 4 --plane in >"$tmpd/swi" 2>/dev/null
"$TMFREQ" sweep "$fb" --from 0 --to 60 --step 20 --modes 4 --plane out >"$tmpd/swo" 2>/dev/null
run "$TMFREQ" sweep "$fb" --from 0 --to 60 --step 20 --modes 4
diffs=$(paste -d, "$tmpd/swi" "$tmpd/swo" | awk -F, 'NR > 1 { for (i = 2; i <= 5; i++) { v[i - 1] = $i; v[i + 3] = $(i + 5) }
        for (i = 1; i <= 8; i++) for (j = i + 1; j <= 8; j++) if (v[j] + 0 < v[i] + 0) { t = v[i]; v[i] = v[j]; v[j] = t }
        s = $1; for (i = 1; i <= 4; i++) s = s "," v[i]; print s }' | awk -F, 'NR == FNR { r[FNR] = $0; next }
        FNR > 1 { split(r[FNR - 1], w, ","); if (w[1] != $1) print "angle " $1 " vs " w[1]
                  for (i = 2; i <= 5; i++) { d = ($i - w[i]) / w[i]; if (d < 0) d = -d; if (d > 1e-9) print "row " $0 " vs " r[FNR - 1] } }' - "$out")
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$out")" = "angle_deg,f1_hz,f2_hz,f3_hz,f4_hz" ] && [ "$(wc -l <"$out")" -eq 5 ] && [ -z "$diffs" ]; then
    ok "sweep fourbar: both planes by default, the lowest 4 of in and out at each angle"
else bad "sweep both planes" "exit $rc: $diffs $(o)"; fi

# --modes overrides the case's modes record; without one the default is 6
run "$TMFREQ" freq "$fb" --plane in --modes 3
why=$(freq_table "$out" 3)
if [ "$rc" -eq 0 ] && [ -z "$why" ]; then ok "freq --modes 3"; else bad "freq --modes 3" "exit $rc: $why $(e)"; fi
run "$TMFREQ" freq "$fb" --plane in --modes 12
why=$(freq_table "$out" 12)
if [ "$rc" -eq 0 ] && [ -z "$why" ]; then ok "freq --modes 12"; else bad "freq --modes 12" "exit $rc: $why $(e)"; fi
cp "$out" "$tmpd/fb12"
grep -v '^modes,' "$fb" >"$tmpd/nomodes.csv"
run "$TMFREQ" freq "$tmpd/nomodes.csv" --plane in
why=$(freq_table "$out" 6)
if [ "$rc" -eq 0 ] && [ -z "$why" ]; then ok "freq without a modes record lists 6"; else bad "freq default 6 modes" "exit $rc: $why $(e)"; fi

# the first N of --modes 12 are the --modes N list
head -n 4 "$tmpd/fb12" >"$tmpd/fb12-3"
run "$TMFREQ" freq "$fb" --plane in --modes 3
if same_output "$out" "$tmpd/fb12-3"; then ok "--modes 3 is the start of --modes 12"; else bad "--modes 3 vs 12" "$(o)"; fi

# --method fem runs and gives a frequency table close to the TMM one
run "$TMFREQ" freq "$fb" --plane in --method fem
why=$(freq_table "$out" 5)
if [ "$rc" -eq 0 ] && [ -z "$why" ]; then ok "freq --method fem"; else bad "freq --method fem" "exit $rc: $why $(e)"; fi
f1=$(sed -n 2p "$out" | cut -d, -f2); t1=$(sed -n 2p "$tmpd/fb12" | cut -d, -f2)
if [ -n "$f1" ] && close "$f1" "$t1" 1e-3; then ok "fem mode 1 near tmm"; else bad "fem mode 1" "fem '$f1', tmm '$t1'"; fi

# ---- closed forms of the bundled beams (case headers), 1e-9 relative -------------

# closed NAME NMODES MODE=HZ ...
closed() {
    n=$1; nm=$2; shift 2
    run "$TMFREQ" freq "$cases/$n.csv" --plane in --modes "$nm"
    if [ "$rc" -ne 0 ]; then bad "closed form $n" "exit $rc: $(e)"; return; fi
    okk=1; msg=
    for mf in "$@"; do
        mode=${mf%%=*}; hz=${mf#*=}
        got=$(awk -F, -v k="$mode" 'NR > 1 && $1 == k { print $2 }' "$out")
        if [ -z "$got" ] || ! close "$got" "$hz" 1e-9; then okk=0; msg="$msg mode $mode: got '$got', expected $hz;"; fi
    done
    if [ "$okk" -eq 1 ]; then ok "closed form $n ($# modes)"; else bad "closed form $n" "$msg"; fi
}
closed beam_cantilever 7 1=24.7225998229 2=154.933888409 3=433.819373822 4=850.112829474 \
    5=1405.29741953 6=2099.27100805 7=2478.82066859
closed beam_cantilever_tipmass 7 1=15.7335688367 2=121.743425702 3=367.394659574 \
    4=750.017095766 5=1271.04873069 6=1848.05866408 7=1930.67584397
closed beam_clamped_clamped 6 1=79.0862191978 2=218.004208600 3=427.375414402 \
    4=706.473269652 5=1055.34918249 6=1474.00008678
closed beam_pinned_pinned 6 1=34.8875760278 2=139.550304111 3=313.988184250 \
    4=558.201216444 5=872.189400695 6=1255.952737
closed star_cantilevers 12 1=38.9930870294 2=38.9930870294 3=38.9930870294 \
    4=244.365505158 6=244.365505158 7=684.230490308 9=684.230490308 \
    10=1340.81867530 12=1340.81867530

# pinned-pinned, computed here from E, rho, A, I, L: f_n = (n pi / L)^2 sqrt(EI/(rho A)) / (2 pi)
run "$TMFREQ" freq "$cases/beam_pinned_pinned.csv" --plane in --modes 10
bad_rows=$(awk -F, 'NR > 1 {
        pi = atan2(0, -1); L = 0.731; a = sqrt(2.06e11 * 1.28e-9 / (7800 * 2.4e-4))
        f = ($1 * pi / L) ^ 2 * a / (2 * pi); d = ($2 - f) / f; if (d < 0) d = -d
        if (d > 1e-9) print "mode " $1 ": " $2 " vs " f }' "$out")
if [ "$rc" -eq 0 ] && [ "$(wc -l <"$out")" -eq 11 ] && [ -z "$bad_rows" ]; then
    ok "pinned-pinned n^2 law to mode 10"
else
    bad "pinned-pinned n^2 law" "exit $rc: $bad_rows $(e)"
fi

# ---- --fmax: exactly the frequencies below it -------------------------------------

for fmax in 2000 2360 5000; do
    run "$TMFREQ" freq "$fb" --plane in --fmax "$fmax"
    want=$(awk -F, -v m="$fmax" 'NR > 1 && $2 < m' "$tmpd/fb12" | wc -l)
    why=$(freq_table "$out" "$want")
    if [ "$rc" -ne 0 ] || [ -n "$why" ]; then
        bad "--fmax $fmax" "exit $rc: $why $(e)"
        continue
    fi
    diffs=$(tail -n +2 "$out" | while IFS=, read -r k v; do
        w=$(sed -n "$((k + 1))p" "$tmpd/fb12" | cut -d, -f2)
        close "$v" "$w" 1e-9 || echo "mode $k: $v vs $w"
    done)
    if [ -z "$diffs" ]; then ok "--fmax $fmax lists the $want frequencies below it"; else bad "--fmax $fmax" "$diffs"; fi
done
run "$TMFREQ" freq "$fb" --plane in --fmax 100
if [ "$rc" -eq 0 ] && [ "$(cat "$out")" = "mode,freq_hz" ] && grep -q 'no frequency below' "$err"; then
    ok "--fmax below the first frequency: header only, a note"
else
    bad "--fmax 100" "exit $rc, stdout: $(o) stderr: $(e)"
fi

# ---- the case from stdin ------------------------------------------------------------

run "$TMFREQ" freq "$fb" --plane in
cp "$out" "$tmpd/fb-file"
"$TMFREQ" freq - --plane in <"$fb" >"$tmpd/out" 2>"$tmpd/err"; rc=$?
if [ "$rc" -eq 0 ] && same_output "$tmpd/out" "$tmpd/fb-file"; then ok "freq - (stdin) = freq FILE"; else bad "freq -" "exit $rc: $(o)"; fi
"$TMFREQ" sweep - --plane in --modes 2 --from 0 --to 20 --step 5 <"$fb" >"$tmpd/sw-stdin" 2>"$tmpd/err"; rc=$?
run "$TMFREQ" sweep "$fb" --plane in --modes 2 --from 0 --to 20 --step 5
if [ "$rc" -eq 0 ] && same_output "$out" "$tmpd/sw-stdin"; then ok "sweep - (stdin) = sweep FILE"; else bad "sweep -" "exit $rc"; fi
"$TMFREQ" check - <"$fb" >"$tmpd/out" 2>"$tmpd/err"; rc=$?
if [ "$rc" -eq 0 ] && grep -q '^case: *<stdin>' "$tmpd/out"; then ok "check - names <stdin>"; else bad "check -" "exit $rc: $(o)"; fi
"$TMFREQ" freq - --plane in --angle 170 <"$cases/nongrashof_fourbar.csv" >"$tmpd/out" 2>"$tmpd/err"; rc=$?
if [ "$rc" -eq 2 ] && [ ! -s "$tmpd/out" ] && grep -Eq '^<stdin>:[0-9]+: cannot assemble' "$tmpd/err"; then
    ok "errors from stdin name <stdin>:LINE:"
else
    bad "stdin error" "exit $rc: $(e)"
fi

# ---- structures ----------------------------------------------------------------------

pf="$cases/portal_frame.csv"
run "$TMFREQ" freq "$pf" --plane in
cp "$out" "$tmpd/pf"
run "$TMFREQ" freq "$pf" --plane in --angle 33
if [ "$rc" -eq 0 ] && same_output "$out" "$tmpd/pf" && grep -q 'warning' "$err" && grep -q 'angle' "$err"; then
    ok "structure: --angle warns and is ignored"
else
    bad "structure --angle" "exit $rc, stderr: $(e)"
fi
run "$TMFREQ" sweep "$pf" --plane in
if [ "$rc" -eq 1 ] && [ ! -s "$out" ] && grep -q 'no drive' "$err"; then ok "structure: sweep is a usage error"; else bad "structure sweep" "exit $rc: $(o) $(e)"; fi
run "$TMFREQ" sweep "$pf" --plane in --from 0 --to 10 --step 5
if [ "$rc" -eq 1 ] && [ ! -s "$out" ]; then ok "structure: sweep with a range is a usage error"; else bad "structure sweep range" "exit $rc"; fi

# ---- sweep ----------------------------------------------------------------------------

run "$TMFREQ" sweep "$fb" --plane in
cp "$out" "$tmpd/sweep"
hdr=$(head -n 1 "$out")
angles=$(tail -n +2 "$out" | cut -d, -f1 | tr '\n' ' ')
want_angles=$(awk 'BEGIN { for (i = 0; i <= 72; i++) printf "%d ", 5 * i }')
if [ "$rc" -ne 0 ]; then
    bad "sweep fourbar" "exit $rc: $(e)"
else
    if [ "$hdr" = "angle_deg,f1_hz,f2_hz,f3_hz,f4_hz,f5_hz" ]; then ok "sweep header"; else bad "sweep header" "'$hdr'"; fi
    if [ "$angles" = "$want_angles" ]; then ok "sweep: 73 rows, angles 0..360 step 5"; else bad "sweep angles" "got $angles"; fi
    shape=$(awk -F, 'NR > 1 {
        if (NF != 6) { print "line " NR " has " NF " fields"; exit }
        for (i = 2; i <= NF; i++) {
            if ($i !~ /^([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/) { print "line " NR ": \"" $i "\""; exit }
            if (i > 2 && $i + 0 < $(i - 1) + 0) { print "line " NR ": not ascending"; exit }
        } }' "$out")
    if [ -z "$shape" ]; then ok "sweep rows: 5 ascending numbers each"; else bad "sweep rows" "$shape"; fi
fi
tail -n +2 "$tmpd/sweep" | cut -d, -f2- >>"$tmpd/allnums"

run "$TMFREQ" sweep "$fb" --plane in --from 0 --to 10 --step 3 --modes 2
got=$(tail -n +2 "$out" | cut -d, -f1 | tr '\n' ' ')
if [ "$rc" -eq 0 ] && [ "$got" = "0 3 6 9 10 " ]; then ok "sweep includes TO (0,3,6,9,10)"; else bad "sweep TO" "exit $rc: $got"; fi
if [ "$(head -n 1 "$out")" = "angle_deg,f1_hz,f2_hz" ]; then ok "sweep --modes 2 header"; else bad "sweep --modes 2 header" "$(head -n 1 "$out")"; fi
run "$TMFREQ" sweep "$fb" --plane in --from 10 --to 0 --step -5 --modes 1
got=$(tail -n +2 "$out" | cut -d, -f1 | tr '\n' ' ')
if [ "$rc" -eq 0 ] && [ "$got" = "10 5 0 " ]; then ok "sweep downwards"; else bad "sweep downwards" "exit $rc: $got"; fi
run "$TMFREQ" sweep "$fb" --plane in --from 0 --to 10 --step -5
if [ "$rc" -eq 1 ] && [ ! -s "$out" ] && grep -q 'towards TO' "$err"; then ok "sweep step away from TO is a usage error"; else bad "sweep step away from TO" "exit $rc: $(e)"; fi
grep -v '^sweep,' "$fb" >"$tmpd/nosweep.csv"
run "$TMFREQ" sweep "$tmpd/nosweep.csv"
if [ "$rc" -eq 1 ] && [ ! -s "$out" ]; then ok "sweep without any range is a usage error"; else bad "sweep no range" "exit $rc"; fi
usage_error "sweep --from alone without a sweep record" "$TMFREQ" sweep "$tmpd/nosweep.csv" --from 0

# sweep rows equal freq --angle at the same angle (12 digits / 1e-9)
for a in 45 180 250 355; do
    row=$(awk -F, -v a="$a" 'NR > 1 && $1 == a' "$tmpd/sweep")
    run "$TMFREQ" freq "$fb" --plane in --angle "$a"
    diffs=$(tail -n +2 "$out" | while IFS=, read -r k v; do
        w=$(echo "$row" | cut -d, -f$((k + 1)))
        close "$v" "$w" 1e-9 || echo "mode $k: freq $v, sweep '$w'"
    done)
    if [ "$rc" -eq 0 ] && [ -n "$row" ] && [ -z "$diffs" ]; then
        ok "sweep row $a = freq --angle $a"
    else
        bad "sweep row $a" "exit $rc: $diffs"
    fi
done

# sweep --fmax: rows collected, padded with empty fields to the widest
run "$TMFREQ" sweep "$fb" --plane in --fmax 1000 --from 0 --to 30 --step 5
shape=$(awk -F, 'NR == 1 { n = NF; next } NF != n { print "line " NR " has " NF " fields, header " n }' "$out")
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$out")" = "angle_deg,f1_hz,f2_hz" ] && [ "$(wc -l <"$out")" -eq 8 ] && [ -z "$shape" ]; then
    ok "sweep --fmax pads rows"
else
    bad "sweep --fmax" "exit $rc: $shape $(o)"
fi

# unreachable angles: exit 2, FILE:LINE:, the reachable range, and no numbers
ng="$cases/nongrashof_fourbar.csv"
run "$TMFREQ" sweep "$ng" --from 0 --to 180 --step 10
if [ "$rc" -eq 2 ] && grep -Eq "^$ng:[0-9]+: cannot assemble at crank angle 130 deg" "$err" &&
    grep -q -- '-127.5257 and 127.5257' "$err"; then
    ok "sweep beyond the range: exit 2, FILE:LINE:, the range"
else
    bad "sweep beyond the range" "exit $rc: $(e)"
fi
# docs/case-format.md, errors: "A bad case never yields numbers"
if [ -s "$out" ]; then bad "sweep beyond the range: nothing on stdout" "$(wc -l <"$out") lines on stdout: $(o)"; else ok "sweep beyond the range: nothing on stdout"; fi
run "$TMFREQ" sweep "$ng" --from 150 --to 160 --step 10
if [ "$rc" -eq 2 ] && [ ! -s "$out" ]; then ok "sweep starting beyond the range: nothing on stdout"; else bad "sweep starting beyond the range" "exit $rc, stdout: $(o)"; fi
sed 's/^sweep,.*/sweep, -130, 130, 5/' "$ng" >"$tmpd/ngsweep.csv"
line=$(grep -n '^sweep,' "$tmpd/ngsweep.csv" | cut -d: -f1)
run "$TMFREQ" sweep "$tmpd/ngsweep.csv"
if [ "$rc" -eq 2 ] && grep -q "^$tmpd/ngsweep.csv:$line: cannot assemble" "$err"; then
    ok "unreachable sweep record: its own line"
else
    bad "unreachable sweep record" "exit $rc, expected line $line: $(e)"
fi
run "$TMFREQ" freq "$ng" --angle 170
if [ "$rc" -eq 2 ] && [ ! -s "$out" ] && grep -Eq "^$ng:[0-9]+: cannot assemble at crank angle 170 deg" "$err" &&
    grep -q -- '-127.5257 and 127.5257' "$err"; then
    ok "freq --angle beyond the range: exit 2"
else
    bad "freq --angle beyond the range" "exit $rc, stdout: $(o) stderr: $(e)"
fi
{ grep -v '^angle,' "$ng"; echo "angle, 170"; } >"$tmpd/ngangle.csv"
line=$(grep -n '^angle,' "$tmpd/ngangle.csv" | cut -d: -f1)
run "$TMFREQ" freq "$tmpd/ngangle.csv"
if [ "$rc" -eq 2 ] && [ ! -s "$out" ] && grep -q "^$tmpd/ngangle.csv:$line: cannot assemble" "$err"; then
    ok "unreachable angle record: its own line"
else
    bad "unreachable angle record" "exit $rc, expected line $line: $(e)"
fi

# mobility 2 (a five-bar): another angle is a case error (docs/case-format.md, errors)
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
run "$TMFREQ" freq "$tmpd/fivebar.csv" --angle 80
if [ "$rc" -eq 2 ] && [ ! -s "$out" ] && grep -Eq "^$tmpd/fivebar.csv:[0-9]+: " "$err"; then
    ok "mobility 2, another angle: exit 2 with FILE:LINE:"
else
    bad "mobility 2, another angle" "exit $rc, expected 2 and FILE:LINE: (docs/case-format.md, errors): $(e)"
fi

# ---- compare ---------------------------------------------------------------------------

run "$TMFREQ" compare "$fb" --plane in
if [ "$rc" -ne 0 ]; then
    bad "compare" "exit $rc: $(e)"
else
    if [ "$(head -n 1 "$out")" = "angle_deg,mode,tmm_hz,fem_hz,rel_diff" ]; then ok "compare header"; else bad "compare header" "$(head -n 1 "$out")"; fi
    if [ "$(wc -l <"$out")" -eq $((73 * 5 + 1)) ]; then ok "compare: 73 angles x 5 modes"; else bad "compare rows" "$(wc -l <"$out") lines"; fi
    # 8 elements per link: modes 1-4 within 1e-3; mode 5 (beta*h about 1.2 on
    # the coupler, where a cubic consistent-mass element is 1.3e-3 high on a
    # plain beam too, see beam_pinned_pinned mode 3) within 2e-3.
    worst=$(awk -F, 'NR > 1 {
        lim = $2 <= 4 ? 1e-3 : 2e-3
        r = ($4 - $3) / $3
        if ($5 + 0 > lim || $5 + 0 < -1e-9) { print "angle " $1 " mode " $2 ": rel_diff " $5; exit }
        d = r - $5; if (d < 0) d = -d; if (d > 1e-9) { print "angle " $1 " mode " $2 ": rel_diff " $5 " is not (fem-tmm)/tmm"; exit } }' "$out")
    if [ -z "$worst" ]; then ok "compare 8 elements: fem above tmm, close"; else bad "compare 8 elements" "$worst"; fi
fi
run "$TMFREQ" compare "$fb" --elements 32 --from 0 --to 315 --step 105
worst=$(awk -F, 'NR > 1 && ($5 + 0 > 1e-4 || $5 + 0 < -1e-9) { print "angle " $1 " mode " $2 ": rel_diff " $5; exit }' "$out")
if [ "$rc" -eq 0 ] && [ "$(wc -l <"$out")" -eq 21 ] && [ -z "$worst" ]; then
    ok "compare 32 elements: rel_diff below 1e-4"
else
    bad "compare 32 elements" "exit $rc, $(wc -l <"$out") lines: $worst $(e)"
fi
run "$TMFREQ" compare "$fb" --angle 30 --modes 3
got=$(tail -n +2 "$out" | cut -d, -f1,2 | tr '\n' ' ')
if [ "$rc" -eq 0 ] && [ "$got" = "30,1 30,2 30,3 " ]; then ok "compare --angle"; else bad "compare --angle" "exit $rc: $got"; fi
run "$TMFREQ" compare "$pf" --modes 2
got=$(tail -n +2 "$out" | cut -d, -f1,2 | tr '\n' ' ')
if [ "$rc" -eq 0 ] && [ "$got" = "0,1 0,2 " ]; then ok "compare a structure"; else bad "compare a structure" "exit $rc: $got $(e)"; fi

# ---- check -------------------------------------------------------------------------------

run "$TMFREQ" check "$fb"
if [ "$rc" -eq 0 ] && grep -q '^loops: *1$' "$out" && grep -q '^branches: *0$' "$out" &&
    grep -q '^range: .*turns fully' "$out"; then
    ok "check fourbar: loops, branches, range"
else
    bad "check fourbar" "exit $rc: $(o)"
fi
run "$TMFREQ" check "$cases/fourbar_arm.csv"
if [ "$rc" -eq 0 ] && grep -q '^branches: *1$' "$out"; then ok "check fourbar_arm: 1 branch"; else bad "check fourbar_arm" "$(o)"; fi
run "$TMFREQ" check "$ng"
if [ "$rc" -eq 0 ] && grep -q '^range: .*between -127.52565[0-9]* and 127.52565' "$out"; then ok "check nongrashof: its range"; else bad "check nongrashof" "$(o)"; fi
run "$TMFREQ" check "$pf"
if [ "$rc" -eq 0 ] && grep -q '^drive: *none' "$out" && ! grep -q '^range:' "$out"; then ok "check structure: no drive, no range"; else bad "check structure" "$(o)"; fi

# ---- numbers: at least 12 significant digits -----------------------------------------------

sigdigits <"$tmpd/allnums" >"$tmpd/digits"
total=$(wc -l <"$tmpd/digits")
short=$(awk '$1 < 12' "$tmpd/digits" | wc -l)
# a value that happens to end in zeros prints shorter under %.15g: allow 1%
if [ "$total" -gt 300 ] && [ $((short * 100)) -le "$total" ]; then
    ok "output numbers carry >= 12 significant digits ($short of $total shorter)"
else
    bad "significant digits" "$short of $total numbers have fewer than 12"
fi

# ---- output errors -------------------------------------------------------------------------

if [ -w /dev/full ]; then
    for c in freq sweep; do
        "$TMFREQ" "$c" "$fb" >/dev/full 2>"$tmpd/err"; rc=$?
        if [ "$rc" -eq 1 ] && grep -q 'write error' "$tmpd/err"; then
            ok "$c > /dev/full: a write error"
        else
            bad "$c > /dev/full" "exit $rc, stderr '$(head -c 200 "$tmpd/err")': the lost output is not reported"
        fi
    done
fi

summary
