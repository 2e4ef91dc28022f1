"""Fast paths of the simulator and the sweep API against the reference loop (issue 5).

Every fast path must match the plain first-order-hold loop (``simulate_reference``) to 1e-10
relative (per column, relative to the column's largest value), including rectangular bumps
(steps -> damper impulses), knots between grid points and steps at grid points.  No timing
assertions here: the speed is measured by ``benchmarks/simulate.py``.
"""
import importlib
import os
import re
import warnings

import numpy as np
import pandas as pd
import pytest

import bumplib as bl

S = importlib.import_module("bumplib.simulate")
SW = importlib.import_module("bumplib.sweeps")

RTOL = 1e-10


def close(a, b, rtol=RTOL):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    scale = np.maximum(np.abs(b).max(axis=0), 1e-300)
    err = (np.abs(a - b).max(axis=0) / scale).max()
    assert err <= rtol, f"relative error {err:.3g} > {rtol:g}"


@pytest.fixture(scope="module")
def qc():
    return bl.models.quarter_car.build(bl.load_params("quarter_car"))


def full_car():
    """8-DoF car + seat (Viet Dung 2025 Tab. 1 values) written directly in numpy."""
    Mb, Jx, Jy, ma, mu = 1650.0, 600.0, 3000.0, 100.0, 45.0
    ks, cs, kt, ct, ka, ca = 18e3, 1500.0, 220e3, 800.0, 1200.0, 2500.0
    a1, a2, b1, b2, rx, ry = 1.3, 1.5, 0.92, 0.94, 0.65, 0.3
    n = 8
    K, C = np.zeros((n, n)), np.zeros((n, n))
    for w, (x, y) in enumerate([(-a1, -b1), (-a1, b2), (a2, -b1), (a2, b2)]):
        g = np.zeros(n)
        g[[0, 1, 2, 3 + w]] = [1, x, y, -1]
        K += ks * np.outer(g, g)
        C += cs * np.outer(g, g)
        K[3 + w, 3 + w] += kt
        C[3 + w, 3 + w] += ct
    g = np.zeros(n)
    g[[0, 1, 2, 7]] = [-1, rx, ry, 1]
    K += ka * np.outer(g, g)
    C += ca * np.outer(g, g)
    B_r, B_rd = np.zeros((n, 4)), np.zeros((n, 4))
    for w in range(4):
        B_r[3 + w, w], B_rd[3 + w, w] = kt, ct
    model = bl.LinearModel(
        np.diag([Mb, Jy, Jx, mu, mu, mu, mu, ma]), C, K, B_r, B_rd,
        ["Z", "theta", "phi", "Z_1L", "Z_1R", "Z_2L", "Z_2R", "Z_a"],
        ["q_1L", "q_1R", "q_2L", "q_2R"],
        input_positions={"q_1L": (0.0, "left"), "q_1R": (0.0, "right"),
                         "q_2L": (2.8, "left"), "q_2R": (2.8, "right")})
    model.add_output("tyre_1L", q=-kt * np.eye(n)[3], q_dot=-ct * np.eye(n)[3],
                     r=kt * np.eye(4)[0], r_dot=ct * np.eye(4)[0])
    return model


@pytest.fixture(scope="module")
def car():
    return full_car()


# --------------------------------------------------------------------------------------------
# the blocked scan itself

@pytest.mark.parametrize("shape", [(6, 6), (3, 6, 6)])
def test_linear_scan_matches_loop(shape):
    rng = np.random.default_rng(0)
    F = rng.normal(size=shape)
    F /= 1.05 * np.abs(np.linalg.eigvals(F)).max(axis=-1)[..., None, None]   # stable
    w = rng.normal(size=(3, 777, 6))
    x0 = rng.normal(size=(3, 6))
    X = S.linear_scan(F, w, x0)
    ref = np.empty_like(X)
    ref[:, 0] = x0
    Fb = np.broadcast_to(F, (3, 6, 6))
    for k in range(777):
        ref[:, k + 1] = np.einsum("bij,bj->bi", Fb, ref[:, k]) + w[:, k]
    close(X.reshape(-1, 6), ref.reshape(-1, 6))


def test_recursion_equals_reference_loop():
    rng = np.random.default_rng(1)
    Phi = np.eye(4) + 0.01 * rng.normal(size=(4, 4))
    u = rng.normal(size=(3000, 4))
    close(S.recursion(Phi, u, np.ones(4)), S.recursion_reference(Phi, u, np.ones(4)))


# --------------------------------------------------------------------------------------------
# bl.simulate (fast) against the reference loop

def compare(model, knots, t_end, dt=1e-3, outputs=None, x0=None):
    with np.errstate(all="ignore"):
        fast = bl.simulate(model, knots, t_end=t_end, dt=dt, outputs=outputs, x0=x0,
                           check_tyres=False)
        ref = S.simulate_reference(model, knots, t_end=t_end, dt=dt, outputs=outputs, x0=x0,
                                   check_tyres=False)
    assert list(fast.columns) == list(ref.columns)
    # bit-equal by construction: both indexes are np.arange(n_steps + 1) * dt
    np.testing.assert_array_equal(fast.index, ref.index)
    close(fast, ref)
    return fast


