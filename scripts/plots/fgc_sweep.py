#!/usr/bin/env python3
"""Analogue of the paper's Fig. comp(b): z-compensation of the stance legs vs
D_m for several S, from the CSV written by `fgc sweep` (one panel per leg).
Usage: fgc_sweep.py fgc_sweep.csv out.png"""
import csv
import sys

import fgc_style as st


def main():
    src, dst = sys.argv[1], sys.argv[2]
    data = {}
    with open(src, newline="") as f:
        for row in csv.DictReader(f):
            key = (row["leg"], float(row["s"]))
            data.setdefault(key, ([], []))
            data[key][0].append(float(row["D_m_mm"]))
            data[key][1].append(float(row["dz_mm"]))
    legs = sorted({k[0] for k in data})
    fig, axes = st.figure(len(legs), 1, height_mm=20 + 32 * len(legs), sharex=True, sharey=True)
    flat = list(axes.flat)
    for ax, leg in zip(flat, legs):
        for (lg, s), (x, y) in sorted(data.items()):
            if lg == leg:
                ax.plot(x, y, label=f"S = {s:g} I6")
        ax.set_ylabel(f"{leg}: z comp. (mm)")
        ax.grid(True)
    flat[-1].set_xlabel("CoM offset $D_m$ (mm)")
    st.legend(flat[0], ncol=3)
    fig.suptitle("stance-leg z compensation (+ towards the body)")
    st.save(fig, dst)


if __name__ == "__main__":
    main()
