"""Viet Dung, Macko & Ba Ngoc 2025: 8-DoF full car with a driver seat (notebook 01).

B. Viet Dung, M. Macko, D. Ba Ngoc, "Investigation of Vehicle Vibrations During Traversal of
Speed Bumps", Advances in Military Technology 20(2), 2025, pp. 601-619,
DOI 10.3849/aimt.02031.  Model: Fig. 1, Eqs (1)-(6); roads: Eqs (7)-(12); Tab. 1.

::

                 front (x forward)                              rear
        left  Z_S1L ●──────────────── a_1 ──── G ──── a_2 ──────────● Z_S2L
                    │         r_x ┌──────┐                           │
                    │   seat Z_c ─┤ m_a  │ Z_a   (r_x ahead, r_y left of G)
                    │             └──┬───┘ K_a, C_a                  │
        body M, J_y (pitch θ), J_x (roll φ), heave Z at the centre of gravity G
                    │                                                │
            K_1L, C_1L                                          K_2L, C_2L
                 ┌──┴──┐ Z_1L  m_1L                           ┌──┴──┐ Z_2L  m_2L
                 └──┬──┘                                      └──┬──┘
           K_1Lu, C_1Lu                                   K_2Lu, C_2Lu
          ═══════╧══════ q_1L(t)                         ═══════╧══════ q_2L(t)
        (right side the same with b_2, 1R, 2R; left wheels b_1 left of G)

Coordinates (all from static equilibrium): Z (m, up, body heave at G), θ (rad, pitch, positive
nose DOWN, Eq. (4): Z_S1 = Z − a_1 θ), φ (rad, roll, positive RIGHT side up, Eq. (4):
Z_S1R = Z + b_2 φ), Z_1L, Z_1R, Z_2L, Z_2R (m, up, wheels; 1 front, 2 rear), Z_a (m, up,
driver + seat).  Inputs: q_1L, q_1R, q_2L, q_2R (m, road height under each tyre).

Corner kinematics, Eq. (4)::

    Z_S1L = Z − a_1 θ − b_1 φ      Z_S1R = Z − a_1 θ + b_2 φ
    Z_S2L = Z + a_2 θ − b_1 φ      Z_S2R = Z + a_2 θ + b_2 φ
    Z_c   = Z − r_x θ − r_y φ      (seat mount: ahead of G by r_x, left of G by r_y)

Forces, Eqs (1)-(3): tyre F_Kiu = K_iu (Z_i − q_i), F_Ciu = C_iu (Ż_i − q̇_i); suspension
F_Ki = K_i (Z_Si − Z_i), F_Ci = C_i (Ż_Si − Ż_i); seat F_Ka = K_a (Z_a − Z_c), F_Ca = C_a (Ż_a −
Ż_c).  They are all linear springs/dampers, so T, V, D below give exactly the Newton
equations (6) with the forces of (1)-(3); the derivation is done by :mod:`bumplib.lagrange`.

Parameters (Tab. 1, ``data/params/viet_dung_2025.toml``): M, J_x (roll), J_y (pitch), m_a,
m_1L, m_1R, m_2L, m_2R, K_i, C_i (suspension), K_iu, C_iu (tyres), K_a, C_a (seat), a_1, a_2,
b_1, b_2, r_x, r_y.  The speed V lives in the TOML's ``[scenario]`` table.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import pandas as pd
import sympy as sm

from ..lagrange import LagrangianSystem, dynamicsymbols, symbols_with_kinds, t
from ..numeric import from_system

STANDARD_GRAVITY = sm.Float(9.80665)  # m/s², ISO 80000-3
PAPER = "viet_dung_2025"
WHEELS = ("1L", "1R", "2L", "2R")  # 1 front, 2 rear; L left, R right
COORDINATES = ("Z", "theta", "phi", "Z_1L", "Z_1R", "Z_2L", "Z_2R", "Z_a")
INPUTS = tuple(f"q_{w}" for w in WHEELS)


@lru_cache(maxsize=None)
def parameters() -> dict:
    """The parameter symbols by name and their kinds: ``(dict name -> Symbol, kinds)``."""
    names = {"M m_a m_1L m_1R m_2L m_2R": "mass",
             "J_x J_y": "inertia",
             "K_1L K_1R K_2L K_2R K_1Lu K_1Ru K_2Lu K_2Ru K_a": "stiffness",
             "C_1L C_1R C_2L C_2R C_1Lu C_1Ru C_2Lu C_2Ru C_a": "damping",
             "a_1 a_2 b_1 b_2 r_x r_y": "length"}
    syms, kinds = symbols_with_kinds(names)
    return {s.name: s for s in syms}, kinds


def _sym():
    return parameters()[0]


SI_UNITS = {"mass": "kg", "inertia": "kg m²", "stiffness": "N/m", "damping": "N s/m", "length": "m"}


def parameter_table(params) -> pd.DataFrame:
    """Tab. 1 for display: value (SI), unit and whether an assumption applies, one row per name."""
    _, kinds = parameters()
    unit = {s.name: SI_UNITS[k] for s, k in kinds.items()}
    names = [n for n in params if n in unit]
    return pd.DataFrame({"value (SI)": [params[n] for n in names], "unit": [unit[n] for n in names],
                         "assumed / note": ["yes, see below" if n in params.assumptions else ""
                                            for n in names]},
                        index=pd.Index(names, name="Tab. 1"))


def coordinates():
    """The eight dynamicsymbols in the order of the equations."""
    return dynamicsymbols(" ".join(COORDINATES))


def inputs():
    """Road inputs q_1L, q_1R, q_2L, q_2R (dynamicsymbols)."""
    return dynamicsymbols(" ".join(INPUTS))


def corner_heights(Z, theta, phi):
    """Eq. (4): body heights above the four suspensions and at the seat mount, a dict."""
    p = _sym()
    a1, a2, b1, b2, rx, ry = (p[k] for k in ("a_1", "a_2", "b_1", "b_2", "r_x", "r_y"))
    return {"1L": Z - a1 * theta - b1 * phi, "1R": Z - a1 * theta + b2 * phi,
            "2L": Z + a2 * theta - b1 * phi, "2R": Z + a2 * theta + b2 * phi,
            "c": Z - rx * theta - ry * phi}


@lru_cache(maxsize=None)
def system() -> LagrangianSystem:
    """T, V, D of the 8-DoF car + seat (Eqs (1)-(4)); equations derived, not typed in."""
    p, kinds = parameters()
    Z, th, ph, Z1L, Z1R, Z2L, Z2R, Za = coordinates()
    wheels = dict(zip(WHEELS, (Z1L, Z1R, Z2L, Z2R)))
    roads = dict(zip(WHEELS, inputs()))
    d = lambda f: f.diff(t)  # noqa: E731
    zs = corner_heights(Z, th, ph)
    T = (p["M"] * d(Z) ** 2 + p["J_y"] * d(th) ** 2 + p["J_x"] * d(ph) ** 2
         + p["m_a"] * d(Za) ** 2
         + sum(p[f"m_{w}"] * d(wheels[w]) ** 2 for w in WHEELS)) / 2
    V = (sum(p[f"K_{w}"] * (zs[w] - wheels[w]) ** 2 for w in WHEELS)       # Eq. (2)
         + sum(p[f"K_{w}u"] * (wheels[w] - roads[w]) ** 2 for w in WHEELS)  # Eq. (1)
         + p["K_a"] * (Za - zs["c"]) ** 2) / 2                              # Eq. (3)
    D = (sum(p[f"C_{w}"] * (d(zs[w]) - d(wheels[w])) ** 2 for w in WHEELS)
         + sum(p[f"C_{w}u"] * (d(wheels[w]) - d(roads[w])) ** 2 for w in WHEELS)
         + p["C_a"] * (d(Za) - d(zs["c"])) ** 2) / 2
    V_gravity = STANDARD_GRAVITY * (p["M"] * Z + p["m_a"] * Za
                                    + sum(p[f"m_{w}"] * wheels[w] for w in WHEELS))
    outputs = {}
    for w in WHEELS:
        # dynamic tyre force, compression positive (N): −(F_Kiu + F_Ciu) of Eq. (1)
        outputs[f"tyre_force_{w}"] = (p[f"K_{w}u"] * (roads[w] - wheels[w])
                                      + p[f"C_{w}u"] * (d(roads[w]) - d(wheels[w])))
        # suspension deflection Z_Si − Z_i (m, extension positive)
        outputs[f"suspension_{w}"] = zs[w] - wheels[w]
        outputs[f"Z_S{w}"] = zs[w]
        outputs[f"Z_S{w}_ddot"] = zs[w].diff(t, 2)
    outputs["Z_c"] = zs["c"]                          # seat mount on the body (m)
    outputs["Z_c_ddot"] = zs["c"].diff(t, 2)          # its acceleration (m/s²)
    outputs["seat_deflection"] = Za - zs["c"]         # m
    return LagrangianSystem(
        T, V, D, [Z, th, ph, Z1L, Z1R, Z2L, Z2R, Za], list(roads.values()),
        V_gravity=V_gravity, parameter_kinds=kinds, outputs=outputs,
        tyre_forces={f"q_{w}": f"tyre_force_{w}" for w in WHEELS},
        input_positions={"q_1L": (0, "left"), "q_1R": (0, "right"),
                         "q_2L": (p["a_1"] + p["a_2"], "left"),
                         "q_2R": (p["a_1"] + p["a_2"], "right")},
        name="Viet Dung 2025 8-DoF full car + seat",
        source="Viet Dung, Macko, Ba Ngoc, AiMT 20(2), 2025, Eqs (1)-(6), Tab. 1")


def build(params):
    """Numeric :class:`~bumplib.numeric.LinearModel` for a parameter set (SI).

    ``params`` is ``bl.load_params("viet_dung_2025")`` (or a modified copy); extra tables
    such as ``[scenario]`` are not model parameters and are ignored.
    """
    return from_system(system(), params)


# --------------------------------------------------------------------------------------------
# forces and equations

def forces(printed: bool = False) -> dict:
    """The forces of Eqs (1), (5) and (3) by the paper's names (N), as sympy expressions.

    ``printed=False``: Eqs (1)-(4) as defined (Eq. (5) is their substitution).
    ``printed=True``: Eq. (5) exactly as printed, i.e. with the defects listed in
    ``data/errata/viet_dung_2025.csv``: every suspension damper force has the wheel
    *displacement* Z_i where the wheel velocity Ż_i belongs, and F_Ca has C'_a (the symbol
    ``Cprime_a``, a wrong symbol) where Ż_a belongs.  Eq. (1) (tyres) is printed correctly.
    """
    p = _sym()
    Z, th, ph, Z1L, Z1R, Z2L, Z2R, Za = coordinates()
    wheels = dict(zip(WHEELS, (Z1L, Z1R, Z2L, Z2R)))
    roads = dict(zip(WHEELS, inputs()))
    d = lambda f: f.diff(t)  # noqa: E731
    zs = corner_heights(Z, th, ph)
    F = {}
    for w in WHEELS:
        F[f"F_K{w}u"] = p[f"K_{w}u"] * (wheels[w] - roads[w])              # Eq. (1)
        F[f"F_C{w}u"] = p[f"C_{w}u"] * (d(wheels[w]) - d(roads[w]))        # Eq. (1)
        F[f"F_K{w}"] = p[f"K_{w}"] * (zs[w] - wheels[w])                    # Eqs (2), (5)
        wheel_rate = wheels[w] if printed else d(wheels[w])                 # Eq. (5) as printed
        F[f"F_C{w}"] = p[f"C_{w}"] * (d(zs[w]) - wheel_rate)
    F["F_Ka"] = p["K_a"] * (Za - zs["c"])                                   # Eqs (3), (5)
    seat_rate = sm.Symbol("Cprime_a") if printed else d(Za)                 # Eq. (5): "C'_a"
    F["F_Ca"] = p["C_a"] * (seat_rate - d(zs["c"]))
    return F


def newton_equations(printed_forces: bool = False) -> dict:
    """Newton's equations of the nine bodies in the structure of Eq. (6), ``{coord: Eq}``.

    Wheels (legible in Eq. (6)): ``m_i Z_i'' = F_Ki + F_Ci − F_Kiu − F_Ciu``.
    Body and seat (illegible in the extraction, reconstructed here from the forces; a force
    F_Ki on the wheel acts as −F_Ki on the body at Z_Si, and the generalised force of a
    vertical force f at Z_Si = Z − x θ − y φ is (f, −x f, −y f))::

        M Z''    = −Σ (F_Ki + F_Ci) + F_Ka + F_Ca
        J_y θ''  =  a_1 (F_1L + F_1R) − a_2 (F_2L + F_2R) − r_x (F_Ka + F_Ca)
        J_x φ''  =  b_1 (F_1L + F_2L) − b_2 (F_1R + F_2R) − r_y (F_Ka + F_Ca)
        m_a Z_a'' = −F_Ka − F_Ca                 (F_i = F_Ki + F_Ci)
    """
    p = _sym()
    q = dict(zip(COORDINATES, coordinates()))
    F = forces(printed_forces)
    dd = lambda f: f.diff(t, 2)  # noqa: E731
    S = {w: F[f"F_K{w}"] + F[f"F_C{w}"] for w in WHEELS}
    seat = F["F_Ka"] + F["F_Ca"]
    eqs = {f"Z_{w}": sm.Eq(p[f"m_{w}"] * dd(q[f"Z_{w}"]), S[w] - F[f"F_K{w}u"] - F[f"F_C{w}u"])
           for w in WHEELS}
    eqs["Z"] = sm.Eq(p["M"] * dd(q["Z"]), -sum(S.values()) + seat)
    eqs["theta"] = sm.Eq(p["J_y"] * dd(q["theta"]), p["a_1"] * (S["1L"] + S["1R"])
                         - p["a_2"] * (S["2L"] + S["2R"]) - p["r_x"] * seat)
    eqs["phi"] = sm.Eq(p["J_x"] * dd(q["phi"]), p["b_1"] * (S["1L"] + S["2L"])
                       - p["b_2"] * (S["1R"] + S["2R"]) - p["r_y"] * seat)
    eqs["Z_a"] = sm.Eq(p["m_a"] * dd(q["Z_a"]), -seat)
    return {c: eqs[c] for c in COORDINATES}


def printed_equations() -> dict:
    """Eq. (6) as printed, with the forces of Eqs (1) and (5) as printed substituted.

    Only the four wheel equations of Eq. (6) are legible in the extraction::

        m_1R Z''_1R = F_K1R + F_C1R − F_K1Ru − F_C1Ru        (Eq. (6), row 1)
        m_2R Z''_2R = F_K2R + F_C2R − F_K2Ru − F_C2Ru        (row 2)
        m_1L Z''_1L = F_K1L + F_C1L − F_K1Lu − F_C1Lu        (row 3)
        m_2L Z''_2L = F_K2L + F_C2L − F_K2Lu − F_C2Lu        (row 4; then repeated 4 times)

    The rows for Z, θ, φ and Z_a are garbled ("F_L2L + F_L2L − F_L2Lu …") and cannot be
    transcribed; they are listed as ``illegible`` in the errata and reconstructed in
    :func:`newton_equations`.  The damper forces F_Ci come from Eq. (5) as printed (Z_i
    where Ż_i belongs), which the term diff finds.

    Returns ``{label: (coordinate, sympy.Eq)}`` for :meth:`LagrangianSystem.errata`.
    """
    eqs = newton_equations(printed_forces=True)
    rows = {}
    for w in ("1R", "2R", "1L", "2L"):  # the printed order
        rows[f"Eq. (6) Z_{w}"] = (f"Z_{w}", eqs[f"Z_{w}"])
    return rows


# --------------------------------------------------------------------------------------------
# roads, Eqs (7)-(12)

#: the printed tables are exact for 30 km/h (0.24 s = 2 m / V, 0.336 s = (a_1 + a_2) / V);
#: Tab. 1 prints V = 8.33 m/s, i.e. 30 km/h rounded
SPEED = 30 / 3.6
BUMP_LENGTH = 2.0                 # m, Sec. 2.2 "both with a width of 2 m" (0.24 s at V)
HEIGHTS = {"left": 0.10, "right": 0.15}   # m, Sec. 2.2
FIRST_BUMP_TIME = {"left": 1.2, "right": 1.8}   # s, front wheels, Eqs (7), (9)-(12)
BUMP_PERIOD = 1.44                # s between bumps on one side (12 m at 30 km/h)
N_BUMPS = 4
TRAPEZOID_STEP = 0.02             # m, Eq. (7) "0.02 (t = 1.2 s)"
TRAPEZOID_RAMP_TIME = 0.096       # s, Eq. (7) ramp 1.2 < t < 1.296 s
TRAPEZOID_PLATEAU_TIME = 0.048    # s, Eq. (7) plateau 1.296 <= t <= 1.344 s
KINDS = ("trapezoid", "semi-sine", "rectangle")


def bump(kind: str, side: str, x0: float = 0.0, speed: float = SPEED,
         step: float = TRAPEZOID_STEP):
    """One bump of Sec. 2.2 as a road profile starting at x0 (m).

    trapezoid (Eqs (7)-(8)): 0.02 m vertical step, ramp over 0.096 s · V = 0.8 m, plateau
    over 0.048 s · V = 0.4 m, ramp down, 0.02 m step down; on the left the ramp rises at
    (0.1 − 0.02)/0.096 = 5/6 m/s in time (printed "5t/6 − 0.98").  The right side (0.15 m)
    is not legible; with the same step and lengths its ramp rises at 0.13/0.096 = 65/48 m/s,
    which reproduces the one legible right-hand intercept "… − 4.3675" (3.24 < t s).
    semi-sine (Eqs (9)-(10)): h sin(π u / 2 m), i.e. h sin(13.09 (t − t0)) at 30 km/h.
    rectangle (Eqs (11)-(12)): height h over 2 m, steps at both ends.
    ``step`` (m) changes the trapezoid's vertical faces (an exercise: 0 removes them).
    """
    from .. import roads

    if side not in HEIGHTS:
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    h = HEIGHTS[side]
    if kind == "trapezoid":
        return roads.trapezoid(h, TRAPEZOID_RAMP_TIME * speed, TRAPEZOID_PLATEAU_TIME * speed,
                               initial_step=step, x0=x0)
    if kind == "semi-sine":
        return roads.half_sine(h, BUMP_LENGTH, x0=x0)
    if kind == "rectangle":
        return roads.rectangle(h, BUMP_LENGTH, x0=x0)
    raise ValueError(f"unknown bump kind {kind!r}; use one of {KINDS}")


def bump_positions(side: str, speed: float = SPEED) -> list:
    """Road positions (m) of the bump starts on one track, front axle at x = 0 at t = 0."""
    return [speed * (FIRST_BUMP_TIME[side] + k * BUMP_PERIOD) for k in range(N_BUMPS)]


def road_profiles(kind: str, speed: float = SPEED, align: bool = False,
                  step: float = TRAPEZOID_STEP) -> dict:
    """``{"left": Profile, "right": Profile}``: four bumps per track, staggered (Sec. 2.2).

    ``align=True`` puts the right bumps where the left ones are (an exercise)."""
    from ..roads import Profile

    out = {}
    for side in ("left", "right"):
        pos = bump_positions("left" if align else side, speed)
        prof = Profile([])
        for x0 in pos:
            prof = prof + bump(kind, side, x0, speed, step)
        out[side] = prof
    return out


def road_inputs(model, kind: str, speed: float = SPEED, t_end: float = 10.0,
                dt: float = 1e-3, patch_length: float | None = None,
                align: bool = False, step: float = TRAPEZOID_STEP):
    """Knots of q_1L, q_1R, q_2L, q_2R (m) for one profile kind; rear delay (a_1 + a_2)/V."""
    from ..roads import wheel_inputs

    prof = road_profiles(kind, speed, align, step)
    return wheel_inputs(model, left=prof["left"], right=prof["right"], speed=speed,
                        t_end=t_end, dt=dt, patch_length=patch_length)


#: legible rows of the printed road tables: (equation, input, value as a function of t,
#: t_lo, lo closed, t_hi, hi closed).  Rows that contradict themselves or cannot be read are
#: NOT here; they are in data/errata/viet_dung_2025.csv.  Equation numbers (11)/(12) for the
#: rectangular tables are inferred (the extraction prints no number there).
_T = [("0", 0, True, 1.2, False), ("0.02", 1.2, True, 1.2, True),
      ("5*t/6 - 0.98", 1.2, False, 1.296, False), ("0.1", 1.296, True, 1.344, True),
      ("-5*t/6 + 1.22", 1.344, False, 1.44, False), ("0.02", 1.44, True, 1.44, True),
      ("0.1", 2.736, True, 2.784, True), ("0.1", 4.176, True, 4.224, True)]
_T2L = [("0", 0, True, 1.536, False), ("0.02", 1.536, True, 1.536, True),
        ("5*t/6 - 1.26", 1.536, False, 1.632, False), ("0.1", 1.632, True, 1.68, True),
        ("0.02", 1.776, True, 1.776, True), ("0.02", 2.976, True, 2.976, True),
        ("0.1", 3.072, True, 3.12, True), ("0.02", 3.216, True, 3.216, True),
        ("0.02", 4.416, True, 4.416, True), ("5*t/6 - 3.66", 4.416, False, 4.512, False),
        ("0.1", 4.512, True, 4.56, True), ("0.02", 5.856, True, 5.856, True)]
_T1R = [("0.15", 3.336, True, 3.384, True),
        # "… 4.3675 (3.24 s < t < 3.348 s)": slope illegible, upper end printed 3.348 (the
        # ramp ends at 3.336 s); checked with the derived slope 0.13/0.096 on 3.24-3.336 s
        ("0.13/0.096*t - 4.3675", 3.24, False, 3.336, False)]


def _sine_rows(h, starts, end):
    rows = [("0", 0, True, starts[0], False)]
    for k, t0 in enumerate(starts):
        rows.append((f"{h}*sin(13.09*(t - {t0}))", t0, True, t0 + 0.24, False))
        nxt = starts[k + 1] if k + 1 < len(starts) else None
        rows.append(("0", t0 + 0.24, True, nxt if nxt else np.inf, False))
    return rows


def _rect_rows(h, starts, skip=()):
    rows = [("0", 0, True, starts[0], False)]
    for k, t0 in enumerate(starts):
        if k not in skip:
            rows.append((f"{h}", t0, True, round(t0 + 0.24, 3), True))
        nxt = starts[k + 1] if k + 1 < len(starts) else np.inf
        rows.append(("0", round(t0 + 0.24, 3), False, nxt, False))
    return rows


def printed_road_rows() -> pd.DataFrame:
    """The legible rows of Eqs (7)-(12) as a table (see the comment on the row lists)."""
    L1, L2 = [1.2, 2.64, 4.08, 5.52], [1.536, 2.976, 4.416, 5.856]
    R1, R2 = [1.8, 3.24, 4.68, 6.12], [2.136, 3.576, 5.016, 6.456]
    groups = [("Eq. (7)", "trapezoid", "q_1L", _T), ("Eq. (7)", "trapezoid", "q_1R", _T1R),
              ("Eq. (8)", "trapezoid", "q_2L", _T2L),
              ("Eq. (9)", "semi-sine", "q_1L", _sine_rows(0.1, L1, 5.76)),
              ("Eq. (9)", "semi-sine", "q_2L", _sine_rows(0.1, L2, 6.096)),
              ("Eq. (10)", "semi-sine", "q_1R", _sine_rows(0.15, R1, 6.36)),
              ("Eq. (10)", "semi-sine", "q_2R", _sine_rows(0.15, R2, 6.696)),
              # q_1L: the row for the 4th bump (5.52-5.76 s) is missing in print
              ("Eq. (11)", "rectangle", "q_1L", _rect_rows(0.1, L1, skip=(3,))),
              # q_2L: "0.1 (5.856 s < t < 5.856 s)" is an empty interval (errata)
              ("Eq. (11)", "rectangle", "q_2L", _rect_rows(0.1, L2, skip=(3,))),
              # q_1R: the row for the 2nd bump (3.24-3.48 s) is missing in print
              ("Eq. (12)", "rectangle", "q_1R", _rect_rows(0.15, R1, skip=(1,))),
              # q_2R: only these rows are consistent; the others contradict (errata)
              ("Eq. (12)", "rectangle", "q_2R", [("0", 5.256, False, 6.456, False),
                                                 ("0.15", 6.456, True, 6.696, True)])]
    rows = []
    for eq, kind, inp, lst in groups:
        for expr, lo, lo_c, hi, hi_c in lst:
            rows.append({"equation": eq, "kind": kind, "input": inp, "value": expr,
                         "t_lo": float(lo), "lo_closed": lo_c, "t_hi": float(hi),
                         "hi_closed": hi_c})
    return pd.DataFrame(rows)


def check_road_rows(knots_by_kind: dict, t_end: float = 10.0, n_inner: int = 9) -> pd.DataFrame:
    """Compare knots ``{kind: DataFrame}`` with every legible printed row.

    Inside each interval ``n_inner`` points are compared with the knots' value; at a closed
    end the printed value must equal one of the two one-sided limits (a step sits there).
    Returns the rows with ``max_error`` (m).
    """
    from ..simulate import Knots

    rows = printed_road_rows()
    errs = []
    for _, r in rows.iterrows():
        kn = knots_by_kind[r["kind"]]
        k = Knots(kn.index.to_numpy(float), kn[[r["input"]]].to_numpy(float))
        f = sm.lambdify(sm.Symbol("t"), sm.sympify(r["value"]), "numpy")
        value = lambda tt: np.broadcast_to(f(tt), np.shape(tt)).astype(float)  # noqa: E731
        hi = min(r["t_hi"], t_end)
        err = 0.0
        if hi > r["t_lo"]:
            tt = np.linspace(r["t_lo"], hi, n_inner + 2)[1:-1]
            err = float(np.max(np.abs(k.right(tt)[0][:, 0] - value(tt))))
        for end, closed in ((r["t_lo"], r["lo_closed"]), (r["t_hi"], r["hi_closed"])):
            if closed and np.isfinite(end):
                tt = np.array([end])
                v = value(tt)[0]
                lim = min(abs(k.left(tt)[0][0, 0] - v), abs(k.right(tt)[0][0, 0] - v))
                err = max(err, float(lim))
        errs.append(err)
    return rows.assign(max_error=errs)


# --------------------------------------------------------------------------------------------
# unilateral tyres (lift-off check)

def _track_functions(model, kind, speed, patch_length, align, profiles=None):
    """Per input: (a, placed bumps of its track); kink times; step times."""
    prof = profiles if profiles is not None else road_profiles(kind, speed, align)
    tracks, bounds, steps = [], [], []
    for name in model.inputs:
        a, side = model.input_positions[name]
        p = prof[side]
        tracks.append((a, p.components))
        bp = p.breakpoints()
        if patch_length:
            bp = np.concatenate([bp - patch_length / 2, bp + patch_length / 2])
        else:
            steps.extend((x + a) / speed for x in p.steps())
        bounds.extend((bp + a) / speed)
    return tracks, np.asarray(bounds), np.unique(np.round(steps, 12))


def _segment_road(tracks, speed, patch_length, t0, t1):
    """Fast r(t), ṙ(t) (arrays (k, m)) valid on one smooth segment [t0, t1] of the road."""
    lp = patch_length or 0.0
    parts = []
    for a, comps in tracks:
        s0, s1 = speed * t0 - a - lp / 2, speed * t1 - a + lp / 2
        mid = speed * (t0 + t1) / 2 - a
        if lp:
            active = [c for c in comps if c.x1 > s0 and c.x0 < s1]
        else:
            active = [c for c in comps if c.x0 <= mid <= c.x1]
        parts.append((a, active))

    def h_of(c, u):  # height of one bump, zero outside it
        inside = (u >= 0) & (u <= c.shape.length)
        return np.where(inside, c.shape.h(np.clip(u, 0, c.shape.length)), 0.0)

    def f(tt):
        tt = np.atleast_1d(np.asarray(tt, float))
        r = np.zeros((tt.size, len(parts)))
        rd = np.zeros_like(r)
        for j, (a, active) in enumerate(parts):
            s = speed * tt - a
            for c in active:
                if lp:
                    r[:, j] += (c.integral(s + lp / 2) - c.integral(s - lp / 2)) / lp
                    rd[:, j] += speed * (h_of(c, s + lp / 2 - c.x0)
                                         - h_of(c, s - lp / 2 - c.x0)) / lp
                else:
                    u = np.clip(s - c.x0, 0, c.shape.length)
                    r[:, j] += c.shape.h(u)
                    rd[:, j] += speed * c.shape.dh(u)
        return r, rd

    return f


def simulate_unilateral(model, kind: str, speed: float = SPEED, t_end: float = 10.0,
                        dt: float = 1e-3, patch_length: float | None = None,
                        align: bool = False, rtol: float = 1e-6, atol: float = 1e-8,
                        profiles: dict | None = None):
    """The linear model with tyres that can only push: total tyre force max(F, 0).

    ``F_i = F_0i + K_iu (q_i − Z_i) + C_iu (q̇_i − Ż_i)`` (static load F_0i from the linear
    model's equilibrium).  While F_i < 0 the wheel is airborne and the missing −F_i is added
    back on the wheel equation, so spring AND damper of that tyre carry nothing.  Integrated
    with ``solve_ivp`` (DOP853) restarted at every kink of the road; at an ideal step the
    tyre-damper impulse C_iu Δq / m_i is applied only if the tyre is in contact after it.

    Returns a DataFrame like :func:`bumplib.simulate` (q, q_dot, q_ddot, the road inputs and
    the dynamic ``tyre_force_*`` outputs, i.e. total − static, so the two are comparable).
    ``profiles`` ({"left": Profile, "right": Profile}) replaces the Sec. 2.2 roads of
    ``kind`` (which is then ignored).  Cheap: a 16-state ODE; a few seconds for 10 s.
    """
    from scipy.integrate import solve_ivp

    n, m = len(model.coordinates), len(model.inputs)
    Minv = np.linalg.inv(model.M)
    E = Minv @ model.B_rdot
    rows = [model.outputs[model.tyre_forces[name]] for name in model.inputs]
    Rq = np.array([o.rows["q"] for o in rows])
    Rqd = np.array([o.rows["q_dot"] for o in rows])
    Rr = np.array([o.rows["r"] for o in rows])
    Rrd = np.array([o.rows["r_dot"] for o in rows])
    F0 = np.array([o.static for o in rows])
    wheel = np.zeros((n, m))
    for j in range(m):
        wheel[int(np.argmax(np.abs(Rq[j]))), j] = 1.0   # the tyre acts on its wheel only
    tracks, bounds, steps = _track_functions(model, kind, speed, patch_length, align, profiles)

    def tyre_total(x, r, rd):
        q, qd = x[..., :n], x[..., n:]
        return F0 + q @ Rq.T + qd @ Rqd.T + r @ Rr.T + rd @ Rrd.T

    def accel(x, r, rd):
        F = tyre_total(x, r, rd)
        extra = np.maximum(-F, 0.0) @ wheel.T
        q, qd = x[..., :n], x[..., n:]
        return (r @ model.B_r.T + rd @ model.B_rdot.T - qd @ model.C.T - q @ model.K.T
                + extra) @ Minv.T

    tk = np.arange(int(round(t_end / dt)) + 1) * dt
    edges = np.unique(np.concatenate([[0.0], bounds[(bounds > 0) & (bounds < t_end)],
                                      steps[(steps > 0) & (steps < t_end)], [t_end]]))
    X = np.empty((tk.size, 2 * n))
    R = np.zeros((tk.size, m))
    RD = np.zeros((tk.size, m))
    x = np.zeros(2 * n)
    X[0] = x
    prev = None
    for a, b in zip(edges[:-1], edges[1:]):
        road = _segment_road(tracks, speed, patch_length, a, b)
        if prev is not None and np.any(np.isclose(steps, a, rtol=0, atol=1e-9)):
            r_minus, r_plus = prev(a)[0][0], road(a)[0][0]
            spring = F0 + x[:n] @ Rq.T + r_plus @ Rr.T
            dr = np.where(spring > 0, r_plus - r_minus, 0.0)
            x = x.copy()
            x[n:] += E @ dr

        def rhs(tt, xx, road=road):
            r, rd = road(tt)
            return np.concatenate([xx[n:], accel(xx, r[0], rd[0])])

        mask = (tk > a + 1e-12) & (tk <= b + 1e-12)
        sol = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=rtol, atol=atol,
                        t_eval=np.clip(tk[mask], a, b) if mask.any() else None)
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed on [{a}, {b}] s: {sol.message}")
        if mask.any():
            idx = np.flatnonzero(mask)
            X[idx] = sol.y.T[-mask.sum():]
            R[idx], RD[idx] = road(tk[idx])
        x = sol.y[:, -1].copy()
        prev = road
    r, rd = R, RD
    qdd = accel(X, r, rd)
    F = np.maximum(tyre_total(X, r, rd), 0.0)
    cols = {}
    for i, c in enumerate(model.coordinates):
        cols[c], cols[c + "_dot"], cols[c + "_ddot"] = X[:, i], X[:, n + i], qdd[:, i]
    for j, name in enumerate(model.inputs):
        cols[name] = r[:, j]
        cols[model.tyre_forces[name]] = F[:, j] - F0[j]
    return pd.DataFrame(cols, index=pd.Index(tk, name="t"))


def min_tyre_forces(model, results) -> pd.Series:
    """Minimum TOTAL tyre force (static + dynamic, N) per input over a simulation."""
    return pd.Series({name: model.outputs[o].static + float(results[o].min())
                      for name, o in model.tyre_forces.items()})


def max_wheel_acceleration(results) -> float:
    """Largest |Z_i''| (m/s²) of the four wheels over a simulation (divide by g for 'g')."""
    return float(results[[f"Z_{w}_ddot" for w in WHEELS]].abs().max().max())


# --------------------------------------------------------------------------------------------
# figures 5-22

#: (first figure number, profile) for Sec. 3.2; each profile has six figures in this order
FIGURES = {"trapezoid": 5, "semi-sine": 11, "rectangle": 17}
PANELS = [  # (title, [(column, label)], unit)
    ("Vertical displacements Z, Z_a", [("Z", "Z"), ("Z_a", "Z_a")], "m"),
    ("Roll and pitch angular vibrations", [("phi", "φ (roll)"), ("theta", "θ (pitch)")], "rad"),
    ("Vertical acceleration Z''", [("Z_ddot", "Z''")], "m/s²"),
    ("Vertical acceleration Z_a''", [("Z_a_ddot", "Z_a''")], "m/s²"),
    ("Pitch angular acceleration", [("theta_ddot", "θ''")], "rad/s²"),
    ("Roll angular acceleration", [("phi_ddot", "φ''")], "rad/s²"),
]


def plot_figures(results: dict, kind: str, xlim=(0, 10)):
    """The six figures of one profile (Figs 5-10, 11-16 or 17-22) as a 3 x 2 grid.

    ``results`` maps a label ("ideal", "enveloped", "unilateral" …) to a simulation
    DataFrame; the first is drawn solid, the others dashed.
    """
    import matplotlib.pyplot as plt

    first = FIGURES[kind]
    fig, axes = plt.subplots(3, 2, figsize=(11, 7.5), sharex=True)
    styles = ["-", "--", ":", "-."]
    for k, (ax, (title, cols, unit)) in enumerate(zip(axes.flat, PANELS)):
        for i, (label, res) in enumerate(results.items()):
            for c, clabel in cols:
                name = clabel if len(results) == 1 else f"{clabel} {label}"
                ax.plot(res.index, res[c], styles[i % 4], lw=0.9, label=name)
        ax.set_title(f"Fig. {first + k}  {title} ({kind})", fontsize=9)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="upper right")
        ax.set_xlim(*xlim)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.tight_layout()
    return fig, axes


def peak_table(results: dict) -> pd.DataFrame:
    """Max and min of every plotted quantity per profile: rows "quantity [unit]", columns
    (kind, stat)."""
    cols = [c for _, cs, _ in PANELS for c, _ in cs]
    units = {c: unit for _, cs, unit in PANELS for c, _ in cs}
    out = {}
    for kind, res in results.items():
        out[(kind, "max")] = res[cols].max()
        out[(kind, "min")] = res[cols].min()
    return pd.DataFrame(out).rename(index=lambda c: f"{c} [{units[c]}]")


# --------------------------------------------------------------------------------------------
# Sec. 4, Eqs (13)-(15)

def speed_loss(v0: float, height: float, g: float = float(STANDARD_GRAVITY)) -> float:
    """Δv = v0 − sqrt(v0² − 2 g h) (m/s), Eqs (13)-(15): kinetic -> potential energy.

    ``v0`` in m/s, ``height`` in m.  (Rotational energy of the wheels and the suspension are
    ignored, as in the paper.)
    """
    v0, h = float(v0), float(height)
    if v0 <= 0 or h < 0:
        raise ValueError(f"need v0 > 0 m/s and height >= 0 m, got v0={v0}, height={h}")
    disc = v0**2 - 2 * g * h
    if disc < 0:
        raise ValueError(f"a vehicle at {v0:g} m/s cannot climb {h:g} m "
                         f"(needs v0 >= {np.sqrt(2 * g * h):.3f} m/s)")
    return v0 - np.sqrt(disc)


# --------------------------------------------------------------------------------------------
# helpers for the qualitative claims of Sec. 3.2

def smear_steps(knots: pd.DataFrame, width: float) -> pd.DataFrame:
    """Replace every step (repeated time) of road knots by a ramp of ``width`` seconds.

    A Simulink ``Derivative`` block fed with a stepped signal outputs Δr / h for one solver
    step h: the damper then sees a pulse of height C Δr / h instead of an impulse, with the
    same area.  A ramp of width h reproduces that (the spring sees a ramp instead of a step,
    a difference of order h).  ``width`` must be smaller than the gaps between knots.
    """
    t = knots.index.to_numpy(float).copy()
    dup = np.flatnonzero(np.diff(t) == 0) + 1
    gaps = np.diff(np.unique(t))
    if width <= 0 or (gaps.size and width > gaps.min() * (1 + 1e-9)):
        raise ValueError(f"width must be in (0, {gaps.min() if gaps.size else np.inf:g}] s "
                         f"(the smallest gap between knots), got {width}")
    t[dup] += width
    out = knots.set_axis(pd.Index(t, name=knots.index.name)).sort_index(kind="stable")
    # a ramp ending on the next knot: keep one row (the values are equal there)
    tt = out.index.to_numpy(float)
    same = np.r_[np.isclose(tt[1:], tt[:-1], rtol=0, atol=1e-12), False]
    out = out[~same]
    return out.set_axis(pd.Index(np.round(out.index.to_numpy(float), 12),
                                 name=knots.index.name))


def burst_count(series: pd.Series, window: float = 0.3, prominence: float = 0.25) -> int:
    """Number of vibration 'ranges': peaks of the running RMS (``window`` s) of a signal
    whose prominence is at least ``prominence`` times the largest RMS value."""
    from scipy.signal import find_peaks

    dt = float(series.index[1] - series.index[0])
    n = max(int(round(window / dt)), 1)
    env = np.sqrt((series**2).rolling(n, center=True, min_periods=1).mean().to_numpy())
    peaks, _ = find_peaks(env, prominence=prominence * env.max())
    return len(peaks)


def one_track_runs(model, kind: str, t_end: float = 10.0, dt: float = 1e-3) -> dict:
    """Linear responses to the left bumps only and to the right bumps only (they add up
    to the full response): ``{"left": DataFrame, "right": DataFrame}``."""
    from ..roads import wheel_inputs
    from ..simulate import simulate

    prof = road_profiles(kind)
    out = {}
    for side in ("left", "right"):
        kn = wheel_inputs(model, speed=SPEED, t_end=t_end, dt=dt, **{side: prof[side]})
        out[side] = simulate(model, kn, t_end=t_end, dt=dt, check_tyres=False)
    return out


# --------------------------------------------------------------------------------------------
# Sec. 4: single bumps and the phone on the rear seat

#: Sec. 4 test bumps (both wheel tracks), crossed at 30 km/h.  The paper gives width and
#: height only; the trapezoid's 0.05 m ramps / 0.10 m plateau split is an assumption.
TEST_BUMPS = {"trapezoid": {"height": 0.15, "length": 0.20, "ramp": 0.05, "plateau": 0.10},
              "semi-sine": {"height": 0.10, "length": 0.30}}

#: phone position on the rear seat relative to G (m): x forward, y LEFT, h up.  Assumed: the
#: paper says only "at the rear seat position"; 0.85 m behind the driver's seat (r_x = 0.65 m
#: ahead of G), on the right-hand cushion, 0.25 m above G; the phone is taken as fixed to
#: the body (no cushion dynamics).
PHONE = {"x": -0.20, "y": -0.35, "h": 0.25}


def test_bump(kind: str, x0: float = 0.0):
    """One Sec. 4 bump as a profile starting at x0 (m); same on both tracks."""
    from .. import roads

    b = TEST_BUMPS.get(kind)
    if b is None:
        raise ValueError(f"Sec. 4 tested {sorted(TEST_BUMPS)}, not {kind!r}")
    if kind == "trapezoid":
        return roads.trapezoid(b["height"], b["ramp"], b["plateau"], x0=x0)
    return roads.half_sine(b["height"], b["length"], x0=x0)


def body_point_acceleration(results: pd.DataFrame, x: float, y: float, h: float,
                            g: float = float(STANDARD_GRAVITY)) -> pd.DataFrame:
    """What an accelerometer fixed to the body at (x fwd, y left, h up from G) reads, in the
    vehicle frame (ISO 8855, x forward, y left, z up), with the static 1 g removed.

    Small angles, θ nose down and φ right side up (Eq. (4))::

        a_x = h θ'' − g θ        (pitch moves the point forward; the tilted x axis sees g θ)
        a_y = h φ'' − g φ        (roll moves it to the left; the tilted y axis sees g φ)
        a_z = Z'' − x θ'' − y φ''

    Returns a DataFrame ``ax, ay, az`` (m/s²) on the index of ``results``.
    """
    th, ph = results["theta"], results["phi"]
    thdd, phdd = results["theta_ddot"], results["phi_ddot"]
    return pd.DataFrame({"ax": h * thdd - g * th, "ay": h * phdd - g * ph,
                         "az": results["Z_ddot"] - x * thdd - y * phdd})


def test_drive(model, kind: str, t_bump: float = 10.0, t_end: float = 20.0,
               dt: float = 1e-3, patch_length: float | None = 0.2,
               phone: dict | None = None, unilateral: bool = False) -> pd.DataFrame:
    """Sec. 4 run: 30 km/h over one test bump on both tracks, front axle at the bump at
    ``t_bump``; the simulation plus the phone's ``ax, ay, az`` (vehicle frame, no gravity).
    ``unilateral=True`` uses :func:`simulate_unilateral` (tyres cannot pull)."""
    from ..roads import wheel_inputs
    from ..simulate import simulate

    prof = test_bump(kind, x0=SPEED * t_bump)
    kn = wheel_inputs(model, left=prof, right=prof, speed=SPEED, t_end=t_end, dt=dt,
                      patch_length=patch_length)
    if unilateral:
        res = simulate_unilateral(model, kind, t_end=t_end, dt=dt, patch_length=patch_length,
                                  profiles={"left": prof, "right": prof})
    else:
        res = simulate(model, kn, t_end=t_end, dt=dt, check_tyres=False)
    ph = dict(PHONE, **(phone or {}))
    return res.join(body_point_acceleration(res, ph["x"], ph["y"], ph["h"]))


def lift_off_note(model, results) -> str:
    """One line per wheel whose total tyre force becomes tensile: first time and minimum."""
    lines = []
    for name, o in model.tyre_forces.items():
        total = model.outputs[o].static + results[o].to_numpy()
        if total.min() < 0:
            t0 = float(results.index[int(np.argmax(total < 0))])
            lines.append(f"{name}: lifts off first at t = {t0:.3f} s, minimum total tyre force "
                         f"{total.min():.0f} N (linear model not valid there)")
    return "\n".join(lines) if lines else "all tyres stay on the road"
