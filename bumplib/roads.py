"""Road and bump profiles in space (x in metres), and per-wheel time inputs.

A :class:`Profile` is a sum of components: bump shapes placed at positions along the road,
and optionally ISO 8608 roughness.  Every component knows its height, slope, antiderivative
(for tyre enveloping), breakpoints (where the slope changes) and steps (where the height
jumps).  :func:`wheel_inputs` turns profiles per track into piecewise-linear knots in time,
one column per tyre contact, with every breakpoint on a knot and every step as a repeated
time, which is exactly what :func:`bumplib.simulate` integrates without error.

Units: metres and seconds throughout; use :func:`kmh` to convert a speed in km/h.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
import pandas as pd

from .constants import STANDARD_GRAVITY

#: speeds above this (m/s) are refused as probably given in km/h
MAX_PLAUSIBLE_SPEED = 70.0


def kmh(speed_kmh: float) -> float:
    """Convert km/h to m/s (``bl.kmh(30)`` -> 8.333 m/s)."""
    return np.asarray(speed_kmh, float) / 3.6 if np.ndim(speed_kmh) else float(speed_kmh) / 3.6


def check_speed(speed) -> float:
    v = float(speed)
    if not math.isfinite(v) or v <= 0:
        raise ValueError(f"speed must be a positive number in m/s, got {speed!r}")
    if v > MAX_PLAUSIBLE_SPEED:
        raise ValueError(f"speed {v:g} m/s ({v * 3.6:.0f} km/h) is implausible for a road "
                         f"vehicle; if you meant {v:g} km/h, pass bl.kmh({v:g}) "
                         f"= {v / 3.6:.3f} m/s")
    return v


def _positive(name, value):
    v = float(value)
    if not math.isfinite(v) or v <= 0:
        raise ValueError(f"{name} must be a positive length in metres, got {value!r}")
    return v


# --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Shape:
    """One bump on its local coordinate u ∈ [0, length]; zero outside.

    ``h(u)``, ``dh(u)`` and ``H(u)`` (antiderivative, H(0) = 0) act on arrays inside
    [0, length]; ``kinks`` are interior/end points where the slope changes; ``jumps``
    maps u to (left value, right value) at steps.
    """

    name: str
    length: float
    height: float
    h: Callable
    dh: Callable
    H: Callable
    kinks: tuple = ()
    jumps: dict = field(default_factory=dict)
    piecewise_linear: bool = False
    #: (a0, a_sin, a_cos, wavenumber) when h(u) = a0 + a_sin sin(k u) + a_cos cos(k u) on
    #: (0, length): lets batched roads evaluate the bump with few trigonometric calls
    harmonic: tuple | None = None

    def at(self, x0: float) -> "Profile":
        """This shape placed with its start at road position ``x0`` (m)."""
        return Profile([Placed(self, float(x0))])


@dataclass(frozen=True)
class Placed:
    shape: Shape
    x0: float

    def __post_init__(self):
        if not math.isfinite(self.x0):          # a NaN position would hide the bump
            raise ValueError(f"bump position x0 must be a finite road position in m, got "
                             f"{self.x0!r}")

    @property
    def x1(self):
        return self.x0 + self.shape.length

    def height(self, x, side="right"):
        x = np.asarray(x, float)
        u = x - self.x0
        L = self.shape.length
        inside = (u > 0) & (u < L)
        out = np.zeros_like(x)
        if inside.any():
            out[inside] = self.shape.h(u[inside])
        # values exactly at the ends and at jumps follow the requested one-sided limit
        for uj, (left, right) in self.shape.jumps.items():
            at = np.isclose(u, uj, rtol=0, atol=1e-12)
            out[at] = left if side == "left" else right
        for ue in (0.0, L):
            at = np.isclose(u, ue, rtol=0, atol=1e-12)
            if ue in self.shape.jumps or not at.any():
                continue
            out[at] = float(self.shape.h(np.array([ue]))[0])
        return out

    def slope(self, x):
        x = np.asarray(x, float)
        u = x - self.x0
        inside = (u >= 0) & (u < self.shape.length)
        out = np.zeros_like(x)
        if inside.any():
            out[inside] = self.shape.dh(u[inside])
        return out

    def integral(self, x):
        x = np.asarray(x, float)
        u = np.clip(x - self.x0, 0.0, self.shape.length)
        return self.shape.H(u)

    def breakpoints(self):
        return [self.x0 + k for k in self.shape.kinks]

    def steps(self):
        return [self.x0 + u for u in self.shape.jumps]

    def shifted(self, dx):
        return Placed(self.shape, self.x0 + dx)


class Profile:
    """A road profile: the sum of placed bumps (and roughness), a function of x in metres."""

    def __init__(self, components: Sequence = (), allow_overlap: bool = False):
        self.components = list(components)
        bumps = sorted((c for c in self.components if isinstance(c, Placed)),
                       key=lambda c: c.x0)
        if not allow_overlap:
            for a, b in zip(bumps, bumps[1:]):
                if b.x0 < a.x1 - 1e-12:
                    raise ValueError(
                        f"bumps overlap: {a.shape.name} at {a.x0:g}..{a.x1:g} m and "
                        f"{b.shape.name} at {b.x0:g}..{b.x1:g} m; space them further apart "
                        "or pass allow_overlap=True if superposition is meant")
        self.allow_overlap = allow_overlap

    def __add__(self, other: "Profile") -> "Profile":
        return Profile(self.components + other.components,
                       self.allow_overlap or other.allow_overlap)

    def shifted(self, dx: float) -> "Profile":
        return Profile([c.shifted(dx) for c in self.components], self.allow_overlap)

    def height(self, x, side: str = "right"):
        """Height (m) at road position(s) x (m); at a step, the ``side`` limit."""
        x = np.asarray(x, float)
        return sum((c.height(x, side) for c in self.components), np.zeros_like(x))

    def slope(self, x):
        x = np.asarray(x, float)
        return sum((c.slope(x) for c in self.components), np.zeros_like(x))

    def integral(self, x):
        """∫_{-∞}^{x} h dx (m²), used for tyre enveloping."""
        x = np.asarray(x, float)
        return sum((c.integral(x) for c in self.components), np.zeros_like(x))

    def enveloped(self, x, patch_length: float):
        """Mean height over a contact patch of ``patch_length`` centred on x (smooths steps)."""
        lp = _positive("patch_length", patch_length)
        x = np.asarray(x, float)
        return (self.integral(x + lp / 2) - self.integral(x - lp / 2)) / lp

    def breakpoints(self) -> np.ndarray:
        return np.unique([b for c in self.components for b in c.breakpoints()])

    def steps(self) -> np.ndarray:
        return np.unique([s for c in self.components for s in c.steps()])

    @property
    def piecewise_linear(self) -> bool:
        return all(getattr(getattr(c, "shape", None), "piecewise_linear", False)
                   for c in self.components)

    @property
    def extent(self) -> tuple[float, float]:
        bps = self.breakpoints()
        return (float(bps.min()), float(bps.max())) if bps.size else (0.0, 0.0)

    def __repr__(self):
        names = ", ".join(f"{c.shape.name}@{c.x0:g} m" if isinstance(c, Placed)
                          else type(c).__name__ for c in self.components)
        return f"Profile({names})"


def sequence(shape: Shape, positions: Sequence[float], allow_overlap=False) -> Profile:
    """The same bump placed with its start at each of ``positions`` (m)."""
    return Profile([Placed(shape, float(x)) for x in positions], allow_overlap)


def flat() -> Profile:
    return Profile([])


# --------------------------------------------------------------------------------------------
# bump shapes; each returns a Profile with the bump starting at x0 (default 0)

def half_sine(height: float, length: float, x0: float = 0.0) -> Profile:
    """h = H sin(π u / L) for 0 ≤ u ≤ L (Viet Dung 2025 Eq. (9); slope jumps at the ends)."""
    Hh, L = _positive("height", height), _positive("length", length)
    k = math.pi / L
    s = Shape("half-sine", L, Hh, lambda u: Hh * np.sin(k * u), lambda u: Hh * k * np.cos(k * u),
              lambda u: Hh / k * (1 - np.cos(k * u)), kinks=(0.0, L),
              harmonic=(0.0, Hh, 0.0, k))
    return s.at(x0)


def haversine(height: float, length: float, x0: float = 0.0) -> Profile:
    """1 − cos bump: h = H/2 (1 − cos(2π u / L)); smooth at both ends."""
    Hh, L = _positive("height", height), _positive("length", length)
    k = 2 * math.pi / L
    s = Shape("1-cos", L, Hh, lambda u: Hh / 2 * (1 - np.cos(k * u)),
              lambda u: Hh / 2 * k * np.sin(k * u),
              lambda u: Hh / 2 * (u - np.sin(k * u) / k), kinks=(0.0, L),
              harmonic=(Hh / 2, 0.0, -Hh / 2, k))
    return s.at(x0)


one_minus_cos = haversine


def _piecewise_linear_shape(name, us, hs, jumps=None):
    """Shape through points (us, hs) joined linearly; ``jumps`` {u: (left, right)}."""
    us = np.asarray(us, float)
    hs = np.asarray(hs, float)
    slopes = np.diff(hs) / np.diff(us)
    # antiderivative at the points
    Hpts = np.concatenate([[0.0], np.cumsum(0.5 * (hs[1:] + hs[:-1]) * np.diff(us))])

    def seg(u):
        return np.clip(np.searchsorted(us, u, side="right") - 1, 0, len(us) - 2)

    def h(u):
        i = seg(u)
        return hs[i] + slopes[i] * (u - us[i])

    def dh(u):
        return slopes[seg(u)]

    def H(u):
        i = seg(u)
        du = u - us[i]
        return Hpts[i] + hs[i] * du + 0.5 * slopes[i] * du**2

    return Shape(name, float(us[-1]), float(hs.max()), h, dh, H,
                 kinks=tuple(float(u) for u in us), jumps=dict(jumps or {}),
                 piecewise_linear=True)


def trapezoid(height: float, ramp_length: float, plateau_length: float,
              ramp_down_length: float | None = None, initial_step: float = 0.0,
              final_step: float | None = None, x0: float = 0.0) -> Profile:
    """Trapezoidal hump: optional step up, linear ramp, plateau, ramp down, optional step.

    ``initial_step`` is the height of the vertical face at the start (Viet Dung 2025 Eq. (7)
    prints a 0.02 m step before the ramp); ``final_step`` defaults to the same at the end.
    """
    Hh = _positive("height", height)
    a = _positive("ramp_length", ramp_length)
    b = float(plateau_length)
    if b < 0:
        raise ValueError(f"plateau_length must be >= 0 m, got {plateau_length!r}")
    c = a if ramp_down_length is None else _positive("ramp_down_length", ramp_down_length)
    s0 = float(initial_step)
    s1 = s0 if final_step is None else float(final_step)
    if not (0 <= s0 < Hh and 0 <= s1 < Hh):
        raise ValueError(f"steps must lie in [0, height) = [0, {Hh:g}) m; got {s0:g}, {s1:g}")
    us = [0.0, a, a + b, a + b + c]
    hs = [s0, Hh, Hh, s1]
    if b == 0:
        us, hs = [0.0, a, a + c], [s0, Hh, s1]
    jumps = {}
    if s0 > 0:
        jumps[0.0] = (0.0, s0)
    if s1 > 0:
        jumps[us[-1]] = (s1, 0.0)
    return _piecewise_linear_shape("trapezoid", us, hs, jumps).at(x0)


def rectangle(height: float, length: float, x0: float = 0.0) -> Profile:
    """Rectangular bump: step up by ``height`` at u = 0, step down at u = length."""
    Hh, L = _positive("height", height), _positive("length", length)
    return _piecewise_linear_shape("rectangle", [0.0, L], [Hh, Hh],
                                   {0.0: (0.0, Hh), L: (Hh, 0.0)}).at(x0)


def step(height: float, x0: float = 0.0, length: float = 1e6) -> Profile:
    """A kerb-like step up by ``height`` at x0 that stays up (for ``length`` m)."""
    Hh = _positive("height", height)
    L = _positive("length", length)
    return _piecewise_linear_shape("step", [0.0, L], [Hh, Hh], {0.0: (0.0, Hh)}).at(x0)


def ramp(height: float, ramp_length: float, x0: float = 0.0, length: float = 1e6) -> Profile:
    """A linear ramp up to ``height`` over ``ramp_length`` that stays up."""
    Hh, a = _positive("height", height), _positive("ramp_length", ramp_length)
    return _piecewise_linear_shape("ramp", [0.0, a, a + length], [0.0, Hh, Hh]).at(x0)


def circular_arc(height: float, length: float, x0: float = 0.0) -> Profile:
    """Circular-arc hump of chord ``length`` and ``height``; radius R = (L²/4 + H²)/(2H)."""
    Hh, L = _positive("height", height), _positive("length", length)
    if Hh > L / 2:
        raise ValueError(f"a circular arc of chord {L:g} m cannot be {Hh:g} m high (max L/2)")
    R = (L**2 / 4 + Hh**2) / (2 * Hh)
    c = L / 2

    def h(u):
        return Hh - R + np.sqrt(np.maximum(R**2 - (u - c) ** 2, 0.0))

    def dh(u):
        w = u - c
        return -w / np.sqrt(np.maximum(R**2 - w**2, 1e-300))

    def F(w):  # ∫ sqrt(R² - w²) dw
        w = np.clip(w, -R, R)
        return 0.5 * (w * np.sqrt(R**2 - w**2) + R**2 * np.arcsin(w / R))

    def H(u):
        return (Hh - R) * u + F(u - c) - F(-c)

    return Shape("circular arc", L, Hh, h, dh, H, kinks=(0.0, L)).at(x0)


def arc_radius(height: float, length: float) -> float:
    """Radius of the circular arc through the chord ends and the crest."""
    return (length**2 / 4 + height**2) / (2 * height)


def flat_top(height: float, ramp_length: float, plateau_length: float,
             x0: float = 0.0) -> Profile:
    """Flat-top (table) hump with smooth half-cosine ramps and a plateau."""
    Hh = _positive("height", height)
    a = _positive("ramp_length", ramp_length)
    b = float(plateau_length)
    if b < 0:
        raise ValueError("plateau_length must be >= 0 m")
    L = 2 * a + b
    k = math.pi / a

    def h(u):
        up = Hh / 2 * (1 - np.cos(k * u))
        down = Hh / 2 * (1 - np.cos(k * (L - u)))
        return np.where(u < a, up, np.where(u <= a + b, Hh, down))

    def dh(u):
        up = Hh / 2 * k * np.sin(k * u)
        down = -Hh / 2 * k * np.sin(k * (L - u))
        return np.where(u < a, up, np.where(u <= a + b, 0.0, down))

    def H(u):
        ramp_int = lambda s: Hh / 2 * (s - np.sin(k * s) / k)  # noqa: E731
        A = ramp_int(a)
        return np.where(u < a, ramp_int(u),
                        np.where(u <= a + b, A + Hh * (u - a),
                                 A + Hh * b + A - ramp_int(L - u)))

    return Shape("flat-top", L, Hh, h, dh, H, kinks=(0.0, a, a + b, L)).at(x0)


# --------------------------------------------------------------------------------------------
# a bump as a user describes it: shape, height, length (as in a sidecar's "bump")

#: the shapes a bump can be described by (:func:`bump_profile`)
BUMP_SHAPES = ("1-cos", "half-sine", "trapezoid", "rectangle", "circular arc")


def bump_profile(shape: str, height: float, length: float, x0: float = 0.0,
                 ramp: float | None = None, plateau: float | None = None) -> Profile:
    """The bump the user describes as a :class:`Profile` starting at ``x0``
    (m): ``shape`` one of :data:`BUMP_SHAPES`, ``height`` and ``length`` in m (a trapezoid's
    ramps ``ramp`` m each, default a quarter of the length, and its top ``plateau`` m,
    default what the ramps leave of the length)."""
    if shape == "1-cos":
        return haversine(height, length, x0=x0)
    if shape == "half-sine":
        return half_sine(height, length, x0=x0)
    if shape == "rectangle":
        return rectangle(height, length, x0=x0)
    if shape == "circular arc":
        return circular_arc(height, length, x0=x0)
    if shape == "trapezoid":
        ramp = length / 4 if ramp is None else ramp
        plateau = length - 2 * ramp if plateau is None else plateau
        return trapezoid(height, ramp, plateau, x0=x0)
    raise ValueError(f"unknown bump shape {shape!r}; use one of {BUMP_SHAPES}")


def described_bump(spec: dict, x0: float = 0.0) -> Profile:
    """:func:`bump_profile` of a bump described as in a sidecar or a synthetic scenario:
    ``{"shape", "height_m", "length_m"}`` and, for a trapezoid, ``"ramp_m"`` and
    ``"plateau_m"`` if known (m)."""
    return bump_profile(spec["shape"], spec["height_m"], spec["length_m"], x0=x0,
                        ramp=spec.get("ramp_m"), plateau=spec.get("plateau_m"))


# --------------------------------------------------------------------------------------------
# ISO 8608 roughness

#: ISO 8608 Tab. 1: geometric mean of Gd(n0) (m³) per class, n0 = 0.1 cycles/m
ISO8608_GD0 = {"A": 16e-6, "B": 64e-6, "C": 256e-6, "D": 1024e-6, "E": 4096e-6,
               "F": 16384e-6, "G": 65536e-6, "H": 262144e-6}
ISO8608_N0 = 0.1


@dataclass(frozen=True)
class Roughness:
    """Sum of sinusoids ``Σ a_i cos(2π n_i x + φ_i)`` over x ∈ [x_start, x_end]."""

    n: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    x_start: float
    x_end: float

    def __post_init__(self):
        # read-only copies: a road cached by content must not change underneath (issue 17)
        for key in ("n", "amplitude", "phase"):
            a = np.array(getattr(self, key), dtype=float)
            if not np.all(np.isfinite(a)):
                raise ValueError(f"roughness {key} contains NaN or inf")
            a.flags.writeable = False
            object.__setattr__(self, key, a)
        if not (math.isfinite(self.x_start) and math.isfinite(self.x_end)):
            raise ValueError("roughness x_start and x_end must be finite positions in m")

    def _mask(self, x):
        return (x >= self.x_start) & (x <= self.x_end)

    def height(self, x, side="right"):
        x = np.asarray(x, float)
        out = np.zeros_like(x)
        m = self._mask(x)
        if m.any():
            arg = 2 * np.pi * np.outer(x[m], self.n) + self.phase
            out[m] = np.cos(arg) @ self.amplitude
        return out

    def slope(self, x):
        x = np.asarray(x, float)
        out = np.zeros_like(x)
        m = self._mask(x)
        if m.any():
            arg = 2 * np.pi * np.outer(x[m], self.n) + self.phase
            out[m] = -np.sin(arg) @ (self.amplitude * 2 * np.pi * self.n)
        return out

    def integral(self, x):
        x = np.clip(np.asarray(x, float), self.x_start, self.x_end)
        k = 2 * np.pi * self.n
        return (np.sin(np.outer(x, k) + self.phase) - np.sin(self.x_start * k + self.phase)) \
            @ (self.amplitude / k)

    def breakpoints(self):
        return []

    def steps(self):
        return []

    def shifted(self, dx):
        return Roughness(self.n, self.amplitude, self.phase - 2 * np.pi * self.n * dx,
                         self.x_start + dx, self.x_end + dx)


def iso8608_psd(n, road_class: str = "A", waviness: float = 2.0):
    """Target displacement PSD Gd(n) = Gd(n0) (n/n0)^-w in m³ (n in cycles/m)."""
    gd0 = _road_class(road_class)
    return gd0 * (np.asarray(n, float) / ISO8608_N0) ** (-waviness)


def _road_class(road_class):
    key = str(road_class).upper()
    if key not in ISO8608_GD0:
        raise ValueError(f"unknown ISO 8608 class {road_class!r}; use one of "
                         f"{sorted(ISO8608_GD0)}")
    return ISO8608_GD0[key]


def iso8608(road_class: str = "A", length: float = 100.0, seed: int = 0,
            x_start: float = 0.0, n_min: float = 0.011, n_max: float = 2.83,
            n_terms: int = 400, waviness: float = 2.0) -> Profile:
    """Random road of an ISO 8608 class as a sum of sinusoids with seeded random phases.

    Spatial frequencies n_i are spaced evenly in [n_min, n_max] (cycles/m); amplitudes
    ``a_i = sqrt(2 Gd(n_i) Δn)`` so the one-sided PSD equals ``Gd(n)``.
    """
    _positive("length", length)
    _road_class(road_class)
    rng = np.random.default_rng(seed)
    dn = (n_max - n_min) / n_terms
    n = n_min + dn * (np.arange(n_terms) + 0.5)
    amp = np.sqrt(2 * iso8608_psd(n, road_class, waviness) * dn)
    phase = rng.uniform(0, 2 * np.pi, n_terms)
    return Profile([Roughness(n, amp, phase, float(x_start), float(x_start + length))],
                   allow_overlap=True)


# --------------------------------------------------------------------------------------------
# per-wheel time inputs

def wheel_tracks(model, left=None, right=None, profile=None):
    """``[(input, distance behind the front axle (m), side, Profile), ...]`` per model input.

    Inputs on the ``left``/``right`` track read that profile, inputs without a side read
    ``profile`` (or ``left``); a missing profile is a flat road.
    """
    positions = getattr(model, "input_positions", None) or {}
    out = []
    for name in list(getattr(model, "inputs", positions.keys())):
        a, side = positions.get(name, (0.0, None))
        prof = {"left": left, "right": right}.get(side, profile if profile is not None
                                                  else left)
        out.append((name, float(a), side, prof if prof is not None else flat()))
    return out


def check_geometry(x_start, lead_time, t_end=None):
    """Refuse a non-finite start position (m), lead time or duration (s) of a drive."""
    for name, v in (("x_start", x_start), ("lead_time", lead_time), ("t_end", t_end)):
        if v is not None and not math.isfinite(float(v)):
            raise ValueError(f"{name} must be a finite number (m or s), got {v!r}")


def wheel_inputs(model, left: Profile | None = None, right: Profile | None = None, *,
                 speed: float, t_end: float | None = None, dt: float = 1e-3,
                 profile: Profile | None = None, patch_length: float | None = None,
                 x_start: float = 0.0, lead_time: float = 0.0) -> pd.DataFrame:
    """Road displacement under every tyre as piecewise-linear knots in time.

    The front axle is at road position ``x_start`` at t = ``lead_time``, so the contact of
    input i (a distance a_i behind the front axle, from
    ``model.input_positions``) is at ``s_i(t) = x_start + V (t − lead_time) − a_i``.
    Rear wheels therefore meet a bump ``a_i / V`` later.  Inputs on the ``left`` or
    ``right`` track read that profile; inputs without a side read ``profile`` (or ``left``).

    Smooth shapes are sampled every ``dt`` (the simulator interpolates linearly between
    knots, an O(dt²) approximation); piecewise-linear shapes are exact: every breakpoint is
    a knot and every step a repeated time (left then right limit).  ``patch_length`` (m)
    replaces each profile by its mean over a contact patch of that length (tyre enveloping),
    which turns steps into ramps.

    Returns a DataFrame indexed by time (s) with one column per model input (m), with
    ``attrs["speed"]`` in m/s.
    """
    V = check_speed(speed)
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError(f"dt must be a positive time step in s, got {dt!r}")
    check_geometry(x_start, lead_time, t_end)
    tracks = {name: (a, prof) for name, a, side, prof in wheel_tracks(model, left, right,
                                                                       profile)}
    if t_end is None:
        last = max((p.extent[1] + a for a, p in tracks.values()), default=0.0)
        t_end = lead_time + max(last - x_start, 0.0) / V + 3.0
    n = int(round(t_end / dt))
    grid = np.arange(n + 1) * dt
    # knot times: the grid (for smooth shapes), plus every breakpoint and step of any wheel
    extra, step_times = [], []
    for a, prof in tracks.values():
        def to_t(x):
            return lead_time + (np.asarray(x, float) + a - x_start) / V
        if patch_length:
            bp = prof.breakpoints()
            extra.extend(to_t(np.concatenate([bp - patch_length / 2, bp + patch_length / 2])))
        else:
            extra.extend(to_t(prof.breakpoints()))
            step_times.extend(to_t(prof.steps()))
    extra = np.asarray(extra)
    extra = extra[(extra > 0) & (extra < t_end)]
    # merge times within 1e-9 s of a grid point onto it
    snapped = np.where(np.abs(extra / dt - np.round(extra / dt)) < 1e-9 / dt,
                       np.round(extra / dt) * dt, extra)
    st = np.asarray(step_times)
    st = st[(st >= 0) & (st <= t_end)]
    st = np.unique(np.where(np.abs(st / dt - np.round(st / dt)) < 1e-9 / dt,
                            np.round(st / dt) * dt, st))
    times = np.unique(np.concatenate([grid, snapped, st]))
    # a step time appears twice: first row carries the left limit, second the right
    t_all = np.sort(np.concatenate([times, st]))
    first_of_pair = np.zeros(t_all.size, bool)
    if st.size:
        idx = np.searchsorted(t_all, st, side="left")
        first_of_pair[idx] = True
    data = {}
    for name, (a, prof) in tracks.items():
        s = x_start + V * (t_all - lead_time) - a
        if patch_length:
            data[name] = prof.enveloped(s, patch_length)
        else:
            right_vals = prof.height(s, side="right")
            left_vals = prof.height(s, side="left")
            data[name] = np.where(first_of_pair, left_vals, right_vals)
    knots = pd.DataFrame(data, index=pd.Index(t_all, name="t"))
    knots.attrs["speed"] = V
    return knots


# --------------------------------------------------------------------------------------------
# speed over a bump (energy balance)

def speed_at_top(v0: float, height: float, g: float = STANDARD_GRAVITY) -> float:
    """Speed on top of a rise (m/s) when kinetic energy turns into potential energy:
    ``v_top = sqrt(v0² − 2 g h)`` (Viet Dung 2025 Eqs (13)-(14)).

    ``v0`` in m/s, ``height`` in m.  Rotational energy of the wheels and the suspension are
    ignored, as in the paper.
    """
    v0, h = float(v0), float(height)
    if v0 <= 0 or h < 0:
        raise ValueError(f"need v0 > 0 m/s and height >= 0 m, got v0={v0}, height={h}")
    disc = v0**2 - 2 * g * h
    if disc < 0:
        raise ValueError(f"a vehicle at {v0:g} m/s cannot climb {h:g} m "
                         f"(needs v0 >= {math.sqrt(2 * g * h):.3f} m/s)")
    return math.sqrt(disc)


def speed_loss(v0: float, height: float, g: float = STANDARD_GRAVITY) -> float:
    """Δv = v0 − sqrt(v0² − 2 g h) (m/s), Viet Dung 2025 Eq. (15): see :func:`speed_at_top`.
    """
    return float(v0) - speed_at_top(v0, height, g)


__all__ = ["BUMP_SHAPES", "MAX_PLAUSIBLE_SPEED", "Placed", "Profile", "Roughness", "Shape",
           "arc_radius", "bump_profile", "check_geometry", "check_speed", "circular_arc",
           "described_bump", "flat", "flat_top", "half_sine",
           "haversine", "iso8608", "iso8608_psd", "kmh", "one_minus_cos", "ramp", "rectangle",
           "sequence", "speed_at_top", "speed_loss", "step", "trapezoid", "wheel_inputs",
           "wheel_tracks"]
