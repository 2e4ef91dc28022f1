"""The virtual test drive behind data/measured (bumplib.synthetic)."""
import json
import math

import numpy as np
import pytest

from bumplib import registry, roads
from bumplib import synthetic as syn
from bumplib.paths import measured_dir


def test_shipped_files_regenerate_byte_identical(tmp_path):
    """Every shipped synthetic file and sidecar is exactly what its seed produces."""
    syn.generate(tmp_path)
    shipped = syn.shipped_files(measured_dir())
    assert len(shipped) == 2 * len(syn.scenarios())
    assert syn.compare_dirs(tmp_path, measured_dir()) == []


def test_data_measured_is_small_and_labelled():
    d = measured_dir()
    total = sum(p.stat().st_size for p in d.iterdir() if p.is_file())
    assert total < 3e6
    for p in syn.shipped_files(d):
        if p.suffix == ".json":
            meta = json.loads(p.read_text())
            assert meta["source"] == "synthetic"
            assert meta["generator"] == syn.GENERATOR and meta["generator_version"] == syn.VERSION
            assert (d / meta["file"]).exists() and ".synthetic." in meta["file"]
            assert meta["paper"] in {p.id for p in registry.with_errata()}


def test_ride_rates_reproduce_the_target_frequencies():
    v = syn.SUV
    ks, cb, cr = v.rates()
    m_c = (v.mass * np.array([v.front_share, 1 - v.front_share])
           - 2 * np.array([v.m_u_front, v.m_u_rear])) / 2
    k_ride = ks * v.k_tyre / (ks + v.k_tyre)
    f = np.sqrt(k_ride / m_c) / (2 * np.pi)
    np.testing.assert_allclose(f, [v.f_ride_front, v.f_ride_rear], rtol=1e-12)
    np.testing.assert_allclose(cr / cb, v.rebound_bump_ratio)


def test_rest_on_a_flat_road_stays_at_rest():
    b = syn.Batch([syn.SUV, syn.SMALL], [syn.Occupant()] * 2, [(-0.5, 0.4)] * 2)
    dx, ft = b.rhs(np.zeros((2, 20)), np.zeros((2, 4)), np.zeros((2, 4)))
    assert np.abs(dx).max() == 0.0 and np.abs(ft).max() == 0.0


def test_tyre_cannot_pull_and_stops_are_progressive():
    b = syn.Batch([syn.SMALL], [syn.Occupant()], [(-0.5, 0.4)])
    x = np.zeros((1, 20))
    x[0, 3:7] = 0.2  # wheels far above the road: tyres off the ground
    _, ft = b.rhs(x, np.zeros((1, 4)), np.zeros((1, 4)))
    np.testing.assert_allclose(ft, -b.F0)  # total tyre force exactly zero, never tensile
    d = np.array([[0.0, 0.01, 0.02, 0.04]]) + b.cl_j
    F = b._stops(d)
    assert F[0, 0] == 0 and np.all(np.diff(F[0]) > 0)
    assert F[0, 3] / 0.04 > F[0, 1] / 0.01  # stiffening


def test_damper_is_asymmetric_and_digressive():
    b = syn.Batch([syn.SMALL], [syn.Occupant()], [(-0.5, 0.4)])
    v = np.array([[0.1, -0.1, 1.0, -1.0]])
    F = b._damper(v)[0]
    assert -F[1] / F[0] == pytest.approx(syn.SMALL.rebound_bump_ratio)
    assert F[2] < 10 * F[0]  # slope drops above the knee


def test_wheel_centre_path_envelops_a_step():
    prof = roads.rectangle(0.10, 0.5, x0=1.0)
    x = np.arange(0.0, 3.0, 0.005)
    z = syn.wheel_centre_path(prof, x, patch=0.15, radius=0.30)
    assert z.max() == pytest.approx(0.10, abs=1e-3)
    # the tyre meets the step before its centre does (≈ sqrt(2 R h) = 0.24 m ahead)
    assert z[x < 1.0 - 0.15].max() > 0.005
    assert np.abs(np.diff(z)).max() < 0.1 * 0.10  # no step left
    smooth = roads.haversine(0.05, 4.0, x0=0.5)
    zs = syn.wheel_centre_path(smooth, x, patch=0.15, radius=0.30)
    np.testing.assert_allclose(zs, smooth.height(x), atol=2e-3)


def test_sensor_is_quantised_noisy_and_jittered():
    mems = syn.MEMS()
    rng = np.random.default_rng(0)
    ts = syn.sample_times(100.0, 60.0, mems, rng)
    dt = np.diff(ts)
    assert 0.0004 < np.std(dt[dt < 0.015]) < 0.0015
    t = np.arange(0, 61, 0.002)
    f = np.tile([0.0, 0.0, syn.G0], (t.size, 1))
    a = syn.measure(f, t, ts, mems, np.eye(3), 100.0, rng)
    n = a / mems.lsb
    np.testing.assert_allclose(n, np.round(n), atol=1e-6)
    sigma = mems.noise_density_ug * 1e-6 * syn.G0 * math.sqrt(50.0)
    assert np.std(a[:, 0]) == pytest.approx(sigma, rel=0.1)
    assert abs(a[:, 2].mean() - syn.G0) < 0.03 * syn.G0  # bias and scale error are small


