#!/usr/bin/env python3
"""Figure of `fgc find-segments`: the foot tag's centre (minus the body
reference tag's) over the frames, with the steady segments it found shaded
(unloaded / loaded) and labelled with their case.
Usage: calib_segments.py tracks.csv segments.csv out.png FOOT_ID [REF_ID]"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    tracks, segments, out, foot = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
    ref = int(sys.argv[5]) if len(sys.argv) > 5 else None
    by_frame = {}
    with open(tracks, newline="") as f:
        for r in csv.DictReader(f):
            by_frame.setdefault(int(r["frame"]), {})[int(r["tag_id"])] = (
                float(r["cx_px"]), float(r["cy_px"]))
    frames, xs, ys = [], [], []
    for fr in sorted(by_frame):
        tags = by_frame[fr]
        if foot not in tags or (ref is not None and ref not in tags):
            continue
        x, y = tags[foot]
        if ref is not None:
            x, y = x - tags[ref][0], y - tags[ref][1]
        frames.append(fr)
        xs.append(x)
        ys.append(y)
    with open(segments, newline="") as f:
        segs = list(csv.DictReader(f))
    fig, ax = plt.subplots(2, 1, figsize=(11, 5.5), sharex=True)
    for a, v, name in ((ax[0], xs, "x"), (ax[1], ys, "y")):
        a.plot(frames, v, ".-", ms=2, lw=0.7, color="k")
        a.set_ylabel(f"foot {name} [px]" + (f" (minus tag {ref})" if ref is not None else ""))
        a.grid(alpha=0.3)
        for s in segs:
            lo, hi = int(s["first_frame"]), int(s["last_frame"])
            color = "tab:blue" if s["role"] == "unloaded" else "tab:orange"
            a.axvspan(lo - 0.5, hi + 0.5, color=color, alpha=0.25, lw=0)
    for s in segs:
        if s["role"] == "loaded":
            ax[0].annotate(s["case"], (int(s["first_frame"]), 1.0), xycoords=("data", "axes fraction"),
                           fontsize=6, ha="left", va="bottom", rotation=90)
    ax[1].set_xlabel("frame")
    ax[0].set_title(f"{len(segs)} steady segments: blue unloaded, orange loaded", fontsize=10, pad=18)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
