#!/usr/bin/env python3
"""Random, valid, physically sensible tmfreq case files for the differential tester.

  python3 scripts/difftest/gen.py --out DIR [--seed S] [--cases N] [--kinds K1,K2,...]
      writes DIR/sS_IIII_KIND.csv (the cases run.py would test; a `#` comment at
      the top of each says how it was made)
  python3 scripts/difftest/gen.py --list-kinds

As a module: generate(seed, index, kinds=None) -> (text, meta).  Case `index` of
seed `seed` depends on nothing else (not on how many cases are asked, nor on
the Python hash seed): its random stream is random.Random("tmfreq-difftest
SEED INDEX KINDS").

What is generated, and why.  The cases are meant to be cases a user could
write, so that a disagreement is a bug and not an abuse of the model: steel,
aluminium or titanium links (about 30 % of cases Timoshenko, half of those
stubby, L/depth 4..12), rod, tube and rectangular sections with L/depth 15..150
(depth clamped to 3..80 mm), link lengths 8 mm and up within a ratio of 20
(beyond it the finite element cross-check loses accuracy on fine meshes, a
documented limit of the FEM, not of the TMM), lumped masses 0.03..5 link
masses, rotary inertias only where a fixed end can carry them, springs
scaled to the bending stiffness EI/L^3 of a neighbouring link (kx, ky
1/30..30 of it, isotropic in 40 % of cases so that the case can be turned by
any angle: springs are given in global axes), drives rigid (60 %), elastic
(30 %, 0.01..10 EI/L of the crank, sometimes with a flywheel) or free (10 %,
a mechanism).  Four-bars and six-bars keep their transmission angle away
from 0 and 180 deg (|cos mu| < 0.85, dyad angles sin > 0.4) so that no
reference configuration is near a dead centre, where the model is
ill-conditioned by nature (docs/stability.md).

Kinds (KINDS): fourbar, branch (a four-bar with a welded arm), slider,
slider2 (a slider-crank driving a second slider), sliderfix (welded slider end
with inertia and torsional spring), watt (Watt II six-bar), stephenson
(Stephenson III), portal (1-2 bay frames, maybe braced or on a roller), gable,
truss (Warren, pinned or welded), beamsprings (a beam on springs), lframe
(cantilevered L or T), free (an unsupported frame, or one hung on a pin).

Python 3 standard library only.
"""
import argparse
import math
import os
import random
import sys

KINDS = ["fourbar", "branch", "slider", "slider2", "sliderfix", "watt", "stephenson",
         "portal", "gable", "truss", "beamsprings", "lframe", "free"]
WEIGHTS = {"fourbar": 4, "branch": 3, "slider": 3, "slider2": 2, "sliderfix": 2, "watt": 2,
           "stephenson": 2, "portal": 2, "gable": 1, "truss": 1, "beamsprings": 1,
           "lframe": 1, "free": 1}


def fmt(x):
    return repr(float(x))


# ---------------------------------------------------------------- geometry
def rot(p, phi):
    c, s = math.cos(phi), math.sin(phi)
    return (c * p[0] - s * p[1], s * p[0] + c * p[1])


def add(p, q):
    return (p[0] + q[0], p[1] + q[1])


def sub(p, q):
    return (p[0] - q[0], p[1] - q[1])


def mul(p, a):
    return (p[0] * a, p[1] * a)


def norm(p):
    return math.hypot(p[0], p[1])


def polar(r, th):
    return (r * math.cos(th), r * math.sin(th))


def circ_int(p0, r0, p1, r1, s):
    """Intersection of two circles, on side s (+1 or -1) of p0->p1; None if none."""
    d = norm(sub(p1, p0))
    a = (r0 * r0 - r1 * r1 + d * d) / (2 * d)
    h2 = r0 * r0 - a * a
    if h2 <= 0:
        return None
    h = math.sqrt(h2)
    e = mul(sub(p1, p0), 1 / d)
    return add(add(p0, mul(e, a)), mul((-e[1], e[0]), s * h))


def sin_angle_at(p, q, r):
    """|sin| of the angle at q between q->p and q->r (keeps dyads away from toggle)."""
    u, v = sub(p, q), sub(r, q)
    return abs(u[0] * v[1] - u[1] * v[0]) / (norm(u) * norm(v))


# ---------------------------------------------------------------- materials, sections
def rand_material(rng, name, timo):
    kind = rng.choice(["steel", "steel", "alu", "ti"])
    if kind == "steel":
        E, rho, nu = rng.uniform(2.0e11, 2.1e11), rng.uniform(7750, 7900), 0.3
    elif kind == "alu":
        E, rho, nu = rng.uniform(6.8e10, 7.2e10), rng.uniform(2650, 2810), 0.33
    else:
        E, rho, nu = rng.uniform(1.10e11, 1.16e11), rng.uniform(4400, 4500), 0.34
    return {"name": name, "E": E, "rho": rho, "G": E / (2 * (1 + nu)) if timo else None}


