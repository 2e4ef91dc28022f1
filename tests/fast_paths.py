"""Helpers of the fast-path tests (tests/test_sweep.py, tests/test_scan.py): compare with
the plain reference loop (``simulate_reference``) to 1e-10 relative, and an 8-DoF car written
directly in numpy."""
import numpy as np
import pandas as pd

import bumplib as bl
from bumplib.simulation import simulate_reference

RTOL = 1e-10


def close(a, b, rtol=RTOL):
    a, b = np.asarray(a, float), np.asarray(b, float)
    assert a.shape == b.shape
    scale = np.maximum(np.abs(b).max(axis=0), 1e-300)
    err = (np.abs(a - b).max(axis=0) / scale).max()
    assert err <= rtol, f"relative error {err:.3g} > {rtol:g}"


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


def compare(model, knots, t_end, dt=1e-3, outputs=None, x0=None):
    with np.errstate(all="ignore"):
        fast = bl.simulate(model, knots, t_end=t_end, dt=dt, outputs=outputs, x0=x0,
                           check_tyres=False)
        ref = simulate_reference(model, knots, t_end=t_end, dt=dt, outputs=outputs, x0=x0,
                                 check_tyres=False)
    assert list(fast.columns) == list(ref.columns)
    # bit-equal by construction: both indexes are np.arange(n_steps + 1) * dt
    np.testing.assert_array_equal(fast.index, ref.index)
    close(fast, ref)
    return fast


def rough_knots(model, t_end, dt=1e-3, seed=6):
    """Knots of a rough road on every wheel (each track a random walk, 1 mm steps)."""
    t = np.arange(int(round(t_end / dt)) + 1) * dt
    walk = np.cumsum(np.random.default_rng(seed).normal(size=(t.size, 4)), axis=0) * 1e-3
    return pd.DataFrame(walk, index=t, columns=model.inputs)


def scaled_layout(c_left, c_right):
    left = bl.roads.trapezoid(0.1 * c_left, 0.8, 0.4, initial_step=0.02 * c_left, x0=3.0) + \
        bl.roads.rectangle(0.06 * c_left, 0.5, x0=8.0)
    right = bl.roads.trapezoid(0.15 * c_right, 0.8, 0.4, initial_step=0.02 * c_right,
                               x0=4.5)
    return left, right
