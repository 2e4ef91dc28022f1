"""ISO 2631-1 weightings and metrics (bumplib.comfort); every test here can fail.

Reference table: ISO 2631-1:1997 Table 3 (Wk, Wd × 1000 at the nominal one-third-octave
frequencies 0.1-400 Hz), copied with its provenance header into data/reference/ so the test is
self-contained; when the shared reference folder is beside the clone the copy is checked
against it.

Which frequencies and what tolerance: Table 3 lists the factors at the *nominal* band
frequencies (1.25, 1.6, 2, ... Hz) and the analog weighting evaluated there reproduces every
entry to within one unit of the last printed digit (measured: at most 0.70 unit, Wk at
16 Hz; 0.46 unit for Wd).  Half a unit would be pure rounding; two Wk entries (1.25 Hz,
16 Hz) are 0.55 and 0.70 unit off, so the table was not rounded from exactly these
parameters and we allow one unit (≤ 0.3 % for Wk, ≤ 0.6 % for Wd, whose small
high-frequency entries have only two or three digits).  Evaluated at the exact centres
10^(n/10) Hz (ISO 8041 style) the same function misses the table by up to 15 units: the
exact-centre values differ from the nominal ones by up to 1.1 % within 0.5-80 Hz (1.4 %
against the rounded table, the figure quoted in issue 3) and 2.6 % over 0.1-400 Hz (at
160 Hz, where |W| falls as f⁻³).  The second test checks this, so the nominal test can tell
the two apart.
"""
import decimal
import math
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import bumplib as bl
from bumplib import comfort
from bumplib.comfort import SamplingError

DATA = Path(__file__).resolve().parents[1] / "data" / "reference" / "iso2631_weighting_factors.csv"
SHARED = Path(__file__).resolve().parents[2] / "shared" / "reference" / \
    "iso2631_weighting_factors.csv"
WK_PARAMS = dict(f1=0.4, f2=100, f3=12.5, f4=12.5, Q4=0.63, f5=2.37, Q5=0.91, f6=3.35,
                 Q6=0.91)


def table(path=DATA) -> pd.DataFrame:
    return pd.read_csv(path, comment="#", dtype=str)


def ulp(text: str) -> float:
    """One unit in the last printed digit of a decimal string ('80.0' -> 0.1)."""
    return 10.0 ** decimal.Decimal(text).as_tuple().exponent


def series(values, fs, name="az", t0=0.0):
    t = t0 + np.arange(len(values)) / fs
    return pd.Series(np.asarray(values, float), index=pd.Index(t, name="t"), name=name)


def sine(f, amplitude=1.0, fs=1000.0, duration=10.0, name="az", phase=0.0):
    t = np.arange(int(round(duration * fs))) / fs
    return series(amplitude * np.sin(2 * np.pi * f * t + phase), fs, name)


# ------------------------------------------------------------------------------ reference data
def test_reference_copy_has_provenance_and_equals_shared():
    text = DATA.read_text()
    assert text.startswith("# ISO 2631-1:1997 Table 3")
    if SHARED.exists():
        assert text == SHARED.read_text(), "data/reference copy differs from shared/reference"
    tab = table()
    f = tab.frequency_hz.astype(float)
    assert len(tab) == 37 and f.iloc[0] == 0.1 and f.iloc[-1] == 400.0
    assert np.all(np.diff(f) > 0)


@pytest.mark.parametrize("name", ["Wk", "Wd"])
def test_whole_table_at_nominal_frequencies_within_one_printed_unit(name):
    tab = table()
    f = tab.frequency_hz.astype(float).to_numpy()
    printed = tab[f"{name}_x1000"]
    ours = 1000 * np.abs(comfort.weighting(name, f))
    units = np.array([ulp(s) for s in printed])
    miss = np.abs(ours - printed.astype(float).to_numpy()) / units
    bad = {float(fi): (p, round(o, 3)) for fi, p, o, m in zip(f, printed, ours, miss) if m > 1}
    assert not bad, f"{name} entries off by more than one printed unit: {bad}"


