"""Identify a car from one bump crossing: an equivalent quarter car fitted to a recording.

The model (what is fitted) is the body of the equivalent quarter car of
:mod:`bumplib.equivalent_quarter_car` — ride frequency f, damping ratio ζ, a wheel of typical
proportions — carried over the bump the user describes, once for the front axle and once, a
delay τ later, for the rear axle::

      a_model(t) = A_f y(t − t_f) + A_r y(t − t_f − τ),     τ = wheelbase / v

with y(t) the body acceleration of that quarter car whose tyre reaches the bump at t = 0
(:func:`~bumplib.equivalent_quarter_car.body_response`).

Both the recording and the model are low-passed (zero phase, ``lowpass_hz``) before they
are compared, so the wheel hop, the seat and the phone's mount, which the quarter car does
not have, do not enter the fit.  A_f and A_r are solved by linear least squares for every
trial of the nonlinear parameters (variable projection); f, ζ, t_f and τ (or the speed v,
when the wheelbase is given) by ``scipy.optimize.least_squares`` from the best point of a
coarse grid.  The speed comes from GPS when the file has it (τ is still fitted, and
``wheelbase`` is estimated as v τ, or, when given, checked against it), else from τ and the
wheelbase the user gives; the result says which.  Two uncertainties are reported.  ``std``:
the fit's Jacobian standard errors, the residual variance counted over the effectively
independent samples (2 ``lowpass_hz`` per second); they say how well this record pins the
equivalent quarter car, not how far that is from the car.  ``accuracy``: the method's error
measured on synthetic drives with known truth (:data:`ACCURACY`, :mod:`bumplib.validation`),
2-4 times larger, and the one to quote; given only for a crossing like those it was measured
on (:data:`ACCURACIES`: gentle 1-cos bumps, and speed bumps and humps), else
``accuracy_not_measured`` says why not.

By default (``two_frequencies=True``) the front and rear axles have their own frequencies
(f_f, f_r): a car has two body ride modes, and where front and rear impacts separate their body
responses are the front- and rear-axle ride modes, which together with the wheelbase give the
bounce and pitch of the car.  ``two_frequencies=False`` fits one frequency for both, a
compromise weighted by where the phone lies wherever the two responses overlap; it is kept
because it has one parameter less, and it is validated too.  Why two is the default: on the
96 seeded drives of :mod:`bumplib.validation` (development, test and fresh seeds) the 90th
percentile of the errors is 4.1 % against 5.5 % (frequency) and 16.7 % against 21.4 % (damping
ratio), and with the road's roughness switched off only the two-frequency fit is within
5 % / 20 % in every one of the 72 development and test drives (tests/test_identify.py).
The two-frequency fit starts from the one-frequency one, the same model with f_r = f_f, so
its residual is never the larger of the two.

Nothing here knows the synthetic generator (``bumplib.synthetic``), which is a nonlinear full
car with an occupant, tyre enveloping, roughness and a phone sensor model: that is what the
tests identify.
"""
from __future__ import annotations

import inspect
import math
import warnings
from dataclasses import dataclass, field

import numpy as np
import pandas as pd
from scipy import optimize, signal

from .equivalent_quarter_car import (
    BUMP_SHAPES,
    LIFT_OFF_UNLOADING,
    MASS_RATIO,
    MODEL_DT,
    TYRE_RATIO,
    body_mode,
    body_response,
    bump_profile,
    described_bump,
    quarter_car_poles,
    tyre_path,
    tyre_unloading,
)
from .recordings.processing import detect_bump, require_duration

#: How accurate the fit is, measured (not derived): per estimator, the 90th percentile of the
#: relative errors (0.05 = 5 %) on 48 synthetic development drives with known truth
#: (bumplib.validation: seeds 1000-1047, per-seed errors in data/validation/identify_errors.csv;
#: their coverage checked on other seeds in tests/test_identify.py).  It is the error of the
#: method, the fit's standard errors are not: those count only what the residual can tell,
#: and were 2-4 times smaller than the actual errors on these drives.  Valid for the default
#: options, a gentle bump and a smooth (ISO 8608 class A) road; a real car, a rougher road or
#: a wheel leaving the road make it worse.  The frequency's is that of ``f_ride_mean_hz``;
#: the speed's applies when the speed came from the impact delay and the wheelbase.
ACCURACY = {
    "one frequency": {"f_body_hz": 0.05506, "zeta": 0.2044, "speed_m_s": 0.01593},
    "two frequencies": {"f_body_hz": 0.04412, "zeta": 0.1668, "speed_m_s": 0.02088},
}
#: the share of the development drives within ACCURACY
ACCURACY_LEVEL = 0.9
#: the crossings ACCURACY was measured on (the generator's draws,
#: bumplib.synthetic.cases.identification_case): a 1-cos bump 5-10 cm high and 0.8-3 m
#: long, crossed at 15-40 km/h (SI: m, m/s).  Outside them identify gives the accuracy of the
#: wider ACCURACY_BUMPS_DOMAIN, and outside that none, only the fit's standard errors, and
#: says why: at walking pace (5 km/h) the body barely swings (the delay and the speed were
#: still found on three seeded drives, the damping ratio was off by 28-77 %), and a bump
#: shorter, higher or of another shape was not tried.
ACCURACY_DOMAIN = {"shape": ("1-cos",), "height_m": (0.05, 0.10), "length_m": (0.8, 3.0),
                   "speed_m_s": (15.0 / 3.6, 40.0 / 3.6)}
