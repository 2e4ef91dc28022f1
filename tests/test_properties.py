"""Property-based tests (issue 17): physics the simulator must obey for any stable car.

Random parameter sets (every value × e^U(−0.5, 0.5)) of the quarter car and of the Viet
Dung 2025 8-DoF car, random bump sequences and random piecewise-linear roads:

* passivity: without input the stored energy never rises, and what it loses is exactly
  the dissipated energy; with input, work in = change of energy + dissipation;
* linearity in the bump height; time invariance under a delay;
* ``sweep`` equals ``simulate``; agreement with ``scipy.signal.lsim`` (an independent
  first-order-hold implementation) to 1e-9 on roads whose knots lie on the grid;
* O(dt²) convergence on smooth bumps against ``solve_ivp`` (DOP853, rtol 1e-12).

Profiles (tests/conftest.py): ``ci`` by default (few derandomized examples: deterministic,
a few seconds), ``--hypothesis-profile=long`` for a longer local search.
"""
import math
import warnings

import numpy as np
import pandas as pd
import pytest
import scipy.signal as sg
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate import simpson, solve_ivp

import bumplib as bl
from bumplib.discretisation import state_space

DT = 1e-3
MODELS = {"quarter car": bl.models.quarter_car, "8-DoF car": bl.models.viet_dung_2025}
BASE = {"quarter car": bl.load_params("quarter_car"),
        "8-DoF car": bl.load_params("viet_dung_2025")}


def build(name, factors):
    """The model with every parameter multiplied by e^u (u from ``factors``)."""
    p = BASE[name]
    with warnings.catch_warnings():          # physics here, not plausibility
        warnings.simplefilter("ignore", bl.PlausibilityWarning)
        return MODELS[name].build(p.replace(**{k: v * math.exp(u) for (k, v), u in
                                               zip(p.items(), factors)}))


def factors(name):
    n = len(BASE[name])
    return st.lists(st.floats(-0.5, 0.5), min_size=n, max_size=n)


@st.composite
def model(draw, names=tuple(MODELS)):
    name = draw(st.sampled_from(names))
    return build(name, draw(factors(name)))


@st.composite
def bumps(draw, piecewise_linear=False):
    """1-3 bumps in a row: (shape, height m, length m, gap before it m)."""
    shapes = ["trapezoid", "rectangle"] + ([] if piecewise_linear else
                                           ["half-sine", "haversine"])
    return draw(st.lists(st.tuples(st.sampled_from(shapes), st.floats(0.01, 0.1),
                                   st.floats(0.3, 2.5), st.floats(0.2, 3.0)),
                         min_size=1, max_size=3))


def profile(spec, scale=1.0):
    prof, x = bl.roads.flat(), 0.3
    for shape, h, length, gap in spec:
        x += gap
        h = h * scale
        if shape == "trapezoid":
            prof = prof + bl.roads.trapezoid(h, length / 3, length / 3, x0=x)
        elif shape == "rectangle":
            prof = prof + bl.roads.rectangle(h, length, x0=x)
        elif shape == "half-sine":
            prof = prof + bl.roads.half_sine(h, length, x0=x)
        else:
            prof = prof + bl.roads.haversine(h, length, x0=x)
        x += length
    return prof


