"""Exercises of notebook 03 (Skoda half car with a Muksian–Nash passenger).

Context: ``model`` (the model as the paper simulated it), ``A`` and ``L_p`` (the bump height
and rollover length, m), ``p`` (Tab. 3's parameters, with tyre damping), ``L_real`` and
``speed_kmh`` (the try-it cell's real bump length, m, and speed, km/h).
"""
from __future__ import annotations

import warnings

from ..simulation import WheelLiftWarning
from . import exercise, open_exercise


@exercise("03.1", "lowest undamped natural frequency (Hz) of the model as simulated", level=1,
          kind="number", unit="Hz", rtol=0.01,
          hint="LinearModel.natural_frequencies_hz() solves K φ = ω² M φ, ascending")
def lowest_frequency(model):
    return float(model.natural_frequencies_hz()[0])


@exercise("03.2", "the first whole speed (km/h, 5-40) at which the head's peak-to-peak "
          "acceleration exceeds 1 g", level=2, kind="integer", unit="km/h",
          hint="sweep['a_head_pp'] is in g, one row per whole speed")
def head_one_g_speed(model, A, L_p):
    from ..papers import skoda_half_car as sk

    sweep = sk.speed_sweep(model, range(5, 41), L_p=L_p, A=A, t_end=4.0)
    over = sweep.index[sweep["a_head_pp"] > 1.0]
    if over.empty:
        raise ValueError("the head never exceeds 1 g peak-to-peak between 5 and 40 km/h")
    return int(over.min())


@exercise("03.3", "with the real bump length and Tab. 3's tyre damping, does a rear tyre leave "
          "the road (total tyre force < 0) at the try-it speed?", level=3, kind="bool",
          hint="build the model from p (Tab. 3), run sk.run_speeds at that speed with "
               "L_p=L_real and look for a lift event of wheel q20 (bl.liftoff.lift_events)")
def rear_lifts(p, A, L_real, speed_kmh):
    from .. import liftoff
    from ..models import skoda_half_car as skm
    from ..papers import skoda_half_car as sk

    real = skm.build(p)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WheelLiftWarning)
        run = sk.run_speeds(real, (speed_kmh,), A=A, L_p=L_real, t_end=4.0)[speed_kmh]
    return any(ev["wheel"] == "q20" for ev in liftoff.lift_events(run, real))


open_exercise("03.4", "add the driver as a second Muksian–Nash model instead of a lumped mass, "
              "or replace the 1 − cos hump by the measured PZ-60/5 cross-section with tyre "
              "enveloping, and compare the pelvis peaks", level=3)


def example_context() -> dict:
    from ..models import skoda_half_car as skm
    from ..papers import skoda_half_car as sk
    from ..params import load_params

    p = load_params("skoda_half_car")
    return {"model": skm.build(sk.as_simulated(p)), "A": p.printed["bump_height"],
            "L_p": p.printed["bump_rollover_length"], "p": p, "L_real": 0.32,
            "speed_kmh": 30}


__all__ = ["example_context", "head_one_g_speed", "lowest_frequency", "rear_lifts"]
