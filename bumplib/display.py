"""How numbers are shown: significant figures, and ties decided by a rule.

Why this module exists: the notebooks' stored outputs are compared as text by nbval on the
reader's machine.  A derived float printed to 8 digits, or round-off printed at all
("2.6e-16"), changes with the BLAS kernel, the thread count and the CPU; so does a label
chosen by ``argmax`` over values that are equal by symmetry.  Everything a notebook shows
goes through the two rules here:

* **Significant figures.**  :func:`sig` rounds a number to ``digits`` significant figures
  (default 4, which is what the papers print and far above the 1e-12 relative differences
  between kernels); :func:`sig_text` writes it without padding zeros (``1835``, not
  ``1835.0000``); :func:`use_significant_display` makes pandas and numpy show every float
  that way.  ``-0.0`` is shown as ``0``.
* **Ties.**  :func:`leaders` returns the name(s) of the largest value(s); values within
  ``rtol`` (default :data:`TIE_RTOL` = 1e-6) of the largest are tied and are all reported, in
  the order given, joined by ``"/"`` (e.g. ``"z_rl/z_rr"``).  Why 1e-6 and not closer to
  round-off: values computed from eigenvectors carry round-off of about 1e-13 divided by the
  relative gap to the neighbouring eigenvalue, and eigenvalues closer than 1e-6 are treated as
  one eigenspace (:meth:`bumplib.LinearModel.modes`), so 1e-13/1e-6 = 1e-7 stays below the
  tolerance; and no measurement resolves a relative difference of 1e-6.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

__all__ = ["TIE_RTOL", "sig", "sig_text", "round_frame", "round_percent",
           "use_significant_display", "leaders", "ranking"]

TIE_RTOL = 1e-6


def sig(x, digits: int = 4):
    """``x`` rounded to ``digits`` significant figures (non-numbers pass through)."""
    if x is None or isinstance(x, (str, bool, np.bool_)):
        return x
    x = float(x)
    if not math.isfinite(x) or x == 0:
        return 0.0 if x == 0 else x          # -0.0 -> 0.0: its sign is round-off
    return round(x, digits - 1 - int(math.floor(math.log10(abs(x)))))


def sig_text(x, digits: int = 4) -> str:
    """``x`` to ``digits`` significant figures as the shortest text (``36300``, ``0.01235``)."""
    v = sig(x, digits)
    if not isinstance(v, float):
        return str(v)
    text = repr(v)                   # shortest round-trip text of the rounded value
    return text[:-2] if text.endswith(".0") else text


def round_frame(df: pd.DataFrame, digits: int = 4) -> pd.DataFrame:
    """Every float cell of a DataFrame (also floats in object columns) rounded with :func:`sig`."""
    out = df.copy()
    for c in out.columns:
        if pd.api.types.is_float_dtype(out[c]):
            out[c] = out[c].map(lambda v: sig(v, digits))
        elif out[c].dtype == object:
            out[c] = out[c].map(lambda v: sig(v, digits) if isinstance(v, float) else v)
    return out


def round_percent(x):
    """A percentage (a number, Series or DataFrame of them) as shown: to 0.01 %.

    A percentage is mostly a difference of near-equal values, 100 (a/b - 1), which amplifies
    their round-off: a solver tolerance of 1e-8 in a and b moves it by ~1e-6, so 4 significant
    figures of a small one (-0.6677 or -0.6676) would depend on the BLAS kernel.
    """
    if isinstance(x, (pd.Series, pd.DataFrame)):
        return x.map(round_percent)
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, float, np.number)):
        return x
    x = float(x)
    return round(x, 2) + 0.0 if math.isfinite(x) else x       # + 0.0: no "-0"


def use_significant_display(digits: int = 4) -> None:
    """Show every pandas and numpy float with ``digits`` significant figures (notebook set-up)."""
    fmt = lambda v: sig_text(v, digits)                     # noqa: E731 (a formatter)
    pd.set_option("display.float_format", fmt)
    np.set_printoptions(formatter={"float_kind": fmt})


def leaders(values, names, rtol: float = TIE_RTOL, largest: bool = True) -> str:
    """Name(s) of the largest (or smallest) of ``values``, ties within ``rtol`` joined by "/".

    The tolerance is relative to the largest magnitude among ``values``; tied names keep the
    order of ``names`` (for a model: coordinate order), so the label does not depend on which
    of two symmetric values rounding made larger.
    """
    v = np.asarray(values, float).reshape(-1)
    names = list(names)
    if v.size != len(names) or v.size == 0:
        raise ValueError(f"{v.size} values for {len(names)} names")
    if not largest:
        v = -v
    top = v.max()
    scale = np.abs(v).max()
    tied = np.flatnonzero(v >= top - rtol * scale)
    return "/".join(names[i] for i in tied)


def ranking(values: pd.Series, rtol: float = TIE_RTOL) -> str:
    """The index of ``values`` ordered smallest first, ``"a < b = c"`` (ties within ``rtol``).

    Values within ``rtol`` (relative to the largest magnitude) of their neighbour in the
    order are tied; tied names keep the order of the index, so the text does not depend on
    which of two equal values rounding made smaller.
    """
    v = values.to_numpy(float)
    scale = float(np.abs(v).max()) if v.size else 0.0
    groups: list[list[int]] = []
    for i in np.argsort(v, kind="stable"):
        if groups and v[i] - v[groups[-1][-1]] <= rtol * scale:
            groups[-1].append(i)
        else:
            groups.append([i])
    return " < ".join(" = ".join(str(values.index[i]) for i in sorted(g)) for g in groups)
