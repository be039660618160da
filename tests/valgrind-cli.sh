#!/bin/sh
# The command-line tests that exercise input handling and every command,
# with the binary run under valgrind (memcheck: invalid accesses, uses of
# uninitialised values, definite leaks).  Not part of `make test` (about 7
# minutes); run by `make valgrind-cli`.  Usage: sh tests/valgrind-cli.sh BUILD
# Left out: extreme.sh, kinematics.sh and parallel.sh check digits that need
# x87 long double arithmetic, which valgrind carries out in double precision.
build=${1:-build}
top=$(cd "$(dirname "$0")/.." && pwd)
bin="$top/$build/tmfreq"
wrap="$top/$build/tmfreq-valgrind"
if [ ! -x "$bin" ]; then echo "no executable $bin"; exit 1; fi
printf '#!/bin/sh\nexec valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite "%s" "$@"\n' "$bin" >"$wrap"
chmod +x "$wrap"
cd "$top" || exit 1
RUN_UNITS=0 RUN_CLI="tests/cli/bad_cases.sh tests/cli/commands.sh tests/cli/critical.sh" RUN_BIN="$wrap" \
    exec sh tests/run.sh "$build"
