#!/usr/bin/env python3
"""Independent 40-digit references for the beam-column field matrix.

Written from the state equations of include/tmfreq/beam.h ("Beam-columns"),
not from src/beam.c: the 6x6 field matrix of a segment [0, h] carrying the
axial preload N0(x) = n0 + n1 x + n2 x^2 (tension positive) is the
fundamental matrix of s' = A(x) s, s = (u, w, psi, N, T, M), obtained by
integrating the ODE numerically with mpmath's arbitrary-precision ODE
solver (mp.odefun, a Taylor method with its own error control) from the
identity, every column at once:

  u' = N/EA,  N' = -mu w^2 u                         (axial, no preload)
  Euler-Bernoulli:  w' = psi, psi' = M/EI, M' = -T + N0 psi, T' = -mu w^2 w
  Timoshenko:       w' = (kGA psi + T)/(kGA + N0), psi' = M/EI,
                    M' = -kGA (T - N0 psi)/(kGA + N0) - rhoI w^2 psi,
                    T' = -mu w^2 w

Commands:
  beamcol_ref.py field       the four field-matrix cases of tests/test_beam.c
                             as C arrays (column-major, 17 digits)
  beamcol_ref.py cantilever  the rotating cantilever (clamped root, free tip,
                             N0 = lambda^2 (1 - x^2)/2 with L = EI = mu = 1):
                             the first three roots of det[(T, M) rows x (T, M)
                             columns](L) = 0 for each lambda, 20 digits
  beamcol_ref.py sens        d ln omega / d ln lambda of the rotating
                             cantilever's first three roots at lambda = 5
                             (the geometric share of their strain energy),
                             20 digits
  beamcol_ref.py shape       the rotating cantilever's first mode at
                             lambda = 12: w(x)/w(1) at x = i/40, i = 0..40
                             (the null vector of the same determinant at the
                             root of `cantilever`), 15 digits
  beamcol_ref.py check F.txt compare a file of 36 numbers per case (the C
                             kernel's output) with the references

Run time: about a minute for each command (mp.dps = 40).
"""
import sys

import mpmath as mp
from mpmath import mpf

mp.mp.dps = 40

# ---------------------------------------------------------------------------
# Members (the non-round fixtures of tests/test_beam.c)
# ---------------------------------------------------------------------------
E = mpf("2.385e11")
RHO = mpf("7.83e3")


def eb_member():
    A, I = mpf("3.17e-4"), mpf("4.23e-8")
    return dict(EA=E * A, EI=E * I, mu=RHO * A, kGA=mpf(0), rhoI=mpf(0))


def timo_member():
    tw, td, nu, kap = mpf("0.0213"), mpf("0.0371"), mpf("0.29"), mpf("0.85")
    A, I = tw * td, tw * td ** 3 / 12
    G = E / (2 * (1 + nu))
    return dict(EA=E * A, EI=E * I, mu=RHO * A, kGA=kap * G * A, rhoI=RHO * I)


def beta_omega(b, lam, h):
    """omega (rad/s) with the Euler-Bernoulli beta h = lam."""
    beta = lam / h
    return beta * beta * mp.sqrt(b["EI"] / b["mu"])


def omega_c(b):
    return mp.sqrt(b["kGA"] / b["rhoI"])


# Each case: (name, member, n0, n1, n2, omega, h); the numbers are the
# decimal strings the C test uses (omega is given by its definition and
# printed so the test uses the same double).
def cases():
    eb, tm = eb_member(), timo_member()
    L, TL = mpf("0.731"), mpf("0.231")
    return [
        ("eb_mixed", eb, mpf("-1.37e4"), mpf("6.3e4"), mpf("-4.9e4"), beta_omega(eb, mpf("3.1"), L), L),
        ("eb_tension", eb, mpf("3.9e4"), mpf("-2.2e4"), mpf("1.1e5"), beta_omega(eb, mpf("1.7"), L), L),
        ("timo_below", tm, mpf("-3.3e5"), mpf("5.1e6"), mpf("-7.7e6"), mpf("0.05") * omega_c(tm), TL),
        ("timo_above", tm, mpf("2.9e6"), mpf("-3.1e8"), mpf("4.3e9"), mpf("1.3") * omega_c(tm),
         mpf("0.08") * TL),
    ]


