"""Processing of recordings: timing, gravity, bump passages, time alignment."""
from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import signal


def timing_report(t) -> dict:
    """Sampling statistics of timestamps ``t`` (s): samples, duration, median interval and
    rate, jitter (standard deviation of the intervals that are not gaps), gaps (intervals
    longer than 1.5 × the median) and the longest interval."""
    t = np.asarray(t, float)
    dt = np.diff(t)
    if dt.size == 0:
        return {"n_samples": int(t.size), "duration_s": 0.0, "dt_median_s": float("nan"),
                "fs_median_hz": float("nan"), "jitter_s": 0.0, "n_gaps": 0,
                "longest_gap_s": 0.0}
    med = float(np.median(dt))
    gaps = dt > 1.5 * med
    return {"n_samples": int(t.size), "duration_s": float(t[-1] - t[0]),
            "dt_median_s": med, "fs_median_hz": 1.0 / med if med > 0 else float("inf"),
            "jitter_s": float(np.std(dt[~gaps])) if (~gaps).any() else 0.0,
            "n_gaps": int(gaps.sum()), "longest_gap_s": float(dt.max())}


def estimate_gravity(data: pd.DataFrame, window: float = 1.0,
                     fallback: bool = True) -> tuple[np.ndarray, tuple]:
    """Gravity reaction (3,) in m/s² as the mean over the quietest ``window`` seconds.

    "Quietest" = smallest summed variance of ``ax, ay, az``.  Returns (vector, (t0, t1)).
    If even the quietest stretch is not quiet (std > 0.5 m/s², e.g. a sensor on an axle),
    the mean over the whole record is used when ``fallback`` (vibration averages out and a
    drive at roughly constant speed has no mean horizontal acceleration), else ValueError.
    Raises if the record is shorter than the window.
    """
    d = data[["ax", "ay", "az"]].dropna()
    t = d.index.to_numpy(float)
    if t.size < 3 or t[-1] - t[0] < window:
        raise ValueError(f"record ({t[-1] - t[0] if t.size else 0:.2f} s) is shorter than the "
                         f"gravity window ({window} s)")
    dtm = float(np.median(np.diff(t)))
    n = max(3, int(round(window / dtm)))
    A = d.to_numpy(float)
    c1 = np.vstack([np.zeros(3), np.cumsum(A, axis=0)])
    c2 = np.vstack([np.zeros(3), np.cumsum(A**2, axis=0)])
    s1 = c1[n:] - c1[:-n]
    s2 = c2[n:] - c2[:-n]
    var = (s2 / n - (s1 / n) ** 2).sum(axis=1)
    i = int(np.argmin(var))
    if math.sqrt(max(var[i], 0.0)) > 0.5:
        if fallback:
            return A.mean(axis=0), (float(t[0]), float(t[-1]))
        raise ValueError(f"no quiet stretch of {window} s found (smallest std "
                         f"{math.sqrt(var[i]):.2f} m/s²); record a few seconds standing still "
                         "or driving straight before the bump")
    return s1[i] / n, (float(t[i]), float(t[i + n - 1]))


def _unit(v, what):
    v = np.asarray(v, float)
    nv = float(np.linalg.norm(v))
    if not math.isfinite(nv) or nv < 1e-9:
        raise ValueError(f"cannot normalise the {what} vector {v}")
    return v / nv


def _axis_vector(spec) -> np.ndarray:
    if isinstance(spec, str):
        m = re.fullmatch(r"\s*([+-]?)\s*([xyz])\s*", spec.lower())
        if not m:
            raise ValueError(f"forward={spec!r}: use a phone axis like '+y', '-x' or a vector")
        v = np.zeros(3)
        v["xyz".index(m.group(2))] = -1.0 if m.group(1) == "-" else 1.0
        return v
    return _unit(spec, "forward")


def _lowpass_uneven(t, X, fc):
    """Crude low-pass for possibly uneven samples: moving average over 1/(2 fc) seconds."""
    if len(t) < 3:
        return X
    dtm = float(np.median(np.diff(t)))
    n = max(1, int(round(1.0 / (2 * fc) / dtm)))
    if n <= 1:
        return X
    k = np.ones(n) / n
    return np.column_stack([np.convolve(X[:, j], k, mode="same") for j in range(X.shape[1])])


@dataclass(frozen=True)
class BumpPassage:
    """Where a bump was crossed: start, peak and end times (s), and the peak |a| (m/s²)."""

    t_start: float
    t_peak: float
    t_end: float
    peak: float


