#!/bin/sh
# Compare `tmfreq sweep --rpm` of two binaries on every bundled case.
#
#   sh scripts/sweep-compare.sh OLD NEW [RTOL] [RPM ...]
#
# For every case in cases/ and cases/extreme/ and every speed (default 100,
# 300 and 3000 rpm) both binaries run `sweep CASE --rpm RPM --threads 1`
# (the case's own sweep record; the extreme cases, which have none, from 0
# to 360 deg in steps of 10).  The runs agree when their exit statuses are
# equal, their outputs have the same rows and columns with every number
# within RTOL relative (default 1e-12), and their stderr agrees the same
# way.  CASES="a.csv b.csv" limits the cases, ARGS="--step 5" adds options
# to every run.  Prints one line per run with the largest relative
# difference of the frequencies, then a summary; exits 1 when any run
# disagrees.
set -u
old=${1:?usage: sweep-compare.sh OLD NEW [RTOL] [RPM ...]}
new=${2:?usage: sweep-compare.sh OLD NEW [RTOL] [RPM ...]}
rtol=${3:-1e-12}
[ $# -ge 3 ] && shift 3 || shift $#
speeds=${*:-100 300 3000}
here=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$here" || exit 2

# run BIN CASE RPM OUT: stdout, stderr and status of the run
run() {
    range=
    case $2 in cases/extreme/*) range="--from 0 --to 360 --step 10" ;; esac
    "$1" sweep "$2" --rpm "$3" --threads 1 $range ${ARGS:-} >"$4.out" 2>"$4.err"
    echo $? >"$4.rc"
}

# maxrel A B: the largest relative difference of the numbers of A and B
# (fields split at spaces, commas and parentheses), or "shape" when the
# files differ otherwise (lines, fields, words)
maxrel() {
    awk '
        function num(s) { return s ~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/ }
        NR == FNR { a[FNR] = $0; na = FNR; next }
        { b[FNR] = $0; nb = FNR }
        END {
            if (na != nb) { print "shape"; exit }
            big = 0
            for (i = 1; i <= na; i++) {
                n = split(a[i], x, /[ ,()]+/); m = split(b[i], y, /[ ,()]+/)
                if (n != m) { print "shape"; exit }
                for (j = 1; j <= n; j++) {
                    if (x[j] == y[j]) continue
                    if (!num(x[j]) || !num(y[j])) { print "shape"; exit }
                    d = x[j] - y[j]; if (d < 0) d = -d
                    s = x[j] < 0 ? -x[j] : x[j]
                    r = s > 0 ? d / s : d
                    if (r > big) big = r
                }
            }
            printf "%.3g\n", big
        }' "$1" "$2"
}

nrun=0 nbad=0 worst=0
for c in ${CASES:-cases/*.csv cases/extreme/*.csv}; do
    for r in $speeds; do
        o=$tmp/old n=$tmp/new
        run "$old" "$c" "$r" "$o"
        run "$new" "$c" "$r" "$n"
        dout=$(maxrel "$o.out" "$n.out")
        derr=$(maxrel "$o.err" "$n.err")
        ok=1
        [ "$(cat "$o.rc")" = "$(cat "$n.rc")" ] || ok=0
        for d in $dout $derr; do
            [ "$d" = shape ] && ok=0 && continue
            awk -v d="$d" -v t="$rtol" 'BEGIN { exit !(d <= t) }' || ok=0
        done
        [ "$dout" != shape ] && worst=$(awk -v a="$worst" -v b="$dout" 'BEGIN { print (b > a ? b : a) }')
        nrun=$((nrun + 1))
        verdict=agree
        if [ $ok = 0 ]; then
            nbad=$((nbad + 1))
            verdict=DIFFER
        fi
        printf '%-44s %5s rpm  rc %s  rows %4s  max rel diff %-9s stderr %-9s %s\n' "$c" "$r" \
            "$(cat "$n.rc")" "$(($(wc -l <"$n.out") - 1))" "$dout" "$derr" "$verdict"
    done
done
echo "$nrun runs, $nbad differ (relative tolerance $rtol; largest difference $worst)"
[ "$nbad" -eq 0 ]
