"""Virtual test drives that write smartphone-style recordings (labelled synthetic).

No public recording with a permissive licence, known speed and known bump geometry exists,
so ``data/measured`` ships recordings generated here.  They are **synthetic**: every file name
ends in ``.synthetic.<ext>``, every sidecar says ``"source": "synthetic"`` and every plot
legend says so (``Recording.label``).  They exist to exercise the readers and the notebooks'
overlay cells, and to show what a real recording looks like; they validate nothing.

The vehicle is deliberately *not* any notebook's linear model::

                 phone ▫        occupant: head  m_h
                               k_th, c_th │
          ┌────────────────────────────────┤ torso  m_t
          │  body m_s, I_y, I_x    ● CG    │ k_pt, c_pt
          │  (heave z, pitch θ, roll φ)    │ pelvis m_p ── cushion k_c, c_c ── seat on body
          └──┬──────────────────────────┬──┘
   bump stop ┤ k_s  damper c(v)         ┤      (×4 corners: FL, FR, RL, RR)
             ▼ m_u                      ▼ m_u
             ○ tyre k_t, c_t, F >= 0    ○      contact over a patch l_p (enveloping)
     ════════╧════ ISO 8608 road + bump ╧══════════  →  x (forward), speed v(x)

Coordinates (from static equilibrium, SI): body heave z (up), pitch θ (nose *down* positive,
right-hand rotation about the ISO 8855 y axis, which points left), roll φ (left side up
positive), four wheel heaves z_u,i, pelvis z_p, torso z_t, head z_h.  A body point at
(x_i, y_i) from the CG moves by z − x_i θ + y_i φ.

Nonlinearities: tyres that lose contact (the total tyre force F0 + k_t Δ + c_t Δ̇ cannot pull,
where F0 is the static load), progressive bump and rebound stops (F = k_1 δ + k_3 δ³ beyond a
clearance), asymmetric digressive dampers (rebound ≈ 2.5 × bump, slope × 0.4 above a knee
velocity), tyre enveloping (the road under a tyre is the mean over its contact patch,
``Profile.enveloped``).  The speed follows Viet Dung 2025 Eq. (13) applied to the rise of the
centre of gravity, v(x)² = v0² − 2 g z_G(x) with z_G the static rigid-body CG lift over the
(enveloped) road (Eqs (14)–(15) then give the loss at the top:
:func:`bumplib.roads.speed_at_top`), plus a
slow random speed modulation by the driver; engine vibration (2nd engine order) and steering
wander (lateral acceleration v ψ̇) make x and y non-zero.  Integrated with fixed-step RK4 at
2 ms (all runs batched into one array), deterministic.

Sensor model (a typical MEMS accelerometer in a phone): mount tilt/yaw/roll, gravity, bias,
scale error, white noise of a given noise density, digital low-pass, quantisation of a 16-bit
±8 g range, ~100 Hz sampling with clock-rate error, timestamp jitter and rare dropped samples.

Parameter sources (plausible values, never tuned to a paper's result):
  [Gillespie]  T. D. Gillespie, Fundamentals of Vehicle Dynamics, SAE 1992, Ch. 6 (ride rates
               giving 1.0–1.5 Hz body bounce, rear slightly stiffer; damping ratio 0.2–0.4).
  [Dixon]      J. C. Dixon, The Shock Absorber Handbook, 2nd ed., Wiley 2007 (rebound/bump
               force ratio typically 2–3; digressive valving; bump stops).
  [Pacejka]    H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed. 2012 (passenger tyre radial
               stiffness 150–300 kN/m; contact length 0.10–0.20 m).
  [Toyota]     Toyota RAV4 2019 specifications: wheelbase 2.690 m, track ≈ 1.61 m,
               curb mass 1540–1700 kg.
  [Skoda]      the test car's data in the Skoda paper (seed 002), Tab. 1: mass 1095 kg,
               wheelbase 2.462 m, axle loads 6.786 / 4.524 kN (vehicle data, not results).
  [ISO5982]    ISO 5982:2001 and Rakheja et al., Int. J. Ind. Ergon. 40 (2010) 710–732:
               seated-human principal resonance 4–6 Hz; head transmissibility peak near it.
  [BMI160]     Bosch BMI160 data sheet (noise density 180 µg/√Hz, zero-g offset ±40 mg,
               16-bit output); ST LSM6DS3 (90 µg/√Hz) — phones use parts like these.
  [Stisen]     A. Stisen et al., "Smart devices are different", SenSys 2015 (sampling-rate
               deviations, timestamp jitter and missing samples across phones).
  [ISO8608]    ISO 8608:2016 road classes A/B (via ``bumplib.roads.iso8608``).

Regenerate every shipped file with ``python -m bumplib.synthetic`` (writes only the
``*.synthetic.*`` files and their sidecars in ``data/measured``).
"""
from __future__ import annotations

import io
import json
import math
import sys as _sys
import zipfile
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from . import files, roads
from .constants import STANDARD_GRAVITY as G0

GENERATOR = "bumplib.synthetic"
VERSION = "1.0"
LICENCE = "CC-BY-4.0"

#: integration step (s) and the settling time simulated before the record starts (s)
DT = 2e-3
SETTLE = 1.5


