"""The :class:`Recording`: one accelerometer record and its processing steps."""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd
from scipy import signal

from ..constants import STANDARD_GRAVITY as G0
from .processing import _axis_vector, _lowpass_uneven, _unit, estimate_gravity, timing_report

#: resampling refuses gaps longer than this by default (s): a bump impulse lasts ~0.1 s, so
#: interpolating across a longer gap could invent or erase it
MAX_GAP = 0.1
#: a record sampled faster than this many times the target rate is low-passed before
#: :meth:`Recording.resample` interpolates it: interpolation alone folds everything above
#: half the target rate back into the band (a 98 Hz engine order, sampled at 400 Hz and
#: resampled to 100 Hz, becomes a 2 Hz oscillation in the body's band)
ANTI_ALIAS_RATIO = 1.25
#: that low-pass (zero-phase 8th-order Butterworth, so 16th order in effect): its cut-off as a
#: share of the target rate, 40 Hz for 100 Hz: -31 dB at the target's Nyquist frequency,
#: -57 dB at 60 Hz (which would fold onto 40 Hz), 1 % lost at 30 Hz
ANTI_ALIAS_CUTOFF = 0.4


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
            hint = self.meta.get("gravity_hint") or "record with gravity included"
            raise ValueError(
                f"this recording ({self.meta.get('app', self.format)}) has gravity removed "
                "by the app and carries no gravity channels, so the gravity direction cannot "
                f"be estimated: {hint}; or give the phone axis that pointed up, "
                "up=(ux, uy, uz) in phone axes, to to_vehicle_frame() (notebook 07: UP, "
                "e.g. (0, 0, 1) for a phone lying screen up)")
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
        dominance = float(w[-1] / max(w[-2], 1e-300))
        method = "principal horizontal axis"
        if forward is None and self.meta.get("forward_axis"):
            forward = self.meta["forward_axis"]
        # no horizontal motion at all, beyond round-off (a phone's noise alone is ~0.01 m/s²)
        flat = not np.linalg.norm(ex) > 1e-6 or not math.sqrt(max(w[-1], 0.0) / len(A)) > 1e-6
        if flat and forward is None:
            raise ValueError("the record has no horizontal acceleration to find the car's "
                             "forward direction from (was it made standing still?): pass "
                             "forward=, the phone axis that pointed forward, e.g. '+y' "
                             "(FORWARD in notebook 07)")
        if flat:
            ex = np.eye(3)[int(np.argmin(np.abs(ez)))]     # any horizontal: the hint decides
            ex, dominance = ex - (ex @ ez) * ez, 0.0
        ex = _unit(ex, "forward axis")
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
        gap between valid samples exceeds ``max_gap`` seconds.  A record sampled faster
        than :data:`ANTI_ALIAS_RATIO` times ``fs`` is first brought onto a uniform grid at its
        own median rate and low-passed at :data:`ANTI_ALIAS_CUTOFF` x ``fs`` (anti-aliasing;
        a column with missing values, such as a GPS speed, is only interpolated).  The
        timing report of the original samples (:func:`timing_report`), with the low-pass's
        cut-off ``anti_alias_hz`` (None when none was needed), is stored in
        ``meta["resampled_from"]``.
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
        fs_own = 1.0 / float(np.median(np.diff(t)))
        rep = dict(rep, anti_alias_hz=None)
        if fs_own > ANTI_ALIAS_RATIO * fs:
            rep["anti_alias_hz"] = ANTI_ALIAS_CUTOFF * fs
            own = t[0] + np.arange(int(math.floor((t[-1] - t[0]) * fs_own)) + 1) / fs_own
            sos = signal.butter(8, rep["anti_alias_hz"], fs=fs_own, output="sos")
        out = {}
        for c in d.columns:
            y = d[c].to_numpy(float)
            ok = np.isfinite(y)
            if ok.sum() < 2:
                out[c] = np.full(grid.size, np.nan)
            elif rep["anti_alias_hz"] and ok.all():
                smooth = signal.sosfiltfilt(sos, np.interp(own, t, y))
                out[c] = np.interp(grid, own, smooth)
            else:
                out[c] = np.interp(grid, t[ok], y[ok])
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


__all__ = ["ANTI_ALIAS_CUTOFF", "ANTI_ALIAS_RATIO", "MAX_GAP", "Recording"]