def detect_bumps(rec, channel: str = "az", window: float = 0.2, threshold: float = 4.0,
                 merge: float = 1.0) -> list[BumpPassage]:
    """Every burst of ``channel`` above the road's level, in time order.

    The channel minus its running median (2 s) gives the vibration; its running RMS over
    ``window`` s is compared with ``threshold`` × the median running RMS (the road noise
    level).  Bursts closer than ``merge`` s (front and rear axle) form one passage, whose
    peak is its largest |a|.  Raises if nothing exceeds the threshold.  Accepts a
    :class:`Recording`, a DataFrame or a Series indexed by time.
    """
    s = _series(rec, channel)
    require_duration(s, 3.0, "finding the bump (a 2 s running median of the road level, "
                     "then bursts above it)")
    t = s.index.to_numpy(float)
    y = s.to_numpy(float)
    dtm = float(np.median(np.diff(t)))
    n_med = max(3, int(round(2.0 / dtm)) | 1)
    base = pd.Series(y).rolling(n_med, center=True, min_periods=1).median().to_numpy()
    v = y - base
    n = max(2, int(round(window / dtm)))
    rms = np.sqrt(pd.Series(v**2).rolling(n, center=True, min_periods=1).mean().to_numpy())
    level = float(np.median(rms))
    hot = rms > threshold * max(level, 1e-6)
    if not hot.any():
        raise ValueError(f"no bump found in {channel!r}: nothing exceeds {threshold} × the "
                         f"noise RMS {level:.3g} m/s²")
    idx = np.flatnonzero(hot)
    # group hot samples into bursts, merging those closer than `merge`
    breaks = np.flatnonzero(np.diff(t[idx]) > merge)
    out = []
    for a, b in zip(np.concatenate([[0], breaks + 1]), np.concatenate([breaks, [idx.size - 1]])):
        seg = idx[a:b + 1]
        ipk = int(seg[np.argmax(np.abs(v[seg]))])        # the first of equal peaks
        out.append(BumpPassage(float(t[idx[a]]), float(t[ipk]), float(t[idx[b]]),
                               float(abs(v[ipk]))))
    return out


def detect_bump(rec, channel: str = "az", window: float = 0.2, threshold: float = 4.0,
                merge: float = 1.0) -> BumpPassage:
    """The bump passage: the strongest of :func:`detect_bumps` (the earliest of equal ones)."""
    bursts = detect_bumps(rec, channel, window, threshold, merge)
    return max(bursts, key=lambda bp: bp.peak)


def _series(obj, column) -> pd.Series:
    if hasattr(obj, "data") and isinstance(obj.data, pd.DataFrame):   # a Recording
        obj = obj.data
    if isinstance(obj, pd.Series):
        return obj.dropna()
    if isinstance(obj, pd.DataFrame):
        if column not in obj.columns:
            raise KeyError(f"no column {column!r}; columns are {list(obj.columns)}")
        return obj[column].dropna()
    raise TypeError(f"expected a Recording, DataFrame or Series, got {type(obj).__name__}")


def align(simulated, rec, channel: str = "az", sim_column: str | None = None,
          max_shift: float | None = None, fs: float | None = None) -> float:
    """Time shift (s) that aligns a simulation with a recording: ``t_rec ≈ t_sim + shift``.

    Both signals (``sim_column`` of ``simulated`` — default: the same name as ``channel`` —
    and ``channel`` of ``rec``) are interpolated onto a common grid at ``fs`` (default: the
    recording's median rate), their medians removed, and the lag of the cross-correlation
    maximum (searched within ±``max_shift``, default the recording length) is refined by a
    parabola through the three samples around it.  Shift the simulation with
    ``sim.index + shift`` (or ``rec.data.index - shift`` for the recording).
    """
    s_sim = _series(simulated, sim_column or channel)
    s_rec = _series(rec, channel)
    t_r = s_rec.index.to_numpy(float)
    t_s = s_sim.index.to_numpy(float)
    if t_r.size < 4 or t_s.size < 4:
        raise ValueError("align needs at least 4 samples in both signals")
    if fs is None:
        fs = 1.0 / float(np.median(np.diff(t_r)))
    dt = 1.0 / fs
    g_r = np.arange(t_r[0], t_r[-1], dt)
    g_s = np.arange(t_s[0], t_s[-1], dt)
    yr = np.interp(g_r, t_r, s_rec.to_numpy(float))
    ys = np.interp(g_s, t_s, s_sim.to_numpy(float))
    yr = yr - np.median(yr)
    ys = ys - np.median(ys)
    c = signal.correlate(yr, ys, mode="full", method="fft")
    lags = np.arange(-(ys.size - 1), yr.size)  # in samples: rec index - sim index
    shifts = g_r[0] - g_s[0] + lags * dt
    if max_shift is None:
        max_shift = float(t_r[-1] - t_r[0])
    ok = np.abs(shifts) <= max_shift
    if not ok.any():
        raise ValueError(f"max_shift = {max_shift} s leaves no lag to search")
    ci = np.where(ok, c, -np.inf)
    k = int(np.argmax(ci))
    frac = 0.0
    if 0 < k < c.size - 1 and ok[k - 1] and ok[k + 1]:
        y0, y1, y2 = c[k - 1], c[k], c[k + 1]
        den = y0 - 2 * y1 + y2
        if den != 0:
            frac = float(np.clip(0.5 * (y0 - y2) / den, -0.5, 0.5))
    return float(shifts[k] + frac * dt)


def require_duration(rec, seconds: float, purpose: str) -> float:
    """The record's duration (s); ValueError saying what is missing if it is shorter than
    ``seconds`` (what ``purpose`` needs)."""
    d = rec.data if hasattr(rec, "data") else rec
    t = d.index.to_numpy(float)
    dur = float(t[-1] - t[0]) if t.size else 0.0
    if dur < seconds:
        raise ValueError(f"the record lasts {dur:.2f} s, but {purpose} needs at least "
                         f"{seconds:g} s: record longer (the protocol asks for 10 s of even "
                         "road before and after the bump), or check the time unit of the file")
    return dur


__all__ = ["BumpPassage", "align", "detect_bump", "detect_bumps", "estimate_gravity",
           "require_duration", "timing_report"]