def test_rectangle_bump_between_grid_points(qc):
    road = bl.roads.rectangle(0.05, 0.3, x0=1.0003)          # steps off the grid
    knots = bl.roads.wheel_inputs(qc, profile=road, speed=7.1234, t_end=2.0)
    res = compare(qc, knots, 2.0)
    compare(qc, knots, 2.0, outputs=["z_u_dot", "tyre_force"])
    # the damper impulse: the wheel velocity jumps at the step, the state does not spike
    assert res["z_u_dot"].abs().max() > 0.1


def test_steps_on_grid_and_sparse_knots(qc):
    knots = pd.DataFrame({"r": [0.0, 0.0, 0.05, 0.05, 0.02, 0.0, 0.0, -0.01]},
                         index=[0.0, 0.1, 0.1, 0.5, 0.7777, 1.2, 1.30035, 1.30035])
    compare(qc, knots, 2.0)
    compare(qc, knots, 2.0, dt=2e-3, outputs=["z_s_ddot", "r"])
    compare(qc, knots, 2.0, dt=5e-3, x0=[0.01, -0.02, 0.3, 0.1])


def test_knots_starting_late_and_ending_early(qc):
    knots = pd.DataFrame({"r": [0.0, 0.01, 0.01, 0.05]}, index=[0.3, 0.3, 0.6000005, 0.9])
    compare(qc, knots, 1.5)
    compare(qc, knots, 1.5, dt=5e-3)


def test_full_car_trapezoids_and_half_sines(car):
    left = bl.roads.trapezoid(0.1, 0.8, 0.4, initial_step=0.02, x0=3.1)
    right = bl.roads.half_sine(0.15, 2.0, x0=5.3) + bl.roads.rectangle(0.05, 0.5, x0=9.0)
    knots = bl.roads.wheel_inputs(car, left, right, speed=6.789, t_end=3.0)
    compare(car, knots, 3.0)
    compare(car, knots, 3.0, outputs=["Z_ddot", "Z_a_ddot", "phi", "tyre_1L"])


def rough_knots(model, t_end, dt=1e-3, seed=6):
    """Knots of a rough road on every wheel (each track a random walk, 1 mm steps)."""
    t = np.arange(int(round(t_end / dt)) + 1) * dt
    walk = np.cumsum(np.random.default_rng(seed).normal(size=(t.size, 4)), axis=0) * 1e-3
    return pd.DataFrame(walk, index=t, columns=model.inputs)


@pytest.mark.parametrize("road, joint", [("rough", True), ("bumps", False)])
def test_one_road_all_inputs_in_one_product_or_one_per_input(car, road, joint, monkeypatch):
    """The single-road scan multiplies all wheels' samples at once on a rough road and
    wheel by wheel over separate bumps; both are exact."""
    if road == "rough":
        knots = rough_knots(car, 1.5)
    else:
        knots = bl.roads.wheel_inputs(car, bl.roads.half_sine(0.1, 2.0, x0=2.0),
                                      bl.roads.half_sine(0.15, 2.0, x0=6.0), speed=8.0,
                                      t_end=1.5, dt=1e-3)
    chosen, decide = [], S._all_inputs_at_once

    def spy(act):
        chosen.append(decide(act))
        return chosen[-1]
    monkeypatch.setattr(S, "_all_inputs_at_once", spy)
    compare(car, knots, 1.5, outputs=["Z_ddot", "Z_a_ddot", "theta_dot", "tyre_1L"])
    assert chosen == [joint]


# --------------------------------------------------------------------------------------------
# batches of roads

def scaled_layout(c_left, c_right):
    left = bl.roads.trapezoid(0.1 * c_left, 0.8, 0.4, initial_step=0.02 * c_left, x0=3.0) + \
        bl.roads.rectangle(0.06 * c_left, 0.5, x0=8.0)
    right = bl.roads.trapezoid(0.15 * c_right, 0.8, 0.4, initial_step=0.02 * c_right,
                               x0=4.5)
    return left, right


def test_road_batch_equals_wheel_inputs_for_piecewise_linear_roads(car):
    speeds = np.array([30 / 3.6, 7.1234, 9.87654])
    cl, cr = np.array([1.0, 0.7, 1.2]), np.array([1.0, 1.1, 0.5])
    left, right = scaled_layout(1.0, 1.0)
    road = SW.road_batch(car, left, right, speed=speeds, left_scale=cl, right_scale=cr,
                         t_end=3.0)
    outs = ["Z_ddot", "Z_a_ddot", "q_1L", "q_2R", "tyre_1L"]
    Y = SW.simulate_roads(car, road, outs)
    assert Y.shape == (3, 3001, len(outs))
    for b in range(3):
        knots = bl.roads.wheel_inputs(car, *scaled_layout(cl[b], cr[b]), speed=speeds[b],
                                      t_end=3.0)
        ref = S.simulate_reference(car, knots, t_end=3.0, outputs=outs, check_tyres=False)
        close(Y[b], ref)


