"""Reducers: one run's time series of one column -> one number (peak, rms, a_w, …).

A reducer takes ``y`` (B, N+1) — B runs of one column — and ``t`` (N+1,) and returns (B,).
:data:`REDUCERS` names the built-in ones, which :func:`bumplib.sweep` accepts by name;
:func:`reducer_functions` resolves a name, a function, a list or a dict of them, and
:func:`reduce_columns` applies them to every column of a batch, checking what each returns.

The built-ins ``peak``, ``max``, ``min``, ``rms`` and every :func:`die_out_time` also say how
to finish from the statistics of :func:`bumplib.quiet.reduce_rows` (their ``from_stats``:
the statistics they need and a function of them), so a road sweep that asks only for these
skips the quiet blocks that cannot change them.  A function of your own gets the whole
time series.
"""
from __future__ import annotations

from typing import Callable, Mapping

import numpy as np
import pandas as pd


def _peak(y, t):
    # max |y| without an |y| copy; + 0.0 turns the −0.0 of an all-zero run into 0.0
    return np.maximum(y.max(axis=1), -y.min(axis=1)) + 0.0


def _rms(y, t):
    return np.sqrt(np.mean(y ** 2, axis=1))


def _max(y, t):
    return y.max(axis=1)


def _min(y, t):
    return y.min(axis=1)


def _last_time(last, t):
    """t[last] per run (float), NaN where ``last`` is −1 (never)."""
    out = t[np.maximum(last, 0)].astype(float)
    out[last < 0] = np.nan
    return out


_peak.from_stats = (("peak",), lambda s, t: s["peak"])
_max.from_stats = (("max",), lambda s, t: s["max"])
_min.from_stats = (("min",), lambda s, t: s["min"])
_rms.from_stats = (("sumsq",), lambda s, t: np.sqrt(s["sumsq"] / t.size))


def die_out_time(fraction: float = 0.05) -> Callable:
    """Reducer: the last time (s) |y| exceeds ``fraction`` of its peak (NaN if never)."""
    def reduce(y, t):
        a = np.abs(y)
        over = a > fraction * a.max(axis=1, keepdims=True)
        last = y.shape[1] - 1 - np.argmax(over[:, ::-1], axis=1)
        out = t[last].astype(float)
        out[~over.any(axis=1)] = np.nan
        return out
    reduce.__name__ = f"die_out_{fraction:g}"
    key = ("over", float(fraction))
    reduce.from_stats = (("peak", key), lambda s, t: _last_time(s[key], t))
    return reduce


def _a_w(weighting):
    def reduce(y, t):
        from . import comfort
        return np.array([comfort.rms(pd.Series(row, index=t), weighting=weighting)
                         for row in y])
    return reduce


REDUCERS = {
    "peak": _peak,                                  # max |y| over the run
    "max": _max,
    "min": _min,
    "rms": _rms,                                    # unweighted rms over the run
    "die_out": die_out_time(0.05),                  # last time |y| > 5 % of its peak (s)
    "a_w": _a_w("Wk"),                              # ISO 2631-1 Wk-weighted rms (m/s²)
    "a_w_Wd": _a_w("Wd"),
}


def reducer_functions(reducer) -> dict:
    """``{name: function}`` for a reducer spec: a name of :data:`REDUCERS`, a function, or a
    list or dict of them (a list names functions by their ``__name__``); None: none."""
    if reducer is None:
        return {}
    if isinstance(reducer, str) or callable(reducer):
        reducer = [reducer]
    if isinstance(reducer, Mapping):
        items = list(reducer.items())
    else:
        items = [(r if isinstance(r, str) else getattr(r, "__name__", "metric"), r)
                 for r in reducer]
    out = {}
    for name, r in items:
        if isinstance(r, str):
            if r not in REDUCERS:
                raise ValueError(f"unknown reducer {r!r}; use one of {sorted(REDUCERS)} or "
                                 "a function f(y (B, N+1), t (N+1,)) -> (B,)")
            r = REDUCERS[r]
        if not callable(r):
            raise TypeError(f"reducer {name!r} is not callable")
        out[name] = r
    return out


#: what every reducer must do (said by the errors about one that does not)
REDUCER_CONTRACT = ("a reducer takes y (runs, samples) and t (samples,) and returns one value "
                    "per run, shape (runs,), e.g. lambda y, t: y.max(axis=1)")


def reduce_columns(reducers: Mapping, names, Y, t) -> dict:
    """``{"<name>_<reducer>": (B,) values}`` of time series Y (B, N+1, p) whose columns are
    ``names``, for every reducer of ``reducers`` (:func:`reducer_functions`)."""
    B = Y.shape[0]
    out = {}
    for c, name in enumerate(names):
        for rname, fn in reducers.items():
            v = fn(Y[:, :, c], t)
            try:
                v = np.asarray(v, float)
            except (TypeError, ValueError):
                raise TypeError(f"reducer {rname!r} returned {type(v).__name__}, not numbers; "
                                f"{REDUCER_CONTRACT}") from None
            if v.shape != (B,):
                raise ValueError(f"reducer {rname!r} returned shape {v.shape} for {B} runs of "
                                 f"{Y.shape[1]} samples; {REDUCER_CONTRACT}")
            out[f"{name}_{rname}"] = v
    return out


__all__ = ["REDUCERS", "REDUCER_CONTRACT", "die_out_time", "reduce_columns",
           "reducer_functions"]
