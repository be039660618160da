# The sparse joint system (MUMPS, beyond 100 unknowns of the condensed
# transfer matrix system) in threaded sweeps: 60 in-plane modes of the
# aluminium four-bar put 108 unknowns in it at the highest frequencies; the
# output with 2 and 3 threads is byte-identical to the serial one (MUMPS is
# called one thread at a time: its sequential build crashed when two
# threads factored at once: in about one full threaded sweep in three).
. "$(dirname "$0")/lib.sh"
c=cases/aluminium_fourbar.csv
run "$TMFREQ" sweep $c --plane in --modes 60 --threads 1
cp "$out" "$tmpd/serial"
r1=$rc
for t in 2 2 2 3; do
    run "$TMFREQ" sweep $c --plane in --modes 60 --threads $t
    if [ "$r1" -eq 0 ] && [ "$rc" -eq 0 ] && cmp -s "$out" "$tmpd/serial"; then
        ok "sparse sweep: --threads $t output byte-identical to --threads 1"
    else
        bad "sparse sweep --threads $t" "exit $r1/$rc, or the output differs from the serial one"
    fi
done
summary
