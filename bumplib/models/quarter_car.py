"""Two-degree-of-freedom quarter car: the primer's model (notebook 00).

This module is the declaration only: :func:`system` (its docstring carries the diagram,
coordinates, parameters and equations), :func:`build`.
"""
from __future__ import annotations

from functools import lru_cache

from ..constants import STANDARD_GRAVITY_SYMBOLIC as STANDARD_GRAVITY
from ..lagrange import LagrangianSystem, dynamicsymbols, symbols_with_kinds, t
from ..numeric import from_system
from ..registry import paper

PAPER = paper("quarter_car")
COORDINATES = ("z_s", "z_u")
INPUTS = ("r",)


@lru_cache(maxsize=None)
def system() -> LagrangianSystem:
    """T, V, D of the quarter car; equations derived by :mod:`bumplib.lagrange`.

    ::

            ┌───────────┐  z_s   sprung mass m_s (a quarter of the body)
            └──┬─────┬──┘  ▲
           k_s ╱     ╟ c_s │     suspension spring and damper
            ┌──┴─────┴──┐  z_u   unsprung mass m_u (wheel, hub, brake, half the axle)
            └──┬─────┬──┘  ▲
           k_t ╱     ╟ c_t │     tyre: vertical stiffness and (small) damping
         ══════╧═════╧══════ r(t)  road height under the contact point

    Coordinates z_s, z_u (m, up, from static equilibrium); input r (m, up).
    Textbook model (e.g. Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 5; Wong,
    *Theory of Ground Vehicles*, ch. 7).  Parameters: ``data/params/quarter_car.toml``.

    """
    (m_s, m_u, k_s, k_t, c_s, c_t), kinds = symbols_with_kinds(
        {"m_s m_u": "mass", "k_s k_t": "stiffness", "c_s c_t": "damping"})
    z_s, z_u, r = dynamicsymbols("z_s z_u r")
    zsd, zud, rd = (f.diff(t) for f in (z_s, z_u, r))
    T = (m_s * zsd**2 + m_u * zud**2) / 2
    V = (k_s * (z_s - z_u) ** 2 + k_t * (z_u - r) ** 2) / 2
    D = (c_s * (zsd - zud) ** 2 + c_t * (zud - rd) ** 2) / 2
    outputs = {
        "suspension_deflection": z_s - z_u,                      # m, compression negative
        "tyre_force": k_t * (r - z_u) + c_t * (rd - zud),        # N, dynamic, compression +
    }
    return LagrangianSystem(
        T, V, D, [z_s, z_u], [r], V_gravity=(m_s * z_s + m_u * z_u) * STANDARD_GRAVITY,
        parameter_kinds=kinds, outputs=outputs, tyre_forces={"r": "tyre_force"},
        input_positions={"r": (0, None)}, name="quarter car",
        source="textbook 2-DoF quarter car (Gillespie 1992, ch. 5)")


def build(params):
    """Numeric :class:`~bumplib.numeric.LinearModel` for a parameter set (SI)."""
    return from_system(system(), params)


__all__ = ["COORDINATES", "INPUTS", "PAPER", "build", "system"]