#: The same for the speed bumps and humps people cross: the 90th percentile of the errors on
#: 48 other development drives (bumplib.validation: bumplib.synthetic.cases.bump_case, seeds
#: 4000-4047, data/validation/identify_errors_bumps.csv; coverage on 24 more in
#: tests/test_identify_bumps.py),
#: the same cars and phones over four shapes of bump (ACCURACY_BUMPS_DOMAIN).  Larger: a slow
#: crossing of a bump longer than the wheelbase runs the two axle impacts into each other
#: (one drive, 9 km/h over 3.5 m, had its speed 3.8 times too high), and a high bump at speed
#: lifts a wheel.  Here one frequency was the better estimator; the default stays the one
#: chosen on the gentle bumps.
ACCURACY_BUMPS = {
    "one frequency": {"f_body_hz": 0.06194, "zeta": 0.1754, "speed_m_s": 0.02533},
    "two frequencies": {"f_body_hz": 0.07895, "zeta": 0.2170, "speed_m_s": 0.03298},
}
#: the crossings ACCURACY_BUMPS was measured on: four shapes, 5-12 cm high, 0.3-4 m long,
#: 8-40 km/h (bumplib.synthetic.cases.bump_case; SI units)
ACCURACY_BUMPS_DOMAIN = {"shape": ("1-cos", "half-sine", "trapezoid", "circular arc"),
                         "height_m": (0.05, 0.12), "length_m": (0.3, 4.0),
                         "speed_m_s": (8.0 / 3.6, 40.0 / 3.6)}
#: the measured accuracies, the narrowest domain first: identify gives the first whose domain
#: holds the crossing (label, name in this module, accuracy, domain)
ACCURACIES = (("gentle 1-cos bumps", "ACCURACY", ACCURACY, ACCURACY_DOMAIN),
              ("speed bumps and humps", "ACCURACY_BUMPS", ACCURACY_BUMPS,
               ACCURACY_BUMPS_DOMAIN))

