"""Smartphone acceleration recordings: readers for real app exports, frames, sync, catalogue.

``read(path)`` recognises the exporting app from the header and returns a :class:`Recording`
with ``.data`` (DataFrame indexed by time ``t`` in s from the first sample, columns
``ax, ay, az`` in m/s² in the *phone* frame, plus ``speed`` in m/s and gravity columns
``gx, gy, gz`` when the app wrote them), ``.meta`` (the JSON sidecar merged with what the file
says about itself) and ``.format`` (which reader was used).

Supported formats (see :data:`FORMATS`)::

    phyphox          "Time (s)","Acceleration x (m/s^2)",...  (with g)  or
                     "Time (s)","Linear Acceleration x (m/s^2)",...   (gravity removed);
                     comma, tab or semicolon separated, decimal point or comma, 6.78E0, NaN
    phyphox-zip      the zipped export: <set>.csv + meta/device.csv + meta/time.csv
    sensorlog        SensorLog (iOS): loggingTime(txt), accelerometerAccelerationX(G) ... in g
                     with gravity, motionUserAcceleration*(G) without, locationSpeed(m/s)
    sensor-logger    Sensor Logger: time (ns since epoch), seconds_elapsed, z, y, x in m/s²
                     (Accelerometer.csv without gravity on Android, TotalAcceleration.csv with)
    physics-toolbox  Physics Toolbox Sensor Suite g-force meter: time, gFx, gFy, gFz[, TgF] in g
    generic          a time column and acceleration columns with units in the header:
                     ``t [s], ax [m/s^2], ay [m/s^2], az [m/s^2]`` (or ``[g]``, ``(ms)``...);
                     several sensors in one file as ``<channel>_ax [g], <channel>_ay ...``

Sign conventions.  Every reader returns the *specific force* the accelerometer measures, in
the Android/phyphox convention: a phone lying face up at rest reads ``az = +9.81 m/s²``.
iOS Core Motion reports the opposite sign (face up at rest: z = −1 g), so the SensorLog
reader multiplies by −g0.  The vehicle frame (:meth:`Recording.to_vehicle_frame`) is ISO 8855:
x forward, y to the left, z up; a car at rest reads ``az = +g``; braking gives ``ax < 0``.

Processing: :func:`estimate_gravity` (quietest stretch, or the app's gravity channels),
:meth:`Recording.to_vehicle_frame`, :meth:`Recording.remove_gravity`,
:meth:`Recording.resample` (uniform grid, reports jitter and gaps, refuses gaps longer than
``max_gap``), :meth:`Recording.filtered` (zero-phase Butterworth), :func:`detect_bump`,
:func:`align` (time shift of a simulation by cross-correlation) and :func:`catalog` (every
recording in ``data/measured`` with its sidecar fields).  Nothing here writes files.
"""
from __future__ import annotations

import codecs
import io
import json
import math
import re
import zipfile
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pandas as pd

from .constants import STANDARD_GRAVITY as G0  # m/s², converts readings in g
from .paths import measured_dir, repo_root
from .plausibility import warn_outside

#: resampling refuses gaps longer than this by default (s): a bump impulse lasts ~0.1 s, so
#: interpolating across a longer gap could invent or erase it
MAX_GAP = 0.1

FORMATS = {
    "phyphox": 'phyphox CSV: "Time (s)","Acceleration x (m/s^2)",... or "Linear Acceleration '
               'x (m/s^2)"; separator , ; or tab; decimal point or comma',
    "phyphox-zip": "phyphox zipped export: <set>.csv + meta/device.csv + meta/time.csv",
    "sensorlog": "SensorLog (iOS): loggingTime(txt), accelerometerAccelerationX(G)... or "
                 "motionUserAccelerationX(G)...",
    "sensor-logger": "Sensor Logger: time (ns), seconds_elapsed, z, y, x in m/s^2",
    "physics-toolbox": "Physics Toolbox Sensor Suite: time, gFx, gFy, gFz[, TgF] in g",
    "generic": "generic CSV with units in the header: t [s], ax [m/s^2], ay [m/s^2], az [m/s^2] "
               "(units s/ms/us/ns and m/s^2/g/mg; optional <channel>_ prefix)",
}

TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "ns": 1e-9,
              "min": 60.0}
ACC_UNITS = {"m/s^2": 1.0, "m/s2": 1.0, "m/s²": 1.0, "m s^-2": 1.0, "m*s^-2": 1.0,
             "ms^-2": 1.0, "g": G0, "mg": 1e-3 * G0}
SPEED_UNITS = {"m/s": 1.0, "km/h": 1 / 3.6}

_NAN_WORDS = {"", "nan", "null", "none", "-", "n/a"}
#: the same words as the fast parser's tokens (it compares case-sensitively)
_NAN_TOKENS = sorted({v for w in _NAN_WORDS for v in (w, w.upper(), w.capitalize())}
                     | {"NaN", "N/A"})


class FormatError(ValueError):
    """The file is not a recording in any supported format, or its content is invalid."""


class RecordingWarning(UserWarning):
    """Something in a recording file was repaired while reading it (e.g. a truncated last
    row was dropped); the message says what."""


