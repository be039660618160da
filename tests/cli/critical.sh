# `critical` and `shape` as a user runs them.
. "$(dirname "$0")/lib.sh"
# The frozen bands are the frequency ranges over the cycle times 60/k,
# clipped to the asked speeds; the extremes are refined between the sampled
# angles, so each band contains the 5-degree sweep's range (within 1 %) and
# the 0.05-degree sweep's, and exceeds the latter by less than 1e-5 (what
# 0.05-degree sampling misses at a sharp veering).
# In plane (--plane in): the bands of the in-plane modes against in-plane sweeps.
run "$TMFREQ" sweep cases/fourbar.csv --plane in
cp "$out" "$tmpd/sweep"
run "$TMFREQ" sweep cases/fourbar.csv --from 0 --to 360 --step 0.05 --plane in
cp "$out" "$tmpd/fine"
run "$TMFREQ" critical cases/fourbar.csv --rpm 0:1000000 --harmonics 3 --frozen --plane in
cp "$out" "$tmpd/crit"
if [ "$rc" -eq 0 ] && [ "$(head -n 1 "$tmpd/crit")" = "mode,harmonic,rpm_low,rpm_high" ]; then
    ok "critical: header"
else
    bad "critical header" "rc $rc"
fi
bands_vs() { # $1 sweep file, $2 mode: contain (the band contains the sweep's) or near (1e-6)
awk -F, -v how="$2" 'FNR == 1 { next }
    FILENAME == ARGV[1] { for (i = 2; i <= NF; i++) { j = i - 1
        if (!(j in lo) || $i < lo[j]) lo[j] = $i; if (!(j in hi) || $i > hi[j]) hi[j] = $i }; nm = NF - 1; next }
    { n++; m = $1; k = $2
      el = 60 * lo[m] / k; eh = 60 * hi[m] / k
      if (how == "contain" && ($3 > el * (1 + 1e-12) || $4 < eh * (1 - 1e-12) || el - $3 > 1e-2 * el || $4 - eh > 1e-2 * eh)) badrow++
      if (how == "near" && (el - $3 > 1e-5 * el || $3 - el > 1e-12 * el || $4 - eh > 1e-5 * eh || eh - $4 > 1e-12 * eh)) badrow++ }
    END { printf "%d %d %d", n, badrow, nm }' "$1" "$tmpd/crit"
}
set -- $(bands_vs "$tmpd/sweep" contain)
if [ "$1" -eq $(( $3 * 3 )) ] && [ "$2" -eq 0 ]; then
    ok "critical --frozen: $1 bands contain 60 f_min/k .. 60 f_max/k of the 5-degree sweep"
else
    bad "critical bands" "rows $1 (want $(( $3 * 3 ))), $2 differ from the sweep"
fi
set -- $(bands_vs "$tmpd/fine" near)
if [ "$2" -eq 0 ]; then ok "critical --frozen: refined extremes contain a 0.05-degree sweep's and exceed them by < 1e-5"
else bad "critical refinement" "$2 of $1 bands differ from the fine sweep"; fi
# clipping: a speed window inside mode 1's first-harmonic band
run "$TMFREQ" critical cases/fourbar.csv --rpm 25000:25100 --frozen --plane in
if [ "$rc" -eq 0 ] && [ "$(sed -n 2p "$out")" = "1,1,25000,25100" ] && [ "$(wc -l < "$out")" -eq 2 ]; then
    ok "critical: bands clipped to --rpm"
else
    bad "critical clip" "$(cat "$out")"
fi
# self-consistent: the steel four-bar buckles (19273 rpm) below its frozen
# mode-1 band (24476 rpm); with the preload of each speed the band of mode 1
# starts where 60 min f_1(n) = n, and stops at the buckling speed
run "$TMFREQ" critical cases/fourbar.csv --rpm 100:100000 --plane in
lo=$(awk -F, 'NR == 2 && $1 == 1 && $2 == 1 { print $3 }' "$out"); hi=$(awk -F, 'NR == 2 { print $4 }' "$out")
bk=$(sed -n 's/.*lowest buckling speed, \([0-9.e+]*\) rpm.*/\1/p' "$err")
run "$TMFREQ" sweep cases/fourbar.csv --rpm "$lo" --from 0 --to 360 --step 0.05 --plane in
fmin=$(awk -F, 'NR > 1 { if (m == "" || $2 < m) m = $2 } END { printf "%.15g", m }' "$out")
if [ -n "$lo" ] && close "$hi" "$bk" 1e-8 && close "$(awk -v f="$fmin" 'BEGIN { printf "%.15g", 60 * f }')" "$lo" 1e-6; then
    ok "critical: self-consistent band of mode 1 from 60 min f_1(n) = n ($lo rpm) to the buckling speed ($bk)"
else
    bad "critical self-consistent" "lo $lo hi $hi buckling $bk, 60 fmin $fmin"
fi
# a structure: fixed frequencies, one speed per band
run "$TMFREQ" critical cases/beam_cantilever.csv --rpm 0:100000
if [ "$rc" -eq 0 ] && awk -F, 'NR > 1 && $3 != $4 { exit 1 }' "$out"; then
    ok "critical: a structure's bands are single speeds"
else
    bad "critical structure" "rc $rc"
fi
# critical runs on the sweep object: its output does not depend on --threads
run "$TMFREQ" critical cases/watt_sixbar.csv --rpm 0:1000000 --harmonics 2 --threads 1 --frozen
cp "$out" "$tmpd/c1"
run "$TMFREQ" critical cases/watt_sixbar.csv --rpm 0:1000000 --harmonics 2 --threads 2 --frozen
if [ "$rc" -eq 0 ] && same_output "$out" "$tmpd/c1" && [ "$(wc -l < "$out")" -gt 1 ]; then
    ok "critical: --threads 2 output byte-identical to --threads 1"
else
    bad "critical threads" "rc $rc, or threaded output differs"
fi
run "$TMFREQ" critical cases/fourbar.csv --rpm 100:10
if [ "$rc" -eq 1 ] && [ ! -s "$out" ]; then ok "critical: --rpm FROM >= TO is a usage error"; else bad "rpm order" "rc $rc"; fi
# shape: header, 41 points per link, normalised to a largest displacement of 1
run "$TMFREQ" shape cases/fourbar.csv --mode 2 --angle 30 --plane in
res=$(awk -F, 'NR == 1 { h = $0; next } { n++; m = sqrt($5 * $5 + $6 * $6); if (m > big) big = m }
               END { printf "%s %d %.12f", h, n, big }' "$out")
if [ "$rc" -eq 0 ] && [ "$res" = "link,s,x,y,dx,dy 123 1.000000000000" ] && grep -q "mode 2: 1268.48" "$err"; then
    ok "shape: 3 links x 41 points, max |d| = 1, frequency on stderr"
else
    bad "shape" "rc $rc: $res"
fi
run "$TMFREQ" shape cases/fourbar.csv --mode 2 --angle 30 --method fem --elements 32
if [ "$rc" -eq 0 ] && [ "$(wc -l < "$out")" -eq 124 ]; then ok "shape --method fem"; else bad "shape fem" "rc $rc"; fi
summary
