"""Readers, frames, resampling, sync and catalogue of bumplib.measured."""
import json
import math
import re
from pathlib import Path

import matplotlib
import numpy as np
import pandas as pd
import pytest
from fixtures.measured import make_format_fixtures as fx

from bumplib import measured as ms
from bumplib.paths import measured_dir

matplotlib.use("Agg")

FIX = Path(__file__).parent / "fixtures" / "measured"
G0 = ms.G0


fixture_signal = fx.fixture_signal     # the signal every fixture was written from


# ---- every format -------------------------------------------------------------------------
@pytest.mark.parametrize("name, fmt, gravity, tol", [
    ("phyphox_acceleration_with_g.csv", "phyphox", True, 1e-8),
    ("phyphox_tab.txt", "phyphox", True, 1e-8),
    ("phyphox_linear_acceleration_decimal_comma.csv", "phyphox", False, 1e-8),
    ("phyphox_export.zip", "phyphox-zip", True, 1e-8),
    ("sensorlog.csv", "sensorlog", True, 1e-5),
    ("TotalAcceleration.csv", "sensor-logger", True, 1e-5),
    ("Accelerometer.csv", "sensor-logger", False, 1e-5),
    ("physics_toolbox.csv", "physics-toolbox", True, 1e-3),
    ("generic_ms_g.csv", "generic", True, 1e-4),
    # issue 20 format fixtures (tests/fixtures/measured/make_format_fixtures.py)
    ("sensor_logger_android.zip", "sensor-logger-export", True, 1e-5),
    ("sensor_logger_ios.zip", "sensor-logger-export", True, 1e-5),
    ("sensor_logger_ios_standardised.zip", "sensor-logger-export", True, 1e-5),
    ("sensor_logger_ios_folder", "sensor-logger-export", True, 1e-5),
    ("phyphox_export.xlsx", "phyphox-xlsx", True, 1e-8),
    ("physics_toolbox_linear.csv", "physics-toolbox-linear", False, 1e-3),
])
def test_every_format_reads_the_same_signal(name, fmt, gravity, tol):
    rec = ms.read(FIX / name)
    assert rec.format == fmt
    assert rec.gravity_included is gravity
    t, a = fixture_signal()
    if not gravity:
        a = a - [0, 0, 9.81]
    d = rec.data
    assert d.index.name == "t" and d.index[0] == 0.0
    np.testing.assert_allclose(d.index.to_numpy(), t, atol=1e-6)
    got = d[["ax", "ay", "az"]].to_numpy()
    ok = np.isfinite(got).all(axis=1)
    np.testing.assert_allclose(got[ok], a[ok], atol=tol * 10)


def test_phyphox_nan_rows_are_gaps():
    d = ms.read(FIX / "phyphox_acceleration_with_g.csv").data
    assert d["ax"].isna().sum() == 1
    rep = ms.read(FIX / "phyphox_acceleration_with_g.csv").resample(100).meta["resampled_from"]
    assert rep["n_gaps"] == 1 and rep["longest_gap_s"] == pytest.approx(0.02)


def test_phyphox_zip_meta():
    rec = ms.read(FIX / "phyphox_export.zip")
    assert rec.meta["device"]["deviceModel"] == "Pixel 7"
    assert [e["event"] for e in rec.meta["time_events"]] == ["START", "PAUSE"]


def test_sensorlog_sign_gravity_and_speed():
    rec = ms.read(FIX / "sensorlog.csv")
    # iOS writes z = -1 g for a phone face up; the reader returns +g (specific force)
    assert rec.data["az"].iloc[0] == pytest.approx(9.81, abs=1e-4)
    assert rec.data["gz"].iloc[0] == pytest.approx(G0, abs=1e-6)
    assert rec.data["speed"].isna().sum() == 3  # iOS -1 = invalid
    assert rec.data["speed"].iloc[-1] == pytest.approx(8.3)
    lin = rec.remove_gravity()
    assert abs(lin.data["az"].iloc[0]) < 0.01


def test_generic_units_and_channels():
    rec = ms.read(FIX / "generic_ms_g.csv")
    assert rec.data["speed"].iloc[0] == pytest.approx(30 / 3.6)
    assert ms.channels(FIX / "generic_multichannel.csv") == ["floor", "seat"]
    with pytest.raises(ValueError, match="several sensors"):
        ms.read(FIX / "generic_multichannel.csv")
    seat = ms.read(FIX / "generic_multichannel.csv", channel="seat")
    floor = ms.read(FIX / "generic_multichannel.csv", channel="floor")
    np.testing.assert_allclose(floor.data["ax"], seat.data["ax"] / 2, atol=1e-4)
    assert seat.meta["channel"] == "seat"
    with pytest.raises(ValueError, match="no channel 'roof'"):
        ms.read(FIX / "generic_multichannel.csv", channel="roof")


