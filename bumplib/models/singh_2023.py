"""Singh & Singh 2023: 7-DoF full car on rural-road bumps (notebook 05).

M. K. Singh, B. R. Singh, "Analysis and Design of Light Vehicles for Rural Roads Considering
Vibration and Its Performance", International Journal of Intelligent Systems and Applications
in Engineering (IJISAE), 2023 (submitted 01/11/2022, accepted 03/02/2023).  Model: Figs 1-2,
Eqs (1)-(15); parameters: Table-1; results: Figs 3-8 and Tables 2-7 (Sec. 5).

::

        plan view (x forward, y left)                    side view
                                                  front            rear
   FL (x21) ●───── a ─────●───── b ───── ● RL (x12)     ●──── a ──── G ── b ──●  body m_s, I_p (θ)
            │             G (z, θ, φ)     │          k_f ╱ ╟ c_f            k_r ╱ ╟ c_r
          tw_f/2                        tw_r/2        ┌──┴─┴──┐            ┌──┴─┴──┐
            │                              │           │ m_uf  │ z_fl       │ m_ur  │ z_rl
   FR (x22) ●─────────────────────────────● RR (x11)  └──┬────┘            └──┬────┘
                                                      k_t ╱  (c_t)          k_t ╱
     body roll φ (I_r) about x                      ═════╧═══ r_fl      ═══════╧═══ r_rl

Coordinates (all from static equilibrium, ISO 8855 axes x forward, y left, z up):
z (m, body bounce at the centre of gravity G), θ (rad, pitch, positive NOSE DOWN), φ (rad,
roll, positive LEFT side up), z_fl, z_fr, z_rl, z_rr (m, up, wheel hops).  Inputs r_fl, r_fr,
r_rl, r_rr (m, road height under each tyre).  Body corner heights above the suspensions::

    z_c,fl = z − a θ + (tw_f/2) φ      z_c,fr = z − a θ − (tw_f/2) φ
    z_c,rl = z + b θ + (tw_r/2) φ      z_c,rr = z + b θ − (tw_r/2) φ

Forces: suspension k_f, c_f (front corners) and k_r, c_r (rear corners) between corner and
wheel; tyre k_t (and c_t) between wheel and road.  All linear, so T, V, D below give the Newton
equations the paper meant to write in (13)-(15) (and (1)-(12) for the wheels).

Mapping to the paper's symbols (Sec. 3.1-3.2): wheels x21 = FL, x22 = FR (mass m_2/2 = m_uf,
k1 = k3 = k_f, c1 = c3 = c_f), x12 = RL, x11 = RR (mass m_1/2 = m_ur, k2 = k4 = k_r,
c2 = c4 = c_r); body corners z1 = FL, z2 = RL, z3 = FR, z4 = RR; m = m_s, I = I_p or I_r.
The paper prints no tyre stiffness, track width, bump shape or bump length: see
``data/params/singh_2023.toml`` [assumptions] and the notebook.
"""
from __future__ import annotations

import io
import math
import warnings
from functools import lru_cache

import numpy as np
import pandas as pd
import sympy as sm

from .. import roads as _roads
from ..lagrange import LagrangianSystem, dynamicsymbols, symbols_with_kinds, t
from ..numeric import from_system
from ..simulate import WheelLiftWarning, simulate

STANDARD_GRAVITY = sm.Float(9.80665)  # m/s², ISO 80000-3
PAPER = "singh_2023"
WHEELS = ("fl", "fr", "rl", "rr")
COORDINATES = ("z", "theta", "phi", "z_fl", "z_fr", "z_rl", "z_rr")
INPUTS = tuple(f"r_{w}" for w in WHEELS)
#: bump heights (m) and speeds (km/h) of Figs 3-8 / Tables 2-7
HEIGHTS = (0.025, 0.050, 0.075, 0.100, 0.125, 0.150)
SPEEDS_KMH = (25, 50, 75, 100, 125)
#: Indian Roads Congress IRC:99-1988 speed breaker: circular hump, 3.7 m chord (0.10 m high)
IRC99_CHORD = 3.7
#: time (s) the car runs on flat road before the front wheels reach the bump
LEAD_TIME = 0.25


@lru_cache(maxsize=None)
def parameters():
    """Parameter symbols by name and their kinds: ``(dict name -> Symbol, kinds)``."""
    syms, kinds = symbols_with_kinds({"m_s m_uf m_ur": "mass", "I_p I_r": "inertia",
                                      "k_f k_r k_t": "stiffness", "c_f c_r c_t": "damping",
                                      "a b tw_f tw_r": "length"})
    return {s.name: s for s in syms}, kinds


def _p():
    return parameters()[0]


def coordinates():
    """The seven dynamicsymbols z, θ, φ, z_fl, z_fr, z_rl, z_rr (order of the equations)."""
    return dynamicsymbols(" ".join(COORDINATES))


def inputs():
    """Road inputs r_fl, r_fr, r_rl, r_rr (dynamicsymbols)."""
    return dynamicsymbols(" ".join(INPUTS))


def corner_heights(z, theta, phi) -> dict:
    """Body heights above the four suspensions (m), ISO 8855 signs (see module doc)."""
    p = _p()
    a, b, wf, wr = p["a"], p["b"], p["tw_f"] / 2, p["tw_r"] / 2
    return {"fl": z - a * theta + wf * phi, "fr": z - a * theta - wf * phi,
            "rl": z + b * theta + wr * phi, "rr": z + b * theta - wr * phi}


def _axle(w):
    return "f" if w.startswith("f") else "r"


@lru_cache(maxsize=None)
def system() -> LagrangianSystem:
    """T, V, D of the 7-DoF full car (Fig. 2); the equations are derived, not typed in."""
    p, kinds = parameters()
    z, th, ph, *wh = coordinates()
    wheels = dict(zip(WHEELS, wh))
    road = dict(zip(WHEELS, inputs()))
    d = lambda f: f.diff(t)  # noqa: E731
    zc = corner_heights(z, th, ph)
    m_u = {w: p["m_u" + _axle(w)] for w in WHEELS}
    k_s = {w: p["k_" + _axle(w)] for w in WHEELS}
    c_s = {w: p["c_" + _axle(w)] for w in WHEELS}
    T = (p["m_s"] * d(z) ** 2 + p["I_p"] * d(th) ** 2 + p["I_r"] * d(ph) ** 2
         + sum(m_u[w] * d(wheels[w]) ** 2 for w in WHEELS)) / 2
    V = (sum(k_s[w] * (zc[w] - wheels[w]) ** 2 for w in WHEELS)
         + sum(p["k_t"] * (wheels[w] - road[w]) ** 2 for w in WHEELS)) / 2
    D = (sum(c_s[w] * (d(zc[w]) - d(wheels[w])) ** 2 for w in WHEELS)
         + sum(p["c_t"] * (d(wheels[w]) - d(road[w])) ** 2 for w in WHEELS)) / 2
    V_gravity = STANDARD_GRAVITY * (p["m_s"] * z + sum(m_u[w] * wheels[w] for w in WHEELS))
    outputs = {}
    for w in WHEELS:
        # dynamic tyre force, compression positive (N)
        outputs[f"tyre_force_{w}"] = (p["k_t"] * (road[w] - wheels[w])
                                      + p["c_t"] * (d(road[w]) - d(wheels[w])))
        outputs[f"suspension_{w}"] = zc[w] - wheels[w]     # m, extension positive
        outputs[f"z_c{w}"] = zc[w]                         # body corner height (m)
    return LagrangianSystem(
        T, V, D, [z, th, ph, *wh], list(road.values()), V_gravity=V_gravity,
        parameter_kinds=kinds, outputs=outputs,
        tyre_forces={f"r_{w}": f"tyre_force_{w}" for w in WHEELS},
        input_positions={"r_fl": (0, "left"), "r_fr": (0, "right"),
                         "r_rl": (p["a"] + p["b"], "left"),
                         "r_rr": (p["a"] + p["b"], "right")},
        name="Singh 2023 7-DoF full car",
        source="Singh & Singh, IJISAE 2023, Fig. 2, Eqs (13)-(15), Table-1")


