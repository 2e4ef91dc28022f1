"""Notebook 07's pipeline (bumplib.crossing) on one crossing written in every real export.

One synthetic drive (bumplib.synthetic) is written as each app writes it — phyphox CSV and
Excel, Sensor Logger zip from Android and from an iPhone (without "Standardise Units &
Frames"), Sensor Logger folder, SensorLog, Physics Toolbox g-Force Meter and Linear
Accelerometer — and every file goes through the same steps with only the path changed (the
linear-acceleration export, which has no gravity, also needs ``up``).  They must agree with
each other and with the drive's truth.
"""
import dataclasses
import json
import re

import nbformat
import numpy as np
import pytest
from fixtures.measured import make_format_fixtures as fx
from scipy import signal

import bumplib as bl
from bumplib import synthetic as syn
from bumplib.paths import repo_root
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
    Logger and SensorLog files carry a GPS speed, which is then the speed reported (the
    others' comes from the impact delay and the wheelbase), so speeds are compared within each
    source.  The delay is fitted in both cases: when it was fixed at wheelbase / GPS speed
    (until this test was written), this crossing's mean ride frequency moved from 1.595 to
    1.491 Hz with two ride frequencies (the generator's 1.585 Hz)."""
    ref = analysed["phyphox.csv"]["identify"]
    speeds = {}
    for name, a in analysed.items():
        got = a["identify"]
        print(f"{name:28s} f {got.f_body_hz:.3f} / {got.f_rear_hz:.3f} Hz, zeta "
              f"{got.zeta:.3f}, {got.speed_kmh:.1f} km/h ({got.speed_source})")
        assert got.f_body_hz == pytest.approx(ref.f_body_hz, rel=0.01), name
        assert got.f_rear_hz == pytest.approx(ref.f_rear_hz, rel=0.01), name
        assert got.zeta == pytest.approx(ref.zeta, rel=0.02), name
        first = speeds.setdefault(got.speed_source, got.speed_m_s)
        assert got.speed_m_s == pytest.approx(first, rel=0.01), name
    assert len(speeds) == 2


NOTEBOOK_07 = repo_root() / "notebooks" / "07_your_recording.ipynb"


def _your_part_of_notebook_07(**values):
    """Notebook 07 up to its Sec. 7 (the shipped synthetic recordings against the papers,
    which do not depend on the user's file), with the try-it cell's values replaced."""
    nb = nbformat.read(NOTEBOOK_07, as_version=4)
    end = next(i for i, c in enumerate(nb.cells) if c.cell_type == "markdown"
               and re.search(r"^## 7\.", c.source, re.M))
    nb.cells = nb.cells[:end]
    cell = next(c for c in nb.cells if "try-it" in c.metadata.get("tags", []))
    for name, value in values.items():
        pattern = re.compile(rf"^{name} = .*?(?=\s+#|$)", re.M)
        assert pattern.search(cell.source), name
        cell.source = pattern.sub(f"{name} = {value!r}", cell.source, count=1)
    return nb


@pytest.mark.parametrize("name", list(FORMATS))
def test_notebook_07_runs_on_every_export_by_changing_its_inputs(drive, name):
    """The issue's "done when": each export goes through notebook 07 itself with only the
    try-it cell changed (the file's path, the bump, the wheelbase, the phone axis that
    pointed forward, and for the linear-acceleration export, which has no gravity, the
    phone axis that pointed up).  None of these files is labelled synthetic, so the cells
    that compare with a synthetic drive's truth must stand aside."""
    import nbclient

    sc, files, _ = drive
    path, opts = files[name]
    values = {"PATH": str(path), "BUMP": dict(sc.bump),
              "WHEELBASE_M": sc.vehicle.wheelbase, "FORWARD": syn.forward_axis(sc.sensors[0])}
    if "up" in opts:
        values["UP"] = tuple(round(float(u), 3) for u in opts["up"])
    nb = _your_part_of_notebook_07(**values)
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(NOTEBOOK_07.parent)}}).execute()
    text = "\n".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                     for o in c.outputs)
    assert f"as {FORMATS[name]!r}" in text
    assert "SYNTHETIC" not in text


def test_notebook_07_reads_one_sensor_of_a_file_that_holds_several():
    """A file with several sensors (here the shipped Skoda drive: rear axle left and right,
    pelvis, head) needs the sensor named: READ_OPTIONS in the try-it cell, as the reader's
    message says."""
    import nbclient

    meta = json.loads((repo_root() / "data" / "measured" /
                       "skoda_half_car_20kmh_run1.json").read_text())
    with pytest.raises(ValueError, match="READ_OPTIONS"):
        bl.crossing.load(meta["file"])
    nb = _your_part_of_notebook_07(PATH=meta["file"], BUMP=meta["bump"],
                                   WHEELBASE_M=meta["vehicle"]["wheelbase_m"],
                                   READ_OPTIONS={"channel": "rear_axle_left"})
    nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(NOTEBOOK_07.parent)}}).execute()
    text = "\n".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                     for o in c.outputs)
    assert "rear_axle_left" in text and "SYNTHETIC" in text


