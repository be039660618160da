#!/bin/sh
# Allocation failure injection: tmfreq-failalloc (tmfreq linked with
# tests/failalloc.c, beside $TMFREQ) run with TF_FAIL_ALLOC=K for K = 1, 2,
# ... until a run ends without reaching its K-th allocation, over a few
# representative commands on cases/aluminium_fourbar.csv (and on the same
# with out-of-plane data).  A run whose K-th allocation failed must exit 4
# with "out of memory" on stderr, or (the failure had a fallback) give the
# same exit status and stdout as the run without a failure; never a crash
# or a sanitizer report (the ASan build reports leaks too).  Default: a
# quick subset (about 25 values of K per command, evenly spread);
# FAILALLOC=full: every K (make failalloc).
. "$(dirname "$0")/lib.sh"

fa=$(dirname "$TMFREQ")/tmfreq-failalloc
if [ ! -x "$fa" ]; then
    skip failalloc "no $fa (make $(basename "$(dirname "$TMFREQ")")/tmfreq-failalloc)"
    summary
    exit
fi
full=0
[ "${FAILALLOC:-}" = full ] && full=1
c=cases/aluminium_fourbar.csv
out=$tmpd/out; err=$tmpd/err
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:${ASAN_OPTIONS:-}"

# one NAME ARGS...: every K (or the quick subset) for `tmfreq ARGS`
one() {
    name=$1; shift
    TF_FAIL_ALLOC_COUNT=1 "$fa" "$@" >"$tmpd/ref.out" 2>"$tmpd/ref.err" </dev/null; ref_rc=$?
    n=$(sed -n 's/^failalloc: \([0-9]*\) allocations$/\1/p' "$tmpd/ref.err")
    if [ -z "$n" ] || grep -q 'Sanitizer\|runtime error' "$tmpd/ref.err"; then
        bad "failalloc $name" "reference run: exit $ref_rc, $(head -c 300 "$tmpd/ref.err" | tr '\n' ' ')"
        return
    fi
    stride=1
    [ "$full" = 1 ] || stride=$(( (n + 24) / 25 ))
    k=1; nomem=0; fallback=0; failed=0
    while :; do
        rm -f "$tmpd/hit"
        TF_FAIL_ALLOC=$k TF_FAIL_ALLOC_HIT="$tmpd/hit" "$fa" "$@" >"$out" 2>"$err" </dev/null; rc=$?
        if [ ! -f "$tmpd/hit" ]; then
            if [ "$rc" -ne "$ref_rc" ] || ! cmp -s "$out" "$tmpd/ref.out"; then
                bad "failalloc $name K=$k" "no allocation failed, but exit $rc and stdout differ from the reference"
                failed=1
            fi
            break
        fi
        why=""
        if grep -q 'Sanitizer\|runtime error' "$err"; then why="sanitizer report"
        elif [ "$rc" -eq 4 ]; then grep -q 'out of memory' "$err" || why="exit 4 without 'out of memory'"
        elif [ "$rc" -ne "$ref_rc" ]; then why="exit $rc (not 4, not the reference's $ref_rc)"
        elif ! cmp -s "$out" "$tmpd/ref.out"; then why="exit $rc with a stdout that differs from the reference (a swallowed failure)"
        fi
        if [ -n "$why" ]; then
            bad "failalloc $name K=$k" "$why: $(e)"
            failed=1
        elif [ "$rc" -eq 4 ]; then nomem=$((nomem + 1))
        else fallback=$((fallback + 1))
        fi
        if [ "$k" -gt "$n" ]; then k=$((k + 1))    # more allocations than counted: go on one by one
        else k=$((k + stride)); [ "$k" -le $((n + 1)) ] || k=$((n + 1)); fi  # the last: one past the count
        if [ "$k" -gt $((2 * n + 100)) ]; then
            bad "failalloc $name" "still failing allocations at K=$k, though the reference run made $n"
            failed=1
            break
        fi
    done
    [ "$failed" = 0 ] && ok "failalloc $name: $n allocations, $nomem runs out of memory (exit 4), $fallback with a fallback"
}

one check check $c
one freq-tmm freq $c
one freq-sparse freq $c --plane in --modes 60   # the sparse joint system (MUMPS)
one freq-fem freq $c --method fem --elements 4
one sweep sweep $c --from 0 --to 20 --step 10 --threads 1
one sweep-fmax sweep $c --fmax 3000 --from 0 --to 20 --step 10 --threads 1
one compare compare $c --angle 10 --elements 2 --threads 1
one shape shape $c --mode 2
one preload preload $c
one buckling buckling $c --from 0 --to 10 --step 10
# out of the plane: the four-bar with its square bars' out-of-plane data
sed 's/^section, rod, 1.0e-4, 8.33e-10$/section, rod, 1.0e-4, 8.33e-10, , 8.33e-10, 1.40577e-9/' cases/fourbar.csv > "$tmpd/sq.csv"
one shape-oop shape "$tmpd/sq.csv" --mode 1
one energy-oop energy "$tmpd/sq.csv" --modes 2
one track-oop sweep "$tmpd/sq.csv" --from 0 --to 20 --step 10 --modes 2 --track --threads 1
# the out-of-plane paths: the same case with its sections as rectangles
sed 's/^section, bar, .*/rect, bar, 0.0127, 0.0127/; s/^section, strip, .*/rect, strip, 0.0015875, 0.0254/' $c > "$tmpd/oop.csv"
one freq-oop freq "$tmpd/oop.csv"
one compare-oop compare "$tmpd/oop.csv" --angle 10 --elements 2 --threads 1
one buckling-oop buckling "$tmpd/oop.csv" --from 0 --to 10 --step 10
if [ "$full" = 1 ]; then
    one freq-fourbar freq cases/fourbar.csv --rpm 3000
    one critical critical $c --rpm 0:3000 --from 0 --to 20 --step 10
    one critical-oop critical "$tmpd/sq.csv" --rpm 0:30000 --frozen --from 0 --to 20 --step 10 --modes 2
fi
summary
