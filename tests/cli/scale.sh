#!/bin/sh
# Big structures (docs/reliability.md, "Limits"): reading and `check` cost
# time and memory linear in the links, and the solving commands refuse a
# case beyond their limits (links, joints, joint unknowns) before their
# work starts.  Every case is generated here with awk.  Each run has a 512
# MiB address space (ulimit -v; not under AddressSanitizer, whose shadow
# memory needs more) and 20 s.  The counts are checked against their
# closed forms:
#   cantilever of n welded 1 m links in line, clamped at J0: n + 1 joints
#     (1 ground), 0 bodies, 0 loops, 1 branch, 1 chain between 2
#     junctions, mobility 0, 3 n joint unknowns (2 n translations, n
#     rotations);
#   grid of N x N bays (welded 1 m links, the N + 1 joints of one edge
#     ground): (N + 1)^2 joints, 2 N (N + 1) links, N (N + 1) loops (the
#     ground joints merged), 3 N (N + 1) unknowns (2 N (N + 1)
#     translations, N (N + 1) rotations);
#   portal ladder of n storeys (two columns of welded links, a welded beam
#     per floor, both feet clamped): 3 n links, 6 n joint unknowns (4 n
#     translations, 2 n rotations), none of a joint that continues a beam.
# From any directory:  TMFREQ=build/tmfreq sh tests/cli/scale.sh
. "$(dirname "$0")/lib.sh"
LIMIT_KB=524288
vlimit=$LIMIT_KB
if ! (ulimit -v "$vlimit" && "$TMFREQ" --version) >/dev/null 2>&1; then
    vlimit=unlimited
    skip "address-space limit" "the binary does not start under ulimit -v $LIMIT_KB (a sanitizer build): runs without it"
fi

# bounded CMD...: run under the address-space limit and 20 s
bounded() {
    out=$tmpd/out; err=$tmpd/err
    (ulimit -v "$vlimit"; exec timeout 20 "$@") >"$out" 2>"$err" </dev/null
    rc=$?
}
# refused CASE MESSAGE LABEL CMD...: each command on CASE exits 2 up
# front, nothing on stdout, MESSAGE (a grep pattern) on stderr
refused() {
    rcase=$1 rmsg=$2 rlabel=$3
    shift 3
    for c in "$@"; do
        # shellcheck disable=SC2086
        bounded "$TMFREQ" $c "$rcase"
        if [ "$rc" -eq 2 ] && [ ! -s "$out" ] && grep -q "$rmsg" "$err"; then
            ok "$c: $rlabel, refused up front"
        else
            bad "$c: $rlabel" "exit $rc: $(e)"
        fi
    done
}
# field KEY: the text after "KEY:" on check's output
field() { sed -n "s/^$1: *//p" "$out"; }

# chain N: a cantilever of N welded 1 m links along x
chain() {
    awk -v n="$1" 'BEGIN {
        print "material, steel, 2.06e11, 7800"; print "section, bar, 1.0e-3, 8.33e-7"
        for (i = 0; i <= n; i++) printf "joint, J%d, %d, 0\n", i, i
        print "ground, J0"
        for (i = 0; i < n; i++) printf "link, L%d, J%d, J%d, steel, bar, fixed, fixed\n", i, i, i + 1
    }'
}

n=10000
chain $n >"$tmpd/chain.csv"
l2000=$(grep -n '^link, L2000,' "$tmpd/chain.csv" | cut -d: -f1)
bounded "$TMFREQ" check "$tmpd/chain.csv"
if [ "$rc" -eq 0 ] && [ "$(field joints)" = "$((n + 1)) ($((n + 1)) on links, 1 ground)" ] &&
    [ "$(field links)" = "$n" ] && [ "$(field bodies)" = 0 ] && [ "$(field loops)" = 0 ] &&
    [ "$(field branches)" = 1 ] && [ "$(field chains)" = "1 between 2 junctions" ] &&
    [ "$(field mobility)" = "0 (without the drive; Kutzbach count 0)" ] &&
    field unknowns | grep -q "^$((3 * n)) joint unknowns ($((2 * n)) translations, $n rotations)" &&
    [ "$(field limit)" = "the other commands refuse the case (line $l2000): link 'L2000': the case has $n links, more than the limit 2000 of the solving commands" ] &&
    [ "$(grep -c '^            *L[0-9]* ' "$out")" -eq "$n" ]; then
    ok "check: a welded chain of $n links, within $LIMIT_KB kB"
