"""Exercises of notebook 00 (the primer's quarter car).

Context: ``model`` (the notebook's quarter car), ``p`` (its parameter set), the half-sine
bump ``h``, ``L`` (m), the trapezoid ``h_trap``, ``ramp``, ``top`` (m) and ``speed_kmh`` — the
values of the notebook's try-it cell, so every expected answer follows a change there.
"""
from __future__ import annotations

import warnings

import numpy as np

from .. import roads
from ..simulation import WheelLiftWarning, simulate
from . import exercise, open_exercise


def _peak_body(model, profile, speed_kmh, t_end=4.0):
    u = roads.wheel_inputs(model, profile=profile, speed=roads.kmh(speed_kmh), t_end=t_end)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WheelLiftWarning)
        return float(simulate(model, u, t_end=t_end)["z_s_ddot"].abs().max())


@exercise("00.1", "excitation frequency v/L of the half-sine at the try-it speed", level=1,
          kind="number", unit="Hz", rtol=0.01,
          hint="a bump of length L crossed at v lasts L/v: its frequency is v/L, with v in m/s "
               "(bl.kmh converts)")
def excitation_frequency(L, speed_kmh):
    return roads.kmh(speed_kmh) / L


@exercise("00.2", "damping ratio of the body (lowest) mode", level=1, kind="number", unit="-",
          rtol=0.01, hint="model.modes() lists each mode's damping ratio; the body mode has the "
                          "lowest natural frequency")
def body_damping_ratio(model):
    return float(model.modes()["damping_ratio"].iloc[0])


@exercise("00.3", "ratio of peak |z_s''| with c_s doubled to the original, half-sine at 30 km/h",
          level=2, kind="number", unit="-", rtol=0.01,
          hint="build a second model from p.replace(c_s=2 * p['c_s']) and simulate both over "
               "the same half-sine at 30 km/h; the answer is doubled / original")
def doubled_damping_ratio(p, h, L):
    from ..models import quarter_car

    hump = roads.half_sine(height=h, length=L, x0=3.0)
    doubled = quarter_car.build(p.replace(c_s=2 * p["c_s"]))
    return (_peak_body(doubled, hump, 30) / _peak_body(quarter_car.build(p), hump, 30))


@exercise("00.4", "peak |z_s''| over a half-sine 1.5 times as high, at the try-it speed, "
          "predicted without simulating", level=2, kind="number", unit="m/s²", rtol=0.01,
          hint="the model is linear: every response scales with the bump height; start from "
               "the peaks table of Section 4")
def scaled_peak(model, h, L, speed_kmh):
    return _peak_body(model, roads.half_sine(height=1.5 * h, length=L, x0=3.0), speed_kmh,
                      t_end=3.0)


@exercise("00.5", "lowest whole speed (km/h, 5-60) at which the wheel leaves the road over the "
          "trapezoid (0 if it never does)", level=3, kind="integer", unit="km/h",
          hint="bl.sweep over np.arange(5, 61) km/h with the trapezoid profile; the column "
               "wheels_lifting is non-empty where the tyre force would become tensile")
def first_lift_speed(model, h_trap, ramp, top):
    from ..sweeps import sweep

    trap = roads.trapezoid(h_trap, ramp_length=ramp, plateau_length=top, x0=3.0)
    speeds = np.arange(5, 61)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WheelLiftWarning)
        swept = sweep(model, {"speed": roads.kmh(speeds)}, outputs=["z_s_ddot"],
                      reducer="peak", profile=trap, t_end=4.0, progress=False)
    lifting = speeds[(swept["wheels_lifting"] != "").to_numpy()]
    return int(lifting[0]) if lifting.size else 0


open_exercise("00.6", "set the tyre damping c_t to zero: what happens to the wheel velocity at "
              "the rectangle's step, and to the tyre force?", level=2)


def example_context() -> dict:
    from ..models import quarter_car
    from ..params import load_params

    p = load_params("quarter_car")
    return {"model": quarter_car.build(p), "p": p, "h": 0.07, "L": 2.0, "h_trap": 0.07,
            "ramp": 0.6, "top": 1.0, "speed_kmh": 20}


__all__ = ["body_damping_ratio", "doubled_damping_ratio", "example_context",
           "excitation_frequency", "first_lift_speed", "scaled_peak"]
