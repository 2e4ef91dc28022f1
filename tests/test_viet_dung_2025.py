"""Viet Dung 2025 8-DoF full car + seat: errata table, matrices, hand derivation, roads."""
import numpy as np
import pytest
import sympy as sm

import bumplib as bl
from bumplib.lagrange import errata_coverage, load_errata, t
from bumplib.models import viet_dung_2025 as vd


@pytest.fixture(scope="module")
def model():
    return vd.build(bl.load_params("viet_dung_2025"))


def test_errata_table_is_current():
    diff = vd.system().errata(vd.printed_equations())
    uncovered, stale = errata_coverage(diff, load_errata("viet_dung_2025"))
    assert uncovered.empty, uncovered
    assert stale.empty, stale
    assert len(diff) == 8  # two coefficients per legible wheel equation (Eq. (5) dampers)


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
    mass = p["M"] + p["m_a"] + sum(p[f"m_{w}"] for w in vd.WHEELS)
    assert total == pytest.approx(mass * 9.80665, rel=1e-9)


def test_input_positions(model):
    assert model.input_positions == {"q_1L": (0.0, "left"), "q_1R": (0.0, "right"),
                                     "q_2L": (2.8, "left"), "q_2R": (2.8, "right")}


def test_body_equation_by_hand():
    """Heave equation written by hand from the forces of Eqs (1)-(4)."""
    s = vd.system()
    p = vd.parameters()[0]
    Z, th, ph, *wheels, Za = vd.coordinates()
    W = dict(zip(vd.WHEELS, wheels))
    zs = vd.corner_heights(Z, th, ph)
    d = lambda f: f.diff(t)  # noqa: E731
    susp = sum(p[f"K_{w}"] * (zs[w] - W[w]) + p[f"C_{w}"] * d(zs[w] - W[w]) for w in vd.WHEELS)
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
    s = vd.system()
    for i, (c, e) in enumerate(vd.newton_equations().items()):
        assert sm.simplify(sm.expand(e.lhs - e.rhs) - s.equations()[i]) == 0, c


def test_printed_forces_differ_only_in_dampers():
    good, bad = vd.forces(), vd.forces(printed=True)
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
    assert vd.min_tyre_forces(model, nl).min() > 0
    for c in ("Z", "theta", "phi", "Z_a", "Z_1R"):
        assert np.max(np.abs(nl[c] - lin[c])) < 1e-4 * np.max(np.abs(lin[c])), c  # road sampled at dt in lin


def test_unilateral_tyre_never_pulls(model):
    nl = vd.simulate_unilateral(model, "rectangle", t_end=3.0)
    lin = bl.simulate(model, vd.road_inputs(model, "rectangle", t_end=3.0), t_end=3.0,
                      check_tyres=False)
    assert vd.min_tyre_forces(model, lin).min() < -1000      # linear tyre pulls the wheel
    assert vd.min_tyre_forces(model, nl).min() == pytest.approx(0.0, abs=1e-6)


def test_speed_loss():
    # Eq. (14)-(15): 30 km/h over 0.15 m
    assert vd.speed_loss(30 / 3.6, 0.15) * 3.6 == pytest.approx(0.6423, abs=1e-4)
    with pytest.raises(ValueError, match="cannot climb"):
        vd.speed_loss(1.0, 0.15)