# ---------------------------------------------------------------------------
# The ODE and its fundamental matrix
# ---------------------------------------------------------------------------
IU, IW, IPSI, IN, IT, IM = range(6)


def col_rhs(b, n, om):
    """s' for one state vector s = (u, w, psi, N, T, M) at x."""
    w2 = om * om

    def f(x, st):
        u, w, psi, N, T, M = st
        N0 = n[0] + x * (n[1] + x * n[2])
        if b["kGA"] > 0:
            g = 1 / (b["kGA"] + N0)
            dw = (b["kGA"] * psi + T) * g
            Q = b["kGA"] * (T - N0 * psi) * g
            dM = -Q - b["rhoI"] * w2 * psi
        else:
            dw = psi
            dM = -T + N0 * psi - b["rhoI"] * w2 * psi
        return [N / b["EA"], dw, M / b["EI"], -b["mu"] * w2 * u, -b["mu"] * w2 * w, dM]
    return f


def rhs(b, n, om):
    """The six columns of the fundamental matrix, stacked."""
    f = col_rhs(b, n, om)
    return lambda x, y: sum((f(x, y[6 * c:6 * c + 6]) for c in range(6)), [])


def field(b, n, om, h):
    """F[i][j] (row i, column j) = fundamental matrix at x = h."""
    y0 = []
    for c in range(6):
        y0 += [mpf(1) if i == c else mpf(0) for i in range(6)]
    sol = mp.odefun(rhs(b, n, om), 0, y0)
    y = sol(h)
    return [[y[6 * j + i] for j in range(6)] for i in range(6)]


def wave_index(b, n, om, h):
    """h^2 Z of beam.h's accuracy domain (for information)."""
    xs = [h * k / 64 for k in range(65)]
    nmax = max(abs(n[0] + x * (n[1] + x * n[2])) for x in xs)
    m, j, e = b["mu"] * om ** 2, b["rhoI"] * om ** 2, 1 / b["EI"]
    s = 1 / b["kGA"] if b["kGA"] > 0 else mpf(0)
    g = 1 / (1 - nmax * s)
    B = g * s * m + j * e + g * nmax * e
    C = (j * e + g * nmax * e) * g * s * m + g * g * m * e
    return h * h * (B + mp.sqrt(B * B + 4 * C)) / 2


def cmd_field():
    for name, b, n0, n1, n2, om, h in cases():
        F = field(b, (n0, n1, n2), om, h)
        print("/* %s: omega = %s rad/s, h = %s m, h^2 Z = %s */"
              % (name, mp.nstr(om, 20), mp.nstr(h, 17), mp.nstr(wave_index(b, (n0, n1, n2), om, h), 6)))
        print("static const double REF_%s[36] = {" % name.upper())
        for j in range(6):
            print("    " + ", ".join(mp.nstr(F[i][j], 17, min_fixed=1, max_fixed=0) for i in range(6)) + ",")
        print("};")
        sys.stdout.flush()


# ---------------------------------------------------------------------------
# Rotating cantilever (geometric stiffness only), L = EI = mu = 1
# ---------------------------------------------------------------------------
def cantilever_sol(lam, om):
    """The bending solutions from the clamped root with unit T and unit M
    (w, psi, T, M of each, one after the other) as an mp.odefun function."""
    b = dict(EA=mpf(1), EI=mpf(1), mu=mpf(1), kGA=mpf(0), rhoI=mpf(0))
    n = (lam * lam / 2, mpf(0), -lam * lam / 2)
    f6 = col_rhs(b, n, om)

    def f4(x, y):  # bending only, columns T and M
        out = []
        for c in range(2):
            w, psi, T, M = y[4 * c:4 * c + 4]
            d = f6(x, [0, w, psi, 0, T, M])
            out += [d[1], d[2], d[4], d[5]]
        return out
    return mp.odefun(f4, 0, [0, 0, 1, 0, 0, 0, 0, 1])


