"""Wheel lift-off reports (bumplib.liftoff) from what bumplib.simulate records."""
import warnings

import pytest

import bumplib as bl
from bumplib import liftoff, roads


@pytest.fixture(scope="module")
def car():
    return bl.models.quarter_car.build(bl.load_params("quarter_car"))


def run(car, height, check_tyres=True):
    knots = roads.wheel_inputs(car, profile=roads.rectangle(height, 0.5, x0=1.0),
                               speed=bl.kmh(30), t_end=2.0)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bl.WheelLiftWarning)
        return bl.simulate(car, knots, t_end=2.0, check_tyres=check_tyres)


def test_events_from_attrs_equal_events_from_columns(car):
    res = run(car, 0.12)
    recorded = liftoff.lift_events(res)
    assert recorded and recorded == res.attrs["wheel_lift"]
    assert liftoff.lift_events(res, car) == recorded
    ev = recorded[0]
    assert set(ev) == set(liftoff.EVENT_FIELDS) and ev["wheel"] == "r"
    assert ev["min_total_force_N"] < 0 < ev["static_force_N"]
    tab = liftoff.lift_table(res)
    assert list(tab.index) == ["r"] and tab.loc["r", "t_first_s"] == ev["t_first_s"]
    assert liftoff.lift_note(res).startswith("r: lifts off first at t = ")
    both = liftoff.lift_table({"high": res, "low": run(car, 0.005)}, name="bump")
    assert list(both.index) == [("high", "r")] and both.index.names == ["bump", "wheel"]


def test_unchecked_runs_are_recomputed_from_the_tyre_forces(car):
    res = run(car, 0.12, check_tyres=False)
    assert res.attrs["wheel_lift"] == []                    # nothing was checked
    assert liftoff.lift_events(res, car) == run(car, 0.12).attrs["wheel_lift"]
    assert liftoff.min_tyre_forces(car, res)["r"] < 0


def test_no_lift_and_no_record(car):
    res = run(car, 0.005)
    assert liftoff.lift_events(res, car) == []
    assert liftoff.lift_note(res, car) == "all tyres stay on the road"
    assert liftoff.lift_table(res).empty
    bare = res[["z_s"]].copy()
    bare.attrs = {}
    with pytest.raises(ValueError, match="no lift-off record"):
        liftoff.lift_events(bare, car)
