"""The ISO 2631-1 evaluation rule every notebook uses, and Annex C's comfort reactions.

One rule, :func:`evaluate` (and :func:`summary`, a table of it), for every signal of every
notebook:

1. a_w, the weighted r.m.s. over a **stated record** (``record=(t0, t1)`` in s, else the
   whole signal, reported as its start and end): for a transient it depends on T;
2. the crest factor, MTVV (maximum of the 1 s running r.m.s.) and VDV (fourth-power dose,
   independent of the quiet part of the record);
3. ISO 2631-1 §6.3: the basic method (a_w) may underestimate the effect of shocks when the
   crest factor exceeds 9 (§6.2.1), or MTVV/a_w > 1.5, or VDV/(a_w T^¼) > 1.75 (§6.3.3);
   then the additional methods decide: the **verdict value is the MTVV** (an r.m.s. over
   1 s, on the same scale as a_w, so it is read against the same Annex C bands), and the
   VDV is reported with it (ISO 2631-1 gives no comfort bands for VDV);
4. the comfort label is Annex C's reaction to the verdict value.

So a single bump, whose a_w falls as the quiet part of the record grows, is judged by its
MTVV, whatever the record length; a steady ride by its a_w.  The record length, the
weighting and which method decided are columns of every table.
"""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np
import pandas as pd

from .filters import get_weighting, weight
from .metrics import mtvv
from .signals import _columns, _frame, _values, axis_of, default_weighting, sample_rate

#: ISO 2631-1:1997 Annex C: approximate reactions to the total value (m/s²) in public
#: transport.  The bands overlap on purpose (the standard's own wording).
COMFORT_BANDS = [(0.0, 0.315, "not uncomfortable"),
                 (0.315, 0.63, "a little uncomfortable"),
                 (0.5, 1.0, "fairly uncomfortable"),
                 (0.8, 1.6, "uncomfortable"),
                 (1.25, 2.5, "very uncomfortable"),
                 (2.0, math.inf, "extremely uncomfortable")]


def comfort_labels(a_w: float) -> list:
    """Every ISO 2631-1 Annex C label whose band [lo, hi) holds ``a_w`` (m/s²), in order."""
    a = float(a_w)
    if not math.isfinite(a) or a < 0:
        raise ValueError(f"a_w must be a finite, non-negative acceleration in m/s², got {a_w!r}")
    return [label for lo, hi, label in COMFORT_BANDS if lo <= a < hi]


def comfort_reaction(a_w):
    """ISO 2631-1 Annex C comfort reaction to a weighted acceleration (m/s²), as text.

    Annex C's bands overlap (0.5-1 "fairly" and 0.8-1.6 "uncomfortable", ...); rather than
    invent a boundary the standard does not draw, this returns the range of labels that
    apply: one label inside a single band, "fairly uncomfortable to uncomfortable" in an
    overlap.  Bands are taken half-open [lo, hi), so a_w = 0.315 is "a little
    uncomfortable".  Annex C is stated for the vibration total value; pass a_w of a single
    axis only when the other axes are negligible.  Arrays/Series give an array/Series of
    labels.
    """
    if isinstance(a_w, pd.Series):
        return a_w.map(comfort_reaction)
    if np.ndim(a_w):
        return np.array([comfort_reaction(v) for v in np.ravel(a_w)],
                        dtype=object).reshape(np.shape(a_w))
    labels = comfort_labels(a_w)
    return labels[0] if len(labels) == 1 else f"{labels[0]} to {labels[-1]}"


#: ISO 2631-1 §6: beyond these the basic (r.m.s.) method may underestimate shocks and the
#: additional methods (MTVV, VDV) decide
CREST_FACTOR_LIMIT = 9.0
MTVV_RATIO_LIMIT = 1.5
VDV_RATIO_LIMIT = 1.75

SUMMARY_COLUMNS = ["weighting", "record (s)", "T (s)", "a_w (m/s²)", "MTVV (m/s²)",
                   "MTVV/a_w", "VDV (m/s^1.75)", "VDV/(a_w T^¼)", "crest factor", "method",
                   "verdict (m/s²)", "comfort"]
_TEXT = ("weighting", "record (s)", "method", "comfort")


def _round_sig(x, digits):
    if digits is None or not np.isfinite(x) or x == 0:
        return x
    return float(f"{x:.{digits}g}")


def _quiet_axis(label):
    """A dict label used as a name only if it tells an axis (never raises)."""
    try:
        return label if axis_of(label) else None
    except ValueError:
        return None


def crop(acc: pd.Series, record) -> pd.Series:
    """``acc`` restricted to ``record = (t0, t1)`` (s, both ends included); ``None``: all."""
    if record is None:
        return acc
    t0, t1 = (float(v) for v in record)
    if not t0 < t1:
        raise ValueError(f"record must be (t0, t1) with t0 < t1 in s, got {record!r}")
    t = np.asarray(acc.index, float)
    eps = 1e-9 * max(1.0, abs(t1))
    out = acc[(t >= t0 - eps) & (t <= t1 + eps)]
    if len(out) < 2:
        raise ValueError(f"record {record!r} holds {len(out)} sample(s) of a signal from "
                         f"{t[0]:.6g} to {t[-1]:.6g} s; choose a record inside the signal")
    return out


def basic_method_adequate(crest: float, mtvv_ratio: float, vdv_ratio: float) -> bool:
    """ISO 2631-1 §6: True when the r.m.s. a_w can be used alone (crest factor <= 9,
    MTVV/a_w <= 1.5 and VDV/(a_w T^¼) <= 1.75)."""
    return bool(crest <= CREST_FACTOR_LIMIT and mtvv_ratio <= MTVV_RATIO_LIMIT
                and vdv_ratio <= VDV_RATIO_LIMIT)


