"""Verification of the exact simulator; every test here can fail."""
import math
import warnings
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import scipy.linalg as sla
from scipy.integrate import simpson, solve_ivp

import bumplib as bl
from bumplib.simulation import WheelLiftWarning, simulate_reference


@pytest.fixture(scope="module")
def qc():
    return bl.models.quarter_car.build(bl.load_params("quarter_car"))


def reference_ivp(model, r_fun, rdot_fun, t_eval, breaks=(), rtol=1e-12, atol=1e-14):
    """DOP853 on M q̈ = -C q̇ - K q + B_r r + B_rdot ṙ, restarted at input breakpoints."""
    n = len(model.coordinates)
    Minv = np.linalg.inv(model.M)

    def f(t, x):
        q, qd = x[:n], x[n:]
        r, rd = np.atleast_1d(r_fun(t)), np.atleast_1d(rdot_fun(t))
        return np.concatenate([qd, Minv @ (model.B_r @ r + model.B_rdot @ rd
                                           - model.C @ qd - model.K @ q)])

    edges = np.unique(np.concatenate([[t_eval[0]], list(breaks), [t_eval[-1]]]))
    x = np.zeros(2 * n)
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        last = b == edges[-1]
        sel = t_eval[(t_eval >= a) & ((t_eval < b) | last)]
        # evaluate the input strictly inside the segment: one-sided at its ends
        seg = lambda t, x, a=a, b=b: f(min(max(t, a + 1e-13), b - 1e-13), x)  # noqa: E731
        sol = solve_ivp(seg, (a, b), x, method="DOP853", rtol=rtol, atol=atol,
                        t_eval=np.append(sel, b) if not last else sel)
        out.append(sol.y.T[:len(sel)])
        x = sol.y[:, -1]
    X = np.vstack(out)
    acc = np.array([f(t, xx)[n:] for t, xx in zip(t_eval, X)])
    return X, acc


def half_sine_case(model, dt):
    V, H, L, x0 = 5.0, 0.08, 2.0, 1.0
    road = bl.roads.half_sine(H, L, x0=x0)
    knots = bl.roads.wheel_inputs(model, profile=road, speed=V, t_end=2.0, dt=dt)
    res = bl.simulate(model, knots, t_end=2.0, dt=dt)
    t0, t1 = x0 / V, (x0 + L) / V
    w = math.pi * V / L
    r = lambda t: H * math.sin(w * (t - t0)) if t0 < t < t1 else 0.0  # noqa: E731
    rd = lambda t: H * w * math.cos(w * (t - t0)) if t0 < t < t1 else 0.0  # noqa: E731
    return res, r, rd, (t0, t1)


def test_half_sine_against_dop853_and_second_order_convergence(qc):
    errors = []
    for dt in (1e-3, 5e-4):
        res, r, rd, breaks = half_sine_case(qc, dt)
        X, acc = reference_ivp(qc, r, rd, res.index.to_numpy(), breaks)
        ours = res[["z_s_ddot", "z_u_ddot"]].to_numpy()
        # compare away from the two slope kinks, where q̈ jumps (right limits differ)
        t = res.index.to_numpy()
        ok = np.min(np.abs(t[:, None] - np.array(breaks)), axis=1) > 1.5 * dt
        err = np.max(np.abs(ours[ok] - acc[ok]), axis=0) / np.max(np.abs(acc), axis=0)
        errors.append(err)
    assert np.all(errors[0] < 1e-3), errors[0]
    ratio = errors[0] / errors[1]
    assert np.all((ratio > 3.0) & (ratio < 5.0)), ratio  # O(dt²)


def test_trapezoid_is_exact(qc):
    V = 4.0
    road = bl.roads.trapezoid(0.06, ramp_length=0.4, plateau_length=0.8, x0=0.8)
    knots = bl.roads.wheel_inputs(qc, profile=road, speed=V, t_end=1.5, dt=1e-3)
    res = bl.simulate(qc, knots, t_end=1.5, dt=1e-3)
    xs = np.array([0.8, 1.2, 2.0, 2.4])
    ts = xs / V
    r = lambda t: float(road.height(np.array([V * t]))[0])  # noqa: E731
    rd = lambda t: float(road.slope(np.array([V * t]))[0]) * V  # noqa: E731
    X, acc = reference_ivp(qc, r, rd, res.index.to_numpy(), ts)
    err = np.max(np.abs(res[["z_s", "z_u"]].to_numpy() - X[:, :2])) / np.max(np.abs(X[:, :2]))
    assert err < 1e-9, err


