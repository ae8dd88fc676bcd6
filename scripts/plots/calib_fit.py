#!/usr/bin/env python3
"""Measured vs predicted foot displacement of a stiffness calibration, plus the
fitted parameters with their 95 % intervals (relative to truth when known).

usage: calib_fit.py cases.csv report.json out.png
Reads only the CSV/JSON written by `fgc calibrate --report DIR`.
Top: predicted vs measured per case and axis; middle: residual per case (markers only, the
cases are unrelated) with each axis's +-2 sigma interval; bottom: the fitted parameters.
"""
import csv
import json
import sys

import fgc_style as st

COLOURS = {"x": "tab:red", "y": "tab:green", "z": "tab:blue"}


def main():
    cases_csv, report_json, out_png = sys.argv[1:4]
    with open(cases_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    with open(report_json) as f:
        report = json.load(f)
    params = [p for p in report["parameters"] if not p.get("fixed")]
    # Three rows laid out on their own (subfigures): the long parameter names of the last do
    # not narrow the other two.
    heights = [62.0, 62.0, 22.0 + 5.0 * len(params)]
    fig = st.plt.figure(figsize=(st.WIDTH_MM * st.MM, sum(heights) * st.MM), layout="constrained")
    ax1, ax2, ax3 = (sub.subplots() for sub in fig.subfigures(3, 1, height_ratios=heights))
    axes_present = [a for a in COLOURS if any(r["axis"] == a for r in rows)]
    lo, hi = 0.0, 0.0
    for axis in axes_present:
        rr = [r for r in rows if r["axis"] == axis]
        m = [float(r["measured_mm"]) for r in rr]
        p = [float(r["predicted_mm"]) for r in rr]
        s = [float(r["sigma_mm"]) for r in rr]
        ax1.errorbar(m, p, xerr=s, fmt="o", ms=3, lw=0.8, color=COLOURS[axis],
                     label=f"{axis} (body frame)")
        lo, hi = min(lo, *m, *p), max(hi, *m, *p)
    ax1.plot([lo, hi], [lo, hi], "k--", lw=0.6, label="measured = predicted")
    ax1.set_xlabel("measured displacement (mm)")
    ax1.set_ylabel("predicted displacement (mm)")
    ax1.grid(True)
    st.legend(ax1, ncol=2)

    names = []
    for r in rows:
        if r["case"] not in names:
            names.append(r["case"])
    width = 0.8 / max(1, len(axes_present))
    for k, axis in enumerate(axes_present):
        by_case = {r["case"]: r for r in rows if r["axis"] == axis}
        xs = [i - 0.4 + width * (k + 0.5) for i, n in enumerate(names) if n in by_case]
        res = [(float(by_case[n]["predicted_mm"]) - float(by_case[n]["measured_mm"])) * 1000
               for n in names if n in by_case]
        sig = [2 * float(by_case[n]["sigma_mm"]) * 1000 for n in names if n in by_case]
        # The +-2 sigma interval of each case as a bar behind its residual (no lines: unrelated).
        ax2.bar(xs, [2 * s for s in sig], bottom=[-s for s in sig], width=width * 0.9,
                color=COLOURS[axis], alpha=0.2, lw=0, label=f"{axis}: ±2σ")
        ax2.plot(xs, res, "o", ms=3, ls="none", color=COLOURS[axis], label=f"{axis}: residual")
    ax2.axhline(0, color="k", lw=0.5)
    ax2.set_xticks(range(len(names)))
    ax2.set_xticklabels(names, rotation=90)
    ax2.set_xlim(-0.6, len(names) - 0.4)
    ax2.set_xlabel("bench case (unitless)")
    stats = report.get("residual_statistics", {})
    ax2.set_ylabel("predicted − measured (µm)\nrms %.1f µm, χ²/dof %.2f"
                   % (1000 * stats.get("rms_mm", 0), stats.get("chi2_per_dof", 0)))
    ax2.grid(True, axis="y")
    st.legend(ax2, ncol=3)

    truth = any("truth" in p for p in params)
    ref = [p.get("truth", p["value"]) for p in params]
    rel = [100 * (p["value"] - r) / r for p, r in zip(params, ref)]
    lo_e = [100 * (p["value"] - (p["ci95_low"] or p["value"])) / r for p, r in zip(params, ref)]
    hi_e = [100 * ((p["ci95_high"] or p["value"]) - p["value"]) / r for p, r in zip(params, ref)]
    ypos = list(range(len(params)))
    ax3.errorbar(rel, ypos, xerr=[lo_e, hi_e], fmt="o", ms=3, color="k", capsize=2, lw=0.8)
    ax3.axvline(0, color="tab:green" if truth else "0.5", lw=0.8)
    ax3.set_yticks(ypos)
    ax3.set_yticklabels([st.pretty(p["name"]) + ("" if p["identifiable"] else " (unident.)")
                         for p in params])
    ax3.invert_yaxis()
    ax3.set_xlabel("error vs truth (%)" if truth else "deviation from fitted value (%)")
    ax3.set_title("fitted parameters, 95 % intervals", loc="right")
    ax3.set_ylabel("parameter (unitless)")
    ax3.grid(True, axis="x")
    st.save(fig, out_png)


if __name__ == "__main__":
    main()