else
    bad "check: a welded chain of $n links" "exit $rc: $(e) $(o)"
fi
refused "$tmpd/chain.csv" "chain.csv:$l2000: link 'L2000': the case has $n links, more than the limit 2000 of the solving commands" \
    "a chain of $n links" "freq" "sweep" "compare" "shape --mode 1" "preload" "buckling" "energy" \
    "critical --rpm 0:1000" "freq --method fem"

N=70
awk -v n=$N 'BEGIN {
    print "material, steel, 2.06e11, 7800"; print "section, bar, 1.0e-3, 8.33e-7"
    for (i = 0; i <= n; i++) for (j = 0; j <= n; j++) printf "joint, G%d_%d, %d, %d\n", i, j, i, j
    for (i = 0; i <= n; i++) printf "ground, G%d_0\n", i
    for (i = 0; i <= n; i++) for (j = 0; j <= n; j++) {
        if (i < n) printf "link, h%d_%d, G%d_%d, G%d_%d, steel, bar, fixed, fixed\n", i, j, i, j, i + 1, j
        if (j < n) printf "link, v%d_%d, G%d_%d, G%d_%d, steel, bar, fixed, fixed\n", i, j, i, j, i, j + 1
    }
}' >"$tmpd/grid.csv"
bounded "$TMFREQ" check "$tmpd/grid.csv"
nj=$(((N + 1) * (N + 1))); nl=$((2 * N * (N + 1))); nu=$((3 * N * (N + 1)))
if [ "$rc" -eq 0 ] && [ "$(field joints)" = "$nj ($nj on links, $((N + 1)) ground)" ] && [ "$(field links)" = "$nl" ] &&
    [ "$(field loops)" = "$((N * (N + 1)))" ] && [ "$(field mobility)" = "0 (without the drive; Kutzbach count 0)" ] &&
    field unknowns | grep -q "^$nu joint unknowns ($((2 * N * (N + 1))) translations, $((N * (N + 1))) rotations)" &&
    [ "$(field limit)" = "the other commands refuse the case (line $(grep -n '^link, h14_13,' "$tmpd/grid.csv" | cut -d: -f1)): link 'h14_13': the case has $nl links, more than the limit 2000 of the solving commands" ]; then
    ok "check: a grid of $N x $N bays ($nl links), within $LIMIT_KB kB"
else
    bad "check: a grid of $N x $N bays" "exit $rc: $(e) $(o)"
fi

