#!/usr/bin/env python3
"""Figure of `fgc find-segments`: the foot tag's centre (minus the body
reference tag's) over the frames, with the steady segments it found shaded
(unloaded / loaded) and labelled with their case.
Usage: calib_segments.py tracks.csv segments.csv out.png FOOT_ID [REF_ID]"""
import csv
import sys

import fgc_style as st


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
    fig, axs = st.figure(2, 1, height_mm=95, sharex=True)
    ax = axs[:, 0]
    for a, v, name in ((ax[0], xs, "x"), (ax[1], ys, "y")):
        a.plot(frames, v, ".-", ms=1.5, lw=0.6, color="k")
        a.set_ylabel(f"foot tag {name} (px)" + (f"\nminus tag {ref}" if ref is not None else ""))
        a.grid(True)
        for s in segs:
            lo, hi = int(s["first_frame"]), int(s["last_frame"])
            color = "tab:blue" if s["role"] == "unloaded" else "tab:orange"
            a.axvspan(lo - 0.5, hi + 0.5, color=color, alpha=0.25, lw=0)
    # The case of each loaded segment as a tick label above the top panel (outside the data).
    loaded = [s for s in segs if s["role"] == "loaded"]
    top = ax[0].secondary_xaxis("top")
    top.set_xticks([(int(s["first_frame"]) + int(s["last_frame"])) / 2 for s in loaded],
                   [s["case"] for s in loaded], rotation=90)
    top.tick_params(length=0)
    ax[1].set_xlabel("video frame (unitless)")
    fig.suptitle(f"{len(segs)} steady segments: blue unloaded,\norange loaded (case above)")
    st.save(fig, out)


if __name__ == "__main__":
    main()
