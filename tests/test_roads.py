"""Bump shapes, per-wheel inputs, enveloping and ISO 8608 roughness."""
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.signal import welch

import bumplib as bl
from bumplib import roads
from bumplib.constants import STANDARD_GRAVITY


@pytest.mark.parametrize("make, crest", [
    (lambda: roads.half_sine(0.1, 2.0), 1.0),
    (lambda: roads.haversine(0.05, 3.0), 1.5),
    (lambda: roads.circular_arc(0.08, 3.7), 1.85),
    (lambda: roads.trapezoid(0.1, 0.5, 1.0), 1.0),
    (lambda: roads.flat_top(0.1, 0.5, 1.0), 1.0),
    (lambda: roads.rectangle(0.1, 0.4), 0.2),
])
def test_shape_height_slope_and_integral(make, crest):
    prof = make()
    (comp,) = prof.components
    H = comp.shape.height
    assert prof.height(np.array([crest]))[0] == pytest.approx(H, rel=1e-12)
    assert prof.height(np.array([-0.1, comp.shape.length + 0.1])).tolist() == [0.0, 0.0]
    # slope is the derivative of height, integral the antiderivative
    x = np.linspace(0.01, comp.shape.length - 0.01, 7)
    x = x[np.min(np.abs(x[:, None] - prof.breakpoints()), axis=1) > 1e-3]
    h = 1e-6
    num = (prof.height(x + h) - prof.height(x - h)) / (2 * h)
    assert np.allclose(prof.slope(x), num, atol=1e-5)
    for xe in (0.3, comp.shape.length):
        ref = quad(lambda s: prof.height(np.array([s]))[0], 0, xe, points=list(
            prof.breakpoints()[prof.breakpoints() < xe]), limit=200)[0]
        assert prof.integral(np.array([xe]))[0] == pytest.approx(ref, rel=1e-7, abs=1e-12)


def test_circular_arc_radius():
    R = roads.arc_radius(0.08, 3.7)
    assert R == pytest.approx((3.7**2 / 4 + 0.08**2) / (2 * 0.08))
    prof = roads.circular_arc(0.08, 3.7)
    x = np.linspace(0, 3.7, 11)
    # every point of the arc is at distance R from the centre (L/2, H - R)
    assert np.allclose(np.hypot(x - 1.85, prof.height(x) - (0.08 - R)), R)


def test_trapezoid_initial_step_and_continuity():
    prof = roads.trapezoid(0.1, ramp_length=0.3, plateau_length=0.5, initial_step=0.02)
    assert prof.height(np.array([0.0]), side="left")[0] == 0.0
    assert prof.height(np.array([0.0]), side="right")[0] == pytest.approx(0.02)
    assert prof.height(np.array([0.15]))[0] == pytest.approx(0.06)
    assert list(prof.steps()) == [0.0, 1.1]


def test_wheel_inputs_delay_rear_wheels_and_stagger():
    sym_positions = {"r_f": (0.0, "left"), "r_r": (2.5, "left"), "r_fr": (0.0, "right")}

    class Dummy:
        inputs = list(sym_positions)
        input_positions = sym_positions

    left = roads.half_sine(0.1, 2.0, x0=5.0)
    right = roads.half_sine(0.15, 2.0, x0=10.0)
    kn = roads.wheel_inputs(Dummy(), left=left, right=right, speed=5.0, t_end=4.0)
    t = kn.index.to_numpy()
    assert t[np.argmax(kn.r_f.to_numpy())] == pytest.approx(6.0 / 5.0, abs=1e-3)
    assert t[np.argmax(kn.r_r.to_numpy())] == pytest.approx((6.0 + 2.5) / 5.0, abs=1e-3)
    assert t[np.argmax(kn.r_fr.to_numpy())] == pytest.approx(11.0 / 5.0, abs=1e-3)
    assert kn.r_fr.max() == pytest.approx(0.15, rel=1e-6)


def test_steps_become_repeated_times_and_enveloping_removes_them():
    m = bl.models.quarter_car.build(bl.load_params("quarter_car"))
    rect = roads.rectangle(0.05, 0.5, x0=1.0013)
    kn = roads.wheel_inputs(m, profile=rect, speed=5.0, t_end=1.0)
    t = kn.index.to_numpy()
    dup = t[1:][np.diff(t) == 0]
    assert dup == pytest.approx([1.0013 / 5, 1.5013 / 5])
    env = roads.wheel_inputs(m, profile=rect, speed=5.0, t_end=1.0, patch_length=0.2)
    te = env.index.to_numpy()
    assert np.all(np.diff(te) > 0)
    assert env.r.max() == pytest.approx(0.05)
    # the ramp spans the patch length: halfway up at the step position
    assert np.interp(1.0013 / 5, te, env.r) == pytest.approx(0.025, rel=1e-6)


