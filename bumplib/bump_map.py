"""A bump-design map: several vehicles over bump shapes × heights × lengths × speeds.

:func:`bump_map` answers the bump designer's question — how hard does each vehicle hit a
bump of this shape, height and length at this speed, and does a wheel leave the road — as
one tidy table, one row per (vehicle, shape, length, height, speed): the peak vertical
acceleration of the body (its first coordinate, the bounce at the centre of gravity, m/s²)
and the wheel-lift check of :func:`bumplib.sweep` (``min_tyre_force_N``,
``wheels_lifting``).  Every wheel meets the bump (it spans the lane), placed ``x0`` ahead
of the front axle; the vehicle starts at rest at its static equilibrium.

Each (vehicle, shape, length) is one :func:`bumplib.sweep` over heights (height scales of
one profile) × speeds; the groups run on all cores (forked processes, as the sweep's own
workers) or, with ``client=``, as Dask tasks on a cluster (the models are sent once per
worker).  Only the reduced metrics are kept, so memory stays at a few chunks of road rows
per process whatever the number of cases.  Notebook 08 runs a 10⁵-case map.
"""
from __future__ import annotations

import warnings
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from . import roads
from .simulation import WheelLiftWarning, check_time_step
from .sweeps import checked_piece, grid, sweep
from .workers import Progress, available_cores, run_chunks

#: bump shapes by name: f(height m, length m, x0 m) -> Profile
SHAPES = {
    "half-sine": roads.half_sine,
    "haversine": roads.haversine,                               # 1 − cos
    "circular arc": roads.circular_arc,
    # ramps and plateau a third of the length each (a speed table)
    "trapezoid": lambda h, length, x0: roads.trapezoid(h, length / 3, length / 3, x0=x0),
}

#: the linear vehicles of bumplib.models, quarter car to 12-DoF half car with passenger
VEHICLES = ("quarter_car", "viet_dung_2025", "comsol_full_car", "skoda_half_car",
            "singh_2023")

#: the metric column: peak |acceleration| of the body's first coordinate (m/s²)
METRIC = "body_acc_peak"


def vehicles(names: Sequence[str] = VEHICLES) -> dict:
    """``{name: model}`` built from each model's parameter file (``bumplib.models``)."""
    from . import models
    from .params import load_params

    return {name: getattr(models, name).build(load_params(name)) for name in names}


def design_study(speed_step_kmh: float = 1.0, **options) -> pd.DataFrame:
    """The 10⁵-case map of notebook 08 and ``benchmarks/simulate.py``: the five vehicles of
    :data:`VEHICLES` × the four :data:`SHAPES` × 10 lengths 0.5–4 m × 10 heights 5–15 cm ×
    speeds from 10 km/h below 60 km/h in steps of ``speed_step_kmh`` (1: 50 speeds,
    100 000 cases; 10: the five speeds 10, 20 … 50 km/h of the same grid), 4 s at
    dt = 1 ms each.  ``options`` go to :func:`bump_map` (``workers``, ``client``,
    ``progress``)."""
    return bump_map(vehicles(), heights=np.linspace(0.05, 0.15, 10),
                    lengths=np.linspace(0.5, 4.0, 10),
                    speeds=np.arange(10.0, 60.0, speed_step_kmh) / 3.6, **options)


def _groups(vehicles, shapes, lengths):
    return [(v, s, float(length)) for v in vehicles for s in shapes for length in lengths]


def _run_group(model, vehicle, shape, length, heights, speeds, common) -> pd.DataFrame:
    """One (vehicle, shape, length): a sweep over heights × speeds, as map rows."""
    h_max = float(np.max(heights))
    prof = SHAPES[shape](h_max, length, common["x0"])
    cases = grid(speed=speeds, scale=np.asarray(heights, float) / h_max)
    body = model.coordinates[0] + "_ddot"
    with checked_piece():          # the map checks and warns once, for all groups
        res = sweep(model, cases, outputs=[body], reducer="peak", t_end=common["t_end"],
                    dt=common["dt"], left=prof, right=prof, workers=1,
                    progress=False, chunk=common["chunk"])
    n = len(res)
    return pd.DataFrame({"vehicle": np.full(n, vehicle), "shape": np.full(n, shape),
                         "length_m": np.full(n, length),
                         "height_m": res["scale"].to_numpy() * h_max,
                         "speed_m_s": res["speed"].to_numpy(),
                         METRIC: res[f"{body}_peak"].to_numpy(),
                         "min_tyre_force_N": res["min_tyre_force_N"].to_numpy(),
                         "wheels_lifting": res["wheels_lifting"].to_numpy()})


