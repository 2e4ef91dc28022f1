"""Exercises of notebook 02 (the COMSOL full car with a seat).

Context: ``p`` (the notebook's parameter set), ``model`` (built from it), ``speed`` (m/s),
``t_end``, ``dt`` (s), ``h_sine`` (the sinusoidal bump height of the try-it cell, m).
"""
from __future__ import annotations

import warnings

import sympy as sm

from ..simulation import WheelLiftWarning
from . import exercise


@exercise("02.1", "delay (s) between the front and the rear wheels meeting the bump",
          level=1, kind="number", unit="s", rtol=0.01,
          hint="the rear wheels are a + b behind the front ones, and the car moves at SPEED; "
               "or read the first time Z_d4 > 0 against Z_d2 > 0 in the rectangular run")
def rear_delay(p, speed):
    return (p["a"] + p["b"]) / speed


@exercise("02.2", "peak heave (m) over the sinusoidal bump of height h_sine, predicted by "
          "linearity from the calibrated run", level=2, kind="number", unit="m", rtol=0.01,
          hint="the model is linear: the heave scales with the bump height; no calibration "
               "needed")
def scaled_heave(model, p, h_sine, speed, t_end, dt):
    from ..papers import comsol_full_car as cf

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WheelLiftWarning)
        run = cf.run(model, cf.single_bump("sine", p.replace(h_sine=h_sine)), speed, t_end, dt)
    return float(cf.peaks(run)["heave"])


def _coordinates():
    from ..models import comsol_full_car as cfm

    return tuple(cfm.system().coordinate_names)


@exercise("02.3", "in the printed Eq. (6) (the Z_u3 row), the column of which coordinate "
          "carries K_s3 + K_t3?", level=2, kind="choice", choices=_coordinates(),
          hint="expand printed6.rhs - printed6.lhs and read the coefficient of each coordinate; "
               "the derived row has K_s3 + K_t3 on its diagonal")
def printed_eq6_column():
    from ..models import comsol_full_car as cfm

    sym = cfm.system()
    eq = cfm.printed_equations()["Eq. (6) Z_u3"][1]
    row = sm.expand(eq.rhs - eq.lhs)
    target = sym.symbols["K_s3"] + sym.symbols["K_t3"]
    found = [n for n, q in zip(sym.coordinate_names, sym.coordinates)
             if sm.expand(row.coeff(q) + target) == 0]
    if len(found) != 1:
        raise ValueError(f"expected one column with K_s3 + K_t3, found {found}")
    return found[0]


def example_context() -> dict:
    from ..models import comsol_full_car as cfm
    from ..params import load_params

    p = load_params("comsol_full_car")
    return {"p": p, "model": cfm.build(p), "speed": 10.0, "t_end": 4.0, "dt": 1e-3,
            "h_sine": 0.05}


__all__ = ["example_context", "printed_eq6_column", "rear_delay", "scaled_heave"]
