"""ISO 2631-1 whole-body vibration: frequency weightings, r.m.s., MTVV, VDV, comfort, jerk.

Every metric takes the *unweighted* acceleration (m/s²) and weights it itself, so nobody
weights twice::

    acc (pandas Series indexed by t in s, or DataFrame of ax/ay/az or *_ddot columns)
      │  weight(acc, name)      Wk (vertical z), Wd (horizontal x, y), Wf (motion sickness)
      ▼
    a_w(t) ──► rms (a_w) · running_rms / mtvv · vdv · crest_factor · total_value
                     └──► comfort_reaction(a_w)   (ISO 2631-1 Annex C labels)

The default weighting follows the axis told by the signal's name (``ax``/``ay``/``x_ddot``:
Wd; anything else: Wk, the vertical case); pass ``weighting="Wk" | "Wd" | "Wf"`` to choose,
or ``weighting=False`` for a signal that must be evaluated as given (already weighted, or an
unweighted r.m.s.).

Frequency weightings (ISO 2631-1:1997 Annex A, the same functions as ISO 8041)
---------------------------------------------------------------------------
``W(s) = K · H_h(s) · H_l(s) · H_t(s) · H_s(s)`` with ``s = j 2π f`` and ``ω_i = 2π f_i``::

    band-limiting high-pass  H_h = s² / (s² + ω1 s/Q1 + ω1²)                   Q1 = 1/√2
    band-limiting low-pass   H_l = ω2² / (s² + ω2 s/Q2 + ω2²)                  Q2 = 1/√2
    a-v transition           H_t = (1 + s/ω3) / (1 + s/(Q4 ω4) + s²/ω4²)      (f3 = ∞: 1/…)
    upward step              H_s = (s² + ω5 s/Q5 + ω5²) / (s² + ω6 s/Q6 + ω6²)

``H_s`` has gain (f5/f6)² ≈ 0.50 below f5 and 1 above f6 (Wk ≈ 0.48 at 1 Hz in Table 3).
Parameters in :data:`WEIGHTINGS`.  :func:`weighting` returns this exact analog response; the
tests compare it with every entry of ISO 2631-1 Table 3 (0.1-400 Hz) at the *nominal*
one-third-octave frequencies, where it agrees within one unit of the last printed digit.

Time-domain weighting of sampled signals (:func:`weight`)
---------------------------------------------------------
``method="fft"`` (default): the record is zero-padded by 20 time constants of the slowest
filter pole (the filter rings out to e⁻²⁰ ≈ 2e-9 before it wraps round) and its DFT is
multiplied by the analog ``W(f_k)``.  The result is the analog filter applied to the
band-limited (sinc) interpolation of the samples, with the signal taken as zero before and
after the record: the response is exact (to round-off) at every frequency below fs/2, and
causal up to the ringing of the band-limited impulse response.  Measured for sinusoids,
seconds away from both record ends (the cut-off edges ring, decaying as 1/t): relative
complex error ≤ 3e-5 up to 50 Hz at fs = 160 Hz (2e-3 at 79 Hz, next to fs/2) and ≤ 3e-8
at fs = 1000 Hz (tests/test_comfort.py checks < 2e-4).  Needs fs ≥ 2 × the upper
end of the weighting's band (ISO 2631-1 §6: 0.5-80 Hz for Wk/Wd, so fs ≥ 160 Hz; 0.1-0.5 Hz
for Wf, fs ≥ 1 Hz).

``method="bilinear"``: a causal IIR filter (``scipy.signal.sosfilt``), one bilinear-transformed
section per factor with every corner frequency pre-warped.  Its error grows as (f/fs)²; it
is refused below fs = 12.5 × the band's upper end (1000 Hz for Wk/Wd, 6.25 Hz for Wf).
Measured at that minimum over the weighting's band (:func:`bilinear_error`): Wk 1.4 % in
magnitude and 1.2° in phase (0.06 % and 0.5° up to 20 Hz), Wd 1.4 % and 1.2° (0.12 %, 0.5°
up to 20 Hz), Wf 2.5 % and 0.9°; the error falls as fs⁻².  Pre-warping matches every
corner exactly but leaves a small phase lead at low frequency (0.03° at 1 Hz for Wk).

Both refuse a lower sample rate with a :class:`SamplingError`; ``min_fs=`` overrides the
check knowingly (a record sampled at 100 Hz holds nothing above 50 Hz, and no resampling
puts it back: the result is then a lower bound).

Sources: ISO 2631-1:1997 *Mechanical vibration and shock — Evaluation of human exposure to
whole-body vibration — Part 1*: Annex A (weightings), Table 3 (weighting factors), §6
(basic method: weighted r.m.s. and crest factor; additional methods: running r.m.s. with
linear or exponential averaging, MTVV, VDV, and the ratios that call for them; combining
directions into the vibration total value), §7 and §8 (axis factors for health and
comfort), Annex C (comfort reactions).  ISO 8041:2005 for the weighting functions.
Equations are cited by what they compute, not by number.
"""
from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import Mapping