def test_the_crossing_step_lists_the_bursts_and_warns_at_the_records_ends(drive):
    """A real file starts and ends with the phone being put down and picked up, often harder
    than the bump: the crossing step says which bursts it found and warns when the one it
    took lies at an end; CROP_S (crop_s) keeps the drive."""
    _, files, _ = drive
    path, _ = files["phyphox.csv"]
    rec = bl.crossing.vehicle_frame(bl.crossing.load(path).value).value
    t = rec.data.index.to_numpy()
    handled = rec.data.copy()
    handled["az"] += 30.0 * np.exp(-((t - (t[-1] - 0.5)) / 0.1) ** 2)   # picked up at the end
    step = bl.crossing.find_crossing(dataclasses.replace(rec, data=handled))
    assert step.value.t_peak > t[-1] - 1.0
    assert "WARNING" in step.note and "record's end" in step.note and "1 weaker burst" in step.note
    plain = bl.crossing.find_crossing(rec)
    assert "WARNING" not in plain.note and 2.5 < plain.value.t_start < 3.5
    kept = bl.crossing.load(path, crop_s=(1.0, 6.0))
    assert kept.value.data.index[0] >= 1.0 and kept.value.data.index[-1] <= 6.0
    assert "kept t = 1 s to 6 s" in kept.note
    with pytest.raises(ValueError, match="keeps no samples"):
        bl.crossing.load(path, crop_s=(50.0, 60.0))


def test_the_frame_step_says_when_the_phone_moved(drive):
    """A phone that slid or was turned during the record is in the wrong frame for part of
    it; braking and cornering tilt the specific force too, but by less."""
    _, files, _ = drive
    path, _ = files["phyphox.csv"]
    raw = bl.crossing.load(path).value
    assert "the phone moved" not in bl.crossing.vehicle_frame(raw).note
    d = raw.data.copy()
    after = d.index.to_numpy() > 5.0                    # turned 60° about its x axis at 5 s
    c, s_ = np.cos(np.radians(60)), np.sin(np.radians(60))
    y, z = d.loc[after, "ay"].to_numpy(), d.loc[after, "az"].to_numpy()
    d.loc[after, "ay"], d.loc[after, "az"] = c * y - s_ * z, s_ * y + c * z
    note = bl.crossing.vehicle_frame(dataclasses.replace(raw, data=d)).note
    assert "WARNING: the phone moved" in note and "CROP_S" in note


def test_comfort_is_evaluated_at_the_files_own_rate_when_it_is_faster():
    """A 400 Hz record (phyphox on Android) is resampled to 100 Hz for the fit, low-passed at
    40 Hz first: W_k's band goes to 80 Hz (ISO 2631-1 asks for 160 Hz), so an engine's 60 Hz
    would be lost from a_w.  full_rate gives the vehicle frame at the file's own rate, and the
    comfort step says at which rate it evaluated and what it missed."""
    import pandas as pd

    rng = np.random.default_rng(3)
    t = np.sort(np.arange(0.0, 10.0, 1 / 400) + 0.0002 * rng.standard_normal(4000))
    body, engine = 0.3 * np.sin(2 * np.pi * 1.5 * t), 1.0 * np.sin(2 * np.pi * 60.0 * t)
    raw = bl.measured.Recording(pd.DataFrame(
        {"ax": 0 * t, "ay": 0.3 * np.sin(2 * np.pi * 0.2 * t), "az": 9.80665 + body + engine},
        index=pd.Index(t, name="t")))
    rec = bl.crossing.vehicle_frame(raw, forward="+y").value
    full = bl.crossing.full_rate(raw, rec, forward="+y")
    assert np.diff(full.data.index).mean() == pytest.approx(1 / 400)
    assert bl.crossing.full_rate(raw.resample(100), rec) is rec          # nothing faster
    model = pd.DataFrame({"az": np.zeros(6001)}, index=pd.Index(np.arange(6001) / 1000,
                                                                name="t"))
    w_body, w_engine = np.abs(bl.comfort.weighting("Wk", np.array([1.5, 60.0])))
    a_w = {}
    for name, r in (("100 Hz", rec), ("400 Hz", full)):
        step = bl.crossing.comfort_table(r, model, shift=2.0)
        a_w[name] = step.value["a_w (m/s²)"].iloc[0]
        print(name, a_w[name], step.note)
    # (1.8 % low: the interpolation onto a uniform grid through the jitter loses a little
    # of the 60 Hz)
    assert a_w["400 Hz"] == pytest.approx(np.hypot(0.3 * w_body, w_engine) / np.sqrt(2),
                                          rel=0.03)
    assert a_w["100 Hz"] == pytest.approx(0.3 * w_body / np.sqrt(2), rel=0.05)  # engine lost
    note = bl.crossing.comfort_table(rec, model, shift=2.0).note
    assert "above 40 Hz is missed" in note and "full_rate(raw, rec)" in note
    assert "evaluated at 400 Hz" in bl.crossing.comfort_table(full, model, shift=2.0).note