def test_physics_toolbox_clock_passes_midnight():
    t = ms.read(FIX / "physics_toolbox.csv").data.index.to_numpy()
    np.testing.assert_allclose(np.diff(t), 0.01, atol=1e-9)


# ---- bad input ---------------------------------------------------------------------------
PH = '"Time (s)","Acceleration x (m/s^2)","Acceleration y (m/s^2)","Acceleration z (m/s^2)"\n'


@pytest.mark.parametrize("text, match", [
    ("", "empty"),
    ("\n\n", "empty"),
    (PH, "only a header"),
    (PH + "0.0,1,2,3\n0.01,1,abc,3\n", "non-numeric value 'abc'"),
    (PH + "0.0,1,2,3\n0.02,1,2,3\n0.01,1,2,3\n", "time decreases"),
    (PH + "0.0,1,2,3\n0.01,1,2,3\n0.01,1,2,3\n", "duplicate time"),
    ("t [s],ax [furlong],ay [furlong],az [furlong]\n0,1,2,3\n",
     r"unknown acceleration unit \[furlong\]"),
    ("t [fortnight],ax [g],ay [g],az [g]\n0,1,2,3\n", "unknown time unit"),
    (PH.replace(",", ";") + "0,0;1,5;2;3\n0.01;1,5;2;3\n", "mixed decimal separators"),
    ("foo,bar,baz\n1,2,3\n", "unknown recording format"),
    ("just one column\n1\n", "no separator"),
])
def test_bad_input_is_refused_clearly(tmp_path, text, match):
    p = tmp_path / "rec.csv"
    p.write_text(text)
    with pytest.raises(ms.FormatError, match=match):
        ms.read(p)


def test_unknown_format_lists_supported(tmp_path):
    p = tmp_path / "x.csv"
    p.write_text("foo,bar\n1,2\n")
    with pytest.raises(ms.FormatError) as e:
        ms.read(p)
    for name in ms.FORMATS:
        assert name in str(e.value)


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(FileNotFoundError):
        ms.read(tmp_path / "nope.csv")
    with pytest.raises(ms.FormatError, match="directory"):
        ms.read(tmp_path)


# ---- processing --------------------------------------------------------------------------
def rotation(yaw, pitch, roll):
    def R(axis, a):
        c, s = math.cos(a), math.sin(a)
        return {"x": np.array([[1, 0, 0], [0, c, -s], [0, s, c]]),
                "y": np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]]),
                "z": np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])}[axis]
    return R("z", yaw) @ R("y", pitch) @ R("x", roll)


def vehicle_signal(fs=100.0, T=20.0, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(0, T, 1 / fs)
    ax = 0.6 * np.sin(2 * np.pi * 0.2 * t) * (t > 4)      # speed changes dominate ...
    ay = 0.15 * np.sin(2 * np.pi * 0.35 * t + 1) * (t > 4)  # ... lateral sway
    az = G0 + 3.0 * np.exp(-((t - 10) / 0.1) ** 2) * np.sin(2 * np.pi * 6 * (t - 10))
    A = np.column_stack([ax, ay, az]) + 0.01 * rng.standard_normal((t.size, 3))
    return t, A


def test_to_vehicle_frame_recovers_a_known_mount():
    t, Av = vehicle_signal()
    Q = rotation(math.radians(35), math.radians(-20), math.radians(8))  # phone axes in vehicle
    Ap = Av @ Q  # rows: f_phone = Qᵀ f_vehicle
    rec = ms.Recording(pd.DataFrame(Ap, columns=["ax", "ay", "az"], index=pd.Index(t, name="t")))
    fwd_phone = Q.T @ np.array([1.0, 0, 0])
    veh = rec.to_vehicle_frame(forward=fwd_phone)
    assert veh.frame == "vehicle"
    got = veh.data[["ax", "ay", "az"]].to_numpy()
    np.testing.assert_allclose(got[:, 2].mean(), Av[:, 2].mean(), atol=0.01)
    # z exactly, x and y up to the small error of the principal axis
    assert np.corrcoef(got[:, 0], Av[:, 0])[0, 1] > 0.99
    assert np.corrcoef(got[:, 1], Av[:, 1])[0, 1] > 0.95
    lin = veh.remove_gravity()
    assert abs(lin.data["az"][t < 4].mean()) < 0.01
    R = np.array(veh.meta["rotation"])
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-6)