import numpy as np
import pandas as pd
import scipy.fft as sfft
import scipy.signal as sg

from .constants import STANDARD_GRAVITY  # m/s²

#: relative jitter of the time step still accepted as even sampling
SAMPLING_TOLERANCE = 1e-4

#: zero padding of the FFT filter, in time constants of its slowest pole
PAD_TIME_CONSTANTS = 20.0

#: the bilinear filter needs fs >= BILINEAR_FACTOR × the band's upper frequency
BILINEAR_FACTOR = 12.5


class SamplingError(ValueError):
    """The acceleration record cannot be weighted as given (grid, length, NaN, sample rate)."""


class ShortRecordWarning(UserWarning):
    """The record is shorter than one period of the lowest frequency its weighting
    evaluates: the metric is then mostly the filter's start-up and depends on the length."""


# --------------------------------------------------------------------------------------------
# frequency weightings
@dataclass(frozen=True)
class Weighting:
    """Parameters of one ISO 2631-1 frequency weighting (frequencies in Hz).

    ``f3 = inf`` means the a-v transition has no numerator zero; ``f5 = None`` means no
    upward step.  ``band`` is the frequency range ISO 2631-1 §6 evaluates with it (Hz).
    """

    name: str
    f1: float
    f2: float
    f3: float
    f4: float
    Q4: float
    f5: float | None = None
    Q5: float | None = None
    f6: float | None = None
    Q6: float | None = None
    K: float = 1.0
    band: tuple = (0.5, 80.0)
    use: str = ""

    def sections(self, fs_warp: float | None = None):
        """Analog factors as ``[(b, a), ...]`` polynomials in s (rad/s), highest power first.

        With ``fs_warp`` every corner frequency is pre-warped for the bilinear transform at
        that sample rate: ``ω → 2 fs tan(ω / (2 fs))``.
        """
        def w(f):
            if f is None or math.isinf(f):
                return math.inf
            om = 2 * math.pi * f
            return om if fs_warp is None else 2 * fs_warp * math.tan(om / (2 * fs_warp))

        q = 1 / math.sqrt(2)
        w1, w2, w3, w4 = w(self.f1), w(self.f2), w(self.f3), w(self.f4)
        secs = [([1.0, 0.0, 0.0], [1.0, w1 / q, w1**2]),                       # H_h
                ([w2**2], [1.0, w2 / q, w2**2]),                               # H_l
                ([0.0 if math.isinf(w3) else 1 / w3, 1.0],                     # H_t
                 [1 / w4**2, 1 / (self.Q4 * w4), 1.0])]
        if self.f5 is not None:                                                # H_s
            w5, w6 = w(self.f5), w(self.f6)
            secs.append(([1.0, w5 / self.Q5, w5**2], [1.0, w6 / self.Q6, w6**2]))
        b0, a0 = secs[0]
        secs[0] = ([self.K * c for c in b0], a0)
        return secs

    def response(self, f) -> np.ndarray:
        """Exact analog complex response at frequencies ``f`` (Hz)."""
        s = 2j * np.pi * np.asarray(f, float)
        H = np.ones_like(s)
        for b, a in self.sections():
            H = H * np.polyval(b, s) / np.polyval(a, s)
        return H

    def slowest_time_constant(self) -> float:
        """1 / min |Re p| over the analog poles (s): how long the filter rings."""
        poles = np.concatenate([np.roots(a) for _, a in self.sections()])
        return 1.0 / np.min(np.abs(poles.real))

    def min_fs(self, method: str = "fft") -> float:
        """Lowest sample rate (Hz) accepted for ``method`` (see module doc)."""
        return (2.0 if _method(method) == "fft" else BILINEAR_FACTOR) * self.band[1]

    def sos(self, fs: float) -> np.ndarray:
        """Second-order sections of the pre-warped bilinear filter at ``fs`` (Hz)."""
        rows = []
        for b, a in self.sections(fs_warp=fs):
            bz, az = sg.bilinear(b, a, fs)
            bz = np.concatenate([np.zeros(3 - len(bz)), bz])
            az = np.concatenate([np.zeros(3 - len(az)), az])
            rows.append(np.concatenate([bz, az]) / az[0])
        return np.array(rows)


