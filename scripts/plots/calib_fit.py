#!/usr/bin/env python3
"""Measured vs predicted foot displacement of a stiffness calibration, plus the
fitted parameters with their 95 % intervals (relative to truth when known).

usage: calib_fit.py cases.csv report.json out.png
Reads only the CSV/JSON written by `fgc calibrate --report DIR`.
"""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    cases_csv, report_json, out_png = sys.argv[1:4]
    rows = list(csv.DictReader(open(cases_csv)))
    report = json.load(open(report_json))
    fig, (ax1, ax2, ax3) = plt.subplots(1, 3, figsize=(16, 5.2))
    colours = {"x": "tab:red", "y": "tab:green", "z": "tab:blue"}
    lo, hi = 0.0, 0.0
    for axis, col in colours.items():
        m = [float(r["measured_mm"]) for r in rows if r["axis"] == axis]
        p = [float(r["predicted_mm"]) for r in rows if r["axis"] == axis]
        s = [float(r["sigma_mm"]) for r in rows if r["axis"] == axis]
        if not m:
            continue
        ax1.errorbar(m, p, xerr=s, fmt="o", ms=4, color=col, label=f"{axis} (body)")
        lo, hi = min(lo, *m, *p), max(hi, *m, *p)
    ax1.plot([lo, hi], [lo, hi], "k--", lw=0.8, label="measured = predicted")
    ax1.set_xlabel("measured displacement (mm)")
    ax1.set_ylabel("predicted displacement (mm)")
    ax1.set_title("foot displacement per case and axis")
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)

    names = [r["case"] for r in rows if r["axis"] == "x"]
    for axis, col in colours.items():
        res = [(float(r["predicted_mm"]) - float(r["measured_mm"])) * 1000 for r in rows if r["axis"] == axis]
        ax2.plot(range(len(res)), res, "o-", ms=3, lw=0.6, color=col, label=axis)
    sig = [float(r["sigma_mm"]) * 1000 for r in rows if r["axis"] == "z"]
    ax2.fill_between(range(len(sig)), [-2 * v for v in sig], [2 * v for v in sig], color="0.85",
                     label="+-2 sigma (z)")
    ax2.set_xticks(range(len(names)))
    ax2.set_xticklabels(names, rotation=90, fontsize=6)
    ax2.set_ylabel("predicted - measured (um)")
    stats = report.get("residual_statistics", {})
    ax2.set_title("residuals: rms %.4f mm, chi2/dof %.2f" % (stats.get("rms_mm", 0), stats.get("chi2_per_dof", 0)))
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)

    params = [p for p in report["parameters"] if not p.get("fixed")]
    ref = [p.get("truth", p["value"]) for p in params]
    rel = [100 * (p["value"] - r) / r for p, r in zip(params, ref)]
    lo_e = [100 * (p["value"] - (p["ci95_low"] or p["value"])) / r for p, r in zip(params, ref)]
    hi_e = [100 * ((p["ci95_high"] or p["value"]) - p["value"]) / r for p, r in zip(params, ref)]
    ypos = range(len(params))
    ax3.errorbar(rel, ypos, xerr=[lo_e, hi_e], fmt="o", color="k", capsize=3)
    ax3.axvline(0, color="tab:green" if any("truth" in p for p in params) else "0.5", lw=1)
    ax3.set_yticks(list(ypos))
    ax3.set_yticklabels([p["name"] + ("" if p["identifiable"] else " (unident.)") for p in params], fontsize=8)
    ax3.set_xlabel("% error vs truth, with 95 % interval" if any("truth" in p for p in params)
                   else "% of fitted value, 95 % interval")
    ax3.set_title("fitted stiffness parameters")
    ax3.grid(alpha=0.3)
    fig.tight_layout()
    tmp = out_png + ".tmp.png"
    fig.savefig(tmp, dpi=110)
    os.replace(tmp, out_png)


if __name__ == "__main__":
    main()
