"""Seeded virtual crossings with known truth, for validating :mod:`bumplib.identify`.

Each case is a drive of the synthetic generator (nonlinear full car with an occupant, tyre
enveloping and lift-off, ISO 8608 roughness, the phone's mount, anti-alias filter, noise and
clock), not the identification model.  To give the identification a well-defined truth the
cars are drawn so that an equivalent quarter car exists: equal front and rear ride
frequencies and a pitch radius of gyration with dynamic index 1 (k² = a b), so bounce and
pitch are both that ride mode; linear symmetric dampers and bumps gentle enough that the bump
stops are not reached.  The truth is the modal frequency and damping ratio of the
linearised generator (:func:`body_modes`: occupant, tyres and unsprung masses included).
Digressive, asymmetric dampers have no single damping ratio (it depends on the suspension
velocity): that case type is reported separately by the tests, not asserted.
"""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pandas as pd

from .scenarios import Scenario
from .sensor import Sensor
from .vehicle import SMALL, SUV, Batch, Occupant, Vehicle

FOAM = dict(mount_hz=20.0, mount_zeta=0.2, loose=True)
#: bump heights and lengths drawn (m): the 1-cos humps and cushions of traffic calming, 5 to
#: 10 cm high, 0.8 to 3 m long (the papers' bumps are 5-15 cm high)
HEIGHTS_M = (0.05, 0.10)
LENGTHS_M = (0.8, 3.0)
#: the crossing speeds drawn (km/h)
SPEEDS_KMH = (15.0, 40.0)


def body_modes(vehicle: Vehicle, seat=(-0.55, 0.38)) -> pd.DataFrame:
    """Modes of the generator linearised at rest (dampers at their mean rate (c_b + c_r)/2,
    which is exact for a symmetric linear damper): natural frequency (Hz), damping ratio and
    the share of body heave and pitch in each mode's displacement, sorted by frequency."""
    veh = replace(vehicle, damper_knee=1e3)
    b = Batch([veh], [Occupant()], [seat])
    c = 0.5 * (b.c_b + b.c_r)
    b.c_b, b.c_r = c, c
    n = 20
    J = np.empty((n, n))
    eps = 1e-6
    zero = np.zeros((1, 4))
    for j in range(n):
        x = np.zeros((1, n))
        x[0, j] = eps
        J[:, j] = (b.rhs(x, zero, zero)[0][0] - b.rhs(-x, zero, zero)[0][0]) / (2 * eps)
    lam, vec = np.linalg.eig(J)
    rows = []
    for k in np.flatnonzero(lam.imag > 1e-6):
        v = np.abs(vec[:10, k])
        scale = np.array([1, vehicle.wheelbase / 2, vehicle.track_front / 2, 1, 1, 1, 1, 1, 1, 1])
        share = (v * scale) / (v * scale).sum()
        rows.append({"f_hz": abs(lam[k]) / (2 * math.pi), "zeta": -lam[k].real / abs(lam[k]),
                     "heave_share": share[0], "pitch_share": share[1]})
    return pd.DataFrame(rows).sort_values("f_hz", kind="mergesort").reset_index(drop=True)


def truth(vehicle: Vehicle) -> dict:
    """The equivalent quarter car of the linearised generator: the mean frequency and
    damping ratio of its two body ride modes (the two modes with the largest heave plus
    pitch share; with equal front and rear ride frequencies and dynamic index 1 they are the
    front- and rear-axle bounce, split a few per cent apart by the occupant and the
    unsprung masses), and that split as ``f_split_hz``."""
    m = body_modes(vehicle)
    k = np.argsort(-(m["heave_share"] + m["pitch_share"]).to_numpy(), kind="stable")[:2]
    f = m["f_hz"].to_numpy()[k]
    z = m["zeta"].to_numpy()[k]
    return {"f_body_hz": float(f.mean()), "zeta": float(z.mean()),
            "f_split_hz": float(abs(f[0] - f[1]))}