#: ISO 2631-1:1997 Annex A parameters (Hz).  Wk: vertical z (health, comfort, perception);
#: Wd: horizontal x, y; Wf: vertical, motion sickness (band 0.1-0.5 Hz).
WEIGHTINGS: dict[str, Weighting] = {
    "Wk": Weighting("Wk", f1=0.4, f2=100.0, f3=12.5, f4=12.5, Q4=0.63,
                    f5=2.37, Q5=0.91, f6=3.35, Q6=0.91, band=(0.5, 80.0),
                    use="vertical (z) acceleration: health, comfort, perception"),
    "Wd": Weighting("Wd", f1=0.4, f2=100.0, f3=2.0, f4=2.0, Q4=0.63, band=(0.5, 80.0),
                    use="horizontal (x, y) acceleration: health, comfort, perception"),
    "Wf": Weighting("Wf", f1=0.08, f2=0.63, f3=math.inf, f4=0.25, Q4=0.86,
                    f5=0.0625, Q5=0.80, f6=0.1, Q6=0.80, band=(0.1, 0.5),
                    use="vertical (z) acceleration: motion sickness"),
}


def get_weighting(name) -> Weighting:
    """The :class:`Weighting` called ``name`` ("Wk", "Wd", "Wf"; case-insensitive)."""
    if isinstance(name, Weighting):
        return name
    key = {k.lower(): k for k in WEIGHTINGS}.get(str(name).lower())
    if key is None:
        raise ValueError(f"unknown frequency weighting {name!r}; available: "
                         f"{sorted(WEIGHTINGS)} (Wk vertical, Wd horizontal, "
                         "Wf motion sickness)")
    return WEIGHTINGS[key]


def weighting(name: str, f):
    """Exact analog complex response W(j 2π f) of weighting ``name`` at ``f`` (Hz).

    ``abs(weighting("Wk", 4.0))`` -> 0.9672 (ISO 2631-1 Table 3: 0.967).  Returns a complex
    scalar for scalar ``f``, else an array of the shape of ``f``.
    """
    f_arr = np.asarray(f, float)
    if np.any(~np.isfinite(f_arr)) or np.any(f_arr < 0):
        raise ValueError("frequencies must be finite and non-negative (Hz)")
    H = get_weighting(name).response(f_arr)
    return complex(H) if H.ndim == 0 else H


def bilinear_error(name: str, fs: float, f=None) -> pd.DataFrame:
    """Measured error of the bilinear filter vs the analog response.

    Returns a DataFrame indexed by frequency (Hz, default 200 log-spaced points over the
    weighting's band) with ``magnitude_error`` (relative) and ``phase_error_deg``.
    """
    w = get_weighting(name)
    if f is None:
        f = np.logspace(np.log10(w.band[0]), np.log10(w.band[1]), 200)
    f = np.asarray(f, float)
    _, h = sg.sosfreqz(w.sos(fs), worN=f, fs=fs)
    Ha = w.response(f)
    return pd.DataFrame({"magnitude_error": np.abs(h) / np.abs(Ha) - 1,
                         "phase_error_deg": np.degrees(np.angle(h / Ha))},
                        index=pd.Index(f, name="f_hz"))


def _method(method):
    if method not in ("fft", "bilinear"):
        raise ValueError(f"method must be 'fft' (exact analog response, default) or "
                         f"'bilinear' (causal IIR, fs >= 1000 Hz for Wk/Wd); got {method!r}")
    return method


# --------------------------------------------------------------------------------------------
# input checks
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


