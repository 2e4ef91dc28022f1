"""Notebook 07's pipeline (bumplib.crossing) on one crossing written in every real export.

One synthetic drive (bumplib.synthetic) is written as each app writes it — phyphox CSV and
Excel, Sensor Logger zip from Android and from an iPhone (without "Standardise Units &
Frames"), Sensor Logger folder, SensorLog, Physics Toolbox g-Force Meter and Linear
Accelerometer — and every file goes through the same steps with only the path changed (the
linear-acceleration export, which has no gravity, also needs ``up``).  They must agree with
each other and with the drive's truth.
"""
import dataclasses

import numpy as np
import pytest
from fixtures.measured import make_format_fixtures as fx
from scipy import signal

import bumplib as bl
from bumplib import synthetic as syn
from bumplib.synthetic import cases

SEED = 2100


@pytest.fixture(scope="module")
def drive(tmp_path_factory):
    """One crossing written in every format: {name: (path, read/analyse options)}."""
    sc = cases.identification_case(SEED)
    sc = dataclasses.replace(sc, duration=8.0, t_bump=3.0)
    res = syn.simulate_all([sc])[0]
    ts, a = res["channels"]["phone"]                 # phone axes, Android sign, m/s²
    speed_t, speed_v = res["speed"]
    d = tmp_path_factory.mktemp("formats")
    # the phone's gravity sensor: a low-passed total acceleration (what the apps' fusion gives)
    g = signal.sosfiltfilt(signal.butter(2, 0.3, fs=100.0, output="sos"), a, axis=0)
    fixes = (speed_t[::100], speed_v[::100])           # a GPS fix every second
    out = {}

    def put(name, data, **opts):
        p = d / name
        p.write_bytes(data if isinstance(data, bytes) else data.encode())
        out[name] = (p, opts)

    put("phyphox.csv", syn.write_phyphox(ts, a))
    put("phyphox.xlsx", fx.phyphox_xlsx(ts, a, missing=False))
    put("sensor_logger_android.zip",
        fx.zipped(fx.sensor_logger("Android", t=ts, a=a, gravity=g, speed=fixes)))
    put("sensor_logger_ios.zip",
        fx.zipped(fx.sensor_logger("iOS", standardised=False, t=ts, a=a, gravity=g,
                                   speed=fixes)))
    folder = d / "sensor_logger_folder"
    folder.mkdir()
    for n, b in fx.sensor_logger("iOS", t=ts, a=a, gravity=g, speed=fixes).items():
        (folder / n).write_bytes(b)
    out["sensor_logger_folder"] = (folder, {})
    put("sensorlog.csv", syn.write_sensorlog(ts, a, speed_t, speed_v))
    put("physics_toolbox.csv", syn.write_physics_toolbox(ts, a))
    put("physics_toolbox_linear.csv", fx.physics_toolbox_linear(ts, a - g),
        up=tuple(g.mean(axis=0)))
    truth = {"speed": float(np.mean(speed_v[(speed_t > 3.0) & (speed_t < 3.4)])),
             **cases.truth(sc.vehicle)}
    return sc, out, truth


FORMATS = {"phyphox.csv": "phyphox", "phyphox.xlsx": "phyphox-xlsx",
           "sensor_logger_android.zip": "sensor-logger-export",
           "sensor_logger_ios.zip": "sensor-logger-export",
           "sensor_logger_folder": "sensor-logger-export", "sensorlog.csv": "sensorlog",
           "physics_toolbox.csv": "physics-toolbox",
           "physics_toolbox_linear.csv": "physics-toolbox-linear"}


@pytest.fixture(scope="module")
def analysed(drive):
    sc, files, _ = drive
    fwd = syn.forward_axis(sc.sensors[0])
    return {name: bl.crossing.analyse(path, sc.bump, wheelbase=sc.vehicle.wheelbase,
                                      forward=fwd, up=opts.get("up"))
            for name, (path, opts) in files.items()}


@pytest.mark.parametrize("name", list(FORMATS))
def test_every_export_goes_through_notebook_07(analysed, drive, name):
    _, _, truth = drive
    a = analysed[name]
    assert a["read"].format == FORMATS[name]
    ident = a["identify"]
    print(name, "|", a.notes().splitlines()[3])
    gps = name.startswith(("sensorlog", "sensor_logger"))
    assert ident.speed_source == ("GPS" if gps else "front-rear delay and the given wheelbase")
    assert ident.speed_m_s == pytest.approx(truth["speed"], rel=0.05)
    assert ident.f_ride_mean_hz == pytest.approx(truth["f_body_hz"], rel=0.10)
    tab = a["comfort"]
    assert list(tab.index) == ["recording (synthetic)" if a["read"].is_synthetic else
                               "recording", "model"]
    assert (tab["a_w (m/s²)"] > 0).all()


def test_all_exports_agree(analysed):
    """The same crossing read from every app's export gives the same car.  The exports differ
    in their number format, units and sign convention, and in one thing more: the Sensor
    Logger and SensorLog files carry a GPS speed, so with the wheelbase given the delay τ is
    fixed (wheelbase / GPS speed) instead of fitted.  So the exports are compared within each
    speed source, where only the reading differs.

    Measured across the two (this crossing, seed 2100: 38 km/h, a tyre leaves the road):
    the delay fitted 0.251 s, from GPS 0.258 s (the generator's 0.257 s); with two ride
    frequencies that moves the mean ride frequency from 1.595 to 1.491 Hz (the generator's
    1.585 Hz) and the damping ratio from 0.243 to 0.298 (0.288), where one frequency for
    both gives 1.500 and 1.486 Hz: with front and rear impacts 0.25 s apart, less than half
    a body period, the two frequencies trade against the delay and the damping.  It is
    printed, not asserted."""
    groups = {}
    for name, a in analysed.items():
        groups.setdefault(a["identify"].speed_source, []).append(name)
    assert len(groups) == 2
    for source, names in groups.items():
        ref = analysed[names[0]]["identify"]
        for name in names:
            got = analysed[name]["identify"]
            print(f"{source:42s} {name:28s} f {got.f_body_hz:.3f} / {got.f_rear_hz:.3f} Hz, "
                  f"zeta {got.zeta:.3f}, {got.speed_kmh:.1f} km/h")
            assert got.f_body_hz == pytest.approx(ref.f_body_hz, rel=0.01), name
            assert got.f_rear_hz == pytest.approx(ref.f_rear_hz, rel=0.01), name
            assert got.zeta == pytest.approx(ref.zeta, rel=0.02), name
            assert got.speed_m_s == pytest.approx(ref.speed_m_s, rel=0.01), name