# =============================================================================================
# Recording
# =============================================================================================
@dataclass(frozen=True)
class Recording:
    """One accelerometer recording.

    Attributes
    ----------
    data : DataFrame indexed by ``t`` (s, float, strictly increasing), columns ``ax, ay, az``
        (m/s², specific force), optionally ``gx, gy, gz`` (gravity estimate of the app, m/s²)
        and ``speed`` (m/s).
    meta : dict, the JSON sidecar (if any) plus what the file says (``app``, ``device``...).
    format : the reader's name, a key of :data:`FORMATS`.
    frame : ``"phone"`` or ``"vehicle"`` (ISO 8855: x forward, y left, z up).
    gravity_included : True if the acceleration contains gravity.
    """

    data: pd.DataFrame
    meta: dict = field(default_factory=dict)
    format: str = "generic"
    frame: str = "phone"
    gravity_included: bool = True

    # ---- provenance -----------------------------------------------------------------------
    @property
    def source(self) -> str:
        """``"measured"``, ``"synthetic"`` or ``"unknown"`` (from the sidecar)."""
        return str(self.meta.get("source", "unknown"))

    @property
    def is_synthetic(self) -> bool:
        return self.source == "synthetic"

    @property
    def label(self) -> str:
        """Legend label: always says "synthetic" for a synthetic recording."""
        what = self.meta.get("channel") or "phone"
        if self.is_synthetic:
            return f"synthetic recording ({what})"
        if self.source == "measured":
            return f"measured ({what})"
        return f"recording ({what}, source unknown)"

    def __repr__(self):
        d = self.data
        dur = float(d.index[-1] - d.index[0]) if len(d) else 0.0
        return (f"Recording(format={self.format!r}, source={self.source!r}, frame={self.frame!r}, "
                f"gravity_included={self.gravity_included}, n={len(d)}, duration={dur:.3f} s, "
                f"columns={list(d.columns)})")

    # ---- timing ---------------------------------------------------------------------------
    def timing(self) -> dict:
        """Sampling report: see :func:`timing_report`."""
        return timing_report(self.data.index.to_numpy())

    # ---- processing -----------------------------------------------------------------------
    def gravity(self, window: float = 1.0) -> np.ndarray:
        """Gravity as a specific-force vector (3,) in m/s² in the current frame.

        From the app's gravity channels (mean of ``gx, gy, gz``) if present, else the mean of
        the quietest ``window`` seconds (see :func:`estimate_gravity`).
        """
        if {"gx", "gy", "gz"} <= set(self.data.columns):
            return self.data[["gx", "gy", "gz"]].mean().to_numpy()
        if not self.gravity_included:
            raise ValueError(
                "this recording has gravity removed by the app (e.g. phyphox 'Linear "
                "Acceleration' or Sensor Logger 'Accelerometer.csv') and carries no gravity "
                "channels, so the gravity direction cannot be estimated; record 'Acceleration "
                "with g' instead, or pass up=(ux, uy, uz) in phone axes to to_vehicle_frame()")
        return estimate_gravity(self.data, window)[0]

    def to_vehicle_frame(self, forward=None, up=None, window: float = 1.0) -> "Recording":
        """Rotate into the vehicle frame (ISO 8855: x forward, y left, z up).

        z is the direction of the measured gravity reaction (``up``, phone axes; default
        :meth:`gravity`).  x is the dominant horizontal axis: the principal component of the
        horizontal acceleration (its low-pass part below 5 Hz, where longitudinal
        speed changes and pitch dominate lateral sway on a straight drive).  Its sign:
        (1) along ``forward`` (a phone-frame vector or "+x", "-y", ... ) if given, else along
        the sidecar's ``"forward_axis"`` (the phone axis that pointed roughly forward); else
        (2) so that ``ax`` correlates positively with d(speed)/dt if a speed column exists;
        else (3) so that the phone axis with the largest share in x keeps its sign.  Rule (3)
        cannot know which way the car faced: check the sign on a known braking, or pass
        ``forward``.  y = z × x.  The rotation used is stored in ``meta["rotation"]`` (rows
        are the vehicle axes in phone coordinates).
        """
        if self.frame == "vehicle":
            return self
        cols = ["ax", "ay", "az"]
        A = self.data[cols].to_numpy(float)
        ez = _unit(np.asarray(up, float) if up is not None else self.gravity(window), "up")
        g_mag = float(np.linalg.norm(self.gravity(window))) if up is None else G0
        lin = A - (ez * g_mag if self.gravity_included else 0.0)
        if {"gx", "gy", "gz"} <= set(self.data.columns) and self.gravity_included:
            lin = A - self.data[["gx", "gy", "gz"]].to_numpy(float)
        horiz = lin - np.outer(lin @ ez, ez)
        horiz = _lowpass_uneven(self.data.index.to_numpy(), horiz, 5.0)
        horiz = horiz - horiz.mean(axis=0)  # a tilt error of ez leaks a constant offset
        cov = horiz.T @ horiz
        w, v = np.linalg.eigh(cov)
        ex = v[:, -1] - (v[:, -1] @ ez) * ez
        ex = _unit(ex, "forward axis")
        dominance = float(w[-1] / max(w[-2], 1e-300))
        method = "principal horizontal axis"
        if forward is None and self.meta.get("forward_axis"):
            forward = self.meta["forward_axis"]
        if forward is not None:
            fwd = _axis_vector(forward)
            fwd_h = _unit(fwd - (fwd @ ez) * ez, "forward")
            if ex @ fwd_h < 0:
                ex = -ex
            # the data decide only if one horizontal axis clearly dominates (variance ratio
            # >= 3) and it lies within 45° of the hint; otherwise the hint is the x axis
            if dominance < 3.0 or ex @ fwd_h < math.cos(math.radians(45)):
                ex, method = fwd_h, "forward hint"
        elif "speed" in self.data.columns and self.data["speed"].notna().sum() > 10:
            t = self.data.index.to_numpy()
            sp = self.data["speed"].interpolate().bfill().ffill().to_numpy()
            dvdt = np.gradient(sp, t)
            if np.dot(horiz @ ex - (horiz @ ex).mean(), dvdt - dvdt.mean()) < 0:
                ex = -ex
        elif ex[np.argmax(np.abs(ex))] < 0:
            ex = -ex
        ey = np.cross(ez, ex)
        R = np.vstack([ex, ey, ez])
        out = self.data.copy()
        out[cols] = A @ R.T
        if {"gx", "gy", "gz"} <= set(out.columns):
            out[["gx", "gy", "gz"]] = self.data[["gx", "gy", "gz"]].to_numpy(float) @ R.T
        meta = dict(self.meta, rotation=R.round(6).tolist(), frame_method=method,
                    horizontal_dominance=round(dominance, 3))
        return replace(self, data=out, meta=meta, frame="vehicle")

    def remove_gravity(self, window: float = 1.0) -> "Recording":
        """Subtract gravity: the app's gravity channels if present, else the quiet-stretch
        estimate (a constant vector; in the vehicle frame that is ≈ (0, 0, g))."""
        if not self.gravity_included:
            return self
        out = self.data.copy()
        cols = ["ax", "ay", "az"]
        if {"gx", "gy", "gz"} <= set(out.columns):
            out[cols] = out[cols].to_numpy(float) - out[["gx", "gy", "gz"]].to_numpy(float)
        else:
            out[cols] = out[cols].to_numpy(float) - self.gravity(window)
        return replace(self, data=out, gravity_included=False)

    def resample(self, fs: float = 100.0, max_gap: float = MAX_GAP) -> "Recording":
        """Linear interpolation onto the uniform grid ``t = k / fs`` inside the record.

        NaN samples are dropped first (they count as gaps).  Refuses (ValueError) if any
        gap between valid samples exceeds ``max_gap`` seconds.  The timing report of the
        original samples (:func:`timing_report`) is stored in ``meta["resampled_from"]``.
        """
        fs = float(fs)
        if not math.isfinite(fs) or fs <= 0:
            raise ValueError(f"fs must be a positive sampling rate in Hz, got {fs!r}")
        d = self.data.dropna(subset=["ax", "ay", "az"])
        if len(d) < 2:
            raise ValueError("fewer than two valid samples: nothing to resample")
        t = d.index.to_numpy(float)
        rep = timing_report(t)
        if rep["longest_gap_s"] > max_gap:
            i = int(np.argmax(np.diff(t)))
            raise ValueError(
                f"gap of {rep['longest_gap_s']:.3f} s between t = {t[i]:.3f} s and "
                f"{t[i + 1]:.3f} s exceeds max_gap = {max_gap:g} s; interpolating across it "
                "could invent or hide a bump. Crop the record (rec.crop(t0, t1)) or pass a "
                "larger max_gap if you accept that")
        k0, k1 = math.ceil(t[0] * fs - 1e-9), math.floor(t[-1] * fs + 1e-9)
        grid = np.arange(k0, k1 + 1) / fs
        out = {}
        for c in d.columns:
            y = d[c].to_numpy(float)
            ok = np.isfinite(y)
            out[c] = np.interp(grid, t[ok], y[ok]) if ok.sum() >= 2 else np.full(grid.size,
                                                                                 np.nan)
        df = pd.DataFrame(out, index=pd.Index(grid, name="t"))
        meta = dict(self.meta, resampled_from=rep, sample_rate_hz=fs)
        return replace(self, data=df, meta=meta)

    def crop(self, t0: float | None = None, t1: float | None = None) -> "Recording":
        """The samples with t0 <= t <= t1 (s)."""
        d = self.data
        lo = -np.inf if t0 is None else t0
        hi = np.inf if t1 is None else t1
        return replace(self, data=d[(d.index >= lo) & (d.index <= hi)].copy())

    def filtered(self, low: float | None = None, high: float | None = None,
                 order: int = 4, columns=("ax", "ay", "az")) -> "Recording":
        """Zero-phase Butterworth filter (``scipy.signal.sosfiltfilt``).

        ``high`` alone: low-pass below ``high`` Hz; ``low`` alone: high-pass above ``low``;
        both: band-pass.  Needs uniform sampling: call :meth:`resample` first.
        """
        from scipy import signal

        t = self.data.index.to_numpy(float)
        rep = timing_report(t)
        if rep["jitter_s"] > 0.01 * rep["dt_median_s"] or rep["n_gaps"]:
            raise ValueError(f"filtering needs uniform sampling (jitter {rep['jitter_s']:.2e} s, "
                             f"{rep['n_gaps']} gaps): call .resample(fs) first")
        fs = 1.0 / rep["dt_median_s"]
        if low is None and high is None:
            raise ValueError("give low= (high-pass), high= (low-pass) or both (band-pass), Hz")
        for name, f in (("low", low), ("high", high)):
            if f is not None and not (0 < f < fs / 2):
                raise ValueError(f"{name} = {f} Hz must lie in (0, fs/2 = {fs / 2:g}) Hz")
        if low is not None and high is not None:
            sos = signal.butter(order, [low, high], "bandpass", fs=fs, output="sos")
        elif high is not None:
            sos = signal.butter(order, high, "lowpass", fs=fs, output="sos")
        else:
            sos = signal.butter(order, low, "highpass", fs=fs, output="sos")
        out = self.data.copy()
        for c in columns:
            out[c] = signal.sosfiltfilt(sos, out[c].to_numpy(float))
        gravity = self.gravity_included and low is None
        return replace(self, data=out, gravity_included=gravity)


