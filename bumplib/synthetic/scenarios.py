"""The shipped scenarios (one per recording in data/measured) and running them in one batch."""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..constants import STANDARD_GRAVITY as G0
from .calibration import SWEPT
from .drive import Drive, make_drive
from .sensor import (
    MEMS,
    PHONE_FROM_SENSOR,
    Sensor,
    measure,
    mount_matrix,
    sample_times,
    sensor_chain,
    specific_force,
)
from .vehicle import DT, LIGHT, SETTLE, SMALL, SUV, Batch, Occupant, Vehicle, integrate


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
    road_class: str | None = "A"   # ISO 8608 class of the roughness; None: a smooth road
    fs: float = 100.0
    speed_scatter: float = 0.0    # relative std of the actual vs the nominal speed
    crossing_angle_deg: float = 1.5
    notes: str = ""


SEAT_REAR_LEFT = dict(x=-0.55, y=0.38)
SEAT_REAR_RIGHT = dict(x=-0.55, y=-0.38)
#: the Skoda passenger behind the driver: Tab. 3 of the Skoda paper (seed 002) puts the
#: passenger seat L_4 = 1.005 m behind the centre of gravity (Eq. (6), q1 − L_4 φ); the left
#: seat of a hatchback's rear bench (driver on the left)
SEAT_SKODA_PASSENGER = dict(x=-1.005, y=0.38)

# Mount compliance of a phone (natural frequency, damping ratio), estimates, not measured:
# lying on seat foam: k ≈ E A / t = 30 kPa x 0.01 m² / 0.1 m ≈ 3 kN/m under 0.2 kg -> ~20 Hz,
# foam damping ζ ≈ 0.2; a clamp-arm dashboard holder: ~15 Hz, lightly damped (ζ ≈ 0.1, they
# rattle); a rubber mat in a tray: stiffer, ~30 Hz, ζ ≈ 0.15.  Axle, seat-pad and head-band
# accelerometers are rigid.
# A phone lying on a seat or in a tray is loose (it rests on the mount, which cannot pull it
# down); one in a clamp holder is held.
FOAM = dict(mount_hz=20.0, mount_zeta=0.2, loose=True)
HOLDER = dict(mount_hz=15.0, mount_zeta=0.1)
RUBBER_MAT = dict(mount_hz=30.0, mount_zeta=0.15, loose=True)


def _phone_rear_seat():
    return Sensor("phone", "body", x=-0.55, y=-0.35, h=-0.05, yaw_deg=18.0, pitch_deg=-9.0,
                  roll_deg=2.0, description="phone lying screen up on the rear seat cushion "
                  "(right), top pointing forward and 18° to the left; cushion slopes 9° back",
                  **FOAM)


def _bump(shape, height, length, **kw):
    return dict(shape=shape, height_m=height, length_m=length, **kw)


#: the trapezoid's ramp length (m): a missing input; swept openly, and no plausible value brings
#: its row inside, so the earlier assumption stays (calibration.NOT_CALIBRATED)
_RAMP = SWEPT["trapezoid_ramp"]["chosen"]


