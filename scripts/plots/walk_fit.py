#!/usr/bin/env python3
"""Measured vs predicted body attitude over the gait cycle, from the phase_fit.csv of
`fgc calibrate-walk --report DIR` or `fgc validate --out DIR`: per log one column, rows
roll and pitch (and yaw when fitted): measured bin means with +-2 sigma (cycle-to-cycle),
the model's prediction with the fitted offsets, phase shift and mounting yaw.
Usage: walk_fit.py phase_fit.csv summary.json out.png TITLE"""
import csv
import json
import sys

import fgc_style as st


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
    fig, axes = st.figure(len(axes_names), len(logs), height_mm=30 + 40 * len(axes_names),
                          sharex=True)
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
            ax.fill_between(t, [x - 2 * y for x, y in zip(m, s)], [x + 2 * y for x, y in zip(m, s)],
                            color="C0", alpha=0.25, lw=0)
            ax.plot(t, m, "-", color="C0", label="measured (bin mean, ±2σ)")
            ax.plot(t, p, "-", color="C3", label="model (fitted nuisance)")
            ax.set_ylabel(f"{axis} (deg)")
            ax.grid(True, alpha=0.3)
        lines = [f"{name}", f"({cond})"] + [f"rms {a} {rms[a]:.2f} deg" for a in axes_names
                                            if rms.get(a) is not None]
        axes[0][c].set_title("\n".join(lines))
        axes[-1][c].set_xlabel("phase from onset (s)")
    fq = info.get("fit_quality")
    head = title
    if fq:
        head += f"\nχ²/dof {fq['chi2_per_dof']:.3g} ({'ok' if fq['ok'] else 'NOT ok'})"
    fig.suptitle(head)
    st.figure_legend(fig, axes[0][0], ncol=1)  # one for all panels, below them
    st.save(fig, dst)


if __name__ == "__main__":
    main()