def test_road_batch_half_sines_exact_for_its_own_knots(car):
    vd_left = bl.roads.sequence(bl.roads.half_sine(0.1, 2.0).components[0].shape,
                                [10.0, 22.0])
    vd_right = bl.roads.sequence(bl.roads.half_sine(0.15, 2.0).components[0].shape,
                                 [15.0, 27.0])
    speeds = np.array([30 / 3.6, 8.1, 9.3])
    road = SW.road_batch(car, vd_left, vd_right, speed=speeds, right_scale=[1, 0.5, 1.3],
                         t_end=5.0)
    outs = ["Z_ddot", "Z_a_ddot"]
    Y = SW.simulate_roads(car, road, outs)
    for b in range(3):
        own = SW.grid_road_knots(road, b, car.inputs)
        close(Y[b], S.simulate_reference(car, own, t_end=5.0, outputs=outs))
        # wheel_inputs also puts knots on the other wheels' breakpoints: O(dt²) apart
        right = bl.roads.sequence(
            bl.roads.half_sine(0.15 * [1, 0.5, 1.3][b], 2.0).components[0].shape,
            [15.0, 27.0])
        knots = bl.roads.wheel_inputs(car, vd_left, right, speed=speeds[b], t_end=5.0)
        close(Y[b], S.simulate_reference(car, knots, t_end=5.0, outputs=outs), rtol=1e-4)


@pytest.mark.parametrize("block", [8, 64])
def test_road_batch_samples_are_the_profile_heights(car, block):
    """Block rows (angle addition for sinusoids, the shape's own h otherwise) hold exactly
    the heights at the grid times, also for bumps cut by t = 0 or t_end, for bumps that
    share a block (block = 8) and for sinusoids of two wavenumbers on one track."""
    R = bl.roads
    hav = R.haversine(0.08, 1.2).components[0].shape
    left = (R.sequence(hav, [0.3, 1.6, 2.9]) + R.half_sine(0.06, 0.5, x0=4.3)  # two k
            + R.flat_top(0.07, 0.4, 0.5, x0=5.0) + R.circular_arc(0.05, 1.0, x0=7.0))
    right = R.sequence(R.half_sine(0.1, 0.9).components[0].shape, [0.5, 1.45, 6.2]) + \
        R.rectangle(0.04, 0.33, x0=4.0001)
    speeds = np.array([5.0, 6.1234, 8.7654])
    cl, cr = np.array([1.0, 0.6, 1.3]), np.array([0.9, 1.0, 1.2])
    t_end, dt, x_start = 1.3, 1e-3, 0.45                        # cuts bumps at both ends
    road = SW.road_batch(car, left, right, speed=speeds, left_scale=cl, right_scale=cr,
                         t_end=t_end, x_start=x_start, block=block)
    t = np.arange(road.n_steps + 1) * dt
    for b, V in enumerate(speeds):
        for j, (_, a, side, prof) in enumerate(R.wheel_tracks(car, left, right)):
            c = cl[b] if side == "left" else cr[b]
            want = prof.height(x_start + V * t - a, side="right") * c
            np.testing.assert_allclose(road.s[b, :, j], want, rtol=0, atol=1e-15)
    # point lookups and the dense form agree
    rows = road.rows
    bb, kk, jj = np.meshgrid(range(3), range(0, road.n_steps + 1, 7), range(4),
                             indexing="ij")
    # bit-equal by construction: both read the same stored samples, no arithmetic
    np.testing.assert_array_equal(rows.values(bb.ravel(), kk.ravel(), jj.ravel()),
                                  road.s[bb.ravel(), kk.ravel(), jj.ravel()])


def test_sweep_of_roads_whose_bumps_lie_beyond_t_end(car):
    """No block rows at all: the car stays at rest, the peak is +0.0, no lift."""
    far = bl.roads.half_sine(0.1, 2.0, x0=500.0)
    road = SW.road_batch(car, far, far, speed=[5.0, 6.0], t_end=2.0)
    assert road.rows.X.shape == (0, road.rows.L)
    assert np.all(SW.simulate_roads(car, road, ["Z_ddot"]) == 0.0)
    vd = bl.models.viet_dung_2025.build(bl.load_params("viet_dung_2025"))   # with gravity
    res = bl.sweep(vd, {"speed": [5.0, 6.0]}, outputs=["Z_ddot"], t_end=2.0, left=far,
                   right=far)
    assert not np.any(np.signbit(res["Z_ddot_peak"]))
    assert np.all(res["Z_ddot_peak"] == 0.0) and np.all(res["wheels_lifting"] == "")