# --------------------------------------------------------------------------------------------
# time-domain weighting
def _weight_array(x: np.ndarray, fs: float, w: Weighting, method: str) -> np.ndarray:
    if method == "bilinear":
        return sg.sosfilt(w.sos(fs), x)
    n = x.size
    pad = int(math.ceil(PAD_TIME_CONSTANTS * w.slowest_time_constant() * fs))
    L = sfft.next_fast_len(n + pad, real=True)
    X = sfft.rfft(x, L)
    H = w.response(sfft.rfftfreq(L, 1.0 / fs))
    return sfft.irfft(X * H, L)[:n]


def _check_fs(fs, w: Weighting, method, min_fs, label):
    need = w.min_fs(method) if min_fs is None else float(min_fs)
    if fs < need * (1 - 1e-9):
        hint = (" or use method='fft', which needs only "
                f"{w.min_fs('fft'):g} Hz" if method == "bilinear" and fs >= w.min_fs("fft")
                else "")
        raise SamplingError(
            f"{label} is sampled at {fs:.6g} Hz, too low for {w.name} with method "
            f"{method!r} (needs fs >= {need:g} Hz: ISO 2631-1 evaluates {w.name} over "
            f"{w.band[0]:g}-{w.band[1]:g} Hz){hint}. Record or simulate at a higher rate; "
            "upsampling does not restore what was never recorded. If you accept a result "
            f"that misses {fs / 2:.3g}-{w.band[1]:g} Hz, pass min_fs={fs:.6g}")


def _check_length(n: int, fs: float, w: Weighting, label: str) -> None:
    """Warn (:class:`ShortRecordWarning`) for a record shorter than one period of the
    band's lowest frequency (2 s for Wk and Wd, 10 s for Wf).

    A warning, not an error: the number is computed as the standard defines it and a short
    record can be deliberate (one bump crossing cropped tightly), but it is dominated by the
    weighting filter's start-up and changes with the record length, so it must not be read
    as a comfort value without saying so.  (Three samples at 1 kHz gave 0.0009 m/s² of a
    0.3 m/s² signal, silently.)
    """
    duration, need = n / fs, 1.0 / w.band[0]
    if duration < need * (1 - 1e-9):
        from .plausibility import warn_outside

        warn_outside(
            f"{label} lasts {duration:.3g} s ({n} samples), shorter than one period of the "
            f"lowest frequency {w.name} evaluates ({w.band[0]:g} Hz: {need:g} s); the result "
            "is mostly the filter's start-up and depends on the record length. Evaluate a "
            f"record of at least {need:g} s (pad a transient with the rest before and after "
            "it), or say that the value is for this short record", ShortRecordWarning)


def weight(acc, name=None, method: str = "fft", min_fs: float | None = None):
    """Frequency-weighted acceleration a_w(t) (m/s²) of an unweighted acceleration.

    Parameters
    ----------
    acc : Series indexed by t (s), or DataFrame (its ax/ay/az or *_ddot columns)
        Unweighted acceleration in m/s², evenly sampled, gravity removed.
    name : "Wk" | "Wd" | "Wf" | None
        Weighting; None picks by axis (:func:`default_weighting`).
    method : "fft" | "bilinear"
        Time-domain realisation (module doc): exact analog response, or causal IIR.
    min_fs : float, optional
        Override the lowest accepted sample rate (Hz), knowingly.

    Returns a Series (or DataFrame) like ``acc``, same index and names.
    """
    method = _method(method)
    per = _per_column(weight, acc, name=name, method=method, min_fs=min_fs)
    if per is not None:
        return per
    w = get_weighting(default_weighting(acc.name) if name is None else name)
    fs = sample_rate(acc)
    x = _values(acc)
    _check_fs(fs, w, method, min_fs, _label(acc))
    _check_length(x.size, fs, w, _label(acc))
    mean = float(np.mean(x))
    if abs(mean) > 0.5 * STANDARD_GRAVITY:
        warnings.warn(f"{_label(acc)} has a mean of {mean:.3g} m/s²: is gravity still in it? "
                      "The weighting's high-pass turns it into a start transient; remove it "
                      "first (e.g. Recording.remove_gravity())", UserWarning, stacklevel=2)
    return pd.Series(_weight_array(x, fs, w, method), index=acc.index, name=acc.name)


