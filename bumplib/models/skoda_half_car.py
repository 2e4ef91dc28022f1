"""Skoda half car with a Muksian–Nash seated passenger: 12 DoF (seed 002, notebook 03).

Source: "Preliminary studies of vertical acceleration of a passenger car passing through
the speed bump for various driving speeds" (seed 002; authors, year and venue are not in the
seed text — the layout suggests the Scientific Journal of Silesian University of Technology,
Series Transport, unconfirmed).  Model Fig. 6, parameters Tab. 3, road Eqs (1)-(3),
Lagrange Eq. (4), printed equations of motion Eqs (5)-(7).  The body heave and pitch
equations are not printed; they are derived here from T, V, D.

This module is the declaration only: :func:`system` (its docstring carries the diagram,
coordinates, parameters and equations), :func:`build`, :func:`printed_equations`.  The
reproduction is in :mod:`bumplib.papers.skoda_half_car`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sm

from ..constants import STANDARD_GRAVITY_SYMBOLIC as STANDARD_GRAVITY
from ..lagrange import LagrangianSystem, dynamicsymbols, symbols_with_kinds, t
from ..numeric import from_system
from ..registry import paper

PAPER = paper("skoda_half_car")
COORDINATES = ("q1", "phi", "q3", "q4", "q1df", "q1pf", "q2p", "q3p", "q4p", "q5p", "q6p", "q7p")
INPUTS = ("q10", "q20")

#: Muksian–Nash segment names of the passenger coordinates (pelvis lumped with the seat)
PASSENGER_SEGMENTS = {"q1pf": "seat + pelvis (y_B)", "q2p": "abdomen", "q3p": "diaphragm",
                      "q4p": "thorax", "q5p": "torso", "q6p": "back", "q7p": "head (y_G)"}

#: parameter symbols (Tab. 3) by kind
PARAMETERS = {
    "m m_1 m_2 m_1df m_1d m_1pf m_1p m_2p m_3p m_4p m_5p m_6p m_7p": "mass",
    "J": "inertia",
    "k_2 k_1f k_1r k_c k_2p k_3p k_4p k_5p k_56p k_6p k_7p": "stiffness",
    "b_2 b_1 b_c b_2p b_3p b_4p b_5p b_56p b_6p b_7p": "damping",
    "L_1 L_2 L_3 L_4": "length",
}


@lru_cache(maxsize=None)
def system() -> LagrangianSystem:
    """T, V, D of the 12-DoF half car with passenger; all twelve equations derived.

    ::

         passenger (Muksian–Nash, 6 DoF)                     driver
              m_7p  head  q7p                                  (lumped with seat)
               │ k_7p, b_7p
              m_6p  back  q6p ── k_56p, b_56p ── m_5p torso q5p
               │                                   │ k_5p, b_5p
               │                                 m_4p thorax q4p
               │                                   │ k_4p, b_4p
               │                                 m_3p diaphragm q3p
               │                                   │ k_3p, b_3p
               │ k_6p, b_6p                      m_2p abdomen q2p
               │                                   │ k_2p, b_2p
              m_1pf + m_1p  seat + pelvis  q1pf ───┘         m_1df + m_1d  q1df
                         │ k_c, b_c                                │ k_c, b_c
          ┌──────────────┴─────────────────────────────────────────┴──────────┐
          │  rear     ◄── L_4 ──►          body m, J     ◄ L_3 ►   front      │  q1 (CG), φ
          └───┬───────────────────── L_2 ────────── CG ──── L_1 ───────┬──────┘  (nose up +)
         2k_1r ╱ ╟ 2b_1                                            2k_1f ╱ ╟ 2b_1
            ┌──┴─┴──┐ 2 m_2   rear axle  q4                        ┌──┴─┴──┐ 2 m_1  front axle q3
            └──┬─┬──┘                                              └──┬─┬──┘
          2k_2 ╱ ╟ 2b_2                                          2k_2 ╱ ╟ 2b_2
         ══════╧═╧══ q20(t) = q10(t − τ), τ = L/V_p  ════════════════╧═╧══ q10(t)

    Coordinates (m, rad; up positive, from static equilibrium): body heave q1 at the centre of
    gravity, pitch φ (positive nose up: a point a distance x ahead of the CG moves q1 + x φ),
    axles q3 (front) and q4 (rear), driver seat + driver q1df, passenger seat + pelvis q1pf
    (the pelvis y_B of Figs 9-14), passenger abdomen q2p, diaphragm q3p, thorax q4p, torso q5p,
    back q6p and head q7p (y_G of Figs 9-14).  Inputs: road under the front (q10) and rear
    (q20) tyres.

    The half car lumps both sides: the axle masses are 2 m_1, 2 m_2 and every suspension and
    tyre element appears twice (Eq. (7)).  Seats sit L_3 (driver) and L_4 (passenger) behind
    the CG (Eq. (6), ``q1 − L φ``); the front suspension acts at q1 + L_1 φ and the rear at
    q1 − L_2 φ (the print has + L_2 φ; see data/errata/skoda_half_car.csv).  The tyre damping
    b_2 of Tab. 3 is included (Eq. (7) omits it); pass ``b_2 = 0`` to drop it.

    Parameters: ``data/params/skoda_half_car.toml`` (Tab. 3, SI).

    """
    syms, kinds = symbols_with_kinds(PARAMETERS)
    p = {s.name: s for s in syms}
    q1, phi, q3, q4, q1df, q1pf, q2p, q3p, q4p, q5p, q6p, q7p = \
        dynamicsymbols(" ".join(COORDINATES))
    q10, q20 = dynamicsymbols(" ".join(INPUTS))
    d = lambda f: f.diff(t)  # noqa: E731
    # attachment points on the body (small pitch angles)
    z_front = q1 + p["L_1"] * phi
    z_rear = q1 - p["L_2"] * phi
    z_driver = q1 - p["L_3"] * phi
    z_pass = q1 - p["L_4"] * phi
    masses = [(p["m"], q1), (2 * p["m_1"], q3), (2 * p["m_2"], q4),
              (p["m_1df"] + p["m_1d"], q1df), (p["m_1pf"] + p["m_1p"], q1pf),
              (p["m_2p"], q2p), (p["m_3p"], q3p), (p["m_4p"], q4p), (p["m_5p"], q5p),
              (p["m_6p"], q6p), (p["m_7p"], q7p)]
    T = sum(mi * d(qi) ** 2 for mi, qi in masses) / 2 + p["J"] * d(phi) ** 2 / 2
    # (stiffness, damping, upper end, lower end) of every spring-damper pair
    elements = [
        (2 * p["k_1f"], 2 * p["b_1"], z_front, q3),      # front suspension (two wheels)
        (2 * p["k_1r"], 2 * p["b_1"], z_rear, q4),       # rear suspension
        (2 * p["k_2"], 2 * p["b_2"], q3, q10),           # front tyres
        (2 * p["k_2"], 2 * p["b_2"], q4, q20),           # rear tyres
        (p["k_c"], p["b_c"], q1df, z_driver),            # driver seat mounting
        (p["k_c"], p["b_c"], q1pf, z_pass),              # passenger seat mounting
        (p["k_2p"], p["b_2p"], q2p, q1pf),               # pelvis - abdomen
        (p["k_3p"], p["b_3p"], q3p, q2p),                # abdomen - diaphragm
        (p["k_4p"], p["b_4p"], q4p, q3p),                # diaphragm - thorax
        (p["k_5p"], p["b_5p"], q5p, q4p),                # thorax - torso
        (p["k_56p"], p["b_56p"], q6p, q5p),              # torso - back
        (p["k_6p"], p["b_6p"], q6p, q1pf),               # pelvis - back
        (p["k_7p"], p["b_7p"], q7p, q6p),                # back - head
    ]
    V = sum(k * (a - b) ** 2 for k, _, a, b in elements) / 2
    D = sum(c * (d(a) - d(b)) ** 2 for _, c, a, b in elements) / 2
    V_gravity = STANDARD_GRAVITY * sum(mi * qi for mi, qi in masses)

    def below(k, c, upper, lower):  # compression-positive force of an element on its upper end
        return k * (lower - upper) + c * (d(lower) - d(upper))

    outputs = {
        # dynamic tyre forces per axle (both wheels), compression positive (N)
        "F_tyre_front": below(*elements[2][:2], q3, q10),
        "F_tyre_rear": below(*elements[3][:2], q4, q20),
        # suspension forces per axle on the body (N)
        "F_susp_front": below(*elements[0][:2], z_front, q3),
        "F_susp_rear": below(*elements[1][:2], z_rear, q4),
        # seat mounting force under the passenger seat + pelvis (N)
        "F_seat_pass": below(p["k_c"], p["b_c"], q1pf, z_pass),
        # its spring part alone (N)
        "F_seat_pass_spring": p["k_c"] * (z_pass - q1pf),
        # force the pelvis transmits to the upper body (abdomen and back springs) (N)
        "F_pelvis_body": p["k_2p"] * (q1pf - q2p) + p["b_2p"] * (d(q1pf) - d(q2p))
        + p["k_6p"] * (q1pf - q6p) + p["b_6p"] * (d(q1pf) - d(q6p)),
        # neck force under the head (N); equals m_7p q̈7p (the head is a chain end)
        "F_neck": below(p["k_7p"], p["b_7p"], q7p, q6p),
        # vertical displacement of the body above the rear axle (m)
        "z_body_rear": z_rear,
        "z_body_front": z_front,
    }
    return LagrangianSystem(
        T, V, D, [q1, phi, q3, q4, q1df, q1pf, q2p, q3p, q4p, q5p, q6p, q7p], [q10, q20],
        V_gravity=V_gravity, parameter_kinds=kinds, outputs=outputs,
        tyre_forces={"q10": "F_tyre_front", "q20": "F_tyre_rear"},
        input_positions={"q10": (0, None), "q20": (p["L_1"] + p["L_2"], None)},
        name="Skoda half car + Muksian-Nash passenger",
        source="seed 002: Fig. 6, Tab. 3, Eqs (4)-(7); heave and pitch equations derived")


def build(params):
    """Numeric :class:`~bumplib.numeric.LinearModel` for a parameter set (SI)."""
    return from_system(system(), params)


def printed_equations() -> dict:
    """Eqs (5)-(7) transcribed as printed: ``{label: (coordinate, sympy.Eq)}``.

    The body heave (q1) and pitch (φ) equations are not printed.  Transcription notes:
    - Eq. (5), q6p: the first line ends with "−" and the continuation starts with
      "+ b_6p(q̇1pf − q̇6p)"; read literally, "− + b_6p(…)" is −b_6p(…) (what the derivation
      gives).  Recorded as an illegible passage in the errata table.
    - Eq. (7) prints the rear suspension deflection as (q4 − q1 − L_2 φ), the same sign as
      the front one, and has no tyre damping b_2 although Tab. 3 lists it.
    """
    sys_ = system()
    p = sys_.symbols
    q1, phi, q3, q4, q1df, q1pf, q2p, q3p, q4p, q5p, q6p, q7p = sys_.coordinates
    q10, q20 = sys_.inputs
    d = lambda f: f.diff(t)  # noqa: E731
    dd = lambda f: f.diff(t, 2)  # noqa: E731
    k, b, m = (lambda n: p[f"k_{n}"]), (lambda n: p[f"b_{n}"]), (lambda n: p[f"m_{n}"])
    eq = {}
    # Eq. (5), six passenger equations, each "= 0"
    eq["Eq. (5) q2p"] = ("q2p", sm.Eq(
        m("2p") * dd(q2p) - k("2p") * (q1pf - q2p) + k("3p") * (q2p - q3p)
        - b("2p") * (d(q1pf) - d(q2p)) + b("3p") * (d(q2p) - d(q3p)), 0))
    eq["Eq. (5) q3p"] = ("q3p", sm.Eq(
        m("3p") * dd(q3p) - k("3p") * (q2p - q3p) + k("4p") * (q3p - q4p)
        - b("3p") * (d(q2p) - d(q3p)) + b("4p") * (d(q3p) - d(q4p)), 0))
    eq["Eq. (5) q4p"] = ("q4p", sm.Eq(
        m("4p") * dd(q4p) - k("4p") * (q3p - q4p) + k("5p") * (q4p - q5p)
        - b("4p") * (d(q3p) - d(q4p)) + b("5p") * (d(q4p) - d(q5p)), 0))
    eq["Eq. (5) q5p"] = ("q5p", sm.Eq(
        m("5p") * dd(q5p) - k("5p") * (q4p - q5p) - k("56p") * (q6p - q5p)
        - b("5p") * (d(q4p) - d(q5p)) - b("56p") * (d(q6p) - d(q5p)), 0))
    eq["Eq. (5) q6p"] = ("q6p", sm.Eq(   # "... + k_56p(q6p − q5p) − \\ + b_6p(…)", read literally
        m("6p") * dd(q6p) - k("6p") * (q1pf - q6p) + k("7p") * (q6p - q7p)
        + k("56p") * (q6p - q5p) - (+b("6p") * (d(q1pf) - d(q6p)))
        + b("7p") * (d(q6p) - d(q7p)) + b("56p") * (d(q6p) - d(q5p)), 0))
    eq["Eq. (5) q7p"] = ("q7p", sm.Eq(
        m("7p") * dd(q7p) - k("7p") * (q6p - q7p) - b("7p") * (d(q6p) - d(q7p)), 0))
    # Eq. (6), driver seat + driver and passenger seat + pelvis
    eq["Eq. (6) q1df"] = ("q1df", sm.Eq(
        (m("1df") + m("1d")) * dd(q1df),
        k("c") * (q1 - p["L_3"] * phi - q1df) + b("c") * (d(q1) - p["L_3"] * d(phi) - d(q1df))))
    eq["Eq. (6) q1pf"] = ("q1pf", sm.Eq(
        (m("1pf") + m("1p")) * dd(q1pf) + k("2p") * (q1pf - q2p) + k("6p") * (q1pf - q6p)
        + b("2p") * (d(q1pf) - d(q2p)) + b("6p") * (d(q1pf) - d(q6p)),
        k("c") * (q1 - p["L_4"] * phi - q1pf) + b("c") * (d(q1) - p["L_4"] * d(phi) - d(q1pf))))
    # Eq. (7), front and rear axles (both sides lumped)
    eq["Eq. (7) q3"] = ("q3", sm.Eq(
        2 * m("1") * dd(q3),
        2 * k("2") * (q10 - q3) - 2 * k("1f") * (q3 - q1 - p["L_1"] * phi)
        - 2 * b("1") * (d(q3) - d(q1) - p["L_1"] * d(phi))))
    eq["Eq. (7) q4"] = ("q4", sm.Eq(
        2 * m("2") * dd(q4),
        2 * k("2") * (q20 - q4) - 2 * k("1r") * (q4 - q1 - p["L_2"] * phi)
        - 2 * b("1") * (d(q4) - d(q1) - p["L_2"] * d(phi))))
    return eq


__all__ = ["COORDINATES", "INPUTS", "PAPER", "PARAMETERS", "PASSENGER_SEGMENTS", "build",
           "printed_equations", "system"]
