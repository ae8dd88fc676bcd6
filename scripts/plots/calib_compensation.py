#!/usr/bin/env python3
"""FGC compensation of the fitted vs the true robot (demo): one panel per leg (small
multiples, shared axes) with the true and the fitted z compensation, and a last panel with
each leg's |fitted - true| against the 0.2 mm acceptance.

usage: calib_compensation.py compensation_compare.csv summary.json out.png
Reads only the CSV/JSON written by `fgc demo`.
"""
import csv
import json
import sys

import fgc_style as st


def main():
    with open(sys.argv[1], newline="") as f:
        rows = list(csv.DictReader(f))
    with open(sys.argv[2]) as f:
        summary = json.load(f)
    out = sys.argv[3]
    legs = []
    for r in rows:
        if r["leg"] not in legs:
            legs.append(r["leg"])
    fig, axs = st.figure(len(legs) + 1, 1, height_mm=26 * len(legs) + 50, sharex=True)
    axs = axs[:, 0]
    for ax in axs[1:len(legs)]:
        ax.sharey(axs[0])  # the legs compare on one scale (shared before drawing: autoscaled)
    for ax, leg in zip(axs, legs):
        rr = [r for r in rows if r["leg"] == leg]
        t = [float(r["t_s"]) for r in rr]
        ax.step(t, [float(r["comp_true_z_mm"]) for r in rr], where="post", lw=2, alpha=0.5,
                color="C0", label="true stiffness")
        ax.step(t, [float(r["comp_fitted_z_mm"]) for r in rr], where="post", ls="--",
                color="C1", label="fitted stiffness")
        ax.set_ylabel(f"{leg}: z (mm)")
        ax.grid(True)
    st.legend(axs[0], ncol=2)
    fig.suptitle("z compensation (cmd − desired) per leg")
    last = axs[-1]
    for k, leg in enumerate(legs):
        rr = [r for r in rows if r["leg"] == leg]
        last.step([float(r["t_s"]) for r in rr], [float(r["diff_mm"]) for r in rr],
                  where="post", color=f"C{k + 2}", label=leg)
    last.axhline(0.2, color="r", ls=":", label="0.2 mm acceptance")
    last.set_ylabel("|fitted − true| (mm)\nworst %.4f mm" % summary["compensation_max_diff_mm"])
    last.set_xlabel("gait time (s)")
    last.grid(True)
    st.legend(last, ncol=3)
    st.save(fig, out)


if __name__ == "__main__":
    main()
