"""Plausibility checks at the edges: parameter sets and the models built from them.

What a road vehicle cannot be raises :class:`ParameterError` (a singular stiffness matrix:
no static equilibrium under gravity; a tyre without stiffness).  What is unusual but may be
deliberate (a lab rig, the literal reading of a misprinted table) gives a
:class:`PlausibilityWarning` that names the value and the likely unit mistake.

The ranges are generous on purpose: they catch unit mistakes (a factor of 1000, which moves
a natural frequency by a factor of about 32), not unusual designs.

=========  ======================  ============================================================
kind       warn outside            unit mistake it catches
=========  ======================  ============================================================
mass       0.1 kg … 100 t          grams (× 1000) or tonnes (÷ 1000) instead of kg
inertia    0.01 … 10⁶ kg m²        g m², kg cm² or kg mm² instead of kg m²
stiffness  100 … 10⁸ N/m (if > 0)  N/mm or kN/m instead of N/m (a car spring becomes ~20)
damping    up to 10⁵ N s/m         kN s/m read as N s/m (× 1000)
length     |x| up to 30 m          mm or cm instead of m
=========  ======================  ============================================================

Natural frequencies of a built linear model: 0.3 … 100 Hz (:data:`FREQUENCY_RANGE_HZ`).
Road-vehicle body modes lie at 0.7–2 Hz (the softest shipped case, the seat printed by
Viet Dung 2025, at 0.54 Hz), wheel hop at 8–20 Hz, seats and occupant models up to ~30 Hz
(the Muksian–Nash passenger of the Skoda paper: 26 Hz), a near-rigid tyre variant up to
~70 Hz (notebook 05: k_t = 10⁷ N/m gives 65 Hz); ISO 2631-1 weights vibration up to 80 Hz.
Below 0.3 Hz or above 100 Hz is a unit or geometry mistake in practice: masses in g and
stiffnesses in N/mm give a quarter car's body mode at 0.035 Hz, lengths in mm a full car's
pitch and roll modes at 1–2 kHz.
"""
from __future__ import annotations

import math
import os
import sys
import warnings

import numpy as np

_PACKAGE = os.path.dirname(os.path.abspath(__file__)) + os.sep


class ParameterError(ValueError):
    """A parameter set that does not fit a model (missing, unknown or implausible values)."""


class PlausibilityWarning(UserWarning):
    """A value or a natural frequency outside the generous range of road vehicles."""


#: kind -> (low, high, unit, hint below, hint above); None: no bound
RANGES = {
    "mass": (0.1, 1e5, "kg", "given in t instead of kg?", "given in g instead of kg?"),
    "inertia": (0.01, 1e6, "kg m²", "given in t m² instead of kg m²?",
                "given in g m², kg cm² or kg mm² instead of kg m²?"),
    "stiffness": (100.0, 1e8, "N/m", "given in N/mm or kN/m instead of N/m?",
                  "given in N/mm × 1000 or with lengths in mm?"),
    "damping": (None, 1e5, "N s/m", None,
                "given in N s/mm, or kN s/m read as N s/m (× 1000)?"),
    "length": (None, 30.0, "m", None, "given in mm or cm instead of m?"),
}

KIND_NAMES = {"mass": "mass", "inertia": "moment of inertia", "stiffness": "stiffness",
              "damping": "damping coefficient", "length": "length"}

#: natural frequencies of a built linear model outside this range give a warning (Hz)
FREQUENCY_RANGE_HZ = (0.3, 100.0)

#: a generalised stiffness eigenvalue below this fraction of the largest is zero
SINGULAR_RTOL = 1e-10


def _fmt(v: float) -> str:
    return f"{v:.4g}"


