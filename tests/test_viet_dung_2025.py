"""Viet Dung 2025 8-DoF full car + seat: errata table, matrices, hand derivation, roads."""
import numpy as np
import pandas as pd
import pytest
import sympy as sm

import bumplib as bl
from bumplib.constants import STANDARD_GRAVITY
from bumplib.lagrange import t
from bumplib.liftoff import min_tyre_forces
from bumplib.models import viet_dung_2025 as vdm
from bumplib.papers import viet_dung_2025 as vd

PAPER = "viet_dung_2025"


def test_errata_diff_size(errata_diff):
    assert len(errata_diff) == 8  # two coefficients per legible wheel equation (Eq. (5) dampers)


def test_matrices_symmetric_and_definite(model):
    for name in ("M", "C", "K"):
        A = getattr(model, name)
        assert np.allclose(A, A.T), name
    assert np.linalg.eigvalsh(model.M).min() > 0
    assert np.linalg.eigvalsh(model.K).min() > 0      # tyres ground every mode
    assert np.linalg.eigvalsh(model.C).min() > -1e-9


def test_static_tyre_loads_sum_to_weight(model):
    p = bl.load_params("viet_dung_2025")
    total = sum(model.outputs[o].static for o in model.tyre_forces.values())
    mass = p["M"] + p["m_a"] + sum(p[f"m_{w}"] for w in vdm.WHEELS)
    assert total == pytest.approx(mass * STANDARD_GRAVITY, rel=1e-9)


def test_input_positions(model):
    assert model.input_positions == {"q_1L": (0.0, "left"), "q_1R": (0.0, "right"),
                                     "q_2L": (2.8, "left"), "q_2R": (2.8, "right")}


def test_body_equation_by_hand():
    """Heave equation written by hand from the forces of Eqs (1)-(4)."""
    s = vdm.system()
    p = s.symbols
    Z, th, ph, *wheels, Za = s.coordinates
    W = dict(zip(vdm.WHEELS, wheels))
    zs = vdm.corner_heights(Z, th, ph)
    d = lambda f: f.diff(t)  # noqa: E731
    susp = sum(p[f"K_{w}"] * (zs[w] - W[w]) + p[f"C_{w}"] * d(zs[w] - W[w]) for w in vdm.WHEELS)
    seat = p["K_a"] * (Za - zs["c"]) + p["C_a"] * d(Za - zs["c"])
    hand = p["M"] * Z.diff(t, 2) + susp - seat
    assert sm.simplify(s.equation("Z") - hand) == 0
    # roll: the right track (b_2) and the seat (r_y, left) enter with opposite signs
    roll = (p["J_x"] * ph.diff(t, 2)
            - sum(p["b_1"] * (p[f"K_{w}"] * (zs[w] - W[w]) + p[f"C_{w}"] * d(zs[w] - W[w]))
                  for w in ("1L", "2L"))
            + sum(p["b_2"] * (p[f"K_{w}"] * (zs[w] - W[w]) + p[f"C_{w}"] * d(zs[w] - W[w]))
                  for w in ("1R", "2R"))
            + p["r_y"] * seat)
    assert sm.simplify(s.equation("phi") - roll) == 0


def test_newton_reconstruction_equals_lagrange():
    s = vdm.system()
    for i, (c, e) in enumerate(vdm.newton_equations().items()):
        assert sm.simplify(sm.expand(e.lhs - e.rhs) - s.equations()[i]) == 0, c


def test_printed_forces_differ_only_in_dampers():
    good, bad = vdm.forces(), vdm.forces(printed=True)
    differ = sorted(k for k in good if sm.simplify(good[k] - bad[k]) != 0)
    assert differ == ["F_C1L", "F_C1R", "F_C2L", "F_C2R", "F_Ca"]


def test_roads_match_every_legible_printed_row(model):
    knots = {k: vd.road_inputs(model, k) for k in vd.KINDS}
    rows = vd.check_road_rows(knots)
    assert len(rows) > 80
    bad = rows[rows["max_error"] > 1e-4]
    assert bad.empty, bad


def test_road_check_can_fail(model):
    """A wrong speed shifts every bump: the printed rows then disagree."""
    knots = {k: vd.road_inputs(model, k, speed=8.0) for k in vd.KINDS}
    rows = vd.check_road_rows(knots)
    assert (rows["max_error"] > 1e-2).sum() > 20


def test_rear_delay_and_stagger(model):
    kn = vd.road_inputs(model, "rectangle")
    first = {c: kn.index[np.argmax(kn[c].to_numpy() > 0)] for c in kn.columns}
    assert first["q_1L"] == pytest.approx(1.2, abs=1e-9)
    assert first["q_1R"] == pytest.approx(1.8, abs=1e-9)
    assert first["q_2L"] - first["q_1L"] == pytest.approx(0.336, abs=1e-9)
    assert first["q_2R"] - first["q_1R"] == pytest.approx(0.336, abs=1e-9)


def test_bad_kind_message():
    with pytest.raises(ValueError, match="unknown bump kind"):
        vd.bump("sinus", "left")


