#!/bin/sh
# Runs the libFuzzer target (make fuzz) for FUZZ_TIME seconds (default 60)
# on one core, from the corpus in build-fuzz/corpus, seeded with every case
# of cases/ and tests/bad/ (copied at each run, not kept in git).  Limits per
# input: FUZZ_TIMEOUT seconds (default 10) and FUZZ_RSS megabytes (default
# 2048).  Findings (crash-*, timeout-*, oom-*, leak-*) go to
# build-fuzz/artifacts/; once fixed, copy them to tests/fuzz/regress/, which
# make test replays (tests/cli/fuzz_regress.sh).  Extra libFuzzer flags:
# FUZZ_FLAGS (e.g. -seed=1, or -fork=1 -ignore_timeouts=1 -ignore_ooms=1 to
# go on after a finding, as make fuzz-ci does).  TF_FUZZ_STRICT=1 also
# stops at exit status 4 and at output on stdout after a case error.
# Exit status: libFuzzer's (0: nothing found).
# Usage: sh tests/fuzz/run.sh BUILD/fuzz_case
set -u
bin=${1:-build-fuzz/fuzz_case}
top=$(cd "$(dirname "$0")/../.." && pwd) || exit 1
case "$bin" in /*) ;; *) bin=$PWD/$bin ;; esac
cd "$top" || exit 1
dir=$(dirname "$bin")
mkdir -p "$dir/corpus" "$dir/seed" "$dir/artifacts" || exit 1
cp cases/*.csv cases/extreme/*.csv tests/bad/*.csv "$dir/seed/" || exit 1
# the regression inputs, but not those of a known limitation (XFAIL)
for f in tests/fuzz/regress/*.csv; do
    [ -f "$f" ] || continue
    grep -q "^$(basename "$f") " tests/fuzz/regress/XFAIL 2>/dev/null || cp "$f" "$dir/seed/"
done
# a request too large for the allocator returns NULL, as in the plain
# build (the program's out-of-memory path, exit 4), instead of an ASan report
export ASAN_OPTIONS="allocator_may_return_null=1:${ASAN_OPTIONS:-}"
# shellcheck disable=SC2086
exec "$bin" -max_total_time="${FUZZ_TIME:-60}" -timeout="${FUZZ_TIMEOUT:-10}" \
    -rss_limit_mb="${FUZZ_RSS:-2048}" -max_len=4096 -dict=tests/fuzz/case.dict \
    -artifact_prefix="$dir/artifacts/" -print_final_stats=1 -close_fd_mask=1 \
    ${FUZZ_FLAGS:-} "$dir/corpus" "$dir/seed"