def value_warnings(names, kinds, values, where: str = "") -> list[str]:
    """Messages for the values outside :data:`RANGES` (one per parameter and side).

    ``values``: array (P,) of one parameter set, or (S, P) of S sets (a sweep); a message
    then says in how many sets and gives the most extreme value.
    """
    vals = np.atleast_2d(np.asarray(values, float))
    S = vals.shape[0]
    out = []
    for i, name in enumerate(names):
        kind = kinds.get(name)
        if kind not in RANGES:
            continue
        lo, hi, unit, hint_lo, hint_hi = RANGES[kind]
        v = vals[:, i]
        mag = np.abs(v) if kind == "length" else v      # lengths may be signed offsets
        for side, bound, hint, bad in (
                ("below", lo, hint_lo, (mag > 0) & (mag < lo) if lo else None),
                ("above", hi, hint_hi, mag > hi if hi else None)):
            if bad is None or not bad.any():
                continue
            j = np.flatnonzero(bad)[np.argmax(mag[bad]) if side == "above"
                                    else np.argmin(mag[bad])]
            what = (f"= {_fmt(v[j])} {unit} is" if S == 1 else
                    f"is, in {int(bad.sum())} of {S} parameter sets (e.g. {_fmt(v[j])} {unit}),")
            limit = f"beyond ±{_fmt(bound)}" if kind == "length" else f"{side} {_fmt(bound)}"
            out.append(f"{where}parameter {name!r} {what} {limit} {unit}, outside the range "
                       f"of road vehicles for a {KIND_NAMES[kind]}: {hint}")
    return out


def warn_outside(message: str, category=None) -> None:
    """``warnings.warn`` attributed to the first caller outside bumplib (the user's line,
    however deep inside bumplib the check runs)."""
    frame, level = sys._getframe(0), 1
    while frame is not None and os.path.abspath(frame.f_code.co_filename).startswith(_PACKAGE):
        frame, level = frame.f_back, level + 1
    warnings.warn(message, category or PlausibilityWarning, stacklevel=level)


def warn_values(names, kinds, values, where: str = "") -> None:
    """:func:`value_warnings` as :class:`PlausibilityWarning` s."""
    for msg in value_warnings(names, kinds, values, where):
        warn_outside(msg)


def mass_scaled(M, K):
    """``Kt = L⁻¹ K L⁻ᵀ`` with ``M = L Lᵀ`` (same eigenvalues as K φ = ω² M φ)."""
    L = np.linalg.cholesky(M)
    Li = np.linalg.inv(L)
    return Li @ K @ np.swapaxes(Li, -1, -2), np.swapaxes(Li, -1, -2)


def mode_frequencies(M, K):
    """Undamped natural frequencies (Hz, ascending) and mode shapes φ (columns,
    M-normalised) of ``K φ = ω² M φ``, for one model or a stack.

    K need not be symmetric (a printed, non-Lagrangian variant): its symmetric part is
    used, so this is a plausibility measure there, not that model's modes.
    """
    Kt, LiT = mass_scaled(np.asarray(M, float), np.asarray(K, float))
    w2, v = np.linalg.eigh(0.5 * (Kt + np.swapaxes(Kt, -1, -2)))
    return np.sqrt(np.clip(w2, 0.0, None)) / (2 * math.pi), LiT @ v


def dominant(freqs, phi, M, j: int, coordinates, rtol: float = 1e-6) -> str:
    """The coordinate(s) that dominate mode j of one model, decided without depending on
    how a solver picks eigenvectors: modes within ``rtol`` of its frequency (a symmetric
    car's left and right wheel hop) count as one, each coordinate's share
    ``Σ φ_ik² M_ii`` over them is basis-independent, and every coordinate within 5 % of
    the largest share is named, in model order ("z_rl, z_rr")."""
    f = np.asarray(freqs)
    near = np.abs(f - f[j]) <= rtol * max(abs(f[j]), 1e-300)
    share = (np.asarray(phi)[:, near] ** 2).sum(axis=1) * np.diag(np.asarray(M))
    return ", ".join(c for c, w in zip(coordinates, share) if w >= 0.95 * share.max())


