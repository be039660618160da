#!/bin/sh
# Replays the inputs the fuzzer found (tests/fuzz/regress/*.csv) through the
# commands of the fuzz target (tests/fuzz/fuzz_case.c, the same options):
# each run must end within 20 s under a 2 GiB address-space limit (the ASan
# build, whose shadow memory needs more, runs without it and with
# allocator_may_return_null=1) with exit status 0, 1, 2, 3 or 5 and no
# sanitizer report on stderr.  A run named in tests/fuzz/regress/XFAIL
# (lines "FILE COMMAND reason": a known limitation) runs with a 2 s limit and
# counts as skipped while it fails; once it passes it is reported (XPASS),
# so that its line is removed.
. "$(dirname "$0")/lib.sh"

dir=tests/fuzz/regress
xf=$dir/XFAIL
export ASAN_OPTIONS="allocator_may_return_null=1:${ASAN_OPTIONS:-}"
limit=2097152   # KiB
if ! (ulimit -v $limit && "$TMFREQ" --version) >/dev/null 2>&1; then limit=""; fi

# args NAME: the options of fuzz target command NAME (CASE stands for the file)
args() {
    case $1 in
    check) echo "check CASE" ;;
    freq) echo "freq CASE --modes 3" ;;
    freq-fem) echo "freq CASE --modes 3 --method fem --elements 2" ;;
    freq-rpm) echo "freq CASE --modes 2 --angle 37 --rpm 600" ;;
    sweep) echo "sweep CASE --modes 2 --from 0 --to 20 --step 10 --threads 1" ;;
    compare) echo "compare CASE --modes 2 --elements 2 --angle 10 --threads 1" ;;
    shape) echo "shape CASE --mode 1" ;;
    preload) echo "preload CASE" ;;
    buckling) echo "buckling CASE --from 0 --to 10 --step 10" ;;
    critical) echo "critical CASE --rpm 0:600 --from 0 --to 10 --step 10 --modes 2 --frozen" ;;
    esac
}

n=0
for f in "$dir"/*.csv; do
    [ -f "$f" ] || continue
    n=$((n + 1))
    name=$(basename "$f")
    for c in check freq freq-fem freq-rpm sweep compare shape preload buckling critical; do
        reason=$(awk -v f="$name" -v c="$c" '$1 == f && $2 == c { $1 = ""; $2 = ""; sub(/^ +/, ""); print; exit }' "$xf" 2>/dev/null)
        t=20
        [ -n "$reason" ] && t=2
        # shellcheck disable=SC2046
        set -- $(args "$c" | sed "s|CASE|$f|")
        (if [ -n "$limit" ]; then ulimit -v $limit; fi; exec timeout "$t" "$TMFREQ" "$@") >"$tmpd/out" 2>"$tmpd/err" </dev/null
        rc=$?
        why=""
        if grep -q 'Sanitizer\|runtime error' "$tmpd/err"; then why="sanitizer report"
        elif [ "$rc" -eq 124 ]; then why="not finished in $t s"
        elif [ "$rc" -ne 0 ] && [ "$rc" -ne 1 ] && [ "$rc" -ne 2 ] && [ "$rc" -ne 3 ] && [ "$rc" -ne 5 ]; then
            why="exit $rc: $(head -c 200 "$tmpd/err" | tr '\n' ' ')"
        fi
        if [ -n "$reason" ]; then
            if [ -z "$why" ]; then xfail "regress $name $c" "$reason" 1 ""; else xfail "regress $name $c" "$reason" 0 "$why"; fi
        elif [ -n "$why" ]; then bad "regress $name $c" "$why"
        else ok "regress $name $c"
        fi
    done
done
ok "regress: $n inputs replayed"
summary
