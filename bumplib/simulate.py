"""Exact simulation of ``M q̈ + C q̇ + K q = B_r r(t) + B_rdot ṙ(t)`` for piecewise-linear r.

Why it is exact (DESIGN.md): with the state ``x = [q, v]``, ``v = q̇ − M⁻¹ B_rdot r``, the
road velocity disappears from the state equation,

    ẋ = A x + B r,   A = [[0, I], [−M⁻¹K, −M⁻¹C]],   B = [[M⁻¹B_rdot], [M⁻¹(B_r − C M⁻¹B_rdot)]],

so a road that is linear between knots is integrated exactly by the first-order-hold
matrix exponential, and x stays continuous across a step of r: the velocity jump
``Δq̇ = M⁻¹ B_rdot Δr`` (the damper impulse) comes out of the output equation exactly,
with no spike.  Knots between grid points are handled by exact sub-steps.
"""
from __future__ import annotations

import math
import warnings
from functools import lru_cache

import numpy as np
import pandas as pd
import scipy.linalg as sla

from .numeric import LinearModel, NonlinearModel


class WheelLiftWarning(UserWarning):
    """A tyre force became tensile: the wheel would leave the road (linear model invalid)."""


def state_space(model: LinearModel):
    """``A, B`` of the continuous state equation and ``E = M⁻¹B_rdot`` (see module doc)."""
    n = len(model.coordinates)
    E = sla.cho_solve(model._chol, model.B_rdot)
    A = model.state_matrix()
    B = np.vstack([E, sla.cho_solve(model._chol, model.B_r - model.C @ E)])
    return A, B, E


def foh_matrices(A, B, h):
    """``Φ, Γ1, Γ2`` with ``x(t+h) = Φ x + Γ1 r0 + Γ2 (r1 − r0)`` for r linear over h."""
    ns, m = B.shape
    Z = np.zeros((ns + 2 * m, ns + 2 * m))
    Z[:ns, :ns] = A * h
    Z[:ns, ns:ns + m] = B * h
    Z[ns:ns + m, ns + m:] = np.eye(m)
    F = sla.expm(Z)
    return F[:ns, :ns], F[:ns, ns:ns + m], F[:ns, ns + m:]


class Discretisation:
    """FOH matrices of one model for one dt, with a cache for odd sub-step lengths."""

    def __init__(self, model: LinearModel, dt: float):
        self.model = model
        self.dt = dt
        self.A, self.B, self.E = state_space(model)
        self.Phi, self.G1, self.G2 = foh_matrices(self.A, self.B, dt)
        self._sub = {}

    def sub(self, h):
        key = round(h, 13)
        if key not in self._sub:
            self._sub[key] = foh_matrices(self.A, self.B, h)
        return self._sub[key]


def _as_knots(model, road) -> pd.DataFrame:
    if isinstance(road, pd.Series):
        road = road.to_frame(road.name if road.name in model.inputs else model.inputs[0])
    if not isinstance(road, pd.DataFrame):
        raise TypeError("road input must be a DataFrame of knots indexed by time (s) with "
                        f"one column per model input {model.inputs}; got {type(road).__name__}")
    missing = [c for c in model.inputs if c not in road.columns]
    unknown = [c for c in road.columns if c not in model.inputs]
    if missing or unknown:
        raise ValueError(f"road input columns do not match the model inputs {model.inputs}: "
                         f"missing {missing}, unknown {unknown}")
    t = np.asarray(road.index, float)
    if t.size == 0:
        raise ValueError("road input has no rows")
    if np.any(~np.isfinite(t)) or np.any(~np.isfinite(road.to_numpy(float))):
        raise ValueError("road input contains NaN or inf")
    if np.any(np.diff(t) < 0):
        raise ValueError("road input times must be non-decreasing (a repeated time is a step)")
    _, counts = np.unique(t, return_counts=True)
    if counts.max() > 2:
        raise ValueError("a time appears more than twice in the road input; a step is "
                         "written as exactly two rows (value before, value after)")
    return road[model.inputs]


