"""Singh & Singh 2023 7-DoF full car: errata table, matrices, hand derivation, helpers."""
import math

import numpy as np
import pandas as pd
import pytest
import sympy as sm

import bumplib as bl
from bumplib.constants import STANDARD_GRAVITY
from bumplib.lagrange import load_errata, t
from bumplib.models import singh_2023 as SM
from bumplib.papers import singh_2023 as S
from bumplib.papers import singh_2023_claims as SC

PAPER = "singh_2023"


def test_errata_kinds_match_coefficients(sym):
    """A 'missing-term' row has printed 0, an 'extra-term' row has corrected 0."""
    er = load_errata("singh_2023")
    named = er[er["term"] != ""]
    assert (named.loc[named["kind"] == "extra-term", "corrected"] == "0").all()
    missing = named[named["kind"] == "missing-term"]
    # own-coordinate rows may be 'missing-term' with a non-zero printed part (tyre missing)
    tyre_only = missing["printed"] != "0"
    assert all(sm.simplify(sm.sympify(c) - sm.sympify(p)) in (sm.Symbol("k_t"), sm.Symbol("c_t"))
               for p, c in zip(missing.loc[tyre_only, "printed"],
                               missing.loc[tyre_only, "corrected"]))


def test_matrices_symmetric_and_definite(model):
    for name in ("M", "C", "K"):
        A = getattr(model, name)
        assert np.allclose(A, A.T), f"{name} is not symmetric"
    assert np.all(np.linalg.eigvalsh(model.M) > 0)
    assert np.all(np.linalg.eigvalsh(model.K) > -1e-9 * np.abs(model.K).max())
    assert np.all(np.linalg.eigvalsh(model.C) > -1e-9 * np.abs(model.C).max())
    # with tyres the car is held: K positive definite, all seven frequencies > 0
    assert np.all(np.linalg.eigvalsh(model.K) > 0)


def test_front_left_wheel_by_hand(sym):
    """Newton for the FL wheel:
    m_uf z̈ = −k_f(z_fl − z_c) − c_f(ż_fl − ż_c) − k_t(z_fl − r) − c_t(ż_fl − ṙ)."""
    p = sym.symbols
    z, th, ph, zfl, *_ = sym.coordinates
    r = sym.inputs[0]
    zc = z - p["a"] * th + p["tw_f"] / 2 * ph
    d = lambda f: f.diff(t)  # noqa: E731
    expected = (p["m_uf"] * zfl.diff(t, 2) + p["k_f"] * (zfl - zc) + p["c_f"] * (d(zfl) - d(zc))
                + p["k_t"] * (zfl - r) + p["c_t"] * (d(zfl) - d(r)))
    assert sm.simplify(sym.equation("z_fl") - sm.expand(expected)) == 0


def test_bounce_and_pitch_by_hand(sym):
    """Body bounce and pitch: sums of the four suspension forces and their moments."""
    p = sym.symbols
    z, th, ph, *wh = sym.coordinates
    zc = SM.corner_heights(z, th, ph)
    d = lambda f: f.diff(t)  # noqa: E731
    F = {w: p["k_" + w[0]] * (zc[w] - q) + p["c_" + w[0]] * (d(zc[w]) - d(q))
         for w, q in zip(SM.WHEELS, wh)}
    bounce = p["m_s"] * z.diff(t, 2) + sum(F.values())
    # nose-down pitch: a force F pushing the body down at x (forward of G) pitches it nose-down
    arm = {"fl": p["a"], "fr": p["a"], "rl": -p["b"], "rr": -p["b"]}
    pitch = p["I_p"] * th.diff(t, 2) - sum(arm[w] * F[w] for w in SM.WHEELS)
    assert sm.simplify(sym.equation("z") - sm.expand(bounce)) == 0
    assert sm.simplify(sym.equation("theta") - sm.expand(pitch)) == 0


def test_static_equilibrium_carries_the_weight(model, params):
    """Tyre preloads add up to the total weight and split by the lever rule."""
    st = {w: model.outputs[f"tyre_force_{w}"].static for w in SM.WHEELS}
    total = params["m_s"] + 2 * params["m_uf"] + 2 * params["m_ur"]
    assert math.isclose(sum(st.values()), total * STANDARD_GRAVITY, rel_tol=1e-9)
    front_body = params["m_s"] * params["b"] / (params["a"] + params["b"]) / 2
    assert math.isclose(st["fl"], (front_body + params["m_uf"]) * STANDARD_GRAVITY, rel_tol=1e-9)