def test_mount_matrix_and_forward_axis():
    flat = syn.Sensor("p", "body")
    np.testing.assert_allclose(syn.mount_matrix(flat), np.eye(3), atol=1e-15)
    assert syn.forward_axis(flat) == "+y"  # phone lying screen up, top forward
    upright = syn.Sensor("p", "body", pitch_deg=-90)  # standing, screen facing back
    assert syn.forward_axis(upright) == "-z"
    R = syn.PHONE_FROM_SENSOR @ syn.mount_matrix(upright)
    np.testing.assert_allclose(R @ [0, 0, syn.G0], [0, syn.G0, 0], atol=1e-12)  # g along +y


def test_scenarios_cover_the_issue():
    scs = syn.scenarios()
    stems = {s.stem for s in scs}
    assert {"viet_dung_2025_trapezoid_30kmh", "viet_dung_2025_semisine_30kmh"} <= stems
    assert len([s for s in scs if s.paper == "skoda_half_car"]) == 9
    vd = [s for s in scs if s.paper == "viet_dung_2025"]
    assert {s.bump["shape"] for s in vd} == {"trapezoid", "half-sine"}
    assert all(s.speed_kmh == 30 and s.duration == 20 for s in vd)
    assert {s.fmt for s in scs} == set(syn.EXT)


def test_mount_compliance_passes_static_and_resonates():
    """A phone on foam (a base-excited mount): gravity passes unchanged, motion near the mount
    frequency is amplified about 1/(2ζ), far above it is attenuated."""
    dt = 1e-3
    t = np.arange(0, 4, dt)
    for f_in, lo, hi in ((20.0, 2.0, 3.0), (100.0, 0.0, 0.3)):
        x = np.column_stack([np.full(t.size, syn.G0), np.sin(2 * np.pi * f_in * t)])
        y = syn.sensor.mount_filter(x, dt, 20.0, 0.2)
        assert np.abs(y[:, 0] - syn.G0).max() < 1e-9
        assert lo < np.abs(y[t > 2, 1]).max() < hi


def test_every_sidecar_states_the_published_comparison():
    for p in sorted(measured_dir().glob("*.json")):
        meta = json.loads(p.read_text())
        if meta.get("source") != "synthetic":
            continue
        pc = meta["published_comparison"]
        if meta["paper"] in ("viet_dung_2025", "skoda_half_car"):
            for v in pc.values():
                assert {"ours", "published_range", "inside", "source"} <= set(v)
                assert v["inside"] == (v["published_range"][0] <= v["ours"]
                                       <= v["published_range"][1])
                assert ("outside" in v) == (not v["inside"])
                other = v["other_reading"]
                assert other["inside"] == (other["published_range"][0] <= v["ours"]
                                           <= other["published_range"][1])
                assert v["verdict"] == {(True, True): "inside", (False, False): "outside"}.get(
                    (v["inside"], other["inside"]), "not-reproducible")
        else:
            assert pc["published"].startswith("none")


def test_each_range_is_judged_under_both_readings():
    """The readings of comparison.READINGS give the ranges the rows carry, and a value between
    the two ranges' ends is not-reproducible."""
    from bumplib.synthetic import comparison as cmp

    peaks = {"rear_axle_left": {"peak_to_peak_g": 1.0}, "head": {"peak_to_peak_g": 0.5}}
    rows = cmp.published_comparison("skoda_half_car", 10.0, peaks)
    s = 0.81                                              # Sec. 5: a_rear_pp at 10 km/h
    assert rows["rear_axle_left"]["published_range"] == pytest.approx([0.78 * s, 1.22 * s])
    assert rows["rear_axle_left"]["other_reading"]["published_range"] == pytest.approx(
        [s / 1.22, s / 0.78])
    assert rows["rear_axle_left"]["verdict"] == "not-reproducible"   # 0.988 < 1.0 < 1.038
    assert rows["head"]["verdict"] == "outside"
    phone = cmp.published_comparison("viet_dung_2025", 30.0, {"phone": {"peak_abs_m_s2": 30.0}})
    assert phone["phone"]["other_reading"]["published_range"] == [7.0, 70.0]
    assert phone["phone"]["verdict"] == "not-reproducible"


