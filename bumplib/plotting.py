"""Figure helpers, so notebooks show only what the reader should think about.

Paper-style time-series panels, frequency-response plots, and :func:`savefig`, which writes
``build/figures/<paper>/<name>.png`` only under ``make reproduce`` (BUMPLIB_WRITE_RESULTS=1).
"""
from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from . import files
from .ledger import writing_enabled
from .paths import repo_root

#: the project style, set by :func:`use_style` and used by :func:`subplots`: figures at 110 dpi
#: on screen and in saved PNGs, every font at least 9 pt, a light grid on every panel
DPI = 110
GRID = {"alpha": 0.3}
STYLE = {
    "figure.dpi": DPI, "savefig.dpi": DPI,
    "font.size": 10, "axes.titlesize": 11, "axes.labelsize": 10, "figure.titlesize": 11,
    "xtick.labelsize": 9, "ytick.labelsize": 9, "legend.fontsize": 9,
    "legend.title_fontsize": 9, "lines.linewidth": 1.3, "axes.grid": False,
}


def use_style():
    """Set the project style (:data:`STYLE`) for every later figure: each notebook calls it
    once, after its imports, so its own ``plt.subplots`` figures look like bumplib's."""
    plt.rcParams.update(STYLE)


def subplots(nrows: int = 1, ncols: int = 1, *, figsize=None, dpi: int = DPI,
             grid: bool = True, **kwargs):
    """``plt.subplots`` in the project style: :data:`STYLE` (fonts ≥ 9 pt), :data:`DPI` and a
    light :data:`GRID` on every panel (``grid=False`` for images and bar charts that draw
    their own).  Every figure of bumplib and its papers starts here; ``kwargs`` go to
    ``plt.subplots`` unchanged.

    The style is set globally (:func:`use_style`), not in ``plt.rc_context``: leaving an rc
    context restores *every* rcParam, including the ``interactive`` flag that Jupyter's inline
    backend turns on when the first figure is made, and later figures would not be shown."""
    use_style()
    fig, axes = plt.subplots(nrows, ncols, figsize=figsize, dpi=dpi, **kwargs)
    if grid:
        for ax in np.atleast_1d(axes).flat:
            ax.grid(**GRID)
    return fig, axes


def savefig(fig, paper: str, name: str, dpi: int = DPI):
    """Save ``fig`` as ``build/figures/<paper>/<name>.png`` under make reproduce; else None."""
    if not writing_enabled():
        return None
    path = repo_root() / "build" / "figures" / paper / f"{name}.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    with files.replacing(path, "wb") as fh:      # a reader never sees half a PNG
        fig.savefig(fh, format="png", dpi=dpi, bbox_inches="tight")
    return path