# =============================================================================================
# vehicle
# =============================================================================================
@dataclass(frozen=True)
class Vehicle:
    """Nonlinear full car with a 3-mass seated occupant; SI units.

    Ride frequencies and damping ratios are targets from which spring and damper rates
    follow (see :meth:`rates`); everything else is given directly.
    """

    name: str
    mass: float                 # total vehicle mass incl. unsprung (kg)
    wheelbase: float            # (m)
    front_share: float          # static front axle load / total
    track_front: float          # (m)
    track_rear: float           # (m)
    h_cg: float                 # CG height above ground (m)
    k_pitch: float              # pitch radius of gyration of the body (m)
    k_roll: float               # roll radius of gyration (m)
    m_u_front: float            # unsprung mass per corner (kg)
    m_u_rear: float
    f_ride_front: float         # body bounce frequency per axle (Hz) [Gillespie]
    f_ride_rear: float
    zeta: float                 # equivalent damping ratio [Gillespie]
    rebound_bump_ratio: float   # damper force ratio [Dixon]
    damper_knee: float          # digressive knee velocity (m/s) [Dixon]
    damper_digressive: float    # slope factor above the knee
    k_tyre: float               # radial tyre stiffness (N/m) [Pacejka]
    c_tyre: float               # tyre damping (N s/m)
    patch: float                # contact patch length (m) [Pacejka]
    jounce_clearance: float     # bump-stop clearance from static (m) [Dixon]
    rebound_clearance: float    # rebound-stop clearance (m)
    k_stop1: float              # bump stop linear term (N/m)
    k_stop3: float              # bump stop cubic term (N/m³)
    wheel_radius: float         # (m), for the engine order
    source: str = ""

    @property
    def a(self):  # CG to front axle
        return self.wheelbase * (1 - self.front_share)

    @property
    def b(self):  # CG to rear axle
        return self.wheelbase * self.front_share

    def rates(self):
        """(k_s, c_bump, c_rebound) per corner, front and rear: arrays (2,).

        Sprung corner mass m_c = (mass share − 2 m_u)/2; ride rate k_r = m_c (2π f)²;
        suspension rate k_s = k_r k_t / (k_t − k_r) (spring in series with tyre);
        c_eq = 2 ζ sqrt(k_s m_c) split as c_b = 2 c_eq / (1 + r), c_r = r c_b.
        """
        share = np.array([self.front_share, 1 - self.front_share])
        m_u = np.array([self.m_u_front, self.m_u_rear])
        m_c = (self.mass * share - 2 * m_u) / 2
        f = np.array([self.f_ride_front, self.f_ride_rear])
        k_r = m_c * (2 * np.pi * f) ** 2
        k_s = k_r * self.k_tyre / (self.k_tyre - k_r)
        c_eq = 2 * self.zeta * np.sqrt(k_s * m_c)
        c_b = 2 * c_eq / (1 + self.rebound_bump_ratio)
        return k_s, c_b, self.rebound_bump_ratio * c_b

    def sprung_mass(self):
        return self.mass - 2 * (self.m_u_front + self.m_u_rear)


SUV = Vehicle(
    name="RAV4-like compact SUV", mass=1650.0, wheelbase=2.690, front_share=0.58,
    track_front=1.61, track_rear=1.62, h_cg=0.62, k_pitch=1.25, k_roll=0.60,
    m_u_front=45.0, m_u_rear=42.0, f_ride_front=1.15, f_ride_rear=1.35, zeta=0.30,
    rebound_bump_ratio=2.5, damper_knee=0.25, damper_digressive=0.4, k_tyre=240e3,
    c_tyre=150.0, patch=0.16, jounce_clearance=0.070, rebound_clearance=0.090,
    k_stop1=1.0e5, k_stop3=1.0e8, wheel_radius=0.36,
    source="[Toyota] geometry/mass; [Gillespie] ride; [Dixon] dampers/stops; [Pacejka] tyre")

SMALL = Vehicle(
    name="Skoda-like small hatchback", mass=1095.0 + 150.0, wheelbase=2.462,
    front_share=6.786 / (6.786 + 4.524), track_front=1.43, track_rear=1.42, h_cg=0.55,
    k_pitch=1.05, k_roll=0.55, m_u_front=32.0, m_u_rear=28.0, f_ride_front=1.25,
    f_ride_rear=1.45, zeta=0.28, rebound_bump_ratio=2.5, damper_knee=0.25,
    damper_digressive=0.4, k_tyre=190e3, c_tyre=120.0, patch=0.13, jounce_clearance=0.065,
    rebound_clearance=0.080, k_stop1=8e4, k_stop3=8e7, wheel_radius=0.29,
    source="[Skoda] mass (+150 kg driver and passenger), wheelbase, axle load share; "
           "[Gillespie] ride; [Dixon] dampers/stops; [Pacejka] tyre")

LIGHT = Vehicle(
    name="light small car (rural-road class)", mass=900.0, wheelbase=2.36, front_share=0.60,
    track_front=1.30, track_rear=1.29, h_cg=0.55, k_pitch=1.0, k_roll=0.5, m_u_front=28.0,
    m_u_rear=25.0, f_ride_front=1.3, f_ride_rear=1.5, zeta=0.27, rebound_bump_ratio=2.5,
    damper_knee=0.25, damper_digressive=0.4, k_tyre=170e3, c_tyre=100.0, patch=0.12,
    jounce_clearance=0.060, rebound_clearance=0.075, k_stop1=7e4, k_stop3=7e7,
    wheel_radius=0.28,
    source="generic A-segment car; [Gillespie] ride; [Dixon] dampers/stops; [Pacejka] tyre")


@dataclass(frozen=True)
class Occupant:
    """Seated occupant: pelvis on the cushion, torso, head (serial chain) [ISO5982].

    Values give a principal resonance near 5 Hz (pelvis on cushion) and a head-neck mode
    near 14 Hz; they are plausible, not a fitted biodynamic model.
    """

    m_p: float = 27.0       # pelvis, thighs (kg)
    m_t: float = 25.0       # torso, arms (kg)
    m_h: float = 5.5        # head and neck (kg)
    k_c: float = 60e3       # cushion + buttock tissue (N/m)
    c_c: float = 1200.0     # (N s/m)
    k_pt: float = 90e3      # lumbar spine (N/m)
    c_pt: float = 1500.0
    k_th: float = 40e3      # neck (N/m)
    c_th: float = 200.0


# =============================================================================================
# sensors and scenarios
# =============================================================================================
@dataclass(frozen=True)
class Sensor:
    """Where a sensor is and how it is mounted.

    ``kind``: "body" (rigid on the body at (x, y, h) from the CG, h up), "wheel" (on the
    unsprung mass of corner ``wheel`` 0 FL, 1 FR, 2 RL, 3 RR), "pelvis" or "head" (on the
    occupant; horizontal motion that of the seat point).  Mount angles (deg), applied in
    this order to axes that start aligned with the vehicle's (x forward, y left, z up):
    ``yaw`` about z (positive turns x to the left), ``pitch`` about the new y (positive dips
    x down; a cushion sloping back is negative; a phone standing upright is about −90),
    ``roll`` about the new x (positive lifts the left side).
    """

    name: str
    kind: str
    x: float = 0.0
    y: float = 0.0
    h: float = 0.0
    wheel: int = 0
    yaw_deg: float = 0.0
    pitch_deg: float = 0.0
    roll_deg: float = 0.0
    description: str = ""


