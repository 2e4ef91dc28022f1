"""Exercises of notebook 01 (Viet Dung 2025, 8-DoF full car with a seat).

Context: ``p`` (the parameter set), ``model`` (built from it), ``K_a_stiff`` (the stiffer seat
of the try-it cell, N/m), ``t_end`` and ``dt`` (the notebook's simulation grid, s).
"""
from __future__ import annotations

from .. import liftoff
from ..constants import STANDARD_GRAVITY
from ..simulation import simulate
from . import exercise, open_exercise


def _run(model, t_end, dt, kind="semi-sine", **road):
    from ..papers import viet_dung_2025 as vd

    return simulate(model, vd.road_inputs(model, kind, t_end=t_end, dt=dt, **road),
                    t_end=t_end, dt=dt, check_tyres=False)


def _peak_seat(model, t_end, dt, **road):
    return float(_run(model, t_end, dt, **road)["Z_a_ddot"].abs().max())


@exercise("01.1", "static deflection of the seat spring under the seat + driver mass m_a",
          level=1, kind="number", unit="m", rtol=0.01,
          hint="the seat spring K_a carries the weight m_a g: deflection = m_a g / K_a "
               "(bl.constants.STANDARD_GRAVITY)")
def seat_static_deflection(p):
    return p["m_a"] * STANDARD_GRAVITY / p["K_a"]


@exercise("01.2", "peak seat acceleration over the semi-sine bumps with the right bumps aligned "
          "with the left, divided by the staggered one", level=2, kind="number", unit="-",
          rtol=0.01, hint="vd.road_inputs(..., align=True) puts the right bumps at the left "
                          "ones' positions; compare max |Z_a''| of both runs")
def aligned_ratio(model, t_end, dt):
    return _peak_seat(model, t_end, dt, align=True) / _peak_seat(model, t_end, dt)


@exercise("01.3", "peak seat acceleration over the semi-sine bumps with K_a = K_a_stiff, "
          "divided by that with the printed K_a", level=2, kind="number", unit="-", rtol=0.01,
          hint="rebuild the model with p.replace(K_a=K_a_stiff) and simulate the same road")
def stiff_seat_ratio(p, K_a_stiff, t_end, dt):
    from ..models import viet_dung_2025 as vdm

    stiff = vdm.build(p.replace(K_a=K_a_stiff))
    return _peak_seat(stiff, t_end, dt) / _peak_seat(vdm.build(p), t_end, dt)


@exercise("01.4", "smallest total tyre force (N, any wheel) over the trapezoid bumps without "
          "their 0.02 m vertical faces", level=3, kind="number", unit="N", rtol=0.01,
          hint="vd.road_inputs(model, 'trapezoid', ..., step=0.0) removes the faces; "
               "bl.liftoff.min_tyre_forces adds the static loads to the dynamic forces")
def no_step_min_tyre_force(model, t_end, dt):
    run = _run(model, t_end, dt, kind="trapezoid", step=0.0)
    return float(liftoff.min_tyre_forces(model, run).min())


open_exercise("01.5", "what would a model with tyre lift-off need (a tyre spring that only "
              "pushes), and how would the seat acceleration after the trapezoid's step change?",
              level=3)


def example_context() -> dict:
    from ..models import viet_dung_2025 as vdm
    from ..params import load_params

    p = load_params("viet_dung_2025")
    return {"p": p, "model": vdm.build(p), "K_a_stiff": 12000.0, "t_end": 10.0, "dt": 1e-3}


__all__ = ["aligned_ratio", "example_context", "no_step_min_tyre_force", "seat_static_deflection",
           "stiff_seat_ratio"]