def test_a_record_without_horizontal_motion_needs_the_forward_axis():
    """Nothing horizontal to take the forward direction from (a record made standing
    still, or a synthetic one): the forward axis given decides, and without it the error
    says to give it (it used to be "cannot normalise the forward axis vector [0. 0. 0.]")."""
    t = np.arange(0.0, 10.0, 0.01)
    tilted = rotation(0.0, math.radians(-10), 0.0)
    A = np.column_stack([0 * t, 0 * t, G0 + np.sin(2 * np.pi * 1.5 * t)]) @ tilted
    rec = ms.Recording(pd.DataFrame(A, columns=["ax", "ay", "az"], index=pd.Index(t, name="t")))
    veh = rec.to_vehicle_frame(forward="+y")
    R = np.array(veh.meta["rotation"])
    assert veh.meta["frame_method"] == "forward hint"
    assert R[0] @ np.array([0.0, 1.0, 0.0]) > 0.98            # x along the phone's +y
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-5)      # stored to 6 digits
    with pytest.raises(ValueError, match="no horizontal acceleration.*forward="):
        rec.to_vehicle_frame()


def test_estimate_gravity_uses_the_quiet_stretch():
    t, Av = vehicle_signal()
    df = pd.DataFrame(Av, columns=["ax", "ay", "az"], index=t)
    g, (t0, t1) = ms.estimate_gravity(df, 1.0)
    assert t1 <= 4.0 + 1e-9 or t0 >= 4.0
    assert np.linalg.norm(g) == pytest.approx(G0, abs=0.02)


def test_linear_acceleration_has_no_gravity_to_estimate():
    rec = ms.read(FIX / "phyphox_linear_acceleration_decimal_comma.csv")
    with pytest.raises(ValueError, match="gravity removed"):
        rec.to_vehicle_frame()


def test_resample_reports_jitter_and_refuses_long_gaps():
    rng = np.random.default_rng(1)
    t = np.cumsum(0.01 + 0.0005 * rng.standard_normal(500))
    t = t - t[0]
    df = pd.DataFrame({"ax": np.sin(t), "ay": 0 * t, "az": G0 + 0 * t}, index=pd.Index(t, name="t"))
    rec = ms.Recording(df)
    rep = rec.timing()
    assert rep["jitter_s"] == pytest.approx(0.0005, rel=0.2)
    r2 = rec.resample(100)
    np.testing.assert_allclose(np.diff(r2.data.index), 0.01, atol=1e-12)
    np.testing.assert_allclose(r2.data["ax"], np.sin(r2.data.index), atol=1e-3)
    t_gap = np.concatenate([t[:200], t[250:]])
    gap = ms.Recording(df.loc[t_gap])
    with pytest.raises(ValueError, match="exceeds max_gap"):
        gap.resample(100)
    assert len(gap.resample(100, max_gap=1.0).data) > 0
    with pytest.raises(ValueError, match="positive sampling rate"):
        rec.resample(0)


def test_resampling_a_faster_record_does_not_fold_its_vibration_into_the_band():
    """phyphox on Android records at the sensor's rate (often 400-500 Hz): a 98 Hz engine
    order resampled to 100 Hz by interpolation alone comes back as a 2 Hz oscillation of
    nearly its own size (0.33 m/s² r.m.s. error here); the anti-alias low-pass removes it."""
    rng = np.random.default_rng(3)
    t = np.sort(np.arange(0.0, 10.0, 1 / 400) + 0.0002 * rng.standard_normal(4000))
    body = np.sin(2 * np.pi * 1.5 * t)
    df = pd.DataFrame({"ax": 0 * t, "ay": 0 * t,
                       "az": G0 + body + 0.5 * np.sin(2 * np.pi * 98.0 * t),
                       "speed": np.where(np.arange(t.size) % 400 == 0, 8.0, np.nan)},
                      index=pd.Index(t, name="t"))
    r = ms.Recording(df).resample(100)
    assert r.meta["resampled_from"]["anti_alias_hz"] == pytest.approx(40.0)
    tt = r.data.index.to_numpy()
    err = (r.data["az"] - G0 - np.sin(2 * np.pi * 1.5 * tt)).to_numpy()[100:-100]
    assert np.sqrt(np.mean(err ** 2)) < 0.02
    assert r.data["speed"].dropna().eq(8.0).all()           # a column with gaps: interpolated
    # at about the target rate nothing is filtered
    slow = ms.Recording(df.iloc[::4]).resample(100)
    assert slow.meta["resampled_from"]["anti_alias_hz"] is None


