"""Quiet blocks (bumplib.quiet): road sweeps that skip the blocks which cannot change the
reduced metrics equal the reference loop to 1e-10 — steps, rectangles, kinks between grid
points, road-rate outputs, initial states — and fall back to evaluating every block where
the modal envelope does not apply (a defective or unstable model).  Issue 22."""
import numpy as np
import pandas as pd
import pytest
from fast_paths import RTOL, full_car, scaled_layout

import bumplib as bl
from bumplib import quiet, reducers
from bumplib.road_batch import grid_road_knots, road_batch
from bumplib.scan_plan import ScanPlan
from bumplib.simulation import simulate_reference

OUTPUTS = ["Z_ddot", "Z_a_ddot", "theta_dot", "tyre_1L"]
REDUCERS = {"peak": "peak", "max": "max", "min": "min", "rms": "rms", "die_out": "die_out",
            "late": reducers.die_out_time(0.2)}


@pytest.fixture(scope="module")
def car():
    return full_car()


@pytest.fixture
def spy(monkeypatch):
    """Counts the chunks reduced by quiet.reduce_rows and the quiet blocks it evaluated."""
    calls = []
    real = quiet.reduce_rows

    def counting(plan, road, wants, z0=None):
        calls.append(road.shape[0])
        return real(plan, road, wants, z0)
    monkeypatch.setattr(quiet, "reduce_rows", counting)
    return calls


def reference_metrics(model, road, outputs, t_end, dt, x0=None):
    """Each case of a road batch through the plain reference loop, reduced densely."""
    fns = reducers.reducer_functions(REDUCERS)
    rows = []
    for b in range(road.shape[0]):
        knots = grid_road_knots(road, b, model.inputs)
        ref = simulate_reference(model, knots, t_end=t_end, dt=dt, outputs=outputs, x0=x0,
                                 check_tyres=False)
        t = ref.index.to_numpy()
        Y = ref.to_numpy()[None]
        rows.append({k: v[0] for k, v in reducers.reduce_columns(fns, outputs, Y, t).items()}
                    | {"_y": ref})
    return rows


def check_against_reference(res, ref, outputs, dt):
    for i, r in enumerate(ref):
        for name in outputs:
            y = r["_y"][name].to_numpy()
            for red in ("peak", "max", "min", "rms"):
                key = f"{name}_{red}"
                scale = max(np.abs(y).max(), 1e-300)
                assert abs(res.loc[i, key] - r[key]) <= RTOL * scale, (i, key)
            for red, frac in (("die_out", 0.05), ("late", 0.2)):
                key = f"{name}_{red}"
                got, want = res.loc[i, key], r[key]
                if np.isnan(want):
                    assert np.isnan(got), (i, key)
                elif got != want:   # only a sample within rounding of the threshold may flip
                    a = np.abs(y)
                    k = int(round(max(got, want) / dt))
                    assert abs(a[k] - frac * a.max()) <= RTOL * a.max(), (i, key, got, want)


@pytest.mark.parametrize("x0", [None, "moving"])
def test_quiet_sweep_equals_reference_with_steps_kinks_and_road_rates(car, spy, x0):
    """Trapezoids with off-grid steps, rectangles (steps: damper impulses) and half-sines
    at speeds that put every kink between grid points; a tyre force (it feels ṙ); long
    quiet stretches; an initial state that decays freely from t = 0."""
    left, right = scaled_layout(1.0, 1.0)
    left = left + bl.roads.half_sine(0.05, 1.3, x0=14.0)
    cases = pd.DataFrame({"speed": [5.123, 7.77, 11.01], "left_scale": [1.0, 0.6, 1.3],
                          "right_scale": [0.9, 1.2, 0.5]})
    t_end, dt = 5.0, 1e-3
    if x0 == "moving":
        x0 = np.zeros(16)
        x0[[0, 8, 9]] = [0.02, 0.1, -0.3]
    res = bl.sweep(car, cases, outputs=OUTPUTS, reducer=REDUCERS, t_end=t_end, dt=dt,
                   left=left, right=right, x0=x0, workers=1, check_tyres=False, chunk=4)
    assert spy == [1, 2]                      # both chunks took the quiet path
    road = road_batch(car, left, right, speed=cases.speed.to_numpy(), t_end=t_end, dt=dt,
                      left_scale=cases.left_scale.to_numpy(),
                      right_scale=cases.right_scale.to_numpy())
    check_against_reference(res, reference_metrics(car, road, OUTPUTS, t_end, dt, x0),
                            OUTPUTS, dt)


