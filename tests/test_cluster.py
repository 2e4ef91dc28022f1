"""bl.sweep(..., client=...) on a Dask LocalCluster equals the serial sweep (issue 22).

Two clusters, as users run them: 2 worker processes x 1 thread (the model and the road
profiles really travel by pickle) and 1 worker x 2 threads (two pieces run at once in one
process: this also guards the thread safety of the simulator's caches and work arrays).
Each result equals the serial sweep to 1e-12.  Dask is optional: without it bumplib works,
and client= says what to install.
"""
import sys
import warnings

import numpy as np
import pandas as pd
import pytest

import bumplib as bl
from bumplib.cluster import CaseError, piece_size

distributed = pytest.importorskip("distributed")

VIET_DUNG = bl.models.viet_dung_2025


@pytest.fixture(scope="module")
def car():
    return VIET_DUNG.build(bl.load_params("viet_dung_2025"))


@pytest.fixture(scope="module")
def layout():
    from bumplib.papers import viet_dung_2025 as vd
    prof = vd.road_profiles("semi-sine")
    return prof["left"], prof["right"]


@pytest.fixture(scope="module", params=[(2, 1, True), (1, 2, False)],
                ids=["2 workers x 1 thread", "1 worker x 2 threads"])
def client(request):
    n_workers, threads, processes = request.param
    with warnings.catch_warnings():       # the cluster's own start-up notes are not ours
        warnings.simplefilter("ignore")
        cluster = distributed.LocalCluster(n_workers=n_workers, threads_per_worker=threads,
                                           processes=processes, dashboard_address=None,
                                           silence_logs=50)
        client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def road_cases(n=40, seed=3):
    rng = np.random.default_rng(seed)
    return pd.DataFrame({"speed": bl.kmh(rng.uniform(15, 40, n)),
                         "left_scale": rng.uniform(0.5, 1.5, n),
                         "right_scale": rng.uniform(0.5, 1.5, n)})


def equal(a, b, rtol=1e-12):
    assert list(a.columns) == list(b.columns) and len(a) == len(b)
    for col in a.columns:
        x, y = a[col].to_numpy(), b[col].to_numpy()
        if x.dtype.kind in "fc":
            np.testing.assert_allclose(x, y, rtol=rtol, atol=0)
        else:
            assert (x == y).all(), col


def test_road_sweep_on_the_cluster_equals_the_serial_sweep(client, car, layout):
    cases = road_cases()
    kw = dict(outputs=["Z_ddot", "Z_a_ddot"], reducer=["peak", "rms"], t_end=4.0,
              left=layout[0], right=layout[1], chunk=8)
    with warnings.catch_warnings(record=True) as serial_w:
        warnings.simplefilter("always")
        serial = bl.sweep(car, cases, workers=1, progress=False, **kw)
    with warnings.catch_warnings(record=True) as dask_w:
        warnings.simplefilter("always")
        on_dask = bl.sweep(car, cases, client=client, piece=7, **kw)   # 6 pieces, uneven
    equal(on_dask, serial)
    # the same warnings, once each (the checks and the wheel-lift report run here)
    assert sorted(str(w.message) for w in dask_w) == sorted(str(w.message) for w in serial_w)


def test_parameter_sweep_on_the_cluster_equals_the_serial_sweep(client, car, layout):
    rng = np.random.default_rng(4)
    p0 = car.params
    cases = pd.DataFrame({"K_1L": p0["K_1L"] * rng.uniform(0.7, 1.3, 24),
                          "C_a": p0["C_a"] * rng.uniform(0.7, 1.3, 24),
                          "speed": bl.kmh(np.repeat([20.0, 30.0], 12))})
    kw = dict(outputs=["Z_a_ddot"], reducer=["peak", "die_out"], t_end=3.0,
              left=layout[0], right=layout[1], check_tyres=False)
    serial = bl.sweep(car, cases, workers=1, progress=False, **kw)
    equal(bl.sweep(car, cases, client=client, **kw), serial)


def test_a_failing_case_reaches_the_caller_by_name(client, car, layout):
    """A case that fails on a worker is named (its row in cases, its values)."""
    cases = road_cases(12)
    cases.loc[9, "speed"] = -3.0                  # only this case's road is invalid
    with pytest.raises(CaseError, match=r"case 9 of the sweep \(speed=-3.*failed on a "
                                        r"Dask worker: ValueError") as info:
        bl.sweep(car, cases, outputs=["Z_ddot"], t_end=2.0, left=layout[0],
                 right=layout[1], client=client, piece=5)
    assert info.value.index == 9 and info.value.case["speed"] == -3.0


def test_bump_map_on_the_cluster_equals_the_local_map(client):
    from bumplib import bump_map
    cars = bump_map.vehicles(["quarter_car", "viet_dung_2025"])
    kw = dict(shapes=["half-sine", "trapezoid"], heights=[0.05, 0.1], lengths=[1.0, 3.0],
              speeds=[4.0, 8.0], t_end=3.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bl.WheelLiftWarning)
        local = bump_map.bump_map(cars, workers=1, **kw)
        remote = bump_map.bump_map(cars, client=client, **kw)
    equal(remote, local)


def test_pieces_are_whole_chunks_about_four_per_thread():
    assert piece_size(100_000, 2, 64) == 12_544          # 196 chunks of 64
    assert piece_size(10, 8, 64) == 64                    # never below one chunk
    assert piece_size(10**7, 2, 64) == 19_968             # capped near 20 000


def test_without_dask_bumplib_sweeps_and_client_says_what_to_install(monkeypatch, car,
                                                                    layout):
    monkeypatch.setitem(sys.modules, "distributed", None)          # import fails
    kw = dict(outputs=["Z_ddot"], t_end=1.0, left=layout[0], right=layout[1])
    assert len(bl.sweep(car, road_cases(3), **kw)) == 3
    with pytest.raises(ImportError, match=r"pip install -e \.\[cluster\]"):
        bl.sweep(car, road_cases(3), client=object(), **kw)


def test_client_must_be_a_dask_client(car, layout):
    with pytest.raises(TypeError, match="dask.distributed.Client"):
        bl.sweep(car, road_cases(2), outputs=["Z_ddot"], t_end=1.0, left=layout[0],
                 right=layout[1], client="tcp://localhost:8786")