def build(params):
    """Numeric :class:`~bumplib.numeric.LinearModel` for a parameter set (SI)."""
    return from_system(system(), params)


# --------------------------------------------------------------------------------------------
# the equations as printed

def printed_equations() -> dict:
    """Eqs (1)-(4), (6), (11), (12), (13), (14) transcribed AS PRINTED, in this module's symbols.

    Substitutions, all stated by the paper itself: x21 -> z_fl, x22 -> z_fr, x12 -> z_rl,
    x11 -> z_rr (wheel order of Sec. 3.1), m_2/2 -> m_uf, m_1/2 -> m_ur, k1 = k3 -> k_f,
    c1 = c3 -> c_f, k2 = k4 -> k_r, c2 = c4 -> c_r ("we consider stiffness and damping
    coefficient are equal"), m -> m_s, I -> I_p.  The body corner displacements z1..z4 of
    Eq. (13) (named in Sec. 3.2, never related to z, θ, φ) are replaced by
    :func:`corner_heights` (z1 = FL, z2 = RL, z3 = FR, z4 = RR, the order of k1..k4).

    Not transcribed: (5) and (7) are (3) and (4) with k3 = k1, c3 = c1, k4 = k2, c4 = c2
    (identical after the substitution); (8) and (10) contain OCR-illegible symbols
    ("c_2 x_11 + c_2", "c_2(ẋ_11 − m̄ ẋ_12)") and are printed legibly again as (12); (9) is an
    intermediate step of (11); (15) (roll) is cut off after its sixth term.  These appear in
    ``data/errata/singh_2023.csv`` as rows without a term.
    """
    p = _p()
    m_s, m_uf, m_ur, I_p = p["m_s"], p["m_uf"], p["m_ur"], p["I_p"]
    k1 = k3 = p["k_f"]
    c1 = c3 = p["c_f"]
    k2 = k4 = p["k_r"]
    c2 = c4 = p["c_r"]
    a, b = p["a"], p["b"]
    z, th, ph, x21, x22, x12, x11 = coordinates()
    d = lambda f: f.diff(t)  # noqa: E731
    dd = lambda f: f.diff(t, 2)  # noqa: E731
    zc = corner_heights(z, th, ph)
    z1, z2, z3, z4 = zc["fl"], zc["rl"], zc["fr"], zc["rr"]
    eqs = {
        # Eq. (1): m2/2 ẍ21 + k1(x21 − x12) + c1(ẋ21 − ẋ12) = 0
        "Eq. (1)": ("z_fl", sm.Eq(m_uf * dd(x21) + k1 * (x21 - x12) + c1 * (d(x21) - d(x12)), 0)),
        # Eq. (2): m1/2 ẍ12 − k1(x21 − x12) − c1(ẋ21 − ẋ12) + k2 x12 + c2 ẋ12 = 0
        "Eq. (2)": ("z_rl", sm.Eq(m_ur * dd(x12) - k1 * (x21 - x12) - c1 * (d(x21) - d(x12))
                                  + k2 * x12 + c2 * d(x12), 0)),
        # Eq. (3): m2/2 ẍ22 + k3 x22 + c3 ẋ22 = 0   (Eq. (5) is the same with k1, c1)
        "Eq. (3)": ("z_fr", sm.Eq(m_uf * dd(x22) + k3 * x22 + c3 * d(x22), 0)),
        # Eq. (4): m1/2 ẍ11 + k4 x11 + c4 ẋ11 = 0   (Eq. (7) is the same with k2, c2)
        "Eq. (4)": ("z_rr", sm.Eq(m_ur * dd(x11) + k4 * x11 + c4 * d(x11), 0)),
        # Eq. (6): m2/2 (ẍ21 − ẍ22) + k1(x21 − x12 − x22) + c1(ẋ21 − ẋ12 − ẋ22) = 0
        "Eq. (6)": ("z_fl", sm.Eq(m_uf * (dd(x21) - dd(x22)) + k1 * (x21 - x12 - x22)
                                  + c1 * (d(x21) - d(x12) - d(x22)), 0)),
        # Eq. (11): m2/2 (ẍ21 − ẍ22) − k1 x12 − c1 ẋ12 = 0   (after setting x21 = x22)
        "Eq. (11)": ("z_fl", sm.Eq(m_uf * (dd(x21) - dd(x22)) - k1 * x12 - c1 * d(x12), 0)),
        # Eq. (12): m1/2 (ẍ11 − ẍ12) + k1(x22 − x12) + c1(ẋ21 − ẋ12) + k2(x11 − x12)
        #           + c2(ẋ11 − ẋ12) = 0   (second printed line, with k1 = k3, c1 = c3, k2 = k4)
        "Eq. (12)": ("z_rr", sm.Eq(m_ur * (dd(x11) - dd(x12)) + k1 * (x22 - x12)
                                   + c1 * (d(x21) - d(x12)) + k2 * (x11 - x12)
                                   + c2 * (d(x11) - d(x12)), 0)),
        # Eq. (13), bounce: m z̈ − c1(ż1 − ẋ12) − k1(z1 − x21) − c2(ż2 − ẋ12) − k2(z2 − ẋ12)
        #   − k2(z2 − ẋ12) − k3(z3 − x22) − c4(ż4 − x11) − k4(z4 − x11) = 0, as printed (the
        #   k2 term twice, a dot on x12 in a spring term, none on x11 in a damper term); the
        #   fragment "c_3(ż_3 − ẋ_22)" printed below the equation (OCR: at the start of
        #   Sec. 3.3) is taken as its missing damper term, with the minus of its neighbours.
        "Eq. (13)": ("z", sm.Eq(m_s * dd(z) - c1 * (d(z1) - d(x12)) - k1 * (z1 - x21)
                                - c2 * (d(z2) - d(x12)) - k2 * (z2 - d(x12))
                                - k2 * (z2 - d(x12)) - k3 * (z3 - x22) - c3 * (d(z3) - d(x22))
                                - c4 * (d(z4) - x11) - k4 * (z4 - x11), 0)),
        # Eq. (14), pitch: I θ̈ − b k2(x12 − bθ) − b c2(ẋ12 − bθ̇) − b k4(x11 − bθ)
        #   − b c4(ẋ11 − bθ̇) + a k4(x21 − aθ) + a c1(ẋ21 − aθ̇) + a k3(x22 − aθ)
        #   + a c3(ẋ22 − aθ̇) = 0   (k4 where the front spring k1 belongs, as printed)
        "Eq. (14)": ("theta", sm.Eq(I_p * dd(th) - b * k2 * (x12 - b * th)
                                    - b * c2 * (d(x12) - b * d(th)) - b * k4 * (x11 - b * th)
                                    - b * c4 * (d(x11) - b * d(th)) + a * k4 * (x21 - a * th)
                                    + a * c1 * (d(x21) - a * d(th)) + a * k3 * (x22 - a * th)
                                    + a * c3 * (d(x22) - a * d(th)), 0)),
    }
    return eqs


