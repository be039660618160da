#!/bin/sh
# Runs every unit test program and every command-line test script and adds up
# the results.  Ends with the line "N passed, N failed".  Exit 0 iff none failed.
# Usage: sh tests/run.sh BUILD_DIR
# Environment: VALGRIND (a command prefix for the unit tests); RUN_UNITS=0
# skips the unit tests; RUN_CLI (the scripts to run, default every
# tests/cli/*.sh) and RUN_BIN (the binary they test, default BUILD/tmfreq).
build=${1:-build}
bin=${RUN_BIN:-$build/tmfreq}
pass=0; fail=0
for t in "$build"/tests/test_*; do
    [ "${RUN_UNITS:-1}" = 0 ] && break
    [ -x "$t" ] || continue
    case "$t" in *.d) continue ;; esac
    out=$(${VALGRIND:-} "$t" 2>&1); rc=$?
    p=$(printf '%s\n' "$out" | sed -n 's/.*\[  PASSED  \] \([0-9]*\) test.*/\1/p' | tail -n 1)
    f=$(printf '%s\n' "$out" | sed -n 's/.*\[  FAILED  \] \([0-9]*\) test.*/\1/p' | tail -n 1)
    p=${p:-0}; f=${f:-0}
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi   # crashed before its summary
    if [ "$f" -ne 0 ]; then printf '%s\n' "$out"; fi
    printf '%-40s %3s passed, %s failed\n' "$(basename "$t")" "$p" "$f"
    pass=$((pass + p)); fail=$((fail + f))
done
for s in ${RUN_CLI:-tests/cli/*.sh}; do
    case "$s" in */lib.sh) continue ;; esac
    [ -f "$s" ] || continue
    out=$(TMFREQ="$bin" sh "$s" 2>&1); rc=$?
    p=$(printf '%s\n' "$out" | sed -n 's/^cli: \([0-9]*\) passed, \([0-9]*\) failed$/\1/p' | tail -n 1)
    f=$(printf '%s\n' "$out" | sed -n 's/^cli: \([0-9]*\) passed, \([0-9]*\) failed$/\2/p' | tail -n 1)
    p=${p:-0}; f=${f:-0}
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
    if [ "$f" -ne 0 ]; then printf '%s\n' "$out" | grep -v '^ok ' ; fi
    printf '%-40s %3s passed, %s failed\n' "$(basename "$s")" "$p" "$f"
    pass=$((pass + p)); fail=$((fail + f))
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
