#!/bin/sh
# Hostile and absurd inputs (docs/reliability.md, "Limits"): every case file
# tests/hostile/*.csv lists its runs in its header, one per line:
#   # run: EXIT | ARGS | MESSAGE
# ARGS are the tmfreq arguments with CASE standing for the file; MESSAGE a
# substring stderr must hold (for exit 2 also "FILE:LINE: " with the line of
# "# line: N" when given).  Each run has at most 20 s (timeout) and a 2 GiB
# address space (ulimit -v 2097152; not under AddressSanitizer, whose shadow
# memory needs more), and must end with its exit status, a non-empty
# message on failure, and on stdout either nothing or only complete lines
# (each ending with a newline, every CSV row with its header's fields).
# Exit 4 is never expected here (out of memory or an internal error).
# From any directory:  TMFREQ=build/tmfreq sh tests/cli/hostile.sh
. "$(dirname "$0")/lib.sh"
dir=tests/hostile
LIMIT_S=20
LIMIT_KB=2097152

# the address-space limit, unless the binary cannot start under it (ASan)
vlimit=$LIMIT_KB
if ! (ulimit -v "$vlimit" && "$TMFREQ" --version) >/dev/null 2>&1; then
    vlimit=unlimited
    skip "address-space limit" "the binary does not start under ulimit -v $LIMIT_KB (a sanitizer build): runs without it"
fi

# complete OUT: stdout holds nothing, or lines each ending with a newline,
# the CSV rows (when the first line is a CSV header) with its field count
complete() {
    [ -s "$1" ] || return 0
    [ "$(tail -c 1 "$1" | od -An -c | tr -d ' ')" = '\n' ] || return 1
    head -n 1 "$1" | grep -q '^[a-z_0-9]*,[a-z_0-9,]*$' || return 0
    awk -F, 'NR == 1 { n = NF } NF != n { exit 1 }' "$1"
}

nruns=0
for f in "$dir"/*.csv; do
    [ -f "$f" ] || continue
    name=$(basename "$f" .csv)
    line=$(sed -n 's/^# line: *//p' "$f" | head -n 1)
    sed -n 's/^# run: *//p' "$f" >"$tmpd/runs"
    if [ ! -s "$tmpd/runs" ]; then
        bad "hostile/$name" "no '# run:' line"
        continue
    fi
    while IFS='|' read -r x args msg; do
        x=$(echo "$x" | tr -d ' ')
        msg=$(echo "$msg" | sed 's/^ *//; s/ *$//')
        args=$(echo "$args" | sed "s|CASE|$f|g")
        label="hostile/$name: $(echo "$args" | sed "s|$f|CASE|g; s/^ *//; s/ *$//")"
        nruns=$((nruns + 1))
        # shellcheck disable=SC2086
        (ulimit -v "$vlimit"; exec timeout "$LIMIT_S" "$TMFREQ" $args) >"$tmpd/out" 2>"$tmpd/err" </dev/null
        rc=$?
        out=$tmpd/out; err=$tmpd/err
        if [ "$rc" -eq 124 ]; then
            bad "$label" "did not finish within $LIMIT_S s"
        elif [ "$rc" -ne "$x" ]; then
            bad "$label" "exit $rc, expected $x: $(e)"
        elif [ "$rc" -ne 0 ] && [ ! -s "$err" ]; then
            bad "$label" "exit $rc with no message"
        elif [ "$rc" -ne 0 ] && grep -q ': *$' "$err"; then
            bad "$label" "a message line ends without its text: $(e)"
        elif [ -n "$msg" ] && ! grep -F -q -e "$msg" "$err"; then
            bad "$label" "stderr lacks '$msg': $(e)"
        elif [ "$x" -eq 2 ] && [ -n "$line" ] && ! grep -F -q -e "$f:$line: " "$err"; then
            bad "$label" "stderr lacks '$f:$line: ': $(e)"
        elif [ "$rc" -ne 0 ] && ! complete "$out"; then
            bad "$label" "incomplete output on failure: $(tail -c 200 "$out" | tr '\n' ' ')"
        elif grep -q 'DLASCL\|routine\|Parameter [0-9]* to' "$err"; then
            bad "$label" "a LAPACK message on stderr: $(e)"
        else
            ok "$label"
        fi
    done <"$tmpd/runs"