def rand_section(rng, name, scale_len, stubby=False):
    """A rod, tube or rectangle with L/depth 15..150 (stubby: 4..12)."""
    depth = scale_len / (rng.uniform(4, 12) if stubby else rng.uniform(15, 150))
    depth = min(max(depth, 0.003), 0.08)
    shape = rng.choice(["rod", "tube", "rect"])
    if shape == "rod":
        A, I, k = math.pi * depth ** 2 / 4, math.pi * depth ** 4 / 64, 0.9
    elif shape == "tube":
        di = depth - 2 * depth * rng.uniform(0.06, 0.2)
        A = math.pi * (depth ** 2 - di ** 2) / 4
        I = math.pi * (depth ** 4 - di ** 4) / 64
        k = 0.53
    else:
        b = depth * rng.uniform(0.3, 3)
        A, I, k = b * depth, b * depth ** 3 / 12, 5.0 / 6.0
    return {"name": name, "A": A, "I": I, "k": k if rng.random() < 0.6 else None}


# ---------------------------------------------------------------- a case under construction
class Case:
    def __init__(self, rng, title):
        self.rng = rng
        self.title = title
        self.mats = []
        self.secs = []
        self.joints = {}   # name -> [x, y, mass, inertia]
        self.jorder = []
        self.ground = []
        self.links = []    # (name, joint_a, joint_b, material, section, end_a, end_b)
        self.drive = None  # (link, joint, stiffness or None)
        self.sliders = []
        self.springs = []
        self.extra = []
        self.meta = {"drive": None}
        self.timo = rng.random() < 0.3
        self.stubby = self.timo and rng.random() < 0.5
        self.isotropic = rng.random() < 0.4

    def joint(self, name, p, mass=0.0, inertia=0.0):
        self.joints[name] = [p[0], p[1], mass, inertia]
        self.jorder.append(name)

    def mat(self):
        n = "m%d" % len(self.mats)
        self.mats.append(rand_material(self.rng, n, self.timo))
        return n

    def sec(self, L):
        n = "s%d" % len(self.secs)
        self.secs.append(rand_section(self.rng, n, L, self.stubby))
        return n

    def L(self, a, b):
        ja, jb = self.joints[a], self.joints[b]
        return math.hypot(ja[0] - jb[0], ja[1] - jb[1])

    def link(self, name, a, b, enda="pin", endb="pin", mat=None, sec=None):
        if mat is None:
            mat = self.mats[0]["name"] if (self.mats and self.rng.random() < 0.6) else self.mat()
        if sec is None:
            sec = self.sec(self.L(a, b))
        self.links.append((name, a, b, mat, sec, enda, endb))

    def _link(self, name):
        for l in self.links:
            if l[0] == name:
                m = [x for x in self.mats if x["name"] == l[3]][0]
                s = [x for x in self.secs if x["name"] == l[4]][0]
                return l, m, s, self.L(l[1], l[2])
        raise KeyError(name)

    def link_len(self, name):
        return self._link(name)[3]

    def linkmass(self, name):
        _, m, s, L = self._link(name)
        return m["rho"] * s["A"] * L

    def stiff_scale(self, name):
        """(EA/L, EI/L^3, EI/L) of a link: N/m, N/m, N m/rad"""
        _, m, s, L = self._link(name)
        return m["E"] * s["A"] / L, m["E"] * s["I"] / L ** 3, m["E"] * s["I"] / L

    def has_fixed(self, j):
        return any((l[1] == j and l[5] == "fixed") or (l[2] == j and l[6] == "fixed")
                   for l in self.links)

    def add_masses(self, joints, p=0.6, inertia_p=0.5, ref_link=None):
        rng = self.rng
        ref = ref_link or self.links[0][0]
        mref, Lref = self.linkmass(ref), self.link_len(ref)
        for j in joints:
            if rng.random() < p:
                self.joints[j][2] = mref * 10 ** rng.uniform(-1.5, 0.7)
            if rng.random() < inertia_p and self.has_fixed(j):
                self.joints[j][3] = mref * Lref ** 2 * 10 ** rng.uniform(-3, -0.5)

    def spring(self, j, kx, ky, kt):
        if self.isotropic:
            ky = kx
        self.springs.append((j, kx, ky, kt))

    def add_springs(self, joints, p=0.25):
        rng = self.rng
        for j in joints:
            if rng.random() < p:
                ln = [l[0] for l in self.links if j in (l[1], l[2])][0]
                _, kb, kr = self.stiff_scale(ln)
                kx = kb * 10 ** rng.uniform(-1.5, 1.5) if rng.random() < 0.8 else 0.0
                ky = kb * 10 ** rng.uniform(-1.5, 1.5) if rng.random() < 0.8 else 0.0
                kt = kr * 10 ** rng.uniform(-2, 1) if rng.random() < 0.5 else None
                if not self.has_fixed(j):
                    kt = None  # kt acts on welded ends only (ignored with a warning)
                self.spring(j, kx, ky, kt)

    def lengths_ok(self, maxratio=20.0, minlen=0.008):
        Ls = [self.L(l[1], l[2]) for l in self.links]
        return min(Ls) >= minlen and max(Ls) / min(Ls) <= maxratio

    def rotate_all(self, phi, shift):
        for j in self.joints.values():
            j[0], j[1] = add(rot((j[0], j[1]), phi), shift)

    def text(self, header):
        out = ["# " + h for h in header]
        out.append("title, %s" % self.title)
        for m in self.mats:
            out.append("material, %s, %s, %s" % (m["name"], fmt(m["E"]), fmt(m["rho"]))
                       + ("" if m["G"] is None else ", " + fmt(m["G"])))
        for c in self.secs:
            out.append("section, %s, %s, %s" % (c["name"], fmt(c["A"]), fmt(c["I"]))
                       + ("" if c["k"] is None else ", " + fmt(c["k"])))
        for n in self.jorder:
            x, y, m, J = self.joints[n]
            s = "joint, %s, %s, %s" % (n, fmt(x), fmt(y))
            if m or J:
                s += ", " + fmt(m)
            if J:
                s += ", " + fmt(J)
            out.append(s)
        if self.ground:
            out.append("ground, " + ", ".join(self.ground))
        for l in self.links:
            out.append("link, %s, %s, %s, %s, %s, %s, %s" % l)
        for j, g in self.sliders:
            out.append("slider, %s, %s" % (j, fmt(g)))
        for j, kx, ky, kt in self.springs:
            out.append("spring, %s, %s, %s" % (j, fmt(kx), fmt(ky))
                       + ("" if kt is None else ", " + fmt(kt)))
        if self.drive:
            link, j, k = self.drive
            out.append("drive, %s, %s%s" % (link, j, "" if k is None else ", " + fmt(k)))
        out.extend(self.extra)
        return "\n".join(out) + "\n"


