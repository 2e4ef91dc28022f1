"""Tests of the COMSOL 8-DoF full car with seat (seed 001, notebook 02)."""
import numpy as np
import pandas as pd
import pytest
import sympy as sm

import bumplib as bl
from bumplib.lagrange import t
from bumplib.models import comsol_full_car as cfm
from bumplib.papers import comsol_full_car as cf

PAPER = "comsol_full_car"
SPEED = bl.kmh(36)  # Sec. I-D: 36 km/h


def test_heave_and_wheel_equations_printed_correctly(errata_diff):
    for label in ("Eq. (1) heave", "Eq. (4) Z_u1", "Eq. (7) Z_u4"):
        assert label not in set(errata_diff["equation"])
    assert set(errata_diff["equation"]) == {"Eq. (2) pitch", "Eq. (3) roll", "Eq. (5) Z_u2",
                                      "Eq. (6) Z_u3", "Eq. (8) seat"}


def test_matrices_symmetric_and_definite(model):
    for name in ("M", "C", "K"):
        A = getattr(model, name)
        assert np.allclose(A, A.T, rtol=1e-12, atol=1e-9), f"{name} is not symmetric"
    assert np.linalg.eigvalsh(model.M).min() > 0
    assert np.linalg.eigvalsh(model.K).min() > -1e-6 * np.abs(model.K).max()
    assert np.linalg.eigvalsh(model.C).min() > -1e-6 * np.abs(model.C).max()
    assert np.allclose(model.B_rdot, 0.0)  # no tyre damping in Eqs (4)-(7)


def _by_hand():
    """Roll equation and front-left wheel equation written from the free-body forces."""
    s = cfm.system()
    p = s.symbols
    Z, th, Ph, u1, u2, u3, u4, u5 = s.coordinates
    d1, d2, d3, d4 = s.inputs
    D = lambda f: f.diff(t)  # noqa: E731
    geo = {1: (p["a"], -p["c"]), 2: (p["a"], p["d"]), 3: (-p["b"], -p["c"]),
           4: (-p["b"], p["d"]), 5: (p["e"], p["f"])}
    us = {1: u1, 2: u2, 3: u3, 4: u4, 5: u5}
    # force of element i on the body (up +): spring and damper between body point and mass
    force = {i: p[f"K_s{i}"] * (us[i] - Z - x * th - y * Ph)
             + p[f"C_s{i}"] * D(us[i] - Z - x * th - y * Ph) for i, (x, y) in geo.items()}
    roll = p["I_xx"] * Ph.diff(t, 2) - sum(y * force[i] for i, (_, y) in geo.items())
    wheel2 = p["m_2"] * u2.diff(t, 2) + force[2] - p["K_t2"] * (d2 - u2)
    pitch = p["I_yy"] * th.diff(t, 2) - sum(x * force[i] for i, (x, _) in geo.items())
    return {"Phi": roll, "Z_u2": wheel2, "theta": pitch}


@pytest.mark.parametrize("coord", ["Phi", "Z_u2", "theta"])
def test_derivation_matches_free_body_forces(coord):
    derived = cfm.system().equation(coord)
    assert sm.simplify(sm.expand(derived - _by_hand()[coord])) == 0


def test_calibrated_residual_and_local_minimum(params):
    """The stored calibration (TOML) still gives its residual and is a local minimum."""
    res = cf.residuals(params, SPEED)
    cost = float((res**2).sum() / 2)
    assert cost == pytest.approx(0.50644, abs=2e-3)
    assert len(res) == 16
    for name in ("h_rect", "L_rect", "h_sine", "L_sine", "K_s5"):
        for fac in (0.95, 1.05):
            p2 = cf.with_values(params, {name: params[name] * fac})
            assert float((cf.residuals(p2, SPEED)**2).sum() / 2) > cost - 1e-4, name
    lo = cf.CALIBRATED["C_s5"][0]
    assert params["C_s5"] == pytest.approx(lo, rel=1e-3)  # seat damping ends at its bound


def test_roads(params):
    r = cf.single_bump("rect", params, x0=2.0)
    assert r.height(np.array([1.99, 2.0 + params["L_rect"] / 2]))[1] == pytest.approx(
        params["h_rect"])
    assert r.height(np.array([1.99]))[0] == 0.0
    s = cf.single_bump("sine", params, x0=0.0)
    assert s.height(np.array([params["L_sine"] / 2]))[0] == pytest.approx(params["h_sine"])
    cont = cf.continuous_bumps("sine", params, x0=0.0)
    n = int(params["n_cont"])
    pitch = params["period_ratio_cont"] * params["L_sine"]
    tops = np.array([k * pitch + params["L_sine"] / 2 for k in range(n)])
    assert np.allclose(cont.height(tops), params["h_sine"])
    assert cont.height(np.array([n * pitch + params["L_sine"] / 2]))[0] == 0.0
    with pytest.raises(ValueError, match="overlap"):
        cf.continuous_bumps("rect", params.replace(period_ratio_cont=0.5))
    with pytest.raises(ValueError, match="rect"):
        cf.single_bump("triangle", params)


