#!/usr/bin/env python3
"""The 'plain product' failure, measured in double precision.

A cantilever (clamped at x = 0, free at x = L), dimensionless (L = EI = mu = 1,
so beta = lambda and f is proportional to lambda^2).  The frequency
determinant of the classical transfer matrix method: carry the two unknown
root forces (T0, M0) to the tip with the field matrix F over the whole member
and ask T(L) = M(L) = 0,

    Delta(lambda) = F_TT F_MM - F_TM F_MT      (= 1 + cos(l) cosh(l), exactly).

Evaluated in IEEE double (Python floats) in three ways:

  plain     F over the whole member from the Krylov-Duncan closed forms;
  product   F as the product of 8 sub-segment matrices (beta*h <= L/8 each):
            "multiplying sub-segment matrices does not help";
  reduced   the same closed-form determinant written as 1 + cos cosh
            (what the product should give; only for comparison).

For every mode n the root is searched near the exact lambda_n (mpmath, 40
digits): sign changes of Delta on a grid of 2000 points over
[lambda_n - 0.5, lambda_n + 0.5], the one nearest lambda_n refined by
bisection.  Printed: the relative error of the frequency (2 |dl|/l), the
number of sign changes in the window (1 when sound; more = noise, false
roots), or 'lost' when there is none.

  python3 scripts/refs/plain_product.py [NMODES]      markdown table on stdout
"""
import math
import sys

import mpmath as mp


def kd(bx):
    """Krylov-Duncan coefficients at x = 1, beta x = bx, double precision."""
    if bx < 1.0:
        y = bx ** 4
        out = []
        for j in range(4):
            term = 1.0 / math.factorial(j)
            s = term
            for k in range(1, 12):
                term *= y / ((4 * k + j) * (4 * k + j - 1) * (4 * k + j - 2) * (4 * k + j - 3))
                s += term
            out.append(s)
        return out
    ch, sh, co, si = math.cosh(bx), math.sinh(bx), math.cos(bx), math.sin(bx)
    return [(ch + co) / 2, (sh + si) / (2 * bx), (ch - co) / (2 * bx ** 2), (sh - si) / (2 * bx ** 3)]


def field(lam, h):
    """4x4 bending field matrix over length h (EI = mu = 1, beta = lam),
    state (w, psi, T, M): exp(B h) = c0 I + c1 B + c2 B^2 + c3 B^3."""
    b4 = lam ** 4
    c = kd(lam * h)
    c = [c[0], c[1] * h, c[2] * h * h, c[3] * h ** 3]
    B = [[0, 1, 0, 0], [0, 0, 0, 1], [-b4, 0, 0, 0], [0, 0, -1, 0]]
    I = [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]
    B2 = mul(B, B)
    B3 = mul(B2, B)
    return [[c[0] * I[i][j] + c[1] * B[i][j] + c[2] * B2[i][j] + c[3] * B3[i][j]
             for j in range(4)] for i in range(4)]


def mul(X, Y):
    return [[sum(X[i][k] * Y[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def delta(lam, nseg):
    F = field(lam, 1.0 / nseg)
    P = F
    for _ in range(nseg - 1):
        P = mul(F, P)
    # unknowns at x = 0: T0, M0 (columns 2, 3); conditions T(1) = M(1) = 0 (rows 2, 3)
    return P[2][2] * P[3][3] - P[2][3] * P[3][2]


def reduced(lam):
    return 1.0 + math.cos(lam) * math.cosh(lam)


def search(fn, lam_exact):
    lo, hi = lam_exact - 0.5 - 1.234e-4, lam_exact + 0.5 - 1.234e-4  # root off the grid
    n = 2000
    xs = [lo + (hi - lo) * i / n for i in range(n + 1)]
    vs = [fn(x) for x in xs]
    ch = [i for i in range(n) if vs[i] == 0 or vs[i] * vs[i + 1] < 0]
    if not ch:
        return None, 0
    i = min(ch, key=lambda i: abs(xs[i] - lam_exact))
    a, b, fa = xs[i], xs[i + 1], vs[i]
    if fa == 0:
        return a, len(ch)
    for _ in range(80):
        m = 0.5 * (a + b)
        fm = fn(m)
        if fm == 0:
            a = b = m
            break
        if (fm < 0) == (fa < 0):
            a, fa = m, fm
        else:
            b = m
    return 0.5 * (a + b), len(ch)


def main():
    nmodes = int(sys.argv[1]) if len(sys.argv) > 1 else 20
    mp.mp.dps = 40
    exact = []
    for n in range(1, nmodes + 1):
        g = lambda l: 1 + mp.cos(l) * mp.cosh(l)
        x0 = (n - 0.5) * mp.pi
        exact.append(mp.findroot(lambda l: 1 / mp.cosh(l) + mp.cos(l), x0))
    print('| mode | lambda_n | plain: rel. error (sign changes) | 8 sub-segments multiplied | '
          '1 + cos cosh in double |')
    print('|---:|---:|---:|---:|---:|')
    for n, le in enumerate(exact, 1):
        cells = []
        for fn in (lambda l: delta(l, 1), lambda l: delta(l, 8), reduced):
            r, nch = search(fn, float(le))
            if r is None:
                cells.append('lost (no sign change)')
            else:
                err = abs(2 * (mp.mpf(r) - le) / le)
                e = '%.1e' % float(err) if err > 0 else '0'
                cells.append(e + ('' if nch == 1 else ' (%d)' % nch))
        print('| %d | %s | %s |' % (n, mp.nstr(le, 10), ' | '.join(cells)))


if __name__ == '__main__':
    main()
