#!/usr/bin/env python3
"""Measured vs predicted body attitude over the gait cycle, from the phase_fit.csv of
`fgc calibrate-walk --report DIR` or `fgc validate --out DIR`: per log one column, rows
roll and pitch (and yaw when fitted): measured bin means with +-1 sigma (cycle-to-cycle),
the model's prediction with the fitted offsets, phase shift and mounting yaw.
Usage: walk_fit.py phase_fit.csv summary.json out.png TITLE"""
import csv
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    src, summary, dst, title = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4]
    rows = list(csv.DictReader(open(src, newline="")))
    with open(summary) as f:
        info = json.load(f)
    logs = []
    for r in rows:
        if r["file"] not in logs:
            logs.append(r["file"])
    fit_yaw = bool(info.get("options", {}).get("fit_yaw", False))
    axes_names = ["roll", "pitch"] + (["yaw"] if fit_yaw else [])
    per_log = info.get("logs", info.get("files", {}))
    fig, axes = plt.subplots(len(axes_names), len(logs), figsize=(6.5 * len(logs), 2.8 * len(axes_names)),
                             sharex=True, squeeze=False)
    for c, name in enumerate(logs):
        lrows = [r for r in rows if r["file"] == name]
        cond = lrows[0]["condition"].replace("no_fgc", "No FGC").replace("fgc", "FGC")
        meta = per_log.get(name, {})
        rms = meta.get("phase_rms_deg", {})
        for a, axis in enumerate(axes_names):
            ar = [r for r in lrows if r["axis"] == axis]
            t = [float(r["phase_centre_s"]) for r in ar]
            m = [float(r["measured_deg"]) for r in ar]
            s = [float(r["sigma_deg"]) for r in ar]
            p = [float(r["predicted_deg"]) for r in ar]
            ax = axes[a][c]
            ax.fill_between(t, [x - y for x, y in zip(m, s)], [x + y for x, y in zip(m, s)],
                            color="C0", alpha=0.25, lw=0)
            ax.plot(t, m, "-", color="C0", label="measured (bin mean, +-1 sigma)")
            ax.plot(t, p, "-", color="C3", label="model (fitted nuisance)")
            ax.set_ylabel(f"{axis} (deg)")
            ax.grid(True, alpha=0.3)
            r = rms.get(axis)
            if a == 0:
                ax.set_title(f"{name} ({cond})", fontsize=9)
            if r is not None:
                ax.text(0.01, 0.97, f"phase rms {r:.2f} deg", transform=ax.transAxes, va="top",
                        fontsize=8)
            if a == 0 and c == 0:
                ax.legend(loc="best", fontsize=7)
        axes[-1][c].set_xlabel("gait phase from onset (s)")
    fq = info.get("fit_quality")
    head = title
    if fq:
        head += f"   chi2/dof {fq['chi2_per_dof']:.3g} ({'ok' if fq['ok'] else 'NOT ok'})"
    fig.suptitle(head, fontsize=10)
    fig.tight_layout()
    fig.savefig(dst, dpi=110)


if __name__ == "__main__":
    main()