@pytest.mark.parametrize("name", ["Wk", "Wd"])
def test_exact_band_centres_do_not_reproduce_table(name):
    """The 10^(n/10) evaluation differs by up to 1.1 % in 0.5-80 Hz and 2.6 % overall."""
    tab = table()
    f_nom = tab.frequency_hz.astype(float).to_numpy()
    f_exact = 10.0 ** (np.arange(-10, 27) / 10)
    assert np.allclose(f_exact, f_nom, rtol=0.02)          # same bands, row by row
    printed = tab[f"{name}_x1000"]
    units = np.array([ulp(s) for s in printed])
    exact = 1000 * np.abs(comfort.weighting(name, f_exact))
    assert np.max(np.abs(exact - printed.astype(float)) / units) > 10
    rel = np.abs(comfort.weighting(name, f_exact)) / np.abs(comfort.weighting(name, f_nom)) - 1
    band = (f_nom >= 0.5) & (f_nom <= 80)
    assert 0.010 < np.max(np.abs(rel[band])) < 0.012
    assert 0.025 < np.max(np.abs(rel)) < 0.027
    vs_table = np.abs(exact / printed.astype(float).to_numpy() - 1)
    assert 0.012 < np.max(vs_table[band]) < 0.0145


def test_values_quoted_in_issue():
    wk = np.abs(comfort.weighting("Wk", [1, 4, 8, 16]))
    wd = np.abs(comfort.weighting("Wd", [1, 4, 8, 16]))
    assert np.allclose(wk, [0.482, 0.967, 1.036, 0.768], atol=1e-3)
    assert np.allclose(wd, [1.011, 0.512, 0.253, 0.125], atol=1e-3)
    # the CSV header names a known typo elsewhere: Wd at 10 Hz is 0.202, not 0.212
    assert abs(abs(comfort.weighting("Wd", 10.0)) - 0.202) < 5e-4


def test_transfer_function_matches_the_annex_a_product_written_out():
    """Independent transcription of the four ISO 2631-1 Annex A factors, for Wk."""
    p = WK_PARAMS
    f = np.logspace(-2, 3, 301)
    s = 2j * np.pi * f
    w = {k: 2 * np.pi * v for k, v in p.items() if k.startswith("f")}
    q = 1 / math.sqrt(2)
    Hh = 1 / (1 + w["f1"] / (q * s) + (w["f1"] / s) ** 2)
    Hl = 1 / (1 + s / (q * w["f2"]) + (s / w["f2"]) ** 2)
    Ht = (1 + s / w["f3"]) / (1 + s / (p["Q4"] * w["f4"]) + (s / w["f4"]) ** 2)
    Hs = (1 + s / (p["Q5"] * w["f5"]) + (s / w["f5"]) ** 2) / \
        (1 + s / (p["Q6"] * w["f6"]) + (s / w["f6"]) ** 2) * (w["f5"] / w["f6"]) ** 2
    assert np.allclose(comfort.weighting("Wk", f), Hh * Hl * Ht * Hs, rtol=1e-12, atol=0)
    assert comfort.weighting("Wk", 0.0) == 0                 # high-pass: no DC
    assert isinstance(comfort.weighting("Wk", 4.0), complex)


def test_wf_asymptotes():
    """Wf (not in Table 3 here): check its form by its low- and high-frequency limits."""
    w = comfort.WEIGHTINGS["Wf"]
    lo, hi = 1e-4, 1e3
    assert abs(abs(comfort.weighting("Wf", lo))
               / ((lo / w.f1) ** 2 * (w.f5 / w.f6) ** 2) - 1) < 1e-3
    assert abs(abs(comfort.weighting("Wf", hi)) / ((w.f2 / hi) ** 2 * (w.f4 / hi) ** 2) - 1) < 1e-2
    f = np.logspace(-2, 1, 2000)
    peak = f[np.argmax(np.abs(comfort.weighting("Wf", f)))]
    assert 0.1 < peak < 0.25                                 # peaks in the sickness band


