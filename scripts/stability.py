#!/usr/bin/env python3
"""Regenerates the tables of docs/stability.md from the built binary.

  python3 scripts/stability.py BIN                  tables on stdout
  python3 scripts/stability.py BIN --write FILE     replace the generated part of FILE
                                                    (between the <!-- stability:begin -->
                                                    and <!-- stability:end --> lines)
  options: --fem    add the FEM + Richardson cross-check (slower, ~1 min)
           --plain  add the plain-product table (scripts/refs/plain_product.py, mpmath)
           --emul   add the fixed-precision emulation (scripts/refs/precision_emul.py, mpmath)

Reads the reference numbers from tests/cli/extreme-ref.csv (computed by
scripts/refs/make_refs.py: mpmath at 60-110 digits, closed forms where
they exist) and runs `BIN freq cases/extreme/CASE.csv` (the case's own
`modes` and `angle`), at the default --tol 1e-10 and at --tol 1e-14 (what
the formulation itself achieves, not the root search's stopping rule).
Digits = -log10(relative error), capped at 16.  Needs only Python 3 (no
mpmath, no numpy): the comparison is done with decimal arithmetic.
"""
import os
import subprocess
import sys
from decimal import Decimal, getcontext

getcontext().prec = 40
TOP = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..'))
REF = os.path.join(TOP, 'tests', 'cli', 'extreme-ref.csv')
CASES = os.path.join(TOP, 'cases', 'extreme')


def load_refs():
    refs = {}
    order = []
    for line in open(REF):
        if line.startswith('#') or not line.strip():
            continue
        c, kind, k, v, src = (line.rstrip('\n').split(',') + [''] * 5)[:5]
        if c not in refs:
            refs[c] = dict(modes=[], src='', count=[], zero=0)
            order.append(c)
        r = refs[c]
        if kind == 'mode':
            r['modes'].append(Decimal(v))
            r['src'] = src
        elif kind == 'count':
            r['count'].append((int(k), v))
        elif kind == 'zero':
            r['zero'] = int(k)
    return order, refs


