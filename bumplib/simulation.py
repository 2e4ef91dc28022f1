"""Exact simulation of ``M q̈ + C q̇ + K q = B_r r(t) + B_rdot ṙ(t)`` for piecewise-linear r.

Why it is exact (DESIGN.md): with the state ``x = [q, v]``, ``v = q̇ − M⁻¹ B_rdot r``, the
road velocity disappears from the state equation,

    ẋ = A x + B r,   A = [[0, I], [−M⁻¹K, −M⁻¹C]],   B = [[M⁻¹B_rdot], [M⁻¹(B_r − C M⁻¹B_rdot)]],

so a road that is linear between knots is integrated exactly by the first-order-hold
matrix exponential (:mod:`bumplib.discretisation`), and x stays continuous across a step of
r: the velocity jump ``Δq̇ = M⁻¹ B_rdot Δr`` (the damper impulse) comes out of the output
equation exactly, with no spike.  Knots between grid points are handled by exact sub-steps.

Speed (issue 5; ``benchmarks/simulate.py`` measures it): :func:`simulate` evaluates the same
recursion L steps per matrix product (:func:`bumplib.scan.scan_outputs`), computes only the
columns asked for, and folds the sub-steps into sparse exact corrections (the events of a
:class:`~bumplib.grid_road.GridRoad`).  :func:`simulate_reference` keeps the plain
one-step-at-a-time loop (:func:`forcing_terms` + :func:`recursion_reference` + ``_assemble``)
that the tests compare every fast path with.  A :class:`~bumplib.numeric.NonlinearModel` is
integrated by ``solve_ivp``, restarted at every kink and step of the road.
"""
from __future__ import annotations

import sys
import warnings

import numpy as np
import pandas as pd

from .blas import blas_threads
from .discretisation import Discretisation, column_names, discretise, output_names, output_rows
from .grid_road import grid_road
from .knots import Knots, step_count
from .liftoff import lift_event
from .numeric import LinearModel, NonlinearModel
from .scan import scan_outputs
from .scan_plan import ScanPlan


class WheelLiftWarning(UserWarning):
    """A tyre force became tensile: the wheel would leave the road (linear model invalid)."""


class TimeStepWarning(UserWarning):
    """The time step is too long for the model's fastest mode: its peaks are sampled too
    coarsely (or aliased) in the result."""


#: samples per period of the fastest mode below which simulate and sweep warn
SAMPLES_PER_PERIOD = 10


def initial_state(model, x0) -> np.ndarray:
    """``x0`` checked: 2n finite values ``[q, q̇]`` (a new array); zeros for None."""
    n = len(model.coordinates)
    if x0 is None:
        return np.zeros(2 * n)
    order = [*model.coordinates, *(c + "_dot" for c in model.coordinates)]
    try:
        x = np.array(x0, dtype=float)
    except (TypeError, ValueError):
        raise TypeError(f"x0 must be numbers [q, q̇] in the order {order}; got "
                        f"{type(x0).__name__}") from None
    if x.shape != (2 * n,):
        got = f"{x.size} value(s)" if x.ndim == 1 else f"an array of shape {x.shape}"
        raise ValueError(f"x0 must hold the 2n = {2 * n} initial values [q, q̇] in the "
                         f"order {order}; got {got}")
    if not np.all(np.isfinite(x)):
        bad = [order[i] for i in np.flatnonzero(~np.isfinite(x))]
        raise ValueError(f"x0 contains NaN or inf (at {bad}); give finite initial values "
                         "(m, rad, m/s, rad/s), or None for rest")
    return x


def check_time_step(model, dt: float) -> None:
    """Warn (:class:`TimeStepWarning`) when ``dt`` gives fewer than
    :data:`SAMPLES_PER_PERIOD` samples per period of the model's fastest mode."""
    fastest = getattr(model, "fastest_mode", None)
    if fastest is None:                     # NonlinearModel: no linear modes to check
        return
    f, coordinate = fastest()
    if f <= 0 or dt * f * SAMPLES_PER_PERIOD <= 1 + 1e-9:
        return
    from .plausibility import warn_outside

    warn_outside(
        f"{model.name}: dt = {dt:g} s does not resolve the fastest mode ({f:.3g} Hz, mostly "
        f"{coordinate}): {1 / (f * dt):.2g} samples per period, so peaks of every output "
        "that contains it are sampled too coarsely" + (" or aliased" if f * dt > 0.5 else "")
        + f". Use dt <= {1 / (SAMPLES_PER_PERIOD * f):.2g} s ({SAMPLES_PER_PERIOD} samples "
        "per period); the cost grows only linearly", TimeStepWarning)


