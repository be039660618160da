"""Case files as lists of records, and the rewrites the differential tester uses.

A case is read into a list of records (lists of stripped fields, comments and
blank rows dropped) and written back with `unparse`.  The rewrites here must
leave every natural frequency unchanged (equivalent cases), or are the
simplifications the reducer tries on a failing case:

  rotate(recs, phi_deg, shift)   the whole case turned by phi about the origin
                                 and shifted: joints move, slider guide angles
                                 and the `angle`/`sweep` crank angles gain phi.
                                 Springs are given in global axes (kx, ky), so a
                                 case with an anisotropic spring can only be
                                 turned by a multiple of 90 deg (kx and ky
                                 swapped on odd quarter turns); `rotatable`
                                 says which.
  reverse_links(recs)            every link written from JOINT_B to JOINT_A
                                 (its END_A/END_B swapped with it).
  shuffle(recs, rng)             records in another order (title first).
  simplifications(recs)          candidate smaller cases for the reducer: one
                                 spring, mass, inertia, shear modulus, shear
                                 coefficient or `modes` record fewer.

Python 3 standard library only.
"""
import math


def parse(text):
    """Records of a case text: [[type, field, ...], ...] (comments dropped)."""
    recs = []
    for line in text.splitlines():
        s = line.strip()
        if not s or s.startswith("#"):
            continue
        recs.append([f.strip() for f in line.split(",")])
    return recs


def unparse(recs, header=None):
    lines = []
    if header:
        lines.extend("# " + h for h in header.splitlines())
    lines.extend(", ".join(r) for r in recs)
    return "\n".join(lines) + "\n"


def fnum(x):
    return repr(float(x))


def _field(r, i):
    return r[i] if len(r) > i and r[i] != "" else None


def rotatable(recs):
    """True when every spring is isotropic (kx == ky): any angle then works."""
    for r in recs:
        if r[0] == "spring" and float(r[2]) != float(r[3]):
            return False
    return True


def rotate(recs, phi_deg, shift=(0.0, 0.0)):
    """The case turned by phi_deg (degrees, about the origin) and shifted.

    An exact quarter turn (phi_deg a multiple of 90) maps (x, y) to (-y, x)
    without rounding and swaps kx and ky of the springs; any other angle needs
    rotatable(recs)."""
    quarter = float(phi_deg) % 90.0 == 0.0
    if not quarter and not rotatable(recs):
        raise ValueError("anisotropic spring: only quarter turns are equivalent")
    q = int(round(float(phi_deg) / 90.0)) % 4 if quarter else None
    c, s = math.cos(math.radians(phi_deg)), math.sin(math.radians(phi_deg))
    out = []
    for r in recs:
        r = r[:]
        t = r[0]
        if t == "joint":
            x, y = float(r[2]), float(r[3])
            if quarter:
                for _ in range(q):
                    x, y = -y, x
            else:
                x, y = c * x - s * y, s * x + c * y
            r[2], r[3] = fnum(x + shift[0]), fnum(y + shift[1])
        elif t == "slider":
            r[2] = fnum(float(r[2]) + phi_deg)
        elif t == "spring" and quarter and q % 2 == 1:
            r[2], r[3] = r[3], r[2]
        elif t == "angle":
            r[1] = fnum(float(r[1]) + phi_deg)
        elif t == "sweep":
            r[1] = fnum(float(r[1]) + phi_deg)
            r[2] = fnum(float(r[2]) + phi_deg)
        out.append(r)
    return out


def reverse_links(recs):
    out = []
    for r in recs:
        r = r[:]
        if r[0] == "link":
            while len(r) < 8:
                r.append("pin")
            r = [x if x != "" else "pin" for x in r]
            r[2], r[3] = r[3], r[2]
            r[6], r[7] = r[7], r[6]
        out.append(r)
    return out


def shuffle(recs, rng):
    head = [r for r in recs if r[0] == "title"]
    rest = [r for r in recs if r[0] != "title"]
    rng.shuffle(rest)
    return head + rest


def simplifications(recs):
    """Yield (description, smaller case) candidates, one change each."""
    for i, r in enumerate(recs):
        t = r[0]
        if t == "spring":
            yield "drop spring at %s" % r[1], recs[:i] + recs[i + 1:]
        elif t == "modes":
            yield "drop modes record", recs[:i] + recs[i + 1:]
        elif t == "joint":
            m, J = _field(r, 4), _field(r, 5)
            if J is not None and float(J) != 0.0:
                yield "drop inertia at %s" % r[1], recs[:i] + [r[:5]] + recs[i + 1:]
            if m is not None and float(m) != 0.0:
                nr = r[:4] + (["0", J] if J is not None and float(J) != 0.0 else [])
                yield "drop mass at %s" % r[1], recs[:i] + [nr] + recs[i + 1:]
        elif t == "material" and _field(r, 4) is not None:
            yield "material %s Euler-Bernoulli" % r[1], recs[:i] + [r[:4]] + recs[i + 1:]
        elif t == "section" and _field(r, 4) is not None:
            yield "section %s default k" % r[1], recs[:i] + [r[:4]] + recs[i + 1:]
