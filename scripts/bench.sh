#!/bin/sh
# Benchmarks (make bench).  Usage: sh scripts/bench.sh BUILD_DIR
# Prints, for the bundled linkages, the CPU time per configuration of a
# 360-angle crank sweep (continuation from angle to angle, as `tmfreq sweep`
# does), median of repeated runs, and the frequency-function evaluations per
# configuration (the product's own sweep object: positions, restarts every
# 16 angles), then the cost of the running-speed preload against the frozen
# model in the same run, the error-against-time report and the scaling study
# (scripts/bench-scaling.sh).
set -eu
build=${1:-build}
b=$build/bench/bench_sweep
echo "machine: $(uname -m), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | sed 's/.*: //')"
echo "case,method,modes,tol,elements,angles,repeat,median_sweep_s,median_per_config_us,evals_per_config"
for c in fourbar slider_crank fourbar_arm watt_sixbar stephenson_sixbar; do
    "$b" "cases/$c.csv" --method tmm --modes 6 --tol 1e-10 --angles 360 --repeat 7
done
# The running-speed preload: a preloaded configuration against a frozen one
# in the same sweep (the same angles, modes and tolerance), measured in
# alternation so that the machine's drift cancels in the ratio.
echo
echo "preload cost: case,rpm,median_per_config_us frozen,preloaded,ratio"
for c in "aluminium_fourbar 300" "fourbar 3000" "slider_crank 3000" "watt_sixbar 3000"; do
    set -- $c
    f=""; p=""
    for r in 1 2 3; do
        f="$f $("$b" "cases/$1.csv" --modes 4 --angles 360 --repeat 5 --rpm 0 | cut -d, -f9)"
        p="$p $("$b" "cases/$1.csv" --modes 4 --angles 360 --repeat 5 --rpm "$2" | cut -d, -f9)"
    done
    fm=$(printf '%s\n' $f | sort -g | sed -n 2p); pm=$(printf '%s\n' $p | sort -g | sed -n 2p)
    echo "preload cost: $1,$2,$fm,$pm,$(awk -v a="$pm" -v b="$fm" 'BEGIN { printf "%.2f", a / b }')"
done
# the error-against-time report (TMM tolerances, FEM meshes, memory, profile):
# bench-out/ and the tables of docs/performance.md
sh scripts/bench-report.sh "$build"
# how the cost grows with the structure (generated ladders, chains, grids;
# against OpenSeesPy in the same run when it is installed): docs/performance.md
echo
sh scripts/bench-scaling.sh "$build"