@st.composite
def grid_road(draw, inputs, n_steps, spacing=1):
    """A piecewise-linear road (m) with every knot on the grid t_k = k DT (a multiple of
    ``spacing`` steps), no steps, starting at rest: a knots DataFrame."""
    k = sorted(set(spacing * i for i in draw(st.lists(st.integers(1, n_steps // spacing),
                                                      min_size=1, max_size=8))))
    knots = np.array([0, *k, n_steps]) if k[-1] != n_steps else np.array([0, *k])
    vals = np.array([[0.0] * len(inputs)] + [
        draw(st.lists(st.floats(-0.05, 0.05), min_size=len(inputs), max_size=len(inputs)))
        for _ in knots[1:]])
    return pd.DataFrame(vals, index=pd.Index(knots * DT, name="t"), columns=inputs)


def close(a, b, rtol):
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = max(np.abs(b).max(), 1e-300)
    err = np.abs(a - b).max() / scale
    assert err <= rtol, f"relative error {err:.3g} > {rtol:g}"


def coordinates(m, res):
    n = len(m.coordinates)
    q = res[m.coordinates].to_numpy()
    qd = res[[c + "_dot" for c in m.coordinates]].to_numpy()
    return q, qd, n


def energy(m, q, qd):
    """Stored energy ½ q̇ᵀ M q̇ + ½ qᵀ K q (coordinates from static equilibrium)."""
    return 0.5 * np.einsum("ki,ij,kj->k", qd, m.M, qd) + 0.5 * np.einsum("ki,ij,kj->k", q,
                                                                         m.K, q)


# --------------------------------------------------------------------------------------------
@given(m=model(), x0=st.lists(st.floats(-0.02, 0.02), min_size=32, max_size=32))
def test_without_input_energy_never_rises_and_all_of_it_is_dissipated(m, x0):
    n = len(m.coordinates)
    x0 = np.array(x0[:2 * n])
    x0[n:] *= 10                                            # velocities up to 0.2 m/s
    road = pd.DataFrame({c: [0.0, 0.0] for c in m.inputs}, index=[0.0, 1.0])
    res = bl.simulate(m, road, t_end=2.0, dt=DT, x0=x0, check_tyres=False)
    q, qd, _ = coordinates(m, res)
    E = energy(m, q, qd)
    assert np.all(np.diff(E) <= 1e-12 * E[0]), np.diff(E).max() / E[0]
    dissipated = simpson(np.einsum("ki,ij,kj->k", qd, m.C, qd), x=res.index.to_numpy())
    # Simpson's error (ω dt)⁴/180 for the fastest modes (up to ~25 Hz here): < 1e-5
    assert E[0] - E[-1] == pytest.approx(dissipated, rel=1e-5)


@given(data=st.data(), name=st.sampled_from(tuple(MODELS)))
def test_work_done_by_the_road_is_stored_or_dissipated(data, name):
    """E(T) − E(0) = ∫ q̇ᵀ(B_r r + B_ṙ ṙ) dt − ∫ q̇ᵀ C q̇ dt, integrated by Simpson between
    the knots (where ṙ is constant and everything is smooth; knots ≥ 20 steps apart keep
    Simpson's O(dt⁴) error below the tolerance)."""
    m = build(name, data.draw(factors(name)))
    n_steps = 2000
    road = data.draw(grid_road(m.inputs, n_steps, spacing=20))
    res = bl.simulate(m, road, t_end=n_steps * DT, dt=DT, check_tyres=False)
    q, qd, _ = coordinates(m, res)
    r = res[m.inputs].to_numpy()
    t = res.index.to_numpy()
    k = np.rint(road.index.to_numpy() / DT).astype(int)
    work = lost = 0.0
    for a, b in zip(k[:-1], k[1:]):
        rd = (r[b] - r[a]) / ((b - a) * DT)
        s = slice(a, b + 1)
        force = r[s] @ m.B_r.T + rd @ m.B_rdot.T
        work += simpson(np.einsum("ki,ki->k", qd[s], force), x=t[s])
        lost += simpson(np.einsum("ki,ij,kj->k", qd[s], m.C, qd[s]), x=t[s])
    E = energy(m, q, qd)
    scale = max(abs(work), lost, abs(E[-1] - E[0]), 1e-300)
    assert abs(work - lost - (E[-1] - E[0])) <= 1e-5 * scale


@given(m=model(), spec=bumps(), c=st.floats(0.1, 5.0), v=st.floats(2.0, 15.0))
def test_response_is_linear_in_the_bump_height(m, spec, c, v):
    t_end = 3.0
    one = bl.simulate(m, bl.roads.wheel_inputs(m, left=profile(spec), speed=v, t_end=t_end),
                      t_end=t_end, check_tyres=False)
    scaled = bl.simulate(m, bl.roads.wheel_inputs(m, left=profile(spec, c), speed=v,
                                                  t_end=t_end), t_end=t_end, check_tyres=False)
    for col in one.columns:
        close(scaled[col], c * one[col], 1e-10)


@given(m=model(), spec=bumps(), v=st.floats(2.0, 15.0), k=st.integers(1, 700))
def test_a_delayed_road_gives_the_delayed_response(m, spec, v, k):
    t_end = 3.0
    prof = profile(spec)
    now = bl.simulate(m, bl.roads.wheel_inputs(m, left=prof, speed=v, t_end=t_end),
                      t_end=t_end, check_tyres=False)
    later = bl.simulate(m, bl.roads.wheel_inputs(m, left=prof, speed=v, t_end=t_end,
                                                 lead_time=k * DT), t_end=t_end,
                        check_tyres=False)
    for col in now.columns:
        y, y_late = now[col].to_numpy(), later[col].to_numpy()
        # (not the last sample: there ṙ is the slope before t_N, elsewhere the mean of
        # both sides, so columns with ṙ differ there by design)
        close(y_late[k:-1], y[:-k - 1], 1e-10)
        assert np.all(y_late[:k] == 0.0)                    # at rest before the road moves


@given(data=st.data(), name=st.sampled_from(tuple(MODELS)))
def test_sweep_equals_simulate(data, name):
    """Piecewise-linear bumps on the 8-DoF car (wheel_inputs also puts knots at the other
    wheels' breakpoints, which only changes curved shapes, by O(dt²)); any on the quarter
    car."""
    m = build(name, data.draw(factors(name)))
    spec = data.draw(bumps(piecewise_linear=name != "quarter car"))
    speeds = data.draw(st.lists(st.floats(2.0, 15.0), min_size=1, max_size=3))
    prof, t_end = profile(spec), 2.5
    cols = [m.coordinates[0] + "_ddot", m.coordinates[-1]]
    res = bl.sweep(m, {"speed": speeds}, outputs=cols, reducer=None, t_end=t_end, left=prof,
                   check_tyres=False)
    for i, v in enumerate(speeds):
        one = bl.simulate(m, bl.roads.wheel_inputs(m, left=prof, speed=v, t_end=t_end),
                          t_end=t_end, outputs=cols, check_tyres=False)
        part = res.iloc[i * len(one):(i + 1) * len(one)]
        for col in cols:
            close(part[col].to_numpy(), one[col].to_numpy(), 1e-9)


@given(data=st.data(), name=st.sampled_from(tuple(MODELS)))
def test_agrees_with_scipy_lsim_on_roads_with_knots_on_the_grid(data, name):
    m = build(name, data.draw(factors(name)))
    n_steps = 1500
    road = data.draw(grid_road(m.inputs, n_steps))
    res = bl.simulate(m, road, t_end=n_steps * DT, dt=DT, check_tyres=False)
    A, B, E = state_space(m)
    n = len(m.coordinates)
    t = np.arange(n_steps + 1) * DT
    U = np.column_stack([np.interp(t, road.index, road[c]) for c in m.inputs])
    C = np.hstack([np.eye(n), np.zeros((n, n))])
    _, y, x = sg.lsim((A, B, C, np.zeros((n, len(m.inputs)))), U, t, interp=True)
    q, qd, _ = coordinates(m, res)
    close(q, y, 1e-9)
    close(qd, x[:, n:] + U @ E.T, 1e-9)                     # q̇ = v + E r


def ivp_reference(m, r, rd, t_eval, breaks):
    """DOP853 at rtol 1e-12 on M q̈ + C q̇ + K q = B_r r + B_ṙ ṙ, restarted at the bump ends."""
    n = len(m.coordinates)
    Minv = np.linalg.inv(m.M)

    def f(t, x):
        return np.concatenate([x[n:], Minv @ (m.B_r @ r(t) + m.B_rdot @ rd(t)
                                              - m.C @ x[n:] - m.K @ x[:n])])
    edges = np.unique(np.concatenate([[t_eval[0]], breaks, [t_eval[-1]]]))
    x, out = np.zeros(2 * n), []
    for a, b in zip(edges[:-1], edges[1:]):
        last = b == edges[-1]
        sel = t_eval[(t_eval >= a) & ((t_eval < b) | last)]
        sol = solve_ivp(f, (a, b), x, method="DOP853", rtol=1e-12, atol=1e-15,
                        t_eval=sel if last else np.append(sel, b))
        out.append(sol.y.T[:len(sel)])
        x = sol.y[:, -1]
    return np.vstack(out)[:, :n]


@settings(max_examples=max(3, settings.default.max_examples // 8))   # solve_ivp: ~0.5 s each
@given(factors=factors("quarter car"), shape=st.sampled_from(["haversine", "half-sine"]),
       h=st.floats(0.02, 0.1), length=st.floats(0.5, 3.0), v=st.floats(2.0, 12.0))
def test_smooth_bumps_converge_as_dt_squared(factors, shape, h, length, v):
    """Smooth shapes are sampled every dt and joined linearly: the error against the exact
    smooth road falls by 4 when dt halves (2 ms -> 1 ms)."""
    m = build("quarter car", factors)
    x0, t_end = 0.5, 2.0
    prof = (bl.roads.haversine if shape == "haversine" else bl.roads.half_sine)(h, length,
                                                                                 x0=x0)
    t0, t1 = x0 / v, (x0 + length) / v

    def r(t):
        return np.array([prof.height(np.array([v * t]))[0]]) if t0 < t < t1 else np.zeros(1)

    def rd(t):
        return np.array([prof.slope(np.array([v * t]))[0] * v]) if t0 < t < t1 else \
            np.zeros(1)
    t = np.arange(int(round(t_end / 2e-3)) + 1) * 2e-3
    ref = ivp_reference(m, r, rd, t, [t0, t1])
    errors = []
    for dt in (2e-3, 1e-3):
        res = bl.simulate(m, bl.roads.wheel_inputs(m, profile=prof, speed=v, t_end=t_end,
                                                   dt=dt), t_end=t_end, dt=dt,
                          outputs=list(m.coordinates), check_tyres=False)
        q = res.to_numpy()[::int(round(2e-3 / dt))]
        errors.append(np.abs(q - ref).max() / np.abs(ref).max())
    assert errors[1] > 1e-9                   # the sampling error, well above round-off
    assert 3.0 < errors[0] / errors[1] < 5.0, errors
