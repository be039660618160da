# `compare` over the full sweep of every bundled linkage: the finite element
# model (8 consistent-mass elements per link) agrees with the transfer matrix
# method at every angle and mode.  Bound: consistent-mass frequencies lie
# above the exact ones (rel_diff >= 0, to rounding), and at 8 elements the
# discretisation error of these cases' first modes is below 2e-3 (measured
# 1.3e-3 at worst, mode 5 of the four-bar and slider-crank; a pinned-pinned
# beam's 3rd mode at 8 elements is 1.3e-3: the elements, not the engine).
. "$(dirname "$0")/lib.sh"
for c in fourbar slider_crank fourbar_arm watt_sixbar stephenson_sixbar nongrashof_fourbar; do
    run "$TMFREQ" compare cases/$c.csv --elements 8
    nang=$(awk -F, '$1 == "sweep" { printf "%d", ($3 - $2) / $4 + 1 }' cases/$c.csv)
    nm=$(awk -F, '$1 == "modes" { printf "%d", $2 }' cases/$c.csv)
    rows=$(($(wc -l < "$out") - 1))
    verdict=$(awk -F, 'NR > 1 { if ($5 < -1e-12 || $5 > 2e-3) bad++; if ($5 > w) w = $5 }
                       END { printf "%d %.3g", bad, w }' "$out")
    nbad=${verdict% *}; worst=${verdict#* }
    if [ "$rc" -eq 0 ] && [ "$rows" -eq $((nang * nm)) ] && [ "$nbad" -eq 0 ]; then
        ok "compare $c: $nang angles x $nm modes agree (worst rel_diff $worst)"
    else
        bad "compare $c" "rc $rc, rows $rows (want $((nang * nm))), $nbad out of bounds (worst $worst)"
    fi
done
# A graded mesh (a 1 mm crank meshed like its 1 m rod: the crank's element
# eigenvalues 1e12 times the rod's) keeps its lowest modes: every finite
# element value lies above the transfer matrix one (consistent mass
# converges from above), nothing is flagged, the first within 1e-7.
run "$TMFREQ" compare cases/extreme/tiny_crank.csv --elements 32 --modes 12
neg=$(awk -F, 'NR > 1 && $5 < 0' "$out" | wc -l)
first=$(awk -F, 'NR == 2 { print ($5 < 1e-7) }' "$out")
if [ "$rc" -eq 0 ] && ! grep -q "below tmm\|roundoff" "$err" && [ "$neg" -eq 0 ] && [ "$first" = 1 ]; then
    ok "compare: a graded mesh converges from above, no roundoff (1 mm crank, 1 m rod, 32 elements)"
else
    bad "compare graded mesh" "rc $rc, $neg below tmm, first within 1e-7: $first: $(head -c 300 "$err")"
fi
run "$TMFREQ" compare cases/fourbar.csv --elements 8
if [ "$rc" -eq 0 ] && ! grep -q "below tmm" "$err"; then
    ok "compare: no warning on a sound mesh"
else
    bad "compare no warning" "rc $rc"
fi
# --method fem alone cannot compare, but it knows its own roundoff level
# (eps |v|^T |K| |v| against each mode's eigenvalue) and warns when it is
# not small: a 3 m wire of 1 mm square section cut into 2048 elements
# (each 1.5 mm long, its axial stiffness 1e14 times the mode's).
run "$TMFREQ" freq cases/extreme/slender_cantilever.csv --method fem --elements 2048 --modes 1
if [ "$rc" -eq 0 ] && grep -q "warning: .*fem: the eigensolver's roundoff" "$err"; then
    ok "fem warns about its roundoff on a mesh too fine"
else
    bad "fem roundoff warning" "rc $rc: $(head -c 300 "$err")"
fi
run "$TMFREQ" freq cases/fourbar.csv --method fem --elements 32
if [ "$rc" -eq 0 ] && ! grep -q "roundoff" "$err"; then
    ok "fem: no roundoff warning on a sound mesh"
else
    bad "fem no roundoff warning" "rc $rc"
fi
summary