def test_unknown_weighting_and_bad_frequency():
    with pytest.raises(ValueError, match="unknown frequency weighting 'Wz'.*Wk"):
        comfort.weighting("Wz", 1.0)
    with pytest.raises(ValueError, match="non-negative"):
        comfort.weighting("Wk", [-1.0])
    assert comfort.get_weighting("wk").name == "Wk"


# ------------------------------------------------------------------- time domain vs analog
def complex_gain(y, x_t, f):
    """Least-squares complex gain of y against sin(2πft) on the samples given."""
    A = np.column_stack([np.sin(2 * np.pi * f * x_t), np.cos(2 * np.pi * f * x_t)])
    (a, b), *_ = np.linalg.lstsq(A, y, rcond=None)
    return a + 1j * b          # y = Re/Im parts: a sin + b cos = |G| sin(ωt + ∠G)


@pytest.mark.parametrize("name", ["Wk", "Wd"])
@pytest.mark.parametrize("fs", [160.0, 1000.0])
def test_fft_filter_equals_analog_for_sinusoids(name, fs):
    for f in [0.5, 1.0, 2.5, 6.3, 16.0, 40.0, 63.0]:
        acc = sine(f, fs=fs, duration=20.0)
        aw = comfort.weight(acc, name)
        t = aw.index.to_numpy()
        mid = (t > 8) & (t < 12)                              # away from both record ends
        G = complex_gain(aw.to_numpy()[mid], t[mid], f)
        W = comfort.weighting(name, f)
        assert abs(G / W - 1) < 2e-4, (name, fs, f, G, W)


@pytest.mark.parametrize("name", ["Wk", "Wd"])
def test_bilinear_filter_error_is_as_documented(name):
    fs = 1000.0
    err = comfort.bilinear_error(name, fs)
    assert err.magnitude_error.abs().max() < 0.015                  # documented 1.4 %
    assert err.phase_error_deg.abs().max() < 1.3                    # documented 1.2°
    assert err[err.index <= 20].magnitude_error.abs().max() < 1.5e-3  # ≤ 0.12 % below 20 Hz
    for f in [1.0, 8.0, 50.0]:
        acc = sine(f, fs=fs, duration=20.0)
        aw = comfort.weight(acc, name, method="bilinear")
        t = aw.index.to_numpy()
        late = t > 10                                               # causal: transient gone
        G = complex_gain(aw.to_numpy()[late], t[late], f)
        W = comfort.weighting(name, f)
        assert abs(abs(G) / abs(W) - 1) < 0.015
        assert abs(np.degrees(np.angle(G / W))) < 1.3
    # and it is a different filter from the exact one (this test would notice a mix-up)
    assert err.magnitude_error.abs().max() > 1e-3


def test_sample_rate_refused_with_clear_message():
    acc = sine(4.0, fs=100.0, duration=5.0)
    with pytest.raises(SamplingError, match=r"100 Hz, too low for Wk.*fs >= 160 Hz.*min_fs"):
        comfort.rms(acc)
    with pytest.raises(SamplingError, match=r"needs fs >= 1000 Hz.*method='fft'"):
        comfort.weight(sine(4.0, fs=500.0, duration=5.0), "Wk", method="bilinear")
    # knowingly overridden: works, and is the analog gain at 4 Hz
    r = comfort.rms(sine(4.0, fs=100.0, duration=40.0), min_fs=100)
    assert abs(r / (abs(comfort.weighting("Wk", 4.0)) / math.sqrt(2)) - 1) < 2e-3
    # Wf only needs 1 Hz
    comfort.weight(sine(0.2, fs=2.0, duration=100.0), "Wf")


