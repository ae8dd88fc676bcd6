#!/usr/bin/env python3
"""Independent bench-test generator for tests/calib/test_reference_chain.cpp.

A small pure-Python implementation of the paper's compliant leg chain
(fgc-paper.tex, section "compliant kinematics"; docs/model.md), written apart
from the C++ code and sharing none of it:

  * the chain of the robot YAML, shoulder -> foot, as 4x4 homogeneous
    transforms: fixed / joint elements are modified DH
    RotX(alpha) TransX(a) RotZ(theta + q) TransZ(d); a link's deflection
    pseudo-joint with deflections (wx, wz) is
    RotX(phi(wz)) TransX(wx) RotZ(phi(wx)) TransZ(wz), phi(w) = atan(w / L)
    (bending_model: paper_atan, the only model this script implements);
  * springs: per link and direction K = 3 EI / L^3 = the file's k_x/k_z (N/m),
    per joint K_q (N m/rad); the passive ankle cannot move the foot point nor
    turn the last link's frame, so it is left out (as in the paper);
  * static equilibrium of one leg under a force F on the foot (body axes):
    minimise the total potential
        V(w, q) = 0.5 w'Kw + 0.5 sum K_q (q - q_cmd)^2 - F . p(w, q)
    by Newton's method. The gradient K x - J^T F takes the foot Jacobian J by
    complex-step differentiation (p(x + i h), h = 1e-30: a finite-difference
    derivative without subtractive cancellation, exact to rounding); the
    Hessian is a central finite difference (step 1e-7) of that gradient. Newton
    stops when every |gradient_i| / K_i < 1e-15 (m or rad): deflections and
    joint angles of the equilibrium to ~1e-15, so the written displacements
    are exact to ~1e-12 mm, rotations to ~1e-10 deg (rounding).

Per case it writes the measured foot displacement loaded - unloaded (body
axes, mm) and rotation_deg = the rotation vector (unit axis * angle, deg) of
dR = R_loaded R_unloaded^T of the last chain frame, body axes (definitions:
calib/experiment.h, docs/calibration.md). Unloaded = no force (rigid pose at
q_cmd). The loads are hung masses (gravity_mps2 9.81) along unit directions.

Regenerate (python3 with PyYAML only, no numpy):
    python3 tests/calib/reference/paper_chain.py
writes tests/calib/reference/soft_servo_bench.yaml (truth
data/robots/soft_servo_example.yaml) and tests/calib/reference/ef1_bench.yaml
(truth data/robots/ef1.yaml); the output is deterministic.
"""
import cmath
import math
import os
import sys

import yaml

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", "..", ".."))
G = 9.81


def num(v):
    # PyYAML (YAML 1.1) reads '3.0e4' as a string: convert explicitly.
    return float(v)


