# Helpers for command-line tests.  Source it; call `check NAME CMD...` style
# functions; finish with `summary`.  $TMFREQ is the binary.
: "${TMFREQ:=build/tmfreq}"
npass=0; nfail=0
tmpd=$(mktemp -d); trap 'rm -rf "$tmpd"' EXIT
ok()   { npass=$((npass + 1)); echo "ok $1"; }
bad()  { nfail=$((nfail + 1)); echo "FAIL $1: $2"; }
# run CMD...: sets $rc, $out (stdout file), $err (stderr file)
run() { out=$tmpd/out; err=$tmpd/err; "$@" >"$out" 2>"$err" </dev/null; rc=$?; }
summary() { echo "cli: $npass passed, $nfail failed"; [ "$nfail" -eq 0 ]; }
