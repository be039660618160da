#!/usr/bin/env python3
"""Out-of-plane references, mpmath (30 digits).

  python3 oop_ref.py rect A C
      J / (A C^3) of a solid A x C rectangle (A >= C) by the Saint-Venant
      series J = (A C^3 / 3) [1 - (192/pi^5)(C/A) sum_{n odd} tanh(n pi A/(2C))/n^5],
      summed by mpmath.nsum (tests/test_case.c: a/c = 1, 2, 10), and the
      thin-strip constant (192/pi^5) lambda(5), lambda(5) = (31/32) zeta(5).
"""
import sys

import mpmath as mp

mp.mp.dps = 30


def rect_j(a, c):
    a, c = mp.mpf(a), mp.mpf(c)
    s = mp.nsum(lambda k: mp.tanh((2 * k + 1) * mp.pi * a / (2 * c)) / (2 * k + 1) ** 5, [0, mp.inf])
    return a * c ** 3 / 3 * (1 - 192 / mp.pi ** 5 * (c / a) * s)


def main(argv):
    if len(argv) == 4 and argv[1] == "rect":
        a, c = mp.mpf(argv[2]), mp.mpf(argv[3])
        print(mp.nstr(rect_j(a, c) / (a * c ** 3), 30))
        print(mp.nstr(192 / mp.pi ** 5 * mp.mpf(31) / 32 * mp.zeta(5), 30))
        return 0
    sys.stderr.write(__doc__)
    return 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
