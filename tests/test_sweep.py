"""Fast paths of the simulator and the sweep API against the reference loop (issue 5).

Every fast path must match the plain first-order-hold loop (``simulate_reference``) to 1e-10
relative (per column, relative to the column's largest value), including rectangular bumps
(steps -> damper impulses), knots between grid points and steps at grid points.  No timing
assertions here: the speed is measured by ``benchmarks/simulate.py``.
"""
import os
import re
import warnings

import numpy as np
import pandas as pd
import pytest
from fast_paths import close, compare, full_car, scaled_layout

import bumplib as bl
from bumplib import workers
from bumplib.grid_road import grid_road
from bumplib.knots import Knots
from bumplib.road_batch import grid_road_knots, road_batch, simulate_roads
from bumplib.simulation import simulate_reference
from bumplib.stacks import model_stack, simulate_models


@pytest.fixture(scope="module")
def qc():
    return bl.models.quarter_car.build(bl.load_params("quarter_car"))


@pytest.fixture(scope="module")
def car():
    return full_car()


# --------------------------------------------------------------------------------------------
# bl.simulate (fast) against the reference loop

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


# --------------------------------------------------------------------------------------------
# batches of roads

def test_road_batch_equals_wheel_inputs_for_piecewise_linear_roads(car):
    speeds = np.array([30 / 3.6, 7.1234, 9.87654])
    cl, cr = np.array([1.0, 0.7, 1.2]), np.array([1.0, 1.1, 0.5])
    left, right = scaled_layout(1.0, 1.0)
    road = road_batch(car, left, right, speed=speeds, left_scale=cl, right_scale=cr,
                         t_end=3.0)
    outs = ["Z_ddot", "Z_a_ddot", "q_1L", "q_2R", "tyre_1L"]
    Y = simulate_roads(car, road, outs)
    assert Y.shape == (3, 3001, len(outs))
    for b in range(3):
        knots = bl.roads.wheel_inputs(car, *scaled_layout(cl[b], cr[b]), speed=speeds[b],
                                      t_end=3.0)
        ref = simulate_reference(car, knots, t_end=3.0, outputs=outs, check_tyres=False)
        close(Y[b], ref)