def test_uneven_sampling_refused_and_resample_helper():
    rng = np.random.default_rng(0)
    t = np.cumsum(rng.uniform(0.9e-3, 1.1e-3, 5000))
    acc = pd.Series(np.sin(2 * np.pi * 3 * t), index=t, name="az")
    with pytest.raises(SamplingError, match="not evenly sampled.*resample"):
        comfort.rms(acc)
    even = comfort.resample(acc, 1000.0)
    assert comfort.sample_rate(even) == pytest.approx(1000.0, rel=1e-9)
    assert np.max(np.abs(even.to_numpy() - np.sin(2 * np.pi * 3 * even.index))) < 1e-3
    comfort.rms(even)                                              # now accepted
    with pytest.raises(SamplingError, match="increase strictly"):
        comfort.rms(pd.Series([0.0, 1.0, 2.0], index=[0.0, 0.1, 0.1]), weighting=False)


def test_nan_short_record_and_type_errors():
    acc = sine(2.0, duration=3.0)
    acc.iloc[1500] = np.nan
    with pytest.raises(SamplingError, match=r"1 NaN/inf value\(s\), the first at t = 1.5 s"):
        comfort.vdv(acc)
    with pytest.raises(SamplingError, match="shorter than the running r.m.s. integration time"):
        comfort.mtvv(sine(2.0, duration=0.5))
    with pytest.raises(SamplingError, match="at least two"):
        comfort.rms(pd.Series([1.0], index=[0.0]), weighting=False)
    with pytest.raises(TypeError, match="pd.Series"):
        comfort.rms(np.zeros(100))
    with pytest.raises(ValueError, match="'linear' or 'exponential'"):
        comfort.running_rms(sine(2.0), method="box")


def test_gravity_left_in_warns():
    acc = sine(2.0, duration=3.0) + 9.81
    with pytest.warns(UserWarning, match="gravity"):
        comfort.weight(acc)


# ------------------------------------------------------------------- metrics, closed forms
def test_rms_vdv_crest_of_a_sine_unweighted_exact():
    A, f, T = 1.7, 2.0, 10.0                 # whole number of periods; samples hit peaks
    acc = sine(f, A, fs=1000.0, duration=T)
    assert comfort.rms(acc, weighting=False) == pytest.approx(A / math.sqrt(2), rel=1e-12)
    assert comfort.vdv(acc, weighting=False) == pytest.approx(A * (3 * T / 8) ** 0.25,
                                                              rel=1e-12)
    assert comfort.crest_factor(acc, weighting=False) == pytest.approx(math.sqrt(2), rel=1e-12)


@pytest.mark.parametrize("f", [1.0, 4.0, 16.0])
def test_weighted_sine_rms_and_vdv(f):
    """a_w = A/√2 |W(f)| and VDV = A |W| (3T/8)^¼, up to the switch-on transient.

    Over 60 s the transient changes a_w by at most 0.17 % (measured, 1 Hz) and VDV by 0.1 %.
    """
    A, T = 2.0, 60.0
    acc = sine(f, A, fs=1000.0, duration=T)
    W = abs(comfort.weighting("Wk", f))
    assert comfort.rms(acc) == pytest.approx(A / math.sqrt(2) * W, rel=3e-3)
    assert comfort.vdv(acc) == pytest.approx(A * W * (3 * T / 8) ** 0.25, rel=2e-3)
    # weighting=False on the weighted signal gives the same numbers: nothing weighted twice
    aw = comfort.weight(acc)
    assert comfort.rms(aw, weighting=False) == pytest.approx(comfort.rms(acc), rel=1e-12)
    assert comfort.crest_factor(aw, weighting=False) == pytest.approx(
        comfort.crest_factor(acc), rel=1e-12)