@dataclass(frozen=True)
class Identification:
    """What one crossing says about the car (SI units; ``std``: standard errors)."""

    f_body_hz: float
    zeta: float
    speed_m_s: float
    t_front_s: float
    delay_s: float
    amp_front: float
    amp_rear: float
    speed_source: str
    wheelbase_m: float
    f_rear_hz: float | None = None
    std: dict = field(default_factory=dict)
    residual_rms: float = float("nan")
    signal_rms: float = float("nan")
    window_s: tuple = (float("nan"), float("nan"))
    assumptions: tuple = ()
    #: the height of the bump the user described (m): the amplitudes are relative to it
    bump_height_given_m: float = float("nan")
    #: the method's measured accuracy (relative, :data:`ACCURACY`) for this estimator; keys
    #: ``f_ride_mean_hz``, ``zeta`` and (speed from the impact delay only) ``speed_m_s``
    accuracy: dict = field(default_factory=dict)
    #: why ``accuracy`` is empty, in plain words (the crossing is outside every domain of
    #: :data:`ACCURACIES`, or the options are not the defaults); () when it is given
    accuracy_not_measured: tuple = ()
    #: which measured accuracy ``accuracy`` is (:data:`ACCURACIES`), e.g.
    #: "bumplib.identify.ACCURACY, gentle 1-cos bumps"
    accuracy_source: str = ""
    #: :func:`tyre_unloading` of the fitted quarter car over the described bump (the larger
    #: of front and rear): at or above :data:`LIFT_OFF_UNLOADING` a wheel may have left the road
    tyre_unloading: float = float("nan")

    @property
    def wheel_may_have_lifted(self) -> bool:
        return bool(self.tyre_unloading >= LIFT_OFF_UNLOADING)

    @property
    def speed_kmh(self) -> float:
        return self.speed_m_s * 3.6

    @property
    def f_ride_mean_hz(self) -> float:
        """The mean of the front- and rear-axle ride-mode frequencies (Hz): with
        ``two_frequencies=True`` the mean of the two fitted body modes, else the one fitted
        (``f_body_hz``).  A car has two body ride modes; where the front and rear responses
        overlap (a bump longer than a few tenths of the wheelbase, or a slow crossing) one
        frequency for both is a compromise weighted by where the phone lies, the two-frequency
        fit is not (tests/test_identify.py)."""
        return self.f_body_hz if self.f_rear_hz is None else 0.5 * (self.f_body_hz
                                                                    + self.f_rear_hz)

    @property
    def bump_height_m(self) -> float:
        """Equivalent bump height (A_f + A_r) x the described height (m): the amplitudes are
        relative to the response to the described bump, and for a phone at the centre of
        gravity of a car whose front and rear ride modes are uncoupled they add up to 1 when
        the bump is as described; elsewhere the lever arms weight them."""
        return (self.amp_front + self.amp_rear) * self.bump_height_given_m

    def to_frame(self) -> pd.DataFrame:
        """One row per quantity: value, standard error, unit."""
        rows = [("body (heave) natural frequency" if self.f_rear_hz is None else
                 "front-axle ride frequency", self.f_body_hz, self.std.get("f_body_hz"), "Hz"),
                ("damping ratio", self.zeta, self.std.get("zeta"), "-"),
                (f"speed ({self.speed_source})", self.speed_kmh,
                 None if self.std.get("speed_m_s") is None else 3.6 * self.std["speed_m_s"],
                 "km/h"),
                ("front-rear impact delay", self.delay_s, self.std.get("delay_s"), "s"),
                ("wheelbase" + (" (given)" if "wheelbase" not in self.std else " (from GPS "
                                "speed and the delay)"), self.wheelbase_m,
                 self.std.get("wheelbase"), "m"),
                ("front-axle amplitude A_f", self.amp_front, None, "-"),
                ("rear-axle amplitude A_r", self.amp_rear, None, "-"),
                ("equivalent bump height (A_f + A_r) x described", self.bump_height_m, None,
                 "m"),
                ("tyre unloading (share of the static load)", self.tyre_unloading, None, "-")]
        if self.f_rear_hz is not None:
            rows.insert(1, ("rear-axle ride frequency", self.f_rear_hz,
                            self.std.get("f_rear_hz"), "Hz"))
            rows.insert(2, ("mean ride frequency (front, rear)", self.f_ride_mean_hz, None,
                            "Hz"))
        acc = self.accuracy
        validated = {"body (heave) natural frequency": "f_ride_mean_hz",
                     "mean ride frequency (front, rear)": "f_ride_mean_hz",
                     "damping ratio": "zeta", f"speed ({self.speed_source})": "speed_m_s"}
        rows = [r[:3] + ((acc[validated[r[0]]] * r[1]) if validated.get(r[0]) in acc
                         else None,) + r[3:] for r in rows]
        acc_col = f"accuracy ({ACCURACY_LEVEL:.0%})"
        df = pd.DataFrame(rows, columns=["quantity", "value", "std", acc_col, "unit"])
        df[["std", acc_col]] = df[["std", acc_col]].astype(float)     # None: NaN, not a value
        return df.set_index("quantity")

    def describe(self) -> str:
        """The result in plain words."""
        s = self.std

        def pm(k, scale=1.0):
            return f" ± {scale * s[k]:.2g}" if s.get(k) is not None else ""

        freq = (f"body natural frequency {self.f_body_hz:.3g} Hz{pm('f_body_hz')}"
                if self.f_rear_hz is None else
                f"front/rear ride frequencies {self.f_body_hz:.3g}{pm('f_body_hz')} / "
                f"{self.f_rear_hz:.3g}{pm('f_rear_hz')} Hz")
        text = (f"{freq}, damping ratio {self.zeta:.2g}{pm('zeta')}, speed "
                f"{self.speed_kmh:.3g} km/h{pm('speed_m_s', 3.6)} ({self.speed_source}); "
                f"front axle at the bump at t = {self.t_front_s:.2f} s, rear axle "
                f"{self.delay_s:.3f} s later; the fit leaves {self.residual_rms:.2g} m/s² "
                f"r.m.s. of a {self.signal_rms:.2g} m/s² signal (both low-passed)")
        if self.wheel_may_have_lifted:
            text += (f"; a wheel may have left the road: over the bump described, the "
                     f"fitted quarter car's tyre load drops by {self.tyre_unloading:.2g} times "
                     f"its static load (it leaves the road at 1; warned from "
                     f"{LIFT_OFF_UNLOADING:g}), so the car was not linear there and the "
                     "damping ratio can be off by more than the method's accuracy")
        if self.accuracy:
            a = self.accuracy
            names = {"f_ride_mean_hz": "frequency", "zeta": "damping ratio",
                     "speed_m_s": "speed"}
            text += ("; the ± are the fit's standard errors: the method's own accuracy, "
                     "measured on synthetic drives with known truth, is ±"
                     + ", ±".join(f"{100 * a[k]:.2g} % ({names[k]})" for k in names if k in a)
                     + f" in {ACCURACY_LEVEL:.0%} of them ({self.accuracy_source}), and "
                     "worse on a real car")
        elif self.accuracy_not_measured:
            text += ("; the ± are the fit's standard errors, which say how well this record "
                     "pins the model, not how far it is from the car: the method's accuracy "
                     "was not measured for a crossing like this one: "
                     + ", ".join(self.accuracy_not_measured)
                     + " (bumplib.identify.ACCURACIES)")
        return text