def pick_end(rng, p_fixed=0.3):
    return "fixed" if rng.random() < p_fixed else "pin"


def set_drive(c, crank, joint):
    """Rigid (60 %), elastic (30 %, maybe with a flywheel) or free (10 %)."""
    rng = c.rng
    r = rng.random()
    if r < 0.6:
        c.drive = (crank, joint, None)
        c.meta["drive"] = "rigid"
    elif r < 0.9:
        _, _, kr = c.stiff_scale(crank)
        c.drive = (crank, joint, kr * 10 ** rng.uniform(-2, 1))
        c.meta["drive"] = "elastic"
        if rng.random() < 0.4:
            c.joints[joint][3] = c.linkmass(crank) * c.link_len(crank) ** 2 * 10 ** rng.uniform(-2, 1)
    else:
        c.drive = (crank, joint, 0.0)
        c.meta["drive"] = "free"


# ---------------------------------------------------------------- four-bars
def fourbar_geom(rng, grashof):
    """(O2, A, B, O4, crank angle): a four-bar off its dead centres."""
    for _ in range(1000):
        d = rng.uniform(0.1, 0.6)
        a, b, cc = (d * rng.uniform(0.15, 1.4) for _ in range(3))
        Ls = sorted([a, b, cc, d])
        g = Ls[0] + Ls[3] - Ls[1] - Ls[2]
        if grashof and not g < -0.05 * d:
            continue
        if not grashof and not g > 0.05 * d:
            continue
        if grashof and rng.random() < 0.7 and a != Ls[0]:
            continue  # mostly crank-rockers (crank shortest)
        th = rng.uniform(0, 2 * math.pi)
        A = polar(a, th)
        O4 = (d, 0.0)
        e = norm(sub(O4, A))
        if abs((b * b + cc * cc - e * e) / (2 * b * cc)) > 0.85:
            continue  # transmission angle
        B = circ_int(A, b, O4, cc, rng.choice([1, -1]))
        if B is None or max(a, b, cc, d) / min(a, b, cc, d) > 15:
            continue
        return (0.0, 0.0), A, B, O4, th
    raise RuntimeError("no four-bar")


