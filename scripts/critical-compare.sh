#!/bin/sh
# Compare `tmfreq critical` of two binaries on every bundled case.
#
#   sh scripts/critical-compare.sh OLD NEW [RTOL] [RANGE ...]
#
# For every case in cases/ and cases/extreme/ and every speed range (default
# 100:3000 and 3000:60000) both binaries run `critical CASE --rpm RANGE
# --threads 1`.  The runs agree when their exit statuses are equal, they give
# the same bands (mode, harmonic) in the same order with ends within RTOL
# relative (default 1e-9: the band ends are solved to 1e-10), and their
# stderr agrees line by line, its numbers within RTOL too (the notes print
# 2 to 10 digits).  OLD_OUT=DIR keeps the old binary's outputs in DIR and
# reuses them when there (the old binary may be slow); CASES="a.csv b.csv"
# limits the cases, ARGS="--harmonics 6" adds options to every run.  Prints one line per
# run with both CPU times, then a summary; exits 1 when any run disagrees.
set -u
old=${1:?usage: critical-compare.sh OLD NEW [RTOL] [RANGE ...]}
new=${2:?usage: critical-compare.sh OLD NEW [RTOL] [RANGE ...]}
rtol=${3:-1e-9}
[ $# -ge 3 ] && shift 3 || shift $#
ranges=${*:-100:3000 3000:60000}
here=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
keep=${OLD_OUT:-$tmp/old}
mkdir -p "$keep"
cd "$here" || exit 2

# run BIN CASE RANGE OUT: stdout and stderr of the run, its status, its CPU time
run() {
    /usr/bin/time -f "%U %S" -o "$4.time" "$1" critical "$2" --rpm "$3" --threads 1 ${ARGS:-} >"$4.out" 2>"$4.err"
    echo $? >"$4.rc"
    grep -v '^Command exited' "$4.time" | awk '{ printf "%.2f", $1 + $2 }' >"$4.cpu"
}

# same A B: 1 when the files agree, every number within rtol relative
same() {
    awk -v rtol="$rtol" '
        function num(s) { return s ~ /^-?[0-9.]+([eE][-+]?[0-9]+)?$/ }
        NR == FNR { a[FNR] = $0; na = FNR; next }
        { b[FNR] = $0; nb = FNR }
        END {
            if (na != nb) { print 0; exit }
            for (i = 1; i <= na; i++) {
                n = split(a[i], x, /[ ,()]+/); m = split(b[i], y, /[ ,()]+/)
                if (n != m) { print 0; exit }
                for (j = 1; j <= n; j++) {
                    if (x[j] == y[j]) continue
                    if (!num(x[j]) || !num(y[j])) { print 0; exit }
                    d = x[j] - y[j]; if (d < 0) d = -d
                    s = x[j] < 0 ? -x[j] : x[j]
                    if (d > rtol * s) { print 0; exit }
                }
            }
            print 1
        }' "$1" "$2"
}

nrun=0 nbad=0
for c in ${CASES:-cases/*.csv cases/extreme/*.csv}; do
    b=$(echo "$c" | tr '/' '_')
    for r in $ranges; do
        o=$keep/$b.$r n=$tmp/new
        [ -f "$o.rc" ] || run "$old" "$c" "$r" "$o"
        run "$new" "$c" "$r" "$n"
        ok=1
        [ "$(cat "$o.rc")" = "$(cat "$n.rc")" ] || ok=0
        [ "$(same "$o.out" "$n.out")" = 1 ] || ok=0
        [ "$(same "$o.err" "$n.err")" = 1 ] || ok=0
        nrun=$((nrun + 1))
        verdict=agree
        if [ $ok = 0 ]; then
            nbad=$((nbad + 1))
            verdict=DIFFER
        fi
        printf '%-44s %-12s rc %s  bands %2s  cpu old %7s s new %7s s  %s\n' "$c" "$r" "$(cat "$n.rc")" \
            "$(($(wc -l <"$n.out") - 1))" "$(cat "$o.cpu")" "$(cat "$n.cpu")" "$verdict"
        if [ $ok = 0 ]; then
            diff "$o.out" "$n.out" | sed 's/^/    out: /'
            diff "$o.err" "$n.err" | sed 's/^/    err: /'
        fi
    done
done
echo "$nrun runs, $nbad differ (relative tolerance $rtol)"
[ "$nbad" -eq 0 ]
