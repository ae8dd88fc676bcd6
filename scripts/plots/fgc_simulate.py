#!/usr/bin/env python3
"""Predicted body roll, pitch and CoM height over a gait cycle, with and
without FGC, from the CSV written by `fgc simulate`. Grey bands: phases with a
swing leg, named above the top panel; p-p: peak-to-peak without -> with FGC.
Usage: fgc_simulate.py fgc_simulate.csv out.png"""
import csv
import sys

import fgc_style as st


def main():
    src, dst = sys.argv[1], sys.argv[2]
    cols = {}
    with open(src, newline="") as f:
        for row in csv.DictReader(f):
            for k, v in row.items():
                cols.setdefault(k, []).append(v)
    t = [float(v) for v in cols["t_s"]]
    fig, axes = st.figure(3, 1, height_mm=120, sharex=True)
    axes = axes[:, 0]
    specs = [("roll", "deg", "roll (deg)"), ("pitch", "deg", "pitch (deg)"),
             ("com_dz", "mm", "CoM height change (mm)")]
    for ax, (name, unit, label) in zip(axes, specs):
        p2p = []
        for tag, legend in (("nofgc", "No FGC"), ("fgc", "FGC")):
            y = [float(v) for v in cols[f"{name}_{tag}_{unit}"]]
            ax.plot(t, y, "-", label=legend)
            p2p.append(f"{max(y) - min(y):.3g}")
        ax.set_ylabel(f"{label}\np-p {p2p[0]} → {p2p[1]}")
        ax.grid(True)
    st.figure_legend(fig, axes[0], ncol=2)
    # Shade the phases with a swing leg (stance lists with fewer legs) and name that leg.
    stance = [s.split(",") for s in cols["stance"]]
    legs = []
    for s in stance:
        legs += [leg for leg in s if leg not in legs]
    bands = []  # [start, end, swinging legs]
    for i in range(len(t) - 1):
        swing = ",".join(leg for leg in legs if leg not in stance[i])
        if not swing:
            continue
        if bands and bands[-1][2] == swing and bands[-1][1] == t[i]:
            bands[-1][1] = t[i + 1]
        else:
            bands.append([t[i], t[i + 1], swing])
    for lo, hi, swing in bands:
        for ax in axes:
            ax.axvspan(lo, hi, color="0.9", lw=0)
    # The swinging leg of each band as a tick label above the top panel (outside the data).
    top = axes[0].secondary_xaxis("top")
    top.set_xticks([(lo + hi) / 2 for lo, hi, _ in bands], [swing for _, _, swing in bands])
    top.tick_params(length=0)
    top.set_xlabel("swing leg (grey bands)")
    axes[-1].set_xlabel("time in cycle (s)")
    st.save(fig, dst)


if __name__ == "__main__":
    main()
