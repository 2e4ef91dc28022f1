"""Eight-degree-of-freedom full car with a passenger seat (COMSOL ride-comfort paper, seed 001).

This module is the declaration only: :func:`system` (its docstring carries the diagram,
coordinates, parameters and equations), :func:`build`, :func:`printed_equations`.  The
reproduction is in :mod:`bumplib.papers.comsol_full_car`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sm

from ..constants import STANDARD_GRAVITY_SYMBOLIC as STANDARD_GRAVITY
from ..lagrange import LagrangianSystem, dynamicsymbols, four_wheel_positions, symbols_with_kinds, t
from ..numeric import ParameterError, from_system
from ..registry import paper

PAPER = paper("comsol_full_car")
COORDINATES = ("Z", "theta", "Phi", "Z_u1", "Z_u2", "Z_u3", "Z_u4", "Z_u5")
INPUTS = ("Z_d1", "Z_d2", "Z_d3", "Z_d4")
#: parameter symbols (names as printed, ``M`` is the body mass) by kind
PARAMETERS = {"M m_1 m_2 m_3 m_4 m_5": "mass", "I_yy I_xx": "inertia",
              "K_s1 K_s2 K_s3 K_s4 K_s5 K_t1 K_t2 K_t3 K_t4": "stiffness",
              "C_s1 C_s2 C_s3 C_s4 C_s5": "damping", "a b c d e f e_r": "length"}

#: road parameters stored in the same TOML [values] (not model parameters): bump height and
#: length of the single rectangular and sinusoidal bumps, and the continuous-bump pitch as a
#: multiple of the bump length and the number of bumps
ROAD_KEYS = ("h_rect", "L_rect", "h_sine", "L_sine", "period_ratio_cont", "n_cont")


def _corner_geometry(p):
    """(x_i, y_i) of the four suspension attachments and the seat (index 5)."""
    a, b, c, d, e, f = (p[k] for k in "abcdef")
    return {1: (a, -c), 2: (a, d), 3: (-b, -c), 4: (-b, d), 5: (e, f)}


@lru_cache(maxsize=None)
def system() -> LagrangianSystem:
    """T, V, D of the 8-DoF full car with seat; equations derived by :mod:`bumplib.lagrange`.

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


    Outputs: tyre forces ``F_t1 … F_t4`` (dynamic, compression +), front-left suspension
    spring and damper forces ``F_s2, F_c2`` and seat spring and damper forces ``F_s5, F_c5``
    (force on the body from the element, compression +: wheel/seat moving up relative to the
    body gives a positive force), and the seat-floor points of the four seats
    ``floor_FL, floor_FR, floor_RL, floor_RR`` with their accelerations ``*_acc``.
    """
    syms, kinds = symbols_with_kinds(PARAMETERS)
    p = {s.name: s for s in syms}
    Z, th, Ph, *zu = dynamicsymbols(" ".join(COORDINATES))
    zd = dynamicsymbols(" ".join(INPUTS))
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
    # corners 1 front right, 2 front left, 3 rear right, 4 rear left
    positions = four_wheel_positions(p["a"] + p["b"], front_left="Z_d2", front_right="Z_d1",
                                     rear_left="Z_d4", rear_right="Z_d3")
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
    sys_ = system()
    p = sys_.symbols
    Z, th, Ph, u1, u2, u3, u4, u5 = sys_.coordinates
    d1, d2, d3, d4 = sys_.inputs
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


__all__ = ["COORDINATES", "INPUTS", "PAPER", "PARAMETERS", "ROAD_KEYS", "build", "model_params",
           "printed_equations", "system"]
