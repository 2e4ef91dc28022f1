"""Wheel lift-off: when the total tyre force (static + dynamic) becomes tensile.

A linear tyre spring pulls the wheel back to the road, which a real tyre cannot do; where the
total force ``static + dynamic`` drops below zero the wheel leaves the road and the linear
result is not physical.  :func:`bumplib.simulate` finds these events with :func:`lift_event`
and keeps them in ``result.attrs["wheel_lift"]``; this module reports them:
:func:`lift_events` (list of dicts), :func:`lift_table` (a DataFrame for notebooks),
:func:`lift_note` (one line per wheel) and :func:`min_tyre_forces`.

An event is ``{"wheel", "t_first_s", "min_total_force_N", "static_force_N"}``: the road input
of the tyre, the first time (s) its total force is negative, the minimum total force (N) and
the static load (N).
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

#: the columns of an event and of :func:`lift_table`
EVENT_FIELDS = ("wheel", "t_first_s", "min_total_force_N", "static_force_N")


def lift_event(model, wheel: str, force, t) -> dict | None:
    """The lift-off event of one tyre, or None when it stays loaded.

    ``wheel`` is a road input of ``model`` (a key of ``model.tyre_forces``), ``force`` the
    dynamic tyre force (N, compression positive) sampled at the times ``t`` (s).
    """
    static = model.outputs[model.tyre_forces[wheel]].static
    total = static + np.asarray(force, float)
    if total.min() >= 0:
        return None
    i = int(np.argmax(total < 0))
    return {"wheel": wheel, "t_first_s": float(np.asarray(t)[i]),
            "min_total_force_N": float(total.min()), "static_force_N": float(static)}


def lift_events(results: pd.DataFrame, model=None) -> list[dict]:
    """The lift-off events of one run.

    With ``model`` and the tyre-force columns in ``results`` they are computed from those
    columns (so also for runs with ``check_tyres=False``, a sweep's long output or the
    unilateral-tyre simulation of a paper); otherwise they are the events
    :func:`bumplib.simulate` recorded in ``results.attrs["wheel_lift"]``.
    """
    if model is not None and all(o in results for o in model.tyre_forces.values()):
        t = results.index.to_numpy(float)
        events = (lift_event(model, w, results[o].to_numpy(), t)
                  for w, o in model.tyre_forces.items())
        return [ev for ev in events if ev]
    if "wheel_lift" not in results.attrs:
        raise ValueError("these results carry no lift-off record (attrs['wheel_lift']) and "
                         "no tyre-force columns; simulate with check_tyres=True, or pass "
                         "model= and keep the tyre_force outputs")
    return list(results.attrs["wheel_lift"])


def lift_table(results, model=None, name: str = "run") -> pd.DataFrame:
    """The lift-off events as a table, one row per wheel that lifts off.

    ``results``: one run (a result DataFrame or a list of events), indexed by wheel; or a
    mapping ``{label: run}``, indexed by (``name``, wheel), runs without lift-off leaving no
    row.  ``model`` as in :func:`lift_events`.
    """
    if isinstance(results, Mapping):
        rows = [{name: label, **ev} for label, run in results.items()
                for ev in (run if isinstance(run, list) else lift_events(run, model))]
        return pd.DataFrame(rows, columns=[name, *EVENT_FIELDS]).set_index([name, "wheel"])
    events = results if isinstance(results, list) else lift_events(results, model)
    return pd.DataFrame(events, columns=list(EVENT_FIELDS)).set_index("wheel")


def lift_note(results, model=None) -> str:
    """One line per wheel that lifts off (first time, minimum total force), or a line saying
    that all tyres stay on the road."""
    events = results if isinstance(results, list) else lift_events(results, model)
    lines = [f"{ev['wheel']}: lifts off first at t = {ev['t_first_s']:.3f} s, minimum total "
             f"tyre force {ev['min_total_force_N']:.0f} N (linear model not valid there)"
             for ev in events]
    return "\n".join(lines) if lines else "all tyres stay on the road"


def min_tyre_forces(model, results: pd.DataFrame) -> pd.Series:
    """Minimum TOTAL tyre force (static + dynamic, N) per road input over a run."""
    return pd.Series({name: model.outputs[o].static + float(results[o].min())
                      for name, o in model.tyre_forces.items()})


__all__ = ["EVENT_FIELDS", "lift_event", "lift_events", "lift_note", "lift_table",
           "min_tyre_forces"]
