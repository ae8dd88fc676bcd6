"""The figure style shared by the scripts of this folder (docs/analysis.md, Figures).

Paper-ready by construction: every figure is 85 mm wide (one column) with 8 pt text, so it is
readable printed at single-column width; legends go above the axes, outside the data; labels are
plain words (pretty() turns code names such as link3.EI_z into "link 3, EI (z)"); save() writes
each requested format (png, pdf, svg: $FGC_FIGURE_FORMAT, set by `fgc ... --figure-format` through
render_all.py) atomically, PDF and SVG without a creation date so reruns give the same files.
"""
import os
import re

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

MM = 1 / 25.4  # inch per mm
WIDTH_MM = 85.0  # one column of the paper
FONT_PT = 8.0
DPI = 300
FORMATS = ("png", "pdf", "svg")

plt.rcParams.update({
    "font.size": FONT_PT, "axes.titlesize": FONT_PT, "axes.labelsize": FONT_PT,
    "xtick.labelsize": FONT_PT, "ytick.labelsize": FONT_PT, "legend.fontsize": FONT_PT,
    "figure.titlesize": FONT_PT, "legend.title_fontsize": FONT_PT,
    "lines.linewidth": 1.0, "lines.markersize": 3, "axes.linewidth": 0.6,
    "grid.linewidth": 0.4, "grid.alpha": 0.3, "legend.frameon": False,
    "svg.fonttype": "none", "pdf.fonttype": 42,  # text stays text (editable, searchable)
    "svg.hashsalt": "fgc",  # stable SVG ids
})


def figure(nrows=1, ncols=1, height_mm=60.0, **kw):
    """fig, axes (always a 2-D array) of one column's width, constrained layout."""
    kw.setdefault("squeeze", False)
    return plt.subplots(nrows, ncols, figsize=(WIDTH_MM * MM, height_mm * MM),
                        layout="constrained", **kw)


def fitting_columns(labels, ncol, width_mm=WIDTH_MM - 16):
    """At most `ncol` legend columns, fewer when the widest entry would not fit `width_mm`
    (about 0.5 em per character plus the handle and spacing)."""
    em_mm = FONT_PT * 25.4 / 72
    entry_mm = max(len(max(str(lab).split("\n"), key=len)) for lab in labels) * 0.5 * em_mm \
        + 3.4 * em_mm
    return max(1, min(ncol, int(width_mm // entry_mm)))


def legend(ax, ncol=2, **kw):
    """A legend above the axes (outside the data area); None when nothing is labelled."""
    handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return None
    return ax.legend(loc="lower left", bbox_to_anchor=(0.0, 1.01),
                     ncol=fitting_columns(labels, ncol), borderaxespad=0.0, handlelength=1.6,
                     columnspacing=1.0, **kw)


def figure_legend(fig, ax, ncol=2):
    """One legend for every panel (the handles of `ax`), below them all: the layout leaves it
    a strip at the bottom of the figure."""
    handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return None
    ncol = fitting_columns(labels, ncol, WIDTH_MM - 4)
    rows = -(-len(labels) // ncol)
    strip = (1.5 + 4.2 * rows) / (fig.get_figheight() / MM)
    leg = fig.legend(handles, labels, loc="lower center", ncol=ncol, bbox_to_anchor=(0.5, 0.0),
                     handlelength=1.6, columnspacing=1.0)
    fig.get_layout_engine().set(rect=(0, strip, 1, 1 - strip))
    return leg


_WORDS = {"fgc": "FGC", "no": "no", "com": "CoM", "dz": "dz", "ei": "EI", "gj": "GJ", "ea": "EA"}


def pretty(name):
    """A code name as words: "link3.EI_z" -> "link 3, EI (z)", "no_fgc" -> "no FGC",
    "hip_offset_m" -> "hip offset (m)". Plain text passes unchanged."""
    name = str(name)
    if not re.search(r"[._]", name) or " " in name:
        return name
    parts = []
    for part in name.split("."):
        part = re.sub(r"^([A-Za-z]+)(\d+)$", r"\1 \2", part)  # link3 -> link 3
        words = part.split("_")
        if len(words) > 1 and len(words[-1]) == 1:  # EI_z: a component
            head = " ".join(_WORDS.get(w.lower(), w) for w in words[:-1])
            parts.append(f"{head} ({words[-1]})")
        elif len(words) > 1 and words[-1] in ("m", "mm", "deg", "rad", "s", "n", "N", "um"):
            unit = {"n": "N", "um": "µm"}.get(words[-1], words[-1])
            head = " ".join(_WORDS.get(w.lower(), w) for w in words[:-1])
            parts.append(f"{head} ({unit})")
        else:
            parts.append(" ".join(_WORDS.get(w.lower(), w) for w in words))
    return ", ".join(parts)


def formats():
    """The formats to write: $FGC_FIGURE_FORMAT ("png", "pdf,svg", ...), default png."""
    value = os.environ.get("FGC_FIGURE_FORMAT", "png") or "png"
    out = []
    for f in value.split(","):
        if f not in FORMATS:
            raise SystemExit(f"FGC_FIGURE_FORMAT: expected png, pdf or svg, got '{f}'")
        if f not in out:
            out.append(f)
    return out


SAVED = []  # (figure, [paths]) of this process: the tests inspect what was drawn


def save(fig, path, dpi=DPI):
    """Writes `fig` as `path` with each format's extension (png only by default: `path` as
    given), each through a temporary and a rename."""
    chosen = formats()
    root, ext = os.path.splitext(path)
    targets = [path] if chosen == ["png"] else [root + "." + f for f in chosen]
    for target in targets:
        fmt = os.path.splitext(target)[1].lstrip(".").lower() or "png"
        tmp_root, tmp_ext = os.path.splitext(target)
        tmp = tmp_root + ".part" + tmp_ext
        meta = {"png": {"Software": None}, "pdf": {"CreationDate": None, "Producer": None},
                "svg": {"Date": None}}.get(fmt)
        fig.savefig(tmp, dpi=dpi, format=fmt, metadata=meta)
        os.replace(tmp, target)
        # The layout is done: the next formats keep it (redoing it for a vector backend after a
        # 300 dpi raster can collapse the axes) and every format shows the same figure.
        fig.set_layout_engine("none")
    SAVED.append((fig, targets))
    return targets
