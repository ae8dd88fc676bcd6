#!/usr/bin/env python3
"""Predicted body roll, pitch and CoM height over a gait cycle, with and
without FGC, from the CSV written by `fgc simulate`.
Usage: fgc_simulate.py fgc_simulate.csv out.png"""
import csv
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    src, dst = sys.argv[1], sys.argv[2]
    cols = {}
    with open(src, newline="") as f:
        for row in csv.DictReader(f):
            for k, v in row.items():
                cols.setdefault(k, []).append(v)
    t = [float(v) for v in cols["t_s"]]
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7.5), sharex=True)
    specs = [("roll", "deg", "roll (deg)"), ("pitch", "deg", "pitch (deg)"),
             ("com_dz", "mm", "CoM height change (mm)")]
    for ax, (name, unit, label) in zip(axes, specs):
        for tag, style, legend in (("nofgc", "-", "No FGC"), ("fgc", "-", "FGC")):
            y = [float(v) for v in cols[f"{name}_{tag}_{unit}"]]
            p2p = max(y) - min(y)
            ax.plot(t, y, style, label=f"{legend} (p-p {p2p:.3g} {unit})")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    # Shade the phases with a swing leg (stance lists with fewer legs).
    stance = cols["stance"]
    full = max(len(s.split(",")) for s in stance)
    for i in range(len(t) - 1):
        if len(stance[i].split(",")) < full:
            for ax in axes:
                ax.axvspan(t[i], t[i + 1], color="0.9", lw=0)
    axes[-1].set_xlabel("time in cycle (s); grey = a leg swings")
    axes[0].set_title("Predicted body attitude (whole-robot sag model)")
    fig.tight_layout()
    fig.savefig(dst, dpi=120)


if __name__ == "__main__":
    main()
