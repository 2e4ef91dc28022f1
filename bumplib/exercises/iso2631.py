"""Exercises of notebook 06 (ISO 2631-1 in practice).

Context: a seat sine of frequency ``f`` (Hz) and amplitude ``A`` (m/s²); the quarter car
``model``, the hump ``profile`` and the crossing speed ``speed_kmh`` (km/h); an averaging time
``tau`` (s) — the values of the notebook's try-it cells.
"""
from __future__ import annotations

import math

import numpy as np

from .. import roads
from ..simulation import simulate
from . import exercise, open_exercise

#: a_w below this is "not uncomfortable" (ISO 2631-1 Annex C)
NOT_UNCOMFORTABLE = 0.315
RECORD_S = 10.0


def _reactions() -> tuple:
    from .. import comfort

    grid = np.linspace(0.0, 3.0, 3001)
    return tuple(dict.fromkeys(comfort.comfort_reaction(grid)))


def _crossing(model, profile, speed_kmh, t_end=RECORD_S):
    u = roads.wheel_inputs(model, profile=profile, speed=roads.kmh(speed_kmh), t_end=t_end)
    return simulate(model, u, t_end=t_end)["z_s_ddot"]


@exercise("06.1", "a_w of a vertical seat sine (frequency f, amplitude A) predicted from Table 3",
          level=1, kind="number", unit="m/s²", rtol=0.005,
          hint="a sine of amplitude A has r.m.s. A/√2; weighting multiplies it by |Wk(f)| "
               "(Table 3 gives 1000 |Wk|)")
def seat_aw(f, A):
    from .. import comfort

    return A * abs(comfort.weighting("Wk", f)) / math.sqrt(2)


@exercise("06.2", "the Annex C comfort reaction to that a_w", level=1, kind="choice",
          choices=_reactions(), hint="comfort.COMFORT_BANDS lists the bands; they overlap, and "
                                     "comfort.comfort_reaction names every band that applies")
def seat_reaction(f, A):
    from .. import comfort

    return comfort.comfort_reaction(seat_aw(f, A))


@exercise("06.3", "factor by which a_w is wrong when the signal is weighted twice (sine at f)",
          level=2, kind="number", unit="-", rtol=0.005,
          hint="rms(acc) weights once; rms(weight(acc)) weights the weighted signal again: "
               "compare the two for a sine at f")
def double_weighting_factor(f):
    from .. import comfort

    return abs(comfort.weighting("Wk", f))


@exercise("06.4", "VDV of the hump crossing at the exercise speed (10 s record)", level=2,
          kind="number", unit="m/s^1.75", rtol=0.01,
          hint="crossing(hump, speed) gives the run; comfort.vdv weights with Wk itself")
def crossing_vdv(model, profile, speed_kmh):
    from .. import comfort

    return float(comfort.vdv(_crossing(model, profile, speed_kmh)))


@exercise("06.5", "which of a_w, MTVV, VDV changes when the running-r.m.s. time τ changes from "
          "1 s to the exercise value", level=2, kind="choice", choices=("a_w", "MTVV", "VDV"),
          hint="compute all three with tau=1.0 and with the new tau; only one of them uses τ")
def tau_dependent(model, profile, speed_kmh, tau):
    from .. import comfort

    body = _crossing(model, profile, speed_kmh)
    values = {"a_w": lambda tau_: comfort.rms(body), "VDV": lambda tau_: comfort.vdv(body),
              "MTVV": lambda tau_: comfort.mtvv(body, tau=tau_)}
    moved = [k for k, fn in values.items() if not math.isclose(fn(1.0), fn(tau), rel_tol=1e-9)]
    if len(moved) != 1:
        raise ValueError(f"expected exactly one measure to depend on tau, found {moved}")
    return moved[0]


@exercise("06.6", "from which whole record length T (s, at least 2) on is a_w of the crossing "
          "below 0.315 m/s² ('not uncomfortable') for every longer record", level=3, kind="integer",
          unit="s", hint="simulate one long record (e.g. 90 s) and evaluate comfort.rms on "
                         "record.loc[:T] for T = 2, 3, 4, ... s; a_w falls as 1/√T after the bump")
def quiet_record_length(model, profile, speed_kmh, t_max=90):
    from .. import comfort

    body = _crossing(model, profile, speed_kmh, t_end=float(t_max))
    # from 2 s: ISO's lowest band (0.5 Hz) needs a record of one period at least
    above = [T for T in range(2, t_max + 1) if comfort.rms(body.loc[:T]) >= NOT_UNCOMFORTABLE]
    if above and above[-1] == t_max:
        raise ValueError(f"a_w is still above {NOT_UNCOMFORTABLE} m/s² at T = {t_max} s")
    return (above[-1] + 1) if above else 2


open_exercise("06.7", "find the record length T at which the a_w label of the 30 km/h crossing "
              "changes, show that MTVV and VDV do not, and say which number you would report "
              "for a single bump", level=2)


def example_context() -> dict:
    from ..models import quarter_car
    from ..params import load_params

    return {"f": 2.0, "A": 1.5, "model": quarter_car.build(load_params("quarter_car")),
            "profile": roads.half_sine(0.07, 3.7, 5.0), "speed_kmh": 30, "tau": 0.5}


__all__ = ["NOT_UNCOMFORTABLE", "RECORD_S", "crossing_vdv", "double_weighting_factor",
           "example_context", "quiet_record_length", "seat_aw", "seat_reaction", "tau_dependent"]