def test_running_rms_of_a_burst():
    """Constant burst c for D seconds (zero elsewhere), weighting=False.

    linear: plateau c if D >= τ, else peak c √(D/τ); exponential: c √(1 - e^(-D/τ)) at the
    end of the burst, decaying as e^(-(t-t_end)/(2τ)) afterwards.
    """
    fs, c, tau = 1000.0, 0.8, 1.0
    for D in (2.0, 0.4):
        x = np.zeros(int(6 * fs))
        i0 = int(1 * fs)
        x[i0:i0 + int(D * fs)] = c
        acc = series(x, fs)
        lin = comfort.running_rms(acc, tau, "linear", weighting=False)
        expo = comfort.running_rms(acc, tau, "exponential", weighting=False)
        assert lin.max() == pytest.approx(c * math.sqrt(min(D, tau) / tau), rel=1e-9)
        assert comfort.mtvv(acc, tau, weighting=False) == lin.max()
        # exact for a² held over each step (the stated discretisation)
        assert expo.max() == pytest.approx(c * math.sqrt(1 - math.exp(-D / tau)), rel=1e-9)
        t_end = (i0 + int(D * fs) - 1) / fs
        later = expo.loc[t_end + 1.0]
        assert later == pytest.approx(expo.max() * math.exp(-1.0 / (2 * tau)), rel=1e-3)
    # a sine burst of whole periods longer than τ: linear MTVV = A/√2
    A = 1.3
    t = np.arange(int(5 * fs)) / fs
    x = np.where((t >= 1) & (t < 3), A * np.sin(2 * np.pi * 5 * t), 0.0)
    assert comfort.mtvv(series(x, fs), weighting=False) == pytest.approx(A / math.sqrt(2),
                                                                         rel=1e-6)


def test_total_value_axis_factors():
    vals = {"x": 0.3, "y": 0.4, "z": 1.2}
    assert comfort.total_value(vals) == pytest.approx(math.sqrt(0.09 + 0.16 + 1.44))
    assert comfort.total_value(vals, "health") == pytest.approx(
        math.sqrt(1.96 * (0.09 + 0.16) + 1.44))
    fs, T = 1000.0, 20.0
    df = pd.DataFrame({"ax": sine(2.0, 0.5, fs, T).to_numpy(),
                       "ay": sine(5.0, 0.3, fs, T).to_numpy(),
                       "az": sine(4.0, 1.0, fs, T).to_numpy()},
                      index=sine(1.0, fs=fs, duration=T).index)
    per_axis = comfort.rms(df)
    assert list(per_axis.index) == ["ax", "ay", "az"]
    assert per_axis["ax"] == pytest.approx(comfort.rms(df["ax"], weighting="Wd"), rel=1e-12)
    assert per_axis["az"] == pytest.approx(comfort.rms(df["az"], weighting="Wk"), rel=1e-12)
    assert comfort.total_value(df, "health") == pytest.approx(
        math.sqrt((1.4 * per_axis.ax) ** 2 + (1.4 * per_axis.ay) ** 2 + per_axis.az ** 2))
    with pytest.raises(ValueError, match="purpose"):
        comfort.total_value(vals, "fun")
    with pytest.raises(ValueError, match="axis of 'seat'"):
        comfort.total_value({"seat": 1.0})


def test_default_weighting_by_axis():
    assert comfort.axis_of("ay") == "y" and comfort.axis_of("z_s_ddot") == "z"
    assert comfort.axis_of("Z_ddot") == "z" and comfort.axis_of("x_ddot") == "x"
    assert comfort.axis_of("x1_ddot") is None and comfort.axis_of("zs") is None
    assert comfort.axis_of("Z_u5_ddot") == "z" and comfort.axis_of("a_y") == "y"
    assert comfort.default_weighting("ax") == "Wd"
    assert comfort.default_weighting("body_acc") == "Wk"
    assert comfort.default_weighting(None) == "Wk"
    acc = sine(4.0, duration=20.0, name="ay")
    assert comfort.rms(acc) == comfort.rms(acc, weighting="Wd")
    assert comfort.rms(acc) != pytest.approx(comfort.rms(acc, weighting="Wk"), rel=0.1)
    with pytest.raises(ValueError, match="angular acceleration"):
        comfort.rms(sine(1.0, name="theta_ddot"))


