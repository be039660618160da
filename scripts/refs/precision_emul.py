#!/usr/bin/env python3
"""Soft modes in a stiff structure: how many digits the dynamic stiffness
formulation in global joint coordinates keeps, as a function of the working
precision (emulated with mpmath at 53 bits = IEEE double, 64 bits = x87 long
double, 106 bits = double-double).

The formulation is mpref.py's (exact member dynamic stiffness in local axes,
rotated to the global joint translations, assembled, Bunch-Parlett LDL^T),
so every operation is rounded to the chosen precision exactly as a double
implementation of it would round.  For each (case, mode) the root is found
by Illinois on the sign of the determinant inside [f (1 - 1e-5), f (1 + 1e-5)]
around the stored reference f (tests/cli/extreme-ref.csv) and its relative
error printed.

  python3 scripts/refs/precision_emul.py          markdown table on stdout
  python3 scripts/refs/precision_emul.py --mixed  member dynamic stiffness in double,
                                                  only assembly + LDL^T extended
"""
import os
import sys

import mpmath as mp
from mpmath import mpf

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import mpref  # noqa: E402

TOP = os.path.normpath(os.path.join(HERE, '..', '..'))
PICK = [('spring_soft', 1), ('stiff_axial_fourbar', 1), ('stiff_axial_fourbar', 3),
        ('deadcentre_limit', 1), ('long_coupler_30', 1), ('massless_heavy_fourbar', 1)]


def refs():
    r = {}
    for line in open(os.path.join(TOP, 'tests', 'cli', 'extreme-ref.csv')):
        if line.startswith('#'):
            continue
        f = line.strip().split(',')
        if len(f) >= 4 and f[1] == 'mode':
            r[(f[0], int(f[2]))] = f[3]
    return r


def root_at(case, prec, fref):
    mp.mp.prec = prec
    m = mpref.Model(case, case.angle)
    s = mpref.Solver(m, rtol=mpf(2) ** (-prec + 4))
    om = 2 * mp.pi * mpf(fref)
    a, b = om * (1 - mpf('1e-5')), om * (1 + mpf('1e-5'))
    r = s.refine(a, b)
    return None if r is None else r / (2 * mp.pi)


def main():
    R = refs()
    print('| case | mode | reference (Hz) | 53 bits (double) | 64 bits (long double) | 106 bits (double-double) |')
    print('|---|---:|---:|---:|---:|---:|')
    for c, k in PICK:
        f = R[(c, k)]
        cells = []
        for prec in (53, 64, 106):
            mp.mp.dps = 50
            case = mpref.Case(os.path.join(TOP, 'cases', 'extreme', c + '.csv'))
            r = root_at(case, prec, f)
            mp.mp.dps = 50
            cells.append('no sign change' if r is None else '%.1e' % float(abs(r - mpf(f)) / mpf(f)))
        print('| %s | %d | %s | %s |' % (c, k, f, ' | '.join(cells)))


if __name__ == '__main__' and '--mixed' not in sys.argv:
    main()


class MixedModel(mpref.Model):
    """Member dynamic stiffness (and the direction cosines) rounded to
    `low` bits, assembly and LDL^T at the current (higher) precision: is it
    enough to do the global part in extended precision?"""
    low = 53

    def member_dsm(self, m, om):
        hi = mp.mp.prec
        mp.mp.prec = self.low
        K, d = mpref.Model.member_dsm(self, m, +om)
        K = K.copy()
        mp.mp.prec = hi
        return K, d


def mixed(c, k, fref):
    mp.mp.dps = 50
    case = mpref.Case(os.path.join(TOP, 'cases', 'extreme', c + '.csv'))
    mp.mp.prec = 53
    m = MixedModel(case, case.angle)     # direction cosines at 53 bits
    mp.mp.prec = 106
    s = mpref.Solver(m, rtol=mpf(2) ** -100)
    om = 2 * mp.pi * mpf(fref)
    r = s.refine(om * (1 - mpf('1e-5')), om * (1 + mpf('1e-5')))
    return None if r is None else abs(r / (2 * mp.pi) - mpf(fref)) / mpf(fref)


if __name__ == '__main__' and '--mixed' in sys.argv:
    R = refs()
    print('| case | mode | member DSM at 53 bits, assembly + LDL^T at 106 bits |')
    print('|---|---:|---:|')
    for c, k in PICK[:4]:
        e = mixed(c, k, R[(c, k)])
        print('| %s | %d | %s |' % (c, k, 'no sign change' if e is None else '%.1e' % float(e)))