def test_left_wheels_only_and_rear_delay(params, model):
    knots = bl.roads.wheel_inputs(model, left=cf.single_bump("rect", params),
                                  right=bl.roads.flat(), speed=SPEED, t_end=2.0, dt=1e-3)
    assert knots["Z_d1"].abs().max() == 0 and knots["Z_d3"].abs().max() == 0
    t_front = knots.index[(knots["Z_d2"] > 0).to_numpy()].min()
    t_rear = knots.index[(knots["Z_d4"] > 0).to_numpy()].min()
    assert t_rear - t_front == pytest.approx((params["a"] + params["b"]) / SPEED, abs=1e-9)


def test_unknown_parameter_refused(params):
    with pytest.raises(bl.ParameterError, match="unknown"):
        cfm.model_params({**params, "K_s6": 1.0})


def test_calibrate_one_unknown_stays_at_the_stored_optimum(params):
    values, res, sol = cf.calibrate(params, SPEED, names=("K_s5",), max_nfev=3)
    assert values["K_s5"] == pytest.approx(params["K_s5"], rel=0.05)
    assert float((res**2).sum() / 2) <= float((cf.residuals(params, SPEED)**2).sum() / 2) + 1e-6
    with pytest.raises(KeyError, match="calibrated unknown"):
        cf.with_values(params, {"M": 1.0})


def test_parameter_table_states_unit_and_basis_of_every_value(params):
    tab = cf.parameter_table(params)
    assert len(tab) == len(params)
    assert (tab["unit"] != "?").all(), tab.index[tab["unit"] == "?"].tolist()
    assert tab["basis"].str.strip().str.len().gt(0).all()
    assert set(tab.index[tab["calibrated"]]) == set(cf.FITTED)
    kind = {n: bl.assumptions.row("comsol_full_car", tab.loc[n, "assumption id"])["kind"]
            for n in tab.index}
    fitted = {n for n, k in kind.items() if k == "fitted"}
    assert fitted == set(cf.FITTED)  # the TOML cites a 'fitted' assumption for exactly these


def test_apparent_frequency_of_a_pure_harmonic_is_its_frequency():
    f, amp = 1.7, 0.01
    w = 2 * np.pi * f
    pk = pd.Series({"heave": amp, "heave_vel": w * amp, "pitch": amp, "pitch_rate": w * amp,
                    "roll": amp, "roll_rate": w * amp, "seat_disp": amp, "seat_acc": w**2 * amp})
    assert np.allclose(cf.apparent_frequencies(pk).to_numpy(), f)
    # the paper's rectangular pitch is 3.7 times "faster" than its heave (notebook Sec. 3)
    app = cf.apparent_frequencies(cf.published_peaks("rect"))
    assert app["pitch: theta_dot/theta"] / app["heave: Z_dot/Z"] == pytest.approx(3.746, abs=1e-3)


@pytest.mark.parametrize("a_peak, label", [(0.2, "excellent"), (1.0, "better than so-so"),
                                           (1.914, "worse than so-so"), (2.2, "terrible")])
def test_de_winkel_label(a_peak, label):
    assert cf.de_winkel_label(a_peak) == label


def test_car_samples_are_seeded_and_inside_the_plausible_ranges(params):
    """The Monte Carlo over the reconstructed car (issue 19): row 0 the nominal car, every
    value inside its assumption's range, the same draws on every run, b = wheelbase - a."""
    a = cf.car_samples(params, n=8)
    b = cf.car_samples(params, n=8)
    pd.testing.assert_frame_equal(a, b)
    assert a.iloc[0]["K_s1"] == params["K_s1"] and len(a) == 9
    for aid, keys in cf.CAR.items():
        lo, hi = bl.assumptions.bounds("comsol_full_car", aid)
        for k in keys:
            assert a[k].between(lo, hi).all(), k
    np.testing.assert_allclose(a["a"] + a["b"], cf.WHEELBASE)
    assert (a["K_s1"] == a["K_s2"]).all()                  # left = right (symmetric)


def test_jerk_reducer_is_comfort_jerk():
    t = np.arange(0, 2, 1e-3)
    y = np.vstack([np.sin(5 * t), np.sin(9 * t)])
    red = cf.jerk_reducer(200.0, 10.0)(y, t)
    for row, val in zip(y, red):
        expect = bl.comfort.jerk(bl.comfort.resample(pd.Series(row, index=t), 200.0),
                                 cutoff=10.0).abs().max()
        assert val == pytest.approx(expect)