def gen_fourbar(rng, branch=False):
    grashof = rng.random() < 0.6
    O2, A, B, O4, th = fourbar_geom(rng, grashof)
    c = Case(rng, "random %s four-bar%s" % ("Grashof" if grashof else "non-Grashof",
                                           " with arm" if branch else ""))
    phi = rng.uniform(-math.pi, math.pi) if rng.random() < 0.5 else 0.0
    for n, p in (("O2", O2), ("A", A), ("B", B), ("O4", O4)):
        c.joint(n, p)
    c.ground = ["O2", "O4"]
    c.mat()
    c.link("crank", "O2", "A", pick_end(rng, 0.5), pick_end(rng, 0.15))
    c.link("coupler", "A", "B", pick_end(rng, 0.15), "fixed" if branch else pick_end(rng, 0.15))
    c.link("rocker", "B", "O4", pick_end(rng, 0.15), pick_end(rng, 0.1))
    if branch:
        var = rng.choice(["B", "mid", "rocker"])
        if var == "mid":
            # the coupler split at M, both halves and the arm welded there
            c.links = [l for l in c.links if l[0] != "coupler"]
            M = add(A, mul(sub(B, A), rng.uniform(0.3, 0.7)))
            c.joint("M", M)
            c.link("coup1", "A", "M", pick_end(rng, 0.15), "fixed")
            c.link("coup2", "M", "B", "fixed", pick_end(rng, 0.15))
            base = "M"
            dirn = math.atan2(B[1] - A[1], B[0] - A[0]) + rng.uniform(0.5, 2.6) * rng.choice([1, -1])
        elif var == "B":
            base = "B"
            dirn = math.atan2(B[1] - A[1], B[0] - A[0]) + rng.uniform(-1.2, 1.2)
        else:
            # the arm welded on the rocker at R
            c.links = [l for l in c.links if l[0] != "rocker"]
            R = add(B, mul(sub(O4, B), rng.uniform(0.3, 0.7)))
            c.joint("R", R)
            c.link("rock1", "B", "R", pick_end(rng, 0.15), "fixed")
            c.link("rock2", "R", "O4", "fixed", pick_end(rng, 0.1))
            base = "R"
            dirn = math.atan2(O4[1] - B[1], O4[0] - B[0]) + rng.uniform(0.5, 2.6) * rng.choice([1, -1])
        C = add(c.joints[base][:2], polar(norm(sub(B, A)) * rng.uniform(0.2, 0.9), dirn))
        c.joint("C", C)
        c.link("arm", base, "C", "fixed", pick_end(rng, 0.4))
        c.meta["branch"] = var
        c.add_masses(["C"], p=0.9, inertia_p=0.6, ref_link="arm")
    set_drive(c, "crank", "O2")
    c.add_masses(["A", "B"] + [j for j in ("M", "R") if j in c.joints], ref_link="crank")
    c.add_springs([j for j in c.joints if j not in c.ground], p=0.15)
    if phi:
        c.rotate_all(phi, (rng.uniform(-1, 1), rng.uniform(-1, 1)))
    c.meta["grashof"] = grashof
    return c


# ---------------------------------------------------------------- slider-cranks
def gen_slider(rng):
    for _ in range(1000):
        r = rng.uniform(0.02, 0.2)
        l = r * rng.uniform(2.2, 6)
        e = r * rng.uniform(-0.8, 0.8) if rng.random() < 0.6 else 0.0
        gam = rng.choice([0.0, 90.0, rng.uniform(-180, 180), rng.uniform(-180, 180)])
        g = math.radians(gam)
        u = (math.cos(g), math.sin(g))
        n = (-u[1], u[0])
        P0 = mul(n, e)
        th = rng.uniform(0, 2 * math.pi)
        A = polar(r, th)
        q = sub(A, P0)
        an = q[0] * n[0] + q[1] * n[1]
        au = q[0] * u[0] + q[1] * u[1]
        if l * l - an * an <= (0.3 * l) ** 2:
            continue  # rod too steep on the guide
        B = add(P0, mul(u, au + math.sqrt(l * l - an * an)))
        break
    c = Case(rng, "random slider-crank (offset %.3g, guide %.3g deg)" % (e, gam))
    c.joint("O2", (0.0, 0.0))
    c.joint("A", A)
    c.joint("B", B)
    c.ground = ["O2"]
    c.mat()
    c.link("crank", "O2", "A", pick_end(rng, 0.5), pick_end(rng, 0.15))
    c.link("rod", "A", "B", pick_end(rng, 0.15), pick_end(rng, 0.2))
    c.sliders.append(("B", gam + rng.choice([0, 0, 180, -180, 360])))
    set_drive(c, "crank", "O2")
    c.add_masses(["A"], ref_link="crank")
    if rng.random() < 0.8:
        c.joints["B"][2] = c.linkmass("rod") * 10 ** rng.uniform(-0.5, 1.2)
    if rng.random() < 0.3 and c.has_fixed("B"):
        c.joints["B"][3] = c.linkmass("rod") * l * l * 10 ** rng.uniform(-3, -1)
    c.add_springs(["A", "B"], p=0.15)
    c.meta["guide"] = gam
    c.meta["rl"] = (r, l)
    return c


