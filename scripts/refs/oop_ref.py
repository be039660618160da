#!/usr/bin/env python3
"""Out-of-plane references, mpmath (30 digits).

  python3 oop_ref.py rect A C
      J / (A C^3) of a solid A x C rectangle (A >= C) by the Saint-Venant
      series J = (A C^3 / 3) [1 - (192/pi^5)(C/A) sum_{n odd} tanh(n pi A/(2C))/n^5],
      summed by mpmath.nsum (tests/test_case.c: a/c = 1, 2, 10), and the
      thin-strip constant (192/pi^5) lambda(5), lambda(5) = (31/32) zeta(5).

  python3 oop_ref.py lgrid F1 F2 ...
      Out-of-plane natural frequencies (Hz) of the L-shaped
      grillage of tests/test_oop.c: a welded corner C = (0, 0) carrying a
      mass M, arm a to the ground joint (LA, 0), arm b to (0, LB), both
      clamped there; steel 10 x 10 mm bars (E, RHO, G = E / 2.6, the
      rectangle's J, Ip = 2 I).  Each arm's exact near-end dynamic stiffness
      from its own general solutions (Euler-Bernoulli bending with E Iy,
      uniform torsion with G J, rho Ip), far end clamped, by a linear solve
      in mpmath; the corner's 3 x 3 system over (w, rx, ry) assembled with
      the arm's (twist, slope) = (e . r, -(e_n . r)); each root is the sign
      change of its determinant within 0.5 % of an estimate Fi, refined by
      bisection and checked to be a zero of |det| (not a pole: an arm's
      clamped-clamped frequency).  The estimates only bracket: the digits
      are the determinant's (tests/test_oop.c takes them from the engine's
      roots; a scan of 20-258 Hz in 2 Hz steps finds the first root alone).
"""
import sys

import mpmath as mp

mp.mp.dps = 30


def rect_j(a, c):
    a, c = mp.mpf(a), mp.mpf(c)
    s = mp.nsum(lambda k: mp.tanh((2 * k + 1) * mp.pi * a / (2 * c)) / (2 * k + 1) ** 5, [0, mp.inf])
    return a * c ** 3 / 3 * (1 - 192 / mp.pi ** 5 * (c / a) * s)


E, RHO, H = mp.mpf('2.06e11'), mp.mpf(7800), mp.mpf('0.01')
LA, LB, M = mp.mpf('0.3'), mp.mpf('0.2'), mp.mpf('0.1')
AREA, IY = H * H, H ** 4 / 12
JT, IP, G = rect_j(H, H), 2 * H ** 4 / 12, E / mp.mpf('2.6')


def basis(b, x, n):
    """n-th derivatives of cos, sin, cosh, sinh of b x."""
    c, s, ch, sh = mp.cos(b * x), mp.sin(b * x), mp.cosh(b * x), mp.sinh(b * x)
    trig = [(c, s), (-s, c), (-c, -s), (s, -c)][n]
    return [b ** n * trig[0], b ** n * trig[1], b ** n * (ch if n % 2 == 0 else sh),
            b ** n * (sh if n % 2 == 0 else ch)]


def arm_stiffness(L, om):
    """Near-end stiffness of a far-end-clamped arm: torsion, and bending over (w, psi)."""
    kt = om * mp.sqrt(RHO * IP / (G * JT))
    ktor = G * JT * kt * mp.cos(kt * L) / mp.sin(kt * L)  # -GJ phi'(0), phi = sin(k (L - s))/sin(k L)
    beta = mp.sqrt(mp.sqrt(RHO * AREA * om ** 2 / (E * IY)))
    S = mp.matrix([basis(beta, 0, 0), basis(beta, 0, 1), basis(beta, L, 0), basis(beta, L, 1)])
    K = mp.matrix(2, 2)
    for col, rhs in enumerate(([1, 0, 0, 0], [0, 1, 0, 0])):
        c = mp.lu_solve(S, mp.matrix(rhs))
        w2 = sum(basis(beta, 0, 2)[i] * c[i] for i in range(4))
        w3 = sum(basis(beta, 0, 3)[i] * c[i] for i in range(4))
        K[0, col] = E * IY * w3   # force on the arm along w: -T(0), T = -EI w'''
        K[1, col] = -E * IY * w2  # moment on the arm: -M(0), M = EI w''
    return ktor, K


def corner_det(om):
    Kg = mp.matrix(3, 3)  # over (w, rx, ry)
    Kg[0, 0] = -om ** 2 * M
    for L, e in ((LA, (1, 0)), (LB, (0, 1))):
        ktor, Kb = arm_stiffness(L, om)
        en = (-e[1], e[0])
        B = mp.matrix([[0, e[0], e[1]], [1, 0, 0], [0, -en[0], -en[1]]])  # (phi, w, psi) = B q
        Kl = mp.matrix([[ktor, 0, 0], [0, Kb[0, 0], Kb[0, 1]], [0, Kb[1, 0], Kb[1, 1]]])
        Kg += B.T * Kl * B
    return mp.det(Kg)


def lgrid(hints):
    """A root of the corner determinant in [0.995 h, 1.005 h] for each hint h
    (Hz): a sign change there, refined by 80 bisections, |det| vanishing."""
    out = []
    for h in hints:
        a, b = h * mp.mpf('0.995'), h * mp.mpf('1.005')
        fa, fb = corner_det(2 * mp.pi * a), corner_det(2 * mp.pi * b)
        if mp.sign(fa) == mp.sign(fb):
            raise SystemExit("no sign change about %s Hz" % h)
        for _ in range(80):
            c = (a + b) / 2
            fc = corner_det(2 * mp.pi * c)
            if mp.sign(fc) == mp.sign(fa):
                a, fa = c, fc
            else:
                b = c
        near = abs(corner_det(2 * mp.pi * a * (1 + mp.mpf('1e-3'))))
        if not abs(fa) < mp.mpf('1e-12') * near:
            raise SystemExit("a pole, not a root, about %s Hz" % h)
        out.append((a + b) / 2)
    return out


def main(argv):
    if len(argv) == 4 and argv[1] == "rect":
        a, c = mp.mpf(argv[2]), mp.mpf(argv[3])
        print(mp.nstr(rect_j(a, c) / (a * c ** 3), 30))
        print(mp.nstr(192 / mp.pi ** 5 * mp.mpf(31) / 32 * mp.zeta(5), 30))
        return 0
    if len(argv) >= 3 and argv[1] == "lgrid":
        for i, f in enumerate(lgrid([mp.mpf(x) for x in argv[2:]])):
            print("%d,%s" % (i + 1, mp.nstr(f, 20)))
        return 0
    sys.stderr.write(__doc__)
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