def _bump_height(profile) -> float:
    """The highest point of a bump's profile (m)."""
    return float(np.max(profile.height(np.linspace(*profile.extent, 401))))


def outside_accuracy_domain(bump, speed_m_s: float, dom: dict = ACCURACY_DOMAIN) -> list:
    """Why a crossing of ``bump`` (a dict as :func:`identify` takes, or a
    :class:`bumplib.roads.Profile`) at ``speed_m_s`` is outside the domain ``dom``
    (:data:`ACCURACY_DOMAIN`, :data:`ACCURACY_BUMPS_DOMAIN`), in plain words; empty when it
    is inside."""
    if isinstance(bump, dict):
        shape, height, length = bump["shape"], bump["height_m"], bump["length_m"]
    else:
        placed = [c for c in bump.components if hasattr(c, "shape")]
        shape = placed[0].shape.name if len(placed) == 1 else "profile of several parts"
        height, length = _bump_height(bump), bump.extent[1] - bump.extent[0]
    why = []
    if shape not in dom["shape"]:
        why.append(f"a {shape} bump (measured: {', '.join(dom['shape'])})")
    for name, value, unit, scale in (("high", height, "cm", 100), ("long", length, "m", 1),
                                     ("speed", speed_m_s, "km/h", 3.6)):
        key = {"high": "height_m", "long": "length_m", "speed": "speed_m_s"}[name]
        lo, hi = dom[key]
        if not lo * (1 - 1e-9) <= value <= hi * (1 + 1e-9):
            what = (f"{scale * value:.3g} {unit} {name}" if name != "speed" else
                    f"crossed at {scale * value:.3g} {unit}")
            why.append(f"{what} (measured: {scale * lo:.3g}-{scale * hi:.3g} {unit})")
    return why


#: the wheelbases cars and vans have (m): a city car's 1.8 m to a long van's 4.5 m
PLAUSIBLE_WHEELBASE_M = (1.8, 4.5)
#: how far the wheelbase implied by a known speed and the fitted delay may be from the one
#: given before identify warns: several times the delay fit's own error (bumplib.validation:
#: the speed from the delay within 2.1 % in 90 % of the drives) and a phone GPS's 1-3 %
WHEELBASE_TOLERANCE = 0.15


#: the crossing speeds searched when the speed comes from the impact delay (m/s): walking
#: pace over a hump (0.8 m/s, 3 km/h; a 2.7 m wheelbase then takes 3.4 s) to 108 km/h
SEARCHED_SPEED_M_S = (0.8, 30.0)
#: with the speed known, delays are searched up to this wheelbase / speed (s): beyond the
#: longest plausible wheelbase, so that a wrong speed shows as an implausible one
SEARCHED_DELAY_WHEELBASE_M = 1.25 * PLAUSIBLE_WHEELBASE_M[1]


class SpeedWarning(UserWarning):
    """The speed, the wheelbase and the fitted front-rear impact delay do not fit together:
    the message says which and what to check."""


#: where the GPS speed of a crossing is read (s, from the front impact): drivers slow down for
#: a bump and speed up after it, so the speed a few seconds away is not the crossing's
GPS_WINDOW_S = (-0.25, 0.75)


def gps_speed_at(speed: pd.Series, t_bump: float, window=GPS_WINDOW_S,
                 max_gap: float = 3.0) -> float | None:
    """The GPS speed (m/s) of a crossing whose front impact is at ``t_bump`` (s): the median of
    the ``speed`` samples within ``window`` of it, else the linear interpolation between the
    fixes either side when they are at most ``max_gap`` s apart; None when there are none.
    (A phone's GPS speed is smoothed over about a second: under hard braking it lags.)"""
    fixes = speed.dropna()
    t = fixes.index.to_numpy(float)
    t0, t1 = t_bump + window[0], t_bump + window[1]
    inside = fixes[(t >= t0) & (t <= t1)]
    if len(inside):
        return float(inside.median())
    before, after = fixes[t < t0], fixes[t > t1]
    if len(before) and len(after) and after.index[0] - before.index[-1] <= max_gap:
        tc = 0.5 * (t0 + t1)
        return float(np.interp(tc, [before.index[-1], after.index[0]],
                               [before.iloc[-1], after.iloc[0]]))
    return None