def gen_slider2(rng):
    """A slider-crank whose slider drives a second slider through a link."""
    c = gen_slider(rng)
    B = tuple(c.joints["B"][:2])
    r, l = c.meta.pop("rl")
    for _ in range(1000):
        g2 = rng.uniform(-180, 180)
        if abs(math.sin(math.radians(g2 - c.meta["guide"]))) < 0.3:
            continue
        L2 = l * rng.uniform(0.5, 1.2)
        u2 = (math.cos(math.radians(g2)), math.sin(math.radians(g2)))
        D = add(B, polar(L2, rng.uniform(-math.pi, math.pi)))
        e = sub(D, B)
        if abs(e[0] * u2[1] - e[1] * u2[0]) / L2 < 0.4:
            continue  # link BD too close to guide 2
        break
    c.joint("D", D)
    c.link("link2", "B", "D", pick_end(rng, 0.2), pick_end(rng, 0.3))
    c.sliders.append(("D", g2))
    c.joints["D"][2] = c.linkmass("link2") * 10 ** rng.uniform(-0.5, 1)
    if c.has_fixed("D") and rng.random() < 0.5:
        c.joints["D"][3] = c.linkmass("link2") * L2 * L2 * 10 ** rng.uniform(-3, -1)
    c.add_springs(["D"], p=0.3)
    c.title = "random double slider"
    return c


def gen_sliderfix(rng):
    """A slider-crank with a welded slider end, inertia and torsional spring there."""
    c = gen_slider(rng)
    c.meta.pop("rl")
    c.links = [l if l[0] != "rod" else l[:6] + ("fixed",) for l in c.links]
    c.joints["B"][3] = c.linkmass("rod") * c.L("A", "B") ** 2 * 10 ** rng.uniform(-3, -0.5)
    _, kb, kr = c.stiff_scale("rod")
    c.springs = [s for s in c.springs if s[0] != "B"]
    c.spring("B", kb * 10 ** rng.uniform(-1, 1) if rng.random() < 0.5 else 0.0,
             kb * 10 ** rng.uniform(-1, 1) if rng.random() < 0.5 else 0.0, kr * 10 ** rng.uniform(-1, 1))
    if rng.random() < 0.5:
        c.extra.append("modes, %d" % rng.choice([3, 5, 7]))
    c.title = "random slider-crank, welded slider end with kt"
    return c


# ---------------------------------------------------------------- six-bars
def gen_watt(rng):
    for _ in range(2000):
        O2, A, B, O4, th = fourbar_geom(rng, rng.random() < 0.7)
        e = norm(sub(B, O4)) * rng.uniform(0.4, 1.2)
        dB = math.atan2(B[1] - O4[1], B[0] - O4[0])
        C = add(O4, polar(e, dB + rng.uniform(0.6, 2.6) * rng.choice([1, -1])))
        f = norm(sub(B, A)) * rng.uniform(0.6, 1.5)
        D = add(C, polar(f, rng.uniform(-math.pi, math.pi)))
        O6 = add(D, polar(f * rng.uniform(0.5, 1.2), rng.uniform(-math.pi, math.pi)))
        if sin_angle_at(C, D, O6) < 0.4:
            continue
        if norm(sub(O6, O4)) < 0.3 * f or norm(sub(O6, O2)) < 0.2 * f:
            continue
        break
    c = Case(rng, "random Watt II six-bar")
    for n, p in (("O2", O2), ("A", A), ("B", B), ("O4", O4), ("C", C), ("D", D), ("O6", O6)):
        c.joint(n, p)
    c.ground = ["O2", "O4", "O6"]
    c.mat()
    c.link("crank", "O2", "A", pick_end(rng, 0.5), "pin")
    c.link("coupler1", "A", "B")
    style = rng.choice(["star", "triangle"])
    sec = c.sec(norm(sub(B, O4)))
    if style == "star":
        c.joint("T", mul(add(add(B, O4), C), 1 / 3))
        c.link("tern_b", "T", "B", "fixed", "pin", sec=sec)
        c.link("tern_o", "T", "O4", "fixed", "pin", sec=sec)
        c.link("tern_c", "T", "C", "fixed", "pin", sec=sec)
    else:
        c.link("tri_bo", "B", "O4", "fixed", "pin", sec=sec)
        c.link("tri_oc", "O4", "C", "pin", "fixed", sec=sec)
        c.link("tri_cb", "C", "B", "fixed", "fixed", sec=sec)
    c.link("coupler2", "C", "D")
    c.link("rocker2", "D", "O6", pick_end(rng, 0.1), pick_end(rng, 0.1))
    set_drive(c, "crank", "O2")
    c.add_masses(["A", "B", "C", "D"] + (["T"] if style == "star" else []), ref_link="coupler1")
    c.add_springs(["A", "B", "C", "D"], p=0.1)
    c.meta["style"] = style
    return c


