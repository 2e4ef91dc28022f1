"""Sweeps: one model over many roads, or many parameter sets over one road, as a tidy table.

Everything here runs the same exact first-order-hold recursion as :func:`bumplib.simulate`
(blocked: :func:`bumplib.scan.scan_outputs`), for a whole batch at once, and keeps only
the columns asked for.  The layers below :func:`sweep`:

* :func:`bumplib.road_batch.road_batch` — a vectorised :func:`bumplib.roads.wheel_inputs`
  for many speeds and height scales of one road layout, straight onto the time grid;
* :func:`bumplib.road_batch.simulate_roads` / :func:`bumplib.stacks.simulate_models` —
  arrays ``(B, N+1, p)`` of the chosen columns for B roads (one model) or B parameter sets
  (one road; :func:`bumplib.stacks.model_stack` evaluates the model's own symbolic system
  for them);
* :func:`sweep` — a tidy DataFrame, one row per case: the case's columns plus reduced
  metrics (peak |y|, rms, ISO 2631 a_w, die-out time …, :mod:`bumplib.reducers`) per
  output; in chunks (memory stays at one chunk of time series), on all cores when that is
  faster (:mod:`bumplib.workers`: processes with one BLAS thread each), with a progress line
  on stderr when it runs long.

Examples::

    import bumplib as bl
    from bumplib.models import viet_dung_2025 as vdm     # the model declaration
    from bumplib.papers import viet_dung_2025 as vd      # the paper's roads and runs
    car = vdm.build(bl.load_params("viet_dung_2025"))
    prof = vd.road_profiles("semi-sine")                 # four bumps per side, Eqs (9)-(10)
    cases = bl.sweeps.grid(speed=bl.kmh(np.arange(10, 55, 5)), scale=[0.5, 1, 1.5])
    res = bl.sweep(car, cases, outputs=["Z_ddot", "Z_a_ddot"], reducer=["peak", "a_w"],
                   t_end=10.0, left=prof["left"], right=prof["right"])
    # many vehicles, one road: parameter columns (the model keeps its symbolic system)
    stiff = bl.sweeps.grid(K_1L=[1.5e4, 1.8e4, 2.1e4], C_a=[1500.0, 2500.0])
    res2 = bl.sweep(car, stiff, outputs=["Z_a_ddot"], t_end=10.0,
                    road=vd.road_inputs(car, "semi-sine"))

(``bl.sweeps`` is this module; ``bl.sweep`` is its :func:`sweep` function.)

Running a sweep on a Dask cluster (optional: ``pip install -e .[cluster]`` installs
``dask[distributed]``; bumplib works without it): pass a client, and the same call runs in
pieces as Dask tasks and returns the same table (:mod:`bumplib.cluster`)::

    from dask.distributed import Client, LocalCluster
    client = Client(LocalCluster(n_workers=2, threads_per_worker=1))   # this machine
    # client = Client("tcp://scheduler-host:8786")   # a real cluster: its scheduler address
    res = bl.sweep(car, cases, outputs=["Z_ddot"], t_end=10.0, left=prof["left"],
                   right=prof["right"], client=client, progress=True)  # Dask's progress bar

The model is sent once to each worker and its scan plans are built and cached there, once
per worker; the road profiles travel with each task (Dask's cloudpickle sends their
lambdas).  To build the model on the workers instead (parameters read there, or a model
that does not pickle), map a function of your own that builds it behind a per-process cache
(``functools.cache``) and calls ``bl.sweep(model, piece, ..., workers=1)`` — one process per
worker thread is Dask's job then, not the sweep's.
"""
from __future__ import annotations

import contextlib
import threading
import time
import warnings
from typing import Mapping, Sequence

import numpy as np
import pandas as pd

from . import quiet as quiet_blocks
from .blas import blas_threads
from .discretisation import requested_columns
from .grid_road import grid_road
from .knots import Knots, step_count
from .reducers import reduce_columns, reducer_functions
from .road_batch import road_batch, simulate_roads
from .roads import Profile
from .scan import scan_outputs, shifted_state
from .scan_plan import ScanPlan
from .simulation import WheelLiftWarning, check_time_step, initial_state
from .stacks import check_stack, model_stack, no_system_message, simulate_models
from .workers import Progress, available_cores, run_chunks

#: case columns that set the road (m/s, height factors); any other column is a parameter
ROAD_COLUMNS = ("speed", "left_scale", "right_scale", "scale")


