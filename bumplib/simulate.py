"""Exact simulation of ``M q̈ + C q̇ + K q = B_r r(t) + B_rdot ṙ(t)`` for piecewise-linear r.

Why it is exact (DESIGN.md): with the state ``x = [q, v]``, ``v = q̇ − M⁻¹ B_rdot r``, the
road velocity disappears from the state equation,

    ẋ = A x + B r,   A = [[0, I], [−M⁻¹K, −M⁻¹C]],   B = [[M⁻¹B_rdot], [M⁻¹(B_r − C M⁻¹B_rdot)]],

so a road that is linear between knots is integrated exactly by the first-order-hold
matrix exponential, and x stays continuous across a step of r: the velocity jump
``Δq̇ = M⁻¹ B_rdot Δr`` (the damper impulse) comes out of the output equation exactly,
with no spike.  Knots between grid points are handled by exact sub-steps.

Speed (issue 5; ``benchmarks/simulate.py`` measures it): :func:`simulate` evaluates the same
recursion L steps per matrix product (``scan_outputs``; see the "Fast path" section below),
computes only the columns asked for, and folds the sub-steps into sparse exact corrections
(``GridRoad.events``).  :func:`simulate_reference` keeps the plain one-step-at-a-time loop
(``forcing_terms`` + ``recursion_reference`` + ``_assemble``) that tests compare with.
"""
from __future__ import annotations

import math
import threading
import warnings

import numpy as np
import pandas as pd
import scipy.linalg as sla

from .liftoff import lift_event
from .numeric import LinearModel, NonlinearModel


class WheelLiftWarning(UserWarning):
    """A tyre force became tensile: the wheel would leave the road (linear model invalid)."""


def state_space(model: LinearModel):
    """``A, B`` of the continuous state equation and ``E = M⁻¹B_rdot`` (see module doc)."""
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
    same = t[1:] == t[:-1]
    if np.any(same[1:] & same[:-1]):
        raise ValueError("a time appears more than twice in the road input; a step is "
                         "written as exactly two rows (value before, value after)")
    if list(road.columns) == list(model.inputs):
        return road
    return road[model.inputs]


def snap_to_grid(t, dt):
    """Knot times within min(1e-9 s, 1e-6 dt) of a grid time k dt are put exactly on it.

    (``wheel_inputs`` does the same.)  Without it a step at 0.0031 s with dt = 1e-4 s
    (grid time 31 * 1e-4 = 0.0031000000000000003 s) would fall a rounding error before
    the grid time and be smeared over the previous step instead of acting as an impulse.
    """
    k = np.rint(t / dt)
    on = np.abs(t - k * dt) <= min(1e-9, 1e-6 * dt)
    if not on.any():
        return t
    t = t.copy()
    t[on] = k[on] * dt
    return t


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
        safe_span = np.where(span > 0, span, 1.0)[:, None]
        slope = np.where((span > 0)[:, None], (v[i1] - v[i0]) / safe_span, 0.0)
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
        slope[tq <= self.t[0]] = 0.0      # nothing before the first knot: flat
        return val, slope

    def on_grid(self, tk):
        """Road and road rate reported at output times tk (the first and last are the ends).

        The value is the one just after tk.  The rate is the mean of the two one-sided
        slopes (second-order for a sampled smooth road; at a kink the mean of both limits),
        except at a step, where everything is reported just after it; the end points use
        their only side.  Outputs that contain ṙ (q̈, damper and tyre forces) use this.
        """
        r, rdot_right = self.right(tk)
        r_left, rdot_left = self.left(tk)
        rdot = 0.5 * (rdot_left + rdot_right)
        at_step = np.any(r_left != r, axis=1)
        rdot[at_step] = rdot_right[at_step]
        rdot[0], rdot[-1] = rdot_right[0], rdot_left[-1]
        return r, rdot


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


def _grid(t_end, dt):
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError(f"dt must be a positive time step in s, got {dt!r}")
    if not (t_end > 0 and math.isfinite(t_end)):
        raise ValueError(f"t_end must be a positive duration in s, got {t_end!r}")
    n = int(round(t_end / dt))
    if abs(n * dt - t_end) > 1e-9 * max(1.0, t_end):
        raise ValueError(f"t_end = {t_end} s is not a whole number of steps dt = {dt} s")
    return n


class TimeStepWarning(UserWarning):
    """The time step is too long for the model's fastest mode: its peaks are sampled too
    coarsely (or aliased) in the result."""


#: samples per period of the fastest mode below which simulate and sweep warn
SAMPLES_PER_PERIOD = 10


def output_names(outputs, what: str = "outputs"):
    """``outputs`` as a list of column names: one name (a str) is a list of one; None stays
    None.  Anything else must be an iterable of str."""
    if outputs is None or isinstance(outputs, str):
        return outputs if outputs is None else [outputs]
    try:
        names = list(outputs)
    except TypeError:
        raise TypeError(f"{what} must be a column name or a list of them, got "
                        f"{type(outputs).__name__}") from None
    bad = [o for o in names if not isinstance(o, str)]
    if bad:
        raise TypeError(f"{what} must be column names (str); got {bad!r}")
    return names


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
    n_steps = _grid(t_end, dt)
    knots_df = _as_knots(model, road)
    knots = Knots(snap_to_grid(knots_df.index.to_numpy(float), dt), knots_df.to_numpy(float))
    outputs = output_names(outputs)
    xs0 = initial_state(model, x0)
    if isinstance(model, NonlinearModel):
        return _simulate_nonlinear(model, knots, n_steps, dt, xs0, **nonlinear_options)
    if nonlinear_options:
        raise TypeError(f"unexpected options for a linear model: {sorted(nonlinear_options)}")
    check_time_step(model, dt)
    disc = _discretisation(model, dt)
    tk = np.arange(n_steps + 1) * dt
    with blas_threads(1):      # small products: OpenBLAS threads only add overhead
        return _fast_result(model, disc, knots, n_steps, tk, xs0, outputs, check_tyres)


def simulate_reference(model: LinearModel, road, t_end: float, dt: float = 1e-3, x0=None,
                       outputs=None, check_tyres: bool = True) -> pd.DataFrame:
    """:func:`simulate` for a linear model by the plain reference loop (one step at a time).

    Slow (about 1 µs of Python per step) but transparent; tests compare every fast path
    with it.
    """
    n_steps = _grid(t_end, dt)
    knots_df = _as_knots(model, road)
    knots = Knots(snap_to_grid(knots_df.index.to_numpy(float), dt), knots_df.to_numpy(float))
    outputs = output_names(outputs)
    xs0 = initial_state(model, x0)
    check_time_step(model, dt)
    disc = _discretisation(model, dt)
    n = len(model.coordinates)
    tk = np.arange(n_steps + 1) * dt
    r0, _ = knots.right(tk[:1])
    xs0[n:] -= disc.E @ r0[0]
    u = forcing_terms(disc, knots, n_steps)
    X = recursion_reference(disc.Phi, u, xs0)
    return _assemble(model, disc, knots, tk, X, outputs, check_tyres)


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
        Y = scan_outputs(_plan(model, disc.dt, need), road, z0[None])[0]
    else:   # many columns: the states, then every column in one product
        X = scan_outputs(_plan(model, disc.dt, None), road, z0[None])[0]
        Cy, Dy, Dd = output_rows(model, need, disc.E)
        Y = X @ Cy.T + road.s[0] @ Dy.T + road.rdot()[0] @ Dd.T
    lifts = [_check_tyre(model, wheel, oname, Y[:, need.index(oname)], tk)
             for wheel, oname in tyres.items()]
    res = pd.DataFrame(Y[:, :len(cols)], index=pd.Index(tk, name="t"), columns=cols)
    res.attrs["wheel_lift"] = [ev for ev in lifts if ev]
    return res


def _check_tyre(model, wheel, oname, force, tk, stacklevel=4):
    """Warn when the total tyre force (static + dynamic) becomes tensile; return the event.

    The event (also kept in the result's ``attrs["wheel_lift"]``, so a notebook can show it
    as a table) is ``{"wheel", "t_first_s", "min_total_force_N", "static_force_N"}``, or
    None when the tyre stays loaded.
    """
    ev = lift_event(model, wheel, force, tk)
    if ev is not None:
        warnings.warn(
            f"{model.name}: tyre force at {wheel} becomes tensile at "
            f"t = {ev['t_first_s']:.3f} s (minimum total {ev['min_total_force_N']:.0f} N, "
            f"static {ev['static_force_N']:.0f}"
            " N): the wheel leaves the road and the linear result is not physical "
            "there", WheelLiftWarning, stacklevel=stacklevel)
    return ev


