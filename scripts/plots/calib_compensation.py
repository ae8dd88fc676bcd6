#!/usr/bin/env python3
"""FGC compensation of the fitted vs the true robot (demo).

usage: calib_compensation.py compensation_compare.csv summary.json out.png
Reads only the CSV/JSON written by `fgc demo`.
"""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    rows = list(csv.DictReader(open(sys.argv[1])))
    summary = json.load(open(sys.argv[2]))
    out = sys.argv[3]
    legs = sorted({r["leg"] for r in rows})
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(10, 7), sharex=True)
    for leg in legs:
        rr = [r for r in rows if r["leg"] == leg]
        t = [float(r["t_s"]) for r in rr]
        a1.step(t, [float(r["comp_true_z_mm"]) for r in rr], where="post", lw=2, alpha=0.5, label=f"{leg} true")
        a1.step(t, [float(r["comp_fitted_z_mm"]) for r in rr], where="post", ls="--", label=f"{leg} fitted")
        a2.step(t, [float(r["diff_mm"]) for r in rr], where="post", label=leg)
    a1.set_ylabel("z compensation (cmd - desired), mm")
    a1.set_title("FGC table (ambling): fitted vs true stiffness")
    a1.legend(fontsize=7, ncol=4)
    a1.grid(alpha=0.3)
    a2.axhline(0.2, color="r", ls=":", label="0.2 mm acceptance")
    a2.set_ylabel("|foot_cmd fitted - true|, mm")
    a2.set_xlabel("gait time, s")
    a2.set_title("worst entry %.4f mm" % summary["compensation_max_diff_mm"])
    a2.legend(fontsize=7)
    a2.grid(alpha=0.3)
    fig.tight_layout()
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