def test_rectangular_bump_is_the_closed_form_impulse_solution(qc):
    """Step Δr at t_s: ż_u jumps by c_t Δr / m_u, then free decay to the new equilibrium."""
    H, V, t_s = 0.03, 5.0, 0.2
    road = bl.roads.rectangle(H, length=10.0, x0=V * t_s)
    knots = bl.roads.wheel_inputs(qc, profile=road, speed=V, t_end=1.0, dt=1e-3)
    res = bl.simulate(qc, knots, t_end=1.0, dt=1e-3)
    p = bl.load_params("quarter_car")
    jump = p["c_t"] * H / p["m_u"]
    assert res.loc[t_s, "z_u_dot"] == pytest.approx(jump, rel=1e-12)
    # closed form after the step: x(t) = x_eq + e^{A (t - t_s)} (x(t_s+) - x_eq)
    A = qc.state_matrix()
    q_eq = np.linalg.solve(qc.K, qc.B_r[:, 0] * H)
    x_eq = np.concatenate([q_eq, [0, 0]])
    x_plus = np.array([0.0, 0.0, 0.0, jump])
    for t in (0.25, 0.4, 0.9):
        x = x_eq + sla.expm(A * (t - t_s)) @ (x_plus - x_eq)
        got = res.loc[round(t, 3), ["z_s", "z_u", "z_s_dot", "z_u_dot"]].to_numpy()
        assert np.allclose(got, x, rtol=1e-9, atol=1e-12), (t, got, x)
    # before the bump nothing moves
    assert np.all(res.loc[:t_s - 1e-3, ["z_s", "z_u"]].to_numpy() == 0)


def test_breakpoints_between_grid_points_are_exact(qc):
    V = 3.7  # puts every breakpoint off the 1 ms grid
    road = bl.roads.trapezoid(0.05, 0.33, 0.51, x0=0.4113)
    fine = bl.simulate(qc, bl.roads.wheel_inputs(qc, profile=road, speed=V, t_end=1.2,
                                                 dt=1e-3), t_end=1.2, dt=1e-3)
    r = lambda t: float(road.height(np.array([V * t]))[0])  # noqa: E731
    rd = lambda t: float(road.slope(np.array([V * t]))[0]) * V  # noqa: E731
    ts = np.array([0.4113, 0.7413, 1.2513, 1.5813]) / V
    X, _ = reference_ivp(qc, r, rd, fine.index.to_numpy(), ts)
    err = np.max(np.abs(fine[["z_s", "z_u"]].to_numpy() - X[:, :2])) / np.max(np.abs(X[:, :2]))
    assert err < 1e-9, err


def test_energy_balance(qc):
    """Work done by the road = dissipated energy + change of stored energy."""
    V, dt = 4.0, 1e-4
    road = bl.roads.trapezoid(0.05, ramp_length=0.4, plateau_length=0.4, x0=0.4)
    kn = bl.roads.wheel_inputs(qc, profile=road, speed=V, t_end=0.6, dt=dt)
    res = bl.simulate(qc, kn, t_end=0.6, dt=dt)
    p = bl.load_params("quarter_car")
    t = res.index.to_numpy()
    zs, zu, vs, vu, r = (res[c].to_numpy() for c in ("z_s", "z_u", "z_s_dot", "z_u_dot", "r"))
    breaks = np.array([0.1, 0.2, 0.3, 0.4, 0.6])
    W = Dd = 0.0
    edges = np.concatenate([[0.0], breaks])
    for a, b in zip(edges[:-1], edges[1:]):
        i0, i1 = int(round(a / dt)), int(round(b / dt))
        # integrate over [a, b] with one-sided slopes: rebuild rdot of this segment
        seg_rdot = (r[i1] - r[i0]) / (b - a) if b - a > 0 else 0.0
        Fi = p["k_t"] * (r[i0:i1 + 1] - zu[i0:i1 + 1]) + p["c_t"] * (seg_rdot - vu[i0:i1 + 1])
        W += simpson(Fi * seg_rdot, x=t[i0:i1 + 1])
        Dd += simpson(p["c_s"] * (vs[i0:i1 + 1] - vu[i0:i1 + 1]) ** 2
                      + p["c_t"] * (vu[i0:i1 + 1] - seg_rdot) ** 2, x=t[i0:i1 + 1])
    E = lambda i: (0.5 * p["m_s"] * vs[i] ** 2 + 0.5 * p["m_u"] * vu[i] ** 2  # noqa: E731
                   + 0.5 * p["k_s"] * (zs[i] - zu[i]) ** 2 + 0.5 * p["k_t"] * (zu[i] - r[i]) ** 2)
    balance = W - (Dd + E(-1) - E(0))
    assert abs(balance) < 1e-6 * W, (W, Dd, E(-1), balance)


