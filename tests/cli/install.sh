#!/bin/sh
# `make install` into a staging directory does what a C or shell user
# expects, and `make uninstall` takes it all away again:
#   - the files land where they should (binary, plot scripts, library,
#     public headers only, pkg-config file, man pages, docs);
#   - every installed header compiles on its own from the staged include
#     directory (no internal header is needed);
#   - examples/freq.c, built with `pkg-config --cflags --libs tmfreq` against
#     the staged install, prints the same frequencies as `tmfreq freq --plane in`
#     (the in-plane problem, 1e-12);
#   - the man pages render without a warning (groff -ww) and with man -l,
#     and tmfreq(1) names every command and option of `tmfreq --help`;
#   - the installed plot script runs (when gnuplot is there);
#   - `make uninstall` leaves no file behind.
# The install reuses the build under test (the directory of $TMFREQ): it is
# skipped, not rebuilt, when make would have to build anything.
. "$(dirname "$0")/lib.sh"

bdir=$(dirname "$TMFREQ")
bdir=${bdir#"$top"/}          # as the Makefile names it (its .d files)
stage=$tmpd/stage
prefix=/usr/local
# make on its own, not as a part of the make that runs the tests
mk() { MAKEFLAGS= MAKELEVEL= make -s --no-print-directory -C "$top" BUILD="$bdir" PREFIX=$prefix DESTDIR="$stage" "$@"; }

if ! command -v pkg-config >/dev/null 2>&1; then
    skip "install" "no pkg-config"; summary; exit
fi
if [ -n "$(MAKEFLAGS= MAKELEVEL= make -s --no-print-directory -C "$top" -n BUILD="$bdir" "$bdir/tmfreq" "$bdir/libtmfreq.a" 2>&1)" ]; then
    skip "install" "the build in $bdir is not up to date (make would rebuild it)"; summary; exit
fi

if mk install >"$tmpd/log" 2>&1; then ok "make install"; else bad "make install" "$(head -c 300 "$tmpd/log")"; fi
root=$stage$prefix
missing=
for f in bin/tmfreq bin/tmfreq-plot-sweep bin/tmfreq-plot-shape bin/tmfreq-plot-campbell \
         lib/libtmfreq.a lib/pkgconfig/tmfreq.pc share/man/man1/tmfreq.1 share/man/man5/tmfreq-case.5 \
         share/doc/tmfreq/README.md share/doc/tmfreq/case-format.md share/doc/tmfreq/cli.md \
         share/doc/tmfreq/examples/freq.c; do
    [ -f "$root/$f" ] || missing="$missing $f"
done
for h in status model case config kinematics solver sweep shape critical; do
    [ -f "$root/include/tmfreq/$h.h" ] || missing="$missing include/tmfreq/$h.h"
done
if [ -z "$missing" ]; then ok "installed files"; else bad "installed files" "missing:$missing"; fi
[ -x "$root/bin/tmfreq" ] && [ -x "$root/bin/tmfreq-plot-sweep" ] && ok "executables" ||
    bad "executables" "bin/tmfreq or bin/tmfreq-plot-sweep not executable"
if [ -e "$root/include/tmfreq/fem.h" ]; then bad "public headers only" "internal fem.h installed"
else ok "public headers only"; fi

# each header on its own, from the staged include directory only
hdr_bad=
for h in "$root"/include/tmfreq/*.h; do
    printf '#include <tmfreq/%s>\n' "$(basename "$h")" > "$tmpd/h.c"
    cc -std=c11 -Wall -Wextra -pedantic -Werror -I"$root/include" -fsyntax-only "$tmpd/h.c" 2>"$tmpd/h.err" ||
        hdr_bad="$hdr_bad $(basename "$h"): $(head -n 1 "$tmpd/h.err")"
done
if [ -z "$hdr_bad" ]; then ok "headers compile alone"; else bad "headers compile alone" "$hdr_bad"; fi

# pkg-config of the staged tree (the sysroot prefixes its -I and -L)
pc() { PKG_CONFIG_PATH=$root/lib/pkgconfig PKG_CONFIG_SYSROOT_DIR=$stage pkg-config "$@"; }
ver=$("$TMFREQ" --version | sed 's/^tmfreq //')
if [ "$(pc --modversion tmfreq 2>&1)" = "$ver" ]; then ok "pkg-config version"
else bad "pkg-config version" "$(pc --modversion tmfreq 2>&1), binary $ver"; fi
# a sanitized build needs its runtime at link time
san=
if nm "$root/lib/libtmfreq.a" 2>/dev/null | grep -q __asan; then san=-fsanitize=address,undefined; fi
if cc -std=c11 -Wall -Wextra -pedantic -Werror -o "$tmpd/freq" examples/freq.c $san \
        $(pc --cflags --libs tmfreq) 2>"$tmpd/cc.err"; then
    ok "example builds with pkg-config"
else
    bad "example builds with pkg-config" "$(head -c 300 "$tmpd/cc.err")"
fi

# the example's frequencies against tmfreq freq, at two crank angles
for a in "" 30; do
    if [ -x "$tmpd/freq" ] && "$tmpd/freq" cases/fourbar.csv $a > "$tmpd/ex.csv" 2>"$tmpd/ex.err"; then
        "$TMFREQ" freq cases/fourbar.csv --plane in ${a:+--angle $a} > "$tmpd/cli.csv" 2>/dev/null
        if [ "$(head -n 1 "$tmpd/ex.csv")" = mode,freq_hz ] &&
           [ "$(wc -l < "$tmpd/ex.csv")" -eq "$(wc -l < "$tmpd/cli.csv")" ] && [ "$(wc -l < "$tmpd/cli.csv")" -gt 1 ] &&
           paste -d, "$tmpd/ex.csv" "$tmpd/cli.csv" | awk -F, 'NR > 1 { d = $2 - $4; if (d < 0) d = -d
                   if ($1 != $3 || d > 1e-12 * $4) bad = 1 } END { exit bad }'; then
            ok "example = tmfreq freq${a:+ --angle $a}"
        else
            bad "example = tmfreq freq${a:+ --angle $a}" "$(tr '\n' ' ' < "$tmpd/ex.csv") vs $(tr '\n' ' ' < "$tmpd/cli.csv")"
        fi
    else
        bad "example runs${a:+ at $a}" "$(head -c 300 "$tmpd/ex.err" 2>/dev/null)"
    fi
done

# the man pages
for p in share/man/man1/tmfreq.1 share/man/man5/tmfreq-case.5; do
    if command -v groff >/dev/null 2>&1; then
        w=$(groff -man -Tutf8 -ww -z "$root/$p" 2>&1)
        if [ -z "$w" ]; then ok "groff -ww $(basename "$p")"; else bad "groff -ww $(basename "$p")" "$w"; fi
    else
        skip "groff -ww $(basename "$p")" "no groff"
    fi
    if command -v man >/dev/null 2>&1; then
        if MANWIDTH=80 man -l "$root/$p" 2>"$tmpd/man.err" </dev/null | grep -q '^NAME'; then
            ok "man -l $(basename "$p")"
        else
            bad "man -l $(basename "$p")" "$(head -c 200 "$tmpd/man.err")"
        fi
    else
        skip "man -l $(basename "$p")" "no man"
    fi
done
# every command and option of --help is in tmfreq(1)
words=$("$TMFREQ" --help | sed -n 's/^  \([a-z][a-z]*\) .*/\1/p; s/^  \(--[a-z][a-z]*\).*/\1/p'
        "$TMFREQ" --help | grep -o -- '--[a-z][a-z]*' | sort -u)
