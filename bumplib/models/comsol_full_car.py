"""Eight-degree-of-freedom full car with a passenger seat (COMSOL ride-comfort paper, seed 001).

::

                    left (+y)                       Φ roll about x (left side up = +)
          Z_u4 ●──────────────────────● Z_u2        θ pitch about y (nose up = +)
               │          ▓ seat m5 ──┼─ (e, f)     Z heave of the body CG (up = +)
       rear  ──┼──── b ────+──── a ───┼──  front   (+x forward)
               │         CG (M, Ixx, Iyy)
          Z_u3 ●──────────────────────● Z_u1
                    right (−y)
        c = CG to right wheels,  d = CG to left wheels (half tracks, m)

    side view of one corner i            seat (front left, with passenger)
        body point  z_i = Z + x_i θ + y_i Φ       z_5 = Z + e θ + f Φ
             K_si ╱  ╟ C_si                        K_s5 ╱ ╟ C_s5
             wheel Z_ui (m_i)                       seat Z_u5 (m_5)
             K_ti ╱                                 (no tyre damping in the paper)
        ═════ road Z_di ═════

    corner   1 = front right  2 = front left  3 = rear right  4 = rear left
    x_i      a               a               −b              −b
    y_i      −c              +d              −c              +d

Coordinates (from static equilibrium, m and rad): ``Z, theta, Phi, Z_u1 … Z_u4, Z_u5``
(the order of the printed Eqs (1)–(8)); inputs ``Z_d1 … Z_d4`` (road height under tyre i).

Source: "The Effect of Road Profile on the Performance of a Full Car Suspension Model Ride
Comfort" (seed 001, ``shared/seeds/001_34ed1d6a28b43e12.txt``), Sec. I-B, Eqs (1)–(8), and
Figs 1–4 (the figures and Table 1 are missing from the extraction).  The sign conventions
above are the ones Eq. (1) implies (front body point Z + aθ, right wheels −cΦ, seat Z + eθ +
fΦ).  The paper's model is linear with no tyre damping; so is this one.

Parameters (``data/params/comsol_full_car.toml``): M, I_yy, I_xx (body), m_1 … m_5 (wheels,
seat + passenger), K_s1 … K_s5, C_s1 … C_s5 (suspensions, seat), K_t1 … K_t4 (tyres),
a, b, c, d, e, f (geometry), e_r (rear-seat position, for the rear seat floor outputs).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import pandas as pd
import sympy as sm

from .. import roads
from ..lagrange import LagrangianSystem, dynamicsymbols, symbols_with_kinds, t
from ..numeric import ParameterError, from_system

PAPER = "comsol_full_car"
STANDARD_GRAVITY = sm.Float(9.80665)  # m/s², ISO 80000-3

#: road parameters stored in the same TOML [values] (not model parameters): bump height and
#: length of the single rectangular and sinusoidal bumps, and the continuous-bump pitch as a
#: multiple of the bump length and the number of bumps
ROAD_KEYS = ("h_rect", "L_rect", "h_sine", "L_sine", "period_ratio_cont", "n_cont")


@lru_cache(maxsize=None)
def symbols():
    """Parameter symbols and their kinds (names as printed, ``M`` is the body mass)."""
    spec = {"M m_1 m_2 m_3 m_4 m_5": "mass", "I_yy I_xx": "inertia",
            "K_s1 K_s2 K_s3 K_s4 K_s5 K_t1 K_t2 K_t3 K_t4": "stiffness",
            "C_s1 C_s2 C_s3 C_s4 C_s5": "damping", "a b c d e f e_r": "length"}
    syms, kinds = symbols_with_kinds(spec)
    return {s.name: s for s in syms}, kinds


def coordinates():
    """``Z, theta, Phi, Z_u1 … Z_u5`` and inputs ``Z_d1 … Z_d4`` as dynamicsymbols."""
    q = dynamicsymbols("Z theta Phi Z_u1 Z_u2 Z_u3 Z_u4 Z_u5")
    r = dynamicsymbols("Z_d1 Z_d2 Z_d3 Z_d4")
    return q, r


def _corner_geometry(p):
    """(x_i, y_i) of the four suspension attachments and the seat (index 5)."""
    a, b, c, d, e, f = (p[k] for k in "abcdef")
    return {1: (a, -c), 2: (a, d), 3: (-b, -c), 4: (-b, d), 5: (e, f)}


@lru_cache(maxsize=None)
def system() -> LagrangianSystem:
    """T, V, D of the 8-DoF full car with seat; equations derived by :mod:`bumplib.lagrange`.

    Outputs: tyre forces ``F_t1 … F_t4`` (dynamic, compression +), front-left suspension
    spring and damper forces ``F_s2, F_c2`` and seat spring and damper forces ``F_s5, F_c5``
    (force on the body from the element, compression +: wheel/seat moving up relative to the
    body gives a positive force), and the seat-floor points of the four seats
    ``floor_FL, floor_FR, floor_RL, floor_RR`` with their accelerations ``*_acc``.
    """
    p, kinds = symbols()
    (Z, th, Ph, *zu), zd = coordinates()
    qd = lambda f: f.diff(t)  # noqa: E731
    geo = _corner_geometry(p)
    body_pt = {i: Z + x * th + y * Ph for i, (x, y) in geo.items()}
    T = (p["M"] * qd(Z)**2 + p["I_yy"] * qd(th)**2 + p["I_xx"] * qd(Ph)**2) / 2
    T += sum(p[f"m_{i}"] * qd(zu[i - 1])**2 for i in range(1, 6)) / 2
    V = sum(p[f"K_s{i}"] * (body_pt[i] - zu[i - 1])**2 for i in range(1, 6)) / 2
    V += sum(p[f"K_t{i}"] * (zu[i - 1] - zd[i - 1])**2 for i in range(1, 5)) / 2
    D = sum(p[f"C_s{i}"] * qd(body_pt[i] - zu[i - 1])**2 for i in range(1, 6)) / 2
    V_g = STANDARD_GRAVITY * (p["M"] * Z + sum(p[f"m_{i}"] * zu[i - 1] for i in range(1, 6)))
    e_r, f = p["e_r"], p["f"]
    floors = {"floor_FL": body_pt[5], "floor_FR": Z + p["e"] * th - f * Ph,
              "floor_RL": Z + e_r * th + f * Ph, "floor_RR": Z + e_r * th - f * Ph}
    outputs = {f"F_t{i}": p[f"K_t{i}"] * (zd[i - 1] - zu[i - 1]) for i in range(1, 5)}
    outputs.update({
        "F_s2": p["K_s2"] * (zu[1] - body_pt[2]), "F_c2": p["C_s2"] * qd(zu[1] - body_pt[2]),
        "F_s5": p["K_s5"] * (zu[4] - body_pt[5]), "F_c5": p["C_s5"] * qd(zu[4] - body_pt[5]),
    })
    outputs.update(floors)
    outputs.update({k + "_acc": v.diff(t, 2) for k, v in floors.items()})
    positions = {"Z_d1": (0, "right"), "Z_d2": (0, "left"),
                 "Z_d3": (p["a"] + p["b"], "right"), "Z_d4": (p["a"] + p["b"], "left")}
    return LagrangianSystem(
        T, V, D, [Z, th, Ph, *zu], zd, V_gravity=V_g, parameter_kinds=kinds,
        outputs=outputs, tyre_forces={f"Z_d{i}": f"F_t{i}" for i in range(1, 5)},
        input_positions=positions, name="COMSOL 8-DoF full car with seat",
        source="seed 001, Sec. I-B, Eqs (1)-(8)")


def model_params(params):
    """The subset of ``params`` the model uses; refuses names that are neither model nor road."""
    names = {s.name for s in system().parameters}
    unknown = sorted(set(params) - names - set(ROAD_KEYS))
    if unknown:
        raise ParameterError(f"{PAPER}: unknown parameter(s) {unknown}; model parameters are "
                             f"{sorted(names)}, road parameters {list(ROAD_KEYS)}")
    return {k: params[k] for k in names if k in params}


def build(params):
    """Numeric :class:`~bumplib.numeric.LinearModel` for a parameter set (SI)."""
    return from_system(system(), model_params(params))


# ------------------------------------------------------------------------------------------
# equations as printed

def printed_equations():
    """Eqs (1)–(8) transcribed AS PRINTED in the extraction, as ``{label: (coordinate, Eq)}``.

    The extraction lost most over-dots: a symbol multiplied by a damping coefficient C_si is
    read as a velocity and an equation's left side as an acceleration (errata row "overdots",
    kind illegible).  Lower-case k_s / c_s in Eqs (2)–(3) are read as K_s / C_s.  Everything
    else is kept exactly, including the wrong symbols the diff then reports.
    """
    p, _ = symbols()
    (Z, th, Ph, u1, u2, u3, u4, u5), (d1, d2, d3, d4) = coordinates()
    D = lambda f: f.diff(t)  # noqa: E731
    DD = lambda f: f.diff(t, 2)  # noqa: E731
    M, Iyy, Ixx = p["M"], p["I_yy"], p["I_xx"]
    a, b, c, d, e, f = (p[k] for k in "abcdef")
    K = {i: p[f"K_s{i}"] for i in range(1, 6)}
    C = {i: p[f"C_s{i}"] for i in range(1, 6)}
    Kt = {i: p[f"K_t{i}"] for i in range(1, 5)}
    m = {i: p[f"m_{i}"] for i in range(1, 6)}
    eqs = {}
    # Eq. (1) heave; legible apart from the dots on the C·Z_ui terms
    eqs["Eq. (1) heave"] = ("Z", sm.Eq(M * DD(Z),
        K[1] * u1 + K[2] * u2 + K[3] * u3 + K[4] * u4 + K[5] * u5
        - (K[1] + K[2] + K[3] + K[4] + K[5]) * Z
        - (a * (K[1] + K[2]) - b * (K[3] + K[4]) + e * K[5]) * th
        - (d * (K[2] + K[4]) - c * (K[1] + K[3]) + f * K[5]) * Ph
        + C[1] * D(u1) + C[2] * D(u2) + C[3] * D(u3) + C[4] * D(u4) + C[5] * D(u5)
        - (C[1] + C[2] + C[3] + C[4] + C[5]) * D(Z)
        - (a * (C[1] + C[2]) - b * (C[3] + C[4]) + e * C[5]) * D(th)
        - (d * (C[2] + C[4]) - c * (C[1] + C[3]) + f * C[5]) * D(Ph)))
    # Eq. (2) pitch; printed "e^2 C_s5" in the damping coefficient of Z (dot lost)
    eqs["Eq. (2) pitch"] = ("theta", sm.Eq(Iyy * DD(th),
        a * K[1] * u1 + a * K[2] * u2 - b * K[3] * u3 - b * K[4] * u4 + e * K[5] * u5
        - (a * (K[1] + K[2]) - b * (K[3] + K[4]) + e * K[5]) * Z
        - (a**2 * (K[1] + K[2]) + b**2 * (K[3] + K[4]) + e**2 * K[5]) * th
        - (d * (a * K[2] - b * K[4]) - c * (a * K[1] - b * K[3]) + e * f * K[5]) * Ph
        - (a * (C[1] + C[2]) - b * (C[3] + C[4]) + e**2 * C[5]) * D(Z)
        - (a**2 * (C[1] + C[2]) + b**2 * (C[3] + C[4]) + e**2 * C[5]) * D(th)
        - (d * (a * C[2] - b * C[4]) - c * (a * C[1] - b * C[3]) + e * f * C[5]) * D(Ph)
        + a * C[1] * D(u1) + a * C[2] * D(u2) - b * C[3] * D(u3) - b * C[4] * D(u4)
        + e * C[5] * D(u5)))
    # Eq. (3) roll; as printed: d^2(K1+K2)+c^2(K3+K4), "b" in the C·Z bracket, the cross
    # damping bracket multiplies phi (not theta), and the term -c C_s1 Z_u1 is absent
    eqs["Eq. (3) roll"] = ("Phi", sm.Eq(Ixx * DD(Ph),
        -c * K[1] * u1 + d * K[2] * u2 - c * K[3] * u3 + d * K[4] * u4 + f * K[5] * u5
        - (d * (K[2] + K[4]) - c * (K[1] + K[3]) + f * K[5]) * Z
        - (d**2 * (K[1] + K[2]) + c**2 * (K[3] + K[4]) + f**2 * K[5]) * Ph
        - (d * (a * K[2] - b * K[4]) - c * (a * K[1] - b * K[3]) + e * f * K[5]) * th
        - (d * (C[2] + C[4]) - b * (C[1] + C[3]) + f * C[5]) * D(Z)
        - (d**2 * (C[2] + C[4]) + c**2 * (C[1] + C[3]) + f**2 * C[5]) * D(Ph)
        - (d * (a * C[2] - b * C[4]) - c * (a * C[1] - b * C[3]) + e * f * C[5]) * D(Ph)
        + d * C[2] * D(u2) - c * C[3] * D(u3) + d * C[4] * D(u4)
        + f * C[5] * D(u5)))
    # Eq. (4) front-right wheel: correct
    eqs["Eq. (4) Z_u1"] = ("Z_u1", sm.Eq(m[1] * DD(u1),
        -(K[1] + Kt[1]) * u1 + K[1] * Z + a * K[1] * th - c * K[1] * Ph - C[1] * D(u1)
        + C[1] * D(Z) + a * C[1] * D(th) - c * C[1] * D(Ph) + Kt[1] * d1))
    # Eq. (5) front-left wheel: printed b K_s1 theta, d K_s1 Phi, b C_s1, d C_s1
    eqs["Eq. (5) Z_u2"] = ("Z_u2", sm.Eq(m[2] * DD(u2),
        -(K[2] + Kt[2]) * u2 + K[2] * Z + b * K[1] * th + d * K[1] * Ph - C[2] * D(u2)
        + C[2] * D(Z) + b * C[1] * D(th) + d * C[1] * D(Ph) + Kt[2] * d2))
    # Eq. (6) rear-right wheel: printed -(K_s3 + K_t3) Z_u1
    eqs["Eq. (6) Z_u3"] = ("Z_u3", sm.Eq(m[3] * DD(u3),
        -(K[3] + Kt[3]) * u1 + K[3] * Z - b * K[3] * th - c * K[3] * Ph - C[3] * D(u3)
        + C[3] * D(Z) - b * C[3] * D(th) - c * C[3] * D(Ph) + Kt[3] * d3))
    # Eq. (7) rear-left wheel: correct (left side printed "Z_u4^{u4}")
    eqs["Eq. (7) Z_u4"] = ("Z_u4", sm.Eq(m[4] * DD(u4),
        -(K[4] + Kt[4]) * u4 + K[4] * Z - b * K[4] * th + d * K[4] * Ph - C[4] * D(u4)
        + C[4] * D(Z) - b * C[4] * D(th) + d * C[4] * D(Ph) + Kt[4] * d4))
    # Eq. (8) seat: the operator between "f K_s5 Φ" and "C_s5 Z_u5" is missing; read as +
    eqs["Eq. (8) seat"] = ("Z_u5", sm.Eq(m[5] * DD(u5),
        -K[5] * u5 + K[5] * Z + e * K[5] * th + f * K[5] * Ph + C[5] * D(u5)
        + C[5] * D(Z) + e * C[5] * D(th) + f * C[5] * D(Ph)))
    return eqs


# ------------------------------------------------------------------------------------------
# roads of the paper (Sec. I-E; Figs 5-8 missing, dimensions in the TOML, calibrated)

def single_bump(kind: str, params, x0: float = 5.0):
    """The single rectangular (``"rect"``) or sinusoidal (``"sine"``, half-sine) bump.

    Height ``h_<kind>`` and length ``L_<kind>`` (m) come from the parameter set; the bump
    starts ``x0`` m ahead of the front axle at t = 0.  Only the left wheels meet it (Sec. I-E).
    """
    h, L = _bump_dims(kind, params)
    return (roads.rectangle if kind == "rect" else roads.half_sine)(h, L, x0=x0)


def continuous_bumps(kind: str, params, x0: float = 5.0):
    """``n_cont`` copies of the single bump, one every ``period_ratio_cont × L`` m (Sec. II-B).

    Figs 7-8 are missing, so the pitch and the number of bumps are assumptions of the TOML.
    """
    h, L = _bump_dims(kind, params)
    period, n = params["period_ratio_cont"] * L, int(params["n_cont"])
    if period < L:
        raise ValueError(f"period_ratio_cont = {params['period_ratio_cont']} < 1: bumps would "
                         "overlap; give a pitch of at least one bump length")
    shape = single_bump(kind, params, 0.0).components[0].shape
    return roads.sequence(shape, [x0 + k * period for k in range(n)])


def _bump_dims(kind, params):
    if kind not in ("rect", "sine"):
        raise ValueError(f"bump kind must be 'rect' or 'sine', got {kind!r}")
    return float(params[f"h_{kind}"]), float(params[f"L_{kind}"])


def run(model, profile, speed: float, t_end: float = 4.0, dt: float = 1e-3):
    """Simulate the car driving at ``speed`` (m/s) with ``profile`` under the left wheels only."""
    from ..simulate import simulate

    knots = roads.wheel_inputs(model, left=profile, right=roads.flat(), speed=speed,
                               t_end=t_end, dt=dt)
    return simulate(model, knots, t_end=t_end, dt=dt)


#: the reported quantities of Sec. II-A as (column of a result, reduction); used by the
#: calibration and by the ledger
PEAKS = {
    "roll": ("Phi", "absmax"), "pitch": ("theta", "absmax"), "heave": ("Z", "absmax"),
    "roll_rate": ("Phi_dot", "absmax"), "pitch_rate": ("theta_dot", "absmax"),
    "heave_vel": ("Z_dot", "absmax"), "seat_disp": ("Z_u5", "absmax"),
    "seat_acc": ("Z_u5_ddot", "absmax"),
}


def peaks(res: pd.DataFrame) -> pd.Series:
    """Peak |value| of every quantity in :data:`PEAKS` (SI: rad, m, rad/s, m/s, m/s²)."""
    return pd.Series({k: float(np.abs(res[col]).max()) for k, (col, _) in PEAKS.items()})


def ranges(res: pd.DataFrame, columns) -> pd.DataFrame:
    """min and max of each column (for the paper's "varies from −x to +y" statements)."""
    return pd.DataFrame({"min": res[list(columns)].min(), "max": res[list(columns)].max()})


# ------------------------------------------------------------------------------------------
# calibration of the unknowns (bump dimensions, seat) against the reported single-bump peaks

#: published single-bump peaks used as calibration targets (Sec. II-A and Table 3), SI
TARGETS = {
    ("rect", "roll"): np.deg2rad(0.5), ("sine", "roll"): np.deg2rad(0.4),
    ("rect", "pitch"): np.deg2rad(0.13), ("sine", "pitch"): np.deg2rad(0.25),
    ("rect", "heave"): 8.5e-3, ("sine", "heave"): 5.6e-3,
    ("rect", "roll_rate"): 0.105, ("sine", "roll_rate"): 0.09,
    ("rect", "pitch_rate"): 0.06, ("sine", "pitch_rate"): 0.05,
    ("rect", "heave_vel"): 0.06, ("sine", "heave_vel"): 0.055,
    ("rect", "seat_disp"): 22e-3, ("sine", "seat_disp"): 15.2e-3,
    ("rect", "seat_acc"): 1.914, ("sine", "seat_acc"): 1.649,
}
#: the calibrated unknowns: name -> (low, high, TOML keys set to the value); plausible ranges
#: in SI.  ``C_front``/``C_rear`` tie the two dampers of an axle (left = right).
CALIBRATED = {"h_rect": (0.01, 0.15, ("h_rect",)), "L_rect": (0.2, 4.0, ("L_rect",)),
              "h_sine": (0.01, 0.15, ("h_sine",)), "L_sine": (0.2, 4.0, ("L_sine",)),
              "K_s5": (5e3, 2e5, ("K_s5",)), "C_s5": (200.0, 2000.0, ("C_s5",)),
              "C_front": (600.0, 3000.0, ("C_s1", "C_s2")),
              "C_rear": (500.0, 2500.0, ("C_s3", "C_s4"))}


#: the unknowns of the stored calibration (data/params/comsol_full_car.toml)
FITTED = ("h_rect", "L_rect", "h_sine", "L_sine", "K_s5", "C_s5")


def with_values(params, values):
    """``params`` with calibrated ``values`` (names of :data:`CALIBRATED`) written in."""
    changes = {}
    for name, v in values.items():
        if name not in CALIBRATED:
            raise KeyError(f"{name!r} is not a calibrated unknown; choose from {list(CALIBRATED)}")
        changes.update({k: float(v) for k in CALIBRATED[name][2]})
    return params.replace(**changes)


def residuals(params, speed, t_end=3.0, dt=2e-3, targets=None):
    """Relative residuals ``ours/published − 1`` of the single-bump peaks (Series)."""
    import warnings

    from ..simulate import WheelLiftWarning

    targets = TARGETS if targets is None else targets
    model = build(params)
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WheelLiftWarning)
        for kind in ("rect", "sine"):
            pk = peaks(run(model, single_bump(kind, params), speed, t_end, dt))
            for (k, q), v in targets.items():
                if k == kind:
                    out[f"{k}:{q}"] = pk[q] / v - 1.0
    return pd.Series(out)