# =============================================================================================
# processing functions
# =============================================================================================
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


def detect_bump(rec, channel: str = "az", window: float = 0.2, threshold: float = 4.0,
                merge: float = 1.0) -> BumpPassage:
    """Find the bump passage as the strongest burst of ``channel``.

    The channel minus its running median (2 s) gives the vibration; its running RMS over
    ``window`` s is compared with ``threshold`` × the median running RMS (the road noise
    level).  Bursts closer than ``merge`` s (front and rear axle) form one passage; the one
    containing the largest |a| is returned.  Raises if nothing exceeds the threshold.
    Accepts a :class:`Recording`, a DataFrame or a Series indexed by time.
    """
    s = _series(rec, channel)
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
    ipk = int(np.argmax(np.abs(v) * hot))
    idx = np.flatnonzero(hot)
    # group hot samples into bursts, merging those closer than `merge`
    breaks = np.flatnonzero(np.diff(t[idx]) > merge)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks, [idx.size - 1]])
    for a, b in zip(starts, ends):
        if idx[a] <= ipk <= idx[b]:
            return BumpPassage(float(t[idx[a]]), float(t[ipk]), float(t[idx[b]]),
                               float(abs(v[ipk])))
    return BumpPassage(float(t[ipk]), float(t[ipk]), float(t[ipk]), float(abs(v[ipk])))


def _series(obj, column) -> pd.Series:
    if isinstance(obj, Recording):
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
    from scipy import signal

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