def gen_stephenson(rng):
    for _ in range(2000):
        O2, A, B, O4, th = fourbar_geom(rng, rng.random() < 0.7)
        b = norm(sub(B, A))
        dAB = math.atan2(B[1] - A[1], B[0] - A[0])
        E = add(A, polar(b * rng.uniform(0.4, 1.0), dAB + rng.uniform(0.5, 1.5) * rng.choice([1, -1])))
        f = b * rng.uniform(0.6, 1.4)
        F = add(E, polar(f, rng.uniform(-math.pi, math.pi)))
        O6 = add(F, polar(f * rng.uniform(0.5, 1.2), rng.uniform(-math.pi, math.pi)))
        if sin_angle_at(E, F, O6) < 0.4:
            continue
        if min(norm(sub(O6, O4)), norm(sub(O6, O2))) < 0.3 * f:
            continue
        break
    c = Case(rng, "random Stephenson III six-bar")
    for n, p in (("O2", O2), ("A", A), ("B", B), ("O4", O4), ("E", E), ("F", F), ("O6", O6)):
        c.joint(n, p)
    c.ground = ["O2", "O4", "O6"]
    c.mat()
    c.link("crank", "O2", "A", pick_end(rng, 0.5), "pin")
    style = rng.choice(["star", "triangle"])
    sec = c.sec(b)
    if style == "triangle":
        c.link("tri_ab", "A", "B", "fixed", "fixed", sec=sec)
        c.link("tri_be", "B", "E", "fixed", "fixed", sec=sec)
        c.link("tri_ea", "E", "A", "fixed", "fixed", sec=sec)
    else:
        c.joint("T", mul(add(add(A, B), E), 1 / 3))
        c.link("st_a", "T", "A", "fixed", "pin", sec=sec)
        c.link("st_b", "T", "B", "fixed", "pin", sec=sec)
        c.link("st_e", "T", "E", "fixed", "pin", sec=sec)
    c.link("rocker", "B", "O4")
    c.link("dyad1", "E", "F")
    c.link("dyad2", "F", "O6", pick_end(rng, 0.1), pick_end(rng, 0.1))
    set_drive(c, "crank", "O2")
    c.add_masses(["A", "B", "E", "F"] + (["T"] if style == "star" else []), ref_link="rocker")
    c.add_springs(["A", "B", "E", "F"], p=0.1)
    c.meta["style"] = style
    return c


# ---------------------------------------------------------------- structures
def gen_portal(rng):
    c = Case(rng, "random portal frame")
    h1 = rng.uniform(0.3, 2.0)
    h2 = h1 * rng.uniform(0.6, 1.5)
    span = h1 * rng.uniform(0.5, 2.5)
    bays = rng.choice([1, 1, 2])
    base2 = rng.uniform(-0.2, 0.2) * h1 if rng.random() < 0.3 else 0.0
    tops, bases = [], []
    for i in range(bays + 1):
        hy = h1 if i == 0 else (h2 if i == bays else 0.5 * (h1 + h2))
        yb = base2 * i / bays
        c.joint("G%d" % i, (i * span, yb))
        c.joint("T%d" % i, (i * span, yb + hy))
        bases.append("G%d" % i)
        tops.append("T%d" % i)
    c.ground = bases[:]
    c.mat()
    csec = c.sec(h1)
    bsec = c.sec(span) if rng.random() < 0.5 else csec
    for i in range(bays + 1):
        c.link("col%d" % i, "G%d" % i, "T%d" % i, pick_end(rng, 0.7), pick_end(rng, 0.8), sec=csec)
    for i in range(bays):
        c.link("beam%d" % i, "T%d" % i, "T%d" % (i + 1), pick_end(rng, 0.8), pick_end(rng, 0.8), sec=bsec)
    if rng.random() < 0.3:
        c.link("brace", "G0", "T1", "pin", "pin")
    c.add_masses(tops, p=0.5, ref_link="beam0")
    c.add_springs(tops, p=0.2)
    if rng.random() < 0.3:
        g = bases[-1]  # a roller instead of a ground
        c.ground.remove(g)
        c.sliders.append((g, rng.choice([0.0, 180.0, rng.uniform(-30, 30)])))
    return c