def test_one_dof_frequency_and_damping():
    m, k, c = 2.0, 800.0, 8.0
    model = bl.LinearModel([[m]], [[c]], [[k]], [[k]], [[c]], coordinates=["x"], inputs=["r"])
    fn = math.sqrt(k / m) / (2 * math.pi)
    zeta = c / (2 * math.sqrt(k * m))
    assert model.natural_frequencies_hz()[0] == pytest.approx(fn, rel=1e-12)
    modes = model.modes()
    assert modes.natural_hz[0] == pytest.approx(fn, rel=1e-12)
    assert modes.damping_ratio[0] == pytest.approx(zeta, rel=1e-12)
    assert modes.damped_hz[0] == pytest.approx(fn * math.sqrt(1 - zeta**2), rel=1e-12)
    # a free decay from the simulator has the same period
    knots = pd.DataFrame({"r": [0.0, 0.0]}, index=[0.0, 1.0])
    res = bl.simulate(model, knots, t_end=2.0, dt=1e-4, x0=[0.01, 0.0])
    x = res["x"].to_numpy()
    crossings = np.where(np.diff(np.sign(x)) != 0)[0]
    period = 2 * np.mean(np.diff(crossings)) * 1e-4
    assert period == pytest.approx(1 / (fn * math.sqrt(1 - zeta**2)), rel=2e-3)


def test_low_level_contract_from_design(qc):
    knots = pd.DataFrame({"r": [0, 0, 0.05, 0.05]}, index=[0.0, 1.0, 1.0, 3.0])
    res = bl.simulate(qc, knots, t_end=3.0, dt=1e-3)
    assert res.loc[0.999, "r"] == 0 and res.loc[1.0, "r"] == 0.05
    assert list(res.columns[:3]) == ["z_s", "z_s_dot", "z_s_ddot"]
    assert res.index.name == "t" and len(res) == 3001


