"""Tests of the Atepor 2020 cubic quarter car: errata, matrices, MMS, hump geometry."""
import math

import numpy as np
import pandas as pd
import pytest
import sympy as sm

import bumplib as bl
from bumplib.lagrange import NotLinearError, load_errata
from bumplib.models import atepor_2020 as atm
from bumplib.papers import atepor_2020 as at
from bumplib.papers import atepor_2020_mms as MMS

PAPER = "atepor_2020"


def test_errata_diff_covers_equations_and_slow_flow(sym, errata_diff):
    # the equations of motion AND the slow flow Eqs. (21)-(24): the errata table covers both
    diff = pd.concat([sym.errata(atm.printed_equations()), MMS.eta_diff()], ignore_index=True)
    pd.testing.assert_frame_equal(errata_diff, diff)
    assert len(diff) == 5 + 49


def test_slow_flow_errata_rows_say_what_is_extra():
    er = load_errata("atepor_2020")
    eta = er[er["equation"].str.contains("eta")]
    assert len(eta) == 49 and set(eta["kind"]) == {"extra-term"} and set(eta["corrected"]) == {"0"}
    # the printed coefficient is recorded, and the explanation names the reason
    printed = MMS.eta_diff().set_index(["equation", "term"])["printed"]
    for row in eta.itertuples():
        assert row.printed == printed[(row.equation, row.term)]
        assert any(k in row.explanation for k in ("no slow flow", "second order in damping",
                                                  "body amplitude", "body-coupling"))


def test_errata_finds_the_forcing_and_damper_defects(sym):
    diff = sym.errata(atm.printed_equations()).set_index(["equation", "term"])
    assert diff.loc[("Eq. (2)", "y"), "derived"] == "-k_2"
    assert diff.loc[("Eq. (2)", "y_dot"), "derived"] == "-c_2"
    assert diff.loc[("Eq. (1)", "x1_dot"), "printed"] == "-c_1"


def test_nonlinear_system_refuses_matrices(sym):
    with pytest.raises(NotLinearError):
        sym.matrices()


def test_linear_part_symmetric_and_definite():
    # the model is nonlinear; its linear part (k1 -> 0) must have proper matrices
    sym = atm.system()
    p = bl.load_params("atepor_2020")
    x1, x2 = sym.coordinates
    (y,) = sym.inputs
    qdd = [q.diff(bl.lagrange.t, 2) for q in sym.coordinates]
    qd = [q.diff(bl.lagrange.t) for q in sym.coordinates]
    eqs = sm.Matrix(sym.equations())
    M, C = eqs.jacobian(qdd), eqs.jacobian(qd)
    K = eqs.jacobian(sym.coordinates).subs({x1: 0, x2: 0})
    vals = {s: p[s.name] for s in sym.parameters}
    for name, A in (("M", M), ("C", C), ("K", K)):
        An = np.array(A.subs(vals), float)
        assert np.allclose(An, An.T), name
    assert np.all(np.linalg.eigvalsh(np.array(M.subs(vals), float)) > 0)
    assert np.all(np.linalg.eigvalsh(np.array(C.subs(vals), float)) >= -1e-9)
    assert np.all(np.linalg.eigvalsh(np.array(K.subs(vals), float)) >= -1e-9)
    # the cubic spring's tangent stiffness 3 k1 (x1 - x2)^2 is >= 0 everywhere
    Kt = eqs.jacobian(sym.coordinates).subs(vals).subs({x1: 0.03, x2: -0.01})
    assert np.all(np.linalg.eigvalsh(np.array(Kt, float)) >= -1e-9)