done
# a chain of 10^4 links (once 3.1 GB in check): freq refuses it at its
# 2001st link (the limit of the solving commands); check reads it
# (tests/cli/scale.sh)
{
    echo "material, steel, 2.06e11, 7800"; echo "section, rod, 1.0e-4, 8.33e-10"
    awk 'BEGIN { for (i = 0; i <= 10000; i++) printf "joint, J%d, %.3f, 0\n", i, i / 1000.0
                 print "ground, J0"
                 for (i = 0; i < 10000; i++) printf "link, L%d, J%d, J%d, steel, rod, fixed, fixed\n", i, i, i + 1 }'
} >"$tmpd/chain.csv"
(ulimit -v "$vlimit"; exec timeout "$LIMIT_S" "$TMFREQ" freq "$tmpd/chain.csv") >"$tmpd/out" 2>"$tmpd/err" </dev/null
rc=$?; out=$tmpd/out; err=$tmpd/err
if [ "$rc" -eq 2 ] && [ ! -s "$out" ] && grep -q "chain.csv:12005: link 'L2000': the case has 10000 links, more than the limit 2000 of the solving commands" "$err"; then
    ok "hostile: freq on a chain of 10^4 links"
else
    bad "hostile: freq on a chain of 10^4 links" "exit $rc: $(e)"
fi
# a chain of 100001 links, one more than the case limit: check refuses it
# at its 100001st link
awk 'BEGIN { print "material, steel, 2.06e11, 7800"; print "section, bar, 1.0e-3, 8.33e-7"
             for (i = 0; i <= 100001; i++) printf "joint, J%d, %d, 0\n", i, i
             print "ground, J0"
             for (i = 0; i < 100001; i++) printf "link, L%d, J%d, J%d, steel, bar, fixed, fixed\n", i, i, i + 1 }' \
    >"$tmpd/chain.csv"
(ulimit -v "$vlimit"; exec timeout "$LIMIT_S" "$TMFREQ" check "$tmpd/chain.csv") >"$tmpd/out" 2>"$tmpd/err" </dev/null
rc=$?; out=$tmpd/out; err=$tmpd/err
if [ "$rc" -eq 2 ] && [ ! -s "$out" ] &&
    grep -q "chain.csv:200006: link 'L100000': the case has 100001 links, more than the limit 100000" "$err"; then
    ok "hostile: check on a chain of 100001 links (the link limit + 1)"
else
    bad "hostile: check on a chain of 100001 links" "exit $rc: $(e)"
fi

# write errors: a full device, a closed pipe with SIGPIPE ignored
for a in "--help" "sweep cases/fourbar.csv"; do
    # shellcheck disable=SC2086
    "$TMFREQ" $a >/dev/full 2>"$tmpd/err"; rc=$?; err=$tmpd/err
    if [ "$rc" -eq 1 ] && grep -q "write error" "$err"; then ok "write error: $a > /dev/full (exit 1)"
    else bad "write error: $a > /dev/full" "exit $rc: $(e)"; fi
done
# (the reader has gone before the first row: the pipe is closed at once)
(trap '' PIPE; sleep 1; "$TMFREQ" sweep cases/fourbar.csv 2>"$tmpd/err"; echo $? >"$tmpd/rc") | true
rc=$(cat "$tmpd/rc"); err=$tmpd/err
if [ "$rc" -eq 1 ] && grep -q "write error" "$err" && grep -q "stopped after [0-9]* of 73 angles" "$err"; then
    ok "write error: a closed pipe, SIGPIPE ignored"
else
    bad "write error: a closed pipe, SIGPIPE ignored" "exit $rc: $(e)"
fi

if [ "$nruns" -ge 20 ]; then ok "hostile/ holds $nruns runs"; else bad "hostile/" "only $nruns runs"; fi
# buckling searches whose certified count needs more than the plan limit
# (cases/extreme/long_coupler_30.csv with its 1 m wire coupler thinner in
# I): a case error naming the link and the speed, at once.  10 times
# thinner (L/r = 1.1e4): beyond the plan; 1000 times (L/r = 1.1e5): beyond
# the 100000 segments of any link (once 'buckling count failed (numerical
# failure)', no link named)
for t in "15 [0-9]* the plan limit" "17 100001 the segments of any link"; do
    set -- $t
    sed "s/^section, wire, 1.0e-6, 8.3333333333333333e-14\$/section, wire, 1.0e-6, 8.3333333333333333e-$1/" \
        cases/extreme/long_coupler_30.csv >"$tmpd/thin.csv"
    nseg=$2; shift 2
    run timeout 20 "$TMFREQ" buckling "$tmpd/thin.csv" --from 0 --to 0 --step 1
    if [ "$rc" -eq 2 ] && grep -q "thin.csv:20: link 'coupler': at [0-9.]* rpm, the buckling search's first trial speed, its preload needs $nseg segments" "$err"; then
        ok "buckling beyond $*: a case error naming the link"
    else bad "buckling beyond $*" "exit $rc: $(e)"; fi
done
summary