def scenarios() -> list[Scenario]:
    """Every shipped recording, in generation order."""
    out = [
        Scenario("viet_dung_2025_trapezoid_30kmh", "viet_dung_2025", "trapezoid_30kmh",
                 "phyphox", SUV, 30.0,
                 _bump("trapezoid", 0.15, 0.20, ramp_m=_RAMP,
                       plateau_m=round(0.20 - 2 * _RAMP, 3)),
                 "both", 20.0, 9.8, (_phone_rear_seat(),), seed=2025_01,
                 notes="Viet Dung 2025 Sec. 4.1: trapezoidal bump 20 cm wide, 15 cm high, "
                       "30 km/h, iDynamics phone on the rear seat; the ramp/plateau split is "
                       f"not given: ramps {_RAMP:g} m assumed (a sweep of its plausible range "
                       "found no value that brings this recording's row inside); the SUV's "
                       "jounce clearance CALIBRATED on the semi-sine's row; see "
                       "published_comparison"),
        Scenario("viet_dung_2025_semisine_30kmh", "viet_dung_2025", "semisine_30kmh",
                 "phyphox-zip", SUV, 30.0, _bump("half-sine", 0.10, 0.30), "both", 20.0, 9.6,
                 (_phone_rear_seat(),), seed=2025_02,
                 notes="Viet Dung 2025 Sec. 4.2: semi-sine bump 30 cm wide, 10 cm high, "
                       "30 km/h; written as a phyphox zipped export; the SUV's jounce "
                       "clearance (no source) CALIBRATED on this recording's comparison row, "
                       "see published_comparison"),
    ]
    # The Skoda paper's "rear axle" points x_TL, x_TP (Figs 9-11) are on the BODY above the
    # rear axle: what its simulation reports for them is "the back of the vehicle" (Sec. 5),
    # a force-to-acceleration ratio of 290-370 kg (2914 N / 0.81 g ...: the sprung mass over the
    # rear axle, not its 2 x 13.6 kg axle), and Fig. 14 finds measured and simulated within
    # 22 %, which an accelerometer on the unsprung axle (several g over a 5 cm threshold)
    # could not be.  So the generator's sensors sit on the body at the rear wheel centres'
    # x, y (the rear suspension towers), a rigid mount.
    rear_x, rear_h = -SMALL.b, SMALL.wheel_radius - SMALL.h_cg
    skoda_sensors = (
        Sensor("rear_axle_left", "body", x=rear_x, y=SMALL.track_rear / 2, h=rear_h,
               pitch_deg=3.0, roll_deg=1.0,
               description="accelerometer on the body above the rear axle, driver side (left), "
                           "z up"),
        Sensor("rear_axle_right", "body", x=rear_x, y=-SMALL.track_rear / 2, h=rear_h,
               pitch_deg=-2.0, roll_deg=-1.5,
               description="accelerometer on the body above the rear axle, passenger side "
                           "(right), z up"),
        Sensor("pelvis", "pelvis", **SEAT_SKODA_PASSENGER, h=-0.05, yaw_deg=4.0,
               pitch_deg=-6.0,
               description="seat-pad accelerometer under the pelvis of the passenger behind "
                           "the driver"),
        Sensor("head", "head", **SEAT_SKODA_PASSENGER, h=0.55, yaw_deg=-3.0, pitch_deg=5.0,
               description="head-band accelerometer of the same passenger"),
    )
    # The PZ-60/5's length in the driving direction is Tab. 2's "Rollover length 64" (cm;
    # the table's units are misprinted as m): "rollover length" renders the Polish "długość
    # przejazdu", the length a wheel rolls over, the 60 of "PZ-60/5" (60 cm nominal, 5 cm
    # high); Tab. 2's "Width 50" is the module's width across the road.  (Up to version 1.1
    # the generator took the 50 cm width as the length.)
    for v in (10, 20, 30):
        for run in (1, 2, 3):
            out.append(Scenario(
                f"skoda_half_car_{v}kmh_run{run}", "skoda_half_car", f"pz60_{v}kmh_run{run}",
                "generic", SMALL, float(v), _bump("1-cos", 0.05, 0.64), "both", 8.0, 2.5,
                skoda_sensors, seed=2002_000 + 10 * v + run, road_class="B",
                speed_scatter=0.04,
                notes="Skoda paper (seed 002), Figs 9-11: PZ-60/5 rubber threshold, 5 cm high "
                      "1-cos (Eq. 1), 0.64 m long in the driving direction (Tab. 2 'Rollover "
                      "length 64', in cm; its 'Width 50' is across the road); three "
                      "runs per speed with the speed held only to about ±4 %; the passenger "
                      "seat L_4 = 1.005 m behind the CG (Tab. 3); the rear sensors on the body "
                      "above the rear axle (Sec. 5: 'the back of the vehicle')"))
    out += [
        Scenario("comsol_full_car_rect_36kmh", "comsol_full_car", "rectangular_left_36kmh",
                 "sensor-logger", SMALL, 36.0, _bump("rectangle", 0.05, 0.50), "left", 12.0,
                 5.0, (Sensor("phone", "body", x=0.10, y=0.37, h=-0.05, yaw_deg=-8.0,
                              pitch_deg=-12.0, roll_deg=1.0,
                              description="phone screen up on the front-left seat cushion",
                              **FOAM),),
                 seed=2001_36,
                 notes="COMSOL full-car paper (seed 001): rectangular bump under the left "
                       "wheels only at 36 km/h; 5 cm x 0.50 m assumed (bump size not in the "
                       "extracted text); Sensor Logger TotalAcceleration.csv layout"),
        Scenario("atepor_2020_circular_hump_20kmh", "atepor_2020", "circular_hump_20kmh",
                 "physics-toolbox", SMALL, 20.0, _bump("circular arc", 0.10, 2.0), "both",
                 12.0, 5.0, (Sensor("phone", "body", x=0.95, y=0.0, h=0.25, yaw_deg=4.0,
                                    pitch_deg=-72.0, roll_deg=-3.0,
                                    description="phone upright (portrait) in a dashboard "
                                                "holder, screen facing the driver",
                                    **HOLDER),),
                 seed=2020_20,
                 notes="Atepor 2020 Tab. 2 circular hump, H = 0.1 m, L = 2 m, at 20 km/h"),
        Scenario("singh_2023_bump_50kmh", "singh_2023", "bump_0p10m_50kmh", "sensorlog", LIGHT,
                 50.0, _bump("1-cos", 0.10, 1.5), "both", 12.0, 5.0,
                 (Sensor("phone", "body", x=0.35, y=0.0, h=-0.15, yaw_deg=90.0, pitch_deg=-20.0,
                         description="iPhone in the centre-console tray, top pointing left, "
                                     "its top end raised 20°", **RUBBER_MAT),),
                 seed=2023_50,
                 notes="Singh 2023: 0.10 m bump at 50 km/h; 1-cos shape 1.5 m long assumed "
                       "(the paper's bump length is not given in the extracted text)"),
    ]
    return out