def evaluate(acc: pd.Series, weighting=None, record=None, method: str = "fft",
             tau: float = 1.0, running: str = "linear", min_fs: float | None = None) -> dict:
    """The ISO 2631-1 evaluation of one unweighted acceleration (m/s², Series indexed by t in
    s) over ``record`` (module doc): a dict with the :data:`SUMMARY_COLUMNS`.

    ``weighting``: "Wk", "Wd", "Wf", None (by the axis of the Series' name) or False (the
    signal is evaluated as given).  ``tau``/``running``: integration time and averaging of the
    running r.m.s. behind MTVV.  ``method``/``min_fs``: see :func:`bumplib.comfort.weight`.
    """
    if not isinstance(acc, pd.Series):
        raise TypeError(f"evaluate takes one pandas Series indexed by time (s), got "
                        f"{type(acc).__name__}; use summary() for several signals")
    acc = crop(acc, record)
    w = default_weighting(acc.name) if weighting is None else weighting
    w_name = "none" if w is False else get_weighting(w).name
    aw_series = acc if w is False else weight(acc, w, method=method, min_fs=min_fs)
    aw = _values(aw_series)
    fs = sample_rate(acc)
    T = aw.size / fs
    a_rms = float(np.sqrt(np.mean(aw**2)))
    m = mtvv(aw_series, tau=tau, method=running, weighting=False)
    d = float(np.sum(aw**4) / fs) ** 0.25
    crest = float(np.max(np.abs(aw)) / a_rms) if a_rms > 0 else math.nan
    m_ratio = m / a_rms if a_rms else math.nan
    d_ratio = d / (a_rms * T**0.25) if a_rms else math.nan
    basic = a_rms > 0 and basic_method_adequate(crest, m_ratio, d_ratio)
    verdict = a_rms if basic else m
    t = np.asarray(acc.index, float)
    return {"weighting": w_name, "record (s)": f"{t[0]:.4g}-{t[-1]:.4g}", "T (s)": T,
            "a_w (m/s²)": a_rms, "MTVV (m/s²)": m, "MTVV/a_w": m_ratio,
            "VDV (m/s^1.75)": d, "VDV/(a_w T^¼)": d_ratio, "crest factor": crest,
            "method": "basic (a_w)" if basic else "additional (MTVV; VDV reported)",
            "verdict (m/s²)": verdict, "comfort": comfort_reaction(verdict)}


def summary(signals, weighting=None, method: str = "fft", tau: float = 1.0,
            running: str = "linear", digits: int | None = 4,
            min_fs: float | None = None, record=None) -> pd.DataFrame:
    """One row of :func:`evaluate` per signal: the ISO 2631-1 table every notebook shows.

    Parameters
    ----------
    signals : dict {label: Series} of unweighted accelerations (m/s², indexed by t in s),
        or a DataFrame / Recording (one row per acceleration column).
    weighting : None (by axis of each Series' name, or of its label if unnamed), "Wk", "Wd",
        "Wf", False (as given), or a dict {label: weighting}.
    record : (t0, t1) in s for every signal, a dict {label: (t0, t1)}, or None (each whole
        signal); the record is a column of the table.
    method, min_fs : weighting realisation and sample-rate override (:func:`weight`).
    tau, running : integration time (s) and method of the running r.m.s. behind MTVV.
    digits : significant digits to round the numbers to (None: no rounding); 4 keeps the
        notebook output stable for nbval.

    Columns: :data:`SUMMARY_COLUMNS` — weighting, record, T, a_w, MTVV, MTVV/a_w, VDV,
    VDV/(a_w T^¼), crest factor, the method that decides (module doc), the verdict value
    and its Annex C comfort label.
    """
    signals = _frame(signals)
    if isinstance(signals, pd.DataFrame):
        signals = {c: signals[c] for c in _columns(signals)}
    elif isinstance(signals, pd.Series):
        signals = {signals.name: signals}
    if not isinstance(signals, Mapping) or not signals:
        raise TypeError("signals must be a non-empty dict {label: Series} or a DataFrame")
    rows = {}
    for label, acc in signals.items():
        if not isinstance(acc, pd.Series):
            raise TypeError(f"signals[{label!r}] must be a pandas Series indexed by time (s), "
                            f"got {type(acc).__name__}")
        w = weighting.get(label) if isinstance(weighting, Mapping) else weighting
        if w is None:
            w = default_weighting(acc.name if acc.name is not None else _quiet_axis(label))
        rec = record.get(label) if isinstance(record, Mapping) else record
        rows[label] = evaluate(acc, w, rec, method=method, tau=tau, running=running,
                               min_fs=min_fs)
    out = pd.DataFrame.from_dict(rows, orient="index")[SUMMARY_COLUMNS]
    num = [c for c in SUMMARY_COLUMNS if c not in _TEXT]
    out[num] = out[num].apply(lambda col: col.map(lambda v: _round_sig(v, digits)))
    out.index.name = "signal"
    return out


__all__ = ["COMFORT_BANDS", "CREST_FACTOR_LIMIT", "MTVV_RATIO_LIMIT", "SUMMARY_COLUMNS",
           "VDV_RATIO_LIMIT", "basic_method_adequate", "comfort_labels", "comfort_reaction",
           "crop", "evaluate", "summary"]