# --------------------------------------------------------------------------------------------
# published results, transcribed from the OCR text of Tables 2-7 and Sec. 5

#: Tables 2-7 row by row.  ``row`` 0 is the first row of a case (the "maximum amplitude" and
#: its "Time"); rows 1.. are the further amplitude/time pairs Tables 5-6 list.  Table 6's
#: 100 km/h third row is printed twice (once "2.58", once "2.5s"); 2.5 s is used.
PUBLISHED_TABLES = """table,height,speed_kmh,row,amplitude,time
Tab. 2,0.025,25,0,0.026,4.0
Tab. 2,0.025,50,0,0.027,2.0
Tab. 2,0.025,75,0,0.027,1.4
Tab. 2,0.025,100,0,0.026,1.1
Tab. 2,0.025,125,0,0.025,1.0
Tab. 3,0.050,25,0,0.050,4.0
Tab. 3,0.050,50,0,0.050,2.2
Tab. 3,0.050,75,0,0.048,1.7
Tab. 3,0.050,100,0,0.047,1.5
Tab. 3,0.050,125,0,0.046,1.3
Tab. 4,0.075,25,0,0.075,4.0
Tab. 4,0.075,50,0,0.075,2.0
Tab. 4,0.075,75,0,0.075,1.5
Tab. 4,0.075,100,0,0.074,1.2
Tab. 4,0.075,125,0,0.073,1.0
Tab. 5,0.100,25,0,0.080,3.9
Tab. 5,0.100,25,1,-0.001,4.1
Tab. 5,0.100,25,2,0.003,5.0
Tab. 5,0.100,50,0,0.098,1.9
Tab. 5,0.100,50,1,-0.022,2.3
Tab. 5,0.100,50,2,0.015,3.2
Tab. 5,0.100,50,3,-0.002,4.5
Tab. 5,0.100,50,4,0.000,5.5
Tab. 5,0.100,75,0,0.097,1.4
Tab. 5,0.100,100,0,0.082,1.2
Tab. 5,0.100,125,0,0.092,1.3
Tab. 6,0.125,25,0,0.137,1.2
Tab. 6,0.125,25,1,0.55,-0.55
Tab. 6,0.125,25,2,0.025,2.5
Tab. 6,0.125,25,3,0.000,4.5
Tab. 6,0.125,50,0,0.131,1.4
Tab. 6,0.125,50,1,-0.016,1.6
Tab. 6,0.125,50,2,0.000,3.0
Tab. 6,0.125,50,3,0.001,5.0
Tab. 6,0.125,75,0,0.126,4.0
Tab. 6,0.125,75,1,-0.040,1.7
Tab. 6,0.125,75,2,0.015,2.7
Tab. 6,0.125,75,3,-0.001,3.7
Tab. 6,0.125,75,4,0.001,5.5
Tab. 6,0.125,100,0,0.080,0.6
Tab. 6,0.125,100,1,-0.035,1.6
Tab. 6,0.125,100,2,0.015,2.5
Tab. 6,0.125,100,3,0.000,3.6
Tab. 6,0.125,125,0,0.095,0.7
Tab. 6,0.125,125,1,-0.040,1.6
Tab. 6,0.125,125,2,0.015,2.6
Tab. 6,0.125,125,3,-0.005,3.5
Tab. 6,0.125,125,4,0.000,4.2
Tab. 7,0.150,25,0,0.161,2.0
Tab. 7,0.150,50,0,0.151,1.0
Tab. 7,0.150,75,0,0.150,1.5
Tab. 7,0.150,100,0,0.150,4.0
Tab. 7,0.150,125,0,0.142,1.5
"""

#: The same first rows as quoted in the running text ("It is observed that at bump height
#: ... vibration amplitudes are ... die out time ..."), Sec. 5.1-5.6.
PUBLISHED_TEXT = """section,height,speed_kmh,amplitude,time
Sec. 5.1,0.025,25,0.026,4.0
Sec. 5.1,0.025,50,0.027,2.0
Sec. 5.1,0.025,75,0.027,1.4
Sec. 5.1,0.025,100,0.026,1.1
Sec. 5.1,0.025,125,0.025,1.0
Sec. 5.2,0.050,25,0.050,4.0
Sec. 5.2,0.050,50,0.050,2.2
Sec. 5.2,0.050,75,0.048,1.7
Sec. 5.2,0.050,100,0.047,1.5
Sec. 5.2,0.050,125,0.046,1.3
Sec. 5.3,0.075,25,0.075,4.0
Sec. 5.3,0.075,50,0.075,2.0
Sec. 5.3,0.075,75,0.075,1.5
Sec. 5.3,0.075,100,0.074,1.2
Sec. 5.3,0.075,125,0.073,1.0
Sec. 5.4,0.100,25,0.080,3.9
Sec. 5.4,0.100,50,0.098,1.9
Sec. 5.4,0.100,75,0.097,1.4
Sec. 5.4,0.100,100,0.082,1.2
Sec. 5.4,0.100,125,0.097,1.3
Sec. 5.5,0.125,25,0.137,1.2
Sec. 5.5,0.125,50,0.131,1.4
Sec. 5.5,0.125,75,0.126,4.0
Sec. 5.5,0.125,100,0.124,1.3
Sec. 5.5,0.125,125,0.125,2.0
Sec. 5.6,0.150,25,0.161,2.0
Sec. 5.6,0.150,50,0.151,1.0
Sec. 5.6,0.150,75,0.150,1.5
Sec. 5.6,0.150,100,0.150,4.0
Sec. 5.6,0.150,125,0.42,1.5
"""