def test_most_quiet_blocks_are_skipped_and_the_rest_are_exact(car):
    """Over the Viet Dung semi-sine road the envelope skips most quiet blocks; every
    statistic still equals the dense evaluation of all blocks."""
    from bumplib.papers import viet_dung_2025 as vd
    from bumplib.scan import rows_state, scan_outputs
    model = bl.models.viet_dung_2025.build(bl.load_params("viet_dung_2025"))
    prof = vd.road_profiles("semi-sine")
    cols = ["Z_ddot", "Z_a_ddot"]
    plan = ScanPlan.for_model(model, 1e-3, cols)
    road = road_batch(model, prof["left"], prof["right"], speed=bl.kmh(np.array([25., 40.])),
                      t_end=8.0, block=plan.L)
    stats = quiet.reduce_rows(plan, road, [("peak", "sumsq", ("over", 0.05))] * 2)
    Y = scan_outputs(plan, road)
    for q in range(2):
        y = Y[:, :, q]
        np.testing.assert_allclose(stats[q]["peak"], np.abs(y).max(1), rtol=RTOL)
        np.testing.assert_allclose(stats[q]["sumsq"], (y ** 2).sum(1), rtol=RTOL)
    # how many quiet blocks the envelope lets through (the benchmark's workload: few)
    state = rows_state(plan, road)
    act = quiet._active_blocks(state, road, 2, state.nb, plan.L)
    c = state.C[~act]
    E = quiet.modal_envelope(plan).of(c)
    b = np.nonzero(~act)[0]
    through = (E > np.abs(Y).max(1)[b]).any(axis=1).mean()
    assert act.mean() < 0.6 and through < 0.2, (act.mean(), through)


def test_envelope_bounds_the_free_response(car):
    plan = ScanPlan.for_model(car, 1e-3, OUTPUTS)
    env = quiet.modal_envelope(plan)
    assert env is not None
    rng = np.random.default_rng(5)
    c = rng.normal(size=(50, plan.ns)) * np.r_[np.full(8, 0.01), np.full(8, 0.3)]
    E = env.of(c)
    Cy = plan.Cy[0]
    x = c.copy()
    worst = np.zeros_like(E)
    for _ in range(4 * plan.L):
        worst = np.maximum(worst, np.abs(x @ Cy.T))
        x = x @ plan.Phi[0].T
    assert np.all(worst <= E)
    assert np.all(worst >= 0.05 * E)          # and it is not a useless bound


def critically_damped(c_factor=1.0):
    """A mass on a spring and damper to the road; c_factor = 1: critically damped, so the
    state matrix has one eigenvalue twice with one eigenvector (defective)."""
    m, k = 300.0, 2.0e4
    c = c_factor * 2 * np.sqrt(k * m)
    return bl.LinearModel([[m]], [[c]], [[k]], [[k]], [[c]], ["z"], ["r"],
                          input_positions={"r": (0.0, None)}, name="critically damped")


@pytest.mark.parametrize("c_factor", [1.0, 1.0 + 1e-13])
def test_defective_or_nearly_defective_models_take_the_dense_path(spy, c_factor):
    model = critically_damped(c_factor)
    plan = ScanPlan.for_model(model, 1e-3, ["z_ddot"])
    assert quiet.modal_envelope(plan) is None                  # cond(V) > COND_LIMIT
    prof = bl.roads.trapezoid(0.05, 0.5, 0.3, initial_step=0.01, x0=1.0)
    cases = pd.DataFrame({"speed": [3.3, 6.1]})
    res = bl.sweep(model, cases, outputs=["z_ddot"], reducer=["peak", "rms"], t_end=3.0,
                   profile=prof, workers=1)
    assert spy == []                           # declined: every block evaluated
    for i, V in enumerate(cases.speed):
        knots = bl.roads.wheel_inputs(model, profile=prof, speed=V, t_end=3.0)
        y = simulate_reference(model, knots, t_end=3.0, outputs=["z_ddot"]).z_ddot
        assert res.z_ddot_peak[i] == pytest.approx(y.abs().max(), rel=RTOL)
        assert res.z_ddot_rms[i] == pytest.approx(np.sqrt((y ** 2).mean()), rel=RTOL)