def _weighted(acc: pd.Series, weighting, method, min_fs):
    """(a_w values, fs) for one Series; ``weighting=False`` evaluates it as given."""
    if weighting is False:
        fs = sample_rate(acc)
        return _values(acc), fs
    aw = weight(acc, weighting, method=method, min_fs=min_fs)
    return aw.to_numpy(), sample_rate(acc)


# --------------------------------------------------------------------------------------------
# metrics (ISO 2631-1 §6)
def rms(acc, weighting=None, method="fft", min_fs=None):
    """Weighted r.m.s. acceleration a_w = [mean(a_w(t)²)]^½ over the record (m/s²).

    ISO 2631-1 §6, basic method.  For a transient (one bump) a_w depends on the record length T;
    report T with it, or use VDV, which does not.  DataFrame -> Series per column.
    """
    per = _per_column(rms, acc, weighting=weighting, method=method, min_fs=min_fs)
    if per is not None:
        return per
    aw, _ = _weighted(acc, weighting, method, min_fs)
    return float(np.sqrt(np.mean(aw**2)))


def running_rms(acc, tau: float = 1.0, method: str = "linear", weighting=None,
                filter_method="fft", min_fs=None):
    """Running r.m.s. a_w(t0) of the weighted acceleration (m/s²), ISO 2631-1 §6.

    ``method="linear"``: [1/τ ∫_{t0-τ}^{t0} a_w² dt]^½, a moving mean of a_w² over the
    round(τ fs) samples ending at t0.  ``method="exponential"``: [1/τ ∫_{-∞}^{t0} a_w²
    e^{(t-t0)/τ} dt]^½ as y_k = α y_{k-1} + (1-α) a_w,k², α = e^{-Δt/τ} (exact if a_w² is
    constant over each step; unit gain for a steady signal).  The signal is taken as zero
    before the record starts, so the first τ seconds rise from zero.  ``filter_method`` is
    the weighting realisation (see :func:`weight`).  Returns a Series on the same index.
    """
    if method not in ("linear", "exponential"):
        raise ValueError(f"method must be 'linear' or 'exponential' (the two running "
                         f"r.m.s. averages of ISO 2631-1 §6); got {method!r}")
    per = _per_column(running_rms, acc, tau=tau, method=method, weighting=weighting,
                      filter_method=filter_method, min_fs=min_fs)
    if per is not None:
        return per
    if not (tau > 0 and math.isfinite(tau)):
        raise ValueError(f"tau must be a positive integration time in s, got {tau!r}")
    fs = sample_rate(acc)
    duration = len(acc) / fs
    if duration < tau * (1 - 1e-9):           # (before weighting: one message, not two)
        raise SamplingError(f"{_label(acc)} lasts {duration:.4g} s, shorter than the running "
                            f"r.m.s. integration time tau = {tau:g} s; use a longer record "
                            "(pad with the quiet signal before/after the event) or a shorter "
                            "tau")
    aw, fs = _weighted(acc, weighting, filter_method, min_fs)
    a2 = aw**2
    if method == "linear":
        n = max(1, int(round(tau * fs)))
        c = np.concatenate([[0.0], np.cumsum(a2)])
        lo = np.maximum(np.arange(1, a2.size + 1) - n, 0)
        ms = (c[1:] - c[lo]) / n
    else:
        alpha = math.exp(-1.0 / (fs * tau))
        ms = sg.lfilter([1 - alpha], [1.0, -alpha], a2)
    return pd.Series(np.sqrt(np.maximum(ms, 0.0)), index=acc.index, name=acc.name)


def mtvv(acc, tau: float = 1.0, method: str = "linear", weighting=None,
         filter_method="fft", min_fs=None):
    """Maximum transient vibration value: max over t0 of :func:`running_rms` (m/s²).

    ISO 2631-1 §6, τ = 1 s recommended.  DataFrame -> Series per column.
    """
    per = _per_column(mtvv, acc, tau=tau, method=method, weighting=weighting,
                      filter_method=filter_method, min_fs=min_fs)
    if per is not None:
        return per
    return float(running_rms(acc, tau, method, weighting, filter_method, min_fs).max())