@pytest.mark.parametrize("t_end", [2.0, 2.495])       # N + 1 = 2496 = 39 blocks of 64
def test_block_rows_with_road_rate_outputs(car, t_end):
    """Tyre forces and wheel accelerations feel ṙ directly: central differences across
    block edges, kinks between grid points and both ends of the run."""
    vd = bl.roads.sequence(bl.roads.half_sine(0.1, 0.7).components[0].shape, [0.9, 1.62])
    right = bl.roads.rectangle(0.04, 0.33, x0=2.0001) + bl.roads.haversine(0.05, 0.6, x0=3.1)
    speeds = np.array([5.0, 6.25, 7.777])
    road = SW.road_batch(car, vd, right, speed=speeds, t_end=t_end, x_start=1.0)
    assert np.all(road.s0[:, 0] > 0)                      # the run starts on a bump
    outs = ["tyre_1L", "Z_1L_ddot", "Z_2R_ddot", "Z_a_ddot"]
    x0 = np.random.default_rng(5).normal(size=16) * 1e-3
    Y = SW.simulate_roads(car, road, outs, x0=x0)
    for b in range(3):
        own = SW.grid_road_knots(road, b, car.inputs)
        close(Y[b], S.simulate_reference(car, own, t_end=t_end, outputs=outs, x0=x0,
                                         check_tyres=False))


def test_block_rows_merge_sums_shared_blocks_and_checks_order():
    L, B, m, nb = 4, 2, 2, 3
    X = np.arange(16.0).reshape(4, L)
    rows = S.BlockRows.merge(L, B, m, nb, [(np.array([1, 0]), np.array([0, 0]),
                                            np.array([2, 2]), X[:2]),
                                           (np.array([1, 1]), np.array([0, 1]),
                                            np.array([2, 0]), X[2:])])
    assert rows.X.shape == (3, L)
    dense = rows.dense((B, nb * L - 1, m))
    # bit-equal by construction: integer-valued floats, one addition per shared block
    np.testing.assert_array_equal(dense[1, 8:11, 0], (X[0] + X[2])[:3])
    np.testing.assert_array_equal(dense[0, 8:11, 0], X[1][:3])
    np.testing.assert_array_equal(dense[1, 0:4, 1], X[3])
    with pytest.raises(ValueError, match="sorted"):
        S.BlockRows(L, B, m, nb, [1, 0], [0, 0], [0, 0], X[:2])


def test_outputs_reduced_in_cache_sized_groups_equal_the_whole_batch(car):
    left, right = scaled_layout(1.0, 1.0)
    vd = bl.roads.sequence(bl.roads.half_sine(0.1, 2.0).components[0].shape, [4.0, 9.0])
    road = SW.road_batch(car, vd, right, speed=[6.0, 7.0, 8.0, 9.0, 10.0], t_end=2.5)
    plan = S._plan(car, 1e-3, ["Z_ddot", "Z_a_ddot"])
    whole = S._scan_rows(plan, road)
    got = np.full(whole.shape, np.nan)

    def consume(b0, b1, y):
        got[b0:b1] = y
    S._scan_rows(plan, road, consume=consume, cache_bytes=1.0)    # one road per group
    # not bit-equal: a BLAS kernel with FMA may round a row differently when the product
    # has a different number of rows (BLAS promises nothing else), so 1e-12 relative
    close(got.reshape(-1, 2), whole.reshape(-1, 2), rtol=1e-12)
    dense = S.GridRoad(road.s.copy(), road.dt, road.rdot_end, road.events)
    close(whole.reshape(-1, 2), S.scan_outputs(plan, dense).reshape(-1, 2), rtol=1e-12)


def test_simulate_roads_with_initial_state(car):
    left, right = scaled_layout(1.0, 1.0)
    road = SW.road_batch(car, left, right, speed=[7.0, 8.0], t_end=2.0)
    x0 = np.random.default_rng(3).normal(size=16) * 1e-2
    Y = SW.simulate_roads(car, road, ["Z", "Z_dot", "Z_a_ddot"], x0=x0)
    for b, V in enumerate([7.0, 8.0]):
        knots = bl.roads.wheel_inputs(car, left, right, speed=V, t_end=2.0)
        ref = S.simulate_reference(car, knots, t_end=2.0, outputs=["Z", "Z_dot", "Z_a_ddot"],
                                   x0=x0)
        close(Y[b], ref)


# --------------------------------------------------------------------------------------------
# batches of parameter sets

def test_parameter_batch_matches_each_model(qc):
    system = bl.models.quarter_car.system()
    p0 = bl.load_params("quarter_car")
    rng = np.random.default_rng(4)
    psets = [p0.replace(k_s=p0["k_s"] * f1, c_t=p0["c_t"] * f2)
             for f1, f2 in rng.uniform(0.5, 1.5, (4, 2))]
    knots = bl.roads.wheel_inputs(qc, profile=bl.roads.rectangle(0.05, 0.3, x0=1.0003),
                                  speed=7.1234, t_end=2.0)
    road = SW._road_from_knots(qc, knots, 2000, 1e-3)
    outs = ["z_s_ddot", "tyre_force", "suspension_deflection"]
    plan = SW.plan_stack(SW.model_stack(system, psets, outs), 1e-3, outs)
    Y = SW.simulate_models(plan, road)
    for b, p in enumerate(psets):
        ref = S.simulate_reference(bl.models.quarter_car.build(p), knots, t_end=2.0,
                                   outputs=outs, check_tyres=False)
        close(Y[b], ref)