def calibrate(params, speed, names=FITTED, t_end=3.0, dt=2e-3, max_nfev=25):
    """Least squares (log-parameters within the :data:`CALIBRATED` ranges) of the relative
    peak residuals.  Returns ``(values dict, residual Series, scipy result)``.  Cost: about
    ``max_nfev × (len(names) + 1) × 2`` simulations of ``t_end/dt`` steps (~10 ms each).
    """
    from scipy.optimize import least_squares

    lo = np.log([CALIBRATED[n][0] for n in names])
    hi = np.log([CALIBRATED[n][1] for n in names])
    x0 = np.clip(np.log([params[CALIBRATED[n][2][0]] for n in names]), lo + 1e-9, hi - 1e-9)

    def fun(x):
        return residuals(with_values(params, dict(zip(names, np.exp(x)))), speed, t_end,
                         dt).to_numpy()

    sol = least_squares(fun, x0, bounds=(lo, hi), max_nfev=max_nfev, diff_step=1e-3)
    values = dict(zip(names, np.exp(sol.x)))
    return values, residuals(with_values(params, values), speed, t_end, dt), sol


# ------------------------------------------------------------------------------------------
# helpers of the notebook's tables

_UNITS = {"mass": "kg", "inertia": "kg m²", "stiffness": "N/m", "damping": "N s/m", "length": "m"}
_ROAD_UNITS = {"h_rect": "m", "L_rect": "m", "h_sine": "m", "L_sine": "m",
               "period_ratio_cont": "-", "n_cont": "-"}