def time_panels(results, columns, labels=None, units=None, scale=None, title=None,
                xlim=None, sharex=True, ncols=1, figsize=None, legend_title=None):
    """One panel per column; ``results`` is a DataFrame or ``{label: DataFrame}`` to overlay.

    ``scale`` maps column -> factor (e.g. 180/π for degrees) applied before plotting;
    ``units`` maps column -> unit label for the y axis.
    """
    if not isinstance(results, dict):
        results = {None: results}
    cols = list(columns)
    nrows = int(np.ceil(len(cols) / ncols))
    fig, axes = subplots(nrows, ncols, sharex=sharex, squeeze=False,
                         figsize=figsize or (6.4 * ncols, 1.9 * nrows + 0.6))
    for ax, col in zip(axes.flat, cols):
        for label, df in results.items():
            y = df[col] * (scale or {}).get(col, 1.0)
            ax.plot(df.index, y, lw=1, label=label)
        ylabel = (labels or {}).get(col, col)
        unit = (units or {}).get(col)
        ax.set_ylabel(f"{ylabel} [{unit}]" if unit else ylabel)
        if xlim:
            ax.set_xlim(*xlim)
    for ax in axes.flat[len(cols):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    if len(results) > 1 or next(iter(results)) is not None:
        axes.flat[0].legend(title=legend_title)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig, axes


def frequency_response(model, pairs, f=None, title=None, db=False):
    """|H(f)| for ``pairs = [(output, input, label), ...]`` on log axes."""
    f = np.logspace(-1, 1.5, 400) if f is None else np.asarray(f)
    fig, ax = subplots(figsize=(6.4, 3.6), grid=False)
    for output, inp, label in pairs:
        H = np.abs(model.frequency_response(output, inp, f))
        ax.loglog(f, H, label=label or f"{output}/{inp}")
    ax.set_xlabel("f [Hz]")
    ax.set_ylabel("|H|")
    ax.grid(alpha=0.3, which="both")
    ax.legend()
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig, ax


# ---- published values on our figures ---------------------------------------------------------
#: how published values and our ranges look on every figure
PUBLISHED_STYLE = {"color": "k", "ls": "--", "lw": 1.0}
OURS_RANGE_STYLE = {"color": "C1", "alpha": 0.25}


def _once(ax, label):
    """``label`` the first time it appears on ``ax``, then "_nolegend_" (one legend entry)."""
    seen = {h.get_label() for h in ax.get_lines() + list(ax.collections) + list(ax.patches)}
    return "_nolegend_" if label in seen else label


def mark_published(ax, value, source: str, *, at=None, ours=None, unit: str = "",
                   both_signs: bool = False, orientation: str = "h", label: str | None = None,
                   **style):
    """Mark a value the paper gives on a panel, labelled "published, <source>", and our range.

    ``value``: the published number in the panel's units, or ``(lo, hi)`` for a published
    range ("from −600 to +800 N"), drawn as a band; ``None`` draws our range only.
    ``at``: a position on the other axis (e.g. a speed): a labelled marker there; ``None``:
    a level across the panel (a peak of a time history).
    ``ours``: ``(lo, hi)``, our value over the plausible range of the assumptions (the
    ledger's ``ours_lo``, ``ours_hi``), drawn as a bar next to the marker or as a light band,
    in the colour of the mark when ``color=`` is given.
    ``both_signs``: a peak magnitude, drawn at ±value.  ``orientation="v"`` marks a value on
    the x axis (a time, a speed) instead.  Returns the artists.
    """
    if orientation not in ("h", "v"):
        raise ValueError(f"orientation must be 'h' (a value on the y axis) or 'v' (x axis), "
                         f"got {orientation!r}")
    text = label or f"published, {source}"
    if unit and value is not None and np.ndim(value) == 0:
        text += f": {value:g} {unit}"
    st = {**PUBLISHED_STYLE, **style}
    out = []
    values = [] if value is None else [value] if np.ndim(value) == 0 else [tuple(value)]
    if both_signs and values:
        values += [-value] if np.ndim(value) == 0 else [(-value[1], -value[0])]
    for v in values:
        lab = _once(ax, text)
        if at is not None:
            x, y = (at, v) if orientation == "h" else (v, at)
            if np.ndim(v):
                lo, hi = v
                err = [[(hi - lo) / 2], [(hi - lo) / 2]]
                kw = {"yerr": err} if orientation == "h" else {"xerr": err}
                c = (lo + hi) / 2
                x, y = (at, c) if orientation == "h" else (c, at)
                out.append(ax.errorbar(x, y, fmt="s", mfc="none", color=st["color"],
                                       capsize=3, label=lab, **kw))
            else:
                out.append(ax.plot(x, y, "s", mfc="none", color=st["color"], ms=7,
                                   label=lab)[0])
        elif np.ndim(v):
            span = ax.axhspan if orientation == "h" else ax.axvspan
            out.append(span(*v, fill=False, hatch="//", ec=st["color"], lw=0.5, label=lab))
        else:
            line = ax.axhline if orientation == "h" else ax.axvline
            out.append(line(v, label=lab, **st))
    if ours is not None:
        lo, hi = float(min(ours)), float(max(ours))
        pairs = [(lo, hi)] + ([(-hi, -lo)] if both_signs else [])
        band = dict(OURS_RANGE_STYLE)
        if "color" in style:                      # the band in the colour of its published mark
            band["color"] = style["color"]
        for a, b in pairs:
            lab = _once(ax, f"ours over the assumptions' range ({source})" if "color" in style
                        else "ours over the assumptions' range")
            if at is not None:
                off = at
                if orientation == "h":
                    out.append(ax.vlines(off, a, b, lw=4, label=lab, **band))
                else:
                    out.append(ax.hlines(off, a, b, lw=4, label=lab, **band))
            else:
                span = ax.axhspan if orientation == "h" else ax.axvspan
                out.append(span(a, b, label=lab, lw=0, **band))
    return out


# ---- measured vs model overlays (Viet Dung 2025 Figs 26–37 layout) ----------------------------
def recording_label(rec) -> str:
    """Legend label of a recording; says "synthetic" whenever its sidecar does."""
    label = getattr(rec, "label", None)
    if label:
        return label
    meta = getattr(rec, "meta", {}) or {}
    return "synthetic recording" if meta.get("source") == "synthetic" else "recording"


def overlay_measured(rec, simulated=None, columns=("ax", "ay", "az"), sim_columns=None,
                     shift: float = 0.0, zoom=None, zoom_width: float = 2.0,
                     sim_label: str = "model", title=None, units="m/s²"):
    """Recording vs simulation: one row per axis (x, y, z), full record left, zoom right.

    ``rec``: a :class:`bumplib.measured.Recording` (vehicle frame, gravity removed, for a
    like-for-like comparison).  ``simulated``: optional DataFrame indexed by t (s);
    ``sim_columns`` maps each recording column to a simulated column (default: the same
    names; missing ones are skipped).  ``shift`` (s) is added to the simulated time (use
    :func:`bumplib.measured.align`).  ``zoom``: (t0, t1) of the right-hand panels; default
    ``zoom_width`` s around the detected bump passage.  The recording's legend label comes
    from its metadata, so synthetic recordings are always labelled "synthetic".
    Returns (fig, axes (n, 2)).
    """
    data = rec.data
    cols = [c for c in columns if c in data.columns]
    if not cols:
        raise KeyError(f"none of {list(columns)} in the recording; it has {list(data.columns)}")
    sim_columns = dict(sim_columns or {})
    if zoom is None:
        from .measured import detect_bump

        try:
            bp = detect_bump(rec, channel=cols[-1])
            mid = 0.5 * (bp.t_start + bp.t_end)
        except ValueError:
            mid = float(data.index[len(data) // 2])
        zoom = (mid - zoom_width / 2, mid + zoom_width / 2)
    label = recording_label(rec)
    fig, axes = subplots(len(cols), 2, figsize=(10, 1.9 * len(cols) + 0.8), squeeze=False,
                         gridspec_kw={"width_ratios": [2, 1]})
    for i, c in enumerate(cols):
        for j, ax in enumerate(axes[i]):
            ax.plot(data.index, data[c], lw=0.8, color="C0", label=label)
            sc = sim_columns.get(c, c)
            if simulated is not None and sc in getattr(simulated, "columns", []):
                ax.plot(simulated.index + shift, simulated[sc], lw=1.0, color="C3",
                        label=sim_label)
            if j == 1:
                ax.set_xlim(*zoom)
        axes[i, 0].axvspan(*zoom, color="0.85", zorder=0)
        axes[i, 0].set_ylabel(f"{c} [{units}]")
    axes[0, 0].set_title("full record")
    axes[0, 1].set_title(f"zoom {zoom[0]:.1f}–{zoom[1]:.1f} s")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    handles = {}
    for ax in axes.flat:
        for h, lab in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(lab, h)
    axes[0, 0].legend(list(handles.values()), list(handles), loc="upper left")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig, axes


__all__ = ["DPI", "GRID", "OURS_RANGE_STYLE", "PUBLISHED_STYLE", "STYLE", "frequency_response",
           "mark_published", "overlay_measured", "recording_label", "savefig", "subplots",
           "time_panels", "use_style"]