man1=$(sed 's/\\-/-/g; s/\\f[BIRP]//g' "$root/share/man/man1/tmfreq.1")
absent=
for w in $words; do
    printf "%s\n" "$man1" | grep -qw -e "$w" || absent="$absent $w"
done
if [ -z "$absent" ]; then ok "tmfreq(1) covers --help"; else bad "tmfreq(1) covers --help" "not in the page:$absent"; fi

# the installed plot script, outside the source tree
if command -v gnuplot >/dev/null 2>&1; then
    "$TMFREQ" sweep cases/fourbar.csv --modes 2 --from 0 --to 90 --step 15 > "$tmpd/sw.csv" 2>/dev/null
    if (cd "$tmpd" && "$root/bin/tmfreq-plot-sweep" sw.csv sw.png && "$root/bin/tmfreq-plot-campbell" sw.csv c.png auto 2) \
            2>"$tmpd/plot.err" && [ -s "$tmpd/sw.png" ] && [ -s "$tmpd/c.png" ]; then
        ok "installed plot scripts"
    else
        bad "installed plot scripts" "$(head -c 300 "$tmpd/plot.err")"
    fi
else
    skip "installed plot scripts" "no gnuplot"
fi

if mk uninstall >"$tmpd/log" 2>&1; then ok "make uninstall"; else bad "make uninstall" "$(head -c 300 "$tmpd/log")"; fi
left=$(find "$stage" ! -type d | head -n 5 | tr '\n' ' ')
if [ -z "$left" ]; then ok "uninstall leaves no file"; else bad "uninstall leaves no file" "$left"; fi
summary