def _discretisation(model, dt) -> Discretisation:
    """The model's FOH matrices for dt, cached on the (immutable) model itself."""
    return model.cached(("discretisation", float(dt)), lambda: Discretisation(model, dt))


def _assemble(model, disc, knots, tk, X, outputs, check_tyres):
    n = len(model.coordinates)
    r, rdot = knots.on_grid(tk)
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
    lifts = []
    if check_tyres and model.gravity is not None:
        lifts = [_check_tyre(model, wheel, oname, cols[oname], tk, stacklevel=5)
                 for wheel, oname in model.tyre_forces.items()]
    if outputs is not None:
        unknown = [c for c in outputs if c not in cols]
        if unknown:
            raise KeyError(f"unknown output(s) {unknown}; available: {list(cols)}")
        cols = {c: cols[c] for c in outputs}
    res = pd.DataFrame(cols, index=pd.Index(tk, name="t"))
    res.attrs["wheel_lift"] = [ev for ev in lifts if ev]
    return res


# --------------------------------------------------------------------------------------------
# Fast path: the same exact first-order-hold recursion, evaluated L steps at a time.
#
# With s_k the road just after t_k (right limit), a road linear over [t_k, t_k+1] gives
# u_k = G1 s_k + G2 (s_k+1 − s_k).  The shifted state z_k = x_k − G2 s_k then obeys a
# recursion with ONE road sample per step,
#
#     z_k+1 = Φ z_k + Ĝ s_k + δ_k,     Ĝ = Φ G2 + G1 − G2,
#
# where δ_k is non-zero only in the few intervals holding a knot strictly inside them or a
# step at their end (exact corrections from the kinks and jumps, see `event_forcing`).
# Every column (coordinates, rates, accelerations, inputs, named outputs) is
# y_k = C_y x_k + D_y s_k + D_ẏ ṙ_k.  Over a block of L steps, y is one matrix product of
# the block's L road samples with a fixed block-Toeplitz matrix (the impulse response
# C_y Φ^j Ĝ), plus the free response C_y Φ^j z_bL of the carried state; the carries obey
# z_(b+1)L = Φ^L z_bL + w_b, a scan of N/L steps (itself blocked when long).  Python then
# runs O(N/L) small steps instead of O(N), and a batch of roads or models shares every
# matrix product.

def recursion_reference(Phi, u, x0):
    """Reference loop ``x_{k+1} = Φ x_k + u_k`` (all states; shape (N+1, 2n))."""
    x = np.empty((u.shape[0] + 1, Phi.shape[0]))
    x[0] = x0
    for k in range(u.shape[0]):
        x[k + 1] = Phi @ x[k] + u[k]
    return x


def _powers(F, count):
    """``F^0 … F^(count−1)`` stacked on axis −3: F (…, n, n) -> (…, count, n, n)."""
    n = F.shape[-1]
    out = np.empty(F.shape[:-2] + (count, n, n))
    out[..., 0, :, :] = np.eye(n)
    for j in range(1, count):
        out[..., j, :, :] = out[..., j - 1, :, :] @ F
    return out


_SCAN_CACHE: dict = {}


def _scan_matrices(F, L):
    """Block matrices of ``linear_scan`` for F (cached while F is alive and unchanged)."""
    key = (id(F), F.shape, L)
    hit = _SCAN_CACHE.get(key)
    if hit is not None and hit[0] is F and np.array_equal(hit[1], F):
        return hit[2]
    n = F.shape[-1]
    Fp = _powers(F, L + 1)                                   # (…, L+1, n, n): F^0..F^L
    FpT = np.swapaxes(Fp, -1, -2)
    # carry inputs: c_{b+1} = F^L c_b + Σ_i F^(L−1−i) w_{bL+i}
    Wc = FpT[..., L - 1::-1, :, :].reshape(FpT.shape[:-3] + (L * n, n))
    # inside a block: x_{bL+j} = F^j c_b + Σ_{i<j} F^(j−1−i) w_{bL+i},  j = 1..L
    T = np.zeros(FpT.shape[:-3] + (L, n, L, n))
    for j in range(1, L + 1):
        for i in range(j):
            T[..., i, :, j - 1, :] = FpT[..., j - 1 - i, :, :]
    T = T.reshape(T.shape[:-4] + (L * n, L * n))
    P = np.moveaxis(FpT[..., 1:, :, :], -3, -2).reshape(FpT.shape[:-3] + (n, L * n))
    out = (np.ascontiguousarray(Fp[..., L, :, :]), Wc, T, P)
    if len(_SCAN_CACHE) > 32:
        _SCAN_CACHE.clear()
    _SCAN_CACHE[key] = (F, F.copy(), out)
    return out


