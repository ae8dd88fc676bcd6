#!/usr/bin/env python3
"""Independent recomputation of one FGC table entry for
tests/fgc/test_compensation.cpp (TableEntryRecomputedIndependently).

EF-I (docs/ef1-facts.md §1-5), ceiling, LF swinging, feet at their nominal body
positions (+-0.115, +-0.090, -0.030) m (a gait with zero body velocity, so the
sample at t = 4 s has these targets). Steps, all re-derived here with numpy:
 1. force QP (force_qp.py): forces applied to the feet by the surface;
 2. per stance leg, the compliant statics with the DH chain of docs/ef1-facts.md §2
    (deflection pseudo-joints, paper atan bending), springs of section 3:
      K_w w = J_w^T F,  K_q (q - Q) = J_q^T F,  foot(w, q) = target
    solved by Newton with finite-difference derivatives;
 3. dq = Q - q_rigid, with q_rigid = 0 (the nominal foot is the q = 0 pose).
Also re-solves the docs/ef1-facts.md §5 example (RF, Fz = 2.3608 N in the authors'
sign, i.e. F_z = -2.3608 N here) to check the statics against the authors'
verified Q ~ (0.2736, 0.0204, 0.1397) rad.
Run: /usr/bin/python3 tests/fgc/reference/table_entry.py
"""
import numpy as np

from force_qp import solve as solve_qp

L1, L2, L3 = 0.060, 0.060, 0.030
KX = [218.6, 302.7, 881.4]   # link tip stiffness, in-plane (x), N/m
KZ = [401.8, 516.2, 973.5]   # out-of-plane (z)
KQ = 3.0e4                   # joints, N m/rad
OFFS = {"LF": (np.pi / 2, -np.pi / 2), "RF": (-np.pi / 2, np.pi / 2),
        "LH": (np.pi / 2, np.pi / 2), "RH": (-np.pi / 2, -np.pi / 2)}
SHOULDER = {"LF": (0.055, 0.03, 0), "RF": (0.055, -0.03, 0),
            "LH": (-0.055, 0.03, 0), "RH": (-0.055, -0.03, 0)}


def T(theta, d, a, alpha):
    """Modified DH: RotX(alpha) TransX(a) RotZ(theta) TransZ(d)."""
    ca, sa, ct, st = np.cos(alpha), np.sin(alpha), np.cos(theta), np.sin(theta)
    rx = np.array([[1, 0, 0, 0], [0, ca, -sa, 0], [0, sa, ca, 0], [0, 0, 0, 1]])
    tx = np.eye(4); tx[0, 3] = a
    rz = np.array([[ct, -st, 0, 0], [st, ct, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    tz = np.eye(4); tz[2, 3] = d
    return rx @ tx @ rz @ tz


def foot(leg, x):
    """x = [w1x, w1z, w2x, w2z, w3x, w3z, q1, q2, q3]; body-frame foot."""
    w1x, w1z, w2x, w2z, w3x, w3z, q1, q2, q3 = x
    o1, o4 = OFFS[leg]
    M = (T(o1, 0, 0, 0) @ T(q1, 0, 0, np.pi / 2) @ T(q2, 0, 0, -np.pi / 2) @ T(o4, 0, L1, 0)
         @ T(q3 + np.arctan(w1x / L1), w1z, w1x, np.arctan(w1z / L1))
         @ T(np.pi / 2, 0, L2, -np.pi / 2)
         @ T(np.arctan(w2x / L2), w2z, w2x, np.arctan(w2z / L2))
         @ T(0, 0, L3, -np.pi / 2)
         @ T(np.arctan(w3x / L3), w3z, w3x, np.arctan(w3z / L3)))
    return M[:3, 3] + np.array(SHOULDER[leg])


def jac(leg, x, h=1e-6):
    J = np.zeros((3, 9))
    for k in range(9):
        e = np.zeros(9); e[k] = h
        J[:, k] = (foot(leg, x + e) - foot(leg, x - e)) / (2 * h)
    return J


def residual(leg, z, F, target):
    x, Q = z[:9], z[9:]
    J = jac(leg, x)
    K = np.array([KX[0], KZ[0], KX[1], KZ[1], KX[2], KZ[2]])
    r1 = K * x[:6] - J[:, :6].T @ F
    r2 = KQ * (x[6:] - Q) - J[:, 6:].T @ F
    r3 = (foot(leg, x) - target) * 1e3  # scale positions to ~N
    return np.concatenate([r1, r2, r3])


def inverse_statics(leg, F, target):
    z = np.zeros(12)
    for _ in range(30):
        r = residual(leg, z, F, target)
        if np.max(np.abs(r)) < 1e-11:
            break
        Jr = np.zeros((12, 12))
        for k in range(12):
            e = np.zeros(12); e[k] = 1e-7
            Jr[:, k] = (residual(leg, z + e, F, target) - residual(leg, z - e, F, target)) / 2e-7
        z = z - np.linalg.solve(Jr, r)
    return z


if __name__ == "__main__":
    np.set_printoptions(precision=10)
    # Facts section 5 example (RF, only Fz).
    z = inverse_statics("RF", np.array([0, 0, -2.3608]), np.array([0.115, -0.09, -0.03]))
    print("facts example RF: Q =", z[9:], " deflections (mm) =", z[:6] * 1e3)
    print("   rigid FK of Q (shoulder frame) =",
          foot("RF", np.concatenate([np.zeros(6), z[9:]])) - np.array(SHOULDER["RF"]))
    f, _ = solve_qp(["RF", "LH", "RH"])
    nominal = {"RF": (0.115, -0.09, -0.03), "LH": (-0.115, 0.09, -0.03),
               "RH": (-0.115, -0.09, -0.03)}
    for k, leg in enumerate(["RF", "LH", "RH"]):
        F = f[3 * k:3 * k + 3]
        z = inverse_statics(leg, F, np.array(nominal[leg]))
        print(f"{leg}: F = {F}, dq = Q - 0 = {z[9:]!r}")