def _prepare(rec, channel):
    d = rec.data if hasattr(rec, "data") else rec
    s = d[channel].dropna() if isinstance(d, pd.DataFrame) else d.dropna()
    t = s.index.to_numpy(float)
    dt = np.diff(t)
    if t.size < 10 or np.abs(dt - np.median(dt)).max() > 0.01 * np.median(dt):
        raise ValueError("identify needs a uniformly resampled record: call "
                         ".resample(100) first")
    speed = None
    if isinstance(d, pd.DataFrame) and "speed" in d.columns and d["speed"].notna().sum() >= 2:
        speed = d["speed"]
    return t, s.to_numpy(float), speed


def identify(rec, bump, wheelbase: float | None = None, speed: float | None = None,
             channel: str = "az", lowpass_hz: float = 5.0, patch: float = 0.15,
             tyre_radius: float = 0.3,
             before: float = 1.0, after: float = 3.5, two_frequencies: bool = True,
             t_bump: float | None = None) -> Identification:
    """Fit the equivalent quarter car to the vertical acceleration of one crossing.

    ``rec``: a :class:`~bumplib.recordings.Recording` (vehicle frame, gravity removed,
    resampled) or a DataFrame/Series indexed by time.  ``bump``: a
    :class:`bumplib.roads.Profile` or a dict ``{"shape", "height_m", "length_m"}`` (as in a
    sidecar).  ``speed`` (m/s): known speed; default the record's ``speed`` column (GPS)
    near the bump, if any.  ``wheelbase`` (m): needed when the speed is unknown.
    ``before``/``after``: the fit window around the front impact and after the rear one
    (s).  ``t_bump``: where to look (s); default :func:`detect_bump`.
    """
    t, y, sp_col = _prepare(rec, channel)
    bump_spec = bump
    if isinstance(bump, dict):
        bump = described_bump(bump)
    bump_h = _bump_height(bump)
    assumptions = [f"quarter car over a {bump.extent[1] - bump.extent[0]:.3g} m long bump, "
                   f"tyre radius {tyre_radius:g} m, contact patch {patch:g} m",
                   f"fit below {lowpass_hz:g} Hz"]
    if t_bump is None:
        t_bump = detect_bump(pd.Series(y, index=t)).t_start
    source = "given"
    if speed is None and sp_col is not None:
        speed = gps_speed_at(sp_col, t_bump)
        if speed is not None:
            source = "GPS"
    if speed is None and wheelbase is None:
        raise ValueError("the speed is unknown (no GPS speed in the file) and no wheelbase "
                         "was given: pass wheelbase=<m> (the speed then follows from the "
                         "delay between the front- and rear-axle impacts) or speed=<m/s>")
    if speed is not None and not (0.5 < speed < 60):
        raise ValueError(f"speed = {speed!r} m/s is not a plausible crossing speed "
                         "(0.5-60 m/s); give it in m/s")
    if speed is None:
        source = "front-rear delay and the given wheelbase"
    require_duration(pd.Series(y, index=t), before + after + 1.0,
                     "identifying the car (a window around both axle impacts)")
    fs = 1 / float(t[1] - t[0])
    sos = signal.butter(4, lowpass_hz, fs=fs, output="sos")
    y_lp = signal.sosfiltfilt(sos, y - np.median(y))
    fit_dt = 1 / (4 * lowpass_hz)
    sos_m = signal.butter(4, lowpass_hz, fs=1 / MODEL_DT, output="sos")

    def unpack(p):
        f_f, rest = p[0], p[1:]
        f_r = None
        if two_frequencies:
            f_r, rest = rest[0], rest[1:]
        zeta, t_f, tau = rest
        v = speed if speed is not None else wheelbase / tau
        return f_f, (f_f if f_r is None else f_r), zeta, t_f, tau, v

    def basis(p, tg):
        f_f, f_r, zeta, t_f, tau, v = unpack(p)
        tm = np.arange(-before - 1.0, (tg[-1] - t_f) + 1.0, MODEL_DT)
        cols = []
        for f_, shift in ((f_f, 0.0), (f_r, tau)):
            resp = body_response(tm, f_, zeta, v, bump, patch, tyre_radius)
            resp = signal.sosfiltfilt(sos_m, resp)
            cols.append(np.interp(tg - t_f - shift, tm, resp, left=0.0))
        return np.column_stack(cols)

    def residual(p, tg, obs):
        B = basis(p, tg)
        amp, *_ = np.linalg.lstsq(B, obs, rcond=None)
        return B @ amp - obs, amp

    def fit_window(t0, t1):
        tg = np.arange(max(t0, t[0]), min(t1, t[-1]), fit_dt)
        return tg, np.interp(tg, t, y_lp)

    # coarse search in two stages, every trial cheap because a response computed once is
    # only shifted in time: (1) the delay τ (or the speed) and the front impact time t_f for
    # a typical car (1.3 Hz, ζ = 0.3; the impacts' shape is set mostly by the bump), (2) the
    # frequency and damping at that τ and t_f; then least squares on all of them
    # τ is fitted even when the speed and the wheelbase are both known: fixing it at
    # wheelbase / v leaves the model no way to take up its timing errors (the tyre's path,
    # the phone's lever arm), and on the 96 seeded drives that fit was worse (two
    # frequencies: 90th-percentile errors 6.1-6.2 % / 15-26 % against 4.3-4.8 % / 14-18 %
    # with τ free, frequency errors up to 19 %); with τ free the validated accuracy holds
    # (tests/test_identify.py)
    if speed is not None:       # delays from a short wheelbase at speed to a long one, slowly
        taus = np.exp(np.arange(np.log(0.08), np.log(max(1.6, SEARCHED_DELAY_WHEELBASE_M
                                                         / speed)), 0.05))
    else:
        taus = wheelbase / np.exp(np.arange(np.log(SEARCHED_SPEED_M_S[0]),
                                            np.log(SEARCHED_SPEED_M_S[1]), 0.05))
    t_fs = t_bump + np.arange(-0.3, 0.3001, 0.02)
    tg, obs = fit_window(t_bump - before - 0.4, t_bump + 0.4 + taus.max() + after)
    tm = np.arange(-before - 1.5, tg[-1] - t_fs.min() + 1.0, MODEL_DT)

    oo = float(obs @ obs)

    def shifted_cost(resp, t_f, tau):
        """Least-squares cost with the best amplitudes (2 x 2 normal equations)."""
        c1 = np.interp(tg - t_f, tm, resp, left=0.0)
        c2 = np.interp(tg - t_f - tau, tm, resp, left=0.0)
        g11, g12, g22 = c1 @ c1, c1 @ c2, c2 @ c2
        r1, r2 = c1 @ obs, c2 @ obs
        det = g11 * g22 - g12 * g12
        if det <= 1e-12 * max(g11 * g22, 1e-300):
            return oo - (r1 * r1 / g11 if g11 > 0 else 0.0)
        return oo - (g22 * r1 * r1 - 2 * g12 * r1 * r2 + g11 * r2 * r2) / det

    def lp_response(f_, z_, v_):
        return signal.sosfiltfilt(sos_m, body_response(tm, f_, z_, v_, bump, patch, tyre_radius))

    def search(taus_, t_fs_):
        best = (np.inf, None, None)
        resp = lp_response(1.3, 0.3, speed) if speed is not None else None
        for tau_ in taus_:
            if speed is None:
                resp = lp_response(1.3, 0.3, wheelbase / tau_)
            for t_f in t_fs_:
                c = shifted_cost(resp, t_f, tau_)
                if c < best[0]:
                    best = (c, t_f, tau_)
        return best[1], best[2]

    t_f0, tau0 = search(taus, t_fs)
    if taus.size > 1:                                    # refine around the best point
        t_f0, tau0 = search(tau0 * np.exp(np.arange(-0.04, 0.0401, 0.01)),
                            t_f0 + np.arange(-0.02, 0.0201, 0.005))
    v0 = speed if speed is not None else wheelbase / tau0
    best = (np.inf, None, None)
    for f0 in np.arange(0.7, 3.01, 0.15):
        for z0 in (0.15, 0.25, 0.35, 0.5):
            resp = lp_response(f0, z0, v0)
            for t_f in t_f0 + np.arange(-0.05, 0.051, 0.01):
                c = shifted_cost(resp, t_f, tau0)
                if c < best[0]:
                    best = (c, (f0, z0, t_f))
    f0, z0, t_f0 = best[1]
    best = (best[0], [f0] + ([f0] if two_frequencies else []) + [z0, t_f0, tau0])
    p0 = np.array(best[1], float)
    # the fit window follows the best grid point: before the front impact to `after`
    # (at least 1.3 body periods) past the rear one
    tg, obs = fit_window(p0[-2] - before, p0[-2] + p0[-1] + after * max(1.0, 1.3 / p0[0]))
    lo_b = [0.3] + ([0.3] if two_frequencies else []) + [0.03, t_bump - 1.0, 0.05]
    hi_b = [5.0] + ([5.0] if two_frequencies else []) + [1.5, t_bump + 1.0,
                                                         max(2.0, 1.25 * taus.max())]

    def fun(q):
        return residual(q, tg, obs)[0]

    lo_b, hi_b = np.array(lo_b), np.array(hi_b)

    def fit_from(q0, cost=fun, lo=lo_b, hi=hi_b):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RuntimeWarning)
            return optimize.least_squares(cost, np.clip(q0, lo + 1e-9, hi - 1e-9),
                                          bounds=(lo, hi), x_scale="jac", diff_step=1e-4)

    if two_frequencies:
        # from the one-frequency fit (the same model with f_r = f_f): started at the grid
        # point instead, the fit could end worse than that nested model, with front and rear
        # frequencies split far apart where the two axles' responses overlap (seed 1032 on a
        # smooth road: 1.10 and 1.36 Hz, damping ratio 25 % high)
        one = fit_from(p0[1:], lambda q: fun(np.concatenate([q[:1], q])), lo_b[1:], hi_b[1:])
        p0 = np.concatenate([one.x[:1], one.x])
    sol = fit_from(p0)
    p = sol.x
    res, amp = residual(p, tg, obs)
    f_f, f_r, zeta, t_f, tau, v = unpack(p)
    unloading = max(tyre_unloading(f_, zeta, v, bump, patch, tyre_radius) for f_ in {f_f, f_r})
    # standard errors: the residuals are correlated (low-passed), so their variance is
    # counted over the effectively independent samples, 2 lowpass_hz per second
    n_eff = max(2.0, (tg[-1] - tg[0]) * 2 * lowpass_hz)
    s2 = float(np.sum(res ** 2)) / max(1.0, n_eff - sol.x.size - 2)
    try:
        cov = np.linalg.inv(sol.jac.T @ sol.jac) * s2
    except np.linalg.LinAlgError:
        cov = np.full((sol.x.size, sol.x.size), np.nan)
    sd = np.sqrt(np.clip(np.diag(cov), 0, None))
    names = ["f_body_hz"] + (["f_rear_hz"] if two_frequencies else []) + \
        ["zeta", "t_front_s", "delay_s"]
    std = dict(zip(names, map(float, sd)))
    # report the body mode of the fitted quarter car (its natural frequency and damping
    # ratio), with the standard errors carried through the map (delta method)
    i_z = names.index("zeta")
    modal = {}
    for key, f_fit in (("f_body_hz", f_f), ("f_rear_hz", f_r if two_frequencies else None)):
        if f_fit is None:
            continue
        i_f = names.index(key)
        fm, zm = body_mode(f_fit, zeta)
        h = 1e-5
        d_f = (np.array(body_mode(f_fit * (1 + h), zeta)) - (fm, zm)) / (f_fit * h)
        d_z = (np.array(body_mode(f_fit, zeta * (1 + h))) - (fm, zm)) / (zeta * h)
        G = np.column_stack([d_f, d_z])
        C = cov[np.ix_([i_f, i_z], [i_f, i_z])]
        Cm = G @ C @ G.T
        modal[key] = (fm, zm, math.sqrt(max(Cm[0, 0], 0.0)), math.sqrt(max(Cm[1, 1], 0.0)))
    f_f, fm_sd = modal["f_body_hz"][0], modal["f_body_hz"][2]
    std["f_body_hz"] = fm_sd
    zeta, std["zeta"] = modal["f_body_hz"][1], modal["f_body_hz"][3]
    if two_frequencies:
        f_r, std["f_rear_hz"] = modal["f_rear_hz"][0], modal["f_rear_hz"][2]
    if speed is None:
        std["speed_m_s"] = wheelbase * std["delay_s"] / tau ** 2
    elif wheelbase is None:
        std["wheelbase"] = speed * std["delay_s"]
    wb = wheelbase if wheelbase is not None else speed * tau
    if speed is not None and wheelbase is None:
        assumptions.append("wheelbase estimated as GPS speed x delay")
    elif speed is not None:          # both known: the fitted delay checks them
        assumptions.append(f"the {source} speed and the fitted delay imply a wheelbase of "
                           f"{speed * tau:.3g} m ± {speed * std['delay_s']:.2g} "
                           f"(given {wheelbase:g} m)")
    _check_speed(speed, source, wheelbase, tau)
    accuracy, accuracy_source, not_measured = {}, "", []
    for label, name, table, domain in ACCURACIES:      # the narrowest domain that holds it
        not_measured = outside_accuracy_domain(bump_spec, v, domain)
        if not not_measured:
            acc = table["two frequencies" if two_frequencies else "one frequency"]
            accuracy = {"f_ride_mean_hz": acc["f_body_hz"], "zeta": acc["zeta"]}
            if speed is None:
                accuracy["speed_m_s"] = acc["speed_m_s"]
            accuracy_source = f"bumplib.identify.{name}, {label}"
            break
    options = {"lowpass_hz": lowpass_hz, "patch": patch, "tyre_radius": tyre_radius,
               "before": before, "after": after}
    defaults = inspect.signature(identify).parameters
    if any(value != defaults[name].default for name, value in options.items()):
        not_measured.append("options other than the defaults (measured: the defaults)")
        accuracy, accuracy_source = {}, ""
    return Identification(
        f_body_hz=float(f_f), zeta=float(zeta), speed_m_s=float(v), t_front_s=float(t_f),
        delay_s=float(tau), amp_front=float(amp[0]), amp_rear=float(amp[1]),
        speed_source=source, wheelbase_m=float(wb),
        f_rear_hz=float(f_r) if two_frequencies else None, std=std,
        residual_rms=float(np.sqrt(np.mean(res ** 2))),
        signal_rms=float(np.sqrt(np.mean(obs ** 2))), window_s=(float(tg[0]), float(tg[-1])),
        assumptions=tuple(assumptions), bump_height_given_m=float(bump_h), accuracy=accuracy,
        accuracy_not_measured=tuple(not_measured), accuracy_source=accuracy_source,
        tyre_unloading=unloading)