# ladders: of 667 storeys, 2001 links, one more than the links' limit of
# the solving commands; of 334 storeys, 1002 links (within it) but 2004
# joint unknowns, 4 more than theirs (reported at the last link)
ladder() {
    awk -v n="$1" 'BEGIN {
        print "material, steel, 2.06e11, 7800"; print "section, col, 1.0e-2, 1.0e-4"
        for (k = 0; k <= n; k++) printf "joint, L%d, 0, %d\njoint, R%d, 6, %d\n", k, 3 * k, k, 3 * k
        print "ground, L0, R0"
        for (k = 0; k < n; k++) {
            printf "link, cl%d, L%d, L%d, steel, col, fixed, fixed\n", k, k, k + 1
            printf "link, cr%d, R%d, R%d, steel, col, fixed, fixed\n", k, k, k + 1
            printf "link, b%d, L%d, R%d, steel, col, fixed, fixed\n", k + 1, k + 1, k + 1
        }
    }'
}
for n in 667 334; do
    ladder $n >"$tmpd/ladder.csv"
    if [ $n = 667 ]; then
        last=$(grep -n '^link' "$tmpd/ladder.csv" | sed -n 2001p | cut -d: -f1)
        msg="link 'b$n': the case has $((3 * n)) links, more than the limit 2000 of the solving commands"
        what="the links' limit"
    else
        last=$(grep -n '^link' "$tmpd/ladder.csv" | tail -n 1 | cut -d: -f1)
        msg="the case has $((6 * n)) joint unknowns ($((4 * n)) translations, $((2 * n)) rotations), more than the limit 2000"
        what="the joint unknowns' limit"
    fi
    bounded "$TMFREQ" check "$tmpd/ladder.csv"
    if [ "$rc" -eq 0 ] && [ "$(field links)" = "$((3 * n))" ] &&
        [ "$(field limit)" = "the other commands refuse the case (line $last): $msg" ]; then
        ok "check: a ladder of $n storeys names $what of the other commands"
    else
        bad "check: a ladder of $n storeys" "exit $rc: $(e) $(o)"
    fi
    refused "$tmpd/ladder.csv" "ladder.csv:$last: $msg" "a ladder of $n storeys beyond $what" \
        "freq" "compare" "buckling" "freq --method fem"
done

# a ladder of 333 storeys, 1998 joint unknowns (at the limit): freq within
# 128 MiB of address space and 20 s (the mixed form's storage grows with
# the structure: 12 MB resident), and E times 4 gives the frequencies times
# 2 (exact in binary)
ladder 333 >"$tmpd/ladder.csv"
vkeep=$vlimit
[ "$vlimit" = unlimited ] || vlimit=131072
bounded "$TMFREQ" freq "$tmpd/ladder.csv"
cp "$out" "$tmpd/f1"; rc1=$rc
sed 's/^material, steel, 2.06e11, 7800$/material, steel, 8.24e11, 7800/' "$tmpd/ladder.csv" >"$tmpd/ladder4.csv"
bounded "$TMFREQ" freq "$tmpd/ladder4.csv"
vlimit=$vkeep
if [ "$rc1" -eq 0 ] && [ "$rc" -eq 0 ] && [ "$(wc -l <"$out")" -eq 7 ] &&
    paste -d, "$tmpd/f1" "$out" | awk -F, 'NR > 1 { d = $4 / (2 * $2) - 1; if (d < 0) d = -d; if (d > 1e-9) bad = 1 } END { exit bad }'; then
    ok "freq: a ladder of 333 storeys (1998 joint unknowns) within 128 MiB and 20 s; E x 4 gives f x 2"
else
    bad "freq: a ladder of 333 storeys" "exit $rc1 $rc: $(e) $(o)"
fi

# a pin-jointed chain hanging from the ground: 401 joints move in its
# position analysis (dense), one more than its limit
awk 'BEGIN {
    print "material, steel, 2.06e11, 7800"; print "section, bar, 1.0e-3, 8.33e-7"
    for (i = 0; i <= 401; i++) printf "joint, P%d, %d, 0\n", i, i
    print "ground, P0"
    for (i = 0; i < 401; i++) printf "link, k%d, P%d, P%d, steel, bar\n", i, i, i + 1
}' >"$tmpd/pins.csv"
bounded "$TMFREQ" check "$tmpd/pins.csv"
line=$(grep -n '^joint, P401,' "$tmpd/pins.csv" | cut -d: -f1)
if [ "$rc" -eq 2 ] && grep -q "pins.csv:$line: joint 'P401': the case has more than 400 joints not held to the ground through welded links" "$err"; then
    ok "check: 401 moving joints of a structure refused at the 401st"
else
    bad "check: 401 moving joints of a structure" "exit $rc: $(e)"
fi
summary
