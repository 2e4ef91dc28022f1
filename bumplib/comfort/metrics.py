"""ISO 2631-1 §6 metrics of an unweighted acceleration: a_w, running r.m.s., MTVV, VDV,
crest factor, the vibration total value of several axes, and jerk.

Each metric weights the signal itself (``weighting=None``: by the axis its name tells,
Wk for vertical; ``weighting=False``: evaluate as given), so nobody weights twice.
"""
from __future__ import annotations

import math
from typing import Mapping

import numpy as np
import pandas as pd
import scipy.signal as sg

from .filters import _weighted
from .signals import SamplingError, _label, _per_column, _values, axis_of, sample_rate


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


__all__ = ["AXIS_FACTORS", "crest_factor", "jerk", "mtvv", "rms", "running_rms", "total_value",
           "vdv"]
