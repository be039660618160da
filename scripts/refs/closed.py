#!/usr/bin/env python3
"""Closed-form frequency equations of single Euler-Bernoulli members, mpmath.

Used by make_refs.py for the single-member extreme cases (and to check
mpref.py on them).  lambda = beta L, x = k L (axial), mu = M/(rho A L):

  cantilever      bending 1 + cos l cosh l = 0;  axial cos x = 0
  tipmass (M)     bending 1 + cos cosh + mu l (cos sinh - sin cosh) = 0
                  axial   mu x sin x - cos x = 0          (x tan x = 1/mu)
  spring (k)      bending l^3 (1 + cos cosh) + K (sin cosh - cos sinh) = 0,
                          K = k L^3/EI (translational spring, free rotation)
                  axial   x cos x + Ka sin x = 0, Ka = k L/EA
  star            three identical cantilevers: each root three times

Every equation is divided by cosh(l) before it is evaluated (no overflow,
no cancellation).  Roots are bracketed on a grid fine enough for these
equations (their roots are at least ~1 apart in l, except the first root
of a heavy tip mass or a soft spring, found on a geometric grid) and refined
by bisection/Anderson to the working precision.

  python3 closed.py CASE KIND [N]     prints mode,freq_hz
"""
import sys

import mpmath as mp
from mpmath import mpf


def _roots(g, xmax, n, x0=mpf('1e-4')):
    """First n roots of g on (0, xmax]: geometric grid up to 0.05, then 0.01."""
    grid = []
    x = x0
    while x < mpf('0.05'):
        grid.append(x)
        x *= mpf('1.02')
    x = mpf('0.05')
    while x <= xmax:
        grid.append(x)
        x += mpf('0.01')
    out = []
    ga = g(grid[0])
    for a, b in zip(grid, grid[1:]):
        gb = g(b)
        if ga == 0:
            out.append(a)
        elif ga * gb < 0:
            out.append(mp.findroot(g, (a, b), solver='anderson'))
        ga = gb
        if len(out) >= n:
            break
    return out[:n]


def member(case):
    (name, ja, jb, mat, sec, ea, eb), = case.link
    E, rho = case.mat[mat]
    A, I = case.sec[sec]
    pa, pb = case.joint[ja], case.joint[jb]
    L = mp.sqrt((pb[0] - pa[0]) ** 2 + (pb[1] - pa[1]) ** 2)
    return E * A, E * I, rho * A, L, jb


def closed_form(kind, case, n):
    if kind == 'star':
        EA, EI, mu, L = None, None, None, None
        lens = set()
        for l in case.link:
            E, rho = case.mat[l[3]]
            A, I = case.sec[l[4]]
            pa, pb = case.joint[l[1]], case.joint[l[2]]
            lens.add(mp.nstr(mp.sqrt((pb[0] - pa[0]) ** 2 + (pb[1] - pa[1]) ** 2), 40))
            EA, EI, mu = E * A, E * I, rho * A
        assert len(lens) == 1
        L = mpf(lens.pop())
        one = _cantilever(EA, EI, mu, L, (n + 2) // 3 + 1)
        return sorted(one * 3)[:n]
    EA, EI, mu, L, tip = member(case)
    if kind == 'cantilever':
        return _cantilever(EA, EI, mu, L, n)
    fb = lambda l: l * l / (2 * mp.pi * L * L) * mp.sqrt(EI / mu)
    fa = lambda x: x / (2 * mp.pi * L) * mp.sqrt(EA / mu)
    if kind == 'tipmass':
        M = case.joint[tip][2]
        r = M / (mu * L)
        gb = lambda l: 1 / mp.cosh(l) + mp.cos(l) + r * l * (mp.cos(l) * mp.tanh(l) - mp.sin(l))
        ga = lambda x: r * x * mp.sin(x) - mp.cos(x)
    elif kind == 'spring':
        kx, ky, _ = case.spring[tip]
        assert kx == ky
        K = kx * L ** 3 / EI
        Ka = kx * L / EA
        gb = lambda l: l ** 3 * (1 / mp.cosh(l) + mp.cos(l)) + K * (mp.sin(l) - mp.cos(l) * mp.tanh(l))
        ga = lambda x: x * mp.cos(x) + Ka * mp.sin(x)
    else:
        raise ValueError(kind)
    lb = _roots(gb, mpf(40 * 3.2), n)
    la = _roots(ga, mpf(40 * 3.2), n)
    return sorted([fb(l) for l in lb] + [fa(x) for x in la])[:n]


def _cantilever(EA, EI, mu, L, n):
    gb = lambda l: 1 / mp.cosh(l) + mp.cos(l)
    lb = _roots(gb, mpf(n * 3.2 + 2), n, x0=mpf('0.5'))
    f = [l * l / (2 * mp.pi * L * L) * mp.sqrt(EI / mu) for l in lb]
    f += [(2 * k - 1) / (4 * L) * mp.sqrt(EA / mu) for k in range(1, n + 1)]
    return sorted(f)[:n]


if __name__ == '__main__':
    sys.path.insert(0, __import__('os').path.dirname(__file__))
    import mpref
    mp.mp.dps = 60
    c = mpref.Case(sys.argv[1])
    n = int(sys.argv[3]) if len(sys.argv) > 3 else (c.modes or 6)
    print('mode,freq_hz')
    for i, f in enumerate(closed_form(sys.argv[2], c, n)):
        print('%d,%s' % (i + 1, mp.nstr(f, 22)))