def identification_case(seed: int, realistic_dampers: bool = False,
                        road_class: str | None = "A") -> Scenario:
    """One seeded crossing: a car drawn around the small hatchback or the SUV, a gentle 1-cos
    bump, a speed between 15 and 40 km/h, the phone lying on the rear or front seat, a road
    of ISO 8608 ``road_class`` (None: smooth, the bump alone; nothing else changes)."""
    rng = np.random.default_rng([seed, 2020])
    base = SMALL if rng.uniform() < 0.5 else SUV
    f = float(rng.uniform(1.0, 1.6))
    zeta = float(rng.uniform(0.2, 0.4))
    a, b = base.a, base.b
    veh = replace(base, name=f"identification case {seed}", f_ride_front=f, f_ride_rear=f,
                  zeta=zeta, k_pitch=math.sqrt(a * b),
                  rebound_bump_ratio=base.rebound_bump_ratio if realistic_dampers else 1.0,
                  damper_knee=base.damper_knee if realistic_dampers else 1e3,
                  jounce_clearance=0.12)
    v = float(rng.uniform(*SPEEDS_KMH))
    h = float(rng.uniform(*HEIGHTS_M))
    length = float(rng.uniform(*LENGTHS_M))
    x = float(rng.uniform(-0.6, 0.2))
    y = float(rng.uniform(-0.4, 0.4))
    phone = Sensor("phone", "body", x=x, y=y, h=-0.05, yaw_deg=float(rng.uniform(-20, 20)),
                   pitch_deg=float(rng.uniform(-12, 0)), roll_deg=float(rng.uniform(-3, 3)),
                   description="phone lying on a seat cushion", **FOAM)
    return Scenario(f"identification_case_{seed}", "identification", f"case_{seed}",
                    "phyphox", veh, v, {"shape": "1-cos", "height_m": h, "length_m": length},
                    "both", 6.0, 2.0, (phone,), seed=seed, road_class=road_class)


#: the speed bumps and humps of :func:`bump_case`: shapes, heights and lengths (m) and
#: crossing speeds (km/h) drawn: from a 0.3 m speed bump crossed at walking pace plus a little
#: to a 4 m hump at 40 km/h (the rectangle, a kerb-like step, is left out)
BUMP_CASE_SHAPES = ("1-cos", "half-sine", "trapezoid", "circular arc")
BUMP_CASE_HEIGHTS_M = (0.05, 0.12)
BUMP_CASE_LENGTHS_M = (0.3, 4.0)
BUMP_CASE_SPEEDS_KMH = (8.0, 40.0)


def bump_case(seed: int) -> Scenario:
    """One seeded crossing of a speed bump or hump of a common shape: the car and the phone
    of :func:`identification_case` (same seed), a bump drawn from :data:`BUMP_CASE_SHAPES`
    5-12 cm high and 0.3-4 m long (a trapezoid's ramps a quarter of it each), crossed at
    8-40 km/h; 8 s records, so that a slow crossing's rear impact and decay fit in."""
    sc = identification_case(seed)
    rng = np.random.default_rng([seed, 2027])
    shape = BUMP_CASE_SHAPES[int(rng.integers(len(BUMP_CASE_SHAPES)))]
    length = float(rng.uniform(*BUMP_CASE_LENGTHS_M))
    bump = {"shape": shape, "height_m": float(rng.uniform(*BUMP_CASE_HEIGHTS_M)),
            "length_m": length}
    if shape == "trapezoid":
        bump.update(ramp_m=length / 4, plateau_m=length / 2)
    return replace(sc, stem=f"bump_case_{seed}", scenario=f"bump_case_{seed}", bump=bump,
                   speed_kmh=float(rng.uniform(*BUMP_CASE_SPEEDS_KMH)), duration=8.0)


__all__ = ["BUMP_CASE_HEIGHTS_M", "BUMP_CASE_LENGTHS_M", "BUMP_CASE_SHAPES",
           "BUMP_CASE_SPEEDS_KMH", "body_modes", "bump_case", "identification_case", "truth"]
