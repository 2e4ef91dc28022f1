"""The equivalent quarter car that :mod:`bumplib.identify` fits, and its response over a bump.

A body of ride frequency f and damping ratio ζ on a wheel of typical proportions
(:data:`MASS_RATIO`, :data:`TYRE_RATIO`), rolled over the bump the user describes::

      body    ■  m_s       x_s   k_r = m_s (2π f)²: the suspension and the tyre in series
              ╪  k_s, c          c = 2 ζ sqrt(k_r m_s)
      wheel   ■  m_u       x_u   m_u = MASS_RATIO m_s
              │  k_t             k_t = TYRE_RATIO k_r
      road  ──┴── r(t)           the tyre centre's path over the bump: a ring of ``radius``
                                 rolled over it, averaged over the contact ``patch``

Per unit sprung mass (μ = m_u / m_s), with D(s) = (s² + c s + k_s)(μ s² + c s + k_s + k_t)
− (c s + k_s)², the transfer functions per unit road velocity r' are

      body acceleration   s k_t (c s + k_s) / D(s)                       :func:`body_response`
      dynamic tyre load   k_t (D(s) − k_t (s² + c s + k_s)) / (s D(s))   :func:`tyre_unloading`

each discretised by the bilinear transform on the caller's time grid.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import signal

from . import roads
from .constants import STANDARD_GRAVITY
from .roads import BUMP_SHAPES, bump_profile, described_bump

#: the fine time step of the model (s)
MODEL_DT = 1 / 200


def tyre_path(bump: roads.Profile, x: np.ndarray, radius: float, patch: float) -> np.ndarray:
    """Height of a tyre's centre path over ``bump`` on the uniform grid ``x`` (m): a ring of
    ``radius`` rolled over the profile (it meets an obstacle before its contact point does:
    the upper envelope of the circles), averaged over the contact ``patch``."""
    h = bump.height(x)
    dx = float(x[1] - x[0])
    K = int(radius / dx)
    if radius > 0 and K > 0:
        pad = np.concatenate([np.zeros(K), h, np.zeros(K)])
        env = h.copy()
        for k in range(-K, K + 1, max(1, K // 40)):
            u = k * dx
            np.maximum(env, pad[K + k: K + k + h.size] + math.sqrt(radius**2 - u * u) - radius,
                       out=env)
        h = env
    n = max(1, int(round(patch / dx)))
    return np.convolve(h, np.ones(n) / n, mode="same") if n > 1 else h


_PATHS: dict = {}


def _input_rate(bump: roads.Profile, v: float, t: np.ndarray, patch: float,
                radius: float) -> np.ndarray:
    """r'(t) of the bump under a tyre whose centre is above the bump's start at t = 0."""
    lo, hi = bump.extent
    key = (id(bump), lo, hi, patch, radius)
    if key not in _PATHS:                 # the path depends on the bump, not on the speed
        if len(_PATHS) > 32:
            _PATHS.clear()
        xg = np.arange(lo - radius - patch - 0.1, hi + radius + patch + 0.1, 0.002)
        _PATHS[key] = (xg, tyre_path(bump, xg, radius, patch), bump)
    xg, path, _ = _PATHS[key]
    r = np.interp(lo + v * t, xg, path, left=0.0, right=0.0)
    return np.gradient(r, t)


#: the wheel of the equivalent quarter car (assumed, typical of passenger cars [Gillespie
#: 1992, Ch. 5]): unsprung / sprung mass and tyre / ride stiffness
MASS_RATIO = 0.12
TYRE_RATIO = 10.0


def _quarter_car(f_hz: float, zeta: float):
    """Suspension stiffness, damping and tyre stiffness per unit sprung mass, and the
    characteristic polynomial D(s) of the quarter car of :func:`quarter_car_poles`."""
    wr2 = (2 * math.pi * f_hz) ** 2
    kt = TYRE_RATIO * wr2                          # per unit sprung mass
    ks = wr2 * kt / (kt - wr2)
    c = 2 * zeta * math.sqrt(wr2)
    mu = MASS_RATIO
    # D(s) = (s² + c s + ks)(mu s² + c s + ks + kt) − (c s + ks)²
    den = np.polysub(np.polymul([1.0, c, ks], [mu, c, ks + kt]), np.polymul([c, ks], [c, ks]))
    return ks, c, kt, den


def quarter_car_poles(f_hz: float, zeta: float):
    """The quarter car of ride frequency ``f_hz`` = sqrt(k_r / m_s) / 2π (k_r: suspension and
    tyre in series) and damping ratio ``zeta`` = c / (2 sqrt(k_r m_s)), with the wheel of
    :data:`MASS_RATIO`, :data:`TYRE_RATIO`: (numerator, denominator) of the body
    acceleration per unit road velocity, per unit sprung mass, in powers of s."""
    ks, c, kt, den = _quarter_car(f_hz, zeta)
    num = kt * np.polymul([1.0, 0.0], [c, ks])     # s · kt (c s + ks)
    return num, den


def body_mode(f_hz: float, zeta: float) -> tuple[float, float]:
    """Natural frequency (Hz) and damping ratio of the body mode of that quarter car."""
    _, den = quarter_car_poles(f_hz, zeta)
    lam = np.roots(den)
    lam = lam[np.argmin(np.abs(lam))]                 # the slower (body) pair
    return float(abs(lam) / (2 * math.pi)), float(-lam.real / abs(lam))


def _over_bump(num, den, t, v, bump, patch, radius):
    """The response of num/den (per unit road velocity) to the bump under the tyre."""
    fs = 1.0 / float(t[1] - t[0])
    z, p, k = signal.bilinear_zpk(np.roots(num), np.roots(den), num[0] / den[0], fs=fs)
    return signal.sosfilt(signal.zpk2sos(z, p, k), _input_rate(bump, v, t, patch, radius))


def body_response(t: np.ndarray, f_hz: float, zeta: float, v: float, bump: roads.Profile,
                  patch: float = 0.15, radius: float = 0.3) -> np.ndarray:
    """Body acceleration (m/s²) of the quarter car (ride frequency f, damping ratio ζ, see
    :func:`quarter_car_poles`) whose tyre reaches the bump at t = 0 at speed v (m/s);
    ``t`` a uniform grid starting before 0; the tyre a ring of ``radius`` with a contact
    ``patch`` (m)."""
    return _over_bump(*quarter_car_poles(f_hz, zeta), t, v, bump, patch, radius)


#: the tyre unloading (see :func:`tyre_unloading`) from which identify says a wheel may have
#: left the road.  Below 1 (where the model's tyre just leaves the road) because the model's
#: wheel is a typical one, not the car's.  Chosen on a first version looking at seeds
#: 1000-1023, 2000-2023 and 3000-3023 together; measured (bumplib.validation, both
#: estimators): on those and 1000-1047, 33 of the 96 synthetic drives had a tyre leave the
#: road and every one of them was warned, as were 11 of the 63 others; on 1024-1047, not looked
#: at when choosing, 10 of 10 and 4 of 14.  A threshold of 1 would have missed 2-4 of the 33.
LIFT_OFF_UNLOADING = 0.8


def tyre_unloading(f_hz: float, zeta: float, v: float, bump: roads.Profile,
                   patch: float = 0.15, radius: float = 0.3) -> float:
    """The largest drop of the tyre's load below its static value, as a share of the static
    load, of the quarter car of :func:`quarter_car_poles` crossing ``bump`` at ``v`` (m/s):
    1 means the tyre just leaves the road, and beyond it the linear model is not the car.

    The dynamic tyre load per unit sprung mass is k_t (r − x_u), whose transfer function per
    unit road velocity is k_t (D(s) − k_t (s² + c s + k_s)) / (s D(s)); the static load per
    unit sprung mass is g (1 + m_u / m_s)."""
    ks, c, kt, den = _quarter_car(f_hz, zeta)
    top = kt * np.polysub(den, kt * np.array([1.0, c, ks]))
    num, _ = np.polydiv(top, [1.0, 0.0])          # D(0) = k_s k_t: s divides the numerator
    t = np.arange(-1.0, 3.0 + 3.0 / f_hz, MODEL_DT)
    load = _over_bump(num, den, t, v, bump, patch, radius)
    return float(-load.min() / (STANDARD_GRAVITY * (1 + MASS_RATIO)))


# the bump the user describes (bumplib.roads) stays importable from here
__all__ = ["BUMP_SHAPES", "LIFT_OFF_UNLOADING", "MASS_RATIO", "MODEL_DT", "TYRE_RATIO",
           "body_mode", "body_response", "bump_profile", "described_bump", "quarter_car_poles",
           "tyre_path", "tyre_unloading"]