@pytest.mark.parametrize("a, label", [
    (0.2, "not uncomfortable"),
    (0.315, "a little uncomfortable"),
    (0.45, "a little uncomfortable"),
    (0.55, "a little uncomfortable to fairly uncomfortable"),
    (0.63, "fairly uncomfortable"),
    (0.9, "fairly uncomfortable to uncomfortable"),
    (1.1, "uncomfortable"),
    (1.3, "uncomfortable to very uncomfortable"),
    (2.2, "very uncomfortable to extremely uncomfortable"),
    (3.0, "extremely uncomfortable"),
])
def test_comfort_reaction_bands(a, label):
    assert comfort.comfort_reaction(a) == label


def test_comfort_reaction_arrays_and_errors():
    s = comfort.comfort_reaction(pd.Series([0.1, 0.9], index=["a", "b"]))
    assert s.tolist() == ["not uncomfortable", "fairly uncomfortable to uncomfortable"]
    assert comfort.comfort_reaction(np.array([0.1, 3.0])).tolist() == [
        "not uncomfortable", "extremely uncomfortable"]
    for bad in (-0.1, float("nan")):
        with pytest.raises(ValueError, match="non-negative"):
            comfort.comfort_reaction(bad)


def test_jerk_of_a_sine_and_of_a_step():
    A, f = 1.5, 3.0
    acc = sine(f, A, fs=1000.0, duration=4.0)
    t = acc.index.to_numpy()
    exact = A * 2 * np.pi * f * np.cos(2 * np.pi * f * t)
    j = comfort.jerk(acc).to_numpy()
    assert np.max(np.abs(j[1:-1] - exact[1:-1])) < 1e-3 * A * 2 * np.pi * f
    js = comfort.jerk(acc, cutoff=30.0).to_numpy()       # 10× above f: almost no change
    inner = (t > 0.5) & (t < 3.5)
    assert np.max(np.abs(js[inner] - exact[inner])) < 2e-3 * A * 2 * np.pi * f
    # a unit jump of acceleration: raw jerk = 1/(2Δt) grows with fs, smoothed does not
    peaks = {}
    for fs in (1000.0, 2000.0):
        x = series(np.where(np.arange(int(2 * fs)) / fs >= 1.0, 1.0, 0.0), fs)
        assert comfort.jerk(x).max() == pytest.approx(fs / 2)
        peaks[fs] = comfort.jerk(x, cutoff=20.0).max()
    assert peaks[2000.0] == pytest.approx(peaks[1000.0], rel=0.01)
    with pytest.raises(ValueError, match="cutoff must lie between 0 and fs/2"):
        comfort.jerk(acc, cutoff=600.0)


# ------------------------------------------------------------------- bumplib integration
@pytest.fixture(scope="module")
def crossing():
    m = bl.models.quarter_car.build(bl.load_params("quarter_car"))
    road = bl.roads.half_sine(height=0.05, length=1.0, x0=5.0)
    u = bl.roads.wheel_inputs(m, left=road, speed=bl.kmh(20), t_end=6.0, dt=1e-3)
    return bl.simulate(m, u, t_end=6.0, dt=1e-3)


def test_dataframe_from_simulate(crossing):
    r = comfort.rms(crossing)
    assert list(r.index) == ["z_s_ddot", "z_u_ddot"]
    assert r["z_s_ddot"] == pytest.approx(comfort.rms(crossing["z_s_ddot"]), rel=1e-12)
    assert r["z_u_ddot"] > r["z_s_ddot"] > 0
    aw = comfort.weight(crossing)
    assert list(aw.columns) == ["z_s_ddot", "z_u_ddot"] and aw.index.equals(crossing.index)


