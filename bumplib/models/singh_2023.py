"""Singh & Singh 2023: 7-DoF full car on rural-road bumps (notebook 05).

M. K. Singh, B. R. Singh, "Analysis and Design of Light Vehicles for Rural Roads Considering
Vibration and Its Performance", International Journal of Intelligent Systems and Applications
in Engineering (IJISAE), 2023 (submitted 01/11/2022, accepted 03/02/2023).  Model: Figs 1-2,
Eqs (1)-(15); parameters: Table-1; results: Figs 3-8 and Tables 2-7 (Sec. 5).

This module is the declaration only: :func:`system` (its docstring carries the diagram,
coordinates, parameters and equations), :func:`build`, :func:`printed_equations`.  The
reproduction is in :mod:`bumplib.papers.singh_2023` and
:mod:`bumplib.papers.singh_2023_claims`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sm

from ..constants import STANDARD_GRAVITY_SYMBOLIC as STANDARD_GRAVITY
from ..lagrange import LagrangianSystem, dynamicsymbols, four_wheel_positions, symbols_with_kinds, t
from ..numeric import from_system
from ..registry import paper

PAPER = paper("singh_2023")
WHEELS = ("fl", "fr", "rl", "rr")
COORDINATES = ("z", "theta", "phi", "z_fl", "z_fr", "z_rl", "z_rr")
INPUTS = tuple(f"r_{w}" for w in WHEELS)
#: parameter symbols (Table-1, plus the tyre and track widths the paper does not print)
PARAMETERS = {"m_s m_uf m_ur": "mass", "I_p I_r": "inertia", "k_f k_r k_t": "stiffness",
              "c_f c_r c_t": "damping", "a b tw_f tw_r": "length"}


def corner_heights(z, theta, phi) -> dict:
    """Body heights above the four suspensions (m), ISO 8855 signs (see module doc)."""
    # the system's own symbols: plain sympy Symbols are equal by name
    a, b, tw_f, tw_r = sm.symbols("a b tw_f tw_r")
    wf, wr = tw_f / 2, tw_r / 2
    return {"fl": z - a * theta + wf * phi, "fr": z - a * theta - wf * phi,
            "rl": z + b * theta + wr * phi, "rr": z + b * theta - wr * phi}


def _axle(w):
    return "f" if w.startswith("f") else "r"


@lru_cache(maxsize=None)
def system() -> LagrangianSystem:
    """T, V, D of the 7-DoF full car (Fig. 2); the equations are derived, not typed in.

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
    syms, kinds = symbols_with_kinds(PARAMETERS)
    p = {s.name: s for s in syms}
    z, th, ph, *wh = dynamicsymbols(" ".join(COORDINATES))
    wheels = dict(zip(WHEELS, wh))
    road = dict(zip(WHEELS, dynamicsymbols(" ".join(INPUTS))))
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
        input_positions=four_wheel_positions(p["a"] + p["b"], *INPUTS),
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
    sys_ = system()
    p = sys_.symbols
    m_s, m_uf, m_ur, I_p = p["m_s"], p["m_uf"], p["m_ur"], p["I_p"]
    k1 = k3 = p["k_f"]
    c1 = c3 = p["c_f"]
    k2 = k4 = p["k_r"]
    c2 = c4 = p["c_r"]
    a, b = p["a"], p["b"]
    z, th, ph, x21, x22, x12, x11 = sys_.coordinates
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


__all__ = ["COORDINATES", "INPUTS", "PAPER", "PARAMETERS", "WHEELS", "build", "corner_heights",
           "printed_equations", "system"]
