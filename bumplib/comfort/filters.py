"""ISO 2631-1 frequency weightings Wk, Wd, Wf and their realisation on sampled signals.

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

import numpy as np
import pandas as pd
import scipy.fft as sfft
import scipy.signal as sg

from ..constants import STANDARD_GRAVITY  # m/s²
from .signals import SamplingError, _label, _per_column, _values, default_weighting, sample_rate

#: zero padding of the FFT filter, in time constants of its slowest pole
PAD_TIME_CONSTANTS = 20.0

#: the bilinear filter needs fs >= BILINEAR_FACTOR × the band's upper frequency
BILINEAR_FACTOR = 12.5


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
        from ..plausibility import warn_outside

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


__all__ = ["BILINEAR_FACTOR", "PAD_TIME_CONSTANTS", "ShortRecordWarning", "WEIGHTINGS",
           "Weighting", "bilinear_error", "get_weighting", "weight", "weighting"]