def test_summary_table(crossing):
    sig = {"body": crossing["z_s_ddot"], "wheel": crossing["z_u_ddot"]}
    tab = comfort.summary(sig)
    assert list(tab.columns) == comfort.SUMMARY_COLUMNS
    assert list(tab.index) == ["body", "wheel"]
    body = crossing["z_s_ddot"]
    a_w = comfort.rms(body)
    assert tab.loc["body", "a_w (m/s²)"] == float(f"{a_w:.4g}")
    assert tab.loc["body", "MTVV (m/s²)"] == float(f"{comfort.mtvv(body):.4g}")
    assert tab.loc["body", "VDV (m/s^1.75)"] == float(f"{comfort.vdv(body):.4g}")
    assert tab.loc["body", "crest factor"] == float(f"{comfort.crest_factor(body):.4g}")
    assert tab.loc["body", "MTVV/a_w"] == float(f"{comfort.mtvv(body) / a_w:.4g}")
    # one bump: MTVV/a_w > 1.5, so the rule judges by the MTVV (ISO 2631-1 §6.3)
    assert comfort.mtvv(body) / a_w > comfort.MTVV_RATIO_LIMIT
    assert tab.loc["body", "method"].startswith("additional")
    assert tab.loc["body", "verdict (m/s²)"] == tab.loc["body", "MTVV (m/s²)"]
    assert tab.loc["body", "comfort"] == comfort.comfort_reaction(comfort.mtvv(body))
    assert tab.loc["body", "record (s)"] == "0-6"
    assert tab.loc["body", "weighting"] == "Wk"
    assert tab.loc["body", "T (s)"] == 6.001              # N/fs: 6001 samples of 1 ms
    raw = comfort.summary(sig, digits=None)
    assert raw.loc["body", "a_w (m/s²)"] == a_w
    assert comfort.summary({"y": sine(2.0, duration=5.0, name="ay")}).loc["y", "weighting"] \
        == "Wd"
    unnamed = sine(2.0, duration=5.0, name=None)
    tab2 = comfort.summary({"ax": unnamed, "roll test": unnamed})
    assert tab2.weighting.tolist() == ["Wd", "Wk"]


def test_recording_like_object_and_low_rate_summary():
    """A bumplib.measured.Recording stands for its .data (ax, ay, az + other columns)."""
    class Rec:                                             # the attribute comfort relies on
        def __init__(self, data):
            self.data = data

    fs = 100.0                                              # a typical phone rate
    idx = sine(1.0, fs=fs, duration=20.0).index
    data = pd.DataFrame({"ax": sine(1.0, 0.2, fs, 20.0).to_numpy(),
                         "ay": sine(2.0, 0.1, fs, 20.0).to_numpy(),
                         "az": sine(4.0, 0.5, fs, 20.0).to_numpy(),
                         "speed": np.full(idx.size, 8.0)}, index=idx)
    with pytest.raises(SamplingError, match="min_fs=100"):
        comfort.summary(Rec(data))
    tab = comfort.summary(Rec(data), min_fs=100)
    assert list(tab.index) == ["ax", "ay", "az"]
    assert tab.weighting.tolist() == ["Wd", "Wd", "Wk"]
    assert tab.loc["az", "a_w (m/s²)"] == pytest.approx(
        0.5 / math.sqrt(2) * abs(comfort.weighting("Wk", 4.0)), rel=3e-3)
    assert comfort.rms(Rec(data), min_fs=100).index.tolist() == ["ax", "ay", "az"]


def test_fft_filter_is_causal_and_matches_analog_impulse_response():
    """A smooth pulse near the record end: the output before it stays zero (no wrap-round
    of the 0.4 Hz high-pass tail) and equals the analog filter's response (scipy lsim)."""
    import scipy.signal as sg
    fs, sigma, t_pulse = 1000.0, 0.02, 1.8
    t = np.arange(int(2.0 * fs)) / fs
    x = np.exp(-0.5 * ((t - t_pulse) / sigma) ** 2)
    aw = comfort.weight(series(x, fs), "Wk").to_numpy()
    peak = np.max(np.abs(aw))
    assert np.max(np.abs(aw[t < t_pulse - 8 * sigma])) < 1e-6 * peak
    num, den = np.array([1.0]), np.array([1.0])
    for b, a in comfort.WEIGHTINGS["Wk"].sections():
        num, den = np.polymul(num, b), np.polymul(den, a)
    _, y, _ = sg.lsim((num, den), x, t)
    assert np.max(np.abs(aw - y)) < 1e-3 * peak