#: A second, later die-out time the same paragraph gives for a case whose first-row "Time" it
#: has just called the die-out time (Sec. 5.4: "at low speed (i.e., 25 km/hr) ... time taken was
#: found larger up to 5.0 seconds, at 50km/hr ... with 4.5 seconds"; Sec. 5.5: "at low speed
#: ... larger from 1.2 to 4.5 seconds and at 125 km/hr ... least up to 4.2 second").  Each
#: equals the time of one of the last two listed rows of its case (Tables 5-6).
PUBLISHED_TEXT_DIEOUT = """section,height,speed_kmh,time
Sec. 5.4,0.100,25,5.0
Sec. 5.4,0.100,50,4.5
Sec. 5.5,0.125,25,4.5
Sec. 5.5,0.125,125,4.2
"""


def published_text_dieout() -> pd.DataFrame:
    """The second die-out times of Sec. 5.4-5.5 (s), one row per case."""
    return pd.read_csv(io.StringIO(PUBLISHED_TEXT_DIEOUT))


def published_tables() -> pd.DataFrame:
    """Tables 2-7 as printed: one row per amplitude/time pair (m, s)."""
    return pd.read_csv(io.StringIO(PUBLISHED_TABLES))


def published_text() -> pd.DataFrame:
    """The first-row values as quoted in the text of Sec. 5.1-5.6 (m, s)."""
    return pd.read_csv(io.StringIO(PUBLISHED_TEXT))


def published_main() -> pd.DataFrame:
    """The 30 first rows (maximum amplitude and its time), indexed by (height, speed_kmh)."""
    df = published_tables()
    return df[df["row"] == 0].set_index(["height", "speed_kmh"])[["table", "amplitude",
                                                                 "time"]]


def flag_rows(max_bump: float = 2 * max(HEIGHTS)) -> pd.DataFrame:
    """Rows of Tables 2-7 that contradict the text or themselves, found by rule.

    Rules: (1) table value differs from the value the text quotes for the same case;
    (2) a negative time; (3) a displacement larger than ``max_bump`` (default twice the
    largest bump, 0.30 m: a damped car overshoots a bump, but not by a factor of two) in the
    table or the text; (4) within a case, times out of order (the row whose removal restores the
    order is flagged); (5) the text gives a second, different die-out time for a case whose
    first-row time it calls the die-out time (:data:`PUBLISHED_TEXT_DIEOUT`; detail starts
    with "die-out", so it concerns the die-out reading of the "Time" only).
    """
    tab = published_tables()
    txt = published_text().set_index(["height", "speed_kmh"])
    flags = []
    for _, r in tab.iterrows():
        key = (r["height"], r["speed_kmh"])
        where = f"{r['table']} {r['height']:.3f} m, {r['speed_kmh']} km/h, row {r['row']}"
        if r["row"] == 0:
            q = txt.loc[key]
            for col, unit in (("amplitude", "m"), ("time", "s")):
                if not math.isclose(r[col], q[col], abs_tol=1e-9):
                    flags.append({"where": where, "rule": "table vs text",
                                  "detail": f"{col}: table {r[col]:g} {unit}, "
                                            f"{q['section']} text {q[col]:g} {unit}"})
            if abs(q["amplitude"]) > max_bump:
                flags.append({"where": where, "rule": "implausibly large",
                              "detail": f"{q['section']} text amplitude {q['amplitude']:g} m "
                                        f"> {max_bump:g} m"})
        if r["time"] < 0:
            flags.append({"where": where, "rule": "negative time",
                          "detail": f"time {r['time']:g} s"})
        if abs(r["amplitude"]) > max_bump:
            flags.append({"where": where, "rule": "implausibly large",
                          "detail": f"amplitude {r['amplitude']:g} m > {max_bump:g} m"})
    for key, g in tab.groupby(["table", "height", "speed_kmh"]):
        times = g.sort_values("row")["time"].to_numpy()
        for i in range(1, len(times)):
            if times[i] >= 0 and times[i - 1] >= 0 and times[i] < times[i - 1]:
                # blame the row whose removal restores the order of its neighbours
                j = i - 1 if (i < 2 or times[i - 2] <= times[i]) else i
                other = times[i] if j == i - 1 else times[i - 1]
                flags.append({"where": f"{key[0]} {key[1]:.3f} m, {key[2]} km/h, row {j}",
                              "rule": "time out of order",
                              "detail": f"time {times[j]:g} s is out of order with the "
                                        f"neighbouring row's {other:g} s"})
    for _, d in published_text_dieout().iterrows():
        key = (d["height"], d["speed_kmh"])
        r = tab[(tab["height"] == key[0]) & (tab["speed_kmh"] == key[1])
                & (tab["row"] == 0)].iloc[0]
        first = txt.loc[key, "time"]
        if not math.isclose(first, d["time"], abs_tol=1e-9):
            where = f"{r['table']} {r['height']:.3f} m, {r['speed_kmh']} km/h, row 0"
            flags.append({"where": where,
                          "rule": "two die-out times",
                          "detail": f"die-out: {d['section']} text calls {first:g} s the die-out "
                                    f"time, then says {d['time']:g} s (table {r['time']:g} s)"})
    return pd.DataFrame(flags, columns=["where", "rule", "detail"])


def flag_index(flags: pd.DataFrame | None = None) -> dict:
    """``{"Tab. 6 0.125 m, 25 km/h, row 1": [detail, ...]}`` from :func:`flag_rows`."""
    flags = flag_rows() if flags is None else flags
    out = {}
    for _, f in flags.iterrows():
        out.setdefault(f["where"], []).append(f["detail"])
    return out


def flag_note(flagged: dict, table: str, height: float, speed_kmh, row: int,
              quantity: str) -> str:
    """The flagged details of one table row that concern ``quantity`` ("amplitude"/"time")."""
    where = f"{table} {height:.3f} m, {speed_kmh} km/h, row {row}"
    return "; ".join(n for n in flagged.get(where, []) if n.startswith(quantity))


def case_id(table: str, height: float, speed_kmh) -> str:
    """Ledger id stem of one case, e.g. ``tab6_h125_v25``."""
    return f"{table.replace('. ', '').lower()}_h{int(round(height * 1000)):03d}_v{speed_kmh}"