def _task(models, group, heights, speeds, common):
    vehicle, shape, length = group
    return _run_group(models[vehicle], vehicle, shape, length, heights, speeds, common)


def bump_map(vehicles: Mapping, *, shapes: Sequence[str] = tuple(SHAPES), heights,
             lengths, speeds, t_end: float = 4.0, dt: float = 1e-3, x0: float = 1.0,
             chunk: int = 256, workers: int | None = None, client=None,
             progress: bool | None = None) -> pd.DataFrame:
    """Peak body acceleration and wheel lift for every vehicle × shape × length × height ×
    speed (see the module doc).

    Parameters
    ----------
    vehicles : ``{name: LinearModel}`` (:func:`vehicles` builds bumplib's).
    shapes : names in :data:`SHAPES`.  heights, lengths : m.  speeds : m/s.
    t_end, dt : s; ``t_end`` must cover the crossing of the rear wheels at the lowest speed
        and the decay after it.  x0 : m, where the bump starts ahead of the front axle.
    chunk : cases simulated together.  workers : processes (default all cores).
    client : a ``dask.distributed.Client``: the groups run as Dask tasks on its workers.
    progress : a progress line (Dask's progress bar with ``client``).

    Returns a DataFrame with the columns vehicle, shape, length_m, height_m, speed_m_s,
    body_acc_peak (m/s²), min_tyre_force_N, wheels_lifting; one
    :class:`~bumplib.WheelLiftWarning` for the map when a case lifts a wheel.
    """
    unknown = [s for s in shapes if s not in SHAPES]
    if unknown:
        raise ValueError(f"unknown bump shape(s) {unknown}; use some of {list(SHAPES)}")
    heights, lengths, speeds = (np.atleast_1d(np.asarray(a, float))
                                for a in (heights, lengths, speeds))
    for label, a in (("heights", heights), ("lengths", lengths), ("speeds", speeds)):
        if a.size == 0 or not np.all(np.isfinite(a)) or np.any(a <= 0):
            raise ValueError(f"{label} must be positive numbers (SI: m, m, m/s), got {a}")
    for model in vehicles.values():
        check_time_step(model, dt)
    common = dict(t_end=t_end, dt=dt, x0=x0, chunk=chunk)
    groups = _groups(vehicles, shapes, lengths)
    per = heights.size * speeds.size
    if client is not None:
        res = _on_client(client, vehicles, groups, heights, speeds, common, progress)
    else:
        def run(i0, i1):
            return pd.concat([_run_group(vehicles[v], v, s, length, heights, speeds, common)
                              for v, s, length in groups[i0 // per:i1 // per]],
                             ignore_index=True)
        bounds = [(g * per, (g + 1) * per) for g in range(len(groups))]
        bar = Progress(len(groups) * per, label="bump map", enabled=progress)
        n_proc = max(1, min(int(workers or available_cores()), len(groups)))
        try:
            if n_proc > 1:
                parts = run_chunks(run, bounds, n_proc, bar, 0)
            else:
                parts = []
                for i0, i1 in bounds:
                    parts.append(run(i0, i1))
                    bar.update(i1)
        finally:
            bar.close()
        res = pd.concat(parts, ignore_index=True)
    lifting = res["wheels_lifting"].to_numpy() != ""
    if lifting.any():
        which = sorted(set(res["vehicle"][lifting]))
        warnings.warn(f"bump map: {int(lifting.sum())} of {len(res)} cases lift a wheel "
                      f"({', '.join(which)}): the linear result is not physical there — "
                      "see the columns wheels_lifting and min_tyre_force_N",
                      WheelLiftWarning, stacklevel=2)
    return res


def _on_client(client, vehicles, groups, heights, speeds, common, progress):
    from .cluster import require_distributed

    distributed = require_distributed()
    if not isinstance(client, distributed.Client):
        raise TypeError(f"client must be a dask.distributed.Client, got "
                        f"{type(client).__name__}")
    models = client.scatter(dict(vehicles), broadcast=True, hash=False)
    futures = [client.submit(_task, models, g, heights, speeds, common, pure=False)
               for g in groups]
    try:
        if progress:
            distributed.progress(futures)
        return pd.concat(client.gather(futures), ignore_index=True)
    finally:
        for f in futures:
            f.release()


__all__ = ["METRIC", "SHAPES", "VEHICLES", "bump_map", "design_study", "vehicles"]
