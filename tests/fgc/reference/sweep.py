#!/usr/bin/env python3
"""Independent reference for SweepCompensation (fgc/sweep.cpp; tests
tests/fgc/test_compensation.cpp SweepMatchesIndependentComputation and
tests/fgc/test_cli_fgc.cpp SimulateAndSweepWriteTheirFiles).

EF-I (data/robots/ef1.yaml), ceiling, LF swinging, CoM at the body centre; for
each s and D_m the feet are the nominal feet (rigid FK at q = 0) shifted by
-D_m in x. Per point, re-derived here without the C++ code:
 1. the paper's force QP (eq. 5) with S = s I6, W = I, alpha = 1: the normal
    equations (A^T S A + alpha I) f = -A^T S F_c, F_c = [m g_body; 0],
    g_body = g (-sin 180deg, 0, -cos 180deg) (the +-5 N box is checked inactive);
 2. per stance leg, the inverse statics: the command Q whose forward
    equilibrium under f (tests/calib/reference/paper_chain.py: pure-Python
    chain, Newton on the total potential) puts the deflected foot on its
    target; outer Newton on Q with a central-difference Jacobian, to 1e-13 m;
 3. dz = z of the rigid FK of Q minus the target's z (mm), fz = f_z (N).
Pure Python (PyYAML only). Run:
    python3 tests/fgc/reference/sweep.py
and paste the printed rows into the two tests (the s, D_m grid is the CLI test's
`sweep --points 5 --s-values 10,500`, D_m in [-30, 30] mm).
"""
import math
import os
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "calib", "reference"))
from paper_chain import Leg, solve  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))


def cross(r):
    x, y, z = r
    return [[0, -z, y], [z, 0, -x], [-y, x, 0]]


def force_qp(feet, s, m, g, angle=math.pi, alpha=1.0):
    n = 3 * len(feet)
    A = [[0.0] * n for _ in range(6)]
    for k, r in enumerate(feet):
        C = cross(r)
        for i in range(3):
            A[i][3 * k + i] = 1.0
            for j in range(3):
                A[3 + i][3 * k + j] = C[i][j]
    Fc = [m * g * -math.sin(angle), 0.0, m * g * -math.cos(angle), 0.0, 0.0, 0.0]
    H = [[s * sum(A[r][i] * A[r][j] for r in range(6)) + (alpha if i == j else 0.0)
          for j in range(n)] for i in range(n)]
    b = [-s * sum(A[r][i] * Fc[r] for r in range(6)) for i in range(n)]
    f = solve(H, b)
    if max(abs(v) for v in f) >= 5.0:
        sys.exit("box bound active: this reference assumes an interior optimum")
    return f


def foot(leg, x):
    _, p = leg.pose(*leg.split(x))
    return [complex(v).real for v in p]


def inverse_statics(leg, F, target):
    Q = [0.0] * leg.nq
    x = None
    for _ in range(30):
        x, _ = leg.equilibrium(Q, F, x0=x)
        p = foot(leg, x)
        e = [p[i] - target[i] for i in range(3)]
        if max(abs(v) for v in e) < 1e-13:
            return Q
        h = 1e-6
        J = [[0.0] * 3 for _ in range(3)]
        for k in range(3):
            Qp = list(Q); Qp[k] += h
            Qm = list(Q); Qm[k] -= h
            xp, _ = leg.equilibrium(Qp, F, x0=x)
            xm, _ = leg.equilibrium(Qm, F, x0=x)
            pp, pm = foot(leg, xp), foot(leg, xm)
            for i in range(3):
                J[i][k] = (pp[i] - pm[i]) / (2 * h)
        dQ = solve(J, [-v for v in e])
        Q = [Q[i] + dQ[i] for i in range(3)]
    sys.exit("inverse statics did not converge")


def main():
    with open(os.path.join(ROOT, "data/robots/ef1.yaml")) as f:
        robot = yaml.safe_load(f)
    m, g = float(robot["mass_kg"]), float(robot["gravity_mps2"])
    legs = {l["name"]: Leg(robot, l) for l in robot["legs"]}
    nominal = {n: foot(leg, [0.0] * leg.nw + [0.0] * leg.nq) for n, leg in legs.items()}
    stance = ["RF", "LH", "RH"]
    print("// s, D_m (mm), leg, dz (mm), fz (N)  -- tests/fgc/reference/sweep.py")
    for s in (10.0, 500.0):
        for p in range(5):
            dm = -0.03 + 0.06 * p / 4
            feet = [[nominal[n][0] - dm, nominal[n][1], nominal[n][2]] for n in stance]
            f = force_qp(feet, s, m, g)
            for k, n in enumerate(stance):
                F = f[3 * k:3 * k + 3]
                Q = inverse_statics(legs[n], F, feet[k])
                cmd = foot(legs[n], [0.0] * legs[n].nw + Q)
                print("{%g, %g, \"%s\", %.10f, %.10f}," % (s, dm * 1e3, n,
                                                          (cmd[2] - feet[k][2]) * 1e3, F[2]))


if __name__ == "__main__":
    main()