# --------------------------------------------------------------------------------------------
# the sweep API

def test_sweep_roads_tidy_frame_equals_single_runs(car):
    left, right = scaled_layout(1.0, 1.0)
    cases = pd.DataFrame({"speed": [6.0, 7.5, 9.0], "left_scale": [1.0, 0.8, 1.1]})
    res = bl.sweep(car, cases, outputs=["Z_ddot", "Z_a_ddot"],
                   reducer=["peak", "rms", "die_out"], t_end=3.0, left=left, right=right,
                   workers=1, progress=False)
    assert list(res.columns) == ["speed", "left_scale", "Z_ddot_peak", "Z_ddot_rms",
                                 "Z_ddot_die_out", "Z_a_ddot_peak", "Z_a_ddot_rms",
                                 "Z_a_ddot_die_out"]
    for i, row in cases.iterrows():
        knots = bl.roads.wheel_inputs(car, *scaled_layout(row.left_scale, 1.0),
                                      speed=row.speed, t_end=3.0)
        one = bl.simulate(car, knots, t_end=3.0, outputs=["Z_ddot"])["Z_ddot"]
        assert res.loc[i, "Z_ddot_peak"] == pytest.approx(one.abs().max(), rel=1e-10)
        assert res.loc[i, "Z_ddot_rms"] == pytest.approx(np.sqrt((one**2).mean()), rel=1e-10)
        late = one.index[one.abs() > 0.05 * one.abs().max()][-1]
        assert res.loc[i, "Z_ddot_die_out"] == pytest.approx(late)


def test_sweep_parameters_and_grid(qc):
    cases = SW.grid(k_s=[15e3, 25e3], c_s=[1000.0, 2000.0])
    knots = bl.roads.wheel_inputs(qc, profile=bl.roads.half_sine(0.05, 1.0, x0=0.5),
                                  speed=5.0, t_end=2.0)
    res = bl.sweep(qc, cases, outputs=["z_s_ddot"], reducer={"peak": "peak",
                                                             "p2p": lambda y, t: np.ptp(y, 1)},
                   t_end=2.0, road=knots, workers=1, chunk=3)
    assert list(res.columns) == ["k_s", "c_s", "z_s_ddot_peak", "z_s_ddot_p2p",
                                 "min_tyre_force_N", "wheels_lifting"]
    p0 = bl.load_params("quarter_car")
    for _, row in res.iterrows():
        m = bl.models.quarter_car.build(p0.replace(k_s=row.k_s, c_s=row.c_s))
        one = bl.simulate(m, knots, t_end=2.0, outputs=["z_s_ddot", "tyre_force"])
        assert row.z_s_ddot_peak == pytest.approx(one.z_s_ddot.abs().max(), rel=1e-10)
        assert row.z_s_ddot_p2p == pytest.approx(np.ptp(one.z_s_ddot), rel=1e-10)
        # the static preload of each parameter set, plus the dynamic minimum
        total = m.outputs["tyre_force"].static + one.tyre_force.min()
        assert row.min_tyre_force_N == pytest.approx(total, rel=1e-10)
        assert row.wheels_lifting == ""


def test_sweep_reports_wheel_lift_as_simulate_does(qc):
    prof = bl.roads.haversine(0.08, 1.0, x0=1.0)
    speeds = np.array([1.0, 3.0, 6.0, 9.0, 12.0])       # lifts from 9 m/s on
    with pytest.warns(bl.WheelLiftWarning, match=r"cases lift a wheel \(r;"):
        res = bl.sweep(qc, {"speed": speeds}, outputs=["z_s"], t_end=3.0, profile=prof)
    for V, row in zip(speeds, res.itertuples()):
        knots = bl.roads.wheel_inputs(qc, profile=prof, speed=V, t_end=3.0)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", bl.WheelLiftWarning)
            one = bl.simulate(qc, knots, t_end=3.0, outputs=["tyre_force"])
        lift = one.attrs["wheel_lift"]
        assert (row.wheels_lifting == "r") == bool(lift)
        total = qc.outputs["tyre_force"].static + one.tyre_force.min()
        assert row.min_tyre_force_N == pytest.approx(total, rel=1e-9)
    assert res.wheels_lifting.tolist().count("r") not in (0, len(speeds))   # both kinds
    quiet = bl.sweep(qc, {"speed": speeds}, outputs=["z_s"], t_end=3.0, profile=prof,
                     check_tyres=False)
    assert list(quiet.columns) == ["speed", "z_s_peak"]


def test_sweep_speeds_and_parameters_together(qc):
    cases = pd.DataFrame({"speed": [4.0, 4.0, 6.0], "k_s": [15e3, 25e3, 25e3]})
    prof = bl.roads.trapezoid(0.05, 0.3, 0.2, x0=0.7)
    res = bl.sweep(qc, cases, outputs=["z_s"], reducer="max", t_end=2.0, profile=prof,
                   workers=1)
    p0 = bl.load_params("quarter_car")
    for _, row in res.iterrows():
        m = bl.models.quarter_car.build(p0.replace(k_s=row.k_s))
        knots = bl.roads.wheel_inputs(m, profile=prof, speed=row.speed, t_end=2.0)
        one = bl.simulate(m, knots, t_end=2.0, outputs=["z_s"])["z_s"]
        assert row.z_s_max == pytest.approx(one.max(), rel=1e-10)


