"""Acceleration records for ISO 2631-1: sampling checks, resampling, axis names.

What every weighting and metric of :mod:`bumplib.comfort` asks of its input: a pandas Series
(or DataFrame of ``ax/ay/az`` or ``*_ddot`` columns, or a Recording) indexed by time in s,
evenly sampled, without NaN; the axis a column name tells (for the default weighting).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

#: relative jitter of the time step still accepted as even sampling
SAMPLING_TOLERANCE = 1e-4


class SamplingError(ValueError):
    """The acceleration record cannot be weighted as given (grid, length, NaN, sample rate)."""



def _seconds(index) -> np.ndarray:
    if isinstance(index, pd.TimedeltaIndex):
        return (index - index[0]).total_seconds().to_numpy()
    if isinstance(index, pd.DatetimeIndex):
        return (index - index[0]).total_seconds().to_numpy()
    try:
        return np.asarray(index, float)
    except (TypeError, ValueError):
        raise SamplingError(f"the index must be time in s (numbers), a TimedeltaIndex or a "
                            f"DatetimeIndex; got {type(index).__name__}") from None


def sample_rate(acc) -> float:
    """Sample rate (Hz) of an evenly sampled Series/DataFrame indexed by time (s).

    Raises :class:`SamplingError` for fewer than two samples, times that do not increase,
    or an uneven grid (time steps differing by more than ``SAMPLING_TOLERANCE`` relative).
    """
    t = _seconds(acc.index)
    label = _label(acc)
    if t.size < 2:
        raise SamplingError(f"{label} has {t.size} sample(s); at least two are needed")
    if np.any(~np.isfinite(t)):
        raise SamplingError(f"{label}: the time index contains NaN or inf")
    dt = np.diff(t)
    if np.any(dt <= 0):
        i = int(np.argmax(dt <= 0))
        raise SamplingError(f"{label}: time must increase strictly; t = {t[i + 1]:.6g} s "
                            "repeats or goes back (sort the index and drop duplicates)")
    step = np.median(dt)
    if np.max(np.abs(dt - step)) > SAMPLING_TOLERANCE * step:
        raise SamplingError(
            f"{label} is not evenly sampled: time steps from {dt.min():.6g} to "
            f"{dt.max():.6g} s (median {step:.6g} s). ISO 2631 filters need a uniform grid; "
            "resample first, e.g. Recording.resample(fs) from bumplib.measured or "
            "bumplib.comfort.resample(acc, fs)")
    return 1.0 / step


def resample(acc, fs: float):
    """Linear interpolation of ``acc`` onto the uniform grid ``t0 + k/fs`` (Hz).

    Linear interpolation attenuates content near fs/2 (by sinc²(f/fs)); choose fs at least
    five times the highest frequency that matters.  NaNs are refused, not filled.
    """
    if not (fs > 0 and math.isfinite(fs)):
        raise ValueError(f"fs must be a positive sample rate in Hz, got {fs!r}")
    t = _seconds(acc.index)
    order = np.argsort(t, kind="stable")
    t = t[order]
    keep = np.concatenate([[True], np.diff(t) > 0])
    t = t[keep]
    n = int(math.floor((t[-1] - t[0]) * fs + 1e-9)) + 1
    grid = t[0] + np.arange(n) / fs
    frame = acc.to_frame() if isinstance(acc, pd.Series) else acc
    vals = frame.to_numpy(float)[order][keep]
    if np.any(~np.isfinite(vals)):
        raise SamplingError(f"{_label(acc)} contains NaN/inf; clean it before resampling")
    out = pd.DataFrame({c: np.interp(grid, t, vals[:, j]) for j, c in enumerate(frame.columns)},
                       index=pd.Index(grid, name="t"))
    return out.iloc[:, 0].rename(acc.name) if isinstance(acc, pd.Series) else out


def _label(acc) -> str:
    if isinstance(acc, pd.Series):
        return f"acceleration {acc.name!r}" if acc.name is not None else "acceleration"
    return "acceleration record"


def _values(acc: pd.Series) -> np.ndarray:
    x = acc.to_numpy(float)
    bad = ~np.isfinite(x)
    if bad.any():
        t = _seconds(acc.index)
        raise SamplingError(f"{_label(acc)} has {int(bad.sum())} NaN/inf value(s), the first "
                            f"at t = {t[np.argmax(bad)]:.6g} s; drop or interpolate them "
                            "(e.g. acc.interpolate()) before evaluating")
    return x


_ROTATIONAL = ("theta", "phi", "psi", "pitch", "roll", "yaw", "alpha", "beta")


def axis_of(name) -> str | None:
    """Axis 'x', 'y' or 'z' told by a column name, or None if it says nothing.

    ``ax``, ``a_x``, ``x``, ``x_ddot``, ``x_s_ddot`` -> 'x' (same for y, z); ``Z_ddot``,
    ``z_seat_ddot`` -> 'z'.  Only a bare x/y/z or one followed by ``_`` counts: ``x1_ddot``
    (a vertical coordinate in some papers) says nothing.  Rotational names (theta, phi,
    pitch, ...) raise, since the translational weightings do not apply to angular
    acceleration.
    """
    if name is None:
        return None
    base = str(name).strip()
    base = base[:-5] if base.endswith("_ddot") else base
    low = base.lower()
    if low.startswith(_ROTATIONAL):
        raise ValueError(f"{name!r} looks like an angular acceleration (rad/s²); Wk/Wd weight "
                         "translational acceleration only (ISO 2631-1 uses We for rotation, "
                         "not implemented). Pass weighting=False for an unweighted value")
    if low in ("ax", "ay", "az", "a_x", "a_y", "a_z", "acc_x", "acc_y", "acc_z"):
        return low[-1]
    if low in ("x", "y", "z") or low[:2] in ("x_", "y_", "z_"):
        return low[0]
    return None


def default_weighting(name) -> str:
    """Wd for a horizontal (x, y) name, else Wk (vertical, the default)."""
    return "Wd" if axis_of(name) in ("x", "y") else "Wk"


def _columns(df: pd.DataFrame) -> list:
    """Acceleration columns of a DataFrame: ax/ay/az if present, else the *_ddot columns."""
    acc = [c for c in df.columns if str(c).lower() in ("ax", "ay", "az")]
    if not acc:
        acc = [c for c in df.columns if str(c).endswith("_ddot")]
    if not acc:
        raise ValueError(f"no acceleration columns found (expected ax/ay/az or *_ddot); got "
                         f"{list(df.columns)}. Pass a Series, e.g. df['my_column']")
    return acc


def _frame(acc):
    """A :class:`bumplib.measured.Recording` stands for its ``.data`` DataFrame."""
    if isinstance(acc, (pd.Series, pd.DataFrame)):
        return acc
    data = getattr(acc, "data", None)
    return data if isinstance(data, pd.DataFrame) else acc


def _per_column(fn, acc, **kw):
    """Apply a Series metric to every acceleration column of a DataFrame (or Recording)."""
    acc = _frame(acc)
    if isinstance(acc, pd.DataFrame):
        cols = _columns(acc)
        res = {c: fn(acc[c], **kw) for c in cols}
        if all(isinstance(v, pd.Series) for v in res.values()):
            return pd.DataFrame(res)
        return pd.Series(res, name=fn.__name__)
    if not isinstance(acc, pd.Series):
        raise TypeError(f"acceleration must be a pandas Series indexed by time (s) or a "
                        f"DataFrame of such columns; got {type(acc).__name__}. Wrap arrays "
                        "as pd.Series(a, index=t)")
    return None


__all__ = ["SAMPLING_TOLERANCE", "SamplingError", "axis_of", "default_weighting", "resample",
           "sample_rate"]