def parameter_table(params) -> pd.DataFrame:
    """The parameter set as a table: value (SI), unit, calibrated (bool) and the stated basis."""
    _, kinds = symbols()
    units = {s.name: _UNITS[k] for s, k in kinds.items()} | _ROAD_UNITS
    tab = params.table()
    tab.insert(1, "unit", [units.get(n, "?") for n in tab.index])
    tab.insert(2, "calibrated", [n in FITTED for n in tab.index])
    return tab.rename(columns={"assumption": "basis"})


def apparent_frequencies(pk) -> pd.Series:
    """"Apparent frequencies" (Hz) of a set of peaks (a Series keyed like :data:`PEAKS`, SI).

    peak rate / peak value / 2π for heave, pitch and roll, and sqrt(peak acc / peak disp) / 2π
    for the seat.  For a response dominated by one harmonic these equal its frequency; in a
    bump transient they are only a time scale (peaks of value and rate need not coincide).
    """
    two_pi = 2 * np.pi
    return pd.Series({"heave: Z_dot/Z": pk["heave_vel"] / pk["heave"] / two_pi,
                      "pitch: theta_dot/theta": pk["pitch_rate"] / pk["pitch"] / two_pi,
                      "roll: Phi_dot/Phi": pk["roll_rate"] / pk["roll"] / two_pi,
                      "seat: sqrt(acc/disp)": np.sqrt(pk["seat_acc"] / pk["seat_disp"]) / two_pi})


