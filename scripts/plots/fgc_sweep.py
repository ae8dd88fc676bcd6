#!/usr/bin/env python3
"""Analogue of the paper's Fig. comp(b): z-compensation of the stance legs vs
D_m for several S, from the CSV written by `fgc sweep`.
Usage: fgc_sweep.py fgc_sweep.csv out.png"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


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
    fig, axes = plt.subplots(1, len(legs), figsize=(4 * len(legs), 3.8), sharey=True)
    if len(legs) == 1:
        axes = [axes]
    for ax, leg in zip(axes, legs):
        for (lg, s), (x, y) in sorted(data.items()):
            if lg == leg:
                ax.plot(x, y, label=f"s = {s:g}")
        ax.set_title(f"{leg}")
        ax.set_xlabel("D_m (mm)")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("z compensation (mm, + towards body)")
    axes[-1].legend(fontsize=8)
    fig.suptitle("Stance-leg z compensation vs D_m (S = s I6)")
    fig.tight_layout()
    fig.savefig(dst, dpi=120)


if __name__ == "__main__":
    main()