def test_filter_needs_uniform_sampling():
    t = np.sort(np.random.default_rng(2).uniform(0, 5, 500))
    rec = ms.Recording(pd.DataFrame({"ax": t, "ay": t, "az": t}, index=t))
    with pytest.raises(ValueError, match="resample"):
        rec.filtered(high=10)
    u = rec.resample(100)
    lp = u.filtered(high=5)
    assert lp.gravity_included
    assert not u.filtered(low=0.5).gravity_included
    with pytest.raises(ValueError, match="must lie in"):
        u.filtered(high=80)


def test_detect_bump_and_align():
    t, Av = vehicle_signal()
    rec = ms.Recording(pd.DataFrame(Av, columns=["ax", "ay", "az"], index=pd.Index(t, name="t")))
    bp = ms.detect_bump(rec)
    assert 9.6 < bp.t_start < bp.t_peak < bp.t_end < 10.4
    sim_t = np.arange(0, 12, 0.001)
    sim = pd.DataFrame({"az": G0 + 3.0 * np.exp(-((sim_t - 6.37) / 0.1) ** 2)
                        * np.sin(2 * np.pi * 6 * (sim_t - 6.37))}, index=sim_t)
    shift = ms.align(sim, rec)
    assert shift == pytest.approx(10 - 6.37, abs=0.003)
    with pytest.raises(KeyError, match="no column"):
        ms.align(sim, rec, channel="speed")


def test_no_bump_in_noise():
    t = np.arange(0, 10, 0.01)
    rec = ms.Recording(pd.DataFrame({"ax": 0 * t, "ay": 0 * t,
                                     "az": G0 + 0.01 * np.sin(7 * t)}, index=t))
    with pytest.raises(ValueError, match="no bump"):
        ms.detect_bump(rec, threshold=50)


# ---- shipped recordings and catalogue ------------------------------------------------------
PAPERS = {"viet_dung_2025", "comsol_full_car", "skoda_half_car", "atepor_2020", "singh_2023"}


def test_catalog_lists_every_shipped_recording():
    cat = ms.catalog()
    assert PAPERS <= set(cat["paper"])
    synthetic = cat["file"].str.contains(r"\.synthetic\.")
    assert (cat["source"][synthetic] == "synthetic").all()
    assert (cat["source"][~synthetic] == "measured").all()   # real recordings are welcome
    sk = cat.query("paper == 'skoda_half_car' and source == 'synthetic'")
    assert len(sk) == 9 * 4
    assert set(sk["speed_kmh"]) == {10.0, 20.0, 30.0}
    assert set(sk["channel"]) == {"rear_axle_left", "rear_axle_right", "pelvis", "head"}
    # every reader is exercised by a shipped file
    assert {"phyphox", "phyphox-zip", "sensorlog", "sensor-logger", "physics-toolbox",
            "generic"} <= set(cat["format"])
    assert (cat["licence"] == "CC-BY-4.0").all()


def check_labelled(directory):
    """Every recording in ``directory`` reads and is labelled by the rules: ``.synthetic.``
    files say synthetic (generator fields), every other file says measured (protocol)."""
    cat = ms.catalog(directory)
    for row in cat.drop_duplicates("file").itertuples():
        path = Path(directory) / row.file
        ch = row.channel if ms.channels(path) else None
        rec = ms.read(path, channel=ch)
        assert rec.format == row.format
        assert ms.labelling_problems(path) == []
        if ".synthetic." in row.file:
            assert rec.is_synthetic and "synthetic" in rec.label
            assert 95 < rec.timing()["fs_median_hz"] < 105
        else:
            assert rec.source == "measured" and "measured" in rec.label
    return cat


def test_every_shipped_file_reads_and_is_labelled():
    check_labelled(measured_dir())


def test_viet_dung_bump_passage_in_the_reported_window():
    """Viet Dung 2025 Sec. 4.1 reports the bump between about 9.5 and 11.5 s."""
    for row in ms.catalog().query("paper == 'viet_dung_2025' and source == 'synthetic'")\
            .itertuples():
        rec = ms.read(row.path).resample(100).to_vehicle_frame().remove_gravity()
        bp = ms.detect_bump(rec)
        assert 9.5 < bp.t_start < bp.t_peak < 11.5, (row.file, bp)
        assert abs(rec.data["az"][rec.data.index < 8].mean()) < 0.05