@dataclass(frozen=True)
class Scenario:
    stem: str                 # file name up to the first dot
    paper: str
    scenario: str
    fmt: str                  # phyphox, phyphox-zip, sensorlog, sensor-logger, physics-toolbox,
    #                           generic
    vehicle: Vehicle
    speed_kmh: float
    bump: dict                # shape, height_m, length_m (+ ramp/plateau for trapezoid)
    tracks: str               # "both" or "left"
    duration: float           # recorded length (s)
    t_bump: float             # time the front axle reaches the bump start (s)
    sensors: tuple
    seed: int
    road_class: str = "A"
    fs: float = 100.0
    speed_scatter: float = 0.0    # relative std of the actual vs the nominal speed
    crossing_angle_deg: float = 1.5
    notes: str = ""


SEAT_REAR_LEFT = dict(x=-0.55, y=0.38)
SEAT_REAR_RIGHT = dict(x=-0.55, y=-0.38)


def _phone_rear_seat():
    return Sensor("phone", "body", x=-0.55, y=-0.35, h=-0.05, yaw_deg=18.0, pitch_deg=-9.0,
                  roll_deg=2.0, description="phone lying screen up on the rear seat cushion "
                  "(right), top pointing forward and 18° to the left; cushion slopes 9° back")


def _bump(shape, height, length, **kw):
    return dict(shape=shape, height_m=height, length_m=length, **kw)


def scenarios() -> list[Scenario]:
    """Every shipped recording, in generation order."""
    out = [
        Scenario("viet_dung_2025_trapezoid_30kmh", "viet_dung_2025", "trapezoid_30kmh",
                 "phyphox", SUV, 30.0,
                 _bump("trapezoid", 0.15, 0.20, ramp_m=0.05, plateau_m=0.10),
                 "both", 20.0, 9.8, (_phone_rear_seat(),), seed=2025_01,
                 notes="Viet Dung 2025 Sec. 4.1: trapezoidal bump 20 cm wide, 15 cm high, "
                       "30 km/h, iDynamics phone on the rear seat; ramp/plateau split assumed"),
        Scenario("viet_dung_2025_semisine_30kmh", "viet_dung_2025", "semisine_30kmh",
                 "phyphox-zip", SUV, 30.0, _bump("half-sine", 0.10, 0.30), "both", 20.0, 9.6,
                 (_phone_rear_seat(),), seed=2025_02,
                 notes="Viet Dung 2025 Sec. 4.2: semi-sine bump 30 cm wide, 10 cm high, "
                       "30 km/h; written as a phyphox zipped export"),
    ]
    skoda_sensors = (
        Sensor("rear_axle_left", "wheel", wheel=2, pitch_deg=3.0, roll_deg=1.0,
               description="accelerometer on the rear axle, driver side (left), z up"),
        Sensor("rear_axle_right", "wheel", wheel=3, pitch_deg=-2.0, roll_deg=-1.5,
               description="accelerometer on the rear axle, passenger side (right), z up"),
        Sensor("pelvis", "pelvis", **SEAT_REAR_LEFT, h=-0.05, yaw_deg=4.0, pitch_deg=-6.0,
               description="seat-pad accelerometer under the pelvis of the passenger behind "
                           "the driver"),
        Sensor("head", "head", **SEAT_REAR_LEFT, h=0.55, yaw_deg=-3.0, pitch_deg=5.0,
               description="head-band accelerometer of the same passenger"),
    )
    for v in (10, 20, 30):
        for run in (1, 2, 3):
            out.append(Scenario(
                f"skoda_half_car_{v}kmh_run{run}", "skoda_half_car", f"pz60_{v}kmh_run{run}",
                "generic", SMALL, float(v), _bump("1-cos", 0.05, 0.50), "both", 8.0, 2.5,
                skoda_sensors, seed=2002_000 + 10 * v + run, road_class="B",
                speed_scatter=0.04,
                notes="Skoda paper (seed 002), Figs 9-11: PZ-60/5 rubber threshold, 5 cm high "
                      "1-cos (Eq. 1); 0.50 m long in the driving direction assumed (Tab. 2 "
                      "gives width 50 and rollover length 64 without readable units); three "
                      "runs per speed with the speed held only to about ±4 %"))
    out += [
        Scenario("comsol_full_car_rect_36kmh", "comsol_full_car", "rectangular_left_36kmh",
                 "sensor-logger", SMALL, 36.0, _bump("rectangle", 0.05, 0.50), "left", 12.0,
                 5.0, (Sensor("phone", "body", x=0.10, y=0.37, h=-0.05, yaw_deg=-8.0,
                              pitch_deg=-12.0, roll_deg=1.0,
                              description="phone screen up on the front-left seat cushion"),),
                 seed=2001_36,
                 notes="COMSOL full-car paper (seed 001): rectangular bump under the left "
                       "wheels only at 36 km/h; 5 cm x 0.50 m assumed (bump size not in the "
                       "extracted text); Sensor Logger TotalAcceleration.csv layout"),
        Scenario("atepor_2020_circular_hump_20kmh", "atepor_2020", "circular_hump_20kmh",
                 "physics-toolbox", SMALL, 20.0, _bump("circular arc", 0.10, 2.0), "both",
                 12.0, 5.0, (Sensor("phone", "body", x=0.95, y=0.0, h=0.25, yaw_deg=4.0,
                                    pitch_deg=-72.0, roll_deg=-3.0,
                                    description="phone upright (portrait) in a dashboard "
                                                "holder, screen facing the driver"),),
                 seed=2020_20,
                 notes="Atepor 2020 Tab. 2 circular hump, H = 0.1 m, L = 2 m, at 20 km/h"),
        Scenario("singh_2023_bump_50kmh", "singh_2023", "bump_0p10m_50kmh", "sensorlog", LIGHT,
                 50.0, _bump("1-cos", 0.10, 1.5), "both", 12.0, 5.0,
                 (Sensor("phone", "body", x=0.35, y=0.0, h=-0.15, yaw_deg=90.0, pitch_deg=-20.0,
                         description="iPhone in the centre-console tray, top pointing left, "
                                     "its top end raised 20°"),),
                 seed=2023_50,
                 notes="Singh 2023: 0.10 m bump at 50 km/h; 1-cos shape 1.5 m long assumed "
                       "(the paper's bump length is not given in the extracted text)"),
    ]
    return out