def test_sweep_in_pieces_as_the_dask_recipe_equals_one_sweep():
    """The module docstring's recipe for a cluster, with the built-in map standing in
    for client.map: pieces built from a factory inside the mapped function, then concat."""
    from bumplib.papers import viet_dung_2025 as vd
    cases = bl.sweeps.grid(speed=bl.kmh(np.array([20.0, 25.0, 30.0])), scale=[0.5, 1.0])

    def run(piece):
        car = bl.models.viet_dung_2025.build(bl.load_params("viet_dung_2025"))  # model_factory()
        prof = vd.road_profiles("semi-sine")
        return bl.sweep(car, piece, outputs=["Z_a_ddot"], reducer="peak", t_end=4.0,
                        left=prof["left"], right=prof["right"], workers=1)

    pieces = [cases.iloc[i:i + 4] for i in range(0, len(cases), 4)]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bl.WheelLiftWarning)
        joined = pd.concat(list(map(run, pieces)), ignore_index=True)
        whole = run(cases)
    pd.testing.assert_frame_equal(joined, whole)


def test_sweep_in_two_processes_equals_one(car):
    left, right = scaled_layout(1.0, 1.0)
    cases = pd.DataFrame({"speed": np.linspace(5, 10, 9)})
    kw = dict(outputs=["Z_a_ddot"], t_end=2.0, left=left, right=right, chunk=2)
    one = bl.sweep(car, cases, workers=1, **kw)
    two = bl.sweep(car, cases, workers=2, **kw)
    pd.testing.assert_frame_equal(one, two, rtol=1e-12)


def test_sweep_in_threads_where_fork_is_missing(car, monkeypatch):
    left, right = scaled_layout(1.0, 1.0)
    cases = pd.DataFrame({"speed": np.linspace(5, 10, 7)})
    kw = dict(outputs=["Z_a_ddot"], t_end=2.0, left=left, right=right, chunk=2)
    one = bl.sweep(car, cases, workers=1, **kw)
    monkeypatch.setattr(SW, "_fork_ok", lambda: False)
    pd.testing.assert_frame_equal(one, bl.sweep(car, cases, workers=2, **kw), rtol=1e-12)


def test_an_error_in_a_worker_process_reaches_the_caller(car):
    left, right = scaled_layout(1.0, 1.0)
    cases = pd.DataFrame({"speed": np.linspace(5, 10, 8)})

    def fails_late(y, t):                     # only the second half runs in the child
        if y.shape[0] and os.getpid() != parent:
            raise RuntimeError("reducer failed in the child")
        return y.max(axis=1)
    parent = os.getpid()
    with pytest.raises(RuntimeError, match="reducer failed in the child"):
        bl.sweep(car, cases, outputs=["Z_a_ddot"], reducer=fails_late, t_end=1.0, left=left,
                 right=right, chunk=2, workers=2)


def test_sweep_long_format_without_reducer(qc):
    res = bl.sweep(qc, {"speed": [5.0, 6.0]}, outputs=["z_s"], reducer=None, t_end=1.0,
                   profile=bl.roads.half_sine(0.05, 1.0, x0=0.2))
    assert list(res.columns) == ["speed", "t", "z_s", "min_tyre_force_N",
                                 "wheels_lifting"] and len(res) == 2 * 1001
    assert (res.groupby("speed").min_tyre_force_N.nunique() == 1).all()   # one per case


def test_sweep_errors_say_what_to_do(qc, car):
    prof = bl.roads.half_sine(0.05, 1.0)
    # a model built from matrices (or changed with replace) has no system to re-evaluate
    with pytest.raises(ValueError, match=r"'k_s'\] are not road settings.*no symbolic "
                                         r"system.*build\(params\)"):
        bl.sweep(qc.replace(K=2 * qc.K), {"speed": [5.0], "k_s": [1e4]}, outputs=["z_s"],
                 t_end=1.0, profile=prof)
    with pytest.raises(ValueError, match="neither road settings"):
        bl.sweep(qc, {"speed": [5.0], "k_x": [1e4]}, outputs=["z_s"], t_end=1.0,
                 profile=prof)
    with pytest.raises(KeyError, match="unknown output"):
        bl.sweep(qc, {"speed": [5.0]}, outputs=["nope"], t_end=1.0, profile=prof)
    with pytest.raises(ValueError, match="unknown reducer"):
        bl.sweep(qc, {"speed": [5.0]}, outputs=["z_s"], reducer="median", t_end=1.0,
                 profile=prof)
    with pytest.raises(ValueError, match="road layout"):
        bl.sweep(qc, {"speed": [5.0]}, outputs=["z_s"], t_end=1.0)
    with pytest.raises(ValueError, match="km/h"):
        SW.road_batch(car, prof, prof, speed=[30.0, 100.0], t_end=1.0)