# =============================================================================================
# reading
# =============================================================================================
def read(path, channel: str | None = None, sidecar=True) -> Recording:
    """Read a recording, detecting the app format from its header.

    ``path``: a file (csv/txt/tsv, or a phyphox .zip); a bare file name is also looked up in
    ``data/measured``.  ``channel``: for generic files holding several sensors
    (``<channel>_ax [g]``...), which one to return.  ``sidecar``: merge ``<stem>.json``
    (the file name up to its first dot + ``.json``) into ``meta`` if it exists.
    """
    p = _resolve(path)
    meta = _load_sidecar(p) if sidecar else {}
    raw = p.read_bytes()
    if not raw or raw.isspace():
        raise FormatError(f"{p.name}: the file is empty")
    if raw[:4] == b"PK\x03\x04":
        data, fmeta, fmt, grav = _read_phyphox_zip(p, raw)
    else:
        text = _decode(raw, p)
        data, fmeta, fmt, grav = _read_text(text, p.name, channel, meta)
    meta = {**fmeta, **meta}
    if channel is not None:
        meta["channel"] = channel
    if "gravity_included" in meta and fmt == "sensor-logger":
        grav = bool(meta["gravity_included"])
    meta.setdefault("file", p.name)
    return Recording(data=data, meta=meta, format=fmt, frame="phone", gravity_included=grav)


def _resolve(path) -> Path:
    p = Path(path)
    if p.exists():
        if p.is_dir():
            raise FormatError(f"{p} is a directory; pass one recording file")
        return p
    for base in (repo_root(), measured_dir()):
        q = base / p
        if q.exists():
            return q
    raise FileNotFoundError(f"no recording at {path!s} (also looked in {measured_dir()})")


def sidecar_path(path) -> Path:
    """``<dir>/<file name up to the first dot>.json``."""
    p = Path(path)
    return p.with_name(p.name.split(".")[0] + ".json")


def _load_sidecar(p: Path) -> dict:
    sc = sidecar_path(p)
    if sc.exists() and sc != p:
        return load_sidecar(sc)
    return {}


#: sidecar fields bumplib reads, and the JSON types they must have (others are kept as
#: given); see data/measured/README.md
SIDECAR_TYPES = {
    "source": (str,), "paper": (str,), "scenario": (str,), "format": (str,),
    "channel": (str,), "placement": (str,), "licence": (str,), "file": (str,),
    "gravity_included": (bool,), "forward_axis": (str, list),
    "speed_kmh": (int, float, type(None)), "sample_rate_hz": (int, float, type(None)),
    "seed": (int, type(None)), "channels": (list,), "placements": (dict,), "bump": (dict,),
}
_JSON_NAMES = {str: "a string", bool: "true/false", list: "a list", dict: "an object {...}",
               int: "a number", float: "a number", type(None): "null"}