def test_overlay_legend_says_synthetic():
    import matplotlib.pyplot as plt

    from bumplib import plotting

    row = ms.catalog().query("scenario == 'trapezoid_30kmh' and source == 'synthetic'").iloc[0]
    rec = ms.read(row.path).resample(100).to_vehicle_frame().remove_gravity()
    sim = rec.data[["az"]].rolling(5, center=True, min_periods=1).mean()
    fig, axes = plotting.overlay_measured(rec, sim, shift=0.0)
    texts = [t.get_text() for t in axes[0, 0].get_legend().get_texts()]
    assert any("synthetic" in t for t in texts) and "model" in texts
    assert axes.shape == (3, 2)
    plt.close(fig)


# ---- issue 17: decoding, truncated rows, sidecar types, the fast parser --------------------
GENERIC = "t [s],ax [m/s^2],ay [m/s^2],az [m/s^2],Bemerkung\n"


def generic_rows(n, note="Straße é"):
    return "".join(f"{0.01 * k:.2f},0.1,{0.2 + 0.01 * k:.2f},9.8,{note}\n" for k in range(n))


@pytest.mark.parametrize("encoding", ["latin-1", "cp1252", "utf-8", "utf-8-sig", "utf-16"])
@pytest.mark.parametrize("n", [10, 11])
def test_text_encodings_of_odd_and_even_length(tmp_path, encoding, n):
    """UTF-16 only with its byte-order mark: a Latin-1 file of even length used to be read
    as UTF-16 garbage ('the header has no separator'), one byte more read fine."""
    note = "Messfahrt “A” – 20 km/h" if encoding == "cp1252" else "Straße é"
    raw = (GENERIC + generic_rows(n, note)).encode(encoding)
    pads = (b"", b" ") if encoding != "utf-16" else (b"", " ".encode("utf-16-le"))
    for extra in pads:                           # one file of each parity (UTF-16: even)
        p = tmp_path / f"rec_{len(raw + extra) % 2}.csv"
        p.write_bytes(raw + extra)
        rec = ms.read(p)
        assert rec.data.shape == (n, 3) and rec.format == "generic"
        np.testing.assert_allclose(rec.data["ay"].to_numpy(), 0.2 + 0.01 * np.arange(n))


def test_utf16_without_a_byte_order_mark_is_refused(tmp_path):
    p = tmp_path / "rec.csv"
    p.write_bytes((GENERIC + generic_rows(5)).encode("utf-16-le"))
    with pytest.raises(ms.FormatError, match="UTF-16 without a byte-order mark"):
        ms.read(p)
    for bad in (b"t\x00 \xd8", (GENERIC + generic_rows(5)).encode("utf-16-le") + b"\n"):
        p.write_bytes(b"\xff\xfe" + bad)          # BOM, then a lone surrogate / odd length
        with pytest.raises(ms.FormatError, match="byte-order mark but is not UTF-16"):
            ms.read(p)


@pytest.mark.parametrize("tail, what", [
    ("0.10,0.1,0.", "has 3 of 4 fields"),                   # cut inside the row
    ("0.10,0.1,0.2,", "ends in an empty field without a line break"),
    ("0.10,0.1,0.2\n\n", "has 3 of 4 fields"),              # a short row, then blank lines
])
def test_a_truncated_last_row_is_dropped_with_a_warning(tmp_path, tail, what):
    """It used to come back as a row of NaN, silently."""
    p = tmp_path / "rec.csv"
    body = "".join(f"{0.01 * k:.2f},0.1,0.2,9.8\n" for k in range(10))
    p.write_text("t [s],ax [m/s^2],ay [m/s^2],az [m/s^2]\n" + body + tail)
    with pytest.warns(ms.RecordingWarning, match=rf"rec.csv: the last row \(line 12, "
                                                 rf"'0.10,0.1,0.*'\) {what}: the file looks "
                                                 "truncated.*dropped") as rec:
        r = ms.read(p)
    assert rec[0].filename == __file__
    assert len(r.data) == 10 and np.isfinite(r.data.to_numpy()).all()