def vdv(acc, weighting=None, method="fft", min_fs=None):
    """Fourth-power vibration dose value [∫ a_w⁴ dt]^¼ (m/s^1.75), ISO 2631-1 §6.

    The integral is the rectangle sum Σ a_w,k⁴ Δt over the record.
    """
    per = _per_column(vdv, acc, weighting=weighting, method=method, min_fs=min_fs)
    if per is not None:
        return per
    aw, fs = _weighted(acc, weighting, method, min_fs)
    return float(np.sum(aw**4) / fs) ** 0.25


def crest_factor(acc, weighting=None, method="fft", min_fs=None):
    """Crest factor max |a_w(t)| / a_w of the *weighted* signal (ISO 2631-1 §6).

    The basic (r.m.s.) method is taken as adequate for crest factors up to 9.
    """
    per = _per_column(crest_factor, acc, weighting=weighting, method=method, min_fs=min_fs)
    if per is not None:
        return per
    aw, _ = _weighted(acc, weighting, method, min_fs)
    r = float(np.sqrt(np.mean(aw**2)))
    if r == 0:
        raise ValueError(f"{_label(acc)} has zero weighted r.m.s.; the crest factor is "
                         "undefined")
    return float(np.max(np.abs(aw)) / r)


#: ISO 2631-1 axis multiplying factors k (seated person, seat surface): §7 (health) and
#: §8 (comfort)
AXIS_FACTORS = {"health": {"x": 1.4, "y": 1.4, "z": 1.0},
                "comfort": {"x": 1.0, "y": 1.0, "z": 1.0}}


def total_value(acc, purpose: str = "comfort", weighting=None, method="fft", min_fs=None):
    """Vibration total value a_v = (k_x² a_wx² + k_y² a_wy² + k_z² a_wz²)^½ (m/s²).

    ISO 2631-1 §6 (combining directions).  ``acc``: a DataFrame of unweighted accelerations
    whose column names tell the axis (ax/ay/az, x_ddot, ...; each weighted by its axis
    default unless ``weighting`` is given), or a mapping ``{"x": a_wx, "y": a_wy,
    "z": a_wz}`` of weighted r.m.s. values already computed.  ``purpose``: "comfort"
    (k = 1, 1, 1) or "health" (k = 1.4, 1.4, 1).  Missing axes count as zero.
    """
    if purpose not in AXIS_FACTORS:
        raise ValueError(f"purpose must be one of {sorted(AXIS_FACTORS)}; got {purpose!r}")
    if isinstance(acc, pd.DataFrame):
        values = rms(acc, weighting=weighting, method=method, min_fs=min_fs)
    elif isinstance(acc, (Mapping, pd.Series)) and not (
            isinstance(acc, pd.Series) and np.issubdtype(acc.index.dtype, np.number)):
        values = pd.Series(dict(acc), dtype=float)
    else:
        raise TypeError("total_value needs a DataFrame of ax/ay/az accelerations or a mapping "
                        "{'x': a_wx, 'y': a_wy, 'z': a_wz} of weighted r.m.s. values")
    k = AXIS_FACTORS[purpose]
    total, seen = 0.0, set()
    for name, a_w in values.items():
        axis = axis_of(name) if name not in ("x", "y", "z") else name
        if axis is None:
            raise ValueError(f"cannot tell the axis of {name!r}; name the entries x, y, z "
                             "(or ax, ay, az)")
        if axis in seen:
            raise ValueError(f"axis {axis} appears twice in {list(values.index)}")
        seen.add(axis)
        total += (k[axis] * float(a_w)) ** 2
    return math.sqrt(total)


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


