#!/usr/bin/env python3
"""Generated structures for the scaling study (scripts/bench-scaling.sh).

  python3 scripts/gen-scaling.py OUTDIR
  python3 scripts/gen-scaling.py OUTDIR FAMILY N [N ...]

Writes, for several sizes n (the second form: only FAMILY, one of ladder,
chain, grid, rod, at the sizes N given, for instance rod 10000 100000):
  ladder_N.csv  a portal ladder of N storeys: two columns of N welded links
                (3 m storeys, HEB-like steel section), a welded beam per floor
                (6 m), both column feet clamped;
  chain_N.csv   a 12 m steel cantilever cut into N welded links (every joint
                welded, the root clamped): its frequencies are those of the
                uniform cantilever, closed form lambda_i^2 / (2 pi L^2)
                sqrt(EI / rho A) with 1 + cos(lambda) cosh(lambda) = 0;
  grid_N.csv    an N x N bay grid of welded 1 m links, clamped along one edge;
  rod_N.csv     (second form only) a cantilever of N welded 1 m links of the
                chain's section along x, clamped at x = 0: the long chains
                of `check`'s cost (the 12 m chain's links would be shorter
                than deep beyond 1000 links).
Only the standard library: the case files are plain CSV.
"""
import os
import sys

STEEL = "material, steel, 2.06e11, 7800"
COL = "section, col, 1.0e-2, 1.0e-4"
BAR = "section, bar, 1.0e-3, 8.33e-7"


def ladder(n, path):
    rows = ["title, portal ladder of %d storeys" % n, STEEL, COL]
    for k in range(n + 1):
        rows.append("joint, L%d, 0, %r" % (k, 3.0 * k))
        rows.append("joint, R%d, 6, %r" % (k, 3.0 * k))
    rows.append("ground, L0, R0")
    for k in range(n):
        rows.append("link, cl%d, L%d, L%d, steel, col, fixed, fixed" % (k, k, k + 1))
        rows.append("link, cr%d, R%d, R%d, steel, col, fixed, fixed" % (k, k, k + 1))
        rows.append("link, b%d, L%d, R%d, steel, col, fixed, fixed" % (k + 1, k + 1, k + 1))
    write(path, rows)


def chain(n, path):
    rows = ["title, 12 m cantilever cut into %d welded links" % n, STEEL, BAR]
    for k in range(n + 1):
        rows.append("joint, J%d, %r, 0" % (k, 12.0 * k / n))
    rows.append("ground, J0")
    for k in range(n):
        rows.append("link, l%d, J%d, J%d, steel, bar, fixed, fixed" % (k, k, k + 1))
    write(path, rows)


def rod(n, path):
    rows = ["title, cantilever of %d welded 1 m links" % n, STEEL, BAR]
    for k in range(n + 1):
        rows.append("joint, J%d, %d, 0" % (k, k))
    rows.append("ground, J0")
    for k in range(n):
        rows.append("link, l%d, J%d, J%d, steel, bar, fixed, fixed" % (k, k, k + 1))
    write(path, rows)


def grid(n, path):
    rows = ["title, %d x %d bay welded grid" % (n, n), STEEL, BAR]
    for i in range(n + 1):
        for j in range(n + 1):
            rows.append("joint, G%d_%d, %d, %d" % (i, j, i, j))
    rows.append("ground, " + ", ".join("G%d_0" % i for i in range(n + 1)))
    for i in range(n + 1):
        for j in range(n + 1):
            if i < n:
                rows.append("link, h%d_%d, G%d_%d, G%d_%d, steel, bar, fixed, fixed" % (i, j, i, j, i + 1, j))
            if j < n:
                rows.append("link, v%d_%d, G%d_%d, G%d_%d, steel, bar, fixed, fixed" % (i, j, i, j, i, j + 1))
    write(path, rows)


def write(path, rows):
    with open(path, "w") as f:
        f.write("\n".join(rows + ["modes, 6"]) + "\n")


FAMILIES = {"ladder": ladder, "chain": chain, "grid": grid, "rod": rod}


def main():
    args = sys.argv[1:]
    if len(args) == 2 or (args and args[0].startswith("-")) or \
            (len(args) > 2 and (args[1] not in FAMILIES or not all(a.isdigit() and int(a) > 0 for a in args[2:]))):
        sys.exit(__doc__.strip())
    out = args[0] if args else "bench-out/scaling"
    os.makedirs(out, exist_ok=True)
    if len(args) > 2:
        for a in args[2:]:
            FAMILIES[args[1]](int(a), os.path.join(out, "%s_%s.csv" % (args[1], a)))
        return
    for n in (4, 8, 16, 32, 64, 128, 256):
        ladder(n, os.path.join(out, "ladder_%d.csv" % n))
    for n in (8, 16, 32, 64, 128, 256, 400):
        chain(n, os.path.join(out, "chain_%d.csv" % n))
    for n in (2, 4, 8, 16, 24):
        grid(n, os.path.join(out, "grid_%d.csv" % n))


if __name__ == "__main__":
    main()
