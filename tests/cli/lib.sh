# Shared helpers of the command-line tests.  A test script sources it by its
# own path, whatever the current directory:
#     . "$(dirname "$0")/lib.sh"
# then reports each check with ok, bad, skip or xfail and ends with `summary`.
#
# After sourcing:
#   - the working directory is the top of the source tree, so "cases/..." and
#     "tests/..." name the repository's files; $top is its absolute path;
#   - $TMFREQ is the absolute path of the binary under test (environment
#     TMFREQ, relative to the directory the script was started from; default
#     $top/build/tmfreq); if it is not executable the script reports a failed
#     "setup" check and ends there;
#   - $tmpd is a scratch directory, removed when the script exits.
#
# Output: one line per check, "ok NAME", "FAIL NAME: WHY" or "skip NAME: WHY",
# and last the summary "cli: N passed, N failed, N skipped" that tests/run.sh
# adds up.  The script's exit status is 0 iff no check failed.

npass=0; nfail=0; nskip=0

top=$(cd "$(dirname "$0")/../.." && pwd) || exit 1
: "${TMFREQ:=$top/build/tmfreq}"
case "$TMFREQ" in /*) ;; *) TMFREQ=${PWD%/}/$TMFREQ ;; esac
cd "$top" || exit 1
tmpd=$(mktemp -d) || exit 1
trap 'rm -rf "$tmpd"' EXIT

# ok NAME: a check passed
ok() { npass=$((npass + 1)); echo "ok $1"; }
# bad NAME WHY: a check failed
bad() { nfail=$((nfail + 1)); echo "FAIL $1: $2"; }
# skip NAME WHY: a check that cannot run here (counted as skipped)
skip() { nskip=$((nskip + 1)); echo "skip $1: $2"; }
# xfail NAME REASON PASSED WHY: the outcome of a check listed as expected to
# fail (a known limitation, REASON).  PASSED 0: it failed as expected (WHY),
# counted as skipped ("skip NAME: XFAIL ...").  PASSED 1: an unexpected pass
# (XPASS), counted as a failure, so that the entry is taken off the list.
xfail() {
    if [ "$3" -eq 1 ]; then
        bad "$1" "XPASS: passed, but is listed as expected to fail ($2): remove it from the list"
    else
        skip "$1" "XFAIL ($2): $4"
    fi
}
# summary: the totals line; returns 0 iff no check failed
summary() {
    echo "cli: $npass passed, $nfail failed, $nskip skipped"
    [ "$nfail" -eq 0 ]
}

# run CMD...: runs CMD with stdin from /dev/null; sets $rc (exit status),
# $out (file of its stdout) and $err (file of its stderr)
run() { out=$tmpd/out; err=$tmpd/err; "$@" >"$out" 2>"$err" </dev/null; rc=$?; }
# e, o: the first bytes of the last run's stderr / stdout, on one line
e() { head -c 300 "$err" | tr '\n' ' '; }
o() { head -c 200 "$out" | tr '\n' ' '; }
# close A B RTOL: true iff |A - B| <= RTOL |B|
close() {
    awk -v a="$1" -v b="$2" -v r="$3" \
        'BEGIN { d = a - b; if (d < 0) d = -d; if (b < 0) b = -b; exit !(d <= r * b) }'
}

# same_output FILE1 FILE2: two runs printed the same: byte for byte; with
# TF_MIXED_RUNS=1 (make valgrind-cli-quick, where one run may be under
# valgrind, which does long double arithmetic in double precision, and the
# other not) the same lines with every numeric field within 1e-12 relative.
same_output() {
    if [ "${TF_MIXED_RUNS:-0}" != 1 ]; then cmp -s "$1" "$2"; return; fi
    awk -F, 'NR == FNR { a[FNR] = $0; n = FNR; next }
             { m = FNR; if (!(FNR in a)) exit 1; k = split(a[FNR], f, ","); if (k != NF) exit 1
               for (i = 1; i <= NF; i++) {
                   if (f[i] == $i) continue
                   if ($i !~ /^-?[0-9.]+(e[-+]?[0-9]+)?$/) exit 1
                   d = f[i] - $i; if (d < 0) d = -d; s = $i < 0 ? -$i : $i
                   if (d > 1e-12 * s) exit 1 } }
             END { if (m != n) exit 1 }' "$1" "$2"
}

if [ ! -x "$TMFREQ" ]; then
    bad "setup" "no executable $TMFREQ"
    summary
    exit
fi