def run(bin_, args):
    p = subprocess.run([bin_] + args, capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def freqs(out):
    rows = [l.split(',') for l in out.strip().split('\n')[1:] if l]
    return [Decimal(r[1]) for r in rows]


def zero_note(err):
    for l in err.split('\n'):
        if 'zero-frequency mode' in l:
            for w in l.split():
                if w.isdigit():
                    return int(w)
    return 0


def digits(a, b):
    if b == 0:
        return Decimal(0)
    e = abs(a - b) / abs(b)
    if e == 0:
        return Decimal(16)
    d = -e.log10()
    return min(d, Decimal(16))


def fmt_e(a, b):
    e = abs(a - b) / abs(b)
    return '%.1e' % float(e)


def method_of(src):
    return src.replace('closed+', 'closed form; ').replace('mpref', 'mpmath DSM')


def table(bin_):
    order, refs = load_refs()
    out = []
    summary = []
    detail = []
    for c in order:
        r = refs[c]
        path = os.path.join(CASES, c + '.csv')
        rc, so, se = run(bin_, ['freq', path])
        rc2, so2, se2 = run(bin_, ['freq', path, '--tol', '1e-14'])
        got = freqs(so) if rc == 0 else []
        got2 = freqs(so2) if rc2 == 0 else []
        nz = zero_note(se) if rc == 0 else None
        cnt = []
        for n, hz in r['count']:
            rc3, so3, se3 = run(bin_, ['freq', path, '--fmax', hz])
            cnt.append((n, hz, len(freqs(so3)) if rc3 == 0 else None))
        worst = worst2 = None
        if rc == 0 and len(got) == len(r['modes']):
            worst = min(digits(g, f) for g, f in zip(got, r['modes']))
        if rc2 == 0 and len(got2) == len(r['modes']):
            worst2 = min(digits(g, f) for g, f in zip(got2, r['modes']))
        cnt_ok = all(g == n for n, _, g in cnt)
        if rc != 0:
            msg = (se.strip().split('\n') or [''])[-1]
            status = 'exit %d: %s' % (rc, msg)
        else:
            status = ''
        summary.append((c, len(r['modes']), r['zero'], nz, worst, worst2, cnt, cnt_ok, status,
                        method_of(r['src'])))
        for k, f in enumerate(r['modes']):
            g = got[k] if k < len(got) else None
            g2 = got2[k] if k < len(got2) else None
            detail.append((c, k + 1, f, g, g2, method_of(r['src'])))
    out.append('| case | modes | zero modes (ref / tool) | worst digits, --tol 1e-10 | '
               'worst digits, --tol 1e-14 | count below probe (ref = tool) | reference |')
    out.append('|---|---:|---:|---:|---:|---|---|')
    for (c, n, z, nz, w, w2, cnt, cok, st, m) in summary:
        ws = ('%.1f' % w) if w is not None else ('**%s**' % st if st else '**wrong number of modes**')
        ws2 = ('%.1f' % w2) if w2 is not None else '-'
        cs = ', '.join('%d below %s Hz: %s' % (n_, hz, 'ok' if g == n_ else '**%s**' % g)
                       for n_, hz, g in cnt) or '-'
        zs = '%d / %s' % (z, nz if nz is not None else '-')
        if nz is not None and nz != z:
            zs = '**' + zs + '**'
        out.append('| %s | %d | %s | %s | %s | %s | %s |' % (c, n, zs, ws, ws2, cs, m))
    out.append('')
    out.append('Mode by mode (reference to 22 digits as stored; the tool\'s `%.15g` output; '
               'relative error; digits):')
    out.append('')
    out.append('| case | mode | reference (Hz) | tmfreq (Hz) | rel. error | digits | '
               'rel. error at --tol 1e-14 | method of the reference |')
    out.append('|---|---:|---:|---:|---:|---:|---:|---|')
    for (c, k, f, g, g2, m) in detail:
        if g is None:
            out.append('| %s | %d | %s | - | - | - | - | %s |' % (c, k, f, m))
            continue
        d = digits(g, f)
        e2 = fmt_e(g2, f) if g2 is not None else '-'
        out.append('| %s | %d | %s | %s | %s | %.1f | %s | %s |' % (c, k, f, g, fmt_e(g, f), d, e2, m))
    return '\n'.join(out)


def fem_table(bin_):
    """FEM sequences N = 16, 32, 64, 128 elements per link; Richardson with the
    order estimated from the last three; compared with the stored reference."""
    order, refs = load_refs()
    pick = [('long_coupler_30', (1, 2, 5, 10)), ('heavy_sixbar', (1, 5, 12, 20)),
            ('massless_heavy_fourbar', (1, 2, 10)), ('spring_soft', (1, 2, 10)),
            ('portal_frame_30', (1, 5, 10)), ('deadcentre_toggle', (1, 5, 10))]
    out = ['| case | mode | reference (Hz) | FEM N=32 | FEM N=64 | FEM N=128 | observed order | '
           'Richardson | its digits vs reference |', '|---|---:|---:|---:|---:|---:|---:|---:|---:|']
    for c, modes in pick:
        if c not in refs:
            continue
        path = os.path.join(CASES, c + '.csv')
        seq = {}
        for n in (32, 64, 128):
            rc, so, se = run(bin_, ['freq', path, '--method', 'fem', '--elements', str(n),
                                    '--modes', str(max(modes))])
            seq[n] = freqs(so) if rc == 0 else []
        for k in modes:
            try:
                f1, f2, f3 = seq[32][k - 1], seq[64][k - 1], seq[128][k - 1]
            except IndexError:
                continue
            ref = refs[c]['modes'][k - 1]
            d1, d2 = f1 - f2, f2 - f3
            if d2 != 0 and d1 / d2 > 1:
                p = (d1 / d2).ln() / Decimal(2).ln()
                rich = f3 - d2 / (Decimal(2) ** p - 1)
                ps = '%.2f' % p
            else:
                rich, ps = f3, '-'
            out.append('| %s | %d | %s | %.12g | %.12g | %.12g | %s | %.15g | %.1f |' % (
                c, k, ref, f1, f2, f3, ps, rich, digits(rich, ref)))
    return '\n'.join(out)


def main():
    a = sys.argv[1:]
    if not a:
        print(__doc__, file=sys.stderr)
        return 1
    bin_ = a[0]
    try:
        rev = subprocess.run(['git', '-C', TOP, 'describe', '--always', '--dirty'],
                             capture_output=True, text=True).stdout.strip() or 'unknown'
    except OSError:
        rev = 'unknown'
    text = ['Generated by `scripts/stability.py` from `%s` (source tree %s).\n' % (
        os.path.basename(os.path.dirname(os.path.abspath(bin_))) + '/' + os.path.basename(bin_), rev),
        table(bin_)]
    if '--fem' in a:
        text.append('\nFinite element cross-check (consistent-mass frame elements, `--method fem '
                    '--elements N`; Richardson extrapolation with the observed order):\n')
        text.append(fem_table(bin_))
    if '--plain' in a:
        p = subprocess.run([sys.executable, os.path.join(TOP, 'scripts', 'refs', 'plain_product.py'),
                            '30'], capture_output=True, text=True)
        text.append('\nThe plain transfer product on a cantilever, in double precision '
                    '(scripts/refs/plain_product.py):\n')
        text.append(p.stdout.rstrip())
    if '--emul' in a:
        for extra, title in (([], 'The same formulation (mpref) with every operation rounded to a fixed '
                              'binary precision (scripts/refs/precision_emul.py): relative error of soft '
                              'modes, and of two sound ones for comparison:'),
                             (['--mixed'], 'Member dynamic stiffness rounded to double, only the '
                              'assembly and the LDL^T in 106 bits (`precision_emul.py --mixed`):')):
            p = subprocess.run([sys.executable, os.path.join(TOP, 'scripts', 'refs', 'precision_emul.py')]
                               + extra, capture_output=True, text=True)
            text.append('\n' + title + '\n')
            text.append(p.stdout.rstrip())
    body = '\n'.join(text) + '\n'
    if '--write' in a:
        f = a[a.index('--write') + 1]
        doc = open(f).read()
        b, e = '<!-- stability:begin -->', '<!-- stability:end -->'
        i, j = doc.index(b) + len(b), doc.index(e)
        doc = doc[:i] + '\n' + body + doc[j:]
        open(f, 'w').write(doc)
    else:
        sys.stdout.write(body)
    return 0


if __name__ == '__main__':
    sys.exit(main())