def test_complete_files_keep_their_last_row(tmp_path):
    """A missing value written as an empty field, and a file without a final line break,
    are complete: no row is dropped, no warning."""
    import warnings

    p = tmp_path / "rec.csv"
    head = "t [s],ax [m/s^2],ay [m/s^2],az [m/s^2]\n"
    body = "".join(f"{0.01 * k:.2f},0.1,0.2,9.8\n" for k in range(10))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for last in ("0.10,0.1,0.2,\n", "0.10,0.1,0.2,9.8"):
            p.write_text(head + body + last)
            d = ms.read(p).data
            assert len(d) == 11 and d["ax"].iloc[-1] == 0.1


def test_a_short_row_inside_the_file_names_its_line(tmp_path):
    p = tmp_path / "rec.csv"
    rows = [f"{0.01 * k:.2f},0.1,0.2,9.8" for k in range(10)]
    rows[4] = "0.04,0.1,0.2"
    p.write_text("t [s],ax [m/s^2],ay [m/s^2],az [m/s^2]\n" + "\n".join(rows) + "\n")
    with pytest.raises(ms.FormatError, match=r"line 6 has 3 fields, the first data row 4"):
        ms.read(p)


def test_fast_and_careful_parsers_agree(tmp_path):
    """Quoted fields take the line-by-line path: same numbers as the C parser's."""
    rng = np.random.default_rng(3)
    vals = rng.normal(0, 3, (200, 3))
    plain = "".join(f"{0.01 * k:.2f},{a:.9g},{b:.9g},{c:.9g}\n" for k, (a, b, c) in
                    enumerate(vals))
    quoted = "".join(f'"{0.01 * k:.2f}","{a:.9g}",{b:.9g},{c:.9g}\n' for k, (a, b, c) in
                     enumerate(vals))
    head = "t [s],ax [m/s^2],ay [m/s^2],az [m/s^2]\n"
    (tmp_path / "a.csv").write_text(head + plain)
    (tmp_path / "b.csv").write_text(head + quoted)
    a = ms.read(tmp_path / "a.csv", check=False).data   # random numbers, not a phone
    b = ms.read(tmp_path / "b.csv", check=False).data
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    np.testing.assert_array_equal(a.to_numpy(), np.array(
        [[float(f"{a_:.9g}"), float(f"{b_:.9g}"), float(f"{c_:.9g}")] for a_, b_, c_ in vals]))


@pytest.mark.parametrize("sidecar, match", [
    ("[1, 2]", r"holds a list, but a sidecar is one JSON object"),
    ('"measured"', r"holds a string"),
    ('{"gravity_included": "yes"}', r"'gravity_included' must be true/false, got 'yes'"),
    ('{"speed_kmh": "20"}', r"'speed_kmh' must be a number or null, got '20'"),
    ('{"channels": ["a", 1]}', r"'channels' must be a list of strings"),
    ('{"forward_axis": 1}', r"'forward_axis' must be a phone axis"),
    ('{"bump": [0.1, 2.0]}', r"'bump' must be an object"),
    ('{"speed_kmh": true}', r"'speed_kmh' must be a number"),
])
def test_sidecar_types_get_our_messages(tmp_path, sidecar, match):
    (tmp_path / "rec.csv").write_text("t [s],ax [m/s^2],ay [m/s^2],az [m/s^2]\n0,1,2,3\n"
                                      "0.01,1,2,3\n")
    (tmp_path / "rec.json").write_text(sidecar)
    with pytest.raises(ms.FormatError, match=match):
        ms.read(tmp_path / "rec.csv")
    with pytest.raises(ms.FormatError, match=match):
        ms.catalog(tmp_path)


def test_every_shipped_sidecar_has_the_right_types():
    for sc in sorted(measured_dir().glob("*.json")):
        assert isinstance(ms.load_sidecar(sc), dict)


# ---- issue 20: real recordings are welcome ---------------------------------------------------
NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"


def selection_cells(md_path):
    """The code of the cells tagged ``select-recordings`` in a notebook's MyST twin."""
    text = md_path.read_text(encoding="utf-8")
    cells = re.findall(r"```\{code-cell\} ipython3\n:tags: \[([^\]]*)\]\n\n(.*?)\n```", text,
                       flags=re.S)
    return [code for tags, code in cells if "select-recordings" in tags]