def load_sidecar(path) -> dict:
    """The JSON sidecar of a recording as a dict, its types checked (FormatError naming
    the field otherwise): it must be one JSON object, and the fields bumplib uses
    (:data:`SIDECAR_TYPES`) must have their types."""
    sc = Path(path)
    try:
        meta = json.loads(sc.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise FormatError(f"sidecar {sc.name} is not valid JSON: {e}") from None
    except UnicodeDecodeError as e:
        raise FormatError(f"sidecar {sc.name} is not UTF-8 text ({e.reason} at byte "
                          f"{e.start}); save it as UTF-8") from None
    if not isinstance(meta, dict):
        raise FormatError(f"sidecar {sc.name} holds {_JSON_NAMES.get(type(meta), 'a value')}"
                          ', but a sidecar is one JSON object: {"source": "measured", '
                          '"speed_kmh": 20, ...} (see data/measured/README.md)')
    for key, types in SIDECAR_TYPES.items():
        if key not in meta:
            continue
        v = meta[key]
        ok = isinstance(v, types) and not (isinstance(v, bool) and bool not in types)
        if ok and key == "channels":
            ok = all(isinstance(c, str) for c in v)
        if ok and key == "forward_axis" and isinstance(v, list):
            ok = len(v) == 3 and all(isinstance(c, (int, float)) and not isinstance(c, bool)
                                     for c in v)
        if not ok:
            want = " or ".join(dict.fromkeys(_JSON_NAMES[t] for t in types))
            if key == "channels":
                want = "a list of strings"
            elif key == "forward_axis":
                want = 'a phone axis such as "+y" or a list of 3 numbers'
            raise FormatError(f"sidecar {sc.name}: {key!r} must be {want}, got {v!r}")
    return meta


def _decode(raw: bytes, p: Path) -> str:
    """The text of a recording file.

    UTF-16 only when the file starts with its byte-order mark (guessing UTF-16 from an
    even length would turn a Latin-1 file into garbage); otherwise UTF-8 (with or without
    its BOM), else Windows-1252 (what Excel and older apps write on Windows), else
    Latin-1 (which decodes any bytes).  NUL characters left in the text mean UTF-16
    without a BOM, or not text at all: FormatError.
    """
    if raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        try:
            text = raw.decode("utf-16")
        except UnicodeDecodeError as e:
            raise FormatError(f"{p.name}: starts with a UTF-16 byte-order mark but is not "
                              f"UTF-16 ({e.reason} at byte {e.start})") from None
    else:
        for enc in ("utf-8-sig", "cp1252", "latin-1"):
            try:
                text = raw.decode(enc)
                break
            except UnicodeDecodeError:
                continue
    if "\x00" in text:
        raise FormatError(f"{p.name}: the text contains NUL characters: it is UTF-16 without "
                          "a byte-order mark, or not a text file. Save it as UTF-8 (or UTF-16 "
                          "with a BOM)")
    return text


def _split_header(line: str, sep: str) -> list[str]:
    import csv

    return [h.strip() for h in next(csv.reader([line], delimiter=sep, quotechar='"'))]


def _sniff_sep(header: str) -> str:
    counts = {s: header.count(s) for s in (",", ";", "\t")}
    sep = max(counts, key=counts.get)
    if counts[sep] == 0:
        raise FormatError("the header has no separator (comma, semicolon or tab); a recording "
                          "needs a time column and acceleration columns. Supported formats:\n"
                          + _format_list())
    return sep


def _format_list() -> str:
    return "\n".join(f"  - {k}: {v}" for k, v in FORMATS.items())


def _read_text(text: str, name: str, channel, sidecar_meta):
    header, body, header_line = _header_and_body(text)
    if header is None:
        raise FormatError(f"{name}: the file is empty")
    sep = _sniff_sep(header)
    cols = _split_header(header, sep)
    body = _drop_truncated_last_row(body, sep, cols, name, header_line)
    if not body or body.isspace():
        raise FormatError(f"{name}: only a header line, no samples")
    table = _parse_body(body, sep, cols, name, header_line)
    fmt = detect_format(cols)
    reader = {"phyphox": _phyphox, "sensorlog": _sensorlog, "sensor-logger": _sensor_logger,
              "physics-toolbox": _physics_toolbox, "generic": _generic}[fmt]
    if fmt == "generic":
        data, meta, grav = reader(table, name, channel)
    elif fmt == "sensor-logger":
        data, meta, grav = reader(table, name, sidecar_meta)
    else:
        data, meta, grav = reader(table, name)
    _check_time(data.index.to_numpy(), name)
    return data, meta, fmt, grav


def _header_and_body(text: str):
    """(first non-blank line, the text after it, its line number), without splitting the
    whole text into lines (a long recording has millions)."""
    pos, line = 0, 1
    while pos < len(text):
        end = text.find("\n", pos)
        end = len(text) if end < 0 else end
        if text[pos:end].strip():
            return text[pos:end].rstrip("\r"), text[end + 1:], line
        pos, line = end + 1, line + 1
    return None, "", line


def _drop_truncated_last_row(body: str, sep: str, cols, name: str, header_line: int) -> str:
    """The body without its last row if that row is cut short (fewer fields than the
    header, or an empty last field in a file that does not end with a line break): what a
    recording interrupted while being written or copied ends with.  Warns
    (:class:`RecordingWarning`) when it drops one.  A row cut inside its last number
    cannot be told from a complete one and is kept."""
    end = len(body)
    while end and body[end - 1] in " \t\r\n":     # (no copy of a long text)
        end -= 1
    if not end:
        return body
    start = body.rfind("\n", 0, end) + 1
    last = body[start:end]
    fields = _split_header(last, sep)
    n = len(cols)
    unfinished = not body.endswith(("\n", "\r"))
    if len(fields) < n or (unfinished and len(fields) == n and fields[-1] == ""):
        line = header_line + body.count("\n", 0, start) + 1
        what = (f"has {len(fields)} of {n} fields" if len(fields) < n else
                "ends in an empty field without a line break")
        warn_outside(f"{name}: the last row (line {line}, {last[:60]!r}) {what}: the file "
                     "looks truncated (a recording cut off while being written or copied); "
                     "that row was dropped", RecordingWarning)
        return body[:start]
    return body


def _parse_body(body: str, sep: str, cols, name: str, header_line: int = 1) -> pd.DataFrame:
    """Rows -> DataFrame, one column per header field (validated later per column).

    Fast path: pandas' C parser on the whole text; comma-separated numbers come out as
    floats (what ``_numeric`` would make of their text, to the bit), anything else as
    text.  Every row must have the header's fields: a short row inside the file is an
    error that names its line.  Quoted fields, short rows and blank lines with spaces take
    the careful line-by-line path.
    """
    table = None
    if '"' not in body:
        try:
            table = pd.read_csv(io.BytesIO(body.encode("utf-8")), sep=sep, header=None,
                                engine="c", encoding="utf-8",
                                dtype=None if sep == "," else str, na_values=_NAN_TOKENS,
                                keep_default_na=False, skipinitialspace=True,
                                skip_blank_lines=True, low_memory=False)
        except (pd.errors.ParserError, pd.errors.EmptyDataError, ValueError):
            table = None
        if table is not None and body.count(sep) != len(table) * (table.shape[1] - 1):
            table = None            # a row with fewer fields (or a blank line of spaces)
    if table is None:
        table = _parse_lines(body, sep, name, header_line)
    if table.shape[1] != len(cols):
        # trailing separators (Physics Toolbox) give an extra empty column
        extra = table.iloc[:, len(cols):]
        empty = extra.isna() | (extra.astype(str).apply(lambda c: c.str.strip()) == "")
        if table.shape[1] > len(cols) and empty.all().all():
            table = table.iloc[:, :len(cols)]
        else:
            raise FormatError(f"{name}: rows have {table.shape[1]} fields but the header has "
                              f"{len(cols)}")
    table.columns = cols
    table.attrs["sep"] = sep
    return table


def _parse_lines(body: str, sep: str, name: str, header_line: int) -> pd.DataFrame:
    """The careful path of :func:`_parse_body`: blank lines dropped, every row checked."""
    import csv

    numbered = [(i, ln) for i, ln in enumerate(body.splitlines(), header_line + 1)
                if ln.strip()]
    rows = list(csv.reader((ln for _, ln in numbered), delimiter=sep, quotechar='"',
                           skipinitialspace=True))
    width = len(rows[0]) if rows else 0
    for (i, ln), row in zip(numbered, rows):
        if len(row) != width:
            raise FormatError(f"{name}: line {i} has {len(row)} fields, the first data row "
                              f"{width} ({ln[:60]!r}); every row needs one value per column "
                              "(an empty field for a missing value)")
    return pd.DataFrame(rows, dtype=str) if rows else pd.DataFrame()


def detect_format(columns) -> str:
    """Name of the reader for a header (list of column names); FormatError if none fits."""
    cols = [c.strip().strip('"') for c in columns]
    low = [c.lower() for c in cols]
    if any(c.startswith("loggingtime") or c.startswith("accelerometeracceleration")
           or c.startswith("motionuseracceleration") for c in low):
        return "sensorlog"
    if "time (s)" in low and any(re.fullmatch(r"(linear )?acceleration [xyz] \(m/s\^2\)", c)
                                 for c in low):
        return "phyphox"
    if "seconds_elapsed" in low and {"x", "y", "z"} <= set(low):
        return "sensor-logger"
    if {"gfx", "gfy", "gfz"} <= set(low):
        return "physics-toolbox"
    units = [_name_unit(c) for c in cols]
    if any(u and u[0].lower() in ("t", "time", "timestamp") for u in units) and \
            sum(1 for u in units if u and _acc_axis(u[0])) >= 3:
        return "generic"
    raise FormatError("unknown recording format (header: " + ", ".join(cols[:8])
                      + (" ..." if len(cols) > 8 else "") + "). Supported formats:\n"
                      + _format_list())


def _numeric(table: pd.DataFrame, col: str, name: str) -> np.ndarray:
    """Column of strings -> float array; NaN words allowed; decimal comma handled when the
    separator is not a comma; mixed decimal separators and non-numbers are errors.
    Columns the fast parser already read as numbers are returned as they are."""
    column = table[col]
    if column.dtype.kind in "fiu":
        return column.to_numpy(float)
    text = column.astype(str).to_numpy(dtype=object)
    joined = "\n".join(text)                      # one pass over the text, not one per value
    if re.search(r'^[ \t\r"]|[ \t\r"]$', joined, flags=re.MULTILINE):
        text = np.array([v.strip().strip('"') for v in text], dtype=object)
        joined = "\n".join(text)
    sep = table.attrs.get("sep", ",")
    if sep != ",":
        table.attrs.setdefault("decimal", set())
        if "," in joined:
            table.attrs["decimal"].add(",")
        if re.search(r"\d\.\d|^\.\d|\d\.$|\.\d*[eE]", joined, flags=re.MULTILINE):
            table.attrs["decimal"].add(".")
        if table.attrs["decimal"] == {",", "."}:
            raise FormatError(f"{name}: mixed decimal separators (both '.' and ',' appear in "
                              f"numbers, e.g. column {col!r}); re-export with one locale")
        if "," in joined:
            text = np.array(joined.replace(",", ".").split("\n"), dtype=object)
    vals = pd.to_numeric(pd.Series(text), errors="coerce").to_numpy(float)
    for i in np.flatnonzero(np.isnan(vals)):         # NaN words are allowed, nothing else
        if text[i].lower() not in _NAN_WORDS:
            raise FormatError(f"{name}: non-numeric value {text[i]!r} in column {col!r} at "
                              f"data row {i + 1} (line {i + 2})")
    return vals


def _check_time(t, name):
    t = np.asarray(t, float)
    if np.isnan(t).any():
        i = int(np.flatnonzero(np.isnan(t))[0])
        raise FormatError(f"{name}: missing time at data row {i + 1}")
    dt = np.diff(t)
    if (dt < 0).any():
        i = int(np.flatnonzero(dt < 0)[0])
        raise FormatError(f"{name}: time decreases at data row {i + 2} ({t[i]:.6g} s -> "
                          f"{t[i + 1]:.6g} s); sort the file or split it into runs")
    if (dt == 0).any():
        i = int(np.flatnonzero(dt == 0)[0])
        raise FormatError(f"{name}: duplicate time {t[i]:.6g} s at data rows {i + 1} and "
                          f"{i + 2}; remove the duplicate samples")


def _frame(t, ax, ay, az, **extra) -> pd.DataFrame:
    t = np.asarray(t, float)
    d = {"ax": ax, "ay": ay, "az": az}
    d.update({k: v for k, v in extra.items() if v is not None})
    return pd.DataFrame(d, index=pd.Index(t - t[0] if t.size else t, name="t"))


def _find(cols, pattern):
    for c in cols:
        if re.fullmatch(pattern, c.strip().strip('"'), flags=re.IGNORECASE):
            return c
    return None


# ---- phyphox ----------------------------------------------------------------------------------
def _phyphox(table, name):
    cols = list(table.columns)
    tcol = _find(cols, r"time \(s\)")
    lin = _find(cols, r"linear acceleration x \(m/s\^2\)") is not None
    pre = "Linear Acceleration" if lin else "Acceleration"
    axes = [_find(cols, rf"{pre} {a} \(m/s\^2\)") for a in "xyz"]
    if None in axes:
        raise FormatError(f"{name}: phyphox file lacks one of '{pre} x/y/z (m/s^2)'")
    t = _numeric(table, tcol, name)
    a = [_numeric(table, c, name) for c in axes]
    meta = {"app": "phyphox", "experiment": "Linear Acceleration" if lin
            else "Acceleration with g"}
    return _frame(t, *a), meta, not lin


def _read_phyphox_zip(p: Path, raw: bytes):
    try:
        zf = zipfile.ZipFile(io.BytesIO(raw))
    except zipfile.BadZipFile as e:
        raise FormatError(f"{p.name}: corrupt zip file ({e})") from None
    names = zf.namelist()
    sets = [n for n in names if n.lower().endswith(".csv") and not n.startswith("meta/")]
    if not sets:
        raise FormatError(f"{p.name}: zip without a data .csv; a phyphox export holds "
                          "<set>.csv plus meta/device.csv and meta/time.csv")
    text = _decode(zf.read(sets[0]), p)
    data, meta, fmt, grav = _read_text(text, f"{p.name}:{sets[0]}", None, {})
    if fmt != "phyphox":
        raise FormatError(f"{p.name}: zip holds {sets[0]} in format {fmt!r}, not phyphox")
    meta = dict(meta, set=sets[0])
    if "meta/device.csv" in names:
        dev = _kv_csv(zf.read("meta/device.csv").decode("utf-8-sig"))
        meta["device"] = dev
    if "meta/time.csv" in names:
        meta["time_events"] = _time_events(zf.read("meta/time.csv").decode("utf-8-sig"))
    return data, meta, "phyphox-zip", grav


def _kv_csv(text):
    import csv

    rows = [r for r in csv.reader(io.StringIO(text), delimiter=_sniff_sep(text.splitlines()[0]))
            if r]
    return {r[0]: r[1] if len(r) > 1 else "" for r in rows[1:]}


def _time_events(text):
    import csv

    lines = text.splitlines()
    rows = [r for r in csv.reader(io.StringIO(text), delimiter=_sniff_sep(lines[0])) if r]
    head = [h.strip() for h in rows[0]]
    return [dict(zip(head, (c.strip() for c in r))) for r in rows[1:]]


# ---- SensorLog (iOS) ------------------------------------------------------------------------
def _sensorlog(table, name):
    cols = list(table.columns)
    total = [_find(cols, rf"accelerometerAcceleration{a}\(G\)") for a in "XYZ"]
    user = [_find(cols, rf"motionUserAcceleration{a}\(G\)") for a in "XYZ"]
    grav_c = [_find(cols, rf"motionGravity{a}\(G\)") for a in "XYZ"]
    if None not in total:
        acc, grav = total, True
    elif None not in user:
        acc, grav = user, False
    else:
        raise FormatError(f"{name}: SensorLog file without accelerometerAcceleration[XYZ](G) "
                          "or motionUserAcceleration[XYZ](G); enable the accelerometer or "
                          "motion sensor in SensorLog")
    ts = _find(cols, r"accelerometerTimestamp_sinceReboot\(s\)") if grav else \
        _find(cols, r"motionTimestamp_sinceReboot\(s\)")
    if ts is not None:
        t = _numeric(table, ts, name)
    else:
        lt = _find(cols, r"loggingTime\(txt\)")
        if lt is None:
            raise FormatError(f"{name}: SensorLog file without loggingTime(txt) or sensor "
                              "timestamps")
        t = _iso_seconds(table[lt], name)
    # iOS reports acceleration with the opposite sign of specific force: multiply by -g0
    a = [-G0 * _numeric(table, c, name) for c in acc]
    extra = {}
    if None not in grav_c:
        g = [-G0 * _numeric(table, c, name) for c in grav_c]
        if grav:
            extra = dict(gx=g[0], gy=g[1], gz=g[2])
        else:  # user acceleration + gravity = total: keep gravity channels for the frame
            extra = dict(gx=g[0], gy=g[1], gz=g[2])
    sp = _find(cols, r"locationSpeed\(m/s\)")
    if sp is not None:
        v = _numeric(table, sp, name)
        extra["speed"] = np.where(v < 0, np.nan, v)  # iOS writes -1 when speed is invalid
    meta = {"app": "SensorLog"}
    lt = _find(cols, r"loggingTime\(txt\)")
    if lt is not None:
        meta["start_time"] = str(table[lt].iloc[0]).strip()
    return _frame(t, *a, **extra), meta, grav


def _iso_seconds(col: pd.Series, name) -> np.ndarray:
    s = col.astype(str).str.strip()
    ts = pd.to_datetime(s, format="ISO8601", utc=True, errors="coerce")
    if ts.isna().any():
        # SensorLog writes "2025-01-01 12:00:00.000 +0100"
        ts2 = pd.to_datetime(s, format="%Y-%m-%d %H:%M:%S.%f %z", utc=True, errors="coerce")
        ts = ts.fillna(ts2)
    if ts.isna().any():
        i = int(np.flatnonzero(ts.isna().to_numpy())[0])
        raise FormatError(f"{name}: cannot read time {s.iloc[i]!r} at data row {i + 1} "
                          "(expected ISO 8601 with offset, e.g. 2025-01-01T12:00:00.000+01:00)")
    ns = ts.astype("int64").to_numpy()
    return (ns - ns[0]) * 1e-9


# ---- Sensor Logger ------------------------------------------------------------------------------
def _sensor_logger(table, name, sidecar_meta):
    cols = list(table.columns)
    ax, ay, az = (_find(cols, a) for a in "xyz")
    se = _find(cols, "seconds_elapsed")
    tn = _find(cols, "time")
    t = _numeric(table, tn, name) * 1e-9 if tn is not None else _numeric(table, se, name)
    if tn is not None and not np.isfinite(t).all():
        t = _numeric(table, se, name)
    a = [_numeric(table, c, name) for c in (ax, ay, az)]
    low = name.lower()
    if "gravity_included" in sidecar_meta:
        grav = bool(sidecar_meta["gravity_included"])
        how = "sidecar"
    elif "totalacceleration" in low:
        grav, how = True, "file name TotalAcceleration"
    elif low.startswith("accelerometer"):
        grav, how = False, "file name Accelerometer"
    else:
        grav = abs(float(np.nanmean(np.sqrt(a[0]**2 + a[1]**2 + a[2]**2))) - G0) < 3.0
        how = "mean magnitude"
    meta = {"app": "Sensor Logger", "gravity_included_from": how}
    return _frame(t, *a), meta, grav


# ---- Physics Toolbox ----------------------------------------------------------------------------
def _physics_toolbox(table, name):
    cols = list(table.columns)
    t = _clock_seconds(table[_find(cols, "time")], table, name)
    a = [G0 * _numeric(table, _find(cols, f"gF{c}"), name) for c in "xyz"]
    return _frame(t, *a), {"app": "Physics Toolbox Sensor Suite"}, True


def _clock_seconds(col, table, name):
    s = col.astype(str).str.strip()
    if s.str.fullmatch(r"[-+0-9.,eE]+").all():
        tmp = pd.DataFrame({"t": s})
        tmp.attrs["sep"] = table.attrs.get("sep", ",")
        return _numeric(tmp, "t", name)
    # clock time: HH:MM:SS:mmm, HH:MM:SS.fff or MM:SS.fff
    parts = s.str.split(r"[:]", regex=True)
    out = np.empty(len(s))
    for i, p in enumerate(parts):
        try:
            if len(p) == 4:
                h, m, sec, ms = p
                v = int(h) * 3600 + int(m) * 60 + int(sec) + int(ms) / 10 ** len(ms)
            elif len(p) == 3:
                v = int(p[0]) * 3600 + int(p[1]) * 60 + float(p[2].replace(",", "."))
            elif len(p) == 2:
                v = int(p[0]) * 60 + float(p[1].replace(",", "."))
            else:
                raise ValueError
        except ValueError:
            raise FormatError(f"{name}: cannot read time {s.iloc[i]!r} at data row {i + 1} "
                              "(seconds, HH:MM:SS:mmm or HH:MM:SS.fff)") from None
        out[i] = v
    # a recording may pass midnight
    wrap = np.concatenate([[0.0], np.cumsum(np.diff(out) < -43200) * 86400.0])
    return out + wrap


# ---- generic ------------------------------------------------------------------------------------
_NAME_UNIT = re.compile(r"^\s*(?P<name>[^\[\(]+?)\s*[\[\(]\s*(?P<unit>[^\]\)]*?)\s*[\]\)]\s*$")
_ACC = re.compile(r"^(?:(?P<ch>.+?)[_ .])?(?:a|acc|accel|acceleration)[_ ]?(?P<axis>[xyz])$",
                  re.IGNORECASE)


def _name_unit(col):
    m = _NAME_UNIT.match(col.strip().strip('"'))
    return (m.group("name").strip(), m.group("unit").strip()) if m else None


def _acc_axis(name):
    m = _ACC.match(name.strip())
    return (m.group("ch"), m.group("axis").lower()) if m else None


def _generic(table, name, channel):
    cols = list(table.columns)
    t_col, t_unit = None, None
    acc = {}  # channel -> {axis: (col, unit)}
    extra = {}
    for c in cols:
        nu = _name_unit(c)
        if nu is None:
            continue
        nm, unit = nu
        if nm.lower() in ("t", "time", "timestamp") and t_col is None:
            t_col, t_unit = c, unit
            continue
        ax = _acc_axis(nm)
        if ax:
            acc.setdefault(ax[0], {})[ax[1]] = (c, unit)
        elif nm.lower() in ("speed", "v", "velocity"):
            extra["speed"] = (c, unit)
    if t_unit not in TIME_UNITS:
        raise FormatError(f"{name}: unknown time unit [{t_unit}] in column {t_col!r}; use one "
                          f"of {sorted(TIME_UNITS)}")
    complete = {ch: ax for ch, ax in acc.items() if set(ax) == {"x", "y", "z"}}
    if not complete:
        raise FormatError(f"{name}: no complete set of ax, ay, az columns with units")
    if channel is None:
        if len(complete) > 1:
            raise ValueError(f"{name} holds several sensors {sorted(map(str, complete))}; "
                             "pass channel=<one of them>")
        channel = next(iter(complete))
    if channel not in complete:
        raise ValueError(f"{name}: no channel {channel!r}; channels are "
                         f"{sorted(map(str, complete))}")
    t = _numeric(table, t_col, name) * TIME_UNITS[t_unit]
    a = []
    for axis in "xyz":
        c, unit = complete[channel][axis]
        if unit not in ACC_UNITS:
            raise FormatError(f"{name}: unknown acceleration unit [{unit}] in column {c!r}; use "
                              f"one of {sorted(ACC_UNITS)}")
        a.append(_numeric(table, c, name) * ACC_UNITS[unit])
    kw = {}
    if "speed" in extra:
        c, unit = extra["speed"]
        if unit not in SPEED_UNITS:
            raise FormatError(f"{name}: unknown speed unit [{unit}] in column {c!r}; use one "
                              f"of {sorted(SPEED_UNITS)}")
        kw["speed"] = _numeric(table, c, name) * SPEED_UNITS[unit]
    meta = {"app": "generic CSV"}
    if len(complete) > 1 or channel:
        meta["channels"] = sorted(map(str, complete))
    return _frame(t, *a, **kw), meta, True


def channels(path) -> list[str]:
    """Sensor channels in a generic multi-channel file ([] for single-sensor files)."""
    p = _resolve(path)
    raw = p.read_bytes()
    if raw[:4] == b"PK\x03\x04":
        return []
    text = _decode(raw, p)
    header = next((ln for ln in text.splitlines() if ln.strip()), "")
    cols = _split_header(header, _sniff_sep(header))
    found = set()
    for c in cols:
        nu = _name_unit(c)
        if nu and _acc_axis(nu[0]) and _acc_axis(nu[0])[0]:
            found.add(_acc_axis(nu[0])[0])
    return sorted(found)


# =============================================================================================
# catalogue
# =============================================================================================
CATALOG_COLUMNS = ["file", "path", "paper", "scenario", "source", "speed_kmh", "channel",
                   "placement", "format", "bump", "sample_rate_hz", "seed", "licence"]


def catalog(directory=None) -> pd.DataFrame:
    """Every recording in ``data/measured`` (or ``directory``) with its sidecar fields.

    One row per recording file and sensor channel (multi-channel generic files give one row
    per channel; read them with ``read(row.path, channel=row.channel)``).  ``path`` is
    relative to the repository root (``read`` resolves it from anywhere).  Sorted by file
    and channel.  Example::

        bl.measured.catalog().query("paper == 'skoda_half_car' and speed_kmh == 20")
    """
    d = Path(directory) if directory is not None else measured_dir()
    rows = []
    for sc in sorted(d.glob("*.json")):
        stem = sc.name.split(".")[0]
        meta = load_sidecar(sc)
        files = sorted(f for f in d.iterdir()
                       if f.name.split(".")[0] == stem and f.suffix != ".json")
        for f in files:
            chans = meta.get("channels") or [meta.get("channel")]
            for ch in chans:
                try:
                    rel = str(f.resolve().relative_to(repo_root()))
                except ValueError:
                    rel = str(f)
                bump = meta.get("bump") or {}
                rows.append({
                    "file": f.name, "path": rel, "paper": meta.get("paper"),
                    "scenario": meta.get("scenario"), "source": meta.get("source"),
                    "speed_kmh": meta.get("speed_kmh"), "channel": ch,
                    "placement": (meta.get("placements") or {}).get(ch, meta.get("placement")),
                    "format": meta.get("format"),
                    "bump": _bump_text(bump), "sample_rate_hz": meta.get("sample_rate_hz"),
                    "seed": meta.get("seed"), "licence": meta.get("licence")})
    return pd.DataFrame(rows, columns=CATALOG_COLUMNS)


def _bump_text(b):
    if not b:
        return None
    parts = [b.get("shape", "?")]
    for k in ("height_m", "length_m"):
        if k in b:
            parts.append(f"{k[:-2]} {b[k]:g} m")
    return ", ".join(parts)


__all__ = ["ACC_UNITS", "BumpPassage", "CATALOG_COLUMNS", "FORMATS", "FormatError", "G0",
           "MAX_GAP", "Recording", "SPEED_UNITS", "TIME_UNITS", "align", "catalog", "channels",
           "detect_bump", "detect_format", "estimate_gravity", "read", "sidecar_path",
           "timing_report"]
