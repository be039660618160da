#!/usr/bin/env python3
"""The peer of the scaling study: OpenSeesPy on the same generated frames.

  python3 scripts/opensees-scaling.py CASE.csv [NEL] [MODES]

Reads one case of scripts/gen-scaling.py (records material, section, joint,
ground and link with both ends `fixed`: every joint welded, ground joints
clamped) and solves its lowest MODES (default 6) in-plane natural
frequencies with OpenSees: a 2-D model (3 dof per node), NEL (default 8)
elasticBeamColumn elements per link with consistent mass (-cMass), linear
geometric transformation, the eigen solve by OpenSees's default generalized
banded ARPACK.  Prints one line
  cpu_s,f1_hz,...,fN_hz
cpu_s being the process CPU time of the model building and the eigen solve
(not of Python's start or the import).  Exit 2 when openseespy is missing
(pip install openseespy); it is a benchmark peer only, never needed by the
build or the tests.
"""
import math
import sys
import time


def read_case(path):
    mats, secs, joints, ground, links = {}, {}, {}, set(), []
    with open(path) as f:
        for line in f:
            fld = [x.strip() for x in line.split(",")]
            if not fld or not fld[0] or fld[0].startswith("#"):
                continue
            r = fld[0]
            if r == "material":
                mats[fld[1]] = (float(fld[2]), float(fld[3]))
            elif r == "section":
                secs[fld[1]] = (float(fld[2]), float(fld[3]))
            elif r == "joint":
                joints[fld[1]] = (float(fld[2]), float(fld[3]))
            elif r == "ground":
                ground.update(fld[1:])
            elif r == "link":
                ends = fld[6:8] + ["pin"] * (2 - len(fld[6:8]))
                if ends != ["fixed", "fixed"]:
                    sys.exit("%s: link %s: only welded (fixed, fixed) links are supported" % (path, fld[1]))
                links.append((fld[2], fld[3], fld[4], fld[5]))
            elif r in ("title", "modes"):
                pass
            else:
                sys.exit("%s: record %s is not supported here" % (path, r))
    return mats, secs, joints, ground, links


def solve(path, nel, modes):
    try:
        import openseespy.opensees as ops
    except ImportError:
        sys.stderr.write("opensees-scaling: openseespy is not installed (pip install openseespy)\n")
        sys.exit(2)
    mats, secs, joints, ground, links = read_case(path)
    t0 = time.process_time()
    ops.wipe()
    ops.model("basic", "-ndm", 2, "-ndf", 3)
    tag = {}
    for k, name in enumerate(joints, 1):
        tag[name] = k
        x, y = joints[name]
        ops.node(k, x, y)
        if name in ground:
            ops.fix(k, 1, 1, 1)
    ops.geomTransf("Linear", 1)
    node = len(joints)
    ele = 0
    for a, b, mat, sec in links:
        E, rho = mats[mat]
        A, I = secs[sec]
        (xa, ya), (xb, yb) = joints[a], joints[b]
        prev = tag[a]
        for i in range(1, nel + 1):
            if i < nel:
                node += 1
                t = i / nel
                ops.node(node, xa + t * (xb - xa), ya + t * (yb - ya))
                nxt = node
            else:
                nxt = tag[b]
            ele += 1
            ops.element("elasticBeamColumn", ele, prev, nxt, A, E, I, 1, "-mass", rho * A, "-cMass")
            prev = nxt
    lam = ops.eigen(modes)
    cpu = time.process_time() - t0
    return cpu, [math.sqrt(v) / (2 * math.pi) for v in lam]


def main():
    if not 2 <= len(sys.argv) <= 4 or sys.argv[1].startswith("-"):
        sys.exit(__doc__.strip())
    nel = int(sys.argv[2]) if len(sys.argv) > 2 else 8
    modes = int(sys.argv[3]) if len(sys.argv) > 3 else 6
    cpu, f = solve(sys.argv[1], nel, modes)
    print(",".join(["%.3f" % cpu] + ["%.15g" % x for x in f]))


if __name__ == "__main__":
    main()