def test_blas_thread_control_restores():
    before = S.set_blas_threads(1)
    S.set_blas_threads(before[0] if before else 1)
    with SW.blas_threads(1):
        pass
    after = S.set_blas_threads(before[0] if before else 1)
    assert after == before or not before


def test_fast_path_still_warns_on_wheel_lift(qc):
    knots = bl.roads.wheel_inputs(qc, profile=bl.roads.rectangle(0.05, 0.3, x0=1.0003),
                                  speed=7.1234, t_end=2.0)
    with pytest.warns(bl.WheelLiftWarning, match="tensile"):
        bl.simulate(qc, knots, t_end=2.0, outputs=["z_s"])


def test_random_knots_with_steps_on_and_off_the_grid(qc):
    rng = np.random.default_rng(5)
    done = 0
    while done < 10:
        n = int(rng.integers(1, 15))
        t = np.sort(np.round(rng.uniform(0, 1.2, n), int(rng.integers(2, 6))))
        t = np.sort(np.r_[t, rng.choice(t, size=min(2, n), replace=False)] if n > 2 else t)
        same = t[1:] == t[:-1]
        if np.any(same[1:] & same[:-1]):
            continue
        knots = pd.DataFrame({"r": rng.normal(size=t.size) * 0.02}, index=t)
        for dt in (1e-3, 2.5e-4, 3e-3):
            compare(qc, knots, 0.999 if dt == 3e-3 else 1.0, dt=dt)
        done += 1


def test_step_a_rounding_error_off_the_grid_is_an_impulse(qc):
    # 31 * 1e-4 = 0.0031000000000000003: the step at 0.0031 s is put on that grid time
    knots = pd.DataFrame({"r": [0.0, 0.0, 0.05, 0.05]}, index=[0.0, 0.0031, 0.0031, 0.02])
    res = compare(qc, knots, 0.05, dt=1e-4)
    jump = res["z_u_dot"].loc[0.0031000000000000003] - res["z_u_dot"].iloc[30]
    m_u, c_t = bl.load_params("quarter_car")["m_u"], bl.load_params("quarter_car")["c_t"]
    assert jump == pytest.approx(c_t * 0.05 / m_u, rel=1e-6)   # damper impulse c_t Δr / m_u


def test_a_w_reducer_equals_comfort_rms(qc):
    prof = bl.roads.half_sine(0.05, 1.0, x0=1.0)
    res = bl.sweep(qc, {"speed": [5.0]}, outputs=["z_s_ddot"], reducer="a_w", t_end=5.0,
                   profile=prof)
    knots = bl.roads.wheel_inputs(qc, profile=prof, speed=5.0, t_end=5.0)
    one = bl.simulate(qc, knots, t_end=5.0, outputs=["z_s_ddot"])["z_s_ddot"]
    assert res.loc[0, "z_s_ddot_a_w"] == pytest.approx(bl.comfort.rms(one, weighting="Wk"),
                                                       rel=1e-9)


# --------------------------------------------------------------------------------------------
# issue 17: no shared state between calls, our own messages for bad arguments

def test_two_different_sweeps_in_four_threads_equal_their_serial_results(qc):
    """Each sweep holds its own job (the Dask recipe runs sweeps in worker threads): two
    different models, layouts and outputs, four threads at once, each equal to its serial
    run — including a sweep that itself runs its chunks on two threads."""
    import threading

    car8 = bl.models.viet_dung_2025.build(bl.load_params("viet_dung_2025"))
    prof = bl.papers.viet_dung_2025.road_profiles("semi-sine")
    hump = bl.roads.half_sine(0.08, 0.5, x0=2.0)
    speeds = bl.kmh(np.linspace(10, 50, 24))
    runs = {
        "car": lambda w: bl.sweep(car8, {"speed": speeds}, outputs=["Z_ddot", "Z_a_ddot"],
                                  t_end=4.0, left=prof["left"], right=prof["right"], chunk=8,
                                  workers=w),
        "quarter car": lambda w: bl.sweep(qc, {"speed": speeds[::-1]}, outputs="z_s_ddot",
                                          reducer=["peak", "rms"], t_end=3.0, profile=hump,
                                          chunk=8, workers=w),
    }
    with pytest.warns(bl.WheelLiftWarning):      # (both layouts lift wheels)
        serial = {k: f(1) for k, f in runs.items()}
    got, errors = {}, []

    def go(i):
        key = ("car", "quarter car")[i % 2]
        try:
            got[i] = (key, runs[key](2 if i >= 2 else 1))
        except Exception as e:                     # noqa: BLE001 - reported below
            errors.append(e)
    threads = [threading.Thread(target=go, args=(i,)) for i in range(4)]
    with warnings.catch_warnings():              # (the warnings module is not thread-safe)
        warnings.simplefilter("ignore", bl.WheelLiftWarning)
        for th in threads:
            th.start()
        for th in threads:
            th.join()
    assert not errors, errors
    assert len(got) == 4
    for key, res in got.values():
        pd.testing.assert_frame_equal(res, serial[key], rtol=1e-12, atol=0)