def test_wheel_equation_by_hand(sym):
    (m_1, m_2, k_1, k_2, c_1, c_2) = sm.symbols("m_1 m_2 k_1 k_2 c_1 c_2")
    x1, x2 = sym.coordinates
    (y,) = sym.inputs
    d = lambda f, n=1: f.diff(bl.lagrange.t, n)  # noqa: E731
    by_hand = (m_2 * d(x2, 2) - k_1 * (x1 - x2) ** 3 - c_1 * (d(x1) - d(x2))
               + k_2 * (x2 - y) + c_2 * (d(x2) - d(y)))
    assert sm.simplify(sym.equation("x2") - by_hand) == 0
    body = m_1 * d(x1, 2) + c_1 * (d(x1) - d(x2)) + k_1 * (x1 - x2) ** 3
    assert sm.simplify(sym.equation("x1") - body) == 0


def test_preloaded_spring_force():
    sym = atm.system(preload=True)
    (k_1, delta) = sm.symbols("k_1 delta_s")
    x1, x2 = sym.coordinates
    # spring force on the body = -(k1 (δ - Δ)^3 - k1 δ^3) measured from the loaded position
    force = -sym.equation("x1").subs({x1.diff(bl.lagrange.t, 2): 0,
                                      x1.diff(bl.lagrange.t): 0, x2.diff(bl.lagrange.t): 0})
    expected = k_1 * (delta - (x1 - x2)) ** 3 - k_1 * delta**3
    assert sm.simplify(force - expected) == 0


def test_eq15_matches_closed_form_radius():
    roots, R = at.eq15_roots()
    H, L = sm.symbols("H L", positive=True)
    assert any(sm.simplify(r - 1) == 0 for r in roots)           # spurious root of squaring
    assert sm.simplify(R - (L**2 / 4 + H**2) / (2 * H)) == 0
    assert math.isclose(bl.roads.arc_radius(0.1, 2.0), 5.05)


def test_eq7_equals_circular_arc_profile():
    for H, L in [(0.1, 2.0), (0.1, 0.6)]:
        x = np.linspace(0, L, 41)
        prof = bl.roads.circular_arc(H, L)
        assert np.allclose(at.eq7_height(x, H, L), prof.height(x), atol=1e-12)
        assert math.isclose(at.eq7_height(L / 2, H, L), H, rel_tol=1e-12)


def test_trapezoid_printed_is_discontinuous_corrected_is_not():
    H, L = 0.1, 2.5
    l1, l2 = 0.2, 2.1
    e = 1e-9
    printed = at.trapezoid_printed(np.array([l1 + l2 - e, l1 + l2 + e, L]), H, L, l1, l2)
    assert abs(printed[1] - printed[0]) > 1.0 and printed[2] == pytest.approx(L)
    x = np.linspace(0, L, 2501)
    corr = at.trapezoid_corrected(x, H, L)
    assert np.max(np.abs(np.diff(corr))) < 1e-3 + 1e-12 and corr[-1] == 0 and corr.max() == H
    prof = at.hump_profile("trapezoidal hump")
    assert np.allclose(prof.height(x), corr, atol=1e-12)


def test_omega_eq6_and_printed_factor():
    om = [at.omega_eq6(20, L) for L in (2.0, 0.6, 2.5)]
    assert om[0] == pytest.approx(math.pi * 20 / 7.2)
    ratio = np.array([24.2, 80.7, 19.4]) / om
    assert np.allclose(ratio, 10 / 3.6, rtol=5e-3)
    with pytest.raises(ValueError):
        at.omega_eq6(0, 2.0)


