#!/bin/sh
# The main job on a bundled case: check it, sweep it over its crank cycle,
# draw its lowest mode shape where that mode is softest, find its critical
# speeds, and plot all three (out/NAME-sweep.png, out/NAME-shape1.png,
# out/NAME-campbell.png, beside the CSV files they are drawn from).  A case
# with a running speed (a `speed` record) also gets its buckling speed over
# the cycle (out/NAME-buckling.csv) and f1's band over the cycle against the
# crank speed up to that buckling speed (out/NAME-speed.png, plot-speed.sh;
# docs/speed.md).  The sweep, the mode shape, the critical speeds and the
# Campbell diagram are those of the in-plane problem (--plane in: the modes
# that `shape`, `critical` and the preload work on); a case whose sections
# carry out-of-plane data also gets its out-of-plane sweep, out/NAME-sweep-out.csv
# and .png (a merged sweep's columns would jump between the planes where an
# in-plane and an out-of-plane frequency cross).
#   sh scripts/demo.sh [BIN]          the four-bar, cases/fourbar.csv, then the
#                                     running-speed plot and the Campbell
#                                     diagram of the aluminium four-bar,
#                                     cases/aluminium_fourbar.csv
#   sh scripts/demo.sh --all [BIN]    every bundled case in cases/*.csv: the
#                                     linkages (a drive) get all three plots,
#                                     the structures their mode shape, the
#                                     cases with a speed the speed plot
#   sh scripts/demo.sh --readme [BIN] regenerates docs/fourbar-sweep.png, the
#                                     README's picture (or $README_PNG)
# BIN defaults to build/tmfreq.  The Campbell diagram's speed range is chosen
# from the case: 1.25 times the speed at which the running speed itself meets
# the highest frequency of mode 1 in the frozen model, rounded, at most twice
# the lowest buckling speed (plot-campbell.sh --auto-rpm --case), and
# `tmfreq critical` is asked for the same range, 4 harmonics, every 10 deg.  The diagram
# sweeps the case at about 20 speeds up to just below its buckling speed,
# each with its own inertia preload (every 2 deg; out/NAME-campbell.csv).
set -eu
all=0; readme=0
case ${1:-} in
    --all) all=1; shift ;;
    --readme) readme=1; shift ;;
    -*) echo "usage: sh scripts/demo.sh [--all | --readme] [BIN]" >&2; exit 1 ;;
esac
bin=${1:-build/tmfreq}
here=$(dirname "$0")
plots=1
if ! command -v gnuplot >/dev/null 2>&1; then
    echo "gnuplot not found: no plots (sh scripts/install-deps.sh installs it)" >&2
    plots=0
    [ "$readme" = 1 ] && exit 1
fi

if [ "$readme" = 1 ]; then
    tmp=$(mktemp); trap 'rm -f "$tmp"' EXIT
    png=${README_PNG:-docs/fourbar-sweep.png}
    "$bin" sweep cases/fourbar.csv --plane in > "$tmp"
    sh "$here/plot-sweep.sh" "$tmp" "$png" \
        "Four-bar linkage (cases/fourbar.csv): in-plane natural frequencies over the crank cycle"
    echo "$png ($(wc -c < "$png") bytes)"
    exit
fi

# title CASE: the case's title record, else its file name
title() {
    t=$(sed -n 's/^[ \t]*title[ \t]*,[ \t]*//p' "$1" | head -n 1 | sed 's/"//g; s/[ \t\r]*$//')
    printf '%s\n' "${t:-$(basename "$1" .csv)}"
}

# shape CASE OUT [ARGS]: mode shape 1 into OUT.csv, its stderr into OUT.log;
# when the transfer matrix shape fails, says so and takes the finite element
# eigenvector (32 elements per link); sets $how to what was drawn
shape() {
    sc=$1; so=$2; shift 2
    how=
    if "$bin" shape "$sc" --mode 1 "$@" > "$so.csv" 2> "$so.log"; then return; fi
    cat "$so.log" >&2
    echo "demo: $sc: falling back to the finite element mode shape (--method fem --elements 32)" >&2
    "$bin" shape "$sc" --mode 1 "$@" --method fem --elements 32 > "$so.csv" 2> "$so.log"
    how=" (finite element shape, 32 elements per link)"
}

# campbell CASE RPM_MAX TITLE: the Campbell diagram, out/NAME-campbell.png
# (its band table out/NAME-campbell.csv); the demo goes on without it
campbell() {
    TMFREQ=$bin sh "$here/plot-campbell.sh" --case "$1" "out/$(basename "$1" .csv)-campbell.png" \
        --rpm-max "$2" --harmonics 4 --step 2 --title "$3: Campbell diagram" ||
        echo "demo: $1: no Campbell diagram (above)" >&2
}