def singular_modes(M, K) -> list[int]:
    """Indices (in the ascending order of :func:`mode_frequencies`) of the modes without
    stiffness: ``K`` singular relative to its largest generalised eigenvalue."""
    Kt, _ = mass_scaled(np.asarray(M, float), np.asarray(K, float))
    s = np.linalg.svd(Kt, compute_uv=False)
    s_max = s.max() if s.size else 0.0
    return [i for i in range(s.size) if s[::-1][i] <= SINGULAR_RTOL * s_max] \
        if s_max > 0 else list(range(s.size))


def frequency_messages(freqs, names, where: str = "", hints: str = "") -> list[str]:
    """Messages for natural frequencies outside :data:`FREQUENCY_RANGE_HZ`; ``names``:
    the dominant coordinate(s) of each mode (:func:`dominant`)."""
    lo, hi = FREQUENCY_RANGE_HZ
    out = []
    for f, name in zip(freqs, names):
        if lo <= f <= hi:
            continue
        side, cause = (("below", "a mass in g instead of kg, a stiffness in N/mm instead of "
                        "N/m, or a lever arm that is zero, negative or misplaced")
                       if f < lo else
                       ("above", "a mass in t instead of kg, a stiffness × 1000, or lengths "
                        "in mm (which scale rotational stiffness by 10⁶)"))
        out.append(f"{where}natural frequency {f:.3g} Hz (mostly {name}) is {side} the "
                   f"{_fmt(lo)}–{_fmt(hi)} Hz of road vehicles: check for {cause}{hints}")
    return out


def check_model_frequencies(M, K, coordinates, where: str = "", hints: str = "") -> None:
    """One :class:`PlausibilityWarning` per natural frequency outside the range."""
    f, phi = mode_frequencies(M, K)
    lo, hi = FREQUENCY_RANGE_HZ
    names = [dominant(f, phi, M, j, coordinates) if not lo <= f[j] <= hi else ""
             for j in range(f.size)]
    for msg in frequency_messages(f, names, where, hints):
        warn_outside(msg)


def check_static_equilibrium(M, K, coordinates, name: str = "", hints: str = "") -> None:
    """Raise :class:`ParameterError` if K is singular (a mode without stiffness): under
    gravity such a model has no static equilibrium (it falls or rotates freely)."""
    zero = singular_modes(M, K)
    if not zero:
        return
    f, phi = mode_frequencies(M, K)
    f[zero] = 0.0                        # one cluster, whatever round-off left in them
    which = dominant(f, phi, M, zero[0], coordinates)
    raise ParameterError(
        f"{name + ': ' if name else ''}the stiffness matrix K is singular: {len(zero)} mode(s) "
        f"(mostly {which}) have no stiffness, so under gravity there is no static "
        "equilibrium. A road vehicle needs every coordinate held by a spring: check for a "
        f"zero spring or tyre stiffness, or a zero lever arm (wheelbase, track){hints}")


def parameter_hints(names, kinds, values, which=("stiffness", "length")) -> str:
    """'; in this parameter set: k_s = 0, a_1 = -1.3' for zero stiffnesses and lengths that
    are zero or negative (the usual causes of a singular or implausible model), or ''."""
    parts = []
    for n, v in zip(names, values):
        k = kinds.get(n)
        if k in which and ((k == "stiffness" and v == 0) or (k == "length" and v <= 0)):
            parts.append(f"{n} = {_fmt(v)}")
    return f"; in this parameter set: {', '.join(parts)}" if parts else ""


__all__ = ["FREQUENCY_RANGE_HZ", "KIND_NAMES", "ParameterError", "PlausibilityWarning", "RANGES",
           "check_model_frequencies", "check_static_equilibrium", "dominant",
           "frequency_messages", "mass_scaled", "mode_frequencies", "parameter_hints",
           "singular_modes", "value_warnings", "warn_outside", "warn_values"]