def test_unilateral_equals_linear_while_in_contact(model):
    """Semi-sine bumps keep every tyre loaded, so the unilateral run is the linear one."""
    nl = vd.simulate_unilateral(model, "semi-sine", t_end=3.0)
    lin = bl.simulate(model, vd.road_inputs(model, "semi-sine", t_end=3.0), t_end=3.0)
    assert min_tyre_forces(model, nl).min() > 0
    for c in ("Z", "theta", "phi", "Z_a", "Z_1R"):
        # (the linear run samples the road at dt)
        assert np.max(np.abs(nl[c] - lin[c])) < 1e-4 * np.max(np.abs(lin[c])), c


def test_unilateral_tyre_never_pulls(model):
    nl = vd.simulate_unilateral(model, "rectangle", t_end=3.0)
    lin = bl.simulate(model, vd.road_inputs(model, "rectangle", t_end=3.0), t_end=3.0,
                      check_tyres=False)
    assert min_tyre_forces(model, lin).min() < -1000      # linear tyre pulls the wheel
    assert min_tyre_forces(model, nl).min() == pytest.approx(0.0, abs=1e-6)


def test_phone_kinematics_match_seat_mount(model):
    """body_point_acceleration's a_z at the seat mount (r_x ahead, r_y left) is Z_c''."""
    p = bl.load_params("viet_dung_2025")
    res = bl.simulate(model, vd.road_inputs(model, "semi-sine", t_end=2.5), t_end=2.5)
    a = vd.body_point_acceleration(res, x=p["r_x"], y=p["r_y"], h=0.0)
    assert np.max(np.abs(a["az"] - res["Z_c_ddot"])) < 1e-9 * np.max(np.abs(res["Z_c_ddot"]))
    assert np.max(np.abs(a["az"])) > 1.0                     # the bumps were actually crossed
    # a tilt alone reads as -g times the angle on the tilted axes (no motion, h = 0)
    still = res.assign(theta=0.01, phi=-0.02, theta_ddot=0.0, phi_ddot=0.0, Z_ddot=0.0)
    b = vd.body_point_acceleration(still, x=1.0, y=1.0, h=0.0, g=10.0)
    assert np.allclose(b["ax"], -0.1) and np.allclose(b["ay"], 0.2) and np.allclose(b["az"], 0.0)


def test_burst_count_counts_bursts():
    tt = np.arange(0, 8, 1e-3)
    bursts = sum(np.exp(-((tt - c) / 0.08) ** 2) for c in (1.2, 2.64, 4.08, 5.52))
    s = pd.Series(bursts * np.sin(2 * np.pi * 10 * tt), index=tt)
    assert vd.burst_count(s) == 4
    assert vd.burst_count(s.where(tt < 3.5, 0.0)) == 2


def test_max_wheel_acceleration():
    df = pd.DataFrame({f"Z_{w}_ddot": [0.0, k + 1.0] for k, w in enumerate(vdm.WHEELS)})
    df["Z_2R_ddot"] = [-9.0, 0.0]
    assert vd.max_wheel_acceleration(df) == 9.0


def test_unilateral_carries_the_state_to_an_off_grid_segment_end():
    """Issue 19: a bump edge between two output times ended a segment at the last output
    time before it, so the next segment started from a state of the past (0.8 % of the
    COMSOL car's heave).  Without lift-off the unilateral run is the linear one."""
    from bumplib.models import comsol_full_car as cfm
    from bumplib.papers import comsol_full_car as cf

    p = bl.load_params("comsol_full_car")
    m = cfm.build(p)
    prof = cf.single_bump("sine", p)            # 1.646 m at 10 m/s: edges off the 1 ms grid
    lin = cf.run(m, prof, 10.0, 2.0, 1e-3)
    nl = vd.simulate_unilateral(m, None, speed=10.0, t_end=2.0, dt=1e-3,
                                profiles={"left": prof, "right": bl.roads.Profile([])})
    assert min_tyre_forces(m, lin).min() > 0
    for c in ("Z", "theta", "Z_u5", "F_s2", "floor_FR_acc"):      # outputs too
        assert np.max(np.abs(nl[c] - lin[c])) < 1e-4 * np.max(np.abs(lin[c])), c


def test_valid_run_switches_to_unilateral_tyres_only_where_a_wheel_lifts(model):
    res, used = vd.valid_run(model, "semi-sine", t_end=3.0)
    assert used == "linear"
    res, used = vd.valid_run(model, "rectangle", t_end=3.0)
    assert used == "unilateral tyres" and min_tyre_forces(model, res).min() >= -1e-6


def test_spike_window_and_test_bump_dimensions():
    t = np.arange(0, 10, 1e-3)
    acc = pd.Series(np.where((t > 4) & (t < 5), np.sin(60 * t), 0.0), index=t)
    t0, t1 = vd.spike_window(acc, 0.1, 0.1)
    assert 3.9 < t0 < 4.1 and 4.9 < t1 < 5.1
    b = vd.test_bump("trapezoid", ramp=0.08)
    assert b.components[0].shape.length == pytest.approx(0.20)
    with pytest.raises(ValueError, match="do not fit"):
        vd.test_bump("trapezoid", ramp=0.15)
    with pytest.raises(ValueError, match="has dimensions"):
        vd.test_bump("semi-sine", ramp=0.1)