def test_a_record_shorter_than_the_weighting_band_warns():
    """Three samples gave a weighted r.m.s. of 0.0009 m/s² for a 0.3 m/s² signal, silently
    (issue 17): a record shorter than one period of the band's lowest frequency (2 s for
    Wk and Wd, 10 s for Wf) warns; from that length on it does not."""
    import warnings

    three = pd.Series([0.1, -0.2, 0.3], index=[0.0, 0.001, 0.002], name="az")
    with pytest.warns(comfort.ShortRecordWarning, match=r"'az' lasts 0.003 s \(3 samples\), "
                                                        r"shorter than one period of the "
                                                        r"lowest frequency Wk evaluates "
                                                        r"\(0.5 Hz: 2 s\)") as rec:
        comfort.rms(three, min_fs=1000.0)
    assert rec[0].filename == __file__
    with pytest.warns(comfort.ShortRecordWarning, match=r"Wf evaluates \(0.1 Hz: 10 s\)"):
        comfort.vdv(sine(0.3, duration=5.0), weighting="Wf")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        comfort.rms(sine(2.0, duration=2.0))
        comfort.rms(sine(0.3, duration=10.0), weighting="Wf")
        comfort.rms(three, weighting=False)           # unweighted: just the r.m.s.


def test_the_evaluation_rule_uses_a_w_for_steady_vibration_and_mtvv_for_shocks(crossing):
    """ISO 2631-1 §6: a_w alone while crest factor <= 9, MTVV/a_w <= 1.5 and
    VDV/(a_w T^¼) <= 1.75; beyond any of them MTVV decides (and VDV is reported)."""
    steady = sine(4.0, amplitude=1.0, duration=20.0, name="az")
    ev = comfort.evaluate(steady)
    assert ev["method"] == "basic (a_w)" and ev["verdict (m/s²)"] == ev["a_w (m/s²)"]
    assert ev["comfort"] == comfort.comfort_reaction(ev["a_w (m/s²)"])
    shock = comfort.evaluate(crossing["z_s_ddot"])
    assert shock["method"].startswith("additional") \
        and shock["verdict (m/s²)"] == shock["MTVV (m/s²)"]
    assert comfort.basic_method_adequate(9.0, 1.5, 1.75)
    for bad in ((9.01, 1.0, 1.0), (2.0, 1.51, 1.0), (2.0, 1.0, 1.76)):
        assert not comfort.basic_method_adequate(*bad)


def test_the_verdict_of_a_transient_does_not_depend_on_the_quiet_part_of_the_record(crossing):
    """a_w of one bump falls as the record grows; the rule's verdict (MTVV) does not, as long
    as the record covers the event; the record is stated in the table."""
    body = crossing["z_s_ddot"]
    short = comfort.evaluate(body, record=(0.0, 3.0))
    full = comfort.evaluate(body)
    assert short["a_w (m/s²)"] > 1.2 * full["a_w (m/s²)"]
    assert short["verdict (m/s²)"] == pytest.approx(full["verdict (m/s²)"], rel=1e-9)
    assert short["record (s)"] == "0-3" and short["T (s)"] == pytest.approx(3.001)
    with pytest.raises(ValueError, match="record"):
        comfort.evaluate(body, record=(4.0, 2.0))
    with pytest.raises(ValueError, match="holds 0 sample"):
        comfort.evaluate(body, record=(100.0, 101.0))
    tab = comfort.summary({"b": body}, record={"b": (0.0, 3.0)})
    assert tab.loc["b", "record (s)"] == "0-3"


def test_the_package_split_keeps_every_name_and_no_module_is_long():
    """comfort was one 760-line module; it is split by concept, every public name still at
    bumplib.comfort.<name>, no module above 600 lines."""
    import importlib
    from pathlib import Path

    for name in comfort.__all__:
        assert hasattr(comfort, name), name
    for part in ("signals", "filters", "metrics", "evaluation"):
        mod = importlib.import_module(f"bumplib.comfort.{part}")
        assert len(Path(mod.__file__).read_text().splitlines()) <= 600, part