def test_multiple_scales_slow_flow_is_duffing():
    mms = MMS.multiple_scales()
    m_2, k_1, c_1, c_2 = sm.symbols("m_2 k_1 c_1 c_2")
    wn, sigma, Y = sm.symbols("omega_n sigma Y", positive=True)
    r, s = mms["symbols"]["r"], mms["symbols"]["s"]
    mu, kap = (c_1 + c_2) / (2 * m_2), 3 * k_1 / (8 * m_2 * wn)
    expected_r = -mu * r + (sigma - kap * (r**2 + s**2)) * s - wn * Y / 2
    expected_s = -mu * s - (sigma - kap * (r**2 + s**2)) * r
    assert sm.simplify(mms["slow_flow"]["r"] - expected_r) == 0
    assert sm.simplify(mms["slow_flow"]["s"] - expected_s) == 0
    # at a steady state (r' = s' = 0) the phase drops out: |L(σ) [r, s]|² = (ωn Y/2)²
    a = mms["symbols"]["a"]
    u = sigma - kap * (r**2 + s**2)
    lhs = (mms["slow_flow"]["r"] + wn * Y / 2) ** 2 + mms["slow_flow"]["s"] ** 2
    assert sm.expand(lhs - (mu**2 + u**2) * (r**2 + s**2)) == 0
    frc = sm.expand(mms["frc"] * a**2)
    assert sm.expand(frc - ((mu**2 + (sigma - kap * a**2) ** 2) * a**2 - (wn * Y / 2) ** 2)) == 0


def test_eta_comparison_counts():
    d = MMS.eta_diff()
    counts = d.groupby("equation").size()
    assert counts[["Eq. (21) eta1", "Eq. (22) eta2"]].sum() == 27
    assert counts[["Eq. (23) eta3", "Eq. (24) eta4"]].sum() == 22
    # the wheel-only damping and cubic terms agree with ours (they are not in the diff)
    wheel = d[d["equation"] == "Eq. (23) eta3"]["term"].tolist()
    assert "r" not in wheel and "s**3" not in wheel and "r**2*s" not in wheel


def test_frc_peak_and_jumps():
    p = bl.load_params("atepor_2020").replace(c_1=37.5, c_2=0.0, k_1=2e7)
    Y = 5e-4
    df = MMS.frequency_response_curve(p, Y)
    f = MMS.frc_params(p, Y)
    assert df["a"].max() == pytest.approx(f["wn"] * Y / (2 * f["mu"]), rel=1e-3)
    jumps = MMS.jump_points(p, Y)
    assert len(jumps) == 2 and (~df["stable"]).any()
    # heavily damped corrected set: no fold
    assert MMS.jump_points(bl.load_params("atepor_2020"), 0.05).empty


def test_hump_profile_rejects_unknown():
    with pytest.raises(KeyError):
        at.hump_profile("sinusoidal hump")


def test_thin_knots_keeps_the_road_exact():
    knots = pd.DataFrame({"y": [0, 0, 0, 0.05, 0.1, 0.1, 0.1, 0, 0, 0]},
                         index=pd.Index(np.arange(10) * 0.1, name="t"))
    thin = at.thin_knots(knots)
    tq = np.linspace(0, 0.9, 91)
    assert np.allclose(np.interp(tq, thin.index, thin["y"]), np.interp(tq, knots.index, knots["y"]))
    assert len(thin) < len(knots)


def test_crossing_runs_and_reports_lift_off():
    p = bl.load_params("atepor_2020")
    res = at.crossing(atm.build(p, preload=True), "circular hump", t_end=2.0)
    met = at.crossing_metrics(res, p)
    assert 0.05 < met["x1_peak [m]"] < 0.2 and met["min tyre force [N]"] > 0


def test_body_cartesian_amplitudes_by_hand():
    mms = MMS.multiple_scales()
    m_1, k_1, c_1 = sm.symbols("m_1 k_1 c_1")
    wn = sm.Symbol("omega_n", positive=True)
    r, s = mms["symbols"]["r"], mms["symbols"]["s"]
    a2 = r**2 + s**2
    # m1 x1'' = c1 x2' + k1 x2³ at O(ε), x2 = r cos Ωt − s sin Ωt, body p cos Ωt − q sin Ωt
    p = (c_1 * wn * s - sm.Rational(3, 4) * k_1 * a2 * r) / (m_1 * wn**2)
    q = -(c_1 * wn * r + sm.Rational(3, 4) * k_1 * a2 * s) / (m_1 * wn**2)
    assert sm.simplify(mms["body_pq"]["p"] - p) == 0
    assert sm.simplify(mms["body_pq"]["q"] - q) == 0