def test_calibrated_rows_say_so_and_carry_their_record():
    """Exactly the rows that chose an input are "calibrated" (with the record of the input),
    every other row is "evidence" (a row swept without result carries the sweep's record);
    the shipped generator uses the chosen values, within their plausible ranges."""
    from bumplib import assumptions
    from bumplib.synthetic import calibration

    seen = set()
    for p in sorted(measured_dir().glob("*.json")):
        meta = json.loads(p.read_text())
        if meta.get("source") != "synthetic" or "published" in meta["published_comparison"]:
            continue
        for sensor, v in meta["published_comparison"].items():
            key = calibration.CALIBRATING_ROW.get((p.stem, sensor))
            assert v["status"] == ("evidence" if key is None else "calibrated")
            assert ("calibrated_input" in v) == (key is not None)
            if key is not None:
                seen.add(key)
                assert v["inside"]         # a value was found: the rule made the row inside
            rec = v.get("calibrated_input") or v.get("swept_input")
            if rec is not None:
                seen.add(rec["key"])
                assert rec["chosen"] == calibration.SWEPT[rec["key"]]["chosen"]
                assert {"name", "range_reason", "rule", "plausible_range",
                        "assumed_before"} <= set(rec)
    assert seen == set(calibration.SWEPT)
    chosen = {k: r["chosen"] for k, r in calibration.SWEPT.items()}
    assert syn.SUV.jounce_clearance == chosen["suv_jounce_clearance"]
    trap = next(s for s in syn.scenarios() if s.bump["shape"] == "trapezoid")
    assert trap.bump["ramp_m"] == chosen["trapezoid_ramp"]
    assert math.isclose(2 * trap.bump["ramp_m"] + trap.bump["plateau_m"], trap.bump["length_m"])
    # the ramp's plausible range is the one notebook 01 records for the same input
    assert assumptions.row("viet_dung_2025", "test-trapezoid-ramp")["range"] == "{:g}..{:g}".format(
        *calibration.NOT_CALIBRATED["trapezoid_ramp"]["plausible_range"])
    for key, rec in calibration.SWEPT.items():
        g = calibration.grid(key)
        assert [g[0], g[-1]] == rec["plausible_range"]
        assert chosen[key] in g and rec["assumed_before"] in g


def test_the_calibration_rule_is_applied_mechanically():
    """Nearest the earlier assumption among the values inside; a tie goes to the smaller;
    nothing inside keeps the earlier assumption (the row then stays outside)."""
    from bumplib.synthetic.calibration import choose

    v = [0.06, 0.07, 0.08, 0.09, 0.10]
    assert choose(v, [30, 25, 22, 19, 13], 7, 21, 0.07) == 0.09
    assert choose(v, [30, 19, 22, 19, 13], 7, 21, 0.07) == 0.07       # the assumption itself
    assert choose(v, [19, 25, 22, 19, 13], 7, 21, 0.08) == 0.09       # nearest, not first
    assert choose(v, [30, 19, 25, 19, 13], 7, 21, 0.08) == 0.07       # tie: the smaller
    assert choose(v, [30, 29, 28, 27, 26], 7, 21, 0.07) == 0.07       # none inside
    assert choose(v, [30, 25, 21, 19, 13], 7, 21, 0.07) == 0.08       # the range's ends count


def test_the_command_line_refuses_an_option_it_does_not_know(capsys):
    # `python -m bumplib.synthetic -q` once wrote every recording into a folder named "-q"
    with pytest.raises(SystemExit):
        syn.main(["-q"])
    assert "unrecognized arguments: -q" in capsys.readouterr().err


def test_a_loose_phone_rests_on_its_mount_and_cannot_be_pulled_down():
    """A phone lying on a cushion (Sensor.loose): while the mount pushes, the same motion as
    the linear mount; where the mount drops away faster than gravity, free fall (reading 0),
    never a negative (pulling) reading; the linear filter's result is kept where it never
    pulls."""
    from bumplib.synthetic import sensor

    dt, f_n, zeta = 2e-3, 20.0, 0.2
    t = np.arange(0.0, 3.0, dt)
    gentle = 9.81 + 3.0 * np.sin(2 * np.pi * 3.0 * t) * (t > 0.5)
    lin = sensor.mount_filter(gentle[:, None], dt, f_n, zeta)[:, 0]
    assert lin.min() > 0
    np.testing.assert_allclose(sensor.loose_mount(gentle, dt, f_n, zeta), lin, atol=0.02)
    mems = syn.MEMS()
    f3 = np.column_stack([0 * t, 0 * t, gentle])
    np.testing.assert_array_equal(sensor.sensor_chain(f3, dt, mems, (f_n, zeta), 2),
                                  sensor.sensor_chain(f3, dt, mems, (f_n, zeta)))
    violent = 9.81 + 30.0 * np.sin(2 * np.pi * 3.0 * t) * (t > 0.5)
    assert sensor.mount_filter(violent[:, None], dt, f_n, zeta)[:, 0].min() < -10  # would pull
    loose = sensor.loose_mount(violent, dt, f_n, zeta)
    assert loose.min() == 0.0 and (loose == 0.0).sum() > 50     # it flies, several times
