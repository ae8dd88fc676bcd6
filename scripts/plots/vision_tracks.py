#!/usr/bin/env python3
"""Figure of `fgc track` output: per tag, centre displacement from its first
observation [px] over time, and (if the CSV has poses) the translation
displacement [mm]. One colour per tag, one line style per component, the same
in both panels; a component that stays at zero is left out (named in the panel).
Usage: vision_tracks.py tracks.csv out.png [title]"""
import csv
import sys

import fgc_style as st

STYLES = {"x": "-", "y": "--", "z": ":"}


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
    fig, axes = st.figure(n, 1, height_mm=25 + 50 * n, sharex=True)
    axes = axes[:, 0]
    flat = [[], []]  # components left out because they stay at zero, per panel

    def draw(ax, k, t, values, tag_id, comp):
        if max(abs(v) for v in values) < 1e-9:
            flat[k].append(f"tag {tag_id} {comp}")
            return
        ax.plot(t, values, STYLES[comp], color=f"C{sorted(tags).index(tag_id) % 10}",
                label=f"tag {tag_id}, {comp}")

    for tag_id, rs in sorted(tags.items()):
        t = [float(r["time_s"]) for r in rs]
        for comp, key in (("x", "cx_px"), ("y", "cy_px")):
            v0 = float(rs[0][key])
            draw(axes[0], 0, t, [float(r[key]) - v0 for r in rs], tag_id, comp)
        if has_pose:
            for comp, key in (("x", "tx_mm"), ("y", "ty_mm"), ("z", "tz_mm")):
                v0 = float(rs[0][key])
                draw(axes[1], 1, t, [float(r[key]) - v0 for r in rs], tag_id, comp)
    axes[0].set_ylabel("image centre\ndisplacement (px)")
    if has_pose:
        axes[1].set_ylabel("camera-frame translation\ndisplacement (mm)")
    for k, ax in enumerate(axes):
        ax.grid(True)
        leg = st.legend(ax, ncol=3, title=("not drawn, constant 0: " + ", ".join(flat[k]))
                        if flat[k] else None)
        if leg is not None:
            leg._legend_box.align = "left"  # the title over the first column
    axes[-1].set_xlabel("time (s)")
    fig.suptitle(title)
    st.save(fig, out)


if __name__ == "__main__":
    main()