def simulate(model, road, t_end: float, dt: float = 1e-3, x0=None, outputs=None,
             check_tyres: bool = True, **nonlinear_options) -> pd.DataFrame:
    """Simulate a model driven by road knots from t = 0 to ``t_end`` on a grid of ``dt``.

    Parameters
    ----------
    model : LinearModel or NonlinearModel
    road : DataFrame
        Knots indexed by time (s), one column per model input (m); linear between knots,
        a repeated time is a step (first row: before, second: after); held constant before
        the first and after the last knot.  :func:`bumplib.roads.wheel_inputs` builds it.
    t_end, dt : float (s)
    x0 : array (2n,), optional
        Initial ``[q, q̇]``; default the static equilibrium (zeros).
    outputs : list of str, or one str, optional
        Columns to keep (default: every coordinate, its rate and acceleration, the inputs
        and all named outputs).  Only these (plus the tyre forces, for the lift check) are
        computed, so naming the few you need is also faster.

    Returns
    -------
    DataFrame indexed by t (s): ``<q>``, ``<q>_dot``, ``<q>_ddot`` for every coordinate,
    the road inputs, and named outputs.  One-sided values at a step are the values just
    after it.  A :class:`WheelLiftWarning` names the wheel and time when a tyre force would
    become tensile; the same events are in ``result.attrs["wheel_lift"]`` (a list of dicts:
    wheel, t_first_s, min_total_force_N, static_force_N) for tables.  A
    :class:`TimeStepWarning` says when ``dt`` gives fewer than 10 samples per period of the
    model's fastest mode (linear models).
    """
    n_steps = step_count(t_end, dt)
    knots = Knots.of(model, road, dt)
    outputs = output_names(outputs)
    xs0 = initial_state(model, x0)
    if isinstance(model, NonlinearModel):
        return _simulate_nonlinear(model, knots, n_steps, dt, xs0, **nonlinear_options)
    if nonlinear_options:
        raise TypeError(f"unexpected options for a linear model: {sorted(nonlinear_options)}")
    check_time_step(model, dt)
    disc = discretise(model, dt)
    tk = np.arange(n_steps + 1) * dt
    with blas_threads(1):      # small products: OpenBLAS threads only add overhead
        return _fast_result(model, disc, knots, n_steps, tk, xs0, outputs, check_tyres)


def simulate_reference(model: LinearModel, road, t_end: float, dt: float = 1e-3, x0=None,
                       outputs=None, check_tyres: bool = True) -> pd.DataFrame:
    """:func:`simulate` for a linear model by the plain reference loop (one step at a time).

    Slow (about 1 µs of Python per step) but transparent; tests compare every fast path
    with it.
    """
    n_steps = step_count(t_end, dt)
    knots = Knots.of(model, road, dt)
    outputs = output_names(outputs)
    xs0 = initial_state(model, x0)
    check_time_step(model, dt)
    disc = discretise(model, dt)
    n = len(model.coordinates)
    tk = np.arange(n_steps + 1) * dt
    r0, _ = knots.right(tk[:1])
    xs0[n:] -= disc.E @ r0[0]
    u = forcing_terms(disc, knots, n_steps)
    X = recursion_reference(disc.Phi, u, xs0)
    return _assemble(model, disc, knots, tk, X, outputs, check_tyres)


def recursion_reference(Phi, u, x0):
    """Reference loop ``x_{k+1} = Φ x_k + u_k`` (all states; shape (N+1, 2n))."""
    x = np.empty((u.shape[0] + 1, Phi.shape[0]))
    x[0] = x0
    for k in range(u.shape[0]):
        x[k + 1] = Phi @ x[k] + u[k]
    return x


