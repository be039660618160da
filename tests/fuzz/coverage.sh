#!/bin/sh
# Line and branch coverage of the fuzz corpus (make fuzz-coverage): builds
# the target with clang's source-based coverage (no sanitizers) in
# build-fuzzcov, runs every input of build-fuzz/corpus and build-fuzz/seed
# once (15 s each at most; those that do not finish add nothing) and writes
# llvm-cov's report of src/ to build-fuzzcov/report.txt (printed: the totals).
set -eu
top=$(cd "$(dirname "$0")/../.." && pwd)
cd "$top"
out=build-fuzzcov
rm -rf "$out/prof"
mkdir -p "$out/obj" "$out/prof"
flags="-std=c11 -D_POSIX_C_SOURCE=200809L -O1 -g -Iinclude -Isrc -fprofile-instr-generate -fcoverage-mapping
 -fsanitize=fuzzer-no-link -Wno-unknown-pragmas $(pkg-config --cflags gsl lapacke)"
for s in src/*.c; do
    [ "$s" = src/main.c ] && continue
    # shellcheck disable=SC2086
    clang $flags -c "$s" -o "$out/obj/$(basename "$s" .c).o"
done
# shellcheck disable=SC2086
clang $flags -fsanitize=fuzzer tests/fuzz/fuzz_case.c "$out"/obj/*.o -o "$out/fuzz_cov" \
    $(pkg-config --libs gsl lapacke) -llapack -lblas -lcsv -lm
n=0
for f in build-fuzz/corpus/* build-fuzz/seed/*; do
    [ -f "$f" ] || continue
    n=$((n + 1))
    LLVM_PROFILE_FILE="$out/prof/p$n.profraw" timeout 15 "$out/fuzz_cov" -runs=1 "$f" >/dev/null 2>&1 ||
        echo "not finished: $f"
done
llvm-profdata merge -sparse "$out"/prof/*.profraw -o "$out/all.profdata"
llvm-cov report "$out/fuzz_cov" -instr-profile="$out/all.profdata" src/*.c >"$out/report.txt"
echo "$n inputs; $out/report.txt:"
tail -n 1 "$out/report.txt"