def claim_first_rows(led, base: pd.DataFrame, tol: float, note: str, lift=(),
                     flagged: dict | None = None) -> list:
    """Ledger rows for the 30 first rows of Tables 2-7 (peak and "Time"); returns their ids.

    Published maximum ↔ our peak of z; published Time ↔ our ±2 % die-out time
    (``base`` from :func:`summarise`).  A value the paper contradicts (:func:`flag_rows`) is
    ``not-reproducible``; ``lift`` holds the (height, speed) cases with wheel lift-off.
    """
    flagged = flag_index() if flagged is None else flagged
    ids = []
    for (h, v), row in published_main().iterrows():
        ours, tab, cid = base.loc[(h, v)], row["table"], case_id(row["table"], h, v)
        anote = flag_note(flagged, tab, h, v, 0, "amplitude")
        lift_txt = (" Wheel lift-off in this case (linear model not physical there)."
                    if (h, v) in lift else "")
        led.claim(cid + "_peak", tab, f"max body displacement, {h:.3f} m bump, {v} km/h", "m",
                  row["amplitude"], ours["peak"], tol,
                  (f"Paper contradicts itself ({anote}). " if anote else "") + note + lift_txt,
                  status="not-reproducible" if anote else None)
        tnote = "; ".join(n for n in (flag_note(flagged, tab, h, v, 0, "time"),
                                      flag_note(flagged, tab, h, v, 0, "die-out")) if n)
        led.claim(cid + "_dieout", tab, f"die-out time (±2 % settling), {h:.3f} m bump, {v} km/h",
                  "s", row["time"], ours["die_2pct"], tol,
                  (f"Paper contradicts itself ({tnote}). " if tnote else "")
                  + "Paper's time origin unknown; ours from the front wheels reaching the bump. "
                  + note, status="not-reproducible" if tnote else None)
        ids += [cid + "_peak", cid + "_dieout"]
    return ids


def claim_further_rows(led, runs: pd.DataFrame, base: pd.DataFrame, tol: float, note: str,
                       flagged: dict | None = None) -> list:
    """Ledger rows for the further amplitude/time pairs of Tables 5-6; returns their ids.

    Row k ↔ lobe k after the maximum (:func:`secondary_extrema` of the case in ``runs``); a
    printed "0.000 m" row ↔ our ±0.5 mm time (``base["die_05mm"]``); a row the paper
    contradicts is ``not-reproducible``, as is a row later than our last lobe.
    """
    flagged = flag_index() if flagged is None else flagged
    tabs = published_tables()
    ids = []
    for (tab, h, v), g in tabs[tabs["row"] > 0].groupby(["table", "height", "speed_kmh"]):
        ours = secondary_extrema(runs[(runs["height"] == h) & (runs["speed_kmh"] == v)])
        for _, r in g.iterrows():
            k = int(r["row"])
            cid = f"{case_id(tab, h, v)}_row{k}"
            bad = flagged.get(f"{tab} {h:.3f} m, {v} km/h, row {k}", [])
            if bad:
                for q, unit, col in (("amplitude", "m", "z"), ("time", "s", "t")):
                    led.claim(f"{cid}_{q}", tab, f"extremum {k} {q}, {h:.3f} m, {v} km/h", unit,
                              r[q], float(ours[col].get(k, np.nan)), tol,
                              "Paper contradicts itself: " + "; ".join(bad),
                              status="not-reproducible")
                    ids.append(f"{cid}_{q}")
                continue
            if r["amplitude"] == 0:
                led.claim(f"{cid}_time", tab,
                          f"time |z| < 0.5 mm (row {k} '0.000 m'), {h:.3f} m, {v} km/h", "s",
                          r["time"], base.loc[(h, v), "die_05mm"], tol,
                          "Printed 0.000 m read as |z| < 0.5 mm; ours from the bump contact. "
                          + note)
                ids.append(f"{cid}_time")
                continue
            have = k in ours.index
            for q, unit, col in (("amplitude", "m", "z"), ("time", "s", "t")):
                led.claim(f"{cid}_{q}", tab, f"extremum {k} {q}, {h:.3f} m, {v} km/h", unit, r[q],
                          float(ours.loc[k, col]) if have else np.nan, tol,
                          ("" if have else "our response has no lobe this late. ")
                          + "Lobe k after the maximum; printed to 1 mm / 0.1 s. " + note,
                          status=None if have else "not-reproducible")
                ids.append(f"{cid}_{q}")
    return ids


# --------------------------------------------------------------------------------------------
# road inputs

#: road-input shapes of the hypotheses (see :func:`bump`)
SHAPES = ("arc", "haversine", "step", "ramp")


def bump(shape: str, height: float, length: float | None = None) -> _roads.Profile:
    """A road profile starting at x = 0 (m).

    ``arc``: circular hump of chord ``length`` (default IRC:99 3.7 m); ``haversine``: full
    1 − cos bump of ``length``; ``step``: kerb-like step up that stays up; ``ramp``: linear
    ramp over ``length`` that stays up.
    """
    if shape == "arc":
        return _roads.circular_arc(height, IRC99_CHORD if length is None else length)
    if shape == "haversine":
        return _roads.haversine(height, _need_length(shape, length))
    if shape == "step":
        return _roads.step(height)
    if shape == "ramp":
        return _roads.ramp(height, _need_length(shape, length))
    raise ValueError(f"unknown bump shape {shape!r}; use one of {SHAPES}")


def _need_length(shape, length):
    if length is None:
        raise ValueError(f"shape {shape!r} needs a length in metres (length=...)")
    return length


def final_height(shape: str, height: float) -> float:
    """Road height after the bump (m): 0 for humps, ``height`` for a step or ramp up."""
    return height if shape in ("step", "ramp") else 0.0


def event_length(shape: str, length: float | None) -> float:
    """Length of road (m) over which the profile changes."""
    if shape == "arc":
        return IRC99_CHORD if length is None else length
    return 0.0 if shape == "step" else float(length)