def simulate_all(scs=None):
    """Run every scenario (batched).  Returns a list of dicts per scenario with
    ``channels`` {sensor name: (t (n,), a (n, 3) sensor frame)}, ``speed`` (t, v),
    ``info`` and ``seat`` (t, z, ż): the body's heave and its rate at the occupant's seat
    point from rest, record time t (negative during the settling)."""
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
        res, peaks = {}, {}
        for j, sensor in enumerate(sc.sensors):
            R, f = chans[sensor.name]
            # axle accelerometers are not phones: a ±16 g part (same noise), as used on axles
            m_j = replace(mems, range_g=16.0) if sensor.kind == "wheel" else mems
            mount = (sensor.mount_hz, sensor.mount_zeta) if sensor.mount_hz else None
            loose = 2 if sensor.loose else None      # the sensor's z axis is the normal
            a = measure(f, t, ts, m_j, R, sc.fs, np.random.default_rng([sc.seed, 11, j]),
                        mount=mount, loose_axis=loose)
            res[sensor.name] = (ts, a)
            # what the sensor feels vertically, noise-free (vehicle frame, static part
            # removed): compared with the published ranges in the sidecar
            if loose is None:
                fz = sensor_chain(f, DT, m_j, mount)[:, 2]
            else:                                    # the loose contact acts along its normal
                fz = (sensor_chain(f @ R.T, DT, m_j, mount, loose) @ R)[:, 2]
            fz = fz - np.median(fz)
            peaks[sensor.name] = {"peak_abs_m_s2": float(np.abs(fz).max()),
                                  "max_m_s2": float(fz.max()), "min_m_s2": float(fz.min()),
                                  "peak_to_peak_g": float((fz.max() - fz.min()) / G0)}
        lift = bool((FT[b, sl] <= -batch.F0[b] + 1e-9).any())
        comp = X[b, sl, 3:7] - (X[b, sl, 0:1] - batch.X[b] * X[b, sl, 1:2]
                                + batch.Y[b] * X[b, sl, 2:3])
        stops = bool((comp > batch.cl_j[b, 0]).any())
        info = dict(d.info, engine_rpm=round(rpm, 1), tyre_lift_off=lift,
                    bump_stop_contact=stops)
        seat = (X[b, :, 0] - batch.xs[b] * X[b, :, 1] + batch.ys[b] * X[b, :, 2],
                X[b, :, 10] - batch.xs[b] * X[b, :, 11] + batch.ys[b] * X[b, :, 12])
        out.append({"scenario": sc, "channels": res, "peaks": peaks,
                    "speed": (t - t[0], dsl.v[::2][: t.size]),
                    "info": info, "seat": (t_step - t[0], *seat)})
    return out



__all__ = ["SEAT_REAR_LEFT", "SEAT_REAR_RIGHT", "SEAT_SKODA_PASSENGER", "Scenario", "scenarios",
           "simulate_all"]
