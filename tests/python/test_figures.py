"""The figures of scripts/plots/ are paper-ready (docs/analysis.md, Figures).

Each script draws from small inputs generated here (the CSV/JSON columns the CLI writes) and
the drawn matplotlib figure is checked: every axes labelled with a unit, text >= 8 pt when the
figure is printed 85 mm wide, no code names as labels, legends outside the data, the requested
formats written. One CLI test checks --figure-format end to end.
"""
import csv
import json
import math
import os
import re
import runpy
import struct
import subprocess
import sys
import warnings
import xml.etree.ElementTree as ET

import pytest

from conftest import CLI, SOURCE_DIR

PLOTS = SOURCE_DIR / "scripts" / "plots"
sys.path.insert(0, str(PLOTS))
import fgc_style  # noqa: E402
import matplotlib.text  # noqa: E402

UNIT = re.compile(r"[(\[][^)\]]+[)\]]")
FILE_NAME = re.compile(r"\S+\.(csv|yaml|json|png|mp4|mkv|avi)\b")
CODE_NAME = re.compile(r"\b[A-Za-z]\w*_\w+\b|\b[A-Za-z]\w*\.[A-Za-z_]\w*\b")


def write_csv(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    return str(path)


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)
    return str(path)


# ---- inputs, one generator per script: (script, args) ----

def calib_fit(d):
    rows = []
    for i in range(5):
        for k, axis in enumerate("xyz"):
            m = 0.3 * (i + 1) * (k + 1)
            rows.append([f"p0{i + 1}", axis, m, m + 0.002 * (-1) ** i, 0.004])
    cases = write_csv(d / "cases.csv", ["case", "axis", "measured_mm", "predicted_mm", "sigma_mm"],
                      rows)
    params = [{"name": f"LF.link{j}.EI_{c}", "value": 1.0 + 0.01 * j, "truth": 1.0,
               "ci95_low": 0.95, "ci95_high": 1.07, "identifiable": j != 3, "fixed": False}
              for j in (1, 2, 3) for c in "xz"]
    report = write_json(d / "report.json", {"parameters": params, "residual_statistics":
                                            {"rms_mm": 0.002, "chi2_per_dof": 1.1}})
    return "calib_fit.py", [cases, report, str(d / "measured_vs_predicted.png")]


def calib_compensation(d):
    rows = [[leg, t, 0.5 * k + 0.1 * t, 0.5 * k + 0.1 * t + 0.01, 0.01]
            for k, leg in enumerate(["LF", "RF", "LH", "RH"]) for t in range(8)]
    c = write_csv(d / "compensation_compare.csv",
                  ["leg", "t_s", "comp_true_z_mm", "comp_fitted_z_mm", "diff_mm"], rows)
    s = write_json(d / "summary.json", {"compensation_max_diff_mm": 0.01})
    return "calib_compensation.py", [c, s, str(d / "compensation_compare.png")]


def analysis_track(d):
    T = 2.0
    series = [[name, g, 0.1 * i, 0.5 * i, math.sin(0.1 * i)]
              for name, g in (("data_10xypts.csv", "fgc"), ("data_03_1xypts.csv", "no_fgc"))
              for i in range(60)]
    write_csv(d / "track_series.csv", ["file", "group", "time_s", "forward_mm",
                                       "vertical_detrended_mm"], series)
    bands = [[g, 0.1 * i, 0.2 * i, 0.1, math.cos(i), 0.2, 3] for g in ("fgc", "no_fgc")
             for i in range(20)]
    write_csv(d / "track_bands.csv", ["group", "phase_s", "forward_mean_mm", "forward_std_mm",
                                      "vertical_mean_mm", "vertical_std_mm", "cycles"], bands)
    files = {n: {"speed_mm_s": 5.0, "vertical_spread_mm": 1.5, "cycles": 3}
             for n in ("data_10xypts.csv", "data_03_1xypts.csv")}
    write_json(d / "track.json", {"method": {"period_s": T}, "files": files})
    return "analysis_track.py", [str(d)]