def run_case(model, height: float, speed_kmh: float, shape: str = "arc",
             length: float | None = None, dt: float = 1e-3, settle: float = 6.0,
             outputs=("z", "z_dot", "z_ddot", "theta", "phi"), both_tracks: bool = True):
    """Simulate one bump crossing; returns a DataFrame indexed by t (s).

    The front wheels reach the start of the bump at ``LEAD_TIME`` s; the column ``t_bump``
    is the time since then.  ``both_tracks`` puts the bump under both wheel tracks (a bump
    across the road); otherwise only the left track meets it.  The simulation runs until
    ``settle`` s after the rear wheels leave the changing part of the road.
    """
    V = _roads.kmh(speed_kmh)
    prof = bump(shape, height, length)
    wb = model.input_positions["r_rl"][0]
    t_end = LEAD_TIME + (event_length(shape, length) + wb) / V + settle
    t_end = math.ceil(t_end / dt) * dt
    knots = _roads.wheel_inputs(model, left=prof, right=prof if both_tracks else None,
                                speed=V, t_end=t_end, dt=dt, lead_time=LEAD_TIME)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", WheelLiftWarning)
        res = simulate(model, knots, t_end=t_end, dt=dt, outputs=list(outputs))
    res["t_bump"] = res.index - LEAD_TIME
    # wheel lift-off (tensile tyre force) is recorded instead of printed: the notebook lists it
    res.attrs["wheel_lift"] = [str(w.message) for w in caught
                               if issubclass(w.category, WheelLiftWarning)]
    for w in caught:
        if not issubclass(w.category, WheelLiftWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
    return res


def _sweep_one_height(model, height, speeds_kmh, shape, length, dt, settle, outputs,
                      reducer, both_tracks=True):
    """One :func:`bumplib.sweeps.sweep` over the speeds for one bump; common t_end (s).

    Without the sweep's own wheel-lift check: :func:`run_cases` reports lift-off per case
    (:func:`lift_messages`), and :func:`peak_ratios` runs at a reference height only."""
    from ..sweeps import sweep

    prof = bump(shape, height, length)
    wb = model.input_positions["r_rl"][0]
    v_min = _roads.kmh(min(speeds_kmh))
    t_end = math.ceil((LEAD_TIME + (event_length(shape, length) + wb) / v_min + settle) / dt) * dt
    return sweep(model, {"speed": [_roads.kmh(v) for v in speeds_kmh]}, outputs=list(outputs),
                 reducer=reducer, t_end=t_end, dt=dt, left=prof,
                 right=prof if both_tracks else None, lead_time=LEAD_TIME, workers=1,
                 progress=False, check_tyres=False)


def lift_messages(model, tyre_forces: pd.DataFrame) -> list:
    """Which wheels lift off: total (static + dynamic) tyre force < 0; one message each.

    ``tyre_forces`` holds the ``tyre_force_<wheel>`` columns indexed by time (s).
    """
    out = []
    for w in WHEELS:
        col = f"tyre_force_{w}"
        total = model.outputs[col].static + tyre_forces[col].to_numpy()
        if total.min() < 0:
            i = int(np.argmax(total < 0))
            out.append(f"tyre force at r_{w} becomes tensile at t = "
                       f"{tyre_forces.index[i]:.3f} s (minimum total {total.min():.0f} N)")
    return out


def run_cases(model, heights=HEIGHTS, speeds_kmh=SPEEDS_KMH, shape="arc", length=None,
              dt=1e-3, settle=6.0, outputs=("z", "z_dot", "z_ddot"),
              engine: str = "sweep") -> pd.DataFrame:
    """All height × speed cases; tidy DataFrame of time series.

    ``engine="sweep"``: one :func:`bumplib.sweeps.sweep` per height over all speeds (same
    exact recursion, batched; every speed runs to the t_end of the slowest one);
    ``engine="loop"``: a plain loop over :func:`run_case` (:func:`bumplib.simulate`).
    Columns: height (m), speed_kmh, t (s), t_bump (s), and the ``outputs``;
    ``attrs["wheel_lift"]`` maps (height, speed) to the lift-off messages of that case.
    """
    if engine not in ("sweep", "loop"):
        raise ValueError(f"engine must be 'sweep' or 'loop', got {engine!r}")
    frames = []
    lift = {}
    tyres = [f"tyre_force_{w}" for w in WHEELS]
    for h in heights:
        if engine == "sweep":
            cols = list(dict.fromkeys([*outputs, *tyres]))
            ts = _sweep_one_height(model, h, speeds_kmh, shape, length, dt, settle, cols,
                                   reducer=None)
            ts.insert(0, "speed_kmh", np.round(ts.pop("speed") * 3.6, 9))
            for v in speeds_kmh:
                g = ts[np.isclose(ts["speed_kmh"], v)]
                msgs = lift_messages(model, g.set_index("t")[tyres])
                if msgs:
                    lift[(h, v)] = msgs
                g = g.drop(columns=[c for c in tyres if c not in outputs])
                g = g.assign(speed_kmh=v)
                g.insert(0, "height", h)
                frames.append(g)
        else:
            for v in speeds_kmh:
                res = run_case(model, h, v, shape, length, dt, settle, outputs)
                if res.attrs["wheel_lift"]:
                    lift[(h, v)] = res.attrs["wheel_lift"]
                res = res.reset_index()
                res.attrs = {}
                res.insert(0, "speed_kmh", v)
                res.insert(0, "height", h)
                frames.append(res)
    out = pd.concat(frames, ignore_index=True)
    out["t_bump"] = out["t"] - LEAD_TIME
    cols = ["height", "speed_kmh", "t", "t_bump", *outputs]
    out = out[cols]
    out.attrs["wheel_lift"] = lift
    return out


# --------------------------------------------------------------------------------------------
# response metrics: maximum, die-out time, successive extrema

def die_out_time(t, z, band: float = 0.02, relative: bool = True, final: float = 0.0,
                 t0: float = 0.0) -> float:
    """Time after ``t0`` (s) of the last instant |z − final| exceeds the band.

    ``band`` is a fraction of the largest |z − final| (``relative=True``, a settling time
    with a ±2 % band by default) or an absolute displacement in m (``relative=False``).
    Returns NaN if z is still outside the band at the end of the record (not settled).
    """
    t = np.asarray(t, float)
    e = np.abs(np.asarray(z, float) - final)
    tol = band * e.max() if relative else band
    out = np.flatnonzero(e > tol)
    if out.size == 0:
        return 0.0
    if out[-1] == e.size - 1:
        return float("nan")
    return float(t[out[-1] + 1] - t0)


def lobes(t, z, after: float) -> pd.DataFrame:
    """Half-wave extrema after time ``after``: z is split at its zero crossings and the
    largest |z| of each lobe is kept (one row per lobe: t, z).  Small wiggles that do not
    cross zero (wheel hop seen at the body) do not start a new lobe.
    """
    t = np.asarray(t, float)
    z = np.asarray(z, float)
    keep = t > after
    t, z = t[keep], z[keep]
    if z.size == 0:
        return pd.DataFrame({"t": [], "z": []})
    sign = np.sign(z)
    for i in range(1, sign.size):  # exact zeros belong to the lobe before them
        if sign[i] == 0:
            sign[i] = sign[i - 1]
    edges = np.concatenate([[0], np.flatnonzero(sign[1:] != sign[:-1]) + 1, [z.size]])
    rows = []
    for a, b in zip(edges[:-1], edges[1:]):
        k = a + int(np.argmax(np.abs(z[a:b])))
        rows.append({"t": t[k], "z": z[k]})
    return pd.DataFrame(rows)


def secondary_extrema(res: pd.DataFrame, column: str = "z",
                      min_abs: float = 1e-5) -> pd.DataFrame:
    """The lobes (see :func:`lobes`) after the one holding the maximum, from the bump on.

    Row k (k = 1, 2, ...) is compared with row k of Tables 5-6.  Lobes smaller than
    ``min_abs`` (m) are dropped (numerical sign flips of a settled record).
    """
    t = res["t_bump"].to_numpy()
    z = res[column].to_numpy()
    lb = lobes(t, z, after=-1e-12)
    lb = lb[lb["z"].abs() >= min_abs].reset_index(drop=True)
    if lb.empty:
        return lb
    k = int(np.argmax(lb["z"].to_numpy()))
    out = lb.iloc[k + 1:].reset_index(drop=True)
    out.index = out.index + 1
    return out.rename_axis("row")


def case_metrics(res: pd.DataFrame, shape: str = "arc", height: float | None = None,
                 column: str = "z") -> dict:
    """Peak, its time and three die-out definitions for one :func:`run_case` result.

    ``die_2pct`` (primary): settling time into ±2 % of the peak deviation; ``die_5pct``:
    ±5 %; ``die_05mm``: into ±0.5 mm (the tables print mm, so "0.000 m" means |z| < 0.5 mm).
    Times are measured from the front wheels reaching the bump (``t_bump``).  For a step or
    ramp the deviation is taken from the new level ``height``.
    """
    t = res["t_bump"].to_numpy()
    z = res[column].to_numpy()
    final = final_height(shape, height) if height is not None else 0.0
    i = int(np.argmax(z))
    return {"peak": float(z[i]), "t_peak": float(t[i]),
            "die_2pct": die_out_time(t, z, 0.02, True, final),
            "die_5pct": die_out_time(t, z, 0.05, True, final),
            "die_05mm": die_out_time(t, z, 0.0005, False, final)}


def summarise(tidy: pd.DataFrame, shape: str = "arc", column: str = "z") -> pd.DataFrame:
    """:func:`case_metrics` for every case of :func:`run_cases`, indexed by (height, speed)."""
    rows = {}
    for (h, v), g in tidy.groupby(["height", "speed_kmh"], sort=True):
        rows[(h, v)] = case_metrics(g, shape, h, column)
    out = pd.DataFrame.from_dict(rows, orient="index")
    out.index = pd.MultiIndex.from_tuples(out.index, names=["height", "speed_kmh"])
    return out


# --------------------------------------------------------------------------------------------
# road-input hypotheses: the model is linear, so peak/height depends on shape, length, speed

def peak_ratios(model, shape: str, length: float | None = None, speeds_kmh=SPEEDS_KMH,
                dt: float = 2e-3, settle: float = 4.0, h_ref: float = 0.1) -> pd.DataFrame:
    """Peak body displacement / bump height, peak time and ±2 % die-out time per speed.

    One batched sweep over the speeds.  Valid for every height at once because the model is
    linear and the shapes scale with their height (the response to ``h·shape`` is ``h`` times
    the response to ``shape``; the fixed-chord circular arc only nearly).  Times are from the
    front wheels reaching the bump.
    """
    final = final_height(shape, h_ref)

    def t_peak(y, t):
        return t[np.argmax(y, axis=1)] - LEAD_TIME

    def die_2pct(y, t):
        return np.array([die_out_time(t, row, 0.02, True, final, LEAD_TIME) for row in y])

    red = {"max": lambda y, t: y.max(axis=1), "t_peak": t_peak, "die_2pct": die_2pct}
    out = _sweep_one_height(model, h_ref, speeds_kmh, shape, length, dt, settle, ["z"], red)
    return pd.DataFrame({"speed_kmh": list(speeds_kmh), "ratio": out["z_max"] / h_ref,
                         "t_peak": out["z_t_peak"], "die_2pct": out["z_die_2pct"]}
                        ).set_index("speed_kmh")


def misfit(ratios: pd.Series, published: pd.DataFrame | None = None) -> float:
    """RMS relative error of the 30 peak displacements predicted as ``ratio(speed)·height``."""
    pub = published_main() if published is None else published
    h = pub.index.get_level_values("height").to_numpy()
    v = pub.index.get_level_values("speed_kmh").to_numpy()
    pred = ratios.reindex(v).to_numpy() * h
    rel = pred / pub["amplitude"].to_numpy() - 1
    return float(np.sqrt(np.mean(rel**2)))


def linear_floor(published: pd.DataFrame | None = None) -> tuple[pd.Series, float]:
    """Best ratio per speed any linear model could reach, and the misfit it leaves.

    A linear model predicts peak = ratio(speed)·height, so at each speed the 6 heights must
    share one ratio; the least-squares relative-error ratio is Σ(p/h)/Σ(p/h)² … computed
    exactly here by minimising Σ(ratio·h/p − 1)² per speed.
    """
    pub = published_main() if published is None else published
    best = {}
    for v, g in pub.groupby(level="speed_kmh"):
        x = g.index.get_level_values("height").to_numpy() / g["amplitude"].to_numpy()
        best[v] = float(np.sum(x) / np.sum(x**2))
    s = pd.Series(best, name="ratio").rename_axis("speed_kmh")
    return s, misfit(s, pub)


def fit_grid(model_for_kt, shape: str, lengths, k_t_values, speeds_kmh=SPEEDS_KMH,
             dt: float = 2e-3, settle: float = 4.0) -> pd.DataFrame:
    """Misfit over a grid of bump lengths (m) × tyre stiffnesses (N/m).

    ``model_for_kt(k_t)`` returns the model for one tyre stiffness.  ``lengths`` may be
    ``[None]`` for a shape without a length (step).  One simulation per speed and grid point
    (batched in one sweep).
    """
    rows = []
    for kt in k_t_values:
        model = model_for_kt(kt)
        for L in lengths:
            pr = peak_ratios(model, shape, L, speeds_kmh, dt, settle)
            rows.append({"shape": shape, "length": np.nan if L is None else L, "k_t": kt,
                         "misfit": misfit(pr["ratio"]),
                         **{f"ratio_{v}": pr.loc[v, "ratio"] for v in speeds_kmh}})
    return pd.DataFrame(rows)


def time_offset_fit(t_model: pd.Series, published: pd.DataFrame | None = None,
                    column: str = "time") -> tuple[float, float]:
    """Bump start x0 (m) that best explains the published times as ``t_model(v) + x0/v``.

    Least squares over the rows of ``published`` (default: the 30 first rows of Tables 2-7);
    returns (x0, RMS time misfit in s over those rows).  A published time measured from the
    simulation start would include the run-up distance x0.
    """
    pub = published_main() if published is None else published
    v = pub.index.get_level_values("speed_kmh").to_numpy()
    x = 1.0 / np.array([_roads.kmh(s) for s in v])
    y = pub[column].to_numpy() - t_model.reindex(v).to_numpy()
    x0 = float(np.sum(x * y) / np.sum(x * x))
    return x0, time_rms(t_model, x0, pub, column)


def time_rms(t_model: pd.Series, x0: float, published: pd.DataFrame | None = None,
             column: str = "time") -> float:
    """RMS (s) of published time − (t_model(v) + x0/v) over the rows of ``published``."""
    pub = published_main() if published is None else published
    v = pub.index.get_level_values("speed_kmh").to_numpy()
    x = 1.0 / np.array([_roads.kmh(s) for s in v])
    y = pub[column].to_numpy() - t_model.reindex(v).to_numpy()
    return float(np.sqrt(np.mean((y - x0 * x) ** 2)))


# --------------------------------------------------------------------------------------------
# figures

def figure_grid(tidy: pd.DataFrame, column: str = "z", scale: float = 1e3,
                unit: str = "mm", t_max: float = 6.0, title: str | None = None):
    """Figs 3-8 in one grid: one panel per bump height, the five speeds overlaid."""
    import matplotlib.pyplot as plt

    heights = sorted(tidy["height"].unique())
    ncols = 3
    nrows = int(math.ceil(len(heights) / ncols))
    fig, axes = plt.subplots(nrows, ncols, figsize=(11, 3.0 * nrows), sharex=True,
                             squeeze=False, dpi=80)
    for ax, h, fig_no in zip(axes.flat, heights, range(3, 3 + len(heights))):
        g = tidy[tidy["height"] == h]
        for v, gv in g.groupby("speed_kmh"):
            ax.plot(gv["t_bump"], gv[column] * scale, lw=1, label=f"{v} km/h")
        ax.axhline(h * scale, color="k", lw=0.6, ls=":", label="bump height")
        ax.set_title(f"Fig. {fig_no}: bump {h:.3f} m", fontsize=10)
        ax.set_xlim(-LEAD_TIME, t_max)
        ax.grid(alpha=0.3)
        ax.set_ylabel(f"{column} [{unit}]")
    for ax in axes[-1]:
        ax.set_xlabel("t from front wheels at bump [s]")
    axes.flat[0].legend(fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig, axes


def comfort_map_figure(values: pd.DataFrame, title: str, unit: str,
                       paper_band: tuple | None = (50, 75)):
    """Heat map of a comfort metric over bump height (rows) × speed (columns).

    The lowest value of each row (the most comfortable speed for that bump) is boxed in red;
    ``paper_band`` (km/h, inclusive; dashed orange) outlines the speeds the paper calls most
    comfortable (Sec. 6: 50-75 km/h); ``None`` leaves it out.
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    fig, ax = plt.subplots(figsize=(6.6, 4.1), dpi=80)
    im = ax.imshow(values.to_numpy(), origin="lower", aspect="auto", cmap="viridis")
    ax.set_xticks(range(values.shape[1]), [f"{c}" for c in values.columns])
    ax.set_yticks(range(values.shape[0]), [f"{r:.3f}" for r in values.index])
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("bump height [m]")
    for i in range(values.shape[0]):
        for j in range(values.shape[1]):
            ax.text(j, i, f"{values.iat[i, j]:.2g}", ha="center", va="center", color="w",
                    fontsize=8)
    handles = []
    for i, j in enumerate(np.argmin(values.to_numpy(), axis=1)):
        box = ax.add_patch(Rectangle((j - 0.45, i - 0.45), 0.9, 0.9, fill=False, ec="red",
                                     lw=1.5))
    handles.append(box)
    labels = ["lowest per bump height (ours)"]
    if paper_band is not None:
        cols = [k for k, c in enumerate(values.columns) if paper_band[0] <= c <= paper_band[1]]
        band = ax.add_patch(Rectangle((min(cols) - 0.5, -0.5), len(cols), values.shape[0],
                                      fill=False, ec="orange", lw=2, ls="--"))
        handles.append(band)
        labels.append(f"paper: best comfort {paper_band[0]}-{paper_band[1]} km/h (Sec. 6)")
    ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2,
              fontsize=7, frameon=False)
    fig.colorbar(im, ax=ax, label=unit)
    ax.set_title(title)
    fig.tight_layout()
    return fig, ax


# --------------------------------------------------------------------------------------------
# small notebook helpers

def corner_damping_ratio(c: float, k: float, m_corner: float) -> float:
    """ζ = c / (2 √(k m_corner)) of one suspension corner (c N s/m, k N/m, m kg)."""
    return c / (2 * math.sqrt(k * m_corner))


def body_mass_per_corner(params) -> dict:
    """Static body mass on one front and one rear corner (kg), lever rule over a + b."""
    wb = params["a"] + params["b"]
    return {"front": params["m_s"] * params["b"] / wb / 2,
            "rear": params["m_s"] * params["a"] / wb / 2}


def coupled_coordinates(expr) -> str:
    """Comma-separated coordinates and road inputs an expression involves (model order)."""
    from ..lagrange import name_of

    names = {name_of(f.expr if isinstance(f, sm.Derivative) else f)
             for f in expr.atoms(sm.Function, sm.Derivative)}
    return ", ".join(n for n in [*COORDINATES, *INPUTS] if n in names)


def body_acceleration(res: pd.DataFrame, window=(-LEAD_TIME, 6.0),
                      column: str = "z_ddot") -> pd.Series:
    """Body acceleration (m/s²) in a window of ``t_bump`` (s), re-indexed to start at 0 s."""
    g = res[(res["t_bump"] >= window[0] - 1e-9) & (res["t_bump"] <= window[1] + 1e-9)]
    return pd.Series(g[column].to_numpy(), index=g["t_bump"].to_numpy() - window[0],
                     name=column)


# --------------------------------------------------------------------------------------------
# errata, grouped for reading

#: reading order of :func:`errata_group`
ERRATA_GROUPS = (
    "Eqs (1)-(12): body missing",
    "Eqs (1)-(12): tyre and road missing",
    "Eqs (1)-(12): own-wheel stiffness/damping",
    "Eqs (1)-(12): wheel-to-wheel couplings",
    "Eq. (13) bounce: signs, duplicate k2, misplaced dots",
    "Eq. (14) pitch: k4 for k1, front sign, no bounce",
    "Eqs (5)-(15): steps, illegible, cut off",
    "Table-1, Sec. 4: missing or mis-unit inputs",
    "Tabs 5-7, Sec. 6, abstract: contradictions",
)
_OWN = {"Eq. (1)": "z_fl", "Eq. (2)": "z_rl", "Eq. (3)": "z_fr", "Eq. (4)": "z_rr",
        "Eq. (6)": "z_fl", "Eq. (11)": "z_fl", "Eq. (12)": "z_rr"}


def errata_group(row) -> str:
    """The group (one of :data:`ERRATA_GROUPS`) of one errata row, by rule on equation/term."""
    eq, term = row["equation"], row["term"]
    if term and eq in _OWN:
        base = term.replace("_ddot", "").replace("_dot", "")
        if base in ("z", "theta", "phi"):
            return ERRATA_GROUPS[0]
        if base.startswith("r_"):
            return ERRATA_GROUPS[1]
        return ERRATA_GROUPS[2] if base == _OWN[eq] else ERRATA_GROUPS[3]
    if term and eq == "Eq. (13)":
        return ERRATA_GROUPS[4]
    if term and eq == "Eq. (14)":
        return ERRATA_GROUPS[5]
    if eq.startswith("Eq."):
        return ERRATA_GROUPS[6]
    if eq.startswith(("Table-1", "Sec. 4")):
        return ERRATA_GROUPS[7]
    return ERRATA_GROUPS[8]


def errata_summary(errata: pd.DataFrame) -> pd.DataFrame:
    """One row per :data:`ERRATA_GROUPS` entry: number of rows, where, kinds."""
    g = errata.assign(group=errata.apply(errata_group, axis=1))
    rows = {}
    for name in ERRATA_GROUPS:
        part = g[g["group"] == name]
        if part.empty:
            continue
        rows[name] = {"rows": len(part),
                      "where": " ".join(e.replace("Eq. ", "")
                                        for e in dict.fromkeys(part["equation"])),
                      "kinds": ", ".join(sorted(set(part["kind"])))}
    return pd.DataFrame.from_dict(rows, orient="index").rename_axis("group")
