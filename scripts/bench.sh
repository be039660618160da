#!/bin/sh
# Benchmarks (make bench).  Usage: sh scripts/bench.sh BUILD_DIR
# Prints, for the bundled linkages, the CPU time per configuration of a
# 360-angle crank sweep (continuation from angle to angle, as `tmfreq sweep`
# does), median of repeated runs, and the frequency-function evaluations per
# configuration.  Kinematics are solved outside the timed loop.
set -eu
build=${1:-build}
b=$build/bench/bench_sweep
echo "machine: $(uname -m), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | sed 's/.*: //')"
echo "case,method,modes,tol,elements,angles,repeat,median_sweep_s,median_per_config_us,evals_per_config"
for c in fourbar slider_crank fourbar_arm watt_sixbar stephenson_sixbar; do
    "$b" "cases/$c.csv" --method tmm --modes 6 --tol 1e-10 --angles 360 --repeat 7
done
# the error-against-time report (TMM tolerances, FEM meshes, memory, profile):
# bench-out/ and the tables of docs/performance.md
sh scripts/bench-report.sh "$build"