def published_peaks(kind: str) -> pd.Series:
    """The published single-bump peaks of :data:`TARGETS` for ``kind`` (SI), as a Series."""
    return pd.Series({q: v for (k, q), v in TARGETS.items() if k == kind})


#: de Winkel et al.'s points on the acceleration scale as the paper quotes them (Sec. II-B,
#: ref. [14]), m/s²: up to 0.28 "excellent", 1.23 the average "so-so", above 2.12 "terrible"
DE_WINKEL = {"excellent": 0.28, "so-so": 1.23, "terrible": 2.12}


def de_winkel_label(a_peak: float) -> str:
    """The paper's reading of de Winkel's thresholds applied to a *peak* acceleration (m/s²)."""
    if a_peak > DE_WINKEL["terrible"]:
        return "terrible"
    if a_peak > DE_WINKEL["so-so"]:
        return "worse than so-so"
    return "better than so-so" if a_peak > DE_WINKEL["excellent"] else "excellent"


def range_claims(led, prefix, location, what, res, col, lo, hi, tol, status=None, note=""):
    """A printed range "from lo to hi" of signal ``res[col]`` as two ledger rows (min, max)."""
    unit = "N" if col.startswith("F") else "m/s^2"
    for end, pub_v, ours in (("min", lo, res[col].min()), ("max", hi, res[col].max())):
        led.claim(f"{prefix}_{end}", location, f"{what} {end}", unit, pub_v, ours, tol, note,
                  status=status)


def seat_metrics(acc, fs: float = 100.0, jerk_cutoff: float = 10.0) -> dict:
    """Peak, ISO 2631-1 (W_k) a_w, MTVV, VDV and low-passed max jerk of a seat acceleration.

    ``acc``: unweighted vertical acceleration (m/s², Series indexed by t in s) sampled at
    ``fs`` Hz.  ``min_fs=fs`` tells :mod:`bumplib.comfort` that the W_k band above fs/2 is
    missing on purpose (a 100 Hz phone record and the model resampled alike); the jerk is
    taken after a ``jerk_cutoff`` Hz low pass (:func:`bumplib.comfort.jerk`).
    """
    from .. import comfort

    kw = {"weighting": "Wk", "min_fs": fs}
    return {"peak |a| [m/s²]": float(acc.abs().max()), "a_w (Wk) [m/s²]": comfort.rms(acc, **kw),
            "MTVV [m/s²]": comfort.mtvv(acc, **kw), "VDV [m/s^1.75]": comfort.vdv(acc, **kw),
            f"max |jerk|, {jerk_cutoff:g} Hz low pass [m/s³]":
                float(comfort.jerk(acc, cutoff=jerk_cutoff).abs().max())}
