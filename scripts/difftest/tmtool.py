"""Running tmfreq and reading its output, for the differential tester.

Tool(bin) runs `BIN COMMAND CASEFILE ARGS...` on case texts: each text is
written once to a file in a work directory (named by a hash of the text, so a
rerun of the same command on the same text is answered from a cache), and
every run is kept as a Run (command, exit status, stdout, stderr) so that a
failure report can show exactly what was run and what came back.

Also here: the parsers of `freq`, `sweep`, `compare` and `check` output, the
zero-mode note, and the Richardson fit used on the finite element meshes.

Python 3 standard library only.
"""
import hashlib
import os
import re
import subprocess
import time

ZERO_RE = re.compile(r"note: (\d+) zero-frequency mode")
ROUNDOFF_RE = re.compile(r"warning: .*eigensolver's roundoff")


class Run:
    def __init__(self, argv, rc, out, err, seconds):
        self.argv, self.rc, self.out, self.err, self.seconds = argv, rc, out, err, seconds

    def cmd(self, case_as=None):
        """The command line, with the case file shown as case_as."""
        a = list(self.argv)
        if case_as is not None and len(a) > 2:
            a[2] = case_as
        return " ".join(_quote(x) for x in a)


def _quote(x):
    return x if re.match(r"^[A-Za-z0-9_./:=+-]+$", x) else "'%s'" % x.replace("'", "'\\''")


class Tool:
    def __init__(self, binary, workdir, timeout=120.0):
        self.binary = binary
        self.workdir = workdir
        self.timeout = timeout
        self.cache = {}
        self.seconds = 0.0
        self.nruns = 0
        os.makedirs(workdir, exist_ok=True)

    def path_of(self, text):
        h = hashlib.sha1(text.encode()).hexdigest()[:16]
        p = os.path.join(self.workdir, "c_%s.csv" % h)
        if not os.path.exists(p):
            with open(p, "w") as f:
                f.write(text)
        return p

    def run(self, command, text, args=()):
        path = self.path_of(text)
        argv = [self.binary, command, path] + [str(a) for a in args]
        key = tuple(argv)
        if key in self.cache:
            return self.cache[key]
        t0 = time.time()
        try:
            p = subprocess.run(argv, capture_output=True, text=True, timeout=self.timeout)
            r = Run(argv, p.returncode, p.stdout, p.stderr, time.time() - t0)
        except subprocess.TimeoutExpired as e:
            out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
            err = e.stderr.decode() if isinstance(e.stderr, bytes) else (e.stderr or "")
            r = Run(argv, "timeout", out, err, time.time() - t0)
        self.seconds += r.seconds
        self.nruns += 1
        self.cache[key] = r
        return r

    def forget(self):
        """Drop the cache (and the case files) of a finished case."""
        for key in self.cache:
            try:
                os.unlink(key[2])
            except OSError:
                pass
        self.cache = {}


# ------------------------------------------------------------------ parsers
def parse_freq(out):
    """[f1, f2, ...] from `freq` output, or None when it is not well formed."""
    lines = out.strip("\n").split("\n") if out.strip() else []
    if not lines or lines[0] != "mode,freq_hz":
        return None
    fs = []
    for i, l in enumerate(lines[1:]):
        parts = l.split(",")
        if len(parts) != 2 or parts[0] != str(i + 1):
            return None
        try:
            fs.append(float(parts[1]))
        except ValueError:
            return None
    return fs


def parse_table(out, header_start):
    """Rows of a CSV table (lists of strings) after a header that starts
    with header_start; None when the header is wrong."""
    lines = out.strip("\n").split("\n") if out.strip() else []
    if not lines or not lines[0].startswith(header_start):
        return None
    return lines[0].split(","), [l.split(",") for l in lines[1:]]


def zeros(err):
    m = ZERO_RE.search(err)
    return int(m.group(1)) if m else 0


def roundoff_warned(err):
    return bool(ROUNDOFF_RE.search(err))


def parse_check(out):
    d = {}
    m = re.search(r"^mobility:\s+(-?\d+)", out, re.M)
    d["mobility"] = int(m.group(1)) if m else None
    m = re.search(r"^reference: crank angle (\S+) deg", out, re.M)
    d["ref"] = float(m.group(1)) if m else None
    d["drive"] = not re.search(r"^drive:\s+none", out, re.M)
    if re.search(r"^range:.*turns fully", out, re.M):
        d["range"] = "full"
    else:
        m = re.search(r"^range:.*moves between (\S+) and (\S+) deg", out, re.M)
        d["range"] = (float(m.group(1)), float(m.group(2))) if m else None
    return d


# ------------------------------------------------------------------ Richardson
def fit3(fa, fb, fc, ps):
    """The limit F of f(h) = F + A h^p1 + B h^p2 through three meshes h, h/2,
    h/4 (values fa, fb, fc), ps = (p1, p2)."""
    p1, p2 = ps
    x1, x2 = 2.0 ** -p1, 2.0 ** -p2
    d1, d2 = fa - fb, fb - fc
    a11, a12 = 1 - x1, 1 - x2
    a21, a22 = x1 * (1 - x1), x2 * (1 - x2)
    det = a11 * a22 - a12 * a21
    A = (d1 * a22 - a12 * d2) / det
    B = (a11 * d2 - a21 * d1) / det
    return fc - A * x1 * x1 - B * x2 * x2