def forcing_terms(disc: Discretisation, knots: Knots, n_steps: int) -> np.ndarray:
    """``u_k`` with ``x_{k+1} = Φ x_k + u_k`` for every step, exact for piecewise-linear r."""
    dt = disc.dt
    tk = np.arange(n_steps + 1) * dt
    r_plus, _ = knots.right(tk[:-1])
    r_minus, _ = knots.left(tk[1:])
    u = r_plus @ disc.G1.T + (r_minus - r_plus) @ disc.G2.T
    # intervals holding knots strictly inside them are redone with exact sub-steps
    kt = knots.t
    k_idx = np.floor(kt / dt + 1e-9).astype(int)
    inner = (kt > k_idx * dt + 1e-12) & (kt < (k_idx + 1) * dt - 1e-12) & \
        (k_idx >= 0) & (k_idx < n_steps)
    for k in np.unique(k_idx[inner]):
        a, b = k * dt, (k + 1) * dt
        cuts = np.unique(kt[(kt > a + 1e-12) & (kt < b - 1e-12)])
        edges = np.concatenate([[a], cuts, [b]])
        z = np.zeros(disc.Phi.shape[0])
        for t0, t1 in zip(edges[:-1], edges[1:]):
            Phi, G1, G2 = disc.sub(t1 - t0)
            r0, _ = knots.right(np.array([t0]))
            r1, _ = knots.left(np.array([t1]))
            z = Phi @ z + G1 @ r0[0] + G2 @ (r1[0] - r0[0])
        u[k] = z
    return u


def _fast_result(model, disc, knots, n_steps, tk, xs0, outputs, check_tyres):
    """Blocked evaluation of the requested columns only (see `scan_outputs`)."""
    allowed = column_names(model)
    cols = allowed if outputs is None else list(outputs)
    known = set(allowed)
    unknown = [c for c in cols if c not in known]
    if unknown:
        raise KeyError(f"unknown output(s) {unknown}; available: {allowed}")
    tyres = {}
    if check_tyres and model.gravity is not None:
        tyres = {w: o for w, o in model.tyre_forces.items()}
    need = cols + [o for o in tyres.values() if o not in cols]
    road = grid_road(knots, n_steps, disc.dt)
    n = len(model.coordinates)
    xs0[n:] -= disc.E @ road.s[0, 0]       # the state uses v = q̇ − E r (r just after t_0)
    z0 = xs0 - disc.G2 @ road.s[0, 0]
    ns = disc.Phi.shape[0]
    if len(need) <= ns:
        Y = scan_outputs(ScanPlan.for_model(model, disc.dt, need), road, z0[None])[0]
    else:   # many columns: the states, then every column in one product
        X = scan_outputs(ScanPlan.for_model(model, disc.dt), road, z0[None])[0]
        Cy, Dy, Dd = output_rows(model, need, disc.E)
        Y = X @ Cy.T + road.s[0] @ Dy.T + road.rdot()[0] @ Dd.T
    lifts = [_check_tyre(model, wheel, oname, Y[:, need.index(oname)], tk)
             for wheel, oname in tyres.items()]
    res = pd.DataFrame(Y[:, :len(cols)], index=pd.Index(tk, name="t"), columns=cols)
    res.attrs["wheel_lift"] = [ev for ev in lifts if ev]
    return res


def _caller_stacklevel() -> int:
    """``warnings.warn``'s stacklevel, for a warning raised in this module, that names the
    first frame outside it: the line that called ``bl.simulate``.

    Counted, not fixed: how many frames lie between depends on the path taken and on the
    Python version (3.12 inlines list comprehensions, which were frames of their own in
    3.11), and a stored notebook output shows the line the warning names.
    """
    frame, level = sys._getframe(1), 1          # the frame that calls warnings.warn
    while frame is not None and frame.f_code.co_filename == __file__:
        frame, level = frame.f_back, level + 1
    return level


def _check_tyre(model, wheel, oname, force, tk):
    """Warn when the total tyre force (static + dynamic) becomes tensile; return the event.

    The event (also kept in the result's ``attrs["wheel_lift"]``, so a notebook can show it
    as a table) is ``{"wheel", "t_first_s", "min_total_force_N", "static_force_N"}``, or
    None when the tyre stays loaded.  The warning names the caller of ``bl.simulate``.
    """
    ev = lift_event(model, wheel, force, tk)
    if ev is not None:
        warnings.warn(
            f"{model.name}: tyre force at {wheel} becomes tensile at "
            f"t = {ev['t_first_s']:.3f} s (minimum total {ev['min_total_force_N']:.0f} N, "
            f"static {ev['static_force_N']:.0f}"
            " N): the wheel leaves the road and the linear result is not physical "
            "there", WheelLiftWarning, stacklevel=_caller_stacklevel())
    return ev


