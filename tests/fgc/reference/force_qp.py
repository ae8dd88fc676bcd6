#!/usr/bin/env python3
"""Independent reference for tests/fgc/test_force_distribution.cpp.

Solves the paper's eq. 5 force QP with numpy for the EF-I nominal feet
(+-0.115, +-0.090, -0.030) m, mass 0.487 kg, g = 9.8, ceiling (180 deg), LF in
swing, s = 500, W = I, alpha = 1. The +-5 N bounds are inactive here (checked),
so the optimum is the solution of the normal equations
    (A^T S A + alpha W) f = -A^T S F_c
with A = [I3 ...; [r_i x] ...], r_i = foot_i - CoM, F_c = [m g_body; 0],
g_body = g (-sin(angle), 0, -cos(angle)). Forces: surface on foot, body axes.
Run: /usr/bin/python3 tests/fgc/reference/force_qp.py
"""
import numpy as np

feet = {"LF": (0.115, 0.090, -0.030), "RF": (0.115, -0.090, -0.030),
        "LH": (-0.115, 0.090, -0.030), "RH": (-0.115, -0.090, -0.030)}


def cross(r):
    x, y, z = r
    return np.array([[0, -z, y], [z, 0, -x], [-y, x, 0]])


def solve(stance, s=500.0, alpha=1.0, m=0.487, g=9.8, angle=np.pi, shift=(0, 0, 0)):
    A = np.zeros((6, 3 * len(stance)))
    for k, leg in enumerate(stance):
        r = np.array(feet[leg]) + np.array(shift)
        A[:3, 3 * k:3 * k + 3] = np.eye(3)
        A[3:, 3 * k:3 * k + 3] = cross(r)
    Fc = np.zeros(6)
    Fc[:3] = m * g * np.array([-np.sin(angle), 0.0, -np.cos(angle)])
    H = A.T @ (s * np.eye(6)) @ A + alpha * np.eye(A.shape[1])
    f = np.linalg.solve(H, -A.T @ (s * Fc))
    assert np.all(np.abs(f) < 5.0)
    return f, A @ f + Fc


if __name__ == "__main__":
    np.set_printoptions(precision=12)
    f, r = solve(["RF", "LH", "RH"])
    print("LF swing, s=500: f =", f, "\n residual", r, "|r| =", np.linalg.norm(r))
    f, r = solve(["LF", "RF", "LH", "RH"])
    print("all stance: f =", f, "|r| =", np.linalg.norm(r))
    f, r = solve(["RF", "LH", "RH"], angle=np.pi / 2)
    print("wall, LF swing: f =", f)
