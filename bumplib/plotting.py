"""Figure helpers, so notebooks show only what the reader should think about.

Paper-style time-series panels, frequency-response plots, and :func:`savefig`, which writes
``build/figures/<paper>/<name>.png`` only under ``make reproduce`` (BUMPLIB_WRITE_RESULTS=1).
"""
from __future__ import annotations

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from .ledger import repo_root, writing_enabled

DPI = 80


def savefig(fig, paper: str, name: str, dpi: int = 110):
    """Save ``fig`` as ``build/figures/<paper>/<name>.png`` under make reproduce; else None."""
    if not writing_enabled():
        return None
    path = repo_root() / "build" / "figures" / paper / f"{name}.png"
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, bbox_inches="tight")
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
    fig, axes = plt.subplots(nrows, ncols, sharex=sharex, squeeze=False,
                             figsize=figsize or (6.4 * ncols, 1.9 * nrows + 0.6), dpi=DPI)
    for ax, col in zip(axes.flat, cols):
        for label, df in results.items():
            y = df[col] * (scale or {}).get(col, 1.0)
            ax.plot(df.index, y, lw=1, label=label)
        ylabel = (labels or {}).get(col, col)
        unit = (units or {}).get(col)
        ax.set_ylabel(f"{ylabel} [{unit}]" if unit else ylabel)
        ax.grid(alpha=0.3)
        if xlim:
            ax.set_xlim(*xlim)
    for ax in axes.flat[len(cols):]:
        ax.set_visible(False)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    if len(results) > 1 or next(iter(results)) is not None:
        axes.flat[0].legend(fontsize=8, title=legend_title)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig, axes


def frequency_response(model, pairs, f=None, title=None, db=False):
    """|H(f)| for ``pairs = [(output, input, label), ...]`` on log axes."""
    f = np.logspace(-1, 1.5, 400) if f is None else np.asarray(f)
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=DPI)
    for output, inp, label in pairs:
        H = np.abs(model.frequency_response(output, inp, f))
        ax.loglog(f, H, label=label or f"{output}/{inp}")
    ax.set_xlabel("f [Hz]")
    ax.set_ylabel("|H|")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig, ax