def analysis_attitude(d):
    rows = [[n, 0.1 * i - 1, math.sin(0.1 * i), math.cos(0.1 * i), 0.01 * i, i // 20 - 1 if i >= 20 else -1]
            for n in ("XYZ_no_1.csv", "XYZ_fgc_2.csv") for i in range(80)]
    write_csv(d / "attitude_series.csv", ["file", "time_from_onset_s", "roll_deg", "pitch_deg",
                                          "yaw_deg", "cycle"], rows)
    ax = {a: {"mean_max_deg": 1.0, "mean_min_deg": -1.0} for a in ("roll", "pitch", "yaw")}
    files = {n: dict(group=g, onset_s=1.0, end_s=7.0, period_s=2.0, cycles=3,
                     end_reason="gyro_quiet",
                     per_cycle=[{"start_s": 1.0 + 2 * k, "end_s": 3.0 + 2 * k} for k in range(3)],
                     **ax)
             for n, g in (("XYZ_no_1.csv", "no_fgc"), ("XYZ_fgc_2.csv", "fgc"))}
    write_json(d / "attitude.json", {"files": files, "groups": {"fgc": ax, "no_fgc": ax},
                                     "ratios": {"roll_p2p": 2.0, "pitch_p2p": 1.5,
                                                "yaw_p2p": 1.1}})
    return "analysis_attitude.py", [str(d)]


def analysis_trials(d):
    conds = {n: {"success_rate": r, "wilson95": [r - 0.2, min(1.0, r + 0.1)], "text": t,
                 "label": lab}
             for n, r, t, lab in (("no_fgc", 0.4, "4/10", "No FGC"), ("fgc", 0.9, "9/10", "FGC"))}
    write_json(d / "trials.json", {"order": ["no_fgc", "fgc"], "conditions": conds,
                                   "fisher_exact_p": 0.05})
    return "analysis_trials.py", [str(d)]


SIM_STANCE = ["LF,RF,LH,RH", "RF,LH,RH", "LF,RF,LH,RH", "LF,LH,RH", "LF,RF,LH,RH", "LF,RF,RH",
              "LF,RF,LH,RH"]


def fgc_simulate(d):
    rows = [[0.5 * i, i, SIM_STANCE[i], 0.1 * i, -0.1 * i, 0.2, 0.01 * i, -0.01 * i, 0.02]
            for i in range(len(SIM_STANCE))]
    c = write_csv(d / "fgc_simulate.csv", ["t_s", "phase", "stance", "roll_nofgc_deg",
                                           "pitch_nofgc_deg", "com_dz_nofgc_mm", "roll_fgc_deg",
                                           "pitch_fgc_deg", "com_dz_fgc_mm"], rows)
    return "fgc_simulate.py", [c, str(d / "fgc_simulate.png")]


def fgc_sweep(d):
    rows = [[s, D, leg, 0.01 * s * D, 1.0] for s in (1, 100) for leg in ("LF", "RF", "LH")
            for D in range(-20, 21, 10)]
    c = write_csv(d / "fgc_sweep.csv", ["s", "D_m_mm", "leg", "dz_mm", "fz_N"], rows)
    return "fgc_sweep.py", [c, str(d / "fgc_sweep.png")]


def vision_tracks(d):
    # Tag 1's z stays put: a flat zero line the figure must leave out.
    rows = [[f, tag, f / 30, 100 + f + tag, 50 + 2 * f, 10.0 + f, 5.0 * tag, 300.0 + (f if tag == 0 else 0)]
            for f in range(10) for tag in (0, 1)]
    c = write_csv(d / "tracks.csv", ["frame", "tag_id", "time_s", "cx_px", "cy_px", "tx_mm", "ty_mm",
                                     "tz_mm"], rows)
    return "vision_tracks.py", [c, str(d / "tracks.png"), "tracks.csv"]


def points_track(d):
    rows = [[10 + i, 20 + 2 * i, 40 + i, "NaN" if i == 3 else 30 + i] for i in range(10)]
    c = write_csv(d / "xypts.csv", ["pt1_cam1_X", "pt1_cam1_Y", "pt2_cam1_X", "pt2_cam1_Y"], rows)
    return "points_track.py", [c, str(d / "xypts.png"), "30", "0", "down"]


def calib_segments(d):
    rows = [[f, tag, 100 + (5 if 10 <= f < 20 else 0) + tag, 50 + tag] for f in range(30)
            for tag in (10, 0)]
    t = write_csv(d / "tracks.csv", ["frame", "tag_id", "cx_px", "cy_px"], rows)
    s = write_csv(d / "segments.csv", ["case", "role", "first_frame", "last_frame"],
                  [["p01", "unloaded", 0, 8], ["p01", "loaded", 11, 18]])
    return "calib_segments.py", [t, s, str(d / "segments.png"), "10", "0"]


def walk_fit(d):
    rows = [[n, cond, axis, 0.5 * i, math.sin(i), 0.1, math.sin(i) + 0.05]
            for n, cond in (("XYZ_no_1.csv", "no_fgc"), ("XYZ_fgc_2.csv", "fgc"))
            for axis in ("roll", "pitch") for i in range(16)]
    c = write_csv(d / "phase_fit.csv", ["file", "condition", "axis", "phase_centre_s",
                                        "measured_deg", "sigma_deg", "predicted_deg"], rows)
    s = write_json(d / "report.json", {"options": {"fit_yaw": False}, "logs": {
        "XYZ_no_1.csv": {"phase_rms_deg": {"roll": 0.3, "pitch": 0.2}}},
        "fit_quality": {"chi2_per_dof": 1.2, "ok": True}})
    return "walk_fit.py", [c, s, str(d / "measured_vs_predicted.png"),
                           "calibrate-walk: measured vs fitted model"]


FIGURES = [calib_fit, calib_compensation, analysis_track, analysis_attitude, analysis_trials,
           fgc_simulate, fgc_sweep, vision_tracks, points_track, calib_segments, walk_fit]


def draw(make, d, formats="png,pdf,svg"):
    """Runs the script as fgc does; returns [(figure, paths)] it saved."""
    script, args = make(d)
    before = len(fgc_style.SAVED)
    old_argv, old_env = sys.argv, os.environ.get("FGC_FIGURE_FORMAT")
    os.environ["FGC_FIGURE_FORMAT"] = formats
    sys.argv = [script] + args
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            runpy.run_path(str(PLOTS / script), run_name="__main__")
        layout = [str(w.message) for w in caught if "layout" in str(w.message)]
        assert not layout, f"{script}: {layout}"  # a collapsed layout overlaps its text
    finally:
        sys.argv = old_argv
        if old_env is None:
            del os.environ["FGC_FIGURE_FORMAT"]
        else:
            os.environ["FGC_FIGURE_FORMAT"] = old_env
    saved = fgc_style.SAVED[before:]
    assert saved, f"{script} saved no figure"
    return saved


def texts(fig):
    return [t for t in fig.findobj(matplotlib.text.Text) if t.get_visible() and t.get_text().strip()]


def drawn_texts(fig):
    """The texts matplotlib draws: texts() without tick labels outside the axis limits."""
    hidden = set()
    for ax in fig.axes:
        for axis, (lo, hi) in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
            lo, hi = min(lo, hi), max(lo, hi)
            for tick in axis.get_major_ticks() + axis.get_minor_ticks():
                if not lo - 1e-9 * abs(hi - lo) <= tick.get_loc() <= hi + 1e-9 * abs(hi - lo):
                    hidden.update({id(tick.label1), id(tick.label2)})
    return [t for t in texts(fig) if id(t) not in hidden]


def data_axes(fig):
    return [ax for ax in fig.axes if ax.get_visible()]


def shares_labelled(ax, fig, which):
    """An inner panel (no tick labels) may leave its label to a panel sharing that axis."""
    ticks = ax.get_xticklabels() if which == "x" else ax.get_yticklabels()
    if any(t.get_visible() and t.get_text() for t in ticks):
        return False
    group = ax.get_shared_x_axes() if which == "x" else ax.get_shared_y_axes()
    label = (lambda o: o.get_xlabel()) if which == "x" else (lambda o: o.get_ylabel())
    return any(o is not ax and UNIT.search(label(o))
               for o in group.get_siblings(ax) if o in fig.axes)


def bbox_overlap(a, b):
    return a.x0 < b.x1 - 0.5 and b.x0 < a.x1 - 0.5 and a.y0 < b.y1 - 0.5 and b.y0 < a.y1 - 0.5


@pytest.mark.parametrize("make", FIGURES, ids=lambda m: m.__name__)
def test_figure_is_paper_ready(make, tmp_path):
    for fig, paths in draw(make, tmp_path):
        name = os.path.basename(paths[0])
        fig.set_dpi(fgc_style.DPI)  # measured as the PNG is drawn (hinting differs by dpi)
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        width_mm = fig.get_figwidth() * 25.4
        for ax in data_axes(fig):
            for which, label in (("x", ax.get_xlabel()), ("y", ax.get_ylabel())):
                if not label and shares_labelled(ax, fig, which):
                    continue
                assert UNIT.search(label) or "unitless" in label, \
                    f"{name}: {which} label {label!r} has no unit"
        page = fig.bbox
        drawn = [(t.get_window_extent(renderer), repr(t.get_text())) for t in drawn_texts(fig)]
        drawn += [(a.get_window_extent(renderer), "a legend") for a in fig.legends]
        drawn += [(ax.get_legend().get_window_extent(renderer), "a legend")
                  for ax in data_axes(fig) if ax.get_legend() is not None]
        for box, what in drawn:  # nothing cut off at the figure's edge
            assert (box.x0 >= page.x0 - 1 and box.x1 <= page.x1 + 1 and box.y0 >= page.y0 - 1
                    and box.y1 <= page.y1 + 1), f"{name}: {what} leaves the figure"
        shown = {id(t) for t in drawn_texts(fig)}
        for ax in data_axes(fig):  # tick labels readable: no two of one axis overlap
            for labels in (ax.get_xticklabels(), ax.get_yticklabels()):
                boxes = [t.get_window_extent(renderer) for t in labels
                         if id(t) in shown and t.get_text()]
                for i, a in enumerate(boxes):
                    for b in boxes[i + 1:]:
                        assert not bbox_overlap(a, b), f"{name}: tick labels overlap"
        for t in texts(fig):
            printed = t.get_fontsize() * 85.0 / width_mm
            assert printed >= 8.0 - 1e-9, f"{name}: {t.get_text()!r} prints at {printed:.1f} pt"
            words = FILE_NAME.sub("", re.sub(r"\$[^$]*\$", "", t.get_text()))
            assert not CODE_NAME.search(words), f"{name}: code name in label {t.get_text()!r}"
        for ax in data_axes(fig):
            leg = ax.get_legend()
            if leg is not None:
                assert not bbox_overlap(leg.get_window_extent(renderer),
                                        ax.get_window_extent(renderer)), f"{name}: legend on data"
        for leg in fig.legends:
            for ax in data_axes(fig):
                assert not bbox_overlap(leg.get_window_extent(renderer),
                                        ax.get_window_extent(renderer)), f"{name}: legend on data"
        check_files(paths, ["png", "pdf", "svg"])


def check_files(paths, formats):
    assert sorted(os.path.splitext(p)[1][1:] for p in paths) == sorted(formats)
    for p in paths:
        with open(p, "rb") as f:
            head = f.read()
        if p.endswith(".pdf"):
            assert head.startswith(b"%PDF"), p
        elif p.endswith(".svg"):
            assert ET.fromstring(head).tag.endswith("svg"), p
        else:
            assert head.startswith(b"\x89PNG\r\n\x1a\n"), p
        assert not os.path.exists(os.path.splitext(p)[0] + ".part" + os.path.splitext(p)[1])


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    return struct.unpack(">II", head[16:24])


def test_default_format_is_png_only(tmp_path):
    [(fig, paths)] = draw(fgc_sweep, tmp_path, formats="png")
    assert paths == [str(tmp_path / "fgc_sweep.png")]
    assert sorted(os.listdir(tmp_path)) == ["fgc_sweep.csv", "fgc_sweep.png"]


def test_track_points_path_plot_equal_aspect_and_dpi(tmp_path):
    [(fig, paths)] = draw(points_track, tmp_path, formats="png")
    path_ax = [ax for ax in fig.axes if "image x" in ax.get_xlabel()]
    assert len(path_ax) == 1 and path_ax[0].get_aspect() == 1.0
    w_px, _ = png_size(paths[0])
    assert w_px / fig.get_figwidth() >= 150, f"{w_px / fig.get_figwidth():.0f} dpi"


def test_measured_vs_predicted_band_per_component_and_no_case_lines(tmp_path):
    [(fig, _)] = draw(calib_fit, tmp_path, formats="png")
    res_ax = [ax for ax in fig.axes if "µm" in ax.get_ylabel()]
    assert len(res_ax) == 1
    ax = res_ax[0]
    assert not re.search(r"\bum\b", " ".join(t.get_text() for t in texts(fig)))
    bands = {c.get_label() for c in ax.containers}
    assert bands == {"x: ±2σ", "y: ±2σ", "z: ±2σ"}
    # Each band spans 2 * (2 sigma) = 16 µm for sigma 0.004 mm.
    for c in ax.containers:
        assert all(abs(p.get_height() - 16.0) < 1e-9 for p in c.patches)
    residuals = [ln for ln in ax.get_lines() if "residual" in ln.get_label()]
    assert len(residuals) == 3
    assert all(ln.get_linestyle() == "None" for ln in residuals)


def test_compensation_compare_one_panel_per_leg(tmp_path):
    [(fig, _)] = draw(calib_compensation, tmp_path, formats="png")
    labels = [ax.get_ylabel() for ax in fig.axes]
    assert [lab.split(":")[0] for lab in labels[:4]] == ["LF", "RF", "LH", "RH"]
    assert len(fig.axes) == 5


def test_simulate_names_the_swing_leg_of_each_band(tmp_path):
    [(fig, _)] = draw(fgc_simulate, tmp_path, formats="png")
    top = [c for c in fig.axes[0].child_axes]
    assert len(top) == 1
    named = [t.get_text() for t in top[0].get_xticklabels()]
    assert named == ["LF", "RF", "LH"]  # the phases of SIM_STANCE without them
    centres = list(top[0].get_xticks())
    assert centres == [0.75, 1.75, 2.75]  # the middle of each 0.5 s band


def test_tracks_labels_consistent_and_no_flat_lines(tmp_path):
    [(fig, _)] = draw(vision_tracks, tmp_path, formats="png")
    for ax in fig.axes:
        for ln in ax.get_lines():
            assert re.fullmatch(r"tag \d+, [xyz]", ln.get_label()), ln.get_label()
            y = ln.get_ydata()
            assert max(abs(v) for v in y) > 0, ln.get_label()
    pose = [ln.get_label() for ln in fig.axes[1].get_lines()]
    assert "tag 1, z" not in pose and "tag 0, z" in pose


@pytest.mark.parametrize("name, expected", [
    ("link3.EI_z", "link 3, EI (z)"), ("LF.link1.EI_x", "LF, link 1, EI (x)"),
    ("no_fgc", "no FGC"), ("hip_offset_m", "hip offset (m)"), ("FGC", "FGC"),
    ("gyro_quiet", "gyro quiet")])
def test_pretty(name, expected):
    assert fgc_style.pretty(name) == expected


def test_cli_figure_format(cli, tmp_path):
    out = tmp_path / "sim"
    cli("simulate", "--gait", "ambling", "--period", "8", "--out", out,
        "--figure-format", "pdf,svg")
    names = sorted(os.listdir(out))
    assert "fgc_simulate.pdf" in names and "fgc_simulate.svg" in names
    assert "fgc_simulate.png" not in names
    check_files([str(out / "fgc_simulate.pdf"), str(out / "fgc_simulate.svg")], ["pdf", "svg"])
    p = cli("simulate", "--out", tmp_path / "bad", "--figure-format", "png,jpg", check=False)
    assert p.returncode == 2, p.stderr
    assert "--figure-format" in p.stderr and "jpg" in p.stderr
    assert not (tmp_path / "bad").exists()


def test_cli_plot_path_in_each_format(cli, tmp_path):
    # A figure named by --plot: each format beside it, by extension, committed with the CSV.
    clip = SOURCE_DIR / "data" / "samples" / "video" / "ef1_fgc_underside.mp4"
    cli("track-points", clip, "--seed", "72:366:178", "--first", "72", "--last", "91", "--out",
        tmp_path / "xypts.csv", "--plot", tmp_path / "xypts.png", "--figure-format", "svg,pdf")
    assert sorted(os.listdir(tmp_path)) == ["xypts.csv", "xypts.pdf", "xypts.svg"]
    check_files([str(tmp_path / "xypts.pdf"), str(tmp_path / "xypts.svg")], ["pdf", "svg"])
