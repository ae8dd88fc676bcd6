#!/usr/bin/env python3
"""Figure of `fgc track` output: per tag, centre displacement from its first
observation [px] over time, and (if the CSV has poses) the translation
displacement [mm]. Usage: vision_tracks.py tracks.csv out.png [title]"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    path, out = sys.argv[1], sys.argv[2]
    title = sys.argv[3] if len(sys.argv) > 3 else path.split("/")[-1]  # fgc passes the CSV's name
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        sys.exit(f"{path}: no rows")
    has_pose = "tx_mm" in rows[0]
    tags = {}
    for r in rows:
        tags.setdefault(int(r["tag_id"]), []).append(r)
    n = 2 if has_pose else 1
    fig, axes = plt.subplots(n, 1, figsize=(8, 3.2 * n), sharex=True, squeeze=False)
    for tag_id, rs in sorted(tags.items()):
        t = [float(r["time_s"]) for r in rs]
        x0, y0 = float(rs[0]["cx_px"]), float(rs[0]["cy_px"])
        axes[0][0].plot(t, [float(r["cx_px"]) - x0 for r in rs], label=f"tag {tag_id} x")
        axes[0][0].plot(t, [float(r["cy_px"]) - y0 for r in rs], "--", label=f"tag {tag_id} y")
        if has_pose:
            p0 = [float(rs[0][k]) for k in ("tx_mm", "ty_mm", "tz_mm")]
            for k, name, style in ((0, "tx", "-"), (1, "ty", "--"), (2, "tz", ":")):
                key = ("tx_mm", "ty_mm", "tz_mm")[k]
                axes[1][0].plot(t, [float(r[key]) - p0[k] for r in rs], style, label=f"tag {tag_id} {name}")
    axes[0][0].set_ylabel("centre displacement [px]")
    axes[0][0].legend(fontsize=7, ncol=4)
    axes[0][0].grid(alpha=0.3)
    if has_pose:
        axes[1][0].set_ylabel("camera_T_tag translation\ndisplacement [mm]")
        axes[1][0].legend(fontsize=7, ncol=4)
        axes[1][0].grid(alpha=0.3)
    axes[-1][0].set_xlabel("time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