def gen_gable(rng):
    c = Case(rng, "random gable frame")
    h = rng.uniform(0.4, 2.0)
    span = h * rng.uniform(0.8, 2.5)
    rise = span * rng.uniform(0.1, 0.4)
    c.joint("G1", (0.0, 0.0))
    c.joint("T1", (0.0, h))
    c.joint("R", (span / 2 * rng.uniform(0.8, 1.2), h + rise))
    c.joint("T2", (span, h))
    c.joint("G2", (span, 0.0))
    c.ground = ["G1", "G2"]
    c.mat()
    sec = c.sec(h)
    c.link("col1", "G1", "T1", pick_end(rng, 0.6), pick_end(rng, 0.8), sec=sec)
    c.link("raf1", "T1", "R", pick_end(rng, 0.8), pick_end(rng, 0.7))
    c.link("raf2", "R", "T2", pick_end(rng, 0.7), pick_end(rng, 0.8))
    c.link("col2", "T2", "G2", pick_end(rng, 0.8), pick_end(rng, 0.6), sec=sec)
    if rng.random() < 0.4:
        c.link("tie", "T1", "T2")
    c.add_masses(["T1", "R", "T2"], p=0.5, ref_link="raf1")
    c.add_springs(["T1", "R", "T2"], p=0.2)
    return c


def gen_truss(rng):
    c = Case(rng, "random Warren truss")
    n = rng.choice([2, 3, 4])
    pw = rng.uniform(0.2, 1.0)
    ht = pw * rng.uniform(0.5, 1.2)
    for i in range(n + 1):
        c.joint("L%d" % i, (i * pw, 0.0))
    for i in range(n):
        c.joint("U%d" % i, ((i + 0.5) * pw, ht))
    c.mat()
    s1 = c.sec(pw)
    s2 = c.sec(pw) if rng.random() < 0.5 else s1
    welded = rng.random() < 0.3
    e = "fixed" if welded else "pin"
    for i in range(n):
        c.link("bot%d" % i, "L%d" % i, "L%d" % (i + 1), e, e, sec=s1)
        c.link("d%da" % i, "L%d" % i, "U%d" % i, e, e, sec=s2)
        c.link("d%db" % i, "U%d" % i, "L%d" % (i + 1), e, e, sec=s2)
    for i in range(n - 1):
        c.link("top%d" % i, "U%d" % i, "U%d" % (i + 1), e, e, sec=s1)
    c.ground = ["L0"]
    if rng.random() < 0.6:
        c.sliders.append(("L%d" % n, rng.choice([0.0, 180.0, rng.uniform(-20, 20)])))
    else:
        c.ground.append("L%d" % n)
    c.add_masses(["L%d" % i for i in range(1, n)] + ["U%d" % i for i in range(n)], p=0.4, ref_link="bot0")
    c.add_springs(["U0"], p=0.3)
    c.meta["welded"] = welded
    return c


def gen_beamsprings(rng):
    c = Case(rng, "random beam on springs")
    nseg = rng.choice([1, 2, 3])
    L = rng.uniform(0.2, 1.5)
    ang = rng.uniform(-math.pi, math.pi) if rng.random() < 0.5 else 0.0
    xs = sorted([0.0, L] + [L * rng.uniform(0.2, 0.8) for _ in range(nseg - 1)])
    for i, x in enumerate(xs):
        c.joint("J%d" % i, polar(x, ang))
    c.mat()
    sec = c.sec(L)
    for i in range(nseg):
        c.link("b%d" % i, "J%d" % i, "J%d" % (i + 1), "fixed" if i > 0 else pick_end(rng, 0.5),
               "fixed" if i < nseg - 1 else pick_end(rng, 0.5), sec=sec)
    mode = rng.choice(["springs", "clamp+spring", "pin+spring"])
    _, kb, kr = c.stiff_scale("b0")
    if mode == "clamp+spring":
        c.ground = ["J0"]
        c.links[0] = c.links[0][:5] + ("fixed", c.links[0][6])
    elif mode == "pin+spring":
        c.ground = ["J0"]
    for i in range(len(xs)):
        j = "J%d" % i
        if j in c.ground:
            continue
        if rng.random() < 0.7 or (not c.ground and i == 0) or i == len(xs) - 1:
            kt = kr * 10 ** rng.uniform(-1, 1) if (rng.random() < 0.5 and c.has_fixed(j)) else None
            c.spring(j, kb * 10 ** rng.uniform(-1, 2), kb * 10 ** rng.uniform(-1, 2), kt)
    c.add_masses([j for j in c.joints if j not in c.ground], p=0.5, ref_link="b0")
    return c