def test_well_damped_single_mass_has_an_envelope():
    plan = ScanPlan.for_model(critically_damped(0.3), 1e-3, ["z_ddot"])
    assert quiet.modal_envelope(plan) is not None


def test_an_unstable_model_has_no_envelope(car):
    plan = ScanPlan.for_model(car, 1e-3, OUTPUTS)
    grow = ScanPlan(-plan.A[0], plan.B[0], np.linalg.inv(plan.Phi[0]), plan.G1[0],
                    plan.G2[0], plan.Cy[0], plan.Dy[0], plan.Dd[0], 1e-3, plan.L)
    assert quiet.modal_envelope(grow) is None


def test_a_reducer_of_your_own_gets_the_whole_series(car, spy):
    left, right = scaled_layout(1.0, 1.0)
    res = bl.sweep(car, {"speed": [6.0, 8.0]}, outputs=["Z_ddot"],
                   reducer={"peak": "peak", "p2p": lambda y, t: np.ptp(y, axis=1)},
                   t_end=3.0, left=left, right=right, workers=1)
    assert spy == []
    assert (res.Z_ddot_p2p >= res.Z_ddot_peak).all()


# --------------------------------------------------------------------------------------------
# the bump-design map (bumplib.bump_map) built on the quiet sweep

def test_bump_map_rows_are_the_sweeps_of_each_group():
    from bumplib import bump_map
    cars = bump_map.vehicles(["quarter_car", "singh_2023"])
    kw = dict(heights=[0.05, 0.1], lengths=[0.8, 2.0], speeds=[4.0, 9.0], t_end=3.0)
    with pytest.warns(bl.WheelLiftWarning, match="bump map: .* cases lift a wheel"):
        res = bump_map.bump_map(cars, workers=2, **kw)
    assert len(res) == 2 * 4 * 2 * 2 * 2 and list(res.columns) == [
        "vehicle", "shape", "length_m", "height_m", "speed_m_s", "body_acc_peak",
        "min_tyre_force_N", "wheels_lifting"]
    one = res[(res.vehicle == "singh_2023") & (res["shape"] == "haversine")
              & (res.length_m == 2.0) & (res.height_m == 0.05) & (res.speed_m_s == 9.0)]
    prof = bl.roads.haversine(0.05, 2.0, x0=1.0)
    knots = bl.roads.wheel_inputs(cars["singh_2023"], prof, prof, speed=9.0, t_end=3.0)
    y = simulate_reference(cars["singh_2023"], knots, t_end=3.0, outputs=["z_ddot"],
                           check_tyres=False).z_ddot
    assert one.body_acc_peak.item() == pytest.approx(y.abs().max(), rel=RTOL)
    with pytest.warns(bl.WheelLiftWarning):
        serial = bump_map.bump_map(cars, workers=1, **kw)  # forked or not: the same rows
    pd.testing.assert_frame_equal(serial, res)


def test_bump_map_refuses_unknown_shapes_and_bad_grids():
    from bumplib import bump_map
    cars = bump_map.vehicles(["quarter_car"])
    with pytest.raises(ValueError, match="unknown bump shape"):
        bump_map.bump_map(cars, shapes=["speed hump"], heights=[0.1], lengths=[1.0],
                          speeds=[5.0])
    with pytest.raises(ValueError, match="heights must be positive"):
        bump_map.bump_map(cars, heights=[-0.1], lengths=[1.0], speeds=[5.0])