def cantilever_det(lam, om):
    """The frequency determinant: the tip's (T, M) of the two solutions."""
    y = cantilever_sol(lam, om)(mpf(1))
    return y[2] * y[7] - y[6] * y[3]


# Starting guesses (the published table, Wright et al. 1982, rounded).
GUESS = {0: (3.516, 22.03, 61.70), 1: (3.682, 22.18, 61.84), 2: (4.137, 22.61, 62.27),
         3: (4.797, 23.32, 62.98), 4: (5.585, 24.27, 63.97), 5: (6.450, 25.45, 65.20),
         10: (11.20, 33.64, 74.65), 12: (13.17, 37.60, 79.61)}


def cmd_cantilever():
    mp.mp.dps = 30
    for lam in sorted(GUESS):
        roots = []
        for g in GUESS[lam]:
            r = mp.findroot(lambda om, lam=lam: cantilever_det(mpf(lam), om),
                            (mpf(g) * (1 - mpf("1e-3")), mpf(g)), solver="secant", tol=mpf("1e-40"))
            roots.append(r)
        print("%2d, %s" % (lam, ", ".join(mp.nstr(r, 20) for r in roots)))
        sys.stdout.flush()


def cmd_shape():
    mp.mp.dps = 30
    lam = mpf(12)
    om = mp.findroot(lambda o: cantilever_det(lam, o), (mpf("13.17") * (1 - mpf("1e-3")), mpf("13.17")),
                     solver="secant", tol=mpf("1e-40"))
    sol = cantilever_sol(lam, om)
    y1 = sol(mpf(1))
    # tip T = M = 0: a (column T) + b (column M) with T(1) = 0
    a, bb = y1[6], -y1[2]
    w = [a * sol(mpf(i) / 40)[0] + bb * sol(mpf(i) / 40)[4] for i in range(41)]
    print("# lambda 12, omega %s" % mp.nstr(om, 20))
    print(" ".join(mp.nstr(v / w[40], 15) for v in w))


def cmd_sens():
    """d ln omega / d ln lambda of the rotating cantilever's first three
    roots at lambda = 5, by implicit differentiation of det(lambda, omega)
    = 0: -(lambda / omega) (d det / d lambda) / (d det / d omega).  The
    preload is lambda^2 times a fixed field, so this is twice d ln omega /
    d ln N: the share of the geometric strain energy, int N w'^2 / 2, in
    the mode's strain energy (Rayleigh)."""
    mp.mp.dps = 30
    lam = mpf(5)
    out = []
    for g in GUESS[5]:
        om = mp.findroot(lambda o: cantilever_det(lam, o), (mpf(g) * (1 - mpf("1e-3")), mpf(g)),
                         solver="secant", tol=mpf("1e-40"))
        dl = mp.diff(lambda x: cantilever_det(x, om), lam)
        do = mp.diff(lambda x: cantilever_det(lam, x), om)
        out.append(-(lam / om) * dl / do)
    print(" 5, %s" % ", ".join(mp.nstr(v, 20) for v in out))


def cmd_check(path):
    vals = [mpf(t) for t in open(path).read().replace(",", " ").split()]
    for k, (name, b, n0, n1, n2, om, h) in enumerate(cases()):
        F = field(b, (n0, n1, n2), om, h)
        got = vals[36 * k:36 * k + 36]
        worst = max(abs(got[i + 6 * j] - F[i][j]) / max(abs(F[i][j]), mpf("1e-300"))
                    for i in range(6) for j in range(6) if F[i][j] != 0)
        print("%s: worst relative entry error %s" % (name, mp.nstr(worst, 3)))


if __name__ == "__main__":
    if len(sys.argv) >= 2 and sys.argv[1] == "field":
        cmd_field()
    elif len(sys.argv) >= 2 and sys.argv[1] == "cantilever":
        cmd_cantilever()
    elif len(sys.argv) >= 2 and sys.argv[1] == "sens":
        cmd_sens()
    elif len(sys.argv) >= 2 and sys.argv[1] == "shape":
        cmd_shape()
    elif len(sys.argv) >= 3 and sys.argv[1] == "check":
        cmd_check(sys.argv[2])
    else:
        sys.exit(__doc__)