def test_road_batch_half_sines_exact_for_its_own_knots(car):
    vd_left = bl.roads.sequence(bl.roads.half_sine(0.1, 2.0).components[0].shape,
                                [10.0, 22.0])
    vd_right = bl.roads.sequence(bl.roads.half_sine(0.15, 2.0).components[0].shape,
                                 [15.0, 27.0])
    speeds = np.array([30 / 3.6, 8.1, 9.3])
    road = road_batch(car, vd_left, vd_right, speed=speeds, right_scale=[1, 0.5, 1.3],
                         t_end=5.0)
    outs = ["Z_ddot", "Z_a_ddot"]
    Y = simulate_roads(car, road, outs)
    for b in range(3):
        own = grid_road_knots(road, b, car.inputs)
        close(Y[b], simulate_reference(car, own, t_end=5.0, outputs=outs))
        # wheel_inputs also puts knots on the other wheels' breakpoints: O(dt²) apart
        right = bl.roads.sequence(
            bl.roads.half_sine(0.15 * [1, 0.5, 1.3][b], 2.0).components[0].shape,
            [15.0, 27.0])
        knots = bl.roads.wheel_inputs(car, vd_left, right, speed=speeds[b], t_end=5.0)
        close(Y[b], simulate_reference(car, knots, t_end=5.0, outputs=outs), rtol=1e-4)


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
    road = road_batch(car, left, right, speed=speeds, left_scale=cl, right_scale=cr,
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
    road = road_batch(car, far, far, speed=[5.0, 6.0], t_end=2.0)
    assert road.rows.X.shape == (0, road.rows.L)
    assert np.all(simulate_roads(car, road, ["Z_ddot"]) == 0.0)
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
    road = road_batch(car, vd, right, speed=speeds, t_end=t_end, x_start=1.0)
    assert np.all(road.s0[:, 0] > 0)                      # the run starts on a bump
    outs = ["tyre_1L", "Z_1L_ddot", "Z_2R_ddot", "Z_a_ddot"]
    x0 = np.random.default_rng(5).normal(size=16) * 1e-3
    Y = simulate_roads(car, road, outs, x0=x0)
    for b in range(3):
        own = grid_road_knots(road, b, car.inputs)
        close(Y[b], simulate_reference(car, own, t_end=t_end, outputs=outs, x0=x0,
                                         check_tyres=False))


def test_simulate_roads_with_initial_state(car):
    left, right = scaled_layout(1.0, 1.0)
    road = road_batch(car, left, right, speed=[7.0, 8.0], t_end=2.0)
    x0 = np.random.default_rng(3).normal(size=16) * 1e-2
    Y = simulate_roads(car, road, ["Z", "Z_dot", "Z_a_ddot"], x0=x0)
    for b, V in enumerate([7.0, 8.0]):
        knots = bl.roads.wheel_inputs(car, left, right, speed=V, t_end=2.0)
        ref = simulate_reference(car, knots, t_end=2.0, outputs=["Z", "Z_dot", "Z_a_ddot"],
                                   x0=x0)
        close(Y[b], ref)


# --------------------------------------------------------------------------------------------
# batches of parameter sets

def test_parameter_batch_matches_each_model(qc):
    p0 = bl.load_params("quarter_car")
    rng = np.random.default_rng(4)
    psets = [p0.replace(k_s=p0["k_s"] * f1, c_t=p0["c_t"] * f2)
             for f1, f2 in rng.uniform(0.5, 1.5, (4, 2))]
    knots = bl.roads.wheel_inputs(qc, profile=bl.roads.rectangle(0.05, 0.3, x0=1.0003),
                                  speed=7.1234, t_end=2.0)
    road = grid_road(Knots.of(qc, knots, 1e-3), 2000, 1e-3)
    outs = ["z_s_ddot", "tyre_force", "suspension_deflection", "z_s_dot"]
    # the model's own system, for full sets (as here) or only the changed columns
    stack = model_stack(qc, psets, outs)
    changed = model_stack(qc, pd.DataFrame({k: [p[k] for p in psets] for k in ("k_s", "c_t")}),
                          outs)
    for a in ("M", "C", "K", "B_r", "B_rdot", "gravity"):
        # bit-equal by construction: the same lambdified function of the same numbers
        np.testing.assert_array_equal(getattr(stack, a), getattr(changed, a))
    Y = simulate_models(stack, road, outs)
    for b, p in enumerate(psets):
        one = bl.models.quarter_car.build(p)
        close(Y[b], simulate_reference(one, knots, t_end=2.0, outputs=outs, check_tyres=False))
        # the preload of each set, as its own model has it
        assert stack.outputs["tyre_force"].static[b] == pytest.approx(
            one.outputs["tyre_force"].static, rel=1e-12)
    close(simulate_models(stack, road, outs, models=[3, 1]).reshape(-1, 4),
          Y[[3, 1]].reshape(-1, 4), rtol=1e-12)


def test_parameter_sweep_keeps_outputs_added_to_the_model():
    """An output added with add_output (not part of the system) is the same in every set."""
    m = bl.models.quarter_car.build(bl.load_params("quarter_car")).replace(name="qc")
    m.add_output("lift", q=[1.0, 0.0], q_dot=[0.0, 0.5])
    knots = bl.roads.wheel_inputs(m, profile=bl.roads.half_sine(0.05, 1.0, x0=0.5),
                                  speed=5.0, t_end=2.0)
    res = bl.sweep(m, {"k_s": [1.5e4, 2.5e4]}, outputs=["lift"], reducer="max", t_end=2.0,
                   road=knots, check_tyres=False, workers=1)
    for k_s, got in zip([1.5e4, 2.5e4], res["lift_max"]):
        other = bl.models.quarter_car.build(m.params.replace(k_s=k_s))
        other.add_output("lift", q=[1.0, 0.0], q_dot=[0.0, 0.5])
        one = bl.simulate(other, knots, t_end=2.0, outputs=["lift"], check_tyres=False)
        assert got == pytest.approx(one["lift"].max(), rel=1e-10)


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
    cases = bl.sweeps.grid(k_s=[15e3, 25e3], c_s=[1000.0, 2000.0])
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
    """The module docstring's way to build the model on the workers, with the built-in
    map standing in for client.map: a function that builds model and profiles and sweeps
    one piece with workers=1; the pieces, concatenated, equal one sweep."""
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
    monkeypatch.setattr(workers, "can_fork", lambda: False)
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
        road_batch(car, prof, prof, speed=[30.0, 100.0], t_end=1.0)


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
    t = threading.Thread(target=lambda: seen.append(workers.can_fork()))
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
