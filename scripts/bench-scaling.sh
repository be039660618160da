#!/bin/sh
# Scaling study: CPU time of `tmfreq freq` (6 modes, TMM) on generated
# structures of growing size, the growth exponent between neighbouring sizes
# (log time ratio / log size ratio), and the welded chain's first six
# frequencies against the closed form of the uniform cantilever (the largest
# relative error of the six).  With openseespy installed (pip install
# openseespy; a benchmark peer only) every case is also solved by OpenSees
# in the same run (scripts/opensees-scaling.py: 8 consistent-mass elastic
# beam-columns per link, banded ARPACK): its CPU time (model building and
# eigen solve, median of 3), tmfreq's time over it (empty below 0.02 s, near GNU
# time's 10 ms resolution), and the largest
# relative difference of the six frequencies (the elements' discretisation
# error: OpenSees above the exact values).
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
ops=0
python3 -c 'import openseespy.opensees' >/dev/null 2>&1 && ops=1
[ $ops = 1 ] || echo "bench-scaling: openseespy not installed (pip install openseespy): no OpenSees columns" >&2
echo "family,n,links,median_s,exponent,f1_hz,max_rel_err_6_modes,opensees_s,ratio,max_rel_diff_opensees"
# closed forms of the 12 m chain's f1 .. f6: lambda_i of 1 + cos cosh = 0
fs=$(awk 'BEGIN { split("1.8751040687119611664 4.6940911329741745764 7.8547574382376125649 " \
                        "10.995540734875466991 14.137168391046470581 17.278759532088236334", l, " ")
                 EI = 2.06e11 * 8.33e-7; m = 7800 * 1e-3
                 for (i = 1; i <= 6; i++) printf "%.17g ", l[i] * l[i] / (2 * 3.14159265358979324 * 144) * sqrt(EI / m) }')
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
        [ "$fam" = chain ] && err=$(awk -F, -v fs="$fs" 'BEGIN { split(fs, f, " ") }
            NR >= 2 && NR <= 7 { d = ($2 - f[NR - 1]) / f[NR - 1]; if (d < 0) d = -d; if (d > w) w = d }
            END { printf "%.2g", w }' "$out/res")
        os=""; ratio=""; od=""
        if [ $ops = 1 ]; then
            ot=""
            for r in 1 2 3; do
                timeout 300 python3 scripts/opensees-scaling.py "$c" > "$out/ops" 2>/dev/null || { ot="$ot 999"; break; }
                ot="$ot $(cut -d, -f1 "$out/ops")"
            done
            os=$(printf '%s\n' $ot | sort -g | awk '{ v[NR] = $1 } END { print v[int((NR + 1) / 2)] }')
            ratio=$(awk -v a="$t" -v b="$os" 'BEGIN { if (a >= 0.02 && b > 0 && a != 999 && b != 999) printf "%.2f", a / b }')
            od=$(awk -F, -v ofs="$(cut -d, -f2- "$out/ops" | tr ',' ' ')" 'BEGIN { split(ofs, f, " ") }
                NR >= 2 && NR <= 7 && f[NR - 1] != "" { d = (f[NR - 1] - $2) / $2; if (d < 0) d = -d; if (d > w) w = d }
                END { if (w != "") printf "%.2g", w }' "$out/res")
        fi
        echo "$fam,$n,$links,$t,$e,$fr,$err,$os,$ratio,$od"
        prev_n=$links; prev_t=$t
        if [ "$t" = 999 ]; then break; fi
    done
done