# --------------------------------------------------------------------------------------------
def jerk(acc, cutoff: float | None = None, order: int = 4):
    """Jerk, the time derivative of the (unweighted) acceleration (m/s³).

    Smoothing: with ``cutoff`` (Hz) the acceleration is first low-passed by a zero-phase
    Butterworth filter (``scipy.signal.sosfiltfilt`` of an order/2 design, so the net
    magnitude is that of an ``order`` filter, -6 dB at ``cutoff``), then differentiated by
    central differences (``numpy.gradient``, one-sided at the ends).  With ``cutoff=None``
    the samples are differentiated as given: exact to O(Δt²) for smooth signals, but at a
    jump of acceleration (a rectangular bump gives one) the result is Δa/(2Δt), which grows
    without bound as Δt shrinks — give a cutoff there and report it with the jerk.
    Returns a Series (DataFrame) on the same index.
    """
    per = _per_column(jerk, acc, cutoff=cutoff, order=order)
    if per is not None:
        return per
    fs = sample_rate(acc)
    x = _values(acc)
    if cutoff is not None:
        if not (0 < cutoff < fs / 2):
            raise ValueError(f"cutoff must lie between 0 and fs/2 = {fs / 2:g} Hz, "
                             f"got {cutoff!r}")
        if order < 2 or order % 2:
            raise ValueError(f"order must be an even number >= 2 (net order of the "
                             f"forward-backward filter), got {order!r}")
        x = sg.sosfiltfilt(sg.butter(order // 2, cutoff, fs=fs, output="sos"), x)
    return pd.Series(np.gradient(x, 1.0 / fs), index=acc.index, name=acc.name)


# --------------------------------------------------------------------------------------------
SUMMARY_COLUMNS = ["weighting", "T (s)", "a_w (m/s²)", "MTVV (m/s²)", "MTVV/a_w",
                   "VDV (m/s^1.75)", "VDV/(a_w T^¼)", "crest factor", "comfort"]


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


def summary(signals, weighting=None, method: str = "fft", tau: float = 1.0,
            running: str = "linear", digits: int | None = 4,
            min_fs: float | None = None) -> pd.DataFrame:
    """One row of ISO 2631-1 numbers per signal: the table every paper notebook shows.

    Parameters
    ----------
    signals : dict {label: Series} of unweighted accelerations (m/s², indexed by t in s),
        or a DataFrame / Recording (one row per acceleration column).
    weighting : None (by axis of each Series' name, or of its label if unnamed), "Wk", "Wd",
        "Wf", False (as given), or a dict {label: weighting}.
    method, min_fs : weighting realisation and sample-rate override (:func:`weight`).
    tau, running : integration time (s) and method of the running r.m.s. behind MTVV.
    digits : significant digits to round the numbers to (None: no rounding); 4 keeps the
        notebook output stable for nbval.

    Columns: weighting, record length T (s), a_w (m/s²), MTVV (m/s²), MTVV/a_w,
    VDV (m/s^1.75), VDV/(a_w T^¼), crest factor, comfort (Annex C label of a_w).  ISO
    2631-1 §6 asks for the additional methods (MTVV, VDV) when MTVV/a_w > 1.5 or
    VDV/(a_w T^¼) > 1.75, and takes the basic method as adequate for crest factors <= 9.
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
        w_name = "none" if w is False else get_weighting(w).name
        aw_series = acc if w is False else weight(acc, w, method=method, min_fs=min_fs)
        aw = _values(aw_series)
        fs = sample_rate(acc)
        T = aw.size / fs
        a_rms = float(np.sqrt(np.mean(aw**2)))
        m = mtvv(aw_series, tau=tau, method=running, weighting=False)
        d = float(np.sum(aw**4) / fs) ** 0.25
        crest = float(np.max(np.abs(aw)) / a_rms) if a_rms > 0 else math.nan
        rows[label] = {"weighting": w_name, "T (s)": T, "a_w (m/s²)": a_rms,
                       "MTVV (m/s²)": m, "MTVV/a_w": m / a_rms if a_rms else math.nan,
                       "VDV (m/s^1.75)": d,
                       "VDV/(a_w T^¼)": d / (a_rms * T**0.25) if a_rms else math.nan,
                       "crest factor": crest, "comfort": comfort_reaction(a_rms)}
    out = pd.DataFrame.from_dict(rows, orient="index")[SUMMARY_COLUMNS]
    num = [c for c in SUMMARY_COLUMNS if c not in ("weighting", "comfort")]
    out[num] = out[num].apply(lambda col: col.map(lambda v: _round_sig(v, digits)))
    out.index.name = "signal"
    return out


__all__ = ["AXIS_FACTORS", "COMFORT_BANDS", "SamplingError", "ShortRecordWarning",
           "WEIGHTINGS", "Weighting",
           "axis_of", "bilinear_error", "comfort_labels", "comfort_reaction",
           "crest_factor", "default_weighting", "get_weighting", "jerk", "mtvv", "resample",
           "rms", "running_rms", "sample_rate", "summary", "total_value", "vdv", "weight",
           "weighting"]