def _check_speed(speed, source: str, wheelbase, tau: float) -> None:
    """Warn (:class:`SpeedWarning`) when a known speed and the fitted delay imply a wheelbase
    no car has, or one far from the wheelbase given."""
    if speed is None:
        return
    implied = speed * tau
    lo, hi = PLAUSIBLE_WHEELBASE_M
    what = (f"the {source} speed {speed:.3g} m/s and the fitted front-rear impact delay "
            f"{tau:.3g} s imply a wheelbase of {implied:.3g} m")
    if wheelbase is None and not lo <= implied <= hi:
        warnings.warn(f"{what}, which no car has ({lo:g}-{hi:g} m): is the speed in m/s "
                      "(km/h / 3.6)? Give wheelbase=<m> to take the speed from the delay "
                      "instead; the frequencies and damping ratio assume this speed",
                      SpeedWarning, stacklevel=3)
    elif wheelbase is not None and abs(implied / wheelbase - 1) > WHEELBASE_TOLERANCE:
        warnings.warn(f"{what}, and the wheelbase given is {wheelbase:g} m: the speed (in "
                      "m/s?), the wheelbase or the delay found is off; the frequencies and "
                      "damping ratio assume the speed", SpeedWarning, stacklevel=3)


def model_acceleration(ident: Identification, bump, t, patch: float = 0.15) -> pd.Series:
    """The fitted quarter car's acceleration at the phone on times ``t`` (not low-passed)."""
    if isinstance(bump, dict):
        bump = described_bump(bump)
    t = np.asarray(t, float)
    tm = np.arange(-2.0, t[-1] - ident.t_front_s + 2.0, MODEL_DT)
    f_r = ident.f_rear_hz or ident.f_body_hz
    out = np.zeros(t.size)
    for f_, amp, shift in ((ident.f_body_hz, ident.amp_front, 0.0),
                           (f_r, ident.amp_rear, ident.delay_s)):
        resp = body_response(tm, f_, ident.zeta, ident.speed_m_s, bump, patch)
        out += amp * np.interp(t - ident.t_front_s - shift, tm, resp, left=0.0)
    return pd.Series(out, index=pd.Index(t, name="t"), name="az")


# the equivalent quarter car's names stay importable from here (bumplib.equivalent_quarter_car)
__all__ = ["ACCURACIES", "ACCURACY", "ACCURACY_BUMPS", "ACCURACY_BUMPS_DOMAIN",
           "ACCURACY_DOMAIN", "ACCURACY_LEVEL", "BUMP_SHAPES", "GPS_WINDOW_S",
           "LIFT_OFF_UNLOADING", "MASS_RATIO", "MODEL_DT", "PLAUSIBLE_WHEELBASE_M",
           "SEARCHED_DELAY_WHEELBASE_M", "SEARCHED_SPEED_M_S", "TYRE_RATIO",
           "WHEELBASE_TOLERANCE", "Identification", "SpeedWarning", "body_mode",
           "body_response", "bump_profile", "described_bump", "gps_speed_at", "identify",
           "model_acceleration", "outside_accuracy_domain", "quarter_car_poles", "tyre_path",
           "tyre_unloading"]