def _assemble(model, disc, knots, tk, X, outputs, check_tyres):
    """The result frame of the reference loop from all its states X (every column)."""
    n = len(model.coordinates)
    r, rdot = knots.on_grid(tk)
    q = X[:, :n]
    qd = X[:, n:] + r @ disc.E.T
    qdd = model.solve_mass((r @ model.B_r.T + rdot @ model.B_rdot.T - qd @ model.C.T
                            - q @ model.K.T).T).T
    cols = {}
    for i, name in enumerate(model.coordinates):
        cols[name] = q[:, i]
        cols[name + "_dot"] = qd[:, i]
        cols[name + "_ddot"] = qdd[:, i]
    for j, name in enumerate(model.inputs):
        cols[name] = r[:, j]
    groups = {"q": q, "q_dot": qd, "q_ddot": qdd, "r": r, "r_dot": rdot}
    for name, out in model.outputs.items():
        cols[name] = sum(groups[g] @ row for g, row in out.rows.items())
    lifts = []
    if check_tyres and model.gravity is not None:
        lifts = [_check_tyre(model, wheel, oname, cols[oname], tk)
                 for wheel, oname in model.tyre_forces.items()]
    if outputs is not None:
        unknown = [c for c in outputs if c not in cols]
        if unknown:
            raise KeyError(f"unknown output(s) {unknown}; available: {list(cols)}")
        cols = {c: cols[c] for c in outputs}
    res = pd.DataFrame(cols, index=pd.Index(tk, name="t"))
    res.attrs["wheel_lift"] = [ev for ev in lifts if ev]
    return res


def _simulate_nonlinear(model: NonlinearModel, knots: Knots, n_steps, dt, x0,
                        method="DOP853", rtol=1e-9, atol=1e-12):
    """solve_ivp restarted at every knot (ṙ changes there); road steps as damper impulses."""
    from scipy.integrate import solve_ivp

    n = len(model.coordinates)
    tk = np.arange(n_steps + 1) * dt
    t_end = tk[-1]
    x = np.array(x0, float)          # checked by simulate (initial_state)
    # restart only where the road's slope changes or it steps (collinear knots need none)
    inner = np.unique(knots.t[(knots.t > 0) & (knots.t < t_end)])
    if inner.size:
        v_l, s_l = knots.left(inner)
        v_r, s_r = knots.right(inner)
        scale = max(float(np.max(np.abs(knots.v))), 1e-300)
        kink = np.any(np.abs(s_r - s_l) * dt > 1e-12 * scale, axis=1) | \
            np.any(v_r != v_l, axis=1)
        inner = inner[kink]
    edges = np.unique(np.concatenate([[0.0], inner, [t_end]]))
    X = np.empty((tk.size, 2 * n))
    X[0] = x
    filled = 1
    for a, b in zip(edges[:-1], edges[1:]):
        r_a, slope = knots.right(np.array([a]))
        jump = r_a[0] - knots.left(np.array([a]))[0][0]
        if a > 0 and np.any(jump != 0):
            x[n:] += model.impulse_matrix @ jump
        r0, s = r_a[0], slope[0]
        fun = lambda tt, xx: model.rhs(tt, xx, r0 + s * (tt - a), s)  # noqa: E731
        mask = (tk > a + 1e-12) & (tk <= b + 1e-12)
        sol = solve_ivp(fun, (a, b), x, method=method, rtol=rtol, atol=atol,
                        t_eval=tk[mask] if mask.any() else None)
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed on [{a}, {b}] s: {sol.message}")
        if mask.any():
            X[filled:filled + mask.sum()] = sol.y.T[-mask.sum():]
            filled += mask.sum()
        x = sol.y[:, -1].copy()
    r, rdot = knots.on_grid(tk)
    acc = np.array([model.rhs(tt, xx, rr, rd)[n:] for tt, xx, rr, rd in zip(tk, X, r, rdot)])
    cols = {}
    for i, name in enumerate(model.coordinates):
        cols[name] = X[:, i]
        cols[name + "_dot"] = X[:, n + i]
        cols[name + "_ddot"] = acc[:, i]
    for j, name in enumerate(model.inputs):
        cols[name] = r[:, j]
    cols.update(model.evaluate_outputs(X, r, rdot, acc))
    return pd.DataFrame(cols, index=pd.Index(tk, name="t"))


__all__ = ["SAMPLES_PER_PERIOD", "TimeStepWarning", "WheelLiftWarning", "check_time_step",
           "forcing_terms", "initial_state", "recursion_reference", "simulate",
           "simulate_reference"]
