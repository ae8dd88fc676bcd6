#!/usr/bin/env python3
"""Notebook-style tour of the fgc Python bindings (run by ctest: python.example_*).

  PYTHONPATH=build/python python3 examples/python/analyse_and_compensate.py

1. load the bundled EF-I robot, 2. analyse a bundled IMU log of a ceiling walk with FGC,
3. build the offline compensation table of the same gait, 4. run the online compensator for
one control tick and compare it with the table. SI units throughout (m, N, rad, s).
"""
import math
import os

import numpy as np

import fgc

DEG = math.pi / 180.0
data = fgc.data_dir()

# --- 1. The robot (docs/robot-format.md): 4 legs, 3 joints each, compliant links.
robot = fgc.load_robot(os.path.join(data, "robots", "ef1.yaml"))
print(robot, "| legs:", robot.leg_names)

# --- 2. Attitude of the body from the IMU log (docs/analysis.md): the gait period is detected
# by autocorrelation; axes hold the mean per-cycle extremes.
att = fgc.analyse_attitude(os.path.join(data, "samples", "imu", "XYZ_forwardNew_2.csv"))
print(f"IMU: period {att['period_s']:.2f} s, {att['cycles']} cycles, roll p2p "
      f"{att['axes']['roll']['mean_p2p_rad'] / DEG:.2f} deg, pitch p2p "
      f"{att['axes']['pitch']['mean_p2p_rad'] / DEG:.2f} deg")

# --- 3. The offline FGC table of an ambling gait with the measured period, on the ceiling.
gait = fgc.Gait(robot, fgc.GaitOptions(period_s=round(att["period_s"], 2)))
table = fgc.build_compensation_table(robot, gait)
t = table.arrays()  # numpy: dq_rad (samples, legs, joints), force_N (samples, legs, 3), ...
print(f"table: {len(table)} samples, max |dq| {np.abs(t['dq_rad']).max() / DEG:.2f} deg, "
      f"stance fz in [{t['force_N'][..., 2][t['stance']].min():.2f}, "
      f"{t['force_N'][..., 2][t['stance']].max():.2f}] N")

# --- 4. The online compensator at the table's second sampling instant: same commands.
comp = fgc.OnlineCompensator(robot)
k = 1
summary = comp.update(gait.stance(t["t_s"][k]), gait.feet(t["t_s"][k]))
print("online:", summary.brief_report())
assert summary.converged
np.testing.assert_allclose(comp.q_cmd_rad, t["q_cmd_rad"][k], atol=1e-9)
print("online dq (deg) per leg:\n", np.round(comp.dq_rad / DEG, 3))
