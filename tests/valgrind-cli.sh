#!/bin/sh
# The command-line tests that exercise input handling and every command,
# with the binary run under valgrind (memcheck: invalid accesses, uses of
# uninitialised values, definite leaks).  Not part of `make test`; run by
# `make valgrind-cli` (every run under valgrind, about 7 minutes) and
# `make valgrind-cli-quick` (VALGRIND_EVERY=8: the first run of each command
# and every 8th run under valgrind, the others without; about a minute, in
# CI).  Every check of the scripts runs in both.
# Usage: [VALGRIND_EVERY=N] sh tests/valgrind-cli.sh BUILD
# Left out: extreme.sh, kinematics.sh and parallel.sh check digits that need
# x87 long double arithmetic, which valgrind carries out in double precision.
build=${1:-build}
top=$(cd "$(dirname "$0")/.." && pwd)
bin="$top/$build/tmfreq"
wrap="$top/$build/tmfreq-valgrind"
every=${VALGRIND_EVERY:-1}
if [ ! -x "$bin" ]; then echo "no executable $bin"; exit 1; fi
case "$every" in ''|*[!0-9]*|0) echo "VALGRIND_EVERY must be a positive integer"; exit 1 ;; esac
state=$(mktemp -d) || exit 1
trap 'rm -rf "$state"' EXIT
vg="valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite"
if [ "$every" -eq 1 ]; then
    printf '#!/bin/sh\nexec %s "%s" "$@"\n' "$vg" "$bin" >"$wrap"
else
    # the run count in $state/n; $state/seen-CMD once a command has run under valgrind
    cat >"$wrap" <<WRAP
#!/bin/sh
n=\$((\$(cat "$state/n" 2>/dev/null || echo 0) + 1)); echo \$n >"$state/n"
cmd=\$(printf '%s' "\${1:-none}" | tr -cd 'a-z-' | head -c 40)
if [ \$((n % $every)) -eq 1 ] || [ ! -e "$state/seen-\$cmd" ]; then
    : >"$state/seen-\$cmd"; : >>"$state/valgrind"; echo >>"$state/valgrind"
    exec $vg "$bin" "\$@"
fi
exec "$bin" "\$@"
WRAP
fi
chmod +x "$wrap"
cd "$top" || exit 1
# runs compared with each other may be one under valgrind, one not: numbers
# then within 1e-12 (tests/cli/lib.sh, same_output)
mixed=0
[ "$every" -ne 1 ] && mixed=1
TF_MIXED_RUNS=$mixed RUN_UNITS=0 RUN_CLI="tests/cli/bad_cases.sh tests/cli/commands.sh tests/cli/critical.sh" RUN_BIN="$wrap" \
    sh tests/run.sh "$build"
rc=$?
if [ "$every" -ne 1 ]; then
    echo "valgrind-cli: $(wc -l <"$state/valgrind") of $(cat "$state/n") runs under valgrind (VALGRIND_EVERY=$every)"
fi
exit $rc
