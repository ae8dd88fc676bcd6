#!/usr/bin/env python3
"""Timing of the bindings' hot calls (not a test; run by hand under the build lock):

  PYTHONPATH=build/python python3 tests/python/bench_python.py

Medians over repetitions of: an online compensator update over an ambling cycle (the C++
counterpart is tests/fgc/bench_fgc.cpp BM_OnlineUpdateWarm), and a warm-started
inverse leg solve (LegSolver.q_cmd; target < 10 us).
"""
import os
import statistics
import time

import fgc

robot = fgc.load_robot(os.path.join(fgc.data_dir(), "robots", "ef1.yaml"))


def median_us(fn, calls, repetitions=5):
    fn()  # warm up
    runs = []
    for _ in range(repetitions):
        t0 = time.perf_counter()
        for i in range(calls):
            fn(i)
        runs.append((time.perf_counter() - t0) / calls * 1e6)
    return statistics.median(runs), runs


gait = fgc.Gait(robot)
ticks = [(gait.stance_mask(0.05 * i), gait.feet(0.05 * i)) for i in range(160)]
comp = fgc.OnlineCompensator(robot)
for m, f in ticks:
    comp.update_mask(m, f)


def update(i=0):
    m, f = ticks[i % len(ticks)]
    comp.update_mask(m, f)


names = [gait.stance(0.05 * i) for i in range(160)]


def update_names(i=0):
    comp.update(names[i % 160], ticks[i % 160][1])


solver = fgc.LegSolver(robot, "RF")
base = fgc.nominal_feet(robot)[robot.leg_index("RF")]
targets = [base + [0.0005 * (i % 7), 0, 0] for i in range(16)]
force = [0.0, 0.0, -2.0]


def leg(i=0):
    solver.q_cmd(targets[i % 16], force)


for name, fn, calls in [("OnlineCompensator.update_mask", update, 1600),
                        ("OnlineCompensator.update (names)", update_names, 1600),
                        ("LegSolver.q_cmd (warm)", leg, 16000)]:
    med, runs = median_us(fn, calls)
    print(f"{name:36s} median {med:8.2f} us  (runs: {', '.join(f'{r:.2f}' for r in runs)})")
