#!/usr/bin/env python3
"""Computes the reference numbers of cases/extreme/ into tests/cli/extreme-ref.csv.

  python3 scripts/refs/make_refs.py [-j JOBS] [CASE_NAME ...]

For every case: the mpmath dynamic-stiffness reference (mpref.py) of its
listed modes plus one more (to place the count probe between the last
listed mode and the next), and, for the single-member cases, the closed
forms of closed.py, which must agree with mpref to 1e-18 (else this script
fails).  Slow (minutes per case: pure-Python arithmetic at 60-110 digits);
results are cached in /tmp/tmfreq-refs/ so that a rerun redoes only what
is asked.  Rows of the output (CSV, `#` comments):

  case,mode,K,HZ,SOURCE      the K-th non-zero natural frequency
  case,count,N,HZ,           exactly N non-zero frequencies lie below HZ
  case,zero,K,,              K zero-frequency modes
"""
import json
import os
import sys
import multiprocessing as mpr

import mpmath as mp
from mpmath import mpf

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.normpath(os.path.join(HERE, '..', '..'))
sys.path.insert(0, HERE)
import mpref   # noqa: E402
import closed  # noqa: E402

CACHE = '/tmp/tmfreq-refs'

# case -> (number of modes checked, angle override for the reference, extra fmax probes)
CASES = {
    'slender_cantilever': dict(closed='cantilever'),
    'stubby_cantilever': dict(closed='cantilever'),
    'tipmass_heavy': dict(closed='tipmass'),
    'tipmass_light': dict(closed='tipmass'),
    'massless_heavy_fourbar': dict(),
    'spring_stiff': dict(closed='spring'),
    'spring_soft': dict(),
    'tiny_crank': dict(),
    'stiff_axial_fourbar': dict(),
    'deadcentre_limit': dict(),
    'deadcentre_exact': dict(angle='limit'),
    'deadcentre_toggle': dict(),
    'long_coupler_30': dict(),
    'heavy_sixbar': dict(probe_low=True),
    'portal_frame_30': dict(),
    'star_triple_30': dict(closed='star'),
}


def case_path(name):
    return os.path.join(TOP, 'cases', 'extreme', name + '.csv')


def run_one(name):
    os.makedirs(CACHE, exist_ok=True)
    cf = os.path.join(CACHE, name + '.json')
    path = case_path(name)
    opt = CASES[name]
    case = mpref.Case(path)
    n = case.modes or 6
    ang = opt.get('angle')
    hz, nz, bad, dps, ne = mpref.reference(path, n + 1, None, ang)
    res = dict(name=name, n=n, hz=[mp.nstr(f, 25) for f in hz], nzero=nz,
               bad=[str(b) for b in bad], dps=dps, nevals=ne)
    if opt.get('closed'):
        mp.mp.dps = 60
        cl = closed.closed_form(opt['closed'], case, n + 1)
        res['closed'] = [mp.nstr(f, 25) for f in cl]
        worst = max(abs(mpf(a) - mpf(b)) / mpf(b) for a, b in zip(res['hz'], res['closed']))
        res['closed_vs_mpref'] = mp.nstr(worst, 3)
    if opt.get('probe_low'):
        # count below 1/10 of the lowest clamped-clamped bending frequency of any link
        mp.mp.dps = dps
        model = mpref.Model(case, ang)
        fcc = min((mpf('4.730040744862704') / m['L']) ** 2 * mp.sqrt(m['EI'] / m['mu'])
                  for m in model.mem) / (2 * mp.pi)
        fprobe = fcc / 10
        s = mpref.Solver(model)
        s.setup()
        res['probe_low'] = [mp.nstr(fprobe, 12), s.count(2 * mp.pi * fprobe)]
    with open(cf, 'w') as fh:
        json.dump(res, fh, indent=1)
    return name


def main():
    args = sys.argv[1:]
    jobs = 2
    if args[:1] == ['-j']:
        jobs = int(args[1])
        args = args[2:]
    names = args or list(CASES)
    with mpr.Pool(jobs) as pool:
        for nm in pool.imap_unordered(run_one, names):
            print('done', nm, file=sys.stderr)
    out = os.path.join(TOP, 'tests', 'cli', 'extreme-ref.csv')
    rows = ['# Reference frequencies of cases/extreme/*.csv (scripts/refs/make_refs.py).',
            '# case,mode,K,HZ,SOURCE: the K-th non-zero natural frequency (Hz, 22 digits);',
            '# case,count,N,HZ,: exactly N non-zero natural frequencies lie below HZ;',
            '# case,zero,K,,: K zero-frequency modes.',
            '# SOURCE: mpref = mpmath dynamic stiffness (scripts/refs/mpref.py, Wittrick-Williams',
            '# count + pole-free determinant, DPS digits); closed = closed form (scripts/refs/closed.py),',
            '# which agrees with mpref to the digits shown in the comment row of the case.']
    fail = 0
    for nm in CASES:
        cf = os.path.join(CACHE, nm + '.json')
        if not os.path.exists(cf):
            print('missing', nm, file=sys.stderr)
            fail = 1
            continue
        r = json.load(open(cf))
        if r['bad']:
            print('reference self-check failed', nm, r['bad'], file=sys.stderr)
            fail = 1
        src = 'mpref(dps=%d)' % r['dps']
        hz = r['hz']
        if 'closed' in r:
            if mpf(r['closed_vs_mpref']) > mpf('1e-18'):
                print('closed form and mpref disagree', nm, r['closed_vs_mpref'], file=sys.stderr)
                fail = 1
            rows.append('# %s: closed form vs mpref: worst relative difference %s' % (nm, r['closed_vs_mpref']))
            src = 'closed+' + src
            hz = r['closed']
        n = r['n']
        for k in range(n):
            rows.append('%s,mode,%d,%s,%s' % (nm, k + 1, mp.nstr(mpf(hz[k]), 22), src))
        f_n, f_n1 = mpf(hz[n - 1]), mpf(hz[n])
        if f_n1 > f_n * (1 + mpf('1e-9')):
            rows.append('%s,count,%d,%s,' % (nm, n, mp.nstr(mp.sqrt(f_n * f_n1), 15)))
        rows.append('%s,zero,%d,,' % (nm, r['nzero']))
        if 'probe_low' in r:
            rows.append('%s,count,%d,%s,' % (nm, r['probe_low'][1], r['probe_low'][0]))
    with open(out, 'w') as fh:
        fh.write('\n'.join(rows) + '\n')
    print('wrote', out, file=sys.stderr)
    return fail


if __name__ == '__main__':
    sys.exit(main())
