#!/bin/sh
# Kernels include no stdio and never exit; only case.c includes
# csv.h; only linalg.c includes lapacke.h.
set -u
cd "$(dirname "$0")/.."
bad=0
for f in src/beam.c src/tmm.c src/roots.c src/fem.c src/linalg.c src/config.c src/kinematics.c src/motion.c src/preload.c src/speed.c src/rigid.c src/solver.c src/energy.c; do
    [ -f "$f" ] || continue
    if grep -nE '#include <stdio.h>|\b(printf|fprintf|puts|exit|abort)\s*\(' "$f"; then
        echo "lint: $f: a kernel must not print or exit" >&2; bad=1
    fi
done
for f in src/*.c; do
    case "$f" in src/case.c) ;; *) if grep -n '#include <csv.h>' "$f"; then
        echo "lint: $f: only case.c includes csv.h" >&2; bad=1; fi ;; esac
    case "$f" in src/linalg.c) ;; *) if grep -n '#include <lapacke.h>' "$f"; then
        echo "lint: $f: only linalg.c includes lapacke.h" >&2; bad=1; fi ;; esac
done
[ "$bad" -eq 0 ] && echo "lint: ok"
exit "$bad"