def test_published_transcription():
    main = S.published_main()
    assert len(main) == 30
    assert set(main.index.get_level_values("height")) == set(S.HEIGHTS)
    tab = S.published_tables()
    assert len(tab) == 30 + 23  # 23 further amplitude/time pairs in Tables 5 and 6


def test_flag_rows_finds_the_contradictions():
    f = SC.flag_rows()
    rules = set(f["rule"])
    assert {"table vs text", "negative time", "implausibly large", "time out of order",
            "two die-out times"} <= rules
    # the second die-out times of Sec. 5.4-5.5 are the times of their cases' last listed rows
    tab = S.published_tables()
    for _, d in S.published_text_dieout().iterrows():
        case = tab[(tab["height"] == d["height"]) & (tab["speed_kmh"] == d["speed_kmh"])]
        assert d["time"] in set(case["time"]) and d["time"] > case["time"].iloc[0]
    assert any("0.42" in d for d in f["detail"])
    assert any("-0.55" in d for d in f["detail"])


def test_settling_time_definitions():
    tt = np.linspace(0, 10, 10001)
    z = 0.1 * np.exp(-tt) * np.cos(2 * np.pi * tt)
    # envelope 0.1 e^{-t} falls below 2 % of 0.1 at t = ln 50 = 3.91 s; the last excursion
    # above the band is a cosine crest before that
    d2 = S.settling_time(tt, z, 0.02)
    assert 3.0 < d2 <= math.log(50) + 1e-3
    assert S.settling_time(tt, z, 0.05) < d2
    assert S.settling_time(tt, z, 0.0005, relative=False) > d2
    assert math.isnan(S.settling_time(tt, np.cos(tt), 0.02))


def test_lobes_and_secondary_extrema():
    tt = np.linspace(0, 4, 4001)
    z = np.sin(2 * np.pi * tt) * np.exp(-tt)
    lb = S.lobes(tt, z, after=0.0)
    assert np.allclose(np.sign(lb["z"].to_numpy()), [1, -1, 1, -1, 1, -1, 1, -1][:len(lb)])
    res = pd.DataFrame({"t_bump": tt, "z": z})
    sec = S.secondary_extrema(res)
    assert sec.index[0] == 1 and sec["z"].iloc[0] < 0


def test_bump_response_is_linear_in_height(model):
    """The basis of the cheap hypothesis fits: response ∝ bump height."""
    r1 = S.run_case(model, 0.05, 50, "haversine", 10.0, dt=2e-3, settle=2.0)
    r2 = S.run_case(model, 0.10, 50, "haversine", 10.0, dt=2e-3, settle=2.0)
    assert np.allclose(2 * r1["z"].to_numpy(), r2["z"].to_numpy(), atol=1e-12)


def test_bump_shapes_and_errors(model):
    assert math.isclose(float(S.bump("arc", 0.1).height(np.array([S.IRC99_CHORD / 2]))[0]), 0.1)
    assert S.final_height("step", 0.1) == 0.1 and S.final_height("arc", 0.1) == 0.0
    with pytest.raises(ValueError, match="needs a length"):
        S.bump("haversine", 0.1)
    with pytest.raises(ValueError, match="unknown bump shape"):
        S.bump("pothole", 0.1)


def test_step_settles_to_the_step_height(model):
    res = S.run_case(model, 0.05, 50, "step", dt=2e-3, settle=6.0)
    assert abs(res["z"].iloc[-1] - 0.05) < 1e-4
    m = S.case_metrics(res, "step", 0.05)
    assert m["peak"] > 0.05 and np.isfinite(m["die_2pct"])


def test_linear_floor_is_a_lower_bound():
    ratios, floor = S.linear_floor()
    # no other per-speed ratio does better than the least-squares one
    for bump_ in (0.98, 1.0, 1.02):
        assert S.misfit(ratios * bump_) >= floor - 1e-12
    assert 0.05 < floor < 0.2


def test_run_cases_sweep_equals_loop(model):
    kw = dict(heights=(0.05,), speeds_kmh=(25, 125), shape="arc", dt=2e-3, settle=3.0)
    a = S.summarise(S.run_cases(model, engine="sweep", **kw))
    ls = S.run_cases(model, engine="loop", **kw)
    b = S.summarise(ls)
    # both sample the smooth hump on the grid; wheel_inputs adds its end points as knots: O(dt²)
    assert np.allclose(a["peak"], b["peak"], rtol=1e-4)
    assert np.allclose(a[["t_peak", "die_2pct", "die_5pct"]], b[["t_peak", "die_2pct", "die_5pct"]],
                       atol=2 * 2e-3)
    sw = S.run_cases(model, engine="sweep", **kw)
    assert set(sw.attrs["wheel_lift"]) == set(ls.attrs["wheel_lift"])


