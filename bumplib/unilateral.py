"""A linear model whose tyres can only push: the check of a wheel lift-off.

Where a tyre force of a linear model turns tensile (``res.attrs["wheel_lift"]``,
:mod:`bumplib.liftoff`), the real wheel leaves the road and the linear result is not physical.
:func:`simulate_unilateral` runs the same model with total tyre forces max(F, 0) — the one
nonlinearity that matters there — and :func:`valid_run` keeps the linear run where every tyre
stays loaded and uses the unilateral one elsewhere.  Used by notebooks 01 (Viet Dung 2025) and
02 (COMSOL full car); any model with ``tyre_forces`` and ``input_positions`` (the four-wheel
cars) works.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from . import roads
from .liftoff import min_tyre_forces
from .simulation import simulate


def _track_functions(model, profiles, speed, patch_length):
    """Per input: (a, placed bumps of its track); kink times; step times."""
    prof = profiles
    tracks, bounds, steps = [], [], []
    for name in model.inputs:
        a, side = model.input_positions[name]
        p = prof[side]
        tracks.append((a, p.components))
        bp = p.breakpoints()
        if patch_length:
            bp = np.concatenate([bp - patch_length / 2, bp + patch_length / 2])
        else:
            steps.extend((x + a) / speed for x in p.steps())
        bounds.extend((bp + a) / speed)
    return tracks, np.asarray(bounds), np.unique(np.round(steps, 12))


def _segment_road(tracks, speed, patch_length, t0, t1):
    """Fast r(t), ṙ(t) (arrays (k, m)) valid on one smooth segment [t0, t1] of the road."""
    lp = patch_length or 0.0
    parts = []
    for a, comps in tracks:
        s0, s1 = speed * t0 - a - lp / 2, speed * t1 - a + lp / 2
        mid = speed * (t0 + t1) / 2 - a
        if lp:
            active = [c for c in comps if c.x1 > s0 and c.x0 < s1]
        else:
            active = [c for c in comps if c.x0 <= mid <= c.x1]
        parts.append((a, active))

    def h_of(c, u):  # height of one bump, zero outside it
        inside = (u >= 0) & (u <= c.shape.length)
        return np.where(inside, c.shape.h(np.clip(u, 0, c.shape.length)), 0.0)

    def f(tt):
        tt = np.atleast_1d(np.asarray(tt, float))
        r = np.zeros((tt.size, len(parts)))
        rd = np.zeros_like(r)
        for j, (a, active) in enumerate(parts):
            s = speed * tt - a
            for c in active:
                if lp:
                    r[:, j] += (c.integral(s + lp / 2) - c.integral(s - lp / 2)) / lp
                    rd[:, j] += speed * (h_of(c, s + lp / 2 - c.x0)
                                         - h_of(c, s - lp / 2 - c.x0)) / lp
                else:
                    u = np.clip(s - c.x0, 0, c.shape.length)
                    r[:, j] += c.shape.h(u)
                    rd[:, j] += speed * c.shape.dh(u)
        return r, rd

    # one time, as (m,) arrays, for the ODE's rhs (called some 10^4 times per run).  On a
    # piece where every active bump is straight (ramps, plateaus, flat road) r is linear in
    # t and ṙ constant: tested at three points, then evaluated without the bump functions
    zeros = np.zeros(len(parts))
    if not any(active for _, active in parts):
        f.at = lambda t: (zeros, zeros)
        return f
    tm, w = 0.5 * (t0 + t1), 0.25 * (t1 - t0)      # inside: a kink's one-sided slope stays out
    rq, rdq = f(np.array([tm - w, tm, tm + w]))
    straight = (np.allclose(rq[1], 0.5 * (rq[0] + rq[2]), rtol=0, atol=1e-13)
                and np.allclose(rdq, rdq[1], rtol=0, atol=1e-12)
                and np.allclose(rq[2] - rq[0], 2 * w * rdq[1], rtol=0, atol=1e-12))
    if straight:
        rm, slope = rq[1].copy(), rdq[1].copy()
        f.at = lambda t: (rm + slope * (t - tm), slope)
    else:
        def at(t):
            r, rd = f(t)
            return r[0], rd[0]
        f.at = at
    return f


def simulate_unilateral(model, profiles: dict, speed: float, t_end: float = 10.0,
                        dt: float = 1e-3, patch_length: float | None = None,
                        rtol: float = 1e-6, atol: float = 1e-8) -> pd.DataFrame:
    """The linear model with tyres that can only push: total tyre force max(F, 0).

    ``F_i = F_0i + K_iu (q_i − Z_i) + C_iu (q̇_i − Ż_i)`` (static load F_0i from the linear
    model's equilibrium).  While F_i < 0 the wheel is airborne and the missing −F_i is added
    back on the wheel equation, so spring AND damper of that tyre carry nothing.  Integrated
    with ``solve_ivp`` (DOP853) restarted at every kink of the road; at an ideal step the
    tyre-damper impulse C_iu Δq / m_i is applied only if the tyre is in contact after it.

    Returns a DataFrame like :func:`bumplib.simulate` (q, q_dot, q_ddot, the road inputs, the
    dynamic ``tyre_force_*`` outputs, i.e. total − static, so the two are comparable, and the
    model's other outputs).  ``profiles`` is ``{"left": Profile, "right": Profile}``
    (:mod:`bumplib.roads`), driven at ``speed`` (m/s); ``patch_length`` (m) averages the road
    over a tyre contact patch, as :func:`bumplib.roads.wheel_inputs` does.  Cheap: a 16-state
    ODE takes a few seconds for 10 s.
    """
    from scipy.integrate import solve_ivp

    n, m = len(model.coordinates), len(model.inputs)
    Minv = np.linalg.inv(model.M)
    E = Minv @ model.B_rdot
    rows = [model.outputs[model.tyre_forces[name]] for name in model.inputs]
    Rq = np.array([o.rows["q"] for o in rows])
    Rqd = np.array([o.rows["q_dot"] for o in rows])
    Rr = np.array([o.rows["r"] for o in rows])
    Rrd = np.array([o.rows["r_dot"] for o in rows])
    F0 = np.array([o.static for o in rows])
    wheel = np.zeros((n, m))
    for j in range(m):
        wheel[int(np.argmax(np.abs(Rq[j]))), j] = 1.0   # the tyre acts on its wheel only
    tracks, bounds, steps = _track_functions(model, profiles, speed, patch_length)

    def tyre_total(x, r, rd):
        q, qd = x[..., :n], x[..., n:]
        return F0 + q @ Rq.T + qd @ Rqd.T + r @ Rr.T + rd @ Rrd.T

    def accel(x, r, rd):
        F = tyre_total(x, r, rd)
        extra = np.maximum(-F, 0.0) @ wheel.T
        q, qd = x[..., :n], x[..., n:]
        return (r @ model.B_r.T + rd @ model.B_rdot.T - qd @ model.C.T - q @ model.K.T
                + extra) @ Minv.T

    # the same acceleration for one state, with the matrices fused once (the ODE's rhs is
    # called some 10^4 times, so its overhead, not its arithmetic, decides the run time)
    Aq, Aqd = -Minv @ model.K, -Minv @ model.C
    Ar, Ard, W = Minv @ model.B_r, Minv @ model.B_rdot, Minv @ wheel
    Tx = np.hstack([Rq, Rqd])

    def accel_one(xx, r, rd):
        F = F0 + Tx @ xx + Rr @ r + Rrd @ rd
        acc = Aq @ xx[:n] + Aqd @ xx[n:] + Ar @ r + Ard @ rd
        if F.min() < 0:
            acc = acc + W @ np.maximum(-F, 0.0)
        return acc

    tk = np.arange(int(round(t_end / dt)) + 1) * dt
    edges = np.unique(np.concatenate([[0.0], bounds[(bounds > 0) & (bounds < t_end)],
                                      steps[(steps > 0) & (steps < t_end)], [t_end]]))
    X = np.empty((tk.size, 2 * n))
    R = np.zeros((tk.size, m))
    RD = np.zeros((tk.size, m))
    x = np.zeros(2 * n)
    X[0] = x
    prev = None
    for a, b in zip(edges[:-1], edges[1:]):
        road = _segment_road(tracks, speed, patch_length, a, b)
        if prev is not None and np.any(np.isclose(steps, a, rtol=0, atol=1e-9)):
            r_minus, r_plus = prev(a)[0][0], road(a)[0][0]
            spring = F0 + x[:n] @ Rq.T + r_plus @ Rr.T
            dr = np.where(spring > 0, r_plus - r_minus, 0.0)
            x = x.copy()
            x[n:] += E @ dr

        def rhs(tt, xx, at=road.at):
            r, rd = at(tt)
            return np.concatenate([xx[n:], accel_one(xx, r, rd)])

        mask = (tk > a + 1e-12) & (tk <= b + 1e-12)
        # the output times inside the segment and always its end b: the next segment starts
        # from the state AT b, also when b (a bump edge) falls between two output times
        t_out = np.unique(np.append(np.clip(tk[mask], a, b), b))
        sol = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=rtol, atol=atol, t_eval=t_out)
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed on [{a}, {b}] s: {sol.message}")
        if mask.any():
            idx = np.flatnonzero(mask)
            X[idx] = sol.y.T[np.searchsorted(t_out, np.clip(tk[idx], a, b))]
            R[idx], RD[idx] = road(tk[idx])
        x = sol.y[:, -1].copy()
        prev = road
    r, rd = R, RD
    qdd = accel(X, r, rd)
    F = np.maximum(tyre_total(X, r, rd), 0.0)
    cols = {}
    for i, c in enumerate(model.coordinates):
        cols[c], cols[c + "_dot"], cols[c + "_ddot"] = X[:, i], X[:, n + i], qdd[:, i]
    for j, name in enumerate(model.inputs):
        cols[name] = r[:, j]
        cols[model.tyre_forces[name]] = F[:, j] - F0[j]
    signals = {"q": X[:, :n], "q_dot": X[:, n:], "q_ddot": qdd, "r": r, "r_dot": rd}
    for name, o in model.outputs.items():     # every other output, as bumplib.simulate gives it
        if name not in cols:
            cols[name] = sum(signals[g] @ np.asarray(row, float) for g, row in o.rows.items())
    return pd.DataFrame(cols, index=pd.Index(tk, name="t"))


def valid_run(model, profiles: dict, speed: float, t_end: float = 10.0, dt: float = 1e-3,
              patch_length: float | None = None):
    """One road on a model that is valid for it: ``(DataFrame, model_used)``.

    The linear model (:func:`bumplib.simulate`) when every tyre stays loaded; where a wheel
    would lift off (a tensile total tyre force) the linear result is not physical, and the run
    is repeated with tyres that can only push (:func:`simulate_unilateral`).  ``model_used``
    is ``"linear"`` or ``"unilateral tyres"``.
    """
    kn = roads.wheel_inputs(model, left=profiles["left"], right=profiles["right"], speed=speed,
                            t_end=t_end, dt=dt, patch_length=patch_length)
    lin = simulate(model, kn, t_end=t_end, dt=dt, check_tyres=False)
    if min_tyre_forces(model, lin).min() >= 0:
        return lin, "linear"
    return simulate_unilateral(model, profiles, speed, t_end=t_end, dt=dt,
                               patch_length=patch_length), "unilateral tyres"


__all__ = ["simulate_unilateral", "valid_run"]
