#!/bin/sh
# Scaling study: CPU time of `tmfreq freq` (6 modes, TMM) on generated
# structures of growing size, the growth exponent between neighbouring sizes
# (log time ratio / log size ratio), and the welded chain's first frequency
# against the closed form of the uniform cantilever.
#   sh scripts/bench-scaling.sh [BUILD_DIR] [OUTDIR]
# CPU time (user + system, GNU time), median of 3 runs per case; a run over
# 120 s is stopped and reported as 999.
set -eu
build=${1:-build}
out=${2:-bench-out/scaling}
bin=$build/tmfreq
[ -x /usr/bin/time ] || { echo "bench-scaling: needs GNU time (Debian package time)" >&2; exit 1; }
python3 scripts/gen-scaling.py "$out"
echo "machine: $(uname -m), $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo 2>/dev/null | sed 's/.*: //')"
echo "family,n,links,median_s,exponent,f1_hz,f1_rel_err"
# closed form of the 12 m chain's f1 (lambda_1 = 1.87510406871196...)
f1=$(awk 'BEGIN { l = 1.8751040687119611664; EI = 2.06e11 * 8.33e-7; m = 7800 * 1e-3
                 printf "%.17g", l * l / (2 * 3.14159265358979324 * 144) * sqrt(EI / m) }')
for fam in ladder chain grid; do
    prev_n=""; prev_t=""
    for c in $(ls "$out"/${fam}_*.csv | sort -t_ -k2 -n); do
        n=${c##*_}; n=${n%.csv}
        links=$(grep -c '^link' "$c")
        ts=""
        for r in 1 2 3; do
            if ! timeout 120 /usr/bin/time -f '%U %S' -o "$out/time" "$bin" freq "$c" > "$out/res" 2>/dev/null; then
                ts="$ts 999"; break
            fi
            ts="$ts $(awk '{ printf "%.3f", $1 + $2 }' "$out/time")"
        done
        t=$(printf '%s\n' $ts | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
        e=""
        if [ -n "$prev_t" ]; then
            e=$(awk -v t1="$prev_t" -v t2="$t" -v n1="$prev_n" -v n2="$links" \
                'BEGIN { if (t1 > 0.02) printf "%.2f", log(t2 / t1) / log(n2 / n1) }')
        fi
        fr=$(awk -F, 'NR == 2 { print $2 }' "$out/res")
        err=""
        [ "$fam" = chain ] && err=$(awk -v a="$fr" -v b="$f1" 'BEGIN { d = (a - b) / b; if (d < 0) d = -d; printf "%.2g", d }')
        echo "$fam,$n,$links,$t,$e,$fr,$err"
        prev_n=$links; prev_t=$t
        [ "$t" = 999 ] && break
    done
done