def gen_lframe(rng):
    c = Case(rng, "random L-frame / cantilever arm")
    L1 = rng.uniform(0.2, 1.2)
    L2 = L1 * rng.uniform(0.3, 1.5)
    a1 = rng.uniform(-math.pi, math.pi)
    a2 = a1 + rng.uniform(0.4, 2.7) * rng.choice([1, -1])
    P1 = polar(L1, a1)
    c.joint("G", (0.0, 0.0))
    c.joint("K", P1)
    c.joint("P", add(P1, polar(L2, a2)))
    c.ground = ["G"]
    c.mat()
    c.link("leg1", "G", "K", "fixed", "fixed")
    c.link("leg2", "K", "P", rng.choice(["fixed", "fixed", "pin"]), pick_end(rng, 0.5))
    if rng.random() < 0.4:
        c.joint("Q", add(P1, polar(L2 * rng.uniform(0.4, 1.2), a2 + rng.uniform(0.5, 2.0))))
        c.link("leg3", "K", "Q", "fixed", pick_end(rng, 0.3))
        c.add_masses(["Q"], p=0.7, ref_link="leg3")
    c.add_masses(["K", "P"], p=0.7, ref_link="leg2")
    c.add_springs(["K", "P"], p=0.3)
    return c


def gen_free(rng):
    c = Case(rng, "random free frame (no ground)")
    L1 = rng.uniform(0.2, 1.0)
    L2 = L1 * rng.uniform(0.4, 1.5)
    c.joint("A", (0.0, 0.0))
    c.joint("B", (L1, 0.0))
    c.joint("C", add((L1, 0.0), polar(L2, rng.uniform(0.5, 2.6))))
    c.mat()
    c.link("ab", "A", "B", pick_end(rng, 0.3), "fixed")
    c.link("bc", "B", "C", rng.choice(["fixed", "fixed", "pin"]), pick_end(rng, 0.3))
    if rng.random() < 0.4:
        c.link("ca", "C", "A", pick_end(rng), pick_end(rng))
    c.add_masses(["A", "B", "C"], p=0.5, ref_link="ab")
    if rng.random() < 0.3:
        c.ground = ["A"]  # hung on one joint
        c.joints["A"][2] = c.joints["A"][3] = 0.0  # a mass there would be ignored with a warning
    c.rotate_all(rng.uniform(-math.pi, math.pi), (rng.uniform(-1, 1), rng.uniform(-1, 1)))
    return c


GEN = {"fourbar": lambda r: gen_fourbar(r, False), "branch": lambda r: gen_fourbar(r, True),
       "slider": gen_slider, "slider2": gen_slider2, "sliderfix": gen_sliderfix,
       "watt": gen_watt, "stephenson": gen_stephenson, "portal": gen_portal, "gable": gen_gable,
       "truss": gen_truss, "beamsprings": gen_beamsprings, "lframe": gen_lframe, "free": gen_free}


def parse_kinds(s):
    if not s:
        return list(KINDS)
    ks = [k.strip() for k in s.split(",") if k.strip()]
    bad = [k for k in ks if k not in GEN]
    if bad:
        raise ValueError("unknown kind(s) %s (known: %s)" % (", ".join(bad), ", ".join(KINDS)))
    return ks


def generate(seed, index, kinds=None):
    """Case `index` of `seed`: (text, meta)."""
    kinds = list(kinds or KINDS)
    rng = random.Random("tmfreq-difftest %d %d %s" % (seed, index, ",".join(kinds)))
    kind = rng.choices(kinds, weights=[WEIGHTS[k] for k in kinds])[0]
    for _ in range(200):
        c = GEN[kind](rng)
        if c.lengths_ok():
            break
    else:
        raise RuntimeError("cannot make a %s case" % kind)
    Ls = [c.L(l[1], l[2]) for l in c.links]
    c.meta.pop("rl", None)
    c.meta.update(kind=kind, seed=seed, index=index, timo=c.timo, stubby=c.stubby,
                  has_drive=c.drive is not None, nlinks=len(c.links),
                  len_ratio=max(Ls) / min(Ls),
                  fixed_ends=sum((l[5] == "fixed") + (l[6] == "fixed") for l in c.links),
                  springs=len(c.springs), kinds=",".join(kinds))
    header = ["difftest case: seed %d, case %d, kind %s (scripts/difftest/gen.py)" % (seed, index, kind)]
    return c.text(header), c.meta


def main(argv=None):
    ap = argparse.ArgumentParser(description="Random valid tmfreq cases (see the module docstring).")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cases", type=int, default=40)
    ap.add_argument("--kinds", default="", help="comma-separated kinds (default: all)")
    ap.add_argument("--out", help="directory to write the cases to")
    ap.add_argument("--list-kinds", action="store_true")
    a = ap.parse_args(argv)
    if a.list_kinds:
        print("\n".join(KINDS))
        return 0
    if not a.out:
        ap.error("--out DIR is needed")
    try:
        kinds = parse_kinds(a.kinds)
    except ValueError as e:
        ap.error(str(e))
    os.makedirs(a.out, exist_ok=True)
    for i in range(a.cases):
        text, meta = generate(a.seed, i, kinds)
        with open(os.path.join(a.out, "s%d_%04d_%s.csv" % (a.seed, i, meta["kind"])), "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
