#!/usr/bin/env python3
"""Random differential test of tmfreq: the transfer matrix method (TMM) against
the finite element model (FEM) of the same binary, and against itself.

  python3 scripts/difftest/run.py [--bin PATH] [--seed S] [--cases N]
                                  [--kinds K1,K2,...] [--out DIR] [--jobs J]

Defaults: --bin build/tmfreq (relative to the top of the repository), --seed 1,
--cases 40 (30 to 50 s on one core), all kinds (gen.py --list-kinds),
--out /tmp/tmfreq-difftest, --jobs 1.  Exit status 0 when nothing was flagged,
1 when something was, 2 on a usage error.  Each case is made by gen.py from
(seed, index) alone, and every random choice of the runner comes from
(seed, index) too, so a run is repeatable and a failing case can be rerun
alone with --seed S --first I --cases 1.  For each flagged case, OUT/sS_IIII_KIND/
holds case.csv, a reduced case (reduced.csv: optional records removed one at
a time while the same check still fails), the variant cases the failing
commands read, and report.txt (each flag, expected vs got, every command with
its exit status, stdout and stderr).  OUT/results.jsonl has one line per case
(measured numbers included) and OUT/summary.txt the totals.

What is checked on every case, and why the tolerances are what they are
------------------------------------------------------------------------
TOL_ROOT = 1e-10 is the tool's default --tol: a reported frequency lies in a
certified bracket of relative width TOL_ROOT, so two solves of one
well-conditioned root may differ by up to 2e-10.  On top of that, soft modes
lose digits to roundoff: a mechanism mode held only by the bending of links
with a fixed end, or by a soft drive spring, is not split off by the engine's
stiff/soft basis and scatters between equivalent formulations, more as the
drive spring is softer and the welded links stiffer in bending (measured on
two six-bars: 10-20 times per decade of drive stiffness; gone when the welded
links' I is divided by 10 to 100); docs/stability.md ("Limits that remain")
gives up to 6e-10.  So TOL_SAME =
1e-9 is what two TMM solves of the same physical problem must agree to; it is
also the allowance for TMM above FEM (UPPER_ALLOW).  Soft modes beyond it are
flagged on purpose: on 0.1.0 about 1 % of the cases (six-bars whose welded
ternary link meets a soft drive spring, mode 1 below 1 Hz) show 1e-9..1e-8,
with errors up to 4e-9 against a 60-digit reference (scripts/refs/mpref.py);
such a flag is recognised by its mode (the lowest), its case (elastic drive,
welded links), a difference that stays at --tol 1e-14, and several checks
(rotation, rewrite, sweeprow, fmax, upper) firing together.

exit       every command on a valid case exits 0 (check, freq, compare, sweep,
           --method fem, --fmax, and the rewritten cases).
modes      `freq --modes 8` lists 8 modes, numbered 1..8, with both methods;
           sweeps list 4 per row, and their angles are FROM, FROM+STEP, ..., TO.
zeros      the zero-frequency-mode note gives the same count for the TMM and
           for every FEM mesh (rigid-body and mechanism modes).
band       the TMM frequency lies in the band of the Richardson extrapolation
           of three nested FEM meshes N, 2N, 4N (16/32/64 elements per link,
           fewer on many-link cases so that the model stays under ~1000 DOF).
           Bending modes of Euler-Bernoulli elements converge like h^4 (next
           term h^6); axial motion (linear elements) and Timoshenko shear
           (interdependent interpolation) like h^2, next h^4.  The limit is
           fitted both ways through the three meshes, F24 and F46, and the
           band is [min, max] widened by BAND_FRAC = 5 % of the extrapolation
           correction |f_4N - F| (the first neglected term of the expansion is
           a small part of the correction once the observed rate
           r = (f_N - f_2N)/(f_2N - f_4N) is asymptotic) plus BAND_FLOOR =
           2e-9 (TOL_SAME, plus the FEM's own roundoff, which the fit
           amplifies by at most 1.9: the sum of the |weights| of f_N, f_2N,
           f_4N is 1.89 for F24 and 1.17 for F46).  The fit is used only where the sequence is
           asymptotic (r >= 3.5, i.e. rate above h^1.8) or converged (steps
           below 1e-10); elsewhere (a coarse mesh before the asymptotic range,
           mostly high modes of many-link cases) the mode is counted as "not
           asymptotic" and only the `far` test applies.  A mode outside its
           band is checked again on the next finer triple (2N, 4N, 8N) before
           it is flagged: a Timoshenko mode mixes h^2 (shear) and h^4
           (bending) terms whose balance shifts with the mesh, so a coarse
           triple can look asymptotic at p = 3.6 and still be 1e-7 off (a
           Stephenson six-bar's mode 8: 10/20/40 elements gave a band 1.1e-7
           above the TMM, 40/80/160 a (2,4) limit 6e-12 from it).
far        |f_4N - f_TMM| <= 1e-2 f_TMM: a gross mismatch (a missed or doubled
           mode) even where the band cannot be fitted; 1e-2 is far above the
           discretisation error of 4+ elements per half-wave.
monotone   Euler-Bernoulli cases: f_N >= f_2N >= f_4N (within 1e-9): the
           meshes are nested and consistent mass makes the FEM a Rayleigh-Ritz
           method, so refinement can only lower each frequency.
upper      Euler-Bernoulli cases: f_TMM <= f_FEM (1 + UPPER_ALLOW) on every
           mesh and along an FEM sweep (8..24 elements per link, every third
           angle of the TMM sweep and the last): Rayleigh-Ritz bounds the exact
           frequencies from above.
compare    `compare --elements 2N` (the middle mesh) lists the same TMM and FEM
           frequencies as `freq` and `freq --method fem --elements 2N` (within
           TOL_SAME; measured: identical).
fmax       `freq --fmax F`, F between two modes, lists exactly the modes below
           F with both methods (the FEM against its own `--modes` list).
threads    `sweep --threads 1` and `--threads 2` are byte-identical, stdout
           and stderr (documented: the output does not depend on the threads).
sweeprow   sweep rows (12 spread over the sweep, the first continued one and
           the last among them) agree with `freq --angle A` within TOL_SAME:
           a row is solved from the previous angle's roots, `freq` afresh
           (on 0.1.0 this finds rows 7.5e-9 off on a soft mode beside a heavy
           joint mass, where `freq` is exact to 1e-13: README).
rotation   the whole case rigidly rotated and shifted (joints, slider guides;
           anisotropic springs are in global axes, so those cases are turned
           by exact quarter turns with kx, ky swapped) gives the same
           frequencies within TOL_SAME, and the same zero-mode count: twice at
           the reference configuration, once at another crank angle, and at
           --tol 1e-14 (the formulation's own scatter, not the root search's).
rewrite    the same for the links written end B to end A, and for the records
           shuffled.

Known, accepted limits that are not flagged, and how they are avoided
---------------------------------------------------------------------
- Timoshenko FEM converges like h^2 where shear matters, and its
  interdependent interpolation depends on the element length, so the meshes
  are not nested: `monotone` and `upper` are not applied to cases with
  Timoshenko links; `band` uses the h^2/h^4 fit (F24) there as for axial
  modes, and `far` applies.
- FEM roundoff on very soft modes and strongly graded meshes: when the FEM
  prints its "eigensolver's roundoff" warning, its numbers may be wrong
  (documented, README "Honest caveats"); `band`, `upper` and `monotone`
  skip that mesh (counted as "skipped: fem roundoff") and the FEM sweep's
  `upper` and `far` tests are skipped for the whole sweep.
- Soft modes scattering by up to the documented ~6e-10 (above): covered by
  TOL_SAME (beyond 1e-9 they are flagged).  The measured scatter of every mode
  is kept in results.jsonl and summarised, so a drift of that limit shows
  even below the flag threshold.

Python 3 standard library only.
"""
import argparse
import concurrent.futures
import json
import math
import os
import random
import shutil
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
TOP = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
sys.dont_write_bytecode = True  # no __pycache__ in the source tree