def test_wheel_lift_warning_names_wheel_and_time(qc):
    road = bl.roads.rectangle(0.15, 0.5, x0=2.0)
    knots = bl.roads.wheel_inputs(qc, profile=road, speed=8.0, t_end=1.5)
    with pytest.warns(WheelLiftWarning, match=r"tyre force at r becomes tensile at t = ") as w:
        bl.simulate(qc, knots, t_end=1.5)
    # it names the line that called bl.simulate (this file), on every Python version
    assert {Path(x.filename).name for x in w} == {Path(__file__).name}
    with pytest.warns(WheelLiftWarning) as w:
        simulate_reference(qc, knots, t_end=1.5)
    assert {Path(x.filename).name for x in w} == {Path(__file__).name}
    gentle = bl.roads.haversine(0.01, 3.0, x0=2.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", WheelLiftWarning)
        bl.simulate(qc, bl.roads.wheel_inputs(qc, profile=gentle, speed=5.0, t_end=2.0),
                    t_end=2.0)


def test_bad_road_inputs_are_clear(qc):
    with pytest.raises(ValueError, match="missing \\['r'\\]"):
        bl.simulate(qc, pd.DataFrame({"x": [0.0]}, index=[0.0]), t_end=1.0)
    with pytest.raises(ValueError, match="non-decreasing"):
        bl.simulate(qc, pd.DataFrame({"r": [0.0, 0.1]}, index=[1.0, 0.5]), t_end=1.0)
    with pytest.raises(ValueError, match="whole number of steps"):
        bl.simulate(qc, pd.DataFrame({"r": [0.0]}, index=[0.0]), t_end=1.0005, dt=1e-3)
    with pytest.raises(ValueError, match="NaN"):
        bl.simulate(qc, pd.DataFrame({"r": [0.0, np.nan]}, index=[0.0, 1.0]), t_end=1.0)


def test_nonlinear_path_matches_linear_for_a_linear_system(qc):
    nl = bl.NonlinearModel(bl.models.quarter_car.system(), bl.load_params("quarter_car"))
    road = bl.roads.rectangle(0.02, 1.0, x0=1.0)
    knots = bl.roads.wheel_inputs(qc, profile=road, speed=5.0, t_end=1.0)
    lin = bl.simulate(qc, knots, t_end=1.0, dt=1e-3)
    non = bl.simulate(nl, knots, t_end=1.0, dt=1e-3)
    err = np.max(np.abs(lin["z_s"] - non["z_s"])) / np.max(np.abs(lin["z_s"]))
    assert err < 1e-6, err


def test_wheel_lift_events_are_kept_in_attrs(qc):
    road = bl.roads.rectangle(0.15, 0.5, x0=2.0)
    knots = bl.roads.wheel_inputs(qc, profile=road, speed=8.0, t_end=1.5)
    for run in (bl.simulate, simulate_reference):
        with pytest.warns(WheelLiftWarning):
            res = run(qc, knots, t_end=1.5)
        (ev,) = res.attrs["wheel_lift"]
        assert ev["wheel"] == "r" and ev["min_total_force_N"] < 0 < ev["static_force_N"]
        total = ev["static_force_N"] + res["tyre_force"]
        assert ev["t_first_s"] == pytest.approx(total.index[np.argmax(total.to_numpy() < 0)])


def test_nonlinear_path_has_named_outputs_and_skips_collinear_knots(qc):
    nl = bl.NonlinearModel(bl.models.quarter_car.system(), bl.load_params("quarter_car"))
    road = bl.roads.trapezoid(0.03, 0.5, 1.0, x0=1.0)
    knots = bl.roads.wheel_inputs(qc, profile=road, speed=5.0, t_end=1.5)
    lin = bl.simulate(qc, knots, t_end=1.5)
    non = bl.simulate(nl, knots, t_end=1.5)
    for col in ("tyre_force", "suspension_deflection"):
        err = np.max(np.abs(lin[col] - non[col])) / np.max(np.abs(lin[col]))
        assert err < 1e-6, (col, err)


# --------------------------------------------------------------------------------------------
# issue 17: no silent wrong result from the arguments

def test_a_time_step_that_misses_the_fastest_mode_warns(qc):
    """dt = 1 s on a car with an 11.9 Hz wheel hop gives 3 samples and a peak 70× too
    small: it warns, with the dt that resolves the mode; dt at the limit does not."""
    road = bl.roads.wheel_inputs(qc, profile=bl.roads.half_sine(0.08, 0.5, x0=2.0),
                                 speed=bl.kmh(20), t_end=3.0)
    with pytest.warns(bl.TimeStepWarning, match=r"quarter car: dt = 1 s does not resolve "
                                                r"the fastest mode \(11.9 Hz, mostly z_u\): "
                                                r"0.084 samples per period.*aliased.*Use dt "
                                                r"<= 0.0084 s") as rec:
        bl.simulate(qc, road, t_end=3.0, dt=1.0, check_tyres=False)
    assert rec[0].filename == __file__
    f_max = qc.fastest_mode()[0]
    assert f_max == pytest.approx(qc.natural_frequencies_hz().max(), rel=1e-12)
    with pytest.warns(bl.TimeStepWarning, match="6.7 samples per period"):
        simulate_reference(qc, road, t_end=3.0, dt=0.0125, check_tyres=False)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        bl.simulate(qc, road, t_end=3.0, dt=0.001, check_tyres=False)
        bl.simulate(qc, road, t_end=3.0, dt=0.008, check_tyres=False)   # 10.5 per period


def test_bad_initial_states_and_output_names_are_clear(qc):
    road = pd.DataFrame({"r": [0.0, 0.0]}, index=[0.0, 1.0])
    with pytest.raises(ValueError, match=r"x0 contains NaN or inf \(at \['z_s'\]\)"):
        bl.simulate(qc, road, t_end=1.0, x0=[np.nan, 0, 0, 0])
    with pytest.raises(ValueError, match=r"x0 contains NaN or inf \(at \['z_u_dot'\]\)"):
        simulate_reference(qc, road, t_end=1.0, x0=[0, 0, 0, np.inf])
    with pytest.raises(ValueError, match=r"x0 must hold the 2n = 4 initial values \[q, q̇\] "
                                         r"in the order \['z_s', 'z_u', 'z_s_dot', 'z_u_dot'\]"
                                         r"; got 3 value"):
        bl.simulate(qc, road, t_end=1.0, x0=[0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"shape \(2, 2\)"):
        bl.simulate(qc, road, t_end=1.0, x0=np.zeros((2, 2)))
    with pytest.raises(TypeError, match="x0 must be numbers"):
        bl.simulate(qc, road, t_end=1.0, x0=["a", 0, 0, 0])
    # one name is one column (not the letters 'z', '_', 's')
    assert list(bl.simulate(qc, road, t_end=1.0, outputs="z_s").columns) == ["z_s"]
    assert list(simulate_reference(qc, road, t_end=1.0, outputs="z_s").columns) == ["z_s"]
    with pytest.raises(TypeError, match="column names"):
        bl.simulate(qc, road, t_end=1.0, outputs=[0])
    at = bl.models.atepor_2020
    nl = at.build(bl.load_params("atepor_2020"))
    with pytest.raises(ValueError, match="x0 must hold the 2n = 4"):
        bl.simulate(nl, road.rename(columns={"r": "y"}), t_end=1.0, x0=[0.0])