class Knots:
    """Piecewise-linear road with steps: one-sided values and slopes at any time."""

    def __init__(self, times, values):
        self.t = np.asarray(times, float)
        self.v = np.asarray(values, float).reshape(self.t.size, -1)

    def _interp(self, tq, i0):
        # i0: index of the knot starting the segment holding tq
        t, v = self.t, self.v
        i0 = np.clip(i0, 0, t.size - 1)
        i1 = np.clip(i0 + 1, 0, t.size - 1)
        span = t[i1] - t[i0]
        with np.errstate(invalid="ignore", divide="ignore"):
            w = np.where(span > 0, (tq - t[i0]) / np.where(span > 0, span, 1.0), 0.0)
        w = np.clip(w, 0.0, 1.0)[:, None]
        val = v[i0] * (1 - w) + v[i1] * w
        slope = np.where((span > 0)[:, None], (v[i1] - v[i0]) / np.where(span > 0, span, 1.0)[:, None], 0.0)
        before = tq < t[0]
        after = tq > t[-1]
        val[before] = v[0]
        val[after] = v[-1]
        slope[before | after] = 0.0
        return val, slope

    def right(self, tq):
        """Value and slope just after tq."""
        tq = np.asarray(tq, float)
        i0 = np.searchsorted(self.t, tq, side="right") - 1
        val, slope = self._interp(tq, i0)
        at_end = tq >= self.t[-1]
        slope[at_end] = 0.0
        return val, slope

    def left(self, tq):
        """Value and slope just before tq."""
        tq = np.asarray(tq, float)
        i0 = np.searchsorted(self.t, tq, side="left") - 1
        val, slope = self._interp(tq, i0)
        val[tq <= self.t[0]] = self.v[0]
        return val, slope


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


def recursion(Phi, u, x0):
    """Reference loop ``x_{k+1} = Φ x_k + u_k`` (all states; shape (N+1, 2n))."""
    x = np.empty((u.shape[0] + 1, Phi.shape[0]))
    x[0] = x0
    for k in range(u.shape[0]):
        x[k + 1] = Phi @ x[k] + u[k]
    return x