import gen  # noqa: E402
import tmcase  # noqa: E402
from tmtool import Tool, fit3, parse_check, parse_freq, parse_table, roundoff_warned, zeros  # noqa: E402

TOL_ROOT = 1e-10
TOL_SAME = 1e-9
UPPER_ALLOW = 1e-9
BAND_FRAC = 0.05
BAND_FLOOR = 2e-9
FAR = 1e-2
MONO_ALLOW = 1e-9
NMODES = 8
SWEEP_MODES = 4
SWEEP_FEM_STRIDE = 3
SWEEPROW_ROWS = 12


def rel(a, b):
    return abs(a - b) / abs(b) if b else abs(a - b)


def meshes(nlinks):
    """Three nested meshes, finest at most 64 per link and ~1000 DOF in all."""
    n3 = 64
    while nlinks * n3 * 3 > 1000 and n3 > 16:
        n3 -= 8
    n3 -= n3 % 4
    return [n3 // 4, n3 // 2, n3]


def sweep_elements(nlinks):
    """Elements per link of the FEM sweep: 8..24, about 300 DOF in all."""
    return max(8, min(24, 300 // (3 * nlinks)))


class Flag:
    def __init__(self, check, msg, runs, expected=None, got=None):
        self.check, self.msg, self.runs = check, msg, list(runs)
        self.expected, self.got = expected, got

    def line(self):
        return "%s: %s" % (self.check, self.msg)


class CaseTest:
    """All checks on one case text.  params (the random choices: crank angle,
    sweep range, rotations) are drawn once per case and reused unchanged when
    the reducer reruns a check group on a smaller case."""

    GROUPS = ["check", "block", "compare", "fmax", "angle_block", "sweep", "rewrite"]

    def __init__(self, tool, text, meta, params=None):
        self.tool, self.text, self.meta = tool, text, meta
        self.recs = tmcase.parse(text)
        self.timo = any(r[0] == "material" and len(r) > 4 and r[4] != "" for r in self.recs)
        self.nlinks = sum(1 for r in self.recs if r[0] == "link")
        self.Ns = meshes(self.nlinks)
        self.Nc = self.Ns[1]        # compare and --fmax: the middle mesh (its freq run is shared)
        self.Nsw = sweep_elements(self.nlinks)
        self.flags = []
        self.stats = {}
        self.params = params
        self.ck = None

    # -------------------------------------------------------------- helpers
    def flag(self, check, msg, runs, expected=None, got=None):
        self.flags.append(Flag(check, msg, runs, expected, got))

    def run(self, command, args, text=None):
        return self.tool.run(command, self.text if text is None else text, args)

    def ok(self, r, what):
        """True when run r exited 0; else flags `exit`."""
        if r.rc == 0:
            return True
        self.flag("exit", "%s exited %s: %s" % (what, r.rc, r.err.strip()[-300:]), [r], "0", str(r.rc))
        return False

    def freq(self, args, text=None, what="freq"):
        r = self.run("freq", ["--modes", NMODES] + list(args), text)
        if not self.ok(r, what):
            return r, None
        fs = parse_freq(r.out)
        if fs is None:
            self.flag("modes", "%s: output is not a mode,freq_hz table" % what, [r])
        return r, fs

    def make_params(self, seed, index):
        rng = random.Random("tmfreq-difftest run %d %d" % (seed, index))
        p = {}
        ck = self.ck
        rotatable = tmcase.rotatable(self.recs)
        p["rot"] = []
        for _ in range(2):
            phi = rng.uniform(-180, 180) if rotatable else float(rng.choice([90, 180, 270]))
            p["rot"].append((phi, (rng.uniform(-2, 2), rng.uniform(-2, 2))))
        p["shuffle"] = rng.randrange(1 << 30)
        p["angle"] = None
        if ck and ck["drive"] and ck["mobility"] == 1 and ck["range"] is not None:
            if ck["range"] == "full":
                a = rng.uniform(0, 360)
                sfrom = rng.choice([0.0, rng.uniform(-180, 180)])
                sto, step = sfrom + 360.0, rng.choice([10.0, 15.0, 7.5])
            else:
                lo, hi = ck["range"]
                w = hi - lo
                a = rng.uniform(lo + 0.1 * w, hi - 0.1 * w)
                sfrom, sto = lo + 0.05 * w, hi - 0.05 * w
                step = float("%.6g" % ((sto - sfrom) / rng.choice([12, 17, 24])))
            if rng.random() < 0.3:
                sfrom, sto, step = sto, sfrom, -step
            p["angle"] = float("%.12g" % a)
            p["angle_block"] = rng.random() < 0.5
            p["sweep"] = ("%.10g" % sfrom, "%.10g" % sto, "%.10g" % step)
        self.params = p

    # -------------------------------------------------------------- groups
    def g_check(self):
        r = self.run("check", [])
        if self.ok(r, "check"):
            self.ck = parse_check(r.out)

    @staticmethod
    def band_of(fa, fb, fc, ft):
        """The `band` classification of one mode from three nested meshes:
        (kind, band or None, extra row fields)."""
        d1, d2 = fa - fb, fb - fc
        if abs(d1) <= 1e-10 * ft and abs(d2) <= 1e-10 * ft:
            return "converged", (fc, fc, BAND_FLOOR * ft), {}
        if d1 > 0 and d2 > 0 and d1 >= 3.5 * d2:
            p = math.log2(d1 / d2)
            f24, f46 = fit3(fa, fb, fc, (2, 4)), fit3(fa, fb, fc, (4, 6))
            fext = f46 if p > 3.6 else f24
            return "fit", (min(f24, f46), max(f24, f46), BAND_FRAC * abs(fc - fext) + BAND_FLOOR * ft), \
                dict(p=p, f24=f24, f46=f46, fext=fext)
        return "not asymptotic", None, {}

    def g_block(self, angle=None):
        """TMM and three FEM meshes at one configuration: modes, zeros, band,
        far, monotone, upper."""
        aa = [] if angle is None else ["--angle", repr(angle)]
        tag = "ref" if angle is None else "angle %s" % repr(angle)
        rt, tmm = self.freq(aa, what="tmm freq (%s)" % tag)
        if tmm is None:
            return None
        if len(tmm) != NMODES:
            self.flag("modes", "tmm lists %d modes, asked %d (%s)" % (len(tmm), NMODES, tag),
                      [rt], NMODES, len(tmm))
        ztmm = zeros(rt.err)
        Ns = self.Ns
        fems, warned, runs = [], [], []
        for N in Ns:
            rf, ff = self.freq(aa + ["--method", "fem", "--elements", N], what="fem N=%d (%s)" % (N, tag))
            if ff is None:
                return tmm
            runs.append(rf)
            fems.append(ff)
            warned.append(roundoff_warned(rf.err))
            if len(ff) != len(tmm):
                self.flag("modes", "fem N=%d lists %d modes, tmm %d (%s)" % (N, len(ff), len(tmm), tag),
                          [rt, rf], len(tmm), len(ff))
                return tmm
            zf = zeros(rf.err)
            if zf != ztmm:
                self.flag("zeros", "zero-frequency modes: tmm %d, fem N=%d %d (%s)" % (ztmm, N, zf, tag),
                          [rt, rf], ztmm, zf)
        st = self.stats.setdefault("block", {})
        rows = []
        for i, ft in enumerate(tmm):
            fa, fb, fc = (f[i] for f in fems)
            d1, d2 = fa - fb, fb - fc
            row = {"mode": i + 1, "tmm": ft, "fem": [fa, fb, fc], "Ns": Ns}
            allruns = [rt] + runs
            if rel(fc, ft) > FAR:
                self.flag("far", "mode %d: tmm %.15g, fem N=%d %.15g (rel %.2e > %g) (%s)"
                          % (i + 1, ft, Ns[2], fc, (fc - ft) / ft, FAR, tag), allruns, ft, fc)
            if not self.timo:
                for k, N in enumerate(Ns):
                    if warned[k]:
                        continue
                    f = fems[k][i]
                    if ft > f * (1 + UPPER_ALLOW):
                        self.flag("upper", "mode %d: tmm %.15g above fem N=%d %.15g (rel %.2e > %g) (%s)"
                                  % (i + 1, ft, N, f, (ft - f) / ft, UPPER_ALLOW, tag),
                                  [rt, runs[k]], "tmm <= %.15g" % f, ft)
                        break
                for k in range(2):
                    if warned[k] or warned[k + 1]:
                        continue
                    if fems[k + 1][i] > fems[k][i] * (1 + MONO_ALLOW):
                        self.flag("monotone", "mode %d: fem N=%d %.15g above N=%d %.15g (%s)"
                                  % (i + 1, Ns[k + 1], fems[k + 1][i], Ns[k], fems[k][i], tag),
                                  [runs[k], runs[k + 1]], "<= %.15g" % fems[k][i], fems[k + 1][i])
                row["upper_margin"] = min((f[i] - ft) / ft for k, f in enumerate(fems) if not warned[k]) \
                    if not all(warned) else None
            if any(warned):
                row["band"] = "skipped: fem roundoff"
            else:
                kind, band, extra = self.band_of(fa, fb, fc, ft)
                row["band"] = kind
                row.update(extra)
            if row["band"] in ("converged", "fit"):
                lo, hi, tol = band
                out = max(lo - tol - ft, ft - hi - tol, 0.0)
                if out > 0:
                    # confirm on the next finer triple before flagging
                    N8 = 2 * Ns[2]
                    r8, f8 = self.freq(aa + ["--method", "fem", "--elements", N8],
                                       what="fem N=%d (%s)" % (N8, tag))
                    if f8 is not None and len(f8) == len(tmm) and not roundoff_warned(r8.err):
                        kind2, band2, extra2 = self.band_of(fb, fc, f8[i], ft)
                        row["band_confirm"] = {"Ns": [Ns[1], Ns[2], N8], "kind": kind2, "fem": f8[i]}
                        if band2 is not None:
                            lo2, hi2, tol2 = band2
                            if max(lo2 - tol2 - ft, ft - hi2 - tol2, 0.0) == 0.0:
                                out = 0.0  # the finer triple takes the TMM in
                                lo, hi, tol = band2
                                row.update(extra2)
                                row["band"] = kind2
                        allruns = allruns + [r8]
                row["dist"] = (ft - min(max(ft, lo), hi)) / ft   # signed distance from the band
                row["dist_rel_corr"] = abs(ft - min(max(ft, lo), hi)) / max(abs(fc - ft), 1e-300)
                if out > 0:
                    self.flag("band", "mode %d: tmm %.15g outside fem extrapolation band [%.15g, %.15g] +- %.2e "
                              "(fem N=%s: %s; rate p=%s) (%s)"
                              % (i + 1, ft, lo, hi, tol, "/".join(map(str, Ns)),
                                 ", ".join("%.15g" % x for x in (fa, fb, fc)),
                                 "%.2f" % row["p"] if "p" in row else "-", tag),
                              allruns, "[%.15g, %.15g] +- %.2e" % (lo, hi, tol), ft)
            rows.append(row)
        st[tag] = {"rows": rows, "zeros": ztmm, "Ns": Ns, "warned": warned}
        return tmm

    def g_compare(self):
        r = self.run("compare", ["--elements", self.Nc, "--modes", NMODES, "--threads", 1])
        if not self.ok(r, "compare"):
            return
        rt, tmm = self.freq([], what="tmm freq (ref)")
        rf, fem = self.freq(["--method", "fem", "--elements", self.Nc], what="fem N=%d (ref)" % self.Nc)
        if tmm is None or fem is None:
            return
        t = parse_table(r.out, "angle_deg,mode,tmm_hz,fem_hz,rel_diff")
        if t is None:
            self.flag("compare", "compare header is not angle_deg,mode,tmm_hz,fem_hz,rel_diff", [r])
            return
        rows = t[1]
        ct = [float(x[2]) for x in rows]
        cf = [float(x[3]) for x in rows]
        if len(ct) != min(len(tmm), len(fem)):
            self.flag("compare", "compare lists %d modes, freq %d (tmm) and %d (fem)" % (len(ct), len(tmm), len(fem)),
                      [r, rt, rf], len(tmm), len(ct))
            return
        dt = max(rel(a, b) for a, b in zip(ct, tmm))
        df = max(rel(a, b) for a, b in zip(cf, fem))
        self.stats["compare"] = {"tmm": dt, "fem": df}
        for name, d, col, ref, rr in (("tmm", dt, ct, tmm, rt), ("fem", df, cf, fem, rf)):
            if d > TOL_SAME:
                k = max(range(len(col)), key=lambda j: rel(col[j], ref[j]))
                self.flag("compare", "compare %s column mode %d %.15g, freq %.15g (rel %.2e)"
                          % (name, k + 1, col[k], ref[k], d), [r, rr], ref[k], col[k])

    def g_fmax(self):
        rt, tmm = self.freq([], what="tmm freq (ref)")
        if tmm is None or len(tmm) < 3:
            return
        k = 2 if len(tmm) < 6 else 5
        if not tmm[k] > tmm[k - 1] * (1 + 1e-6):
            return
        fm = "%.12g" % math.sqrt(tmm[k - 1] * tmm[k])
        r = self.run("freq", ["--fmax", fm])
        if self.ok(r, "tmm freq --fmax %s" % fm):
            ff = parse_freq(r.out)
            if ff is None or len(ff) != k or any(rel(a, b) > TOL_SAME for a, b in zip(ff, tmm)):
                self.flag("fmax", "tmm --fmax %s lists %s, --modes %d gives %s"
                          % (fm, ff, NMODES, tmm[:k + 1]), [r, rt], tmm[:k], ff)
        rf, fem = self.freq(["--method", "fem", "--elements", self.Nc], what="fem N=%d (ref)" % self.Nc)
        if fem is None or any(rel(f, float(fm)) < 1e-9 for f in fem) or fem[-1] < float(fm):
            return
        r = self.run("freq", ["--fmax", fm, "--method", "fem", "--elements", self.Nc])
        if self.ok(r, "fem freq --fmax %s" % fm):
            ff = parse_freq(r.out)
            want = [f for f in fem if f < float(fm)]
            if ff is None or len(ff) != len(want) or any(rel(a, b) > TOL_SAME for a, b in zip(ff, want)):
                self.flag("fmax", "fem --fmax %s lists %s, --modes %d gives %s below it"
                          % (fm, ff, NMODES, want), [r, rf], want, ff)

    def g_angle_block(self):
        if self.params.get("angle") is not None and self.params.get("angle_block"):
            self.g_block(self.params["angle"])

    def g_sweep(self):
        if self.params.get("angle") is None:
            return
        sfrom, sto, step = self.params["sweep"]
        sw = ["--from", sfrom, "--to", sto, "--step", step, "--modes", SWEEP_MODES]
        s1 = self.run("sweep", sw + ["--threads", 1])
        s2 = self.run("sweep", sw + ["--threads", 2])
        if not (self.ok(s1, "sweep --threads 1") and self.ok(s2, "sweep --threads 2")):
            return
        st = self.stats.setdefault("sweep", {})
        st["identical"] = s1.out == s2.out and s1.err == s2.err
        if s1.out != s2.out:
            mx = 0.0
            for la, lb in zip(s1.out.splitlines()[1:], s2.out.splitlines()[1:]):
                for x, y in zip(la.split(",")[1:], lb.split(",")[1:]):
                    mx = max(mx, rel(float(x), float(y)))
            self.flag("threads", "sweep stdout differs between --threads 1 and 2 (max rel %.2e)" % mx, [s1, s2])
        if s1.err != s2.err:
            self.flag("threads", "sweep stderr differs between --threads 1 and 2", [s1, s2])
        t = parse_table(s1.out, "angle_deg")
        if t is None or t[0] != ["angle_deg"] + ["f%d_hz" % (j + 1) for j in range(SWEEP_MODES)]:
            self.flag("modes", "sweep header is not angle_deg,f1_hz..f%d_hz" % SWEEP_MODES, [s1])
            return
        rows = [[float(x) for x in row] for row in t[1]]
        a0, a1, da = float(sfrom), float(sto), float(step)
        # the documented rows: FROM, FROM+STEP, ..., and TO unless the last
        # step lands on it (within 1e-9 (|STEP| + |TO|), the tool's rule)
        k = int(math.floor((a1 - a0) / da + 1e-9))
        want = [a0 + i * da for i in range(k + 1)]
        if abs(want[-1] - a1) > 1e-9 * (abs(da) + abs(a1)):
            want.append(a1)
        angles = [row[0] for row in rows]
        good = len(angles) == len(want) and all(len(row) == SWEEP_MODES + 1 for row in rows)
        good = good and all(abs(x - y) <= 1e-9 * (abs(da) + abs(y)) for x, y in zip(angles, want))
        if not good:
            self.flag("modes", "sweep rows: %d angles %s ... %s, expected %d: %s ... %s (--from %s --to %s --step %s)"
                      % (len(angles), angles[:2], angles[-2:], len(want), want[:2], want[-2:], sfrom, sto, step),
                      [s1], len(want), len(angles))
            return
        # rows against freq --angle: SWEEPROW_ROWS rows spread over the sweep,
        # the second (the first solved by continuation) and the last among them
        worst = 0.0
        n = len(rows)
        pick = sorted(set([min(1, n - 1), n - 1] + [round(j * (n - 1) / (SWEEPROW_ROWS - 1))
                                                    for j in range(SWEEPROW_ROWS)]))
        for i_ in pick:
            row, line = rows[i_], t[1][i_]
            r = self.run("freq", ["--modes", SWEEP_MODES, "--angle", line[0]])
            if not self.ok(r, "freq --angle %s" % line[0]):
                continue
            ff = parse_freq(r.out)
            if ff is None or len(ff) != SWEEP_MODES:
                self.flag("modes", "freq --angle %s --modes %d lists %s" % (line[0], SWEEP_MODES, ff), [r])
                continue
            for k in range(SWEEP_MODES):
                d = rel(row[k + 1], ff[k])
                worst = max(worst, d)
                if d > TOL_SAME:
                    self.flag("sweeprow", "sweep row %s mode %d %.15g, freq --angle %.15g (rel %.2e)"
                              % (line[0], k + 1, row[k + 1], ff[k], d), [s1, r], ff[k], row[k + 1])
        st["row_vs_freq"] = worst
        # FEM sweep (every SWEEP_FEM_STRIDE-th row and the last): upper bound, gross agreement
        fsw = ["--from", sfrom, "--to", sto, "--step", "%.10g" % (SWEEP_FEM_STRIDE * da), "--modes", SWEEP_MODES]
        fs = self.run("sweep", fsw + ["--threads", 1, "--method", "fem", "--elements", self.Nsw])
        if not self.ok(fs, "fem sweep"):
            return
        tf = parse_table(fs.out, "angle_deg")
        atol = 1e-9 * (abs(da) + abs(a0) + abs(a1))   # labels are rounded: from + i step, long double

        def match(a):
            best = min(rows, key=lambda row: abs(row[0] - a))
            return best if abs(best[0] - a) <= atol else None
        if tf is None or any(len(x) != SWEEP_MODES + 1 or match(float(x[0])) is None for x in tf[1]):
            self.flag("modes", "fem sweep (--step %s) rows do not fall on the tmm sweep's angles"
                      % fsw[5], [s1, fs])
            return
        if roundoff_warned(fs.err):
            st["fem"] = "skipped: fem roundoff"
            return
        margin = None
        for rf_ in tf[1]:
            vf = [float(x) for x in rf_]
            rt_ = match(vf[0])
            for k in range(SWEEP_MODES):
                t_, f_ = rt_[k + 1], vf[k + 1]
                m = (f_ - t_) / t_
                margin = m if margin is None else min(margin, m)
                if not self.timo and t_ > f_ * (1 + UPPER_ALLOW):
                    self.flag("upper", "sweep angle %.15g mode %d: tmm %.15g above fem N=%d %.15g (rel %.2e)"
                              % (rt_[0], k + 1, t_, self.Nsw, f_, (t_ - f_) / t_), [s1, fs],
                              "tmm <= %.15g" % f_, t_)
                if rel(f_, t_) > FAR:
                    self.flag("far", "sweep angle %.15g mode %d: tmm %.15g, fem N=%d %.15g (rel %.2e > %g)"
                              % (rt_[0], k + 1, t_, self.Nsw, f_, (f_ - t_) / t_, FAR), [s1, fs], t_, f_)
        st["fem_margin"] = margin

    def variants(self):
        """(name, check, text, crank-angle offset in degrees) of the equivalent rewrites."""
        out = []
        for j, (phi, shift) in enumerate(self.params["rot"]):
            out.append(("rot%d" % (j + 1), "rotation", tmcase.unparse(tmcase.rotate(self.recs, phi, shift)), phi))
        out.append(("reverse", "rewrite", tmcase.unparse(tmcase.reverse_links(self.recs)), 0.0))
        out.append(("shuffle", "rewrite",
                    tmcase.unparse(tmcase.shuffle(self.recs, random.Random(self.params["shuffle"]))), 0.0))
        return out

    def g_rewrite(self):
        st = self.stats.setdefault("rewrite", {})
        base = {}
        for tol in (None, "1e-14"):
            extra = [] if tol is None else ["--tol", tol]
            r0, f0 = self.freq(extra, what="tmm freq (ref%s)" % ("" if tol is None else ", --tol " + tol))
            base[tol] = (r0, f0)
        for name, check, text, dphi in self.variants():
            cases = [(None, None), ("1e-14", None)] if check == "rotation" else [(None, None)]
            if name == "rot1" and self.params.get("angle") is not None:
                cases.append((None, self.params["angle"]))
            for tol, angle in cases:
                extra = [] if tol is None else ["--tol", tol]
                if angle is None:
                    r0, f0 = base[tol]
                else:
                    r0, f0 = self.freq(["--angle", repr(angle)], what="tmm freq (angle %s)" % repr(angle))
                    extra = ["--angle", repr(angle + dphi)]
                if f0 is None:
                    continue
                label = name + ("" if tol is None else " --tol " + tol) + ("" if angle is None else " at angle")
                r, f = self.freq(extra, text=text, what="tmm freq (%s)" % label)
                if f is None:
                    continue
                if len(f) != len(f0):
                    self.flag("modes", "%s: %d modes, original %d" % (label, len(f), len(f0)), [r0, r], len(f0), len(f))
                    continue
                if zeros(r.err) != zeros(r0.err):
                    self.flag("zeros", "%s: %d zero-frequency modes, original %d" % (label, zeros(r.err), zeros(r0.err)),
                              [r0, r], zeros(r0.err), zeros(r.err))
                d = [rel(a, b) for a, b in zip(f, f0)]
                key = label
                st[key] = d
                k = max(range(len(d)), key=lambda j: d[j])
                if d[k] > TOL_SAME:
                    self.flag(check, "%s: mode %d %.15g, original %.15g (rel %.2e > %g)"
                              % (label, k + 1, f[k], f0[k], d[k], TOL_SAME), [r0, r], f0[k], f[k])

    def run_group(self, g):
        getattr(self, "g_" + g)()

    def run_all(self, seed, index):
        self.g_check()
        if self.ck is None:
            return
        self.make_params(seed, index)
        for g in self.GROUPS[1:]:
            n = len(self.flags)
            self.run_group(g)
            for fl in self.flags[n:]:
                fl.group = g
        for fl in self.flags:
            if not hasattr(fl, "group"):
                fl.group = "check"
        # warnings seen on valid cases (not flagged: kept for the summary)
        w = set()
        for r in self.tool.cache.values():
            for l in r.err.splitlines():
                if "warning:" in l:
                    w.add(l.split("warning:", 1)[1].strip()[:100])
        self.stats["warnings"] = sorted(w)


# ------------------------------------------------------------------ reduction and reports
def reduce_case(tool, text, meta, params, group, check, budget_s=90.0, budget_n=30):
    """Drop optional records one at a time while `check` still fails in
    `group`; returns (text, [applied simplifications], flags of the result)."""
    recs = tmcase.parse(text)
    applied, t0, n = [], time.time(), 0
    best_flags = None
    changed = True
    while changed and time.time() - t0 < budget_s and n < budget_n:
        changed = False
        for desc, cand in tmcase.simplifications(recs):
            if time.time() - t0 > budget_s or n >= budget_n:
                break
            n += 1
            ct = CaseTest(tool, tmcase.unparse(cand), meta, params)
            ct.g_check()
            if ct.ck is None:
                continue
            ct.run_group(group)
            fl = [f for f in ct.flags if f.check == check]
            if fl:
                recs, best_flags = cand, fl
                applied.append(desc)
                changed = True
                break
    return tmcase.unparse(recs), applied, best_flags


def write_report(outdir, name, text, meta, flags, reduced=None):
    """OUT/NAME/: case.csv, reduced.csv, variant-K.csv (other case texts the
    failing commands read) and report.txt."""
    d = os.path.join(outdir, name)
    if os.path.isdir(d):
        shutil.rmtree(d)
    os.makedirs(d)
    files = {}   # case text -> file name in d

    def save(t, fname):
        files[t] = fname
        with open(os.path.join(d, fname), "w") as f:
            f.write(t)

    def case_file(path):
        try:
            with open(path) as f:
                t = f.read()
        except OSError:
            return path
        if t not in files:
            save(t, "variant-%d.csv" % sum(1 for v in files.values() if v.startswith("variant")))
        return files[t]

    save(text, "case.csv")
    rtext, applied, rflags = reduced if reduced else (None, None, None)
    if rtext is not None and rtext != text:
        save(rtext, "reduced.csv")
    kinds = meta.get("kinds", "")
    lines = ["tmfreq difftest failure %s: kind %s, seed %d, case %d" % (name, meta["kind"], meta["seed"], meta["index"]),
             "rerun: python3 scripts/difftest/run.py --bin BIN --seed %d --first %d --cases 1%s"
             % (meta["seed"], meta["index"], "" if kinds == ",".join(gen.KINDS) else " --kinds " + kinds),
             "(the commands below read the files of this directory: cd here, or edit the paths)", ""]

    def dump(fls, maxflags=25):
        runs = []   # each command once, numbered
        for fl in fls[:maxflags]:
            nums = []
            for r in fl.runs:
                if r not in runs:
                    runs.append(r)
                nums.append("#%d" % (runs.index(r) + 1))
            lines.append("FLAG %s" % fl.line())
            if fl.expected is not None or fl.got is not None:
                lines.append("  expected: %s" % (fl.expected,))
                lines.append("  got:      %s" % (fl.got,))
            lines.append("  commands: %s" % " ".join(nums))
        if len(fls) > maxflags:
            lines.append("(%d more flags, see results.jsonl)" % (len(fls) - maxflags))
        lines.append("")
        for k, r in enumerate(runs):
            lines.append("#%d $ %s    # exit %s, %.2f s"
                         % (k + 1, r.cmd(case_file(r.argv[2])).replace(r.argv[0], "BIN", 1), r.rc, r.seconds))
            out = r.out.strip("\n").split("\n")
            lines.extend("    | " + l for l in out[:30] if l)
            if len(out) > 30:
                lines.append("    | ... (%d lines in all)" % len(out))
            lines.extend("    ! " + l for l in r.err.strip("\n").split("\n")[:10] if l)
        lines.append("")

    lines.append("BIN = %s" % (flags[0].runs[0].argv[0] if flags and flags[0].runs else "?"))
    lines.append("")
    dump(flags)
    if reduced:
        if rtext == text:
            lines.append("REDUCED: no optional record could be dropped with the check still failing")
        else:
            lines.append("REDUCED (reduced.csv; the check %s still fails): %s" % (flags[0].check, "; ".join(applied)))
            lines.append("")
            dump(rflags or [])
    with open(os.path.join(d, "report.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")
    return d


# ------------------------------------------------------------------ one case
def test_case(binary, workroot, outdir, seed, index, kinds, reduce_=True):
    t0 = time.time()
    text, meta = gen.generate(seed, index, kinds)
    wd = tempfile.mkdtemp(prefix="w", dir=workroot)
    tool = Tool(binary, wd)
    ct = CaseTest(tool, text, meta)
    try:
        ct.run_all(seed, index)
        name = "s%d_%04d_%s" % (seed, index, meta["kind"])
        report = None
        if ct.flags:
            reduced = None
            if reduce_:
                f0 = ct.flags[0]
                reduced = reduce_case(tool, text, meta, ct.params, f0.group, f0.check)
            report = write_report(outdir, name, text, meta, ct.flags, reduced)
        res = {"name": name, "meta": meta, "params": ct.params, "flags": [f.line() for f in ct.flags],
               "checks": sorted(set(f.check for f in ct.flags)), "stats": ct.stats, "report": report,
               "runs": tool.nruns, "seconds": time.time() - t0}
    finally:
        tool.forget()
        shutil.rmtree(wd, ignore_errors=True)
    return res


# ------------------------------------------------------------------ summary
def summarise(results, wall):
    L = []
    kinds = {}
    for r in results:
        k = kinds.setdefault(r["meta"]["kind"], [0, 0, 0.0])
        k[0] += 1
        k[1] += bool(r["flags"])
        k[2] += r["seconds"]
    L.append("cases: %d, flagged: %d, wall time %.1f s, time per case %.2f s"
             % (len(results), sum(bool(r["flags"]) for r in results), wall,
                sum(r["seconds"] for r in results) / max(1, len(results))))
    L.append("per kind (cases, flagged, mean s): " + ", ".join(
        "%s %d/%d/%.1f" % (k, v[0], v[1], v[2] / v[0]) for k, v in sorted(kinds.items())))
    checks = {}
    for r in results:
        for c in r["checks"]:
            checks[c] = checks.get(c, 0) + 1
    L.append("flagged checks (cases): " + (", ".join("%s %d" % kv for kv in sorted(checks.items())) or "none"))
    # band
    nb = {"fit": 0, "converged": 0, "not asymptotic": 0, "skipped: fem roundoff": 0}
    dist, upper = [], []
    for r in results:
        for blk in r["stats"].get("block", {}).values():
            for row in blk["rows"]:
                nb[row["band"]] = nb.get(row["band"], 0) + 1
                if "dist" in row:
                    dist.append(abs(row["dist"]))
                if row.get("upper_margin") is not None:
                    upper.append(row["upper_margin"])
    dist.sort()
    ext4, ext2 = [], []
    for r in results:
        for blk in r["stats"].get("block", {}).values():
            for row in blk["rows"]:
                if row["band"] == "fit":
                    (ext4 if row["p"] > 3.6 else ext2).append(abs(row["tmm"] - row["fext"]) / row["tmm"])
    ext4.sort()
    ext2.sort()
    L.append("band: modes fitted %d, converged %d, not asymptotic %d, skipped (fem roundoff) %d; "
             "|tmm - band|/tmm median %.1e, 99%% %.1e, max %.1e"
             % (nb["fit"], nb["converged"], nb["not asymptotic"], nb["skipped: fem roundoff"],
                pct(dist, 0.5), pct(dist, 0.99), pct(dist, 1.0)))
    L.append("band: |tmm - F|/tmm, F the extrapolated limit: bending-like (rate > h^3.6) %d modes, median %.1e, "
             "max %.1e; h^2-like %d modes, median %.1e, max %.1e"
             % (len(ext4), pct(ext4, 0.5), pct(ext4, 1.0), len(ext2), pct(ext2, 0.5), pct(ext2, 1.0)))
    if upper:
        L.append("upper (Euler-Bernoulli modes): smallest (fem - tmm)/tmm %.2e over %d modes" % (min(upper), len(upper)))
    sw = [r["stats"]["sweep"] for r in results if "sweep" in r["stats"]]
    if sw:
        L.append("sweeps: %d, threads 1 vs 2 byte-identical %d; row vs freq --angle max rel %.1e; "
                 "fem sweep margin min %.1e"
                 % (len(sw), sum(1 for s in sw if s.get("identical")),
                    max([s.get("row_vs_freq", 0.0) for s in sw]),
                    min([s["fem_margin"] for s in sw if isinstance(s.get("fem_margin"), float)] or [float("nan")])))
    cmp_ = [r["stats"]["compare"] for r in results if "compare" in r["stats"]]
    if cmp_:
        L.append("compare vs freq: tmm column max rel %.1e (identical in %d of %d), fem column max rel %.1e"
                 % (max(c["tmm"] for c in cmp_), sum(1 for c in cmp_ if c["tmm"] == 0.0), len(cmp_),
                    max(c["fem"] for c in cmp_)))
    for label in ("rot1", "rot2", "rot1 --tol 1e-14", "rot2 --tol 1e-14", "rot1 at angle", "reverse", "shuffle"):
        ds = []
        for r in results:
            d = r["stats"].get("rewrite", {}).get(label)
            if d:
                ds.append(max(d))
        if ds:
            ds.sort()
            L.append("%-17s cases %3d: max rel diff per case: median %.1e, 99%% %.1e, max %.1e; cases above 1e-11: %d"
                     % (label, len(ds), pct(ds, 0.5), pct(ds, 0.99), ds[-1], sum(1 for x in ds if x > 1e-11)))
    wk = {}
    for r in results:
        for w in r["stats"].get("warnings", []):
            key = ("fem roundoff" if "roundoff" in w else "dead centre" if "dead centre" in w
                   else "fem below tmm" if "below tmm" in w else w[:60])
            wk.setdefault(key, set()).add(r["name"])
    L.append("warnings on stderr (not flagged; cases): "
             + (", ".join("%s %d" % (k, len(v)) for k, v in sorted(wk.items())) or "none"))
    return "\n".join(L)


def pct(xs, q):
    if not xs:
        return float("nan")
    return xs[min(len(xs) - 1, int(q * (len(xs) - 1) + 0.5))]


def main(argv=None):
    ap = argparse.ArgumentParser(description="Random differential test of tmfreq (see the module docstring).")
    ap.add_argument("--bin", default=os.path.join(TOP, "build", "tmfreq"))
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--cases", type=int, default=40)
    ap.add_argument("--first", type=int, default=0, help="index of the first case (default 0)")
    ap.add_argument("--kinds", default="", help="comma-separated kinds (default: all; gen.py --list-kinds)")
    ap.add_argument("--out", default="/tmp/tmfreq-difftest")
    ap.add_argument("--jobs", type=int, default=1, help="cases run in parallel (default 1)")
    ap.add_argument("--no-reduce", action="store_true", help="do not reduce failing cases")
    a = ap.parse_args(argv)
    try:
        kinds = gen.parse_kinds(a.kinds)
    except ValueError as e:
        ap.error(str(e))
    binary = os.path.abspath(a.bin)
    if not os.access(binary, os.X_OK):
        print("run.py: %s is not an executable (build it, or give --bin)" % binary, file=sys.stderr)
        return 2
    os.makedirs(a.out, exist_ok=True)
    workroot = tempfile.mkdtemp(prefix="tmfreq-difftest-work-")
    t0 = time.time()
    results = []
    idx = list(range(a.first, a.first + a.cases))
    try:
        with open(os.path.join(a.out, "results.jsonl"), "w") as fo:
            if a.jobs > 1:
                ex = concurrent.futures.ProcessPoolExecutor(a.jobs)
                futs = [ex.submit(test_case, binary, workroot, a.out, a.seed, i, kinds, not a.no_reduce) for i in idx]
                it = (f.result() for f in futs)
            else:
                ex = None
                it = (test_case(binary, workroot, a.out, a.seed, i, kinds, not a.no_reduce) for i in idx)
            for res in it:
                results.append(res)
                fo.write(json.dumps(res) + "\n")
                fo.flush()
                print("%-24s %5.1fs %s" % (res["name"], res["seconds"],
                                           "ok" if not res["flags"] else
                                           "FLAGGED -> %s\n    %s" % (res["report"], "\n    ".join(res["flags"][:6]))),
                      flush=True)
            if ex:
                ex.shutdown()
    finally:
        shutil.rmtree(workroot, ignore_errors=True)
    s = summarise(results, time.time() - t0)
    with open(os.path.join(a.out, "summary.txt"), "w") as f:
        f.write("tmfreq difftest: --bin %s --seed %d --first %d --cases %d --kinds %s\n%s\n"
                % (binary, a.seed, a.first, a.cases, ",".join(kinds), s))
    print(s)
    return 1 if any(r["flags"] for r in results) else 0


if __name__ == "__main__":
    sys.exit(main())
