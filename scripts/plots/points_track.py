#!/usr/bin/env python3
"""Figure of markerless point tracks from an xypts CSV (DLTdv layout).

usage: points_track.py XYPTS.csv OUT.png FPS [ROW0_FRAME [down|up]]

XYPTS.csv: header pt1_cam1_X,pt1_cam1_Y,...; one row per frame, NaN = not
tracked; ROW0_FRAME is the video frame of the first row (0 for `--rows all`);
down|up: the file's y direction (default down; `track-points --y-up` writes up).
Left: x and y [px] over video time [s]; right: the paths as seen in the image.
Reads only the CSV, so the figure is reproducible from the data.
"""
import csv
import math
import re
import sys

import fgc_style as st


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    path, out, fps = sys.argv[1], sys.argv[2], float(sys.argv[3])
    row0 = int(sys.argv[4]) if len(sys.argv) > 4 else 0
    y_up = len(sys.argv) > 5 and sys.argv[5] == "up"
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], rows[1:]
    npts = len(header) // 2
    cols = [[float(r[c]) for r in data] for c in range(2 * npts)]
    t = [(row0 + i) / fps for i in range(len(data))]
    fig, axs = st.figure(2, 1, height_mm=150, height_ratios=[1.0, 1.6])
    ax1, ax2 = axs[:, 0]
    for p in range(npts):
        x, y = cols[2 * p], cols[2 * p + 1]
        keep = [i for i in range(len(t)) if not math.isnan(x[i])]
        if not keep:
            continue
        name = header[2 * p].replace("_cam1_X", "")
        name = re.sub(r"^pt(\d+)$", r"point \1", name)
        c = "C%d" % (p % 10)
        # Full arrays: matplotlib breaks the lines at NaN (lost frames stay gaps).
        ax1.plot(t, x, "-", color=c, label=name + ", x")
        ax1.plot(t, y, "--", color=c, label=name + ", y")
        ax2.plot(x, y, "-", color=c, label=name)
        ax2.plot(x[keep[0]], y[keep[0]], "o", ms=3, color=c)
    ax1.set_xlabel("video time (s)")
    ax1.set_ylabel("image position (px)")
    ax1.grid(True)
    st.legend(ax1, ncol=4)
    ax2.set_xlabel("image x (px)")
    ax2.set_ylabel("image y, up (px)" if y_up else "image y, down (px)")
    if not y_up:
        ax2.invert_yaxis()
    # Equal aspect: the paths keep their true shape in the image.
    ax2.set_aspect("equal", adjustable="datalim")
    ax2.grid(True)
    ax2.set_title("paths in the image (o: first tracked frame)")
    st.save(fig, out, dpi=300)


if __name__ == "__main__":
    main()