# =============================================================================================
# roads and speed
# =============================================================================================
def bump_profile(b: dict, x0: float) -> roads.Profile:
    shape = b["shape"]
    if shape == "trapezoid":
        return roads.trapezoid(b["height_m"], b["ramp_m"], b["plateau_m"], x0=x0)
    if shape == "half-sine":
        return roads.half_sine(b["height_m"], b["length_m"], x0=x0)
    if shape == "1-cos":
        return roads.haversine(b["height_m"], b["length_m"], x0=x0)
    if shape == "rectangle":
        return roads.rectangle(b["height_m"], b["length_m"], x0=x0)
    if shape == "circular arc":
        return roads.circular_arc(b["height_m"], b["length_m"], x0=x0)
    raise ValueError(f"unknown bump shape {shape!r}")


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


def make_drive(sc: Scenario, rng, t_total: float) -> Drive:
    """Road under each tyre, speed and manoeuvre accelerations for one run.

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
    bump = bump_profile(sc.bump, x_bump)
    for side_, seed_ in (("left", seed_l), ("right", seed_r)):
        rough = roads.iso8608(sc.road_class, x_hi - x_lo, seed=seed_, x_start=x_lo,
                              n_terms=150)
        # fade the roughness in over the first 10 m (the state starts at rest on a flat road)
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


# =============================================================================================
# batched nonlinear dynamics
# =============================================================================================
class Batch:
    """Parameters of B runs as arrays, and the right-hand side of the equations of motion."""

    def __init__(self, vehicles, occupants, seats):
        B = len(vehicles)
        self.B = B
        m_s = np.array([v.sprung_mass() for v in vehicles])
        occ_m = np.array([o.m_p + o.m_t + o.m_h for o in occupants])
        self.m_s = m_s
        self.I_y = np.array([v.sprung_mass() * v.k_pitch**2 for v in vehicles])
        self.I_x = np.array([v.sprung_mass() * v.k_roll**2 for v in vehicles])
        self.X = np.array([[v.a, v.a, -v.b, -v.b] for v in vehicles])
        self.Y = np.array([[v.track_front / 2, -v.track_front / 2, v.track_rear / 2,
                            -v.track_rear / 2] for v in vehicles])
        ks, cb, cr = zip(*(v.rates() for v in vehicles))
        self.k_s = np.array([[k[0], k[0], k[1], k[1]] for k in ks])
        self.c_b = np.array([[c[0], c[0], c[1], c[1]] for c in cb])
        self.c_r = np.array([[c[0], c[0], c[1], c[1]] for c in cr])
        self.m_u = np.array([[v.m_u_front] * 2 + [v.m_u_rear] * 2 for v in vehicles])
        col = lambda name: np.array([getattr(v, name) for v in vehicles])[:, None]  # noqa
        self.k_t, self.c_t = col("k_tyre"), col("c_tyre")
        self.v_k, self.dig = col("damper_knee"), col("damper_digressive")
        self.cl_j, self.cl_r = col("jounce_clearance"), col("rebound_clearance")
        self.k1, self.k3 = col("k_stop1"), col("k_stop3")
        # static tyre loads (lever rule; occupant load shared by the axles like the body)
        tot = np.array([v.mass for v in vehicles]) + occ_m
        fs = np.array([v.front_share for v in vehicles])
        self.F0 = G0 * np.column_stack([tot * fs / 2, tot * fs / 2,
                                        tot * (1 - fs) / 2, tot * (1 - fs) / 2])
        self.xs = np.array([s[0] for s in seats])
        self.ys = np.array([s[1] for s in seats])
        oc = lambda name: np.array([getattr(o, name) for o in occupants])  # noqa: E731
        self.m_p, self.m_t, self.m_h = oc("m_p"), oc("m_t"), oc("m_h")
        self.k_c, self.c_c = oc("k_c"), oc("c_c")
        self.k_pt, self.c_pt = oc("k_pt"), oc("c_pt")
        self.k_th, self.c_th = oc("k_th"), oc("c_th")

    def _stops(self, comp):
        """Bump stop (comp > jounce clearance) and rebound stop (comp < −rebound clearance):
        F = k_1 δ + k_3 δ³ with δ the signed penetration (odd, so one formula for both)."""
        d = np.maximum(comp - self.cl_j, 0.0) - np.maximum(-comp - self.cl_r, 0.0)
        return d * (self.k1 + self.k3 * d * d)

    def _damper(self, v):
        c = np.where(v > 0, self.c_b, self.c_r)
        av = np.abs(v)
        mag = np.where(av <= self.v_k, av, self.v_k + self.dig * (av - self.v_k))
        return c * np.copysign(mag, v)

    def rhs(self, x, r, rd):
        """dx/dt for states x (B, 20) = [z, θ, φ, z_u(4), z_p, z_t, z_h, then rates];
        r, rd (B, 4) road under the tyres.  Returns (dx, tyre force (B,4))."""
        q, u = x[:, :10], x[:, 10:]
        z, th, ph = q[:, 0:1], q[:, 1:2], q[:, 2:3]
        zd, thd, phd = u[:, 0:1], u[:, 1:2], u[:, 2:3]
        zu, zud = q[:, 3:7], u[:, 3:7]
        comp = zu - (z - self.X * th + self.Y * ph)
        compd = zud - (zd - self.X * thd + self.Y * phd)
        F = self.k_s * comp + self._stops(comp) + self._damper(compd)
        Ft = np.maximum(self.F0 + self.k_t * (r - zu) + self.c_t * (rd - zud), 0.0) - self.F0
        zsb = q[:, 0] - self.xs * q[:, 1] + self.ys * q[:, 2]
        zsbd = u[:, 0] - self.xs * u[:, 1] + self.ys * u[:, 2]
        Fc = self.k_c * (q[:, 7] - zsb) + self.c_c * (u[:, 7] - zsbd)
        Fpt = self.k_pt * (q[:, 8] - q[:, 7]) + self.c_pt * (u[:, 8] - u[:, 7])
        Fth = self.k_th * (q[:, 9] - q[:, 8]) + self.c_th * (u[:, 9] - u[:, 8])
        acc = np.empty((self.B, 10))
        acc[:, 0] = (F.sum(axis=1) + Fc) / self.m_s
        acc[:, 1] = (-(self.X * F).sum(axis=1) - self.xs * Fc) / self.I_y
        acc[:, 2] = ((self.Y * F).sum(axis=1) + self.ys * Fc) / self.I_x
        acc[:, 3:7] = (Ft - F) / self.m_u
        acc[:, 7] = (-Fc + Fpt) / self.m_p
        acc[:, 8] = (-Fpt + Fth) / self.m_t
        acc[:, 9] = -Fth / self.m_h
        return np.concatenate([u, acc], axis=1), Ft


def integrate(batch: Batch, r, rd):
    """Fixed-step RK4 with step DT; r, rd (B, 4, N) on the DT/2 grid (N odd).

    Returns states (B, M, 20), accelerations (B, M, 10) and tyre forces (B, M, 4) at the
    M = (N − 1)/2 + 1 steps (derivatives from the first RK stage of each step).
    """
    B, _, N = r.shape
    M = (N - 1) // 2 + 1
    x = np.zeros((B, 20))
    X = np.empty((B, M, 20))
    A = np.empty((B, M, 10))
    FT = np.empty((B, M, 4))
    h = DT
    for k in range(M):
        j = 2 * k
        k1, ft = batch.rhs(x, r[:, :, j], rd[:, :, j])
        X[:, k], A[:, k], FT[:, k] = x, k1[:, 10:], ft
        if k == M - 1:
            break
        k2, _ = batch.rhs(x + 0.5 * h * k1, r[:, :, j + 1], rd[:, :, j + 1])
        k3, _ = batch.rhs(x + 0.5 * h * k2, r[:, :, j + 1], rd[:, :, j + 1])
        k4, _ = batch.rhs(x + h * k3, r[:, :, j + 2], rd[:, :, j + 2])
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return X, A, FT


# =============================================================================================
# sensors
# =============================================================================================
def _rot(axis, ang):
    c, s = math.cos(ang), math.sin(ang)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def mount_matrix(sensor: Sensor) -> np.ndarray:
    """R (3, 3) with f_sensor = R f_vehicle.

    The columns of Q = R_z(yaw) R_y(pitch) R_x(roll) are the sensor axes in vehicle
    coordinates, so R = Qᵀ; with all angles zero the sensor axes are the vehicle axes.
    """
    Q = (_rot("z", math.radians(sensor.yaw_deg)) @ _rot("y", math.radians(sensor.pitch_deg))
         @ _rot("x", math.radians(sensor.roll_deg)))
    return Q.T


# a phone's own axes are x right, y to its top, z out of the screen; lying screen up with its
# top along the sensor x axis: phone x = −sensor y, phone y = sensor x, phone z = sensor z
PHONE_FROM_SENSOR = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])


def forward_axis(sensor: Sensor, phone: bool = True) -> str:
    """The sensor axis closest to the vehicle's forward direction, e.g. "+y" (phone top
    forward) or "-z" (upright phone, screen facing the driver); read by
    ``Recording.to_vehicle_frame`` to fix the sign of x."""
    R = mount_matrix(sensor)
    if phone:
        R = PHONE_FROM_SENSOR @ R
    f = R @ np.array([1.0, 0.0, 0.0])
    i = int(np.argmax(np.abs(f)))
    return ("+" if f[i] > 0 else "-") + "xyz"[i]


def specific_force(sensor: Sensor, veh: Vehicle, t, Xs, As, drive, rng_engine):
    """Specific force (N, 3) in the vehicle frame at the sensor, on the step grid ``t``."""
    g = G0
    th, ph = Xs[:, 1], Xs[:, 2]          # heave Xs[:, 0] does not enter the specific force
    zdd, thdd, phdd = As[:, 0], As[:, 1], As[:, 2]
    a_long = drive.a_long[::2][: t.size]
    a_lat = drive.a_lat[::2][: t.size]
    v = drive.v[::2][: t.size]
    if sensor.kind == "wheel":
        w = sensor.wheel
        h_ = veh.wheel_radius - veh.h_cg
        az = As[:, 3 + w]
        eng = 0.3
    else:
        x_, y_, h_ = sensor.x, sensor.y, sensor.h
        az = zdd - x_ * thdd + y_ * phdd
        eng = 1.0
        if sensor.kind == "pelvis":
            az = As[:, 7]
            eng = 0.5
        elif sensor.kind == "head":
            az = As[:, 9]
            eng = 0.2
    ax = a_long + h_ * thdd
    ay = a_lat - h_ * phdd
    f = np.column_stack([ax - g * np.sin(th), ay + g * np.sin(ph),
                         az + g * np.cos(th) * np.cos(ph)])
    # engine vibration: 2nd engine order of a 4-cylinder engine, highest gear >= 1400 rpm
    gears = np.array([3.6, 2.1, 1.4, 1.0, 0.8]) * 4.1
    v_mean = float(np.mean(v))
    rpm_all = v_mean / (2 * np.pi * veh.wheel_radius) * 60 * gears
    ok = rpm_all >= 1400
    rpm = float(rpm_all[ok][-1]) if ok.any() else 1400.0
    f_e = 2 * rpm / 60 * (v / max(v_mean, 1e-6))
    phase = 2 * np.pi * np.cumsum(f_e) * (t[1] - t[0])
    amp = eng * np.array([0.025, 0.015, 0.035]) * (1 + 0.3 * np.sin(2 * np.pi * 0.2 * t
                                                                     + rng_engine.uniform(0, 6))
                                                  )[:, None]
    f = f + amp * np.sin(phase[:, None] + rng_engine.uniform(0, 2 * np.pi, 3))
    return f, rpm


@dataclass(frozen=True)
class MEMS:
    """A typical phone accelerometer [BMI160, Stisen]."""

    noise_density_ug: float = 150.0    # µg/√Hz
    bias_mg: float = 20.0              # per-axis bias drawn uniformly in ±bias_mg
    scale_error: float = 0.01          # per-axis relative scale error, uniform ±
    range_g: float = 8.0
    bits: int = 16
    lpf_hz: float = 40.0               # digital low-pass (2nd order Butterworth)
    jitter_s: float = 0.0007           # timestamp jitter std
    rate_error: float = 0.004          # relative clock-rate error, uniform ±
    p_drop: float = 0.002              # probability a sample is lost

    @property
    def lsb(self):
        return 2 * self.range_g * G0 / 2**self.bits


def sample_times(fs, duration, mems: MEMS, rng):
    """Sample times (s, from 0): clock-rate error, jitter, rare dropped samples [Stisen]."""
    rate = fs * (1 + mems.rate_error * float(rng.uniform(-1, 1)))
    n = int(duration * rate)
    ts = (np.arange(n) + float(rng.uniform(0.2, 0.8))) / rate
    ts = ts + mems.jitter_s * rng.standard_normal(n)
    keep = rng.uniform(size=n) >= mems.p_drop
    ts = np.sort(ts[keep & (ts > 0) & (ts < duration)])
    return ts[np.concatenate([[True], np.diff(ts) > 1e-4])]


def measure(f, t, ts, mems: MEMS, R, fs, rng):
    """Sensor readings at times ``ts``: rotate into the sensor frame, digital low-pass, scale
    error, bias, white noise (density × sqrt(fs/2)), quantisation and range clipping.

    f (N, 3) specific force in the vehicle frame on the uniform grid t (s).  Returns
    a (n, 3) in m/s² in the sensor frame.
    """
    from scipy import signal

    fsn = f @ R.T
    dt = t[1] - t[0]
    sos = signal.butter(2, mems.lpf_hz, fs=1 / dt, output="sos")
    fsn = signal.sosfilt(sos, fsn - fsn[0], axis=0) + fsn[0]
    a = np.column_stack([np.interp(ts, t - t[0], fsn[:, j]) for j in range(3)])
    bias = mems.bias_mg * 1e-3 * G0 * rng.uniform(-1, 1, 3)
    scale = 1 + mems.scale_error * rng.uniform(-1, 1, 3)
    sigma = mems.noise_density_ug * 1e-6 * G0 * math.sqrt(fs / 2)
    a = a * scale + bias + sigma * rng.standard_normal(a.shape)
    top = mems.range_g * G0
    a = np.clip(np.round(a / mems.lsb), -2 ** (mems.bits - 1), 2 ** (mems.bits - 1) - 1)
    return np.clip(a * mems.lsb, -top, top)


# =============================================================================================
# running the scenarios
# =============================================================================================
def simulate_all(scs=None):
    """Run every scenario (batched).  Returns a list of dicts per scenario with
    ``channels`` {sensor name: (t (n,), a (n, 3) sensor frame)}, ``speed`` (t, v) and
    ``info``."""
    scs = scenarios() if scs is None else scs
    rngs = [np.random.default_rng(sc.seed) for sc in scs]
    t_total = SETTLE + max(sc.duration for sc in scs) + 0.1
    drives = [make_drive(sc, rng, t_total) for sc, rng in zip(scs, rngs)]
    seats = []
    for sc in scs:
        occ = next((s for s in sc.sensors if s.kind in ("pelvis", "head")), None)
        seats.append((occ.x, occ.y) if occ else (SEAT_REAR_LEFT["x"], SEAT_REAR_LEFT["y"]))
    batch = Batch([sc.vehicle for sc in scs], [Occupant()] * len(scs), seats)
    r = np.stack([d.r for d in drives])
    rd = np.stack([d.rd for d in drives])
    X, A, FT = integrate(batch, r, rd)
    t_step = drives[0].t[::2][: X.shape[1]]
    out = []
    for b, (sc, rng, d) in enumerate(zip(scs, rngs, drives)):
        i0 = int(round(SETTLE / DT))
        i1 = min(X.shape[1], i0 + int(round(sc.duration / DT)) + 2)
        sl = slice(i0, i1)
        t = t_step[sl]
        dsl = Drive(d.t[2 * i0: 2 * i1], d.r, d.rd, d.v[2 * i0: 2 * i1],
                    d.a_long[2 * i0: 2 * i1], d.a_lat[2 * i0: 2 * i1])
        chans = {}
        rpm = None
        for sensor in sc.sensors:
            f, rpm = specific_force(sensor, sc.vehicle, t, X[b, sl], A[b, sl], dsl, rng)
            R = mount_matrix(sensor)
            if sc.fmt != "generic":
                R = PHONE_FROM_SENSOR @ R
            chans[sensor.name] = (R, f)
        # one clock per recording (all channels of a generic file share the time column),
        # an independent bias/noise stream per channel
        mems = MEMS()
        ts = sample_times(sc.fs, sc.duration, mems, np.random.default_rng([sc.seed, 7]))
        res = {}
        for j, sensor in enumerate(sc.sensors):
            R, f = chans[sensor.name]
            # axle accelerometers are not phones: a ±16 g part (same noise), as used on axles
            m_j = replace(mems, range_g=16.0) if sensor.kind == "wheel" else mems
            a = measure(f, t, ts, m_j, R, sc.fs, np.random.default_rng([sc.seed, 11, j]))
            res[sensor.name] = (ts, a)
        lift = bool((FT[b, sl] <= -batch.F0[b] + 1e-9).any())
        comp = X[b, sl, 3:7] - (X[b, sl, 0:1] - batch.X[b] * X[b, sl, 1:2]
                                + batch.Y[b] * X[b, sl, 2:3])
        stops = bool((comp > batch.cl_j[b, 0]).any())
        info = dict(d.info, engine_rpm=round(rpm, 1), tyre_lift_off=lift,
                    bump_stop_contact=stops)
        out.append({"scenario": sc, "channels": res, "speed": (t - t[0], dsl.v[::2][: t.size]),
                    "info": info})
    return out


# =============================================================================================
# writers (real app formats)
# =============================================================================================
def _phyphox_num(v: float) -> str:
    """phyphox style: 10 significant digits, exponent without sign padding (6.783000469E0)."""
    if not math.isfinite(v):
        return "NaN"
    m, e = f"{v:.9E}".split("E")
    return f"{m}E{int(e)}"


def write_phyphox(ts, a) -> str:
    lines = ['"Time (s)","Acceleration x (m/s^2)","Acceleration y (m/s^2)",'
             '"Acceleration z (m/s^2)","Absolute acceleration (m/s^2)"']
    absval = np.sqrt((a**2).sum(axis=1))
    for k in range(ts.size):
        lines.append(",".join(_phyphox_num(float(x)) for x in
                              (ts[k], a[k, 0], a[k, 1], a[k, 2], absval[k])))
    return "\n".join(lines) + "\n"


def write_phyphox_zip(ts, a, duration) -> bytes:
    device = ('"property","value"\n"version","1.1.15"\n"build","1011500"\n'
              '"fileFormat","1.15"\n"deviceModel","synthetic phone"\n'
              '"deviceBrand","bumplib"\n"deviceBoard","none"\n"deviceManufacturer","bumplib"\n'
              '"deviceBaseOS","synthetic"\n"deviceCodename","none"\n'
              '"deviceRelease","none"\n"depthFrontSensor","0"\n')
    # fictitious fixed system time (no real date is recorded for a synthetic run)
    t0 = 1735689600.0
    time_csv = ('"event","experiment time","system time","system time text"\n'
                f'"START",{_phyphox_num(0.0)},{t0:.3f},"2025-01-01 00:00:00.000 UTC+00:00"\n'
                f'"PAUSE",{_phyphox_num(duration)},{t0 + duration:.3f},'
                f'"2025-01-01 00:00:{duration:06.3f} UTC+00:00"\n')
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w", zipfile.ZIP_DEFLATED) as zf:
        for name, text in (("Raw Data.csv", write_phyphox(ts, a)),
                           ("meta/device.csv", device), ("meta/time.csv", time_csv)):
            info = zipfile.ZipInfo(name, date_time=(2025, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, text)
    return buf.getvalue()


def write_sensorlog(ts, a, speed_t, speed_v) -> str:
    """SensorLog (iOS) wide rows; accelerations in g with the iOS sign (−specific force)."""
    cols = ["loggingTime(txt)", "loggingSample(N)", "locationTimestamp_since1970(s)",
            "locationSpeed(m/s)", "accelerometerTimestamp_sinceReboot(s)",
            "accelerometerAccelerationX(G)", "accelerometerAccelerationY(G)",
            "accelerometerAccelerationZ(G)"]
    lines = [",".join(cols)]
    t_boot = 48211.532817   # fictitious uptime at the start
    epoch0 = 1735725600.0   # fictitious fixed start 2025-01-01 10:00:00 UTC (11:00 +0100)
    v = np.interp(ts, speed_t, speed_v)
    g = -a / G0
    for k in range(ts.size):
        mm, ss = divmod(float(ts[k]), 60.0)
        stamp = f"2025-01-01 11:{int(mm):02d}:{ss:06.3f} +0100"
        kl = (k // 100) * 100  # GPS fix at 1 Hz; rows in between repeat the last fix
        lines.append(",".join([
            stamp, str(k), f"{epoch0 + ts[kl]:.3f}", f"{v[kl]:.2f}",
            f"{t_boot + ts[k]:.6f}", f"{g[k, 0]:.6f}", f"{g[k, 1]:.6f}", f"{g[k, 2]:.6f}"]))
    return "\n".join(lines) + "\n"


def write_sensor_logger(ts, a) -> str:
    """Sensor Logger TotalAcceleration.csv: time (ns since epoch), seconds_elapsed, z, y, x."""
    ns0 = 1735725600_000_000_000  # fictitious fixed start
    lines = ["time,seconds_elapsed,z,y,x"]
    for k in range(ts.size):
        ns = ns0 + int(round(ts[k] * 1e9))
        lines.append(f"{ns},{(ns - ns0) * 1e-9:.9f},{a[k, 2]:.6f},{a[k, 1]:.6f},{a[k, 0]:.6f}")
    return "\n".join(lines) + "\n"


def write_physics_toolbox(ts, a) -> str:
    lines = ["time,gFx,gFy,gFz,TgF"]
    g = a / G0
    tg = np.sqrt((g**2).sum(axis=1))
    for k in range(ts.size):
        lines.append(f"{ts[k]:.3f},{g[k, 0]:.4f},{g[k, 1]:.4f},{g[k, 2]:.4f},{tg[k]:.4f}")
    return "\n".join(lines) + "\n"


def write_generic(ts, chans: dict) -> str:
    names = list(chans)
    head = ["t [s]"] + [f"{n}_a{ax} [g]" for n in names for ax in "xyz"]
    lines = [",".join(head)]
    G = {n: chans[n][1] / G0 for n in names}
    for k in range(ts.size):
        vals = [f"{ts[k]:.5f}"] + [f"{G[n][k, j]:.5f}" for n in names for j in range(3)]
        lines.append(",".join(vals))
    return "\n".join(lines) + "\n"


EXT = {"phyphox": "csv", "phyphox-zip": "zip", "sensorlog": "csv", "sensor-logger": "csv",
       "physics-toolbox": "csv", "generic": "csv"}
APP = {"phyphox": "phyphox (Acceleration with g, CSV export)",
       "phyphox-zip": "phyphox (Acceleration with g, zipped export)",
       "sensorlog": "SensorLog (iOS)", "sensor-logger": "Sensor Logger (TotalAcceleration.csv)",
       "physics-toolbox": "Physics Toolbox Sensor Suite (g-Force Meter)",
       "generic": "generic CSV (t [s], <channel>_ax [g], ...)"}


def _rounded(obj):
    if isinstance(obj, float):
        return float(f"{obj:.6g}")
    if isinstance(obj, dict):
        return {k: _rounded(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_rounded(v) for v in obj]
    return obj


def sidecar(sc: Scenario, info: dict, file_name: str) -> dict:
    veh = sc.vehicle
    ks, cb, cr = veh.rates()
    sensors = {s.name: {"kind": s.kind, "description": s.description,
                        "forward_axis": forward_axis(s, sc.fmt != "generic"),
                        "mount_yaw_deg": s.yaw_deg, "mount_pitch_deg": s.pitch_deg,
                        "mount_roll_deg": s.roll_deg} for s in sc.sensors}
    d = {
        "source": "synthetic",
        "generator": GENERATOR, "generator_version": VERSION, "seed": sc.seed,
        "file": file_name, "app": APP[sc.fmt], "format": sc.fmt,
        "paper": sc.paper, "scenario": sc.scenario,
        "placement": sc.sensors[0].description if len(sc.sensors) == 1 else
        "see placements",
        "forward_axis": forward_axis(sc.sensors[0], sc.fmt != "generic"),
        "orientation": sensors[sc.sensors[0].name] if len(sc.sensors) == 1 else
        "see sensors",
        "vehicle": {"name": veh.name, "mass_kg": veh.mass, "wheelbase_m": veh.wheelbase,
                    "front_axle_load_share": veh.front_share,
                    "suspension_rate_N_per_m": [float(k) for k in ks],
                    "damper_bump_Ns_per_m": [float(c) for c in cb],
                    "damper_rebound_Ns_per_m": [float(c) for c in cr],
                    "tyre_stiffness_N_per_m": veh.k_tyre, "contact_patch_m": veh.patch,
                    "jounce_clearance_m": veh.jounce_clearance, "sources": veh.source},
        "speed_kmh": sc.speed_kmh,
        "bump": dict(sc.bump, tracks="both wheel tracks" if sc.tracks == "both"
                     else "left wheels only"),
        "road": {"iso8608_class": sc.road_class, "seeds": info["road_seeds"]},
        "sample_rate_hz": sc.fs, "duration_s": sc.duration,
        "gravity_included": True,
        "units": "as written by the app (see format)",
        "simulation": {k: v for k, v in info.items() if k != "road_seeds"},
        "licence": LICENCE,
        "notes": "SYNTHETIC: generated by a nonlinear virtual test drive, not measured. "
                 + sc.notes,
    }
    if len(sc.sensors) > 1:
        d["channels"] = [s.name for s in sc.sensors]
        d["placements"] = {s.name: s.description for s in sc.sensors}
        d["sensors"] = sensors
    return _rounded(d)


def render(result) -> dict[str, bytes]:
    """File name -> bytes for one simulated scenario (data file and sidecar)."""
    sc = result["scenario"]
    ch = result["channels"]
    ts, a = ch[sc.sensors[0].name]
    name = f"{sc.stem}.synthetic.{EXT[sc.fmt]}"
    if sc.fmt == "phyphox":
        data = write_phyphox(ts, a).encode()
    elif sc.fmt == "phyphox-zip":
        data = write_phyphox_zip(ts, a, sc.duration)
    elif sc.fmt == "sensorlog":
        data = write_sensorlog(ts, a, *result["speed"]).encode()
    elif sc.fmt == "sensor-logger":
        data = write_sensor_logger(ts, a).encode()
    elif sc.fmt == "physics-toolbox":
        data = write_physics_toolbox(ts, a).encode()
    else:
        data = write_generic(ts, ch).encode()
    meta = sidecar(sc, result["info"], name)
    js = (json.dumps(meta, indent=2, ensure_ascii=False) + "\n").encode()
    return {name: data, f"{sc.stem}.json": js}


def generate(out_dir, scs=None) -> list[Path]:
    """Simulate every scenario and write its files into ``out_dir``; returns the paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    paths = []
    for res in simulate_all(scs):
        for name, data in render(res).items():
            paths.append(files.write_bytes(out_dir / name, data))
    return paths


