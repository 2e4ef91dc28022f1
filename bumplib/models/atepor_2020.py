"""Atepor 2020: nonlinear (cubic-spring) quarter car excited by three Ghanaian humps.

L. Atepor, "A Comparative Study of Nonlinear Dynamics of a Quarter-Car Model Excited by
Three Types of Humps/Bumps used in Ghana", American Journal of Engineering Research (AJER)
9(8), 2020, pp. 186-193.  Eqs. (1)-(3) equations of motion, (4)-(6) excitation frequency,
(7)-(18) hump geometry, (19)-(24) multiple-scales steady state; Tab. 1 parameters, Tab. 2
humps.

This module is the declaration only: :func:`system` (its docstring carries the diagram,
coordinates, parameters and equations), :func:`build`, :func:`printed_equations`.  The
reproduction is in :mod:`bumplib.papers.atepor_2020` and
:mod:`bumplib.papers.atepor_2020_mms`.
"""
from __future__ import annotations

from functools import lru_cache

import sympy as sm

from ..constants import STANDARD_GRAVITY
from ..lagrange import LagrangianSystem, dynamicsymbols, symbols_with_kinds, t
from ..numeric import NonlinearModel
from ..registry import paper

PAPER = paper("atepor_2020")
COORDINATES = ("x1", "x2")
INPUTS = ("y",)
#: parameter symbols (Tab. 1) by kind
PARAMETERS = {"m_1 m_2": "mass", "k_1 k_2": "stiffness", "c_1 c_2": "damping"}


@lru_cache(maxsize=None)
def system(preload: bool = False) -> LagrangianSystem:
    """T, V, D of the cubic quarter car (Atepor 2020 Fig. 1, Eqs. (1)-(2) corrected).

    ::

            ┌───────────┐   x1 (body, up)
            │    m1     │
            └──┬─────┬──┘
          k1(·)³     c1        suspension: cubic spring k1 (x1 - x2)³, linear damper c1
            ┌──┴─────┴──┐   x2 (wheel, up)
            │    m2     │
            └──┬─────┬──┘
              k2     c2        tyre: linear spring and damper
        ───────┴─────┴────── y(t) road (hump) under the tyre, up

    Coordinates x1, x2 (m, up, from static equilibrium); input y (m, up).
    Parameters m1, m2 (kg), k1 (N/m³), c1, c2 (N s/m), k2 (N/m): ``data/params/atepor_2020.toml``.

    The corrected equations (derived here from T, V, D) are

        m1 ẍ1 + c1 (ẋ1 − ẋ2) + k1 (x1 − x2)³ = 0
        m2 ẍ2 − c1 (ẋ1 − ẋ2) − k1 (x1 − x2)³ + k2 (x2 − y) + c2 (ẋ2 − ẏ) = 0

    The printed Eq. (1) has the damper with the wrong sign and Eq. (2) drives the wheel by
    "F0 x2" (a parametric term) instead of the base excitation k2 y + c2 ẏ (``printed_equations``).

    ``system(preload=True)`` is our extension (not in the paper): the cubic spring is cubic about
    its free length and carries the body weight, so about the loaded position its force is
    k1[(δ − Δ)³ − δ³] with Δ = x1 − x2 and δ = (m1 g / k1)^(1/3) its static compression:
    ``preload=True`` adds the static compression ``delta_s`` (m) of the cubic spring so it
    carries the body weight (our extension; the paper's model is ``preload=False``).
    """
    (m_1, m_2, k_1, k_2, c_1, c_2), kinds = symbols_with_kinds(PARAMETERS)
    x1, x2, y = dynamicsymbols("x1 x2 y")
    x1d, x2d, yd = (f.diff(t) for f in (x1, x2, y))
    T = (m_1 * x1d**2 + m_2 * x2d**2) / 2
    Delta = x1 - x2
    if preload:
        delta = sm.Symbol("delta_s")
        kinds = {**kinds, delta: "length"}
        # spring compression δ − Δ; V measured from the loaded position (no linear term)
        V_spring = k_1 * ((delta - Delta) ** 4 - delta**4 + 4 * delta**3 * Delta) / 4
    else:
        V_spring = k_1 * Delta**4 / 4
    V = V_spring + k_2 * (x2 - y) ** 2 / 2
    D = (c_1 * (x1d - x2d) ** 2 + c_2 * (x2d - yd) ** 2) / 2
    outputs = {
        "suspension_deflection": x1 - x2,                    # m
        "tyre_force": k_2 * (y - x2) + c_2 * (yd - x2d),     # N, dynamic, compression +
    }
    return LagrangianSystem(
        T, V, D, [x1, x2], [y], V_gravity=(m_1 * x1 + m_2 * x2) * STANDARD_GRAVITY,
        parameter_kinds=kinds, outputs=outputs, tyre_forces={"y": "tyre_force"},
        input_positions={"y": (0, None)},
        name="Atepor 2020 cubic quarter car" + (" (preloaded spring)" if preload else ""),
        source="Atepor, AJER 9(8) 2020, Fig. 1, Eqs. (1)-(2) (corrected)")


def build(params, preload: bool = False) -> NonlinearModel:
    """Numeric :class:`~bumplib.numeric.NonlinearModel` for a parameter set (SI).

    With ``preload=True`` the static compression δ = (m1 g/k1)^(1/3) is computed here.
    """
    vals = {k: params[k] for k in ("m_1", "m_2", "k_1", "k_2", "c_1", "c_2")}
    if preload:
        vals["delta_s"] = static_compression(params)
    return NonlinearModel(system(preload), vals)


def static_compression(params) -> float:
    """δ (m) with k1 δ³ = m1 g: the static compression of a cubic spring carrying m1."""
    return (params["m_1"] * STANDARD_GRAVITY / params["k_1"]) ** (1 / 3)


def printed_equations() -> dict:
    """Eqs. (1)-(2) transcribed exactly as printed (signs, the F0·x2 forcing).

    Eq. (1): ``m1 ẍ1 + k1(x1 − x2)³ − c1(ẋ1 − ẋ2) = 0`` (damper sign as printed).
    Eq. (2): ``m2 ẍ2 + k2 x2 + c2 ẋ2 − k1(x1 − x2)³ − c1(ẋ1 − ẋ2) = F0 x2`` with Eq. (3)
    ``F0 = Y sin Ωt``, kept as the symbol ``F_0``.  Nothing is illegible.
    """
    p = system().symbols
    m_1, m_2, k_1, k_2, c_1, c_2 = (p[n] for n in ("m_1", "m_2", "k_1", "k_2", "c_1", "c_2"))
    x1, x2 = system().coordinates
    F_0 = sm.Symbol("F_0")
    x1d, x2d = x1.diff(t), x2.diff(t)
    eq1 = sm.Eq(m_1 * x1.diff(t, 2) + k_1 * (x1 - x2) ** 3 - c_1 * (x1d - x2d), 0)
    eq2 = sm.Eq(m_2 * x2.diff(t, 2) + k_2 * x2 + c_2 * x2d - k_1 * (x1 - x2) ** 3
                - c_1 * (x1d - x2d), F_0 * x2)
    return {"Eq. (1)": (x1, eq1), "Eq. (2)": (x2, eq2)}


__all__ = ["COORDINATES", "INPUTS", "PAPER", "PARAMETERS", "build", "printed_equations",
           "static_compression", "system"]