def matmul(A, B):
    return [[sum(A[i][k] * B[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def rot_x(a):
    c, s = cmath.cos(a), cmath.sin(a)
    return [[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]]


def rot_z(a):
    c, s = cmath.cos(a), cmath.sin(a)
    return [[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def trans_x(a):
    return [[1, 0, 0, a], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]


def trans_z(d):
    return [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, d], [0, 0, 0, 1]]


class Leg:
    def __init__(self, robot, leg):
        if robot.get("bending_model", "paper_atan") != "paper_atan":
            sys.exit("paper_chain.py implements bending_model paper_atan only")
        self.name = leg["name"]
        self.p_shoulder = [num(v) for v in leg["body_p_shoulder_m"]]
        self.R_shoulder = [[num(v) for v in row] for row in leg.get(
            "body_R_shoulder", [[1, 0, 0], [0, 1, 0], [0, 0, 1]])]
        self.L = [num(l["length_m"]) for l in leg["links"]]
        self.k_link = []  # [kx0, kz0, kx1, kz1, ...]
        for l in leg["links"]:
            self.k_link += [num(l["k_x_N_per_m"]), num(l["k_z_N_per_m"])]
        self.k_joint = [num(j["stiffness_Nm_per_rad"]) for j in leg["joints"]]
        self.chain = leg["chain"]
        self.nw = len(self.k_link)
        self.nq = len(self.k_joint)

    def pose(self, w, q):
        """Body-frame (R, p) of the last chain frame; w, q may be complex."""
        M = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
        for e in self.chain:
            if e["type"] == "deflection":
                i = int(e["link"])
                L = self.L[i]
                wx, wz = w[2 * i], w[2 * i + 1]
                for T in (rot_x(cmath.atan(wz / L)), trans_x(wx),
                          rot_z(cmath.atan(wx / L)), trans_z(wz)):
                    M = matmul(M, T)
                continue
            theta = num(e.get("theta_rad", 0.0))
            if e["type"] == "joint":
                theta = theta + q[int(e["joint"])]
            for T in (rot_x(num(e.get("alpha_rad", 0.0))), trans_x(num(e.get("a_m", 0.0))),
                      rot_z(theta), trans_z(num(e.get("d_m", 0.0)))):
                M = matmul(M, T)
        Rs, ps = self.R_shoulder, self.p_shoulder
        R = [[sum(Rs[i][k] * M[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
        p = [sum(Rs[i][k] * M[k][3] for k in range(3)) + ps[i] for i in range(3)]
        return R, p

    def split(self, x):
        return x[:self.nw], x[self.nw:]

    def gradient(self, x, q_cmd, F):
        """dV/dx = K x - J^T F, J by complex step."""
        h = 1e-30
        n = len(x)
        g = []
        for k in range(n):
            xc = [complex(v) for v in x]
            xc[k] += 1j * h
            _, p = self.pose(*self.split(xc))
            dp = [v.imag / h for v in p]
            Jtf = sum(F[i] * dp[i] for i in range(3))
            if k < self.nw:
                spring = self.k_link[k] * x[k]
            else:
                j = k - self.nw
                spring = self.k_joint[j] * (x[k] - q_cmd[j])
            g.append(spring - Jtf)
        return g

    def stiffness(self):
        return self.k_link + self.k_joint

    def equilibrium(self, q_cmd, F, tol=1e-15, max_iter=50, x0=None):
        """Newton on V (from x0, default rigid); converged when every
        |gradient_i| / K_i (the spring's stretch that is out of balance, m or
        rad) is below tol."""
        x = list(x0) if x0 is not None else [0.0] * self.nw + list(q_cmd)
        n = len(x)
        K = self.stiffness()
        for it in range(max_iter):
            g = self.gradient(x, q_cmd, F)
            if max(abs(g[i]) / K[i] for i in range(n)) < tol:
                return x, it
            step = 1e-7
            H = [[0.0] * n for _ in range(n)]
            for k in range(n):
                xp = list(x); xp[k] += step
                xm = list(x); xm[k] -= step
                gp, gm = self.gradient(xp, q_cmd, F), self.gradient(xm, q_cmd, F)
                for i in range(n):
                    H[i][k] = (gp[i] - gm[i]) / (2 * step)
            H = [[0.5 * (H[i][j] + H[j][i]) for j in range(n)] for i in range(n)]
            dx = solve(H, [-v for v in g])
            x = [x[i] + dx[i] for i in range(n)]
        sys.exit("Newton did not converge for q_cmd %s, F %s" % (q_cmd, F))


def solve(A, b):
    """Gaussian elimination with partial pivoting."""
    n = len(b)
    M = [list(A[i]) + [b[i]] for i in range(n)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(M[r][c]))
        M[c], M[p] = M[p], M[c]
        for r in range(c + 1, n):
            f = M[r][c] / M[c][c]
            for k in range(c, n + 1):
                M[r][k] -= f * M[c][k]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        x[r] = (M[r][n] - sum(M[r][k] * x[k] for k in range(r + 1, n))) / M[r][r]
    return x


def real(R):
    return [[complex(v).real for v in row] for row in R]


def rotation_vector(R):
    """Axis * angle of a rotation matrix (angle < pi)."""
    s = [R[2][1] - R[1][2], R[0][2] - R[2][0], R[1][0] - R[0][1]]
    sn = math.sqrt(sum(v * v for v in s))  # = 2 sin(angle)
    tr = R[0][0] + R[1][1] + R[2][2]
    angle = math.atan2(sn, tr - 1.0)
    if sn < 1e-300:
        return [0.0, 0.0, 0.0]
    return [angle * v / sn for v in s]


def cases():
    """Deterministic configurations and loads (no random generator, so the
    file does not depend on Python's RNG): 16 cases, joints within +-0.5 rad,
    masses 20-100 g along the body axes and four oblique directions."""
    dirs = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0), (0, -1, 0), (0, 0, -1),
            (1, 1, 0), (0, -1, 1), (1, 0, -1), (-1, 1, 1)]
    out = []
    for k in range(16):
        q = [round(0.45 * math.sin(1.7 * k + 0.2), 4), round(0.4 * math.cos(1.1 * k + 0.5), 4),
             round(0.5 * math.sin(0.8 * k + 1.3), 4)]
        d = dirs[k % len(dirs)]
        n = math.sqrt(sum(v * v for v in d))
        out.append(("g%02d" % k, q, [v / n for v in d], d))
    return out


def fmt(v):
    return repr(float(v)) if not isinstance(v, int) else str(v)  # shortest round trip


def vec(v):
    return "[" + ", ".join(fmt(x) for x in v) + "]"


def generate(robot_file, out_file, leg_name, mass_kg, sigma_mm, sigma_deg, title):
    with open(os.path.join(ROOT, robot_file)) as f:
        robot = yaml.safe_load(f)
    leg = Leg(robot, next(l for l in robot["legs"] if l["name"] == leg_name))
    lines = [
        "# GENERATED by tests/calib/reference/paper_chain.py -- do not edit.",
        "# Independent pure-Python model of the paper's chain (see the script's",
        "# docstring); truth: %s, leg %s." % (robot_file, leg_name),
        "# Measurements noise-free; sigmas only weight the rows.",
        "format_version: 1",
        'name: "%s"' % title,
        "type: bench",
        "truth_robot: ../../../%s" % robot_file,
        "gravity_mps2: %s" % fmt(G),
        "default_sigma_mm: %s" % fmt(sigma_mm),
        "default_sigma_deg: %s" % fmt(sigma_deg),
        "cases:",
    ]
    worst_g = 0.0
    for k, (name, q, d, d_raw) in enumerate(cases()):
        m = mass_kg * (1.0 + 0.25 * (k % 5))  # 1 - 2 x mass_kg
        F = [m * G * v for v in d]
        x0 = [0.0] * leg.nw + list(q)
        R_u, p_u = leg.pose(*leg.split(x0))
        x, _ = leg.equilibrium(q, F)
        g = leg.gradient(x, q, F)
        worst_g = max(worst_g, max(abs(g[i]) / leg.stiffness()[i] for i in range(len(g))))
        R_l, p_l = leg.pose(*leg.split(x))
        R_u, R_l = real(R_u), real(R_l)
        disp_mm = [(complex(p_l[i]).real - complex(p_u[i]).real) * 1e3 for i in range(3)]
        dR = [[sum(R_l[i][k] * R_u[j][k] for k in range(3)) for j in range(3)] for i in range(3)]
        rot_deg = [v * 180.0 / math.pi for v in rotation_vector(dR)]
        lines += [
            "  - name: %s" % name,
            "    leg: %s" % leg_name,
            "    q_cmd_rad: %s" % vec(q),
            "    load: {mass_kg: %s, direction_body: %s}" % (fmt(m), vec(d_raw)),
            "    measured: {displacement_mm: %s, rotation_deg: %s}" % (vec(disp_mm), vec(rot_deg)),
        ]
    with open(os.path.join(HERE, out_file), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("%s: %d cases, worst out-of-balance stretch |g_i| / K_i %.1e (m, rad)" % (out_file, len(cases()), worst_g))


if __name__ == "__main__":
    generate("data/robots/soft_servo_example.yaml", "soft_servo_bench.yaml", "LF", 0.04,
             0.01, 0.005, "paper_chain.py soft-servo bench")
    generate("data/robots/ef1.yaml", "ef1_bench.yaml", "LF", 0.08, 0.01, 0.005,
             "paper_chain.py EF-I bench")