def test_iso8608_psd_matches_target():
    prof = roads.iso8608("B", length=2000.0, seed=3)
    dx = 0.05
    x = np.arange(0, 2000.0, dx)
    h = prof.height(x)
    n, G = welch(h, fs=1 / dx, nperseg=4096)
    band = (n > 0.05) & (n < 2.0)
    target = roads.iso8608_psd(n[band], "B")
    ratio = G[band] / target
    assert np.median(ratio) == pytest.approx(1.0, rel=0.15)
    assert np.all((ratio > 0.2) & (ratio < 5))
    # same seed, same road (bit-equal: the same calls on the same inputs in one process);
    # different seed, different road
    assert np.array_equal(roads.iso8608("B", 50, seed=3).height(x[:100]),
                          roads.iso8608("B", 50, seed=3).height(x[:100]))
    assert not np.allclose(roads.iso8608("B", 50, seed=4).height(x[:100]), h[:100])


def test_clear_errors():
    with pytest.raises(ValueError, match="positive length"):
        roads.half_sine(0.1, -2.0)
    with pytest.raises(ValueError, match="height"):
        roads.rectangle(0.0, 1.0)
    with pytest.raises(ValueError, match="bumps overlap"):
        roads.half_sine(0.1, 2.0, x0=0) + roads.half_sine(0.1, 2.0, x0=1.0)
    m = bl.models.quarter_car.build(bl.load_params("quarter_car"))
    with pytest.raises(ValueError, match=r"bl.kmh\(90\)"):
        roads.wheel_inputs(m, profile=roads.half_sine(0.1, 2.0), speed=90)
    with pytest.raises(ValueError, match="positive number"):
        roads.wheel_inputs(m, profile=roads.half_sine(0.1, 2.0), speed=0)
    with pytest.raises(ValueError, match="unknown ISO 8608 class"):
        roads.iso8608("Z")
    assert bl.kmh(36) == pytest.approx(10.0)


def test_speed_loss_is_viet_dung_eq_13_15():
    """Kinetic energy into potential energy: v_top = sqrt(v0² − 2 g h), Δv = v0 − v_top."""
    v0, h, g = 30 / 3.6, 0.15, STANDARD_GRAVITY
    assert g == 9.80665                                  # g_n, ISO 80000-3: its one literal
    assert roads.speed_at_top(v0, h) == pytest.approx(np.sqrt(v0**2 - 2 * g * h), rel=1e-12)
    assert roads.speed_loss(v0, h) == pytest.approx(v0 - np.sqrt(v0**2 - 2 * g * h))
    # Viet Dung 2025 Sec. 4: 30 km/h over the 0.15 m bump loses 0.64 km/h
    assert roads.speed_loss(v0, h) * 3.6 == pytest.approx(0.6423, abs=1e-4)
    assert roads.speed_loss(v0, 0.0) == 0.0
    with pytest.raises(ValueError, match="cannot climb"):
        roads.speed_at_top(1.0, 1.0)
    with pytest.raises(ValueError, match="v0 > 0"):
        roads.speed_loss(-1.0, 0.1)


def test_nan_anywhere_in_a_road_raises():
    """A NaN position or start would make a bump silently vanish (issue 17)."""
    import math

    qc = bl.models.quarter_car.build(bl.load_params("quarter_car"))
    with pytest.raises(ValueError, match="bump position x0 must be a finite"):
        bl.roads.half_sine(0.05, 1.0, x0=math.nan)
    with pytest.raises(ValueError, match="finite"):
        bl.roads.sequence(bl.roads.half_sine(0.05, 1.0).components[0].shape, [1.0, math.inf])
    with pytest.raises(ValueError, match="roughness amplitude contains NaN"):
        bl.roads.Roughness(np.ones(2), np.array([1.0, np.nan]), np.zeros(2), 0.0, 1.0)
    with pytest.raises(ValueError, match="x_start must be a finite"):
        bl.roads.wheel_inputs(qc, profile=bl.roads.half_sine(0.05, 1.0), speed=5.0,
                              t_end=1.0, x_start=math.nan)
    with pytest.raises(ValueError, match="lead_time must be a finite"):
        bl.sweep(qc, {"speed": [5.0]}, outputs=["z_s"], t_end=1.0,
                 profile=bl.roads.half_sine(0.05, 1.0), lead_time=math.nan)
    rough = bl.roads.iso8608("B", 10.0).components[0]
    with pytest.raises(ValueError):
        rough.amplitude[0] = 1.0                       # read-only: cached by content