# demo CASE VERBOSE: the outputs of one case under out/
demo() {
    c=$1; v=$2; name=$(basename "$c" .csv); o=out/$name; t=$(title "$c")
    if [ "$v" = 1 ]; then "$bin" check "$c"; echo; fi
    if grep -q '^[ \t]*drive[ \t]*,' "$c"; then
        [ "$v" = 1 ] && echo "sweeping $c over its crank cycle ..."
        "$bin" sweep "$c" --plane in > "$o-sweep.csv"
        if [ "$v" = 1 ]; then
            head -n 4 "$o-sweep.csv"
            echo "... ($(($(wc -l < "$o-sweep.csv") - 1)) angles) -> $o-sweep.csv"
        fi
        # out of the plane, when every section has the data (at --rpm 0:
        # the out-of-plane problem carries no preload)
        rm -f "$o-sweep-out.csv" "$o-sweep-out.png"
        if "$bin" sweep "$c" --plane out --rpm 0 > "$o-sweep-out.csv" 2> /dev/null; then
            if [ "$v" = 1 ]; then
                echo "out of the plane ($c --plane out, frozen):"
                head -n 4 "$o-sweep-out.csv"
                echo "... -> $o-sweep-out.csv"
                awk -F, 'NR == FNR { if (FNR > 1 && (a == "" || $2 + 0 < a)) a = $2 + 0; next }
                    FNR > 1 && (b == "" || $2 + 0 < b) { b = $2 + 0 }
                    END { printf "lowest out-of-plane / lowest in-plane frequency over the cycle: %.3g\n", b / a }' \
                    "$o-sweep.csv" "$o-sweep-out.csv"
            fi
        else
            rm -f "$o-sweep-out.csv"
        fi
        # mode 1 where it is lowest over the sweep
        angle=$(awk -F, 'NR > 1 && $2 != "" && (m == "" || $2 + 0 < m) { m = $2 + 0; a = $1 } END { print a }' "$o-sweep.csv")
        shape "$c" "$o-shape1" --angle "$angle" --plane in
        rpm=$(TMFREQ=$bin sh "$here/plot-campbell.sh" --auto-rpm --case "$c") ||
            rpm=$(sh "$here/plot-campbell.sh" --auto-rpm "$o-sweep.csv")
        # a command that fails says why on stderr; the demo goes on without it
        "$bin" critical "$c" --rpm "0:$rpm" --harmonics 4 --step 10 --plane in > "$o-critical.csv" ||
            echo "demo: $c: no critical speed bands (above)" >&2
        if [ "$v" = 1 ]; then
            echo "in-plane mode 1 is lowest at crank angle $angle deg: its shape -> $o-shape1.csv"
            echo "critical speed bands (rev/min, 0 to $rpm) -> $o-critical.csv:"
            cat "$o-critical.csv"
        fi
        if [ "$plots" = 1 ]; then
            sh "$here/plot-sweep.sh" "$o-sweep.csv" "$o-sweep.png" "$t: in-plane natural frequencies over the crank cycle"
            if [ -f "$o-sweep-out.csv" ]; then
                sh "$here/plot-sweep.sh" "$o-sweep-out.csv" "$o-sweep-out.png" \
                    "$t: out-of-plane natural frequencies over the crank cycle"
                echo "plot -> $o-sweep-out.png"
            fi
            sh "$here/plot-shape.sh" --case "$c" --log "$o-shape1.log" --angle "$angle" \
                "$o-shape1.csv" "$o-shape1.png" "$t$how"
            campbell "$c" "$rpm" "$t"
            echo "plots -> $o-sweep.png $o-shape1.png $o-campbell.png"
        fi
    else
        shape "$c" "$o-shape1"
        if [ "$plots" = 1 ]; then
            sh "$here/plot-shape.sh" --case "$c" --log "$o-shape1.log" \
                "$o-shape1.csv" "$o-shape1.png" "$t (a structure)$how"
            echo "plot -> $o-shape1.png"
        fi
    fi
}

# speed CASE VERBOSE: the buckling speed over the cycle and f1 against the
# crank speed, under out/
speed() {
    c=$1; v=$2; name=$(basename "$c" .csv); o=out/$name
    t=$(title "$c" | sed 's/ at [0-9.]* rpm$//')   # the plot spans the speeds
    [ "$v" = 1 ] && echo && echo "running speed: $c, buckling speed over the cycle ..."
    "$bin" buckling "$c" > "$o-buckling.csv" 2> "$o-buckling.log" || { cat "$o-buckling.log" >&2; return 1; }
    if [ "$v" = 1 ]; then
        cat "$o-buckling.log"
        echo "buckling speed per crank angle -> $o-buckling.csv"
    fi
    if [ "$plots" = 1 ]; then
        TMFREQ=$bin sh "$here/plot-speed.sh" "$c" "$o-speed.png" "$t: f1 over the crank cycle against crank speed"
        echo "plot -> $o-speed.png (its table: $o-speed.csv)"
    fi
}

mkdir -p out
if [ "$all" = 1 ]; then
    for c in cases/*.csv; do
        demo "$c" 0
        if grep -q '^[ \t]*speed[ \t]*,' "$c"; then speed "$c" 0; fi
    done
else
    demo cases/fourbar.csv 1
    speed cases/aluminium_fourbar.csv 1
    if [ "$plots" = 1 ]; then
        c=cases/aluminium_fourbar.csv
        campbell "$c" "$(TMFREQ=$bin sh "$here/plot-campbell.sh" --auto-rpm --case "$c")" \
            "$(title "$c" | sed 's/ at [0-9.]* rpm$//')"
        echo "plot -> out/aluminium_fourbar-campbell.png (its table: out/aluminium_fourbar-campbell.csv)"
    fi
fi
