"""Viet Dung, Macko & Ba Ngoc 2025: 8-DoF full car with a driver seat (notebook 01).

B. Viet Dung, M. Macko, D. Ba Ngoc, "Investigation of Vehicle Vibrations During Traversal of
Speed Bumps", Advances in Military Technology 20(2), 2025, pp. 601-619,
DOI 10.3849/aimt.02031.  Model: Fig. 1, Eqs (1)-(6); roads: Eqs (7)-(12); Tab. 1.

This module is the declaration only: :func:`system` (its docstring carries the diagram,
coordinates, parameters and equations), :func:`build`, :func:`printed_equations`.  The
reproduction is in :mod:`bumplib.papers.viet_dung_2025`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sm

from ..constants import STANDARD_GRAVITY_SYMBOLIC as STANDARD_GRAVITY
from ..lagrange import LagrangianSystem, dynamicsymbols, four_wheel_positions, symbols_with_kinds, t
from ..numeric import from_system
from ..registry import paper

PAPER = paper("viet_dung_2025")
WHEELS = ("1L", "1R", "2L", "2R")  # 1 front, 2 rear; L left, R right
COORDINATES = ("Z", "theta", "phi", "Z_1L", "Z_1R", "Z_2L", "Z_2R", "Z_a")
INPUTS = tuple(f"q_{w}" for w in WHEELS)
#: the parameter symbols of Tab. 1 by kind
PARAMETERS = {"M m_a m_1L m_1R m_2L m_2R": "mass",
              "J_x J_y": "inertia",
              "K_1L K_1R K_2L K_2R K_1Lu K_1Ru K_2Lu K_2Ru K_a": "stiffness",
              "C_1L C_1R C_2L C_2R C_1Lu C_1Ru C_2Lu C_2Ru C_a": "damping",
              "a_1 a_2 b_1 b_2 r_x r_y": "length"}


def corner_heights(Z, theta, phi):
    """Eq. (4): body heights above the four suspensions and at the seat mount, a dict."""
    # the system's own symbols: plain sympy Symbols are equal by name
    a1, a2, b1, b2, rx, ry = sm.symbols("a_1 a_2 b_1 b_2 r_x r_y")
    return {"1L": Z - a1 * theta - b1 * phi, "1R": Z - a1 * theta + b2 * phi,
            "2L": Z + a2 * theta - b1 * phi, "2R": Z + a2 * theta + b2 * phi,
            "c": Z - rx * theta - ry * phi}


@lru_cache(maxsize=None)
def system() -> LagrangianSystem:
    """T, V, D of the 8-DoF car + seat (Eqs (1)-(4)); equations derived, not typed in.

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
    syms, kinds = symbols_with_kinds(PARAMETERS)
    p = {s.name: s for s in syms}
    Z, th, ph, Z1L, Z1R, Z2L, Z2R, Za = dynamicsymbols(" ".join(COORDINATES))
    wheels = dict(zip(WHEELS, (Z1L, Z1R, Z2L, Z2R)))
    roads = dict(zip(WHEELS, dynamicsymbols(" ".join(INPUTS))))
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
        input_positions=four_wheel_positions(p["a_1"] + p["a_2"], *INPUTS),
        name="Viet Dung 2025 8-DoF full car + seat",
        source="Viet Dung, Macko, Ba Ngoc, AiMT 20(2), 2025, Eqs (1)-(6), Tab. 1")


def build(params):
    """Numeric :class:`~bumplib.numeric.LinearModel` for a parameter set (SI).

    ``params`` is ``bl.load_params("viet_dung_2025")`` (or a modified copy); extra tables
    such as ``[scenario]`` are not model parameters and are ignored.
    """
    return from_system(system(), params)


def forces(printed: bool = False) -> dict:
    """The forces of Eqs (1), (5) and (3) by the paper's names (N), as sympy expressions.

    ``printed=False``: Eqs (1)-(4) as defined (Eq. (5) is their substitution).
    ``printed=True``: Eq. (5) exactly as printed, i.e. with the defects listed in
    ``data/errata/viet_dung_2025.csv``: every suspension damper force has the wheel
    *displacement* Z_i where the wheel velocity Ż_i belongs, and F_Ca has C'_a (the symbol
    ``Cprime_a``, a wrong symbol) where Ż_a belongs.  Eq. (1) (tyres) is printed correctly.
    """
    sys_ = system()
    p = sys_.symbols
    Z, th, ph, Z1L, Z1R, Z2L, Z2R, Za = sys_.coordinates
    wheels = dict(zip(WHEELS, (Z1L, Z1R, Z2L, Z2R)))
    roads = dict(zip(WHEELS, sys_.inputs))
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
    sys_ = system()
    p = sys_.symbols
    q = dict(zip(COORDINATES, sys_.coordinates))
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


__all__ = ["COORDINATES", "INPUTS", "PAPER", "PARAMETERS", "WHEELS", "build", "corner_heights",
           "forces", "newton_equations", "printed_equations", "system"]
