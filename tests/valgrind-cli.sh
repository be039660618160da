#!/bin/sh
# The command-line tests that exercise input handling and every command,
# with the binary run under valgrind (memcheck: invalid accesses, uses of
# uninitialised values, definite leaks).  Not part of `make test` (about 7
# minutes); run by `make valgrind-cli`.  Usage: sh tests/valgrind-cli.sh BUILD
# Left out: extreme.sh and kinematics.sh check digits that need x87 long
# double arithmetic, which valgrind carries out in double precision.
build=${1:-build}
top=$(cd "$(dirname "$0")/.." && pwd)
bin="$top/$build/tmfreq"
wrap="$top/$build/tmfreq-valgrind"
if [ ! -x "$bin" ]; then echo "no executable $bin"; exit 1; fi
printf '#!/bin/sh\nexec valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite "%s" "$@"\n' "$bin" >"$wrap"
chmod +x "$wrap"
pass=0; fail=0
for s in bad_cases commands critical; do
    out=$(TMFREQ="$wrap" sh "$top/tests/cli/$s.sh" 2>&1); rc=$?
    p=$(printf '%s\n' "$out" | sed -n 's/^cli: \([0-9]*\) passed, \([0-9]*\) failed$/\1/p' | tail -n 1)
    f=$(printf '%s\n' "$out" | sed -n 's/^cli: \([0-9]*\) passed, \([0-9]*\) failed$/\2/p' | tail -n 1)
    p=${p:-0}; f=${f:-0}
    if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then f=1; fi
    if [ "$f" -ne 0 ]; then printf '%s\n' "$out" | grep -v '^ok '; fi
    printf '%-40s %3s passed, %s failed\n' "$s.sh (valgrind)" "$p" "$f"
    pass=$((pass + p)); fail=$((fail + f))
done
echo "$pass passed, $fail failed"
[ "$fail" -eq 0 ]
