# Parallel sweeps: the output does not depend on the number of threads
# (the sweep is cut into fixed chunks of angles, each continuing its roots
# from its own first angle, whatever thread runs it).
. tests/cli/lib.sh
for c in fourbar slider_crank watt_sixbar; do
    run "$TMFREQ" sweep cases/$c.csv --from 0 --to 360 --step 3 --threads 1
    cp "$out" "$tmpd/serial"
    r1=$rc
    run "$TMFREQ" sweep cases/$c.csv --from 0 --to 360 --step 3 --threads 2
    if [ "$r1" -eq 0 ] && [ "$rc" -eq 0 ] && cmp -s "$out" "$tmpd/serial"; then
        ok "sweep $c: --threads 2 output byte-identical to --threads 1"
    else
        bad "sweep $c" "threaded output differs from serial (rc $r1/$rc)"
    fi
    run "$TMFREQ" sweep cases/$c.csv --from 0 --to 360 --step 3 --threads 3
    if [ "$rc" -eq 0 ] && cmp -s "$out" "$tmpd/serial"; then
        ok "sweep $c: --threads 3 output byte-identical to --threads 1"
    else
        bad "sweep $c threads 3" "differs"
    fi
done
run "$TMFREQ" compare cases/fourbar.csv --from 0 --to 90 --step 10 --threads 1
cp "$out" "$tmpd/serial"
run "$TMFREQ" compare cases/fourbar.csv --from 0 --to 90 --step 10 --threads 2
if [ "$rc" -eq 0 ] && cmp -s "$out" "$tmpd/serial"; then ok "compare: threaded = serial"; else bad "compare" "threaded differs"; fi
# more angles than one block (256) and a step that does not divide the range
run "$TMFREQ" sweep cases/fourbar.csv --from 0 --to 359 --step 0.7 --threads 1 --modes 3
cp "$out" "$tmpd/serial"
n1=$(wc -l < "$out")
run "$TMFREQ" sweep cases/fourbar.csv --from 0 --to 359 --step 0.7 --threads 2 --modes 3
if [ "$rc" -eq 0 ] && cmp -s "$out" "$tmpd/serial" && [ "$n1" -eq 515 ]; then
    ok "sweep over several blocks: threaded = serial, 514 angles + header"
else
    bad "blocks" "rows $n1, or threaded differs"
fi
run "$TMFREQ" sweep cases/fourbar.csv --threads 0
if [ "$rc" -eq 1 ] && [ ! -s "$out" ]; then ok "--threads 0 is a usage error"; else bad "--threads 0" "rc $rc"; fi
summary