def add_measured_copy(directory, synthetic_file):
    """A copy of a shipped recording labelled measured, with every protocol field."""
    src = Path(directory) / synthetic_file
    stem = "student_" + src.name.split(".")[0]
    ext = src.name.split(".")[-1]
    dst = Path(directory) / f"{stem}.{ext}"
    dst.write_bytes(src.read_bytes())
    meta = json.loads(ms.sidecar_path(src).read_text())
    meta = {k: v for k, v in meta.items() if k not in ("generator", "generator_version", "seed",
                                                       "simulation")}
    meta.update(source="measured", file=dst.name, device="phone model",
                speed_method="GPS", recorded_by="a student", vehicle={"name": "make model"})
    (Path(directory) / f"{stem}.json").write_text(json.dumps(meta))
    return dst.name


def test_adding_measured_recordings_breaks_nothing(tmp_path, monkeypatch):
    """Copy data/measured, add one measured-labelled file per paper: the catalogue, the
    labelling rules and every notebook's recording-selection cells still work, and each
    selection puts the measured file first."""
    import shutil

    import bumplib as bl
    from bumplib import registry
    from bumplib.recordings import catalogue

    d = tmp_path / "measured"
    shutil.copytree(measured_dir(), d)
    added = {}
    for row in ms.catalog(d).query("source == 'synthetic'").drop_duplicates("paper")\
            .itertuples():
        added[row.paper] = add_measured_copy(d, row.file)
    assert set(added) == PAPERS
    monkeypatch.setattr(catalogue, "measured_dir", lambda: d)
    cat = check_labelled(d)
    assert set(cat.query("source == 'measured'")["file"]) == set(added.values())
    by_notebook = {p.notebook: p.id for p in registry.PAPERS.values()}
    ran = 0
    for md in sorted(NOTEBOOKS.glob("0[1-5]_*.md")):
        paper = by_notebook[md.with_suffix(".ipynb").name]
        cells = selection_cells(md)
        assert cells, f"{md.name} has no cell tagged select-recordings"
        ns = {"bl": bl, "pd": pd, "np": np, "PAPER": paper}
        for code in cells:
            exec(compile(code, f"{md.name}:select-recordings", "exec"), ns)
            ran += 1
        sel = ns["SELECTED"]
        assert added[paper] in set(sel["file"]), (md.name, sel["file"])
        groups = sel.groupby(level=0) if sel.index.nlevels > 1 else [(None, sel)]
        for _, g in groups:                               # measured first in each scenario
            order = g["source"].map(ms.SOURCE_ORDER).to_numpy()
            assert (np.diff(order) >= 0).all(), (md.name, g["file"])
    assert ran >= 5


def test_labelling_rules_name_what_is_wrong(tmp_path):
    (tmp_path / "run.csv").write_bytes((FIX / "phyphox_acceleration_with_g.csv").read_bytes())
    assert ms.labelling_problems(tmp_path / "run.csv") == ["run.csv: no sidecar run.json"]
    (tmp_path / "run.json").write_text('{"source": "synthetic"}')
    probs = ms.labelling_problems(tmp_path / "run.csv")
    assert "without .synthetic. in its name must say 'measured'" in probs[0]
    assert any("lacks 'speed_method'" in p for p in probs)


def test_recordings_for_filters_by_scenario_and_sorts_measured_first():
    sel = ms.recordings_for("viet_dung_2025", bump="trapezoid", speed_kmh=30.0)
    assert list(sel["file"]) == ["viet_dung_2025_trapezoid_30kmh.synthetic.csv"]
    assert ms.recordings_for("viet_dung_2025", speed_kmh=50.0).empty
    assert len(ms.recordings_for("skoda_half_car", speed_kmh=20.0, channel="head")) == 3


# ---- issue 20: the apps' own exports -------------------------------------------------------
def test_sensor_logger_platform_sign_and_gps_speed():
    """iOS without "Standardise Units & Frames" is −Android on every axis (COORDINATES.md):
    after reading, the three exports agree sample by sample, and so does braking's sign."""
    recs = {f: ms.read(FIX / f) for f in ("sensor_logger_android.zip", "sensor_logger_ios.zip",
                                          "sensor_logger_ios_standardised.zip",
                                          "sensor_logger_ios_folder")}
    ref = recs["sensor_logger_android.zip"].data[["ax", "ay", "az", "gx", "gy", "gz"]]
    for f, rec in recs.items():
        np.testing.assert_allclose(rec.data[ref.columns].to_numpy(), ref.to_numpy(), atol=2e-6)
        assert rec.data["gz"].iloc[0] == pytest.approx(9.81, abs=1e-6), f
    assert "multiplied by -1" in recs["sensor_logger_ios.zip"].meta["axis_convention"]
    assert recs["sensor_logger_ios.zip"].meta["files_used"] == "Accelerometer.csv + Gravity.csv"
    assert recs["sensor_logger_android.zip"].meta["files_used"] == "TotalAcceleration.csv"
    assert recs["sensor_logger_android.zip"].meta["platform"] == "Android"
    sp = recs["sensor_logger_ios.zip"].data["speed"]          # -1 in Location.csv = invalid
    assert sp.isna().sum() == 19 and sp.iloc[15] == pytest.approx(8.45, abs=1e-3)