def test_sweep_forks_only_from_the_main_thread(monkeypatch):
    import threading

    seen = []
    t = threading.Thread(target=lambda: seen.append(SW._fork_ok()))
    t.start()
    t.join()
    assert seen == [False]


def test_changing_a_profile_after_a_sweep_changes_the_next_sweep(qc):
    """The knot template is cached by the profile's components, not the Profile object."""
    prof = bl.roads.half_sine(0.05, 1.0, x0=0.5)
    kw = dict(outputs=["z_s"], reducer="rms", t_end=3.0, check_tyres=False)
    one = bl.sweep(qc, {"speed": [5.0]}, profile=prof, **kw)["z_s_rms"].iloc[0]
    prof.components.extend(bl.roads.rectangle(0.05, 0.5, x0=5.0).components)
    two = bl.sweep(qc, {"speed": [5.0]}, profile=prof, **kw)["z_s_rms"].iloc[0]
    fresh = bl.sweep(qc, {"speed": [5.0]}, profile=bl.roads.Profile(list(prof.components)),
                     **kw)
    assert two == fresh["z_s_rms"].iloc[0] and abs(two / one - 1) > 0.1


def test_sweep_argument_errors_are_ours(qc):
    hump = bl.roads.half_sine(0.05, 1.0, x0=0.5)
    kw = dict(t_end=1.0, profile=hump)
    cases = {"speed": [5.0, 6.0]}
    # one name is one output, not its letters
    res = bl.sweep(qc, cases, outputs="z_s", check_tyres=False, **kw)
    assert list(res.columns) == ["speed", "z_s_peak"]
    with pytest.raises(ValueError, match=r"reducer 'bad' returned shape \(2, 1001\) for 2 "
                                         r"runs.*one value per run"):
        bl.sweep(qc, cases, outputs=["z_s"], reducer={"bad": lambda y, t: y}, **kw)
    with pytest.raises(ValueError, match=r"returned shape \(\)"):
        bl.sweep(qc, cases, outputs=["z_s"], reducer={"bad": lambda y, t: 1.0}, **kw)
    with pytest.raises(TypeError, match="returned str, not numbers"):
        bl.sweep(qc, cases, outputs=["z_s"], reducer={"bad": lambda y, t: "x"}, **kw)
    with pytest.raises(ValueError, match=r"x0 must hold the 2n = 4 initial values"):
        bl.sweep(qc, cases, outputs=["z_s"], x0=[0.0, 0.0, 0.0], **kw)
    with pytest.raises(ValueError, match="x0 contains NaN"):
        bl.sweep(qc, cases, outputs=["z_s"], x0=[np.nan, 0.0, 0.0, 0.0], **kw)
    with pytest.raises(TypeError, match="column names"):
        bl.sweep(qc, cases, outputs=[1, 2], **kw)


def test_sweep_warns_when_dt_misses_the_fastest_mode(qc):
    hump = bl.roads.half_sine(0.05, 1.0, x0=0.5)
    with pytest.warns(bl.TimeStepWarning, match=r"11.9 Hz, mostly z_u.*dt <= 0.0084 s"):
        bl.sweep(qc, {"speed": [5.0]}, outputs=["z_s"], t_end=2.0, dt=0.02, profile=hump,
                 check_tyres=False)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        bl.sweep(qc, {"speed": [5.0]}, outputs=["z_s"], t_end=2.0, dt=0.005, profile=hump,
                 check_tyres=False)


def test_parameter_sweeps_check_every_set(qc):
    """What from_system checks for one parameter set, a parameter sweep checks for all of
    them before any work: one warning per implausible parameter (counting the sets), a
    singular set named by its case, and dt against the stiffest set's fastest mode."""
    hump = bl.roads.half_sine(0.05, 1.0, x0=0.5)
    kw = dict(outputs=["z_s"], t_end=1.0, profile=hump, check_tyres=False)
    with pytest.warns(bl.PlausibilityWarning) as rec:
        bl.sweep(qc, {"speed": 5.0, "m_s": [400.0, 4e5, 3e5]}, **kw)   # speed broadcast
    text = [str(w.message) for w in rec]
    assert len(text) == 2
    assert re.search(r"'m_s' is, in 2 of 3 parameter sets \(e.g. 4e\+05 kg\), above 1e\+05 "
                     r"kg.*in g instead of kg", text[0])
    assert re.search(r"in 2 of 3 parameter sets \(e.g. case 1\) a natural frequency 0.0354 "
                     r"Hz \(mostly z_s\) is below", text[1])
    with pytest.raises(bl.ParameterError, match=r"case 1: the stiffness matrix K is singular"
                                                r".*k_s = 0"):
        bl.sweep(qc, {"speed": 5.0, "k_s": [2e4, 0.0]}, **kw)
    with pytest.warns(bl.TimeStepWarning, match="dt = 0.005 s"):
        bl.sweep(qc, {"speed": 5.0, "k_t": [2e5, 2e6]}, dt=0.005, **kw)
