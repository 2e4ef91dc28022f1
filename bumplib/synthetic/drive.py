"""The drive: bump and road under each tyre (with tyre enveloping), speed and manoeuvres."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .. import roads
from ..constants import STANDARD_GRAVITY as G0
from .vehicle import DT, SETTLE


def wheel_centre_path(bump: roads.Profile, x, patch: float, radius: float) -> np.ndarray:
    """Effective road height under a tyre crossing ``bump``, on the uniform grid ``x`` (m).

    Two enveloping effects: the flexible contact patch averages the profile over
    ``patch`` m (``Profile.enveloped``), and the tyre, a ring of radius R, touches a short
    obstacle before its contact centre reaches it, so its centre follows the upper envelope
    of circles rolled over the profile, max_|u|<=R [h(x + u) + sqrt(R² − u²) − R]
    (the geometric filter of the "tandem cam" enveloping models: P. W. A. Zegelaar, PhD
    thesis TU Delft 1998; A. J. C. Schmeitz, PhD thesis TU Delft 2004).  A point follower
    would see the full steepness of a 15 cm step; this path climbs it along an arc.
    """
    x = np.asarray(x, float)
    dx = float(x[1] - x[0])
    lo, hi = bump.extent
    out = np.zeros_like(x)
    sel = (x > lo - radius - patch - 0.05) & (x < hi + radius + patch + 0.05)
    if not sel.any():
        return out
    xs = x[sel]
    h = bump.enveloped(xs, patch)
    K = int(radius / dx)
    pad = np.concatenate([np.zeros(K), h, np.zeros(K)])
    best = h.copy()
    for k in range(-K, K + 1):
        u = k * dx
        cand = pad[K + k: K + k + h.size] + math.sqrt(max(radius**2 - u * u, 0.0)) - radius
        np.maximum(best, cand, out=best)
    # the ring path has a slope kink where the tyre first touches an edge; a real carcass
    # wraps around it, which the mean over one more contact patch stands in for
    n = max(1, int(round(patch / dx)))
    c = np.concatenate([[0.0], np.cumsum(best)])
    idx = np.arange(best.size)
    a, b = np.clip(idx - n // 2, 0, best.size), np.clip(idx - n // 2 + n, 0, best.size)
    out[sel] = (c[b] - c[a]) / (b - a)
    return out


def _smooth_noise(rng, t, f_lo, f_hi, rms, n=12):
    """Band-limited random signal: sum of n sinusoids with random frequencies and phases."""
    f = rng.uniform(f_lo, f_hi, n)
    ph = rng.uniform(0, 2 * np.pi, n)
    sig = np.sin(2 * np.pi * np.outer(t, f) + ph).sum(axis=1)
    return sig * (rms / math.sqrt(n / 2))


@dataclass
class Drive:
    """Per-run precomputed inputs on the fine grid (dt/2)."""

    t: np.ndarray            # (N,)
    r: np.ndarray            # (4, N) road under each tyre (m)
    rd: np.ndarray           # (4, N) its rate (m/s)
    v: np.ndarray            # (N,) speed (m/s)
    a_long: np.ndarray       # (N,) longitudinal acceleration of the vehicle (m/s²)
    a_lat: np.ndarray        # (N,) lateral acceleration (m/s²)
    info: dict = field(default_factory=dict)


def make_drive(sc, rng, t_total: float) -> Drive:
    """Road under each tyre, speed and manoeuvre accelerations for one run (``sc``: a
    :class:`~bumplib.synthetic.scenarios.Scenario`).

    The record starts after ``SETTLE`` s; the front axle reaches the bump at record time
    ``t_bump``.  x positions are front-axle road positions; wheel i sits at
    x − (0 | wheelbase) − y_i tan(crossing angle).
    """
    veh = sc.vehicle
    v_nom = sc.speed_kmh / 3.6
    v0 = v_nom * (1 + sc.speed_scatter * float(rng.standard_normal()))
    angle = math.radians(sc.crossing_angle_deg * float(rng.uniform(-1, 1)))
    t_b = sc.t_bump + float(rng.uniform(-0.15, 0.15))
    dt = DT / 2
    t = np.arange(int(round(t_total / dt)) + 1) * dt
    L = veh.wheelbase
    wx = np.array([0.0, 0.0, -L, -L])
    wy = np.array([veh.track_front, -veh.track_front, veh.track_rear, -veh.track_rear]) / 2
    x_bump = v0 * (SETTLE + t_b)          # front axle at x = 0 at t = 0 (nominal speed)
    seed_l, seed_r = (int(s) for s in rng.integers(0, 2**31 - 1, 2))
    x_lo, x_hi = -L - 5.0, v0 * (SETTLE + sc.duration) * 1.1 + 5.0
    lp = veh.patch
    dx = 0.005
    xg = np.arange(x_lo, x_hi + dx, dx)
    # roughness (n <= 2.83 cycles/m) on a 2 cm grid, enveloped by a moving mean over the
    # patch and interpolated; the bump exactly (Profile.enveloped) on the fine grid
    dxc = 0.02
    xc = np.arange(x_lo - lp, x_hi + lp + dxc, dxc)
    env, denv, envb = {}, {}, {}
    bump = roads.described_bump(sc.bump, x_bump)
    for side_, seed_ in (("left", seed_l), ("right", seed_r)):
        if sc.road_class is None:                  # a smooth road: the bump alone
            hc = np.zeros_like(xc)
        else:
            rough = roads.iso8608(sc.road_class, x_hi - x_lo, seed=seed_, x_start=x_lo,
                                  n_terms=150)
            # fade the roughness in over the first 10 m (the state starts at rest, flat road)
            fade = 0.5 - 0.5 * np.cos(np.pi * np.clip((xc - x_lo) / 10.0, 0.0, 1.0))
            hc = rough.height(xc) * fade
        Hc = np.concatenate([[0.0], np.cumsum(0.5 * (hc[1:] + hc[:-1]) * dxc)])
        env[side_] = (np.interp(xg + lp / 2, xc, Hc) - np.interp(xg - lp / 2, xc, Hc)) / lp
        denv[side_] = (np.interp(xg + lp / 2, xc, hc) - np.interp(xg - lp / 2, xc, hc)) / lp
        envb[side_] = np.zeros_like(xg)
        if side_ == "left" or sc.tracks == "both":
            envb[side_] = wheel_centre_path(bump, xg, lp, veh.wheel_radius)
            env[side_] += envb[side_]
            denv[side_] += np.gradient(envb[side_], dx)
    side = ["left", "right", "left", "right"]
    # speed from Eq. (13) with the CG rise z_G(s) of the rigid car over the enveloped bump
    # (the driver is assumed to hold the speed against road grade and roughness)
    s_grid = np.arange(0.0, min(x_hi - 1.0, v0 * t_total * 1.05), dx)

    def under(s):
        return np.vstack([np.interp(s + wx[i] - wy[i] * math.tan(angle), xg, envb[side[i]])
                          for i in range(4)])

    r4 = under(s_grid)
    zG = (veh.b * (r4[0] + r4[1]) / 2 + veh.a * (r4[2] + r4[3]) / 2) / L
    v_s = np.sqrt(np.maximum(v0**2 - 2 * G0 * zG, (0.5 * v0) ** 2))
    t_of_s = np.concatenate([[0.0], np.cumsum(dx / (0.5 * (v_s[1:] + v_s[:-1])))])
    s0 = np.interp(t, t_of_s, s_grid)
    # the driver's slow throttle modulation (longitudinal ~0.1 m/s² rms) ...
    dv = _smooth_noise(rng, t, 0.03, 0.2, 0.12 * min(max(v0, 3.0) / 8.0, 1.0))
    v = np.interp(s0, s_grid, v_s) + dv
    s = s0 + np.concatenate([[0.0], np.cumsum(0.5 * (dv[1:] + dv[:-1]) * dt)])
    a_long = np.gradient(v, dt)
    # ... and steering wander (lateral acceleration v ψ̇, ~0.04 m/s² rms)
    psi_dot = _smooth_noise(rng, t, 0.05, 0.5, 0.04 / max(v0, 1.0))
    a_lat = v * psi_dot
    r = np.empty((4, t.size))
    rd = np.empty((4, t.size))
    for i in range(4):
        xi = s + wx[i] - wy[i] * math.tan(angle)
        r[i] = np.interp(xi, xg, env[side[i]])
        rd[i] = v * np.interp(xi, xg, denv[side[i]])
    info = {"speed_actual_kmh": round(v0 * 3.6, 3),
            "speed_min_kmh": round(float(np.interp(s0, s_grid, v_s).min()) * 3.6, 3),
            "crossing_angle_deg": round(math.degrees(angle), 3),
            "t_front_axle_at_bump_s": round(t_b, 3),
            "road_seeds": [seed_l, seed_r],
            "cg_rise_max_m": round(float(zG.max()), 4)}
    return Drive(t, r, rd, v, a_long, a_lat, info)



__all__ = ["Drive", "make_drive", "wheel_centre_path"]