def test_sensor_logger_accelerometer_alone_asks_for_gravity_in_its_own_terms(tmp_path):
    files = {n: (FIX / "sensor_logger_ios_folder" / n).read_bytes()
             for n in ("Metadata.csv", "Accelerometer.csv")}
    (tmp_path / "rec").mkdir()
    for n, b in files.items():
        (tmp_path / "rec" / n).write_bytes(b)
    rec = ms.read(tmp_path / "rec")
    assert not rec.gravity_included
    with pytest.raises(ValueError, match=r"Sensor Logger.*'Gravity'") as e:
        rec.to_vehicle_frame()
    assert "phyphox" not in str(e.value)


def test_phyphox_xlsx_metadata_and_missing_cell():
    rec = ms.read(FIX / "phyphox_export.xlsx")
    assert rec.meta["device"]["deviceModel"] == "Pixel 7" and rec.meta["set"] == "Raw Data"
    assert [e["event"] for e in rec.meta["time_events"]] == ["START", "PAUSE"]
    assert rec.data["ax"].isna().sum() == 1


def test_phyphox_linear_acceleration_hint_names_phyphox():
    rec = ms.read(FIX / "phyphox_linear_acceleration_decimal_comma.csv")
    with pytest.raises(ValueError, match="Acceleration with g"):
        rec.gravity()


@pytest.mark.parametrize("how, n", [("drop", 30), ("mean", 30)])
def test_on_duplicate(tmp_path, how, n):
    lines = (FIX / "generic_ms_g.csv").read_text().splitlines()
    lines.insert(5, lines[4].replace(lines[4].split(",")[1], "0.5", 1))   # same time again
    p = tmp_path / "dup.csv"
    p.write_text("\n".join(lines) + "\n")
    with pytest.raises(ms.FormatError, match=r'duplicate time .*on_duplicate="drop"'):
        ms.read(p)
    rec = ms.read(p, on_duplicate=how)
    assert len(rec.data) == n and rec.meta["duplicates_removed"] == 1
    first = ms.read(FIX / "generic_ms_g.csv").data["ax"].iloc[3]
    got = rec.data["ax"].iloc[3]
    assert got == pytest.approx(first if how == "drop" else (first + 0.5 * G0) / 2, abs=1e-4)
    with pytest.raises(ValueError, match="on_duplicate='keep'"):
        ms.read(p, on_duplicate="keep")


@pytest.mark.parametrize("head, scale_t, scale_a, match", [
    ("t [s],ax [m/s^2],ay [m/s^2],az [m/s^2]", 1.0, 1 / G0, r"look like g written as m/s²"),
    ("t [s],ax [g],ay [g],az [g]", 1.0, 1.0, r"look like m/s² written as g"),
    ("t [ms],ax [m/s^2],ay [m/s^2],az [m/s^2]", 1.0, 1.0, r"1000 x too small.*s <-> ms"),
    ("t [s],ax [m/s^2],ay [m/s^2],az [m/s^2]", 1000.0, 1.0, r"1000 x too large"),
])
def test_wrong_units_are_caught_at_read_time(tmp_path, head, scale_t, scale_a, match):
    t, a = fixture_signal()
    rows = [head] + [f"{tk * scale_t:.6f},{x * scale_a:.6f},{y * scale_a:.6f},{z * scale_a:.6f}"
                     for tk, (x, y, z) in zip(t, a)]
    p = tmp_path / "rec.csv"
    p.write_text("\n".join(rows) + "\n")
    with pytest.raises(ms.FormatError, match=match):
        ms.read(p)
    assert len(ms.read(p, check=False).data) == 30


def test_a_short_record_is_refused_by_the_step_that_needs_more():
    rec = ms.read(FIX / "phyphox_acceleration_with_g.csv")
    with pytest.raises(ValueError, match=r"lasts 0.29 s, but finding the bump"):
        ms.detect_bump(rec)
