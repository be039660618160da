#!/usr/bin/env python3
"""Reference positions for tests/test_kinematics.c near dead centres (mpmath, 40 digits).

  python3 scripts/refs/kin_refs.py

1. The four-bar of cases/extreme/deadcentre_limit.csv at its case angle
   (closed form of scripts/refs/mpref.py: circle intersection).
2. An offset slider-crank whose crank cannot turn fully (crank 0.1 m, coupler
   0.12 m, slider guide at 30.1 deg through C0): its reference configuration
   at 20 deg, its limit angle (the coupler perpendicular to the guide) and
   the positions 1e-6 rad inside the limit.  The case text the test reads
   is printed too (decimal numbers, taken as exact).
"""
import os
import sys

import mpmath as mp
from mpmath import mpf

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import mpref  # noqa: E402

mp.mp.dps = 40


def fourbar():
    path = os.path.join(HERE, '..', '..', 'cases', 'extreme', 'deadcentre_limit.csv')
    case = mpref.Case(path)
    pos = mpref.positions(case, case.angle)
    print('# four-bar deadcentre_limit at %s deg' % case.angle)
    for n in ('A', 'B'):
        print('%s %s %s' % (n, mp.nstr(pos[n][0], 25), mp.nstr(pos[n][1], 25)))


def slider():
    a, b = mpf('0.1'), mpf('0.12')
    g = mpf('30.1') * mp.pi / 180
    u = (mp.cos(g), mp.sin(g))
    n = (-u[1], u[0])
    P0 = (mpf('0.05'), mpf('0.09'))   # a point of the guide
    t0 = mpf(20) * mp.pi / 180

    def A(t):
        return (a * mp.cos(t), a * mp.sin(t))

    def s(t):  # signed distance of A from the guide
        p = A(t)
        return (p[0] - P0[0]) * n[0] + (p[1] - P0[1]) * n[1]

    def C(t, sign):
        p = A(t)
        along = (p[0] - P0[0]) * u[0] + (p[1] - P0[1]) * u[1]
        w = mp.sqrt(b * b - s(t) ** 2)
        tt = along + sign * w
        return (P0[0] + tt * u[0], P0[1] + tt * u[1])

    sign = 1
    C0 = C(t0, sign)
    # the case's reference C, as a 25-digit decimal (exact from now on)
    C0s = (mp.nstr(C0[0], 25), mp.nstr(C0[1], 25))
    A0s = (mp.nstr(A(t0)[0], 25), mp.nstr(A(t0)[1], 25))
    A0 = (mpf(A0s[0]), mpf(A0s[1]))
    C0 = (mpf(C0s[0]), mpf(C0s[1]))
    # from now on the geometry is the decimal one: a, b from the decimals
    a = mp.sqrt(A0[0] ** 2 + A0[1] ** 2)
    b = mp.sqrt((C0[0] - A0[0]) ** 2 + (C0[1] - A0[1]) ** 2)
    P0 = C0

    def s2(t):
        return (a * mp.cos(t) - P0[0]) * n[0] + (a * mp.sin(t) - P0[1]) * n[1]

    # s2(t) = a sin(t - g) - P0.n; the limit below t0: s2 = -b
    pn = P0[0] * n[0] + P0[1] * n[1]
    tl = g + mp.asin((pn - b) / a)
    assert tl < t0 and abs(s2(tl) + b) < mpf('1e-35')
    t = tl + mpf('1e-6')
    p = (a * mp.cos(t), a * mp.sin(t))
    along = (p[0] - P0[0]) * u[0] + (p[1] - P0[1]) * u[1]
    w = mp.sqrt(b * b - s2(t) ** 2)
    c1 = (P0[0] + (along + w) * u[0], P0[1] + (along + w) * u[1])
    c2 = (P0[0] + (along - w) * u[0], P0[1] + (along - w) * u[1])
    print('# slider-crank: case joints A0 = (%s, %s), C0 = (%s, %s)' % (A0s + C0s))
    print('# limit %s deg; asked at %s deg' % (mp.nstr(tl * 180 / mp.pi, 25), mp.nstr(t * 180 / mp.pi, 25)))
    print('A %s %s' % (mp.nstr(p[0], 25), mp.nstr(p[1], 25)))
    print('C(+) %s %s' % (mp.nstr(c1[0], 25), mp.nstr(c1[1], 25)))
    print('C(-) %s %s' % (mp.nstr(c2[0], 25), mp.nstr(c2[1], 25)))


if __name__ == '__main__':
    fourbar()
    slider()