def shipped_files(directory) -> list[Path]:
    """The synthetic data files and their sidecars in ``directory``."""
    d = Path(directory)
    data = sorted(d.glob("*.synthetic.*"))
    return data + sorted(d / (p.name.split(".")[0] + ".json") for p in data)


def compare_dirs(a, b) -> list[str]:
    """Names of synthetic files that differ (or are missing) between two directories."""
    a, b = Path(a), Path(b)
    names = sorted({p.name for p in shipped_files(a)} | {p.name for p in shipped_files(b)})
    bad = []
    for n in names:
        pa, pb = a / n, b / n
        if not (pa.exists() and pb.exists()) or pa.read_bytes() != pb.read_bytes():
            bad.append(n)
    return bad


def main(argv=None):
    from .paths import measured_dir

    out = Path(argv[0]) if argv else measured_dir()
    paths = generate(out)
    total = sum(p.stat().st_size for p in paths)
    print(f"wrote {len(paths)} files ({total / 1e6:.2f} MB) to {out}")



__all__ = ["APP", "Batch", "DT", "Drive", "EXT", "G0", "GENERATOR", "LICENCE", "LIGHT", "MEMS",
           "Occupant", "PHONE_FROM_SENSOR", "SEAT_REAR_LEFT", "SEAT_REAR_RIGHT", "SETTLE",
           "SMALL", "SUV", "Scenario", "Sensor", "VERSION", "Vehicle", "bump_profile",
           "compare_dirs", "forward_axis", "generate", "integrate", "main", "make_drive",
           "measure", "mount_matrix", "render", "sample_times", "scenarios", "shipped_files",
           "sidecar", "simulate_all", "specific_force", "wheel_centre_path", "write_generic",
           "write_phyphox", "write_phyphox_zip", "write_physics_toolbox", "write_sensor_logger",
           "write_sensorlog"]


if __name__ == "__main__":  # pragma: no cover
    main(_sys.argv[1:])