def linear_scan(F, w, x0, block: int = 16, loop_below: int = 48):
    """All states of ``x_{k+1} = F x_k + w_k`` for a batch, blocked (exact up to rounding).

    Parameters
    ----------
    F : array (n, n), or (B, n, n) for one transition matrix per batch member
    w : array (B, K, n) inputs;  x0 : array (B, n)

    Returns array (B, K+1, n).  Short scans run a plain loop over k (one matrix product
    per step for the whole batch); long ones do ``block`` steps per matrix product with the
    powers of F and recurse on the block carries.
    """
    B, K, n = w.shape
    shared = F.ndim == 2
    if K <= loop_below:
        x = np.empty((B, K + 1, n))
        x[:, 0] = x0
        Ft = np.swapaxes(F, -1, -2)
        for k in range(K):
            if shared:
                x[:, k + 1] = x[:, k] @ Ft + w[:, k]
            else:
                x[:, k + 1] = (x[:, k, None, :] @ Ft)[:, 0] + w[:, k]
        return x
    L = block
    nb = -(-K // L)
    wp = np.zeros((B, nb * L, n))
    wp[:, :K] = w
    FL, Wc, T, P = _scan_matrices(F, L)
    wb = wp.reshape(B, nb, L * n)
    c = linear_scan(FL, wb @ Wc, x0, block, loop_below)       # (B, nb+1, n)
    xs = wb @ T + c[:, :nb] @ P
    out = np.empty((B, K + 1, n))
    out[:, 0] = x0
    out[:, 1:] = xs.reshape(B, nb * L, n)[:, :K]
    return out


def recursion(Phi, u, x0):
    """``x_{k+1} = Φ x_k + u_k`` for k = 0..N−1 (all states; shape (N+1, 2n)), blocked.

    Same result as :func:`recursion_reference` (the plain loop) up to rounding.
    """
    u = np.asarray(u, float)
    return linear_scan(np.asarray(Phi, float), u[None], np.asarray(x0, float)[None])[0]


# -- columns as rows on (x, s, ṙ) -------------------------------------------------------------
def column_names(model) -> list:
    """Every column :func:`simulate` can return, in its default order."""
    cols = []
    for name in model.coordinates:
        cols += [name, name + "_dot", name + "_ddot"]
    return cols + list(model.inputs) + list(model.outputs)


def output_rows(model, columns, E=None):
    """``C_y (p, 2n), D_y (p, m), D_ẏ (p, m)`` with ``y = C_y x + D_y r + D_ẏ ṙ`` per column.

    ``x = [q, q̇ − E r]`` is the simulator's state (module doc); unknown names raise KeyError.
    """
    n, m = len(model.coordinates), len(model.inputs)
    if E is None:
        E = sla.cho_solve(model._chol, model.B_rdot)
    Minv = lambda Y: sla.cho_solve(model._chol, Y)  # noqa: E731
    In, Im = np.eye(n), np.eye(m)
    Zn, Znm = np.zeros((n, n)), np.zeros((n, m))
    groups = {  # group -> (rows on x, rows on r, rows on ṙ)
        "q": (np.hstack([In, Zn]), Znm, Znm),
        "q_dot": (np.hstack([Zn, In]), E, Znm),
        "q_ddot": (np.hstack([-Minv(model.K), -Minv(model.C)]),
                   Minv(model.B_r - model.C @ E), Minv(model.B_rdot)),
        "r": (np.zeros((m, 2 * n)), Im, np.zeros((m, m))),
        "r_dot": (np.zeros((m, 2 * n)), np.zeros((m, m)), Im),
    }
    p = len(columns)
    Cy, Dy, Dd = np.zeros((p, 2 * n)), np.zeros((p, m)), np.zeros((p, m))
    suffix = {"": "q", "_dot": "q_dot", "_ddot": "q_ddot"}
    for c, col in enumerate(columns):
        rows = None
        for sfx, g in sorted(suffix.items(), key=lambda kv: -len(kv[0])):
            base = col[:len(col) - len(sfx)] if sfx else col
            if (not sfx or col.endswith(sfx)) and base in model.coordinates:
                i = model.coordinates.index(base)
                rows = tuple(a[i] for a in groups[g])
                break
        if rows is None and col in model.inputs:
            j = model.inputs.index(col)
            rows = tuple(a[j] for a in groups["r"])
        if rows is None and col in model.outputs:
            out = model.outputs[col]
            rows = tuple(sum(groups[g][k].T @ row for g, row in out.rows.items())
                         for k in range(3))
        if rows is None:
            raise KeyError(f"unknown output {col!r}; available: {column_names(model)}")
        Cy[c], Dy[c], Dd[c] = rows
    return Cy, Dy, Dd


# -- roads on the grid ------------------------------------------------------------------------
class BlockRows:
    """Road samples kept only in the blocks of L grid times where an input is non-zero.

    Row r holds the samples s at t_k, k = block[r]·L … block[r]·L + L − 1, of input
    ``input[r]`` of road ``road[r]`` (zero past t_N).  Rows are sorted by
    (input, road, block), one row per key; ``bounds[j]:bounds[j+1]`` are input j's rows.
    Batched roads over bumps are mostly flat, so this is what the blocked scan consumes.
    """

    def __init__(self, L, B, m, nb, road, input, block, X):
        self.L, self.B, self.m, self.nb = int(L), int(B), int(m), int(nb)
        self.road, self.input, self.block = (np.asarray(a, np.intp) for a in (road, input, block))
        self.X = np.asarray(X, float).reshape(-1, self.L)
        self.key = (self.input * B + self.road) * nb + self.block
        if self.key.size > 1 and np.any(self.key[1:] <= self.key[:-1]):
            raise ValueError("BlockRows must be sorted by (input, road, block), one row each")
        self.bounds = np.searchsorted(self.input, np.arange(m + 1))

    @classmethod
    def merge(cls, L, B, m, nb, parts):
        """Rows from pieces (road, input, block, X) in any order; repeated keys are summed."""
        if not parts:
            return cls(L, B, m, nb, [], [], [], np.zeros((0, L)))
        if len(parts) == 1:
            road, inp, blk, X = parts[0]
        else:
            road, inp, blk = (np.concatenate([p_[i] for p_ in parts]) for i in range(3))
            X = np.concatenate([p_[3] for p_ in parts])
        key = (inp * B + road) * nb + blk
        step = np.diff(key)
        if np.any(step < 0):            # not built in order (overlapping components)
            order = np.argsort(key, kind="stable")
            key, X = key[order], X[order]
            step = np.diff(key)
        first = np.r_[True, step != 0]
        if not first.all():             # bumps sharing a block: add their rows
            X = np.add.reduceat(X, np.flatnonzero(first), axis=0)
            key = key[first]
        blk, rest = key % nb, key // nb
        return cls(L, B, m, nb, rest % B, rest // B, blk, X)

    def values(self, b, k, j):
        """s of road b, input j at grid index k (arrays of equal length)."""
        b, k, j = np.broadcast_arrays(*(np.asarray(a, np.intp) for a in (b, k, j)))
        out = np.zeros(b.shape)
        if self.key.size == 0 or b.size == 0:
            return out
        q = (j * self.B + b) * self.nb + k // self.L
        pos = np.clip(np.searchsorted(self.key, q), 0, self.key.size - 1)
        hit = self.key[pos] == q
        out[hit] = self.X[pos[hit], k[hit] % self.L]
        return out

    def dense(self, shape):
        """(B, N+1, m) samples."""
        B, N1, m = shape
        s_w = np.zeros((B, m, self.nb, self.L))
        s_w[self.road, self.input, self.block] = self.X
        return s_w.reshape(B, m, self.nb * self.L)[:, :, :N1].transpose(0, 2, 1)


class GridRoad:
    """Piecewise-linear road(s) on the time grid: samples plus sparse kink/jump events.

    Attributes
    ----------
    s : array (B, N+1, m)  road just after each grid time t_k = k dt (m); for a road given
        as ``rows`` (:class:`BlockRows`, only the blocks near bumps) built on first use
    shape : (B, N+1, m)
    rdot_end : array (B, m)  road slope just before t_N (m/s)
    events : dict of arrays, one entry per event: ``road`` (batch index), ``k`` (the grid
        interval [t_k, t_k+1] holding it), ``input`` (column), ``h`` = t_k+1 − τ (s, in
        [0, dt): time from the event to the end of its interval), ``dslope`` (m/s, slope
        after − before) and ``djump`` (m, value after − before).  A step at a grid time
        t_k+1 is an event of interval k with h = 0; kinks on the grid need no event.
    """

    def __init__(self, s, dt, rdot_end=None, events=None, rows=None, shape=None):
        if s is None:                       # samples given as block rows (see BlockRows)
            if rows is None or shape is None:
                raise ValueError("GridRoad needs samples s or block rows with their shape")
            self._s = None
            B, N1, m = self.shape = tuple(int(v) for v in shape)
        else:
            self._s = np.asarray(s, float)
            if self._s.ndim == 2:
                self._s = self._s[None]
            B, N1, m = self.shape = self._s.shape
        self.rows = rows
        self.dt = float(dt)
        self.rdot_end = np.zeros((B, m)) if rdot_end is None else \
            np.asarray(rdot_end, float).reshape(B, m)
        keys = ("road", "k", "input", "h", "dslope", "djump")
        ev = events or {}
        self.events = {key: np.asarray(ev.get(key, ()), int if key in keys[:3] else float)
                       for key in keys}

    @property
    def s(self):
        """(B, N+1, m) road samples (built from the block rows on first use)."""
        if self._s is None:
            self._s = self.rows.dense(self.shape)
        return self._s

    @property
    def s0(self):
        """(B, m) road just after t_0."""
        if self._s is None:
            B, _, m = self.shape
            return self.rows.values(np.repeat(np.arange(B), m), np.zeros(B * m, int),
                                    np.tile(np.arange(m), B)).reshape(B, m)
        return self._s[:, 0]

    @property
    def n_steps(self):
        return self.shape[1] - 1

    def _interval_sums(self, road, k):
        """Per queried interval (road, k): Σ −(dslope h + djump)/dt and Σ dslope, (Q, m)."""
        ev, (_, N1, m) = self.events, self.shape
        Q = len(road)
        cR, D = np.zeros((Q, m)), np.zeros((Q, m))
        if ev["k"].size == 0 or Q == 0:
            return cR, D
        N = N1 - 1
        ekey = ev["road"] * N + ev["k"]
        uk, inv = np.unique(ekey, return_inverse=True)
        cr_e = -(ev["dslope"] * ev["h"] + ev["djump"]) / self.dt
        sum_cR, sum_D = np.zeros((uk.size, m)), np.zeros((uk.size, m))
        np.add.at(sum_cR, (inv, ev["input"]), cr_e)
        np.add.at(sum_D, (inv, ev["input"]), ev["dslope"])
        qkey = np.asarray(road) * N + np.asarray(k)
        pos = np.clip(np.searchsorted(uk, qkey), 0, uk.size - 1)
        hit = (uk[pos] == qkey) & (np.asarray(k) >= 0) & (np.asarray(k) < N)
        cR[hit], D[hit] = sum_cR[pos[hit]], sum_D[pos[hit]]
        return cR, D

    def step_rows(self):
        """(road, k) of grid times 1..N−1 where some input steps (ṙ is the right slope)."""
        ev, N = self.events, self.n_steps
        at = (ev["h"] == 0) & (ev["djump"] != 0) & (ev["k"] + 1 < N)
        key = np.unique(ev["road"][at] * (N + 1) + ev["k"][at] + 1)
        return key // (N + 1), key % (N + 1)

    def rdot_terms(self):
        """ṙ at the grid as ½(s_k+1 − s_k−1)/dt plus sparse terms (road, k, input, value).

        ṙ at a grid time is the mean of the slopes just before and after it (second order
        for a sampled smooth road, the mean of both limits at a kink), the slope just after
        at a step (any input), the slope after at t_0 and before at t_N (as in
        ``_assemble``); the central difference uses s_−1 = s_0 and s_N+1 = s_N.
        """
        ev, dt = self.events, self.dt
        B, N1, m = self.shape
        N = N1 - 1
        at = self._samples
        allb = np.arange(B)
        if ev["k"].size == 0 and N >= 1:     # no events: only the end rows differ
            ar = np.arange(m)
            zero, last = np.zeros(B, int), np.full(B, N)
            v0 = 0.5 * (at(allb, zero + 1) - at(allb, zero)) / dt
            vN = self.rdot_end - 0.5 * (at(allb, last) - at(allb, last - 1)) / dt
            return (np.repeat(np.arange(B), 2 * m), np.tile(np.r_[np.zeros(m, int),
                                                                  np.full(m, N)], B),
                    np.tile(np.r_[ar, ar], B), np.concatenate([v0, vN], axis=1).reshape(-1))
        cr_e = -(ev["dslope"] * ev["h"] + ev["djump"]) / dt
        # events of interval k: ½ cR into row k, ½ (cR + dslope) into row k + 1
        rb = [ev["road"], ev["road"]]
        rk = [ev["k"], ev["k"] + 1]
        rj = [ev["input"], ev["input"]]
        rv = [0.5 * cr_e, 0.5 * (cr_e + ev["dslope"])]
        g = lambda b, k: (at(b, k + 1) - at(b, k)) / dt  # noqa: E731  (B', m)
        # row 0: the slope after t_0
        cR0, _ = self._interval_sums(allb, np.zeros(B, int))
        fixes = [(allb, np.zeros(B, int), 0.5 * g(allb, 0) + 0.5 * cR0)] if N else []
        # row N: the slope before t_N
        if N:
            cRl, Dl = self._interval_sums(allb, np.full(B, N - 1))
            fixes.append((allb, np.full(B, N), self.rdot_end -
                          0.5 * (g(allb, N - 1) + cRl + Dl)))
        sb, sk = self.step_rows()
        if sb.size:
            cRk, _ = self._interval_sums(sb, sk)
            cRp, Dp = self._interval_sums(sb, sk - 1)
            fixes.append((sb, sk, 0.5 * (g(sb, sk) + cRk) - 0.5 * (g(sb, sk - 1) + cRp + Dp)))
        for b, k, val in fixes:
            rb.append(np.repeat(b, m))
            rk.append(np.repeat(k, m))
            rj.append(np.tile(np.arange(m), len(b)))
            rv.append(val.reshape(-1))
        return tuple(np.concatenate(a) for a in (rb, rk, rj, rv))

    def _samples(self, b, k):
        """s of roads b at grid indices k, all inputs: (len, m)."""
        b, k = np.broadcast_arrays(np.asarray(b, np.intp), np.asarray(k, np.intp))
        if self._s is not None:
            return self._s[b, k]
        m = self.shape[2]
        return np.stack([self.rows.values(b, k, np.full(b.shape, j)) for j in range(m)],
                        axis=-1)

    def rdot(self):
        """Road slope at every grid time (B, N+1, m), the convention of :meth:`rdot_terms`."""
        s, dt = self.s, self.dt
        rd = np.zeros_like(s)
        if s.shape[1] > 2:
            rd[:, 1:-1] = 0.5 * (s[:, 2:] - s[:, :-2]) / dt
        if s.shape[1] > 1:
            rd[:, 0] = 0.5 * (s[:, 1] - s[:, 0]) / dt
            rd[:, -1] = 0.5 * (s[:, -1] - s[:, -2]) / dt
        b, k, j, v = self.rdot_terms()
        np.add.at(rd, (b, k, j), v)
        return rd


def _left_slope(kt, kv, tq):
    """Slope just before the time tq (as ``Knots.left(tq)[1]``), shape (m,)."""
    i = int(np.searchsorted(kt, tq, side="left")) - 1
    if i < 0 or i + 1 >= kt.size:
        return np.zeros(kv.shape[1])
    span = kt[i + 1] - kt[i]
    return (kv[i + 1] - kv[i]) / span if span > 0 else np.zeros(kv.shape[1])


def _right_values(kt, kv, tq):
    """Knot interpolation just after each tq (as ``Knots.right``), in few array passes."""
    K = kt.size
    if K == 1:
        return np.repeat(kv, tq.size, axis=0)
    if K == tq.size and kt[-1] == tq[-1] and np.array_equal(kt, tq):
        return kv                        # the knots are the grid
    if K >= tq.size and tq.size > 1:     # knots on every grid time (wheel_inputs does that)
        dt = tq[1] - tq[0]
        kk = np.rint(kt / dt)
        last = np.r_[kt[1:] != kt[:-1], True]           # the right value of a step pair
        on = (kk * dt == kt) & (kk >= 0) & (kk < tq.size) & last
        if np.count_nonzero(on) == tq.size and np.array_equal(kk[on] * dt, tq):
            return kv[on]
    if np.all(kt[1:] > kt[:-1]):         # no steps: np.interp is the same (held outside)
        return np.column_stack([np.interp(tq, kt, kv[:, j]) for j in range(kv.shape[1])])
    i0 = np.clip(np.searchsorted(kt, tq, side="right") - 1, 0, K - 2)
    span = np.diff(kt)
    slope = np.zeros((K - 1, kv.shape[1]))
    ok = span > 0
    slope[ok] = np.diff(kv, axis=0)[ok] / span[ok, None]
    val = kv[i0] + (np.clip(tq, kt[0], kt[-1]) - kt[i0])[:, None] * slope[i0]
    val[tq >= kt[-1]] = kv[-1]
    return val


def grid_road(knots: "Knots", n_steps: int, dt: float) -> GridRoad:
    """The knots' road as grid samples plus kink/jump events (exact, same road)."""
    tk = np.arange(n_steps + 1) * dt
    kt, kv = knots.t, knots.v
    m = kv.shape[1]
    if kt.size == tk.size and kt.size > 1 and np.array_equal(kt, tk):
        # one knot per grid time (as wheel_inputs on a road of straight pieces): no events
        return GridRoad(kv, dt, (kv[-1] - kv[-2]) / (kt[-1] - kt[-2]))
    s = _right_values(kt, kv, tk)
    s_left = s
    pair = np.flatnonzero(kt[1:] == kt[:-1])          # steps: rows pair, pair + 1
    if pair.size:
        s_left = s.copy()
        g = np.searchsorted(tk, kt[pair])
        on = g < tk.size
        on[on] = tk[g[on]] == kt[pair[on]]
        s_left[g[on]] = kv[pair[on]]
    rdot_end = _left_slope(kt, kv, tk[-1])
    ev = {k: [] for k in ("road", "k", "input", "h", "dslope", "djump")}

    def add(k, j, h, dslope, djump):
        ev["road"].append(np.zeros(len(k), int))
        ev["k"].append(k)
        ev["input"].append(j)
        ev["h"].append(h)
        ev["dslope"].append(dslope)
        ev["djump"].append(djump)

    # steps on grid times t_1..t_N: interval k−1, h = 0
    kk = np.zeros(0, int)
    if s_left is not s:
        jump = s - s_left
        kk, jj = np.nonzero(jump[1:])
    if kk.size:
        add(kk, jj, np.zeros(kk.size), np.zeros(kk.size), jump[1:][kk, jj])
    # knots strictly inside an interval (same test as forcing_terms)
    k_idx = np.floor(kt / dt + 1e-9).astype(int)
    inner = (kt > k_idx * dt + 1e-12) & (kt < (k_idx + 1) * dt - 1e-12) & \
        (k_idx >= 0) & (k_idx < n_steps)
    if inner.any():
        span = np.diff(kt)
        seg = np.zeros((kt.size + 1, m))     # slope of segment i−1 .. i (0 outside)
        ok = span > 0
        seg[1:-1][ok] = np.diff(kv, axis=0)[ok] / span[ok, None]
        tau, first = np.unique(kt[inner], return_index=True)
        idx_first = np.flatnonzero(inner)[first]
        idx_last = np.searchsorted(kt, tau, side="right") - 1
        dslope = seg[idx_last + 1] - seg[idx_first]            # (n_tau, m)
        djump = kv[idx_last] - kv[idx_first]
        k_tau = k_idx[idx_first]
        h = (k_tau + 1) * dt - tau
        ti, jj = np.nonzero((dslope != 0) | (djump != 0))
        if ti.size:
            add(k_tau[ti], jj, h[ti], dslope[ti, jj], djump[ti, jj])
    events = {k: np.concatenate(v) for k, v in ev.items()} if ev["k"] else None
    return GridRoad(s, dt, rdot_end, events)


# -- the plan: every matrix the blocked evaluation needs, for one model (or a stack) -----------
class ScanPlan:
    """Matrices for evaluating chosen columns L steps at a time, for one or many models.

    Built from stacked (M_, …) discretisations so a sweep over parameter sets shares every
    matrix product.  ``columns`` are names as in :func:`column_names`.
    """

    def __init__(self, A, B, Phi, G1, G2, Cy, Dy, Dd, dt, block):
        A, B, Phi, G1, G2, Cy, Dy, Dd = (np.asarray(a, float) for a in
                                         (A, B, Phi, G1, G2, Cy, Dy, Dd))
        if Phi.ndim == 2:
            A, B, Phi, G1, G2, Cy, Dy, Dd = (a[None] for a in (A, B, Phi, G1, G2, Cy, Dy, Dd))
        Mb, ns, m = B.shape
        p = Cy.shape[1]
        L = int(block)
        self.dt, self.L, self.ns, self.m, self.p, self.Mb = float(dt), L, ns, m, p, Mb
        self.A, self.B, self.Phi, self.G1, self.G2 = A, B, Phi, G1, G2
        self.Cy, self.Dy, self.Dd = Cy, Dy, Dd
        self.Ghat = Phi @ G2 + G1 - G2
        Fp = _powers(Phi, L + 1)                                 # (Mb, L+1, ns, ns)
        self.Fp = Fp
        self.PhiL = np.ascontiguousarray(Fp[:, L])
        self.PhiL0 = np.ascontiguousarray(Fp[0, L])   # one object: linear_scan caches on it
        # (Φ^(L−1−i))ᵀ for i = 0..L−1: carries of state kicks
        self.FpT_rev0 = np.ascontiguousarray(np.swapaxes(Fp[0, L - 1::-1], -1, -2))
        CF = Cy[:, None] @ Fp[:, :L]                             # (Mb, L, p, ns): C Φ^j
        H = CF @ self.Ghat[:, None]                              # (Mb, L, p, m):  C Φ^j Ĝ
        # block Toeplitz by one gather: input i -> output j uses d = j − 1 − i (j > i)
        ii, jj = np.meshgrid(np.arange(L), np.arange(L), indexing="ij")
        d_idx = jj - 1 - ii
        lower = d_idx >= 0
        Hg = H[:, np.where(lower, d_idx, 0)]                     # (Mb, i, j, p, m)
        Hg[:, ~lower] = 0.0
        ar = np.arange(L)
        diag = np.swapaxes(Cy @ G2 + Dy, -1, -2)                 # (Mb, m, p)
        Hg[:, ar, ar] = np.swapaxes(diag, -1, -2)[:, None]       # (p, m) blocks
        # ṙ_k = (s_k+1 − s_k−1) / (2 dt) on the grid (GridRoad.rdot_terms adds the rest)
        half = np.swapaxes(Dd / (2 * dt), -1, -2)                # (Mb, m, p)
        Hg[:, ar[1:], ar[:-1]] += (Dd / (2 * dt))[:, None]       # input i -> output i − 1
        Hg[:, ar[:-1], ar[1:]] -= (Dd / (2 * dt))[:, None]       # input i -> output i + 1
        self.half_T = half
        # carry inputs: rows i = (Φ^(L−1−i) Ĝ)ᵀ
        W = Fp[:, L - 1::-1] @ self.Ghat[:, None]                # (Mb, L, ns, m)
        if Mb == 1:
            T = np.transpose(Hg, (0, 1, 4, 2, 3))                # (1, i, m, j, p)
            self.T_im = np.ascontiguousarray(T).reshape(1, L * m, L * p)   # rows (i, input)
            # per input wheel: rows = position i, columns = (output position j, p)
            self.Tw = np.ascontiguousarray(np.transpose(Hg, (0, 4, 1, 2, 3))).reshape(
                1, m, L, L * p)
            self.Wcw = np.ascontiguousarray(np.moveaxis(W, 3, 1))        # (1, m, L, ns)
            self.Wc_im = np.swapaxes(W, -1, -2).reshape(1, L * m, ns)
        else:    # one road, many models: per wheel, all models side by side in columns
            self.T_wide = np.ascontiguousarray(np.transpose(Hg, (4, 1, 0, 2, 3))).reshape(
                m, L, Mb * L * p)
            self.W_wide = np.ascontiguousarray(np.transpose(W, (3, 1, 0, 2))).reshape(
                m, L, Mb * ns)
        # free response of a carry: columns j = (C Φ^j)ᵀ
        self.P = np.moveaxis(np.swapaxes(CF, -1, -2), 1, 2).reshape(Mb, ns, L * p)
        # response inside a block to a state kick δ at position i: (C Φ^(j−1−i))ᵀ, j > i
        self._CFt = np.swapaxes(CF, -1, -2)                      # (Mb, L, ns, p)
        self._d_idx, self._Q = d_idx, None
        # Taylor terms A^j B for the event forcing (exact sub-interval integrals)
        self.taylor = self._taylor_terms(A, B, dt)

    @property
    def Q(self):
        """(Mb, L, ns, L p): outputs j > i of a state kick at block position i (lazy)."""
        if self._Q is None:
            d_idx = self._d_idx
            lower = d_idx >= 0
            Qg = self._CFt[:, np.where(lower, d_idx, 0)]             # (Mb, i, j, ns, p)
            Qg[:, ~lower] = 0.0
            self._Q = np.ascontiguousarray(np.transpose(Qg, (0, 1, 3, 2, 4))).reshape(
                self.Mb, self.L, self.ns, self.L * self.p)
        return self._Q

    @property
    def kick_rows(self):
        """(L, ns, ns + p L) for one model: a state kick δ at block position i, times row i,
        gives its carry (Φ^(L−1−i) δ)ᵀ and its outputs C_q Φ^(j−1−i) δ at the positions
        j > i of its block, columns (q, j) as in :attr:`rows_T` (lazy)."""
        if getattr(self, "_kick_rows", None) is None:
            L, p, ns = self.L, self.p, self.ns
            K = np.empty((L, ns, ns + p * L))
            K[:, :, :ns] = self.FpT_rev0
            K[:, :, ns:] = self.Q[0].reshape(L, ns, L, p).transpose(0, 1, 3, 2).reshape(
                L, ns, p * L)                                          # (j, q) -> (q, j)
            self._kick_rows = K
        return self._kick_rows

    @property
    def rows_T(self):
        """Per input: (m, L, p L) block outputs (one contiguous L-column group per output
        column) and (m, L, ns) the block's carry, for :func:`_scan_rows`."""
        if getattr(self, "_rows_T", None) is None:
            L, p, m = self.L, self.p, self.m
            Tq = self.Tw[0].reshape(m, L, L, p).transpose(0, 1, 3, 2).reshape(m, L, p * L)
            self._rows_T = (np.ascontiguousarray(Tq), np.ascontiguousarray(self.Wcw[0]))
        return self._rows_T

    @property
    def P_out(self):
        """(p, ns, L): :attr:`P` of the one model per output column (free response C_q Φ^j)."""
        if getattr(self, "_P_out", None) is None:
            L, p = self.L, self.p
            self._P_out = np.ascontiguousarray(
                self.P[0].reshape(self.ns, L, p).transpose(2, 0, 1))
        return self._P_out

    @staticmethod
    def _taylor_terms(A, B, dt, max_terms=40):
        """``A^j B`` for j < J, J where the terms (dt^j / j!) have died out; None if slow.

        The sub-interval integrals are power series in h ≤ dt with these terms; if they do
        not fall below 1e-18 of the leading one within ``max_terms`` (a very stiff model
        or a long dt), the events fall back to one matrix exponential each.
        """
        AB = [B]
        scale = np.max(np.abs(B)) or 1.0
        small = 0
        coef = 1.0
        for j in range(1, max_terms):
            AB.append(A @ AB[-1])
            coef *= dt / (j + 1)
            if np.max(np.abs(AB[-1])) * coef * dt ** 0 <= 1e-18 * scale:
                small += 1
                if small >= 3:
                    return np.stack(AB, axis=1)
            else:
                small = 0
        return None

    @classmethod
    def for_model(cls, model, dt, columns, block=None):
        disc = _discretisation(model, dt)
        Cy, Dy, Dd = output_rows(model, columns, disc.E)
        return cls(disc.A, disc.B, disc.Phi, disc.G1, disc.G2, Cy, Dy, Dd, dt,
                   block or default_block(len(columns)))

    def event_forcing(self, h, inputs, dslope, djump, model_index=None):
        """δ (E, ns): exact forcing of kinks/jumps at time h before their interval's end.

        With Γ1(h) = ∫_0^h e^{Aσ} B dσ and R(h) = ∫_0^h e^{Aσ} B (h − σ) dσ
        (so G1 = Γ1(dt), G2 = R(dt)/dt), a slope change Δ at h adds (R(h) − R(dt) h/dt) Δ and
        a jump Δ adds (Γ1(h) − R(dt)/dt) Δ to what the regular grid formula already contains.
        """
        dt = self.dt
        mi = np.zeros(len(h), int) if model_index is None else model_index
        if self.taylor is not None:
            J = self.taylor.shape[1]
            pw = np.arange(J)
            fact1 = np.array([math.factorial(j + 1) for j in pw], float)
            fact2 = fact1 * (pw + 2)
            hp = np.cumprod(np.broadcast_to(h[:, None], (len(h), J + 1)), axis=1)  # h^1..
            dtp = dt ** (pw + 1)
            ck = (hp[:, 1:] - dtp * h[:, None]) / fact2
            cj = hp[:, :-1] / fact1 - dtp / fact2
            coef = ck * dslope[:, None] + cj * djump[:, None]        # (E, J)
            if self.Mb == 1:                                         # per input: no gather
                out = np.empty((len(h), self.ns))
                for j in range(self.m):
                    sel = inputs == j
                    if sel.any():
                        out[sel] = coef[sel] @ self.taylor[0, :, :, j]
                return out
            ABj = self.taylor[mi, :, :, inputs]                      # (E, J, ns)
            return np.einsum("ej,ejn->en", coef, ABj)
        out = np.empty((len(h), self.ns))                           # large ‖A dt‖: expm
        R_dt = self.G2 * dt
        for e in range(len(h)):
            b, j = mi[e], inputs[e]
            if h[e] > 0:
                _, g1, g2 = foh_matrices(self.A[b], self.B[b], h[e])
            else:
                g1 = g2 = np.zeros((self.ns, self.m))
            out[e] = ((g2 * h[e] - R_dt[b] * h[e] / dt)[:, j] * dslope[e]
                      + (g1 - R_dt[b] / dt)[:, j] * djump[e])
        return out


def default_block(p: int) -> int:
    """Block length: longer blocks amortise Python, but cost grows with outputs × L."""
    return 64 if p <= 8 else 16


# -- BLAS threads: the products here are small, and OpenBLAS threads only add overhead --------
_BLAS_LIBS = None


def _openblas_libs():
    """(set, get) thread-count functions of every OpenBLAS loaded in this process."""
    global _BLAS_LIBS
    if _BLAS_LIBS is not None:
        return _BLAS_LIBS
    import ctypes

    libs = []
    try:
        with open("/proc/self/maps") as fh:
            paths = sorted({line.split()[-1] for line in fh if "openblas" in line.lower()
                            and line.split()[-1].startswith("/")})
    except OSError:
        paths = []
    for path in paths:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for setter, getter in (("scipy_openblas_set_num_threads64_",
                                "scipy_openblas_get_num_threads64_"),
                               ("scipy_openblas_set_num_threads",
                                "scipy_openblas_get_num_threads"),
                               ("openblas_set_num_threads", "openblas_get_num_threads")):
            if hasattr(lib, setter) and hasattr(lib, getter):
                libs.append((getattr(lib, setter), getattr(lib, getter)))
                break
    _BLAS_LIBS = libs
    return libs


def set_blas_threads(n: int) -> list:
    """Set the OpenBLAS thread count of this process (no-op without OpenBLAS); old counts."""
    old = []
    for setter, getter in _openblas_libs():
        old.append(int(getter()))
        # only when it changes: setting it also (re)starts OpenBLAS's thread pool, and a
        # forked sweep worker must stay single-threaded (copy-on-write page faults in a
        # multi-threaded process cost 2-3x more here: TLB shoot-downs)
        if old[-1] != int(n):
            setter(int(n))
    return old


class blas_threads:
    """``with blas_threads(1): …`` — a tiny threadpoolctl for OpenBLAS."""

    def __init__(self, n: int = 1):
        self.n = n

    def __enter__(self):
        self.old = set_blas_threads(self.n)
        return self

    def __exit__(self, *exc):
        for (setter, getter), o in zip(_openblas_libs(), self.old):
            if int(getter()) != o:
                setter(o)


def scan_outputs(plan, road, z0=None, skip_flat: bool = True, out=None, consume=None):
    """Columns y (B, N+1, p) of the blocked recursion for a batch of roads or models.

    Either ``plan`` holds one model and ``road`` B roads, or ``plan`` holds B models and
    ``road`` one road.  ``z0`` (B, ns) is the shifted initial state x0 − G2 s_0 (default:
    rest at equilibrium).  ``skip_flat`` skips the road part of every (block, wheel) whose
    road samples are all zero — a flat road between bumps contributes nothing, exactly.
    Runs with one BLAS thread (the products are small; for parallelism use processes,
    as :func:`bumplib.sweep` (in :mod:`bumplib.sweeps`) does).  ``out``: a work array to
    reuse (the result is then a view of it).  ``consume(b0, b1, y)``: called with the
    outputs of roads b0..b1−1 (a (b1 − b0, N+1, p) view, valid only during the call)
    instead of returning them — batches of roads then keep their outputs in the cache.
    """
    with blas_threads(1):
        return _scan_outputs(plan, road, z0, skip_flat, out, consume)


def _scan_outputs(plan: ScanPlan, road: GridRoad, z0=None, skip_flat: bool = True,
                  out=None, consume=None):
    """Columns y (B, N+1, p) of the blocked recursion for a batch of roads or models.

    Either ``plan`` holds one model and ``road`` B roads, or ``plan`` holds B models and
    ``road`` one road.  ``z0`` (B, ns) is the shifted initial state x0 − G2 s_0 (default:
    rest at equilibrium).  ``skip_flat`` skips the road part of every (block, wheel) whose
    road samples are all zero — a flat road between bumps contributes nothing, exactly.
    """
    rows = road.rows
    if rows is not None and plan.Mb == 1 and rows.L == plan.L and skip_flat:
        return _scan_rows(plan, road, z0, out, consume)
    if consume is not None:
        Y = _scan_outputs(plan, road, z0, skip_flat, out)
        consume(0, Y.shape[0], Y)
        return None
    s = road.s
    Bs, N1, m = s.shape
    Mb, L, p, ns = plan.Mb, plan.L, plan.p, plan.ns
    if Bs > 1 and Mb > 1:
        raise ValueError("scan_outputs: batch either roads or models, not both")
    B = max(Bs, Mb)
    N = N1 - 1
    nbf, nb = N1 // L, -(-N1 // L)
    s_w = np.moveaxis(s, 2, 1)                                 # (Bs, m, N1)
    if not s_w.flags.c_contiguous:
        s_w = np.ascontiguousarray(s_w)
    full = s_w[:, :, :nbf * L].reshape(Bs, m, nbf, L)          # a view, no copy
    tail = None
    if nb > nbf:                                               # last block: hold s_N
        tail = np.empty((Bs, m, L))
        tail[:, :, :N1 - nbf * L] = s_w[:, :, nbf * L:]
        tail[:, :, N1 - nbf * L:] = s_w[:, :, -1:]
    if z0 is None:
        z0 = -(s[:, 0] @ np.swapaxes(plan.G2[0], 0, 1)) if Mb == 1 else \
            -(plan.G2 @ s[0, 0])
    z0 = np.broadcast_to(np.asarray(z0, float), (B, ns))
    if skip_flat:                       # (road, input, block) holding a non-zero sample
        act = np.concatenate([full.any(axis=3)] + ([tail.any(axis=2)[:, :, None]]
                                                   if tail is not None else []), axis=2)
    else:
        act = np.ones((Bs, m, nb), bool)
    W = np.zeros((B, nb, ns))
    pieces = []
    if Bs == 1 and Mb == 1 and _all_inputs_at_once(act[0]):   # one product, all wheels
        rows = np.flatnonzero(act[0].any(axis=0))
        X = np.empty((rows.size, L * m))
        in_full = rows < nbf
        X[in_full] = np.ascontiguousarray(s[0, :nbf * L]).reshape(nbf, L * m)[rows[in_full]]
        if tail is not None and not in_full.all():
            X[~in_full] = np.swapaxes(tail[0], 0, 1).reshape(-1)
        zeros = np.zeros(rows.size, int)
        pieces.append((zeros, rows, X @ plan.T_im[0]))
        W[0, rows] += X @ plan.Wc_im[0]
        act = act[:, :0]                                 # done: skip the per-wheel loop
    for j in range(act.shape[1]):
        bb, kb = np.nonzero(act[:, j])
        if bb.size == 0:
            continue
        X = np.empty((bb.size, L))
        in_full = kb < nbf
        X[in_full] = full[bb[in_full], j, kb[in_full]]
        if tail is not None and not in_full.all():
            X[~in_full] = tail[bb[~in_full], j]
        if Mb == 1:
            pieces.append((bb, kb, X @ plan.Tw[0, j]))
            W[bb, kb] += X @ plan.Wcw[0, j]
        else:   # one road, many models: one wide product over all models' matrices
            Tj, Wj = plan.T_wide[j], plan.W_wide[j]
            pieces.append((slice(None), kb,
                           np.moveaxis((X @ Tj).reshape(kb.size, Mb, L * p), 1, 0)))
            W[:, kb] += np.moveaxis((X @ Wj).reshape(kb.size, Mb, ns), 1, 0)
    ev_Y = _event_kicks(plan, road, nb, W)
    F = plan.PhiL0 if Mb == 1 else plan.PhiL
    c = linear_scan(F, W, z0, loop_below=48 if B < 16 else 1 << 30)   # (B, nb+1, ns)
    if out is not None and out.shape == (B, nb, L * p):
        Y = np.matmul(c[:, :nb], plan.P[0] if Mb == 1 else plan.P, out=out)
    else:
        Y = c[:, :nb] @ (plan.P[0] if Mb == 1 else plan.P)          # (B, nb, L p)
    for bb, kb, piece in pieces:
        Y[bb, kb] += piece
    if ev_Y is not None:
        _add_kicks(Y, ev_Y, slice(None))
    Y = Y.reshape(B, nb * L, p)
    if np.any(plan.Dd):       # columns that feel the road rate directly (tyre forces, q̈_wheel)
        _rdot_columns(plan, road, Y.reshape(B, nb, L * p), s, nb, L, p, N, Mb)
    return Y[:, :N1]


def _all_inputs_at_once(act) -> bool:
    """One road, act (m, nb) its (input, block) pairs with a non-zero sample: True when one
    product over all inputs' samples does less work than one product per input.

    On a rough road every input is active in every block, and one product saves the
    per-input overhead; over separate bumps the wheels meet them at different times, and a
    joint product would multiply the zero samples of the wheels not on a bump.
    """
    return bool(act.any(axis=0).sum() * act.shape[0] <= 1.5 * act.sum())


def _scan_rows(plan: ScanPlan, road: GridRoad, z0=None, out=None, consume=None,
               cache_bytes: float = 3e6):
    """:func:`scan_outputs` for B roads held as :class:`BlockRows` (one model, no ṙ terms).

    Only the stored blocks enter the input products.  The carries are found for the whole
    batch, then the outputs a few roads at a time, so each group's outputs stay in the
    CPU cache (``cache_bytes``) while ``consume(b0, b1, y)`` reduces them (y: a (b1 − b0,
    N+1, p) view, each column contiguous).  Without ``consume``, the result is a (B, N+1,
    p) view of a (p, B, nb, L) array (``out`` to reuse one).
    """
    rows = road.rows
    B, N1, m = road.shape
    L, p, ns = plan.L, plan.p, plan.ns
    nb = -(-N1 // L)
    if z0 is None:
        z0 = -(road.s0 @ plan.G2[0].T)
    z0 = np.broadcast_to(np.asarray(z0, float), (B, ns))
    Tout, Tcar = plan.rows_T
    # 1. what each stored block and each kick adds to the carry, then all carries
    W = _scratch("W", (B, nb, ns), zero=True)
    for j in range(m):
        a, b = rows.bounds[j], rows.bounds[j + 1]
        if a < b:
            W[rows.road[a:b], rows.block[a:b]] += rows.X[a:b] @ Tcar[j]
    kicks = _kicks(plan, road, nb, W)
    hits = misses = None
    if kicks is not None:           # kicks inside a stored block join that block's row
        eb, ek, ej, dY = kicks
        q_key = (ej * B + eb) * nb + ek
        at = np.clip(np.searchsorted(rows.key, q_key), 0, max(rows.key.size - 1, 0))
        hit = rows.key[at] == q_key if rows.key.size else np.zeros(eb.size, bool)
        o = np.flatnonzero(hit)[np.argsort(at[hit], kind="stable")]
        hits = (at[o], o, dY)
        if not hit.all():
            miss = ~hit
            misses = (eb[miss], ek[miss], dY[miss])
    rdot = _rows_rdot_terms(plan, road) if np.any(plan.Dd) else None
    C = _scratch("C", (B, nb, ns))        # c_k at each block start: c_k+1 = Φ^L c_k + W_k
    tmp = _scratch("tmp", (B, ns))
    FLt = np.ascontiguousarray(plan.PhiL0.T)
    C[:, 0] = z0
    for k in range(nb - 1):
        np.matmul(C[:, k], FLt, out=tmp)
        np.add(tmp, W[:, k], out=C[:, k + 1])
    cb = C.reshape(B * nb, ns)
    # 2. outputs, a cache-sized group of roads at a time
    if consume is None:
        Y = out if out is not None and out.shape == (p, B, nb, L) else np.empty((p, B, nb, L))
    group = max(1, min(B, int(cache_bytes // (8 * p * nb * L))))
    for b0 in range(0, B, group):
        b1 = min(B, b0 + group)
        Yg = Y[:, b0:b1] if consume is None else _scratch("Yg", (p, b1 - b0, nb, L))
        for q in range(p):
            np.matmul(cb[b0 * nb:b1 * nb], plan.P_out[q], out=Yg[q].reshape(-1, L))
        for j in range(m):
            a, b = rows.bounds[j], rows.bounds[j + 1]
            r0, r1 = a + np.searchsorted(rows.road[a:b], [b0, b1])
            if r0 == r1:
                continue
            prod = np.matmul(rows.X[r0:r1], Tout[j], out=_scratch("prod", (r1 - r0, p * L)))
            if hits is not None:
                h0, h1 = np.searchsorted(hits[0], [r0, r1])
                if h0 < h1:
                    hr = hits[0][h0:h1] - r0
                    dY = hits[2][hits[1][h0:h1]]
                    if np.any(hr[1:] == hr[:-1]):      # several kicks in one row
                        np.add.at(prod, hr, dY)
                    else:
                        prod[hr] += dY
            bb, kb = rows.road[r0:r1] - b0, rows.block[r0:r1]
            Yg[:, bb, kb] += prod.reshape(-1, p, L).transpose(1, 0, 2)
            if rdot is not None:    # ṙ by central differences across the block edges
                half = plan.half_T[0, j][:, None]                        # (p, 1)
                X = rows.X[r0:r1]
                nxt, prv = kb >= 1, kb < nb - 1
                Yg[:, bb[nxt], kb[nxt] - 1, L - 1] += half * X[nxt, 0]
                Yg[:, bb[prv], kb[prv] + 1, 0] -= half * X[prv, L - 1]
        if misses is not None:
            sel = (misses[0] >= b0) & (misses[0] < b1)
            if sel.any():
                for q in range(p):
                    np.add.at(Yg[q], (misses[0][sel] - b0, misses[1][sel]),
                              misses[2][sel][:, q * L:(q + 1) * L])
        if rdot is not None:        # the ends, kinks and steps (GridRoad.rdot_terms)
            rb, rk, val = rdot
            sel = (rb >= b0) & (rb < b1)
            flat = Yg.reshape(p, b1 - b0, nb * L)
            np.add.at(flat, (slice(None), rb[sel] - b0, rk[sel]), val[sel].T)
        if consume is not None:
            consume(b0, b1, np.moveaxis(Yg.reshape(p, b1 - b0, nb * L)[:, :, :N1], 0, 2))
    if consume is None:
        return np.moveaxis(Y.reshape(p, B, nb * L)[:, :, :N1], 0, 2)
    return None


def _rows_rdot_terms(plan: ScanPlan, road: GridRoad):
    """ṙ feedthrough of block rows outside the blocks' own products and the block edges
    next to stored rows: (road, k, (n, p) values) — the sparse terms of
    :meth:`GridRoad.rdot_terms` and the central differences at t_0 and t_N, which use
    s_−1 = s_0 and s_N+1 = s_N."""
    B, N1, m = road.shape
    N = N1 - 1
    half = plan.half_T[0]                                        # (m, p)
    allb = np.arange(B)
    s0, sN = road.s0, road._samples(allb, np.full(B, N))
    rb, rk, rj, rv = road.rdot_terms()
    Dd = plan.Dd[0]                                              # (p, m)
    roads = [rb, allb, allb]
    ks = [rk, np.zeros(B, int), np.full(B, N)]
    # row 0: −½ s_0 / dt (s_−1 = s_0); row N: +½ s_N / dt (s_N+1 = s_N)
    vals = [Dd[:, rj].T * rv[:, None], -(s0 @ half), sN @ half]
    return np.concatenate(roads), np.concatenate(ks), np.concatenate(vals)


def _kicks(plan: ScanPlan, road: GridRoad, nb: int, W: np.ndarray):
    """One model: kinks/jumps between grid points as state kicks δ (exact forcing).

    Adds each kick's share of its block's carry, Φ^(L−1−i) δ, to W (B, nb, ns) in place
    and returns (road, block, input, dY) per kick, dY (E, p L) its outputs inside its
    block (columns (q, j), see :attr:`ScanPlan.kick_rows`); None without events.  One
    product per block position for all kicks there.
    """
    ev = road.events
    E = ev["k"].size
    if not E:
        return None
    L, ns, p = plan.L, plan.ns, plan.p
    order = np.argsort(ev["k"] % L, kind="stable")
    bi, k, j = ev["road"][order], ev["k"][order], ev["input"][order]
    delta = plan.event_forcing(ev["h"][order], j, ev["dslope"][order], ev["djump"][order])
    blk, pos = k // L, k % L
    cuts = np.searchsorted(pos, np.arange(L + 1))
    K = plan.kick_rows
    R = _scratch("kicks", (E, ns + p * L))       # valid until the next call
    for i in np.flatnonzero(cuts[1:] > cuts[:-1]):
        np.matmul(delta[cuts[i]:cuts[i + 1]], K[i], out=R[cuts[i]:cuts[i + 1]])
    key = bi * nb + blk
    by_key = np.argsort(key, kind="stable")
    ks = key[by_key]
    first = np.flatnonzero(np.r_[True, ks[1:] != ks[:-1]])
    # kicks sharing a block: summed first (np.add.at is slow)
    W.reshape(-1, ns)[ks[first]] += np.add.reduceat(R[by_key, :ns], first, axis=0)
    return bi, blk, j, R[:, ns:]


def _event_kicks(plan: ScanPlan, road: GridRoad, nb: int, W: np.ndarray):
    """Kinks/jumps between grid points as state kicks: added to the carries W in place.

    Returns (road, block, dY, first) for :func:`_add_kicks` (dY: (E, L p) outputs of the
    kicked blocks, columns (position, output); first: None when no two kicks share a
    block, else the index of each block's first kick), or None without events.
    """
    Mb, L, ns, p = plan.Mb, plan.L, plan.ns, plan.p
    ev = road.events
    E = ev["k"].size
    if not E:
        return None
    if Mb == 1:
        bi, blk, _, dY = _kicks(plan, road, nb, W)                      # columns (q, j)
        dY = dY.reshape(E, p, L).transpose(0, 2, 1).reshape(E, L * p)
        ukey, first = np.unique(bi * nb + blk, return_index=True)
        return bi, blk, dY, (None if ukey.size == E else first)
    # one road, many models: every model sees every event of the road
    bi = np.repeat(np.arange(Mb), E)
    k, j, h, dsl, djp = (np.tile(ev[key], Mb) for key in ("k", "input", "h", "dslope", "djump"))
    delta = plan.event_forcing(h, j, dsl, djp, bi)                       # (E', ns)
    blk, pos = k // L, k % L
    # a kick δ at block position i: Φ^(L−1−i) δ into the carry, C Φ^(j−1−i) δ into
    # the block's outputs j > i; computed per position (slices, no gathers)
    order = np.argsort(pos, kind="stable")
    bi, blk, pos, delta = bi[order], blk[order], pos[order], delta[order]
    cuts = np.flatnonzero(np.diff(pos, prepend=-1, append=L))
    dW = np.empty((delta.shape[0], ns))
    dY = np.empty((delta.shape[0], L * p))
    for a, b in zip(cuts[:-1], cuts[1:]):
        i, mm = pos[a], bi[a:b]
        dW[a:b] = np.einsum("en,emn->em", delta[a:b], plan.Fp[mm, L - 1 - i])
        dY[a:b] = np.einsum("en,enq->eq", delta[a:b], plan.Q[mm, i])
    ukey, first = np.unique(bi * nb + blk, return_index=True)
    if ukey.size == bi.size:                           # one event per block: plain adds
        W[bi, blk] += dW
        return bi, blk, dY, None
    np.add.at(W, (bi, blk), dW)
    return bi, blk, dY, first


def _add_kicks(Y, ev_Y, cols):
    """Y[road, block] += dY[:, cols] for the kicks of :func:`_event_kicks` (in place)."""
    eb, ek, dY, first = ev_Y
    dY = dY[:, cols]
    if first is None:
        Y[eb, ek] += dY
    else:                                              # a block holds several events
        rest = np.ones(eb.size, bool)
        rest[first] = False
        Y[eb[first], ek[first]] += dY[first]
        np.add.at(Y, (eb[rest], ek[rest]), dY[rest])


def _rdot_columns(plan, road, Y, s, nb, L, p, N, Mb):
    """Add the ṙ feedthrough that the block products leave out (in place)."""
    # central difference of ṙ across block edges: s_bL−1 into row 0, s_(b+1)L into row L−1
    s_prev = s[:, np.maximum(np.arange(nb) * L - 1, 0)]             # (Bs, nb, m)
    s_next = s[:, np.minimum(np.arange(1, nb + 1) * L, N)]
    if Mb == 1:
        Y[:, :, (L - 1) * p:] += s_next @ plan.half_T[0]
        Y[:, :, :p] -= s_prev @ plan.half_T[0]
    else:
        Y[:, :, (L - 1) * p:] += np.einsum("km,imp->ikp", s_next[0], plan.half_T)
        Y[:, :, :p] -= np.einsum("km,imp->ikp", s_prev[0], plan.half_T)
    Y = Y.reshape(Y.shape[0], nb * L, p)
    # ṙ beyond the central difference: kinks/steps inside intervals, steps, the end rows
    rb, rk, rj, rv = road.rdot_terms()
    if Mb == 1:
        np.add.at(Y, (rb, rk), plan.Dd[0][:, rj].T * rv[:, None])
    else:
        for k_, j_, v_ in zip(rk, rj, rv):
            Y[:, k_] += plan.Dd[:, :, j_] * v_


_LOCAL = threading.local()


def _scratch(name: str, shape, zero: bool = False) -> np.ndarray:
    """A work array of this thread, reused between calls (for arrays that do not escape).

    Sweeps call the scan chunk after chunk with the same shapes; fresh arrays of several MB
    each time cost page faults and cache misses.
    """
    pool = getattr(_LOCAL, "pool", None)
    if pool is None:
        pool = _LOCAL.pool = {}
    n = math.prod(shape)
    buf = pool.get(name)
    if buf is None or buf.size < n:
        buf = pool[name] = np.empty(n + n // 4)     # room for the next, slightly larger chunk
    a = buf[:n].reshape(shape)
    if zero:
        a.fill(0.0)
    return a


def _plan(model, dt, columns):
    """:class:`ScanPlan` for these columns, cached on the model (``columns=None``: the
    state x itself).  The key holds the names, so renamed coordinates cannot hit a plan
    built for others; :meth:`LinearModel.add_output` drops the model's plans."""
    key = ("plan", float(dt), None if columns is None else tuple(columns),
           tuple(model.coordinates), tuple(model.inputs))

    def build():
        if columns is None:
            disc = _discretisation(model, dt)
            ns, m = disc.B.shape
            return ScanPlan(disc.A, disc.B, disc.Phi, disc.G1, disc.G2, np.eye(ns),
                            np.zeros((ns, m)), np.zeros((ns, m)), dt, default_block(ns))
        return ScanPlan.for_model(model, dt, columns)
    return model.cached(key, build)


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


__all__ = ["BlockRows", "Discretisation", "GridRoad", "Knots", "ScanPlan", "WheelLiftWarning",
           "blas_threads", "column_names", "default_block", "foh_matrices", "forcing_terms",
           "grid_road", "linear_scan", "output_rows", "recursion", "recursion_reference",
           "scan_outputs", "set_blas_threads", "simulate", "simulate_reference", "snap_to_grid",
           "state_space"]