def _grid(t_end, dt):
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError(f"dt must be a positive time step in s, got {dt!r}")
    if not (t_end > 0 and math.isfinite(t_end)):
        raise ValueError(f"t_end must be a positive duration in s, got {t_end!r}")
    n = int(round(t_end / dt))
    if abs(n * dt - t_end) > 1e-9 * max(1.0, t_end):
        raise ValueError(f"t_end = {t_end} s is not a whole number of steps dt = {dt} s")
    return n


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
    outputs : list of str, optional
        Columns to keep (default: every coordinate, its rate and acceleration, the inputs
        and all named outputs).

    Returns
    -------
    DataFrame indexed by t (s): ``<q>``, ``<q>_dot``, ``<q>_ddot`` for every coordinate,
    the road inputs, and named outputs.  One-sided values at a step are the values just
    after it.  A :class:`WheelLiftWarning` names the wheel and time when a tyre force would
    become tensile.
    """
    n_steps = _grid(t_end, dt)
    knots_df = _as_knots(model, road)
    knots = Knots(knots_df.index.to_numpy(float), knots_df.to_numpy(float))
    if isinstance(model, NonlinearModel):
        return _simulate_nonlinear(model, knots, n_steps, dt, x0, **nonlinear_options)
    if nonlinear_options:
        raise TypeError(f"unexpected options for a linear model: {sorted(nonlinear_options)}")
    disc = _discretisation(model, dt)
    n = len(model.coordinates)
    xs0 = np.zeros(2 * n) if x0 is None else np.asarray(x0, float).reshape(2 * n)
    tk = np.arange(n_steps + 1) * dt
    r0, _ = knots.right(tk[:1])
    xs0 = xs0.copy()
    xs0[n:] -= disc.E @ r0[0]  # state uses v = q̇ − E r
    u = forcing_terms(disc, knots, n_steps)
    X = recursion(disc.Phi, u, xs0)
    return _assemble(model, disc, knots, tk, X, outputs, check_tyres)


_DISC_CACHE: dict = {}


def _discretisation(model, dt) -> Discretisation:
    key = (id(model), float(dt))
    hit = _DISC_CACHE.get(key)
    if hit is None or hit.model is not model:
        if len(_DISC_CACHE) > 64:
            _DISC_CACHE.clear()
        hit = _DISC_CACHE[key] = Discretisation(model, dt)
    return hit


def _assemble(model, disc, knots, tk, X, outputs, check_tyres):
    n = len(model.coordinates)
    r, rdot_right = knots.right(tk)
    r_left, rdot_left = knots.left(tk)
    # q̈ needs ṙ at the grid point: the mean of the two one-sided slopes (second-order for
    # a sampled smooth road; at a kink it is the mean of both limits), except at a step,
    # where everything is reported just after it.  The end points use their only side.
    rdot = 0.5 * (rdot_left + rdot_right)
    at_step = np.any(r_left != r, axis=1)
    rdot[at_step] = rdot_right[at_step]
    rdot[0], rdot[-1] = rdot_right[0], rdot_left[-1]
    q = X[:, :n]
    qd = X[:, n:] + r @ disc.E.T
    Minv = lambda Y: sla.cho_solve(model._chol, Y.T).T  # noqa: E731
    qdd = Minv(r @ model.B_r.T + rdot @ model.B_rdot.T - qd @ model.C.T - q @ model.K.T)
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
    if check_tyres and model.gravity is not None:
        for wheel, oname in model.tyre_forces.items():
            total = model.outputs[oname].static + cols[oname]
            if total.min() < 0:
                i = int(np.argmax(total < 0))
                warnings.warn(
                    f"{model.name}: tyre force at {wheel} becomes tensile at t = {tk[i]:.3f} s "
                    f"(minimum total {total.min():.0f} N, static {model.outputs[oname].static:.0f}"
                    " N): the wheel leaves the road and the linear result is not physical "
                    "there", WheelLiftWarning, stacklevel=3)
    if outputs is not None:
        unknown = [c for c in outputs if c not in cols]
        if unknown:
            raise KeyError(f"unknown output(s) {unknown}; available: {list(cols)}")
        cols = {c: cols[c] for c in outputs}
    return pd.DataFrame(cols, index=pd.Index(tk, name="t"))


def _simulate_nonlinear(model: NonlinearModel, knots: Knots, n_steps, dt, x0,
                        method="DOP853", rtol=1e-9, atol=1e-12):
    """solve_ivp restarted at every knot (ṙ changes there); road steps as damper impulses."""
    from scipy.integrate import solve_ivp

    n = len(model.coordinates)
    tk = np.arange(n_steps + 1) * dt
    t_end = tk[-1]
    x = np.zeros(2 * n) if x0 is None else np.asarray(x0, float).reshape(2 * n).copy()
    edges = np.unique(np.concatenate([[0.0], knots.t[(knots.t > 0) & (knots.t < t_end)],
                                      [t_end]]))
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
    r, rdot = knots.right(tk)
    acc = np.array([model.rhs(tt, xx, rr, rd)[n:] for tt, xx, rr, rd in zip(tk, X, r, rdot)])
    cols = {}
    for i, name in enumerate(model.coordinates):
        cols[name] = X[:, i]
        cols[name + "_dot"] = X[:, n + i]
        cols[name + "_ddot"] = acc[:, i]
    for j, name in enumerate(model.inputs):
        cols[name] = r[:, j]
    return pd.DataFrame(cols, index=pd.Index(tk, name="t"))
