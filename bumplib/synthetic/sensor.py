"""Sensors on the virtual car: where and how they are mounted, the specific force they feel,
and the phone's measurement chain (mount compliance, anti-alias filter, MEMS errors, clock)."""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import signal

from ..constants import STANDARD_GRAVITY as G0
from .vehicle import Vehicle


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

    ``mount_hz``, ``mount_zeta``: the compliance between the sensor and the point it is
    attached to (a phone lying on seat foam, clipped in a dashboard holder, on a rubber mat),
    a single-degree-of-freedom mount of that natural frequency and damping ratio; ``None``:
    rigid (an accelerometer glued or screwed on).

    ``loose``: the sensor lies unrestrained on its mount (a phone on a seat cushion or in a
    tray): the mount pushes along the sensor's z axis (the normal) but cannot pull, so the
    normal reading never falls below zero (free fall) — see :func:`loose_mount`.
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
    mount_hz: float | None = None
    mount_zeta: float = 0.2
    loose: bool = False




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
    lpf_hz: float = 40.0               # anti-alias low-pass, 2nd order Butterworth: the
    #                                    BMI160's "normal" filter, 3 dB at 0.405 x ODR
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


def mount_filter(x, dt: float, f_n: float, zeta: float) -> np.ndarray:
    """Absolute-acceleration transmissibility of a mount (base-excited single degree of
    freedom), H(s) = (2ζω s + ω²) / (s² + 2ζω s + ω²), applied to the columns of ``x``
    (their change from the first sample) on a uniform grid of step ``dt`` (bilinear
    transform; the grid is fine, 500 Hz, so its frequency warping is negligible)."""
    w = 2 * math.pi * f_n
    z, p, k = signal.bilinear_zpk([-w / (2 * zeta)], np.roots([1, 2 * zeta * w, w * w]),
                                  2 * zeta * w, fs=1 / dt)
    sos = signal.zpk2sos(z, p, k)
    return signal.sosfilt(sos, x - x[0], axis=0) + x[0]


def loose_mount(f_b, dt: float, f_n: float, zeta: float) -> np.ndarray:
    """Normal specific force (m/s²) of a sensor lying loose on a compliant mount whose own
    normal specific force is ``f_b`` (N,) on a uniform grid of step ``dt``.

    The mount is the spring-damper of :func:`mount_filter` (ω = 2π f_n, ζ) that cannot pull
    (Newton's second law for a body resting on a surface: the contact force is never
    tensile; the same rule as the generator's tyres): with e the mount's compression,
    f = max(ω² e + 2ζω ė, 0) and ë = f_b − f.  When f stays positive this is exactly the
    linear mount; when the mount drops away faster than gravity the sensor flies (f = 0)
    and lands again.  Fixed-step RK4 (ω dt = 0.25 at 20 Hz and 500 Hz), the input linear
    between grid points."""
    w = 2 * math.pi * f_n
    c, k = 2 * zeta * w, w * w
    f_b = np.asarray(f_b, float)
    e, ed = f_b[0] / k, 0.0
    out = np.empty_like(f_b)

    def acc(e_, ed_, fb_):
        return fb_ - max(k * e_ + c * ed_, 0.0)

    for i in range(f_b.size):
        out[i] = max(k * e + c * ed, 0.0)
        if i == f_b.size - 1:
            break
        f0, f1 = f_b[i], f_b[i + 1]
        fm = 0.5 * (f0 + f1)
        a1 = acc(e, ed, f0)
        a2 = acc(e + 0.5 * dt * ed, ed + 0.5 * dt * a1, fm)
        a3 = acc(e + 0.5 * dt * (ed + 0.5 * dt * a1), ed + 0.5 * dt * a2, fm)
        a4 = acc(e + dt * (ed + 0.5 * dt * a2), ed + dt * a3, f1)
        e, ed = (e + dt * ed + dt * dt / 6 * (a1 + a2 + a3),
                 ed + dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4))
    return out


def sensor_chain(f, dt: float, mems: MEMS, mount: tuple | None = None,
                 loose_axis: int | None = None) -> np.ndarray:
    """The noise-free part of what a sensor reads: the specific force ``f`` (N, 3) on a
    uniform grid of step ``dt`` through the mount's compliance (``mount`` = (natural
    frequency Hz, damping ratio), None: rigid) and the accelerometer's anti-alias filter.
    ``loose_axis``: the column normal to a mount the sensor lies loose on; where the linear
    mount would pull on it, that column follows :func:`loose_mount` instead (elsewhere the
    two are the same motion, and the linear filter's result is kept)."""
    if mount is not None:
        lin = mount_filter(f, dt, *mount)
        if loose_axis is not None and lin[:, loose_axis].min() < 0.0:
            lin[:, loose_axis] = loose_mount(f[:, loose_axis], dt, *mount)
        f = lin
    sos = signal.butter(2, mems.lpf_hz, fs=1 / dt, output="sos")
    return signal.sosfilt(sos, f - f[0], axis=0) + f[0]


def measure(f, t, ts, mems: MEMS, R, fs, rng, mount: tuple | None = None,
            loose_axis: int | None = None):
    """Sensor readings at times ``ts``: rotate into the sensor frame, the mount's compliance
    (``mount`` = (natural frequency Hz, damping ratio), None: rigid), the accelerometer's
    anti-alias low-pass, scale error, bias, white noise (density × sqrt(fs/2)),
    quantisation and range clipping.

    f (N, 3) specific force in the vehicle frame on the uniform grid t (s).  Returns
    a (n, 3) in m/s² in the sensor frame.
    """
    fsn = sensor_chain(f @ R.T, t[1] - t[0], mems, mount, loose_axis)
    a = np.column_stack([np.interp(ts, t - t[0], fsn[:, j]) for j in range(3)])
    bias = mems.bias_mg * 1e-3 * G0 * rng.uniform(-1, 1, 3)
    scale = 1 + mems.scale_error * rng.uniform(-1, 1, 3)
    sigma = mems.noise_density_ug * 1e-6 * G0 * math.sqrt(fs / 2)
    a = a * scale + bias + sigma * rng.standard_normal(a.shape)
    top = mems.range_g * G0
    a = np.clip(np.round(a / mems.lsb), -2 ** (mems.bits - 1), 2 ** (mems.bits - 1) - 1)
    return np.clip(a * mems.lsb, -top, top)


__all__ = ["MEMS", "PHONE_FROM_SENSOR", "Sensor", "forward_axis", "loose_mount", "measure",
           "mount_filter",
           "mount_matrix", "sample_times", "sensor_chain", "specific_force"]