def sweep(model, cases, *, outputs: Sequence[str], reducer="peak", t_end: float,
          dt: float = 1e-3, left: Profile | None = None, right: Profile | None = None,
          profile: Profile | None = None, road: pd.DataFrame | None = None,
          x0=None, x_start: float = 0.0, lead_time: float = 0.0,
          chunk: int | None = None, workers: int | None = None,
          progress: bool | None = None, check_tyres: bool = True, client=None,
          piece: int | None = None) -> pd.DataFrame:
    """Simulate many cases of one model and reduce each run to a few numbers.

    Parameters
    ----------
    model : LinearModel
        The vehicle (for parameter sweeps: the base vehicle, built from its symbolic
        system — every model of ``bumplib.models`` is; its ``params`` are the defaults of
        every case, its ``system`` gives the matrices of the others).
    cases : DataFrame, dict of arrays or list of dicts, one row per case.  Columns:
        ``speed`` (m/s) with ``left``/``right``/``profile`` road layouts; ``left_scale``,
        ``right_scale``, ``scale`` (height factors, default 1); any other column is a model
        parameter (SI).  :func:`grid` builds full factorials.
    outputs : column names as in :func:`bumplib.simulate` (e.g. ``["Z_ddot", "Z_a_ddot"]``);
        only these are computed and kept.
    reducer : name, function, list or dict of them; names: ``peak`` (max |y|), ``max``,
        ``min``, ``rms``, ``die_out`` (last time |y| > 5 % of its peak, s), ``a_w`` (ISO
        2631-1 Wk-weighted rms, m/s²), ``a_w_Wd``; a function takes ``y`` (B, N+1) and
        ``t`` (N+1,) and returns (B,).  ``None`` returns the time series in long format
        (one row per case and time step; large).
    t_end, dt : s.  road : a knots DataFrame used for every case instead of a layout.
    x0 : initial [q, q̇] (2n,), default rest.  x_start, lead_time : as in ``wheel_inputs``.
    chunk : cases simulated together; default 128 roads or 32 parameter sets.  Memory
        holds the road samples of one chunk near its bumps and, for parameter sets or
        ``reducer=None``, chunk × (N+1) × len(outputs) floats of time series (road
        sweeps with reducers reduce a few roads at a time, inside the CPU cache).
    workers : processes (each with one BLAS thread): this one and forked copies, each
        taking an equal share of the chunks (threads where fork is unavailable or the
        sweep runs outside the main thread); default: all cores when the first chunk (a
        quarter of ``chunk``, run alone) says the rest would take more than about 1 s.
        Sweeps in several threads at once are independent (each call holds its own job).
    progress : show a progress line (default: only when the sweep runs longer than 3 s).
    check_tyres : for a model with gravity and tyre-force outputs (every model in
        ``bumplib.models``), also compute the tyre forces and add the columns
        ``min_tyre_force_N`` (the smallest total tyre force, static + dynamic, of any wheel
        over the run) and ``wheels_lifting`` (the inputs whose tyre force becomes tensile,
        space-separated, "" if none), with one :class:`~bumplib.WheelLiftWarning`
        for the sweep when any case lifts a wheel: the linear result is not physical there.
        It costs one more output column per wheel; ``False`` skips it.
    client : a ``dask.distributed.Client``: run the sweep as Dask tasks on its workers
        (:mod:`bumplib.cluster`; needs ``pip install -e .[cluster]``), ``piece`` cases per
        task (default: about four tasks per worker thread, whole chunks).  Same result;
        ``progress=True`` shows Dask's progress bar; a failing case raises
        :class:`bumplib.cluster.CaseError` naming it.

    Returns
    -------
    DataFrame, one row per case: the case's columns, then ``<output>_<reducer>`` columns.

    Large studies: ``client=`` (above; the module docstring says how to point it at a
    real cluster and what happens to the model).
    """
    df = _cases_frame(cases)
    n_steps = step_count(t_end, dt)
    outputs = requested_columns(model, outputs)
    reducers = reducer_functions(reducer)
    param_cols = [c for c in df.columns if c not in ROAD_COLUMNS]
    if param_cols:
        system = getattr(model, "system", None)
        if system is None:
            raise ValueError(f"columns {param_cols} are not road settings {ROAD_COLUMNS}, so "
                             f"they must be model parameters, but {no_system_message(model)}")
        names = [s.name for s in system.parameters]
        unknown = [c for c in param_cols if c not in names]
        if unknown:
            raise ValueError(f"case columns {unknown} are neither road settings "
                             f"{ROAD_COLUMNS} nor parameters of {system.name!r} ({names})")
    if road is None and left is None and right is None and profile is None:
        raise ValueError("give a road layout (left=/right=/profile= Profiles with a 'speed' "
                         "column in cases) or one fixed road=<knots DataFrame>")
    if road is not None and any(c in df for c in ROAD_COLUMNS):
        raise ValueError("road= is one fixed road; cases cannot also set speed/scales")
    if x0 is not None:
        x0 = initial_state(model, x0)
    checked = getattr(_PIECE, "checked", False)    # a piece of a sweep checked already
    if param_cols and not checked:   # every parameter set checked before any work
        check_stack(model_stack(model, df[param_cols], outputs=[]), dt)
    elif not checked:
        check_time_step(model, dt)
    chunk = int(chunk or (32 if param_cols else 128))
    tyres = dict(model.tyre_forces) if check_tyres and model.gravity is not None else {}
    if client is not None:         # the same sweep, in pieces, as Dask tasks
        from .cluster import sweep_on_client

        kwargs = dict(outputs=outputs, reducer=reducer, t_end=t_end, dt=dt, left=left,
                      right=right, profile=profile, road=road, x0=x0, x_start=x_start,
                      lead_time=lead_time, chunk=chunk, check_tyres=check_tyres)
        res = sweep_on_client(client, model, df, kwargs, chunk=chunk, piece=piece,
                              progress=progress)
        if tyres:
            _warn_wheel_lift(model, res, len(df))
        return res
    columns = outputs + [o for o in tyres.values() if o not in outputs]
    job = _Job(model=model, cases=df, outputs=outputs, columns=columns, tyres=tyres,
               reducers=reducers, t_end=t_end, dt=dt, n_steps=n_steps, left=left,
               right=right, profile=profile, param_cols=param_cols, x0=x0,
               x_start=x_start, lead_time=lead_time,
               grid=None if road is None else grid_road(Knots.of(model, road, dt), n_steps, dt))
    # a short first chunk: it runs alone, to estimate whether forking the rest pays off
    first = min(len(df), max(1, chunk // 4))
    bounds = [(0, first)] + [(i, min(i + chunk, len(df))) for i in range(first, len(df), chunk)]
    bar = Progress(len(df), enabled=progress)
    try:
        with blas_threads(1):      # many small products: BLAS threads only add overhead
            t0 = time.perf_counter()
            parts = [_run_chunk(job, *bounds[0])]
            bar.update(bounds[0][1])
            rest = bounds[1:]
            est = (time.perf_counter() - t0) * (len(df) - first) / first
            cores = available_cores()
            if workers is None:
                workers = cores if (est > 1.0 and cores > 1) else 1
            workers = max(1, min(int(workers), len(rest) or 1))
            if workers > 1 and rest:
                parts += run_chunks(lambda i0, i1: _run_chunk(job, i0, i1), rest, workers,
                                    bar, bounds[0][1])
            else:
                for i0, i1 in rest:
                    parts.append(_run_chunk(job, i0, i1))
                    bar.update(i1)
    finally:
        bar.close()
    res = pd.concat(parts, ignore_index=True)
    if tyres and not checked:
        _warn_wheel_lift(model, res, len(df))
    return res


_PIECE = threading.local()


@contextlib.contextmanager
def checked_piece():
    """Sweeps in this thread run pieces of a sweep that was checked as a whole (a Dask
    task, :mod:`bumplib.cluster`): no checks or warnings of their own — the caller gave
    them once.  (Per thread: ``warnings.catch_warnings`` is not thread-safe.)"""
    before = getattr(_PIECE, "checked", False)
    _PIECE.checked = True
    try:
        yield
    finally:
        _PIECE.checked = before


def _cases_frame(cases) -> pd.DataFrame:
    if isinstance(cases, pd.DataFrame):
        df = cases.reset_index(drop=True)
    elif isinstance(cases, Mapping):       # numbers are broadcast to the arrays' length
        cols = {k: np.atleast_1d(np.asarray(v)) for k, v in cases.items()}
        sizes = {k: v.size for k, v in cols.items() if v.size != 1 or np.ndim(cases[k])}
        if len(set(sizes.values())) > 1:
            raise ValueError(f"case columns have different lengths {sizes}; give every "
                             "column one value per case (or one number for all), or build "
                             "all combinations with bl.sweeps.grid(...)")
        n = next(iter(sizes.values()), 1)
        df = pd.DataFrame({k: np.broadcast_to(v.reshape(-1), (n,)) for k, v in cols.items()})
    else:
        df = pd.DataFrame(list(cases))
    if len(df) == 0:
        raise ValueError("no cases to sweep")
    return df


def grid(**columns) -> pd.DataFrame:
    """All combinations of the given values: ``grid(speed=[5, 10], K_1L=[1e4, 2e4])``."""
    names = list(columns)
    mesh = np.meshgrid(*[np.atleast_1d(columns[k]) for k in names], indexing="ij")
    return pd.DataFrame({k: v.reshape(-1) for k, v in zip(names, mesh)})


class _Job:
    """Everything a chunk of cases needs: one per :func:`sweep` call, handed to every chunk
    (and, by fork, to the worker processes), so concurrent sweeps never share state."""

    def __init__(self, **kw):
        self.__dict__.update(kw)


def _run_chunk(job: _Job, i0: int, i1: int) -> pd.DataFrame:
    cases = job.cases.iloc[i0:i1]
    B = len(cases)
    t = np.arange(job.n_steps + 1) * job.dt
    static = {w: np.full(B, job.model.outputs[o].static) for w, o in job.tyres.items()}
    if job.param_cols:
        Y, static = _chunk_params(job, cases)
    elif job.grid is None and job.reducers:      # reduce each cache-sized group of roads
        if all(hasattr(fn, "from_stats") for fn in job.reducers.values()):
            stats = _chunk_roads(job, cases, quiet=True)   # skipping quiet blocks
            if stats is not None:
                return _quiet_frame(job, cases, stats, static, t)
        groups = []

        def consume(b0, b1, y):
            groups.append((b0, b1, reduce_columns(job.reducers, job.outputs, y, t),
                           _tyre_minima(job, y)))
        _chunk_roads(job, cases, consume)
        metrics = {k: np.empty(B) for k in groups[0][2]}
        minima = {w: np.empty(B) for w in job.tyres}
        for b0, b1, mt, mn in groups:
            for k, v in mt.items():
                metrics[k][b0:b1] = v
            for w, v in mn.items():
                minima[w][b0:b1] = v
        return _frame(job, cases, metrics, minima, static, t)
    else:
        Y = _chunk_roads(job, cases)
    metrics = reduce_columns(job.reducers, job.outputs, Y, t) if job.reducers else Y
    return _frame(job, cases, metrics, _tyre_minima(job, Y), static, t)


def _tyre_minima(job, Y) -> dict:
    """{wheel: (B,) minimum dynamic tyre force (N)} from the tyre-force columns of Y."""
    return {w: Y[:, :, job.columns.index(o)].min(axis=1) for w, o in job.tyres.items()}


def _frame(job, cases, metrics, minima, static, t) -> pd.DataFrame:
    """The chunk's rows: case columns, metrics (or the long time series), tyre check."""
    tyre = {}
    if job.tyres:
        totals = np.stack([static[w] + minima[w] for w in job.tyres], axis=1)   # (B, wheels)
        tyre = {"min_tyre_force_N": totals.min(axis=1),
                "wheels_lifting": np.array([" ".join(w for w, on in zip(job.tyres, row) if on)
                                            for row in totals < 0])}
    if job.reducers:        # one constructor call: inserting columns one by one is slow
        return pd.DataFrame({**{c: cases[c].to_numpy() for c in cases.columns}, **metrics,
                             **tyre})
    out = _long_format(job, cases, metrics, t)
    reps = len(out) // len(cases)                     # one row per case and time step
    for key, value in tyre.items():
        out[key] = np.repeat(value, reps)
    return out


def _road_args(job, cases):
    B = len(cases)
    col = lambda name, default: (cases[name].to_numpy(float) if name in cases  # noqa: E731
                                 else np.full(B, default))
    both = col("scale", 1.0)
    return dict(speed=col("speed", np.nan), left_scale=col("left_scale", 1.0) * both,
                right_scale=col("right_scale", 1.0) * both)


def _chunk_roads(job, cases, consume=None, quiet=False):
    """Time series (B, N+1, columns) of a chunk of roads, or ``consume`` them a few roads
    at a time; ``quiet``: the reduced statistics of :func:`bumplib.quiet.reduce_rows`
    instead, when it applies to this chunk (else None)."""
    if job.grid is not None:       # one fixed road for every case: nothing to batch
        Y = simulate_roads(job.model, job.grid, job.columns, job.x0)
        return None if quiet else np.repeat(Y, len(cases), 0)
    args = _road_args(job, cases)
    if np.isnan(args["speed"]).any():
        raise ValueError("cases need a 'speed' column (m/s) to drive the road layout, or "
                         "pass road=<knots DataFrame> for one fixed road")
    plan = ScanPlan.for_model(job.model, job.dt, job.columns)
    road = road_batch(job.model, job.left, job.right, profile=job.profile, t_end=job.t_end,
                      dt=job.dt, x_start=job.x_start, lead_time=job.lead_time, block=plan.L,
                      **args)
    z0 = shifted_state(plan, road, job.x0, len(job.model.coordinates))
    if quiet:
        if not quiet_blocks.applies(plan, road):
            return None
        return quiet_blocks.reduce_rows(plan, road, _stat_wants(job), z0)
    if consume is not None:
        return scan_outputs(plan, road, z0, consume=consume)
    return scan_outputs(plan, road, z0)


def _stat_wants(job):
    """What :func:`bumplib.quiet.reduce_rows` computes per column: the statistics every
    reducer needs on the outputs, the minimum on the tyre forces."""
    wants = []
    for name in job.columns:
        w = set()
        if name in job.outputs:
            for fn in job.reducers.values():
                w.update(fn.from_stats[0])
        if name in job.tyres.values():
            w.add("min")
        wants.append(tuple(w))
    return wants


def _quiet_frame(job, cases, stats, static, t):
    """The chunk's rows from the statistics of :func:`bumplib.quiet.reduce_rows`."""
    metrics = {}
    for name in job.outputs:
        s = stats[job.columns.index(name)]
        for rname, fn in job.reducers.items():
            metrics[f"{name}_{rname}"] = fn.from_stats[1](s, t)
    minima = {w: stats[job.columns.index(o)]["min"] for w, o in job.tyres.items()}
    return _frame(job, cases, metrics, minima, static, t)


def _chunk_params(job, cases):
    """(Y (B, N+1, columns), {wheel: (B,) static tyre force}) of a chunk of parameter sets."""
    stack = model_stack(job.model, cases[job.param_cols], job.columns)
    # the preload moves with the parameters: q0 = K⁻¹ G per set
    static = {w: stack.outputs[o].static for w, o in job.tyres.items()}
    road_cols = [c for c in ROAD_COLUMNS if c in cases]
    if job.grid is not None and not road_cols:
        return simulate_models(stack, job.grid, job.columns, job.x0), static
    # one road per distinct road setting in the chunk
    Y = np.empty((len(cases), job.n_steps + 1, len(job.columns)))
    keys = cases[road_cols].to_numpy(float) if road_cols else np.zeros((len(cases), 0))
    uniq, inv = np.unique(keys, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    for u in range(len(uniq)):
        idx = np.flatnonzero(inv == u)
        args = _road_args(job, cases.iloc[idx[:1]])
        road = road_batch(job.model, job.left, job.right, profile=job.profile,
                          t_end=job.t_end, dt=job.dt, x_start=job.x_start,
                          lead_time=job.lead_time, **args)
        Y[idx] = simulate_models(stack, road, job.columns, job.x0, models=idx)
    return Y, static


def _long_format(job, cases, Y, t):
    """Case columns and the time series Y (B, N+1, ·) of the requested outputs, one row
    per case and time."""
    out = cases.reset_index(drop=True)
    B, N1, _ = Y.shape
    long = out.loc[np.repeat(np.arange(B), N1)].reset_index(drop=True)
    long.insert(len(long.columns), "t", np.tile(t, B))
    for c, name in enumerate(job.outputs):
        long[name] = Y[:, :, c].reshape(-1)
    return long




def _warn_wheel_lift(model, res, n_cases):
    lifting = res["wheels_lifting"].to_numpy() != ""
    if "t" in res.columns:                       # long format: one flag per case
        lifting = lifting.reshape(n_cases, -1)[:, 0]
        worst = res["min_tyre_force_N"].to_numpy().reshape(n_cases, -1)[:, 0]
    else:
        worst = res["min_tyre_force_N"].to_numpy()
    if lifting.any():
        wheels = sorted(set(" ".join(res["wheels_lifting"]).split()))
        warnings.warn(
            f"{model.name}: {int(lifting.sum())} of {n_cases} cases lift a wheel "
            f"({', '.join(wheels)}; lowest total tyre force {worst.min():.0f} N): the linear "
            "result is not physical there — see the columns wheels_lifting and "
            "min_tyre_force_N", WheelLiftWarning, stacklevel=3)


__all__ = ["ROAD_COLUMNS", "grid", "sweep"]