def test_slow_flow_jacobian_and_stability():
    mms = MMS.multiple_scales()
    r, s = mms["symbols"]["r"], mms["symbols"]["s"]
    m_2, k_1, c_1, c_2 = sm.symbols("m_2 k_1 c_1 c_2")
    wn, sigma, Y = sm.symbols("omega_n sigma Y", positive=True)
    J = sm.Matrix([mms["slow_flow"]["r"], mms["slow_flow"]["s"]]).jacobian([r, s])
    mu, kap = (c_1 + c_2) / (2 * m_2), 3 * k_1 / (8 * m_2 * wn)
    u = sigma - kap * (r**2 + s**2)
    assert sm.expand(J.trace() + 2 * mu) == 0
    assert sm.expand(J.det() - (mu**2 + u * (u - 2 * kap * (r**2 + s**2)))) == 0
    # numerically: the middle branch of the illustration curve is unstable, the others stable
    p = bl.load_params("atepor_2020").replace(c_1=37.5, c_2=0.0, k_1=2e7)
    df = MMS.frequency_response_curve(p, 5e-4)
    f = MMS.frc_params(p, 5e-4)
    det = f["mu"] ** 2 + (df["sigma"] - f["kappa"] * df["a"] ** 2) * \
        (df["sigma"] - 3 * f["kappa"] * df["a"] ** 2)
    assert ((det > 0) == df["stable"]).all() and 0 < (~df["stable"]).sum() < len(df) / 2


def test_tab3_is_not_a_solution_of_the_printed_eta():
    for params in (at.printed_params(), bl.load_params("atepor_2020")):
        res = MMS.tab3_residuals(params)
        assert (res["eta at Tab. 3"].abs() > 0.4 * res["largest single term"]).all()
    # and the residual is a real evaluation: at p = q = r = s = 0 every η is zero
    eta = MMS.printed_eta()
    z = dict.fromkeys(sm.symbols("p q r s", real=True), 0)
    assert all(e.subs(z) == 0 for e in eta.values())


def test_sweep_reports_unsettled_steps():
    p = bl.load_params("atepor_2020").replace(c_1=37.5, c_2=0.0, k_1=2e7)
    m = atm.build(p)
    # started from rest, 3 periods is far from settled (decay time 1/μ ≈ 1.9 s ≈ 18 periods)
    short = MMS.harmonic_sweep(m, 5e-4, [58.0], settle_periods=3, measure_periods=3)
    assert abs(short["x2_drift"].iloc[0]) > 0.05 * short["x2_amp"].iloc[0]


def test_numeric_curve_satisfies_the_derived_frc_and_body_amplitude():
    # frequency_response_curve evaluates closed forms; they must satisfy the SymPy results
    mms = MMS.multiple_scales()
    p = bl.load_params("atepor_2020").replace(c_1=37.5, c_2=0.0, k_1=2e7)
    Y = 5e-4
    names = ("m_1", "m_2", "k_1", "c_1", "c_2")
    wn, sigma, Ys = sm.symbols("omega_n sigma Y", positive=True)
    a = mms["symbols"]["a"]
    vals = {sm.Symbol(n): p[n] for n in names}
    vals.update({wn: math.sqrt(p["k_2"] / p["m_2"]), Ys: Y})
    frc = sm.lambdify((a, sigma), mms["frc"].subs(vals), "numpy")
    body = sm.lambdify(a, mms["body"].subs(vals), "numpy")
    df = MMS.frequency_response_curve(p, Y)
    scale = (vals[wn] * Y / (2 * df["a"])) ** 2                  # size of the terms
    assert np.all(np.abs(frc(df["a"].to_numpy(), df["sigma"].to_numpy())) < 1e-9 * scale)
    assert np.allclose(body(df["a"].to_numpy()), df["body"].to_numpy(), rtol=1e-12)
