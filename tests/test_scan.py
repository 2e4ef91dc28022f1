"""The blocked scan (bumplib.scan) against plain loops: every product path is exact.

The one private name here, ``scan._all_inputs_at_once`` (the choice between one product for
all inputs and one per input), is spied on by the test about that choice.
"""
import numpy as np
import pytest
from fast_paths import close, compare, full_car, rough_knots, scaled_layout

import bumplib as bl
from bumplib import blas, scan
from bumplib.grid_road import BlockRows, GridRoad
from bumplib.road_batch import road_batch
from bumplib.scan_plan import ScanPlan
from bumplib.simulation import recursion_reference


@pytest.fixture(scope="module")
def car():
    return full_car()


@pytest.mark.parametrize("shape", [(6, 6), (3, 6, 6)])
def test_linear_scan_matches_loop(shape):
    rng = np.random.default_rng(0)
    F = rng.normal(size=shape)
    F /= 1.05 * np.abs(np.linalg.eigvals(F)).max(axis=-1)[..., None, None]   # stable
    w = rng.normal(size=(3, 777, 6))
    x0 = rng.normal(size=(3, 6))
    X = scan.linear_scan(F, w, x0)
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
    close(scan.recursion(Phi, u, np.ones(4)), recursion_reference(Phi, u, np.ones(4)))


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
    chosen, decide = [], scan._all_inputs_at_once

    def spy(act):
        chosen.append(decide(act))
        return chosen[-1]
    monkeypatch.setattr(scan, "_all_inputs_at_once", spy)
    compare(car, knots, 1.5, outputs=["Z_ddot", "Z_a_ddot", "theta_dot", "tyre_1L"])
    assert chosen == [joint]


def test_block_rows_merge_sums_shared_blocks_and_checks_order():
    L, B, m, nb = 4, 2, 2, 3
    X = np.arange(16.0).reshape(4, L)
    rows = BlockRows.merge(L, B, m, nb, [(np.array([1, 0]), np.array([0, 0]),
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
        BlockRows(L, B, m, nb, [1, 0], [0, 0], [0, 0], X[:2])


def test_outputs_reduced_in_cache_sized_groups_equal_the_whole_batch(car):
    left, right = scaled_layout(1.0, 1.0)
    vd = bl.roads.sequence(bl.roads.half_sine(0.1, 2.0).components[0].shape, [4.0, 9.0])
    road = road_batch(car, vd, right, speed=[6.0, 7.0, 8.0, 9.0, 10.0], t_end=2.5)
    plan = ScanPlan.for_model(car, 1e-3, ["Z_ddot", "Z_a_ddot"])
    assert road.rows is not None and road.rows.L == plan.L     # the block-row scan
    whole = scan.scan_outputs(plan, road)
    got = np.full(whole.shape, np.nan)

    def consume(b0, b1, y):
        got[b0:b1] = y
    scan.scan_outputs(plan, road, consume=consume, cache_bytes=1.0)    # one road per group
    # not bit-equal: a BLAS kernel with FMA may round a row differently when the product
    # has a different number of rows (BLAS promises nothing else), so 1e-12 relative
    close(got.reshape(-1, 2), whole.reshape(-1, 2), rtol=1e-12)
    dense = GridRoad(road.s.copy(), road.dt, road.rdot_end, road.events)
    close(whole.reshape(-1, 2), scan.scan_outputs(plan, dense).reshape(-1, 2), rtol=1e-12)


def test_blas_thread_control_restores():
    before = blas.set_blas_threads(1)
    blas.set_blas_threads(before[0] if before else 1)
    with blas.blas_threads(1):
        pass
    after = blas.set_blas_threads(before[0] if before else 1)
    assert after == before or not before