def test_peak_ratios_match_single_runs(model):
    pr = S.peak_ratios(model, "haversine", 15.0, speeds_kmh=(50,), dt=2e-3, settle=3.0)
    res = S.run_case(model, 0.1, 50, "haversine", 15.0, dt=2e-3, settle=3.0)
    m = S.case_metrics(res, "haversine", 0.1)
    assert math.isclose(pr.loc[50, "ratio"], m["peak"] / 0.1, rel_tol=1e-6)
    assert math.isclose(pr.loc[50, "t_peak"], m["t_peak"], abs_tol=1e-9)


def test_errata_groups_are_consistent():
    """Every row gets a group; each wheel equation lacks exactly the six body coefficients."""
    er = load_errata("singh_2023")
    groups = er.apply(SC.errata_group, axis=1)
    assert set(groups) <= set(SC.ERRATA_GROUPS)
    body = er[groups == SC.ERRATA_GROUPS[0]]
    assert (body.groupby("equation").size() == 6).all() and body["equation"].nunique() == 7
    assert (body["printed"] == "0").all()
    w2w = er[groups == SC.ERRATA_GROUPS[3]]
    assert (w2w["kind"] == "extra-term").all()
    summary = SC.errata_summary(er)
    assert summary["rows"].sum() == len(er)
    # explanations are specific: no two rows of Eqs (13)-(14) share one
    eq1314 = er[er["equation"].isin(["Eq. (13)", "Eq. (14)"]) & (er["term"] != "")]
    assert eq1314["explanation"].is_unique


def test_claim_first_rows_statuses():
    """60 rows; values the paper contradicts are not-reproducible, the rest computed."""
    pub = S.published_main()
    base = pd.DataFrame({"peak": pub.index.get_level_values("height").to_numpy(float),
                         "die_2pct": pub["time"].to_numpy(float)}, index=pub.index)
    # one 'plausible input' equal to the published values, every die-out definition alike
    same = base.assign(die_5pct=base["die_2pct"], die_05mm=base["die_2pct"], lifts=False)
    led = bl.Ledger("singh_2023")
    ids = SC.claim_first_rows(led, base, 0.10, "test", lift={(0.025, 50)}, variants=[same])
    fr = led.frame().set_index("id")
    assert len(ids) == 60 and set(ids) == set(fr.index)
    # Tab. 7 125 km/h peak: text says 0.42 m -> contradiction; 0.100 m / 25 km/h die-out: two times
    assert fr.loc["tab7_h150_v125_peak", "status"] == "not-reproducible"
    assert fr.loc["tab5_h100_v25_dieout", "status"] == "not-reproducible"
    # an unflagged die-out row equal to the published value over the whole range is reproduced
    assert fr.loc["tab2_h025_v25_dieout", "status"] == "reproduced"
    # a case with lift-off is outside the linear model's domain
    assert fr.loc["tab2_h025_v50_peak", "status"] == "not-reproducible"
    assert fr.loc["tab2_h025_v50_peak", "outside_domain"].startswith("a wheel lifts off")
    # 4 peaks and 6 die-out times the paper contradicts, both rows of the case with lift-off
    assert (fr["status"] == "not-reproducible").sum() == 4 + 6 + 2
    # a range that reaches outside the tolerance makes the row not reproducible
    wide = same.assign(peak=same["peak"] * 1.5)
    led2 = bl.Ledger("singh_2023")
    SC.claim_first_rows(led2, base, 0.10, "test", variants=[same, wide])
    assert led2.frame().set_index("id").loc["tab2_h025_v25_peak", "status"] == "not-reproducible"


def test_scaled_cases_match_a_direct_run(model):
    """One run at 0.1 m scaled to another height gives that height's metrics (the model is
    linear), and the lift-off flag follows the scaled tyre force."""
    metrics, lobes = S.scaled_cases(model, "haversine", 3.7, heights=(0.05,), speeds_kmh=(50,),
                                    dt=2e-3)
    direct = S.case_metrics(S.run_case(model, 0.05, 50, "haversine", 3.7, dt=2e-3), "haversine",
                            0.05)
    for k in ("peak", "t_peak", "die_2pct", "die_5pct", "die_05mm"):
        assert metrics.loc[(0.05, 50), k] == pytest.approx(direct[k], rel=1e-9, abs=1e-9), k
    assert isinstance(metrics.loc[(0.05, 50), "lifts"], (bool, np.bool_))
    assert (0.05, 50) in lobes
