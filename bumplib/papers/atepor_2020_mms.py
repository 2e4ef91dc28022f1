"""Atepor 2020: the method of multiple scales of Sec. IV and what notebook 04 builds on it.

The first-order multiple-scales analysis of the corrected equations (derived from the
declaration :mod:`bumplib.models.atepor_2020`), the printed slow flow η1…η4 of Eqs (21)-(24)
and its term-by-term diff, Tab. 3 (``data/published/atepor_2020/tab3_amplitudes.csv``), the
frequency-response curves with their stability and jumps, stepped-sine sweeps of the full
model (hysteresis), and the figures and tables of Figs 4-6.
"""
from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pandas as pd
import sympy as sm

from .. import published
from ..lagrange import compare_coefficients, t
from ..models.atepor_2020 import PAPER, system
from ..numeric import NonlinearModel
from .atepor_2020 import HUMPS, WINDOW


# --------------------------------------------------------------------------------------------
# method of multiple scales, Sec. IV
# method of multiple scales, Sec. IV
def _mms_symbols():
    p = system().symbols
    m_1, m_2, k_1, k_2, c_1, c_2 = (p[n] for n in ("m_1", "m_2", "k_1", "k_2", "c_1", "c_2"))
    wn, sigma, Y, eps = sm.symbols("omega_n sigma Y epsilon", positive=True)
    return m_1, m_2, k_1, k_2, c_1, c_2, wn, sigma, Y, eps


@lru_cache(maxsize=None)
def multiple_scales() -> dict:
    """First-order multiple-scales analysis of the corrected system near Ω ≈ ωn = √(k2/m2).

    Ordering (stated, as in any first-order MMS): c1, c2, k1 and the road amplitude Y are
    O(ε); Ω = ωn + εσ.  The body has no linear spring, so its O(1) equation D0² x10 = 0 has
    only the constant solution (taken 0): x1 = ε x11, x2 = x20 + ε x21.  The expansion is
    substituted into the equations *derived* by :func:`system` (d/dt = D0 + εD1).

    Returns a dict of SymPy objects:

    ``orders``   the O(1) and O(ε) equations of x1 and x2 (E = e^{iωn T0} kept as a symbol)
    ``secular``  the solvability condition (coefficient of E in the O(ε) wheel equation)
    ``slow_flow`` {r', s'} with A = (r + i s) e^{iσT1}/2, i.e. x2 = r cos Ωt − s sin Ωt
    ``body``     the body's O(ε) response amplitude at Ω as a function of the wheel amplitude a
    ``body_pq``  the body's Cartesian amplitudes p, q (x1 ≈ p cos Ωt − q sin Ωt) in r, s
    ``frc``      the frequency-response relation F(a, σ) = 0 (steady state r' = s' = 0, phase
                 eliminated; derived from ``slow_flow`` and asserted equal to
                 (σ − κa²)² + μ² − (ωnY/2a)²)
    ``jacobian`` the slow-flow Jacobian in r, s (``matrix``, derived) and its ``trace`` = −2μ
                 and ``det`` = μ² + (σ − κa²)(σ − 3κa²) (closed forms asserted equal to it)
    """
    m_1, m_2, k_1, k_2, c_1, c_2, wn, sigma, Y, eps = _mms_symbols()
    T1 = sm.Symbol("T_1", real=True)
    E = sm.Symbol("E")          # e^{i ωn T0}
    A, Ab = sm.Function("A")(T1), sm.Function("Abar")(T1)
    X11 = sm.Function("X11")    # unknown O(ε) body response (only its operator matters)

    def D0(f):
        return sm.expand(sm.I * wn * E * sm.diff(f, E))

    def D1(f):
        return sm.diff(f, T1)

    x20 = A * E + Ab / E
    x11 = X11(E, T1)
    road = Y * (E * sm.exp(sm.I * sigma * T1) - sm.exp(-sm.I * sigma * T1) / E) / (2 * sm.I)
    sys_ = system()
    x1, x2 = sys_.coordinates
    (y,) = sys_.inputs
    val = {x1: eps * x11, x2: x20, y: eps * road}
    subs = []
    for f, v in val.items():
        subs += [(f.diff(t, 2), D0(D0(v)) + 2 * eps * D0(D1(v))),
                 (f.diff(t), D0(v) + eps * D1(v)), (f, v)]
    scale = {c_1: eps * c_1, c_2: eps * c_2, k_1: eps * k_1}
    orders, secular = {}, None
    for q, e in zip(("x1", "x2"), sys_.equations()):
        e = e.subs(subs).subs(scale, simultaneous=True).subs(k_2, m_2 * wn**2)
        e = sm.expand(e)
        o0, o1 = e.coeff(eps, 0), e.coeff(eps, 1)
        orders[q] = (sm.simplify(o0), o1)
    # O(1): the wheel equation must vanish identically (ωn² = k2/m2)
    assert orders["x2"][0] == 0 and orders["x1"][0] == 0
    secular = sm.expand(orders["x2"][1]).coeff(E, 1)
    # Cartesian amplitudes: A = (r + i s) e^{iσT1}/2
    r, s, rd, sd = sm.symbols("r s r_d s_d", real=True)
    ph = sm.exp(sm.I * sigma * T1)
    Aexpr = (r + sm.I * s) / 2 * ph
    Adot = ((rd + sm.I * sd) / 2 + sm.I * sigma * (r + sm.I * s) / 2) * ph
    Abexpr = (r - sm.I * s) / 2 / ph
    sec = secular.subs({A.diff(T1): Adot, Ab.diff(T1): sm.conjugate(Adot)})
    sec = sm.expand(sec.subs({A: Aexpr, Ab: Abexpr}) / ph)
    re = sm.expand(sec.subs(sm.I, 0))
    im = sm.expand((sec - re) / sm.I)
    sol = sm.solve([re, im], [rd, sd], dict=True)[0]
    slow = {"r": sm.expand(sol[rd]), "s": sm.expand(sol[sd])}
    # body at O(ε): m1 D0² x11 = c1 D0 x20 + k1 x20³, read off the derived O(ε) x1 equation
    a = sm.Symbol("a", positive=True)
    body_forcing = sm.expand(m_1 * D0(D0(x11)) - orders["x1"][1])
    assert sm.expand(body_forcing - (c_1 * D0(x20) + k_1 * x20**3)) == 0
    body_rhs = body_forcing.coeff(E, 1)                     # the part at e^{i ωn T0}
    X11_1 = body_rhs / (-m_1 * wn**2)                      # D0² -> −ωn²
    phi = sm.Symbol("phi", real=True)
    X11_a = X11_1.subs({A: a / 2 * sm.exp(sm.I * phi), Ab: a / 2 * sm.exp(-sm.I * phi)})
    body_amp = sm.simplify(2 * sm.Abs(sm.expand(X11_a * sm.exp(-sm.I * phi))))
    # body Cartesian amplitudes: x1 ≈ p cos Ωt − q sin Ωt, p + i q = 2 X11_1 e^{−iσT1}
    pq = sm.expand(2 * X11_1.subs({A: Aexpr, Ab: Abexpr}) / ph)
    p_body = sm.expand(pq.subs(sm.I, 0))
    body_pq = {"p": p_body, "q": sm.expand((pq - p_body) / sm.I)}
    # steady state r' = s' = 0: the forcing (−ωnY/2, only in r') balances the rest, so
    # (r' − forcing)² + s'² = forcing²; it depends on r, s only through a² = r² + s²
    forcing = sm.expand(slow["r"] - slow["r"].subs(Y, 0))
    steady = sm.expand((slow["r"] - forcing) ** 2 + slow["s"] ** 2 - forcing**2)
    mu = (c_1 + c_2) / (2 * m_2)
    kappa = 3 * k_1 / (8 * m_2 * wn)
    u = sigma - kappa * (r**2 + s**2)
    assert sm.expand(steady - ((mu**2 + u**2) * (r**2 + s**2) - (wn * Y / 2) ** 2)) == 0
    nu = kappa * a**2
    frc = sm.expand((sigma - nu) ** 2 + mu**2 - (wn * Y / (2 * a)) ** 2)   # steady / a²
    # stability: Jacobian of the slow flow in r, s (derived), in closed form in a²
    J = sm.Matrix([slow["r"], slow["s"]]).jacobian([r, s])
    trace, det = sm.expand(J.trace()), sm.expand(J.det())
    assert sm.expand(trace + 2 * mu) == 0
    assert sm.expand(det - (mu**2 + u * (u - 2 * kappa * (r**2 + s**2)))) == 0
    jac = {"trace": -2 * mu, "det": mu**2 + (sigma - nu) * (sigma - 3 * nu), "matrix": J}
    return {"orders": orders, "secular": secular, "slow_flow": slow, "body": body_amp,
            "body_pq": body_pq, "frc": frc, "jacobian": jac,
            "symbols": dict(r=r, s=s, a=a, T1=T1, E=E, mu=mu, nu=nu, kappa=kappa)}


def printed_eta() -> dict:
    """Eqs. (21)-(24) as printed, in symbols c1h = ĉ1 = c1/m1, c2h = ĉ2 = c2/m2,
    c3h = ĉ3 = c1/m2, w1 = ω1 = k1/m1, w2 = ω2 = k1/m2, omega_n, and p, q, r, s.

    Transcribed term by term from the OCR; every coefficient is legible.
    """
    c1h, c2h, c3h, w1, w2 = sm.symbols("c1h c2h c3h w1 w2")
    wn = sm.Symbol("omega_n", positive=True)
    p, q, r, s = sm.symbols("p q r s", real=True)
    a1, b1 = 3 * w1 / (2 * wn**2), 3 * w1 / wn**2
    a2, b2 = 3 * w2 / (2 * wn**2), 3 * w2 / wn**2
    d = 2 * wn
    e8, e4 = 8 * wn**2, 4 * wn**2
    eta1 = (-c1h / d * p - c1h / d * r + c1h**2 / e8 * q + c1h**2 / e8 * s - c1h * c2h / e8 * s
            + c1h * c3h / e8 * q - c1h * c3h / e8 * s
            + a1 * p**2 * q + a1 * q**3 + b1 * p**2 * s + b1 * q**2 * s - b1 * p * q * r
            + a1 * p**2 * s - b1 * q**2 * s + b1 * q * r**2 + b1 * q * s**2 + b1 * p * r * s
            - a1 * q * r**2 + a1 * q * s**2 + a1 * r**2 * s + a1 * s**3)
    eta2 = (-c1h / d * q - c1h / d * s - c1h**2 / e8 * p - c1h**2 / e8 * r + c1h * c2h / e8 * r
            - c1h * c3h / e8 * p + c1h * c3h / e8 * r
            - a1 * p**3 - a1 * p * q**2 - b1 * p**2 * r - b1 * q**2 * r + a1 * p**2 * r
            - a1 * q**2 * r + b1 * p * q * s - b1 * p * r**2 - b1 * p * s**2 - a1 * p * r**2
            + a1 * p * s**2 - b1 * q * r * s - a1 * r**3 - a1 * r * s**2)
    eta3 = (-c2h / d * r + c3h / d * p - c3h / d * r - c2h**2 / e8 * s + c2h * c3h / e8 * q
            - c2h * c3h / e4 * s - c1h * c3h / e8 * q + c1h * c3h / e8 * s
            + c3h**2 / e8 * q - c3h**2 / e8 * s - a2 * p**2 * q - a2 * q**3 + b2 * p**2 * s
            + b2 * q**2 * s + b2 * p * q * r + a2 * p**2 * s - a2 * q**2 * s - b2 * q * r**2
            - b2 * q * s**2 - b2 * p * r * s + a2 * q * r**2 - a2 * q * s**2 - a2 * r**2 * s
            - a2 * s**3)
    eta4 = (-c2h / d * s + c3h / d * q - c3h / d * s + c2h**2 / e8 * r - c2h * c3h / e8 * p
            + c2h * c3h / e4 * r + c1h * c3h / e8 * p - c1h * c3h / e8 * r
            - c3h**2 / e8 * p + c3h**2 / e8 * r + a2 * p**3 + a2 * p * q**2 - b2 * p**2 * r
            - b2 * q**2 * r - a2 * p**2 * r + a2 * q**2 * r + b2 * p * q * s + b2 * p * r**2
            + b2 * p * s**2 + a2 * p * r**2 - a2 * p * s**2 + b2 * q * r * s + a2 * r**3
            + a2 * r * s**2)
    return {"Eq. (21) eta1": eta1, "Eq. (22) eta2": eta2, "Eq. (23) eta3": eta3,
            "Eq. (24) eta4": eta4}


def derived_eta() -> dict:
    """Our first-order slow flow in the paper's normalisation, for a term-by-term diff.

    The paper's cubic coefficients 3ω/(2ωn²) and damping −ĉ/(2ωn) correspond to slow time
    τ = ωn t and a complex amplitude A = r + i s (twice ours); the detuning and forcing terms,
    which the paper keeps in Eq. (19), are dropped.  Body equations (η1, η2): at first
    order the body is not resonant (no linear spring), so it has no slow flow (zero).
    """
    m_1, m_2, k_1, k_2, c_1, c_2, wn, sigma, Y, eps = _mms_symbols()
    mms = multiple_scales()
    r, s = mms["symbols"]["r"], mms["symbols"]["s"]
    c1h, c2h, c3h, w1, w2 = sm.symbols("c1h c2h c3h w1 w2")
    R, S = sm.symbols("r s", real=True)
    out = {}
    for key, label in (("r", "Eq. (23) eta3"), ("s", "Eq. (24) eta4")):
        e = mms["slow_flow"][key].subs({sigma: 0, Y: 0})
        e = e.subs({r: 2 * R, s: 2 * S}) / 2 / wn          # A = r + i s, τ = ωn t
        e = e.subs({c_2: c2h * m_2, c_1: c3h * m_2, k_1: w2 * m_2})
        out[label] = sm.expand(e)
    out["Eq. (21) eta1"] = sm.S.Zero
    out["Eq. (22) eta2"] = sm.S.Zero
    return {k: out[k] for k in sorted(out)}


def eta_diff() -> pd.DataFrame:
    """Term-by-term difference printed η1…η4 vs :func:`derived_eta` (columns as errata)."""
    p, q, r, s = sm.symbols("p q r s", real=True)
    printed, ours = printed_eta(), derived_eta()
    rows = []
    for label in printed:
        diff = compare_coefficients(printed[label], ours[label], [p, q, r, s])
        for term, (cp, cd) in diff.items():
            rows.append({"equation": label, "term": term, "printed": str(cp),
                         "derived": str(cd)})
    return pd.DataFrame(rows, columns=["equation", "term", "printed", "derived"])


def published_tab3() -> dict:
    """Tab. 3 "Amplitude Values" as printed, ``{"p": …, "q": …, "r": …, "s": …}`` (m)."""
    tab = published.read(PAPER.id, "tab3_amplitudes")
    return dict(zip(tab["amplitude"], tab["value"]))


#: Tab. 3 "Amplitude Values" as printed (m)
TAB3 = published_tab3()


def tab3_residuals(params) -> pd.DataFrame:
    """The printed η1…η4 (Eqs. (21)-(24)) evaluated at Tab. 3's p, q, r, s for a parameter set.

    Sec. IV says p, q, r, s solve Eqs. (21)-(24); if they did, each η would vanish.  Returns,
    per equation, the value of η and the largest single term (both in m: ĉ/ωn is
    dimensionless and ω1/ωn² is 1/m²), so the residual can be judged against the terms.
    """
    c1h, c2h, c3h, w1, w2 = sm.symbols("c1h c2h c3h w1 w2")
    wn = sm.Symbol("omega_n", positive=True)
    p, q, r, s = sm.symbols("p q r s", real=True)
    vals = {c1h: params["c_1"] / params["m_1"], c2h: params["c_2"] / params["m_2"],
            c3h: params["c_1"] / params["m_2"], w1: params["k_1"] / params["m_1"],
            w2: params["k_1"] / params["m_2"], wn: math.sqrt(params["k_2"] / params["m_2"])}
    amp = {p: TAB3["p"], q: TAB3["q"], r: TAB3["r"], s: TAB3["s"]}
    rows = []
    for label, eta in printed_eta().items():
        terms = [float(t.subs(amp)) for t in sm.Add.make_args(sm.expand(eta.subs(vals)))]
        rows.append({"equation": label, "eta at Tab. 3": sum(terms),
                     "largest single term": max(abs(v) for v in terms)})
    return pd.DataFrame(rows).set_index("equation")


# --------------------------------------------------------------------------------------------
# frequency-response curves from the first-order slow flow
# frequency-response curves from the first-order slow flow
def frc_params(params, Y: float) -> dict:
    """ωn (rad/s), μ = (c1+c2)/(2 m2) (1/s), κ = 3 k1/(8 m2 ωn) (1/(m² s)), F = ωn² Y."""
    wn = math.sqrt(params["k_2"] / params["m_2"])
    return {"wn": wn, "mu": (params["c_1"] + params["c_2"]) / (2 * params["m_2"]),
            "kappa": 3 * params["k_1"] / (8 * params["m_2"] * wn), "Y": Y}


def frequency_response_curve(params, Y: float, n: int = 400) -> pd.DataFrame:
    """Steady-state wheel amplitude a (m) vs Ω = ωn + σ from the first-order slow flow.

    (σ − κ a²)² + μ² = (ωn Y / (2a))²  (see :func:`multiple_scales`), traced in a from
    small to the peak a_max = ωn Y/(2μ) and back; each point gets its stability from the
    slow-flow Jacobian (trace −2μ < 0, so a point is unstable iff det J < 0), and the body
    amplitude from the O(ε) solution.  Columns: ``Omega, sigma, a, body, stable, branch``.
    """
    f = frc_params(params, Y)
    wn, mu, kap = f["wn"], f["mu"], f["kappa"]
    a_max = wn * Y / (2 * mu)
    a = a_max * (1 - np.geomspace(1e-6, 1, n)[::-1])[1:]
    a = np.concatenate([np.geomspace(a_max * 1e-3, a[0], 20)[:-1], a])
    root = np.sqrt(np.maximum((wn * Y / (2 * a)) ** 2 - mu**2, 0.0))
    rows = []
    for sign, branch in ((-1, "left"), (1, "right")):
        sig = kap * a**2 + sign * root
        rows.append(pd.DataFrame({"sigma": sig, "a": a, "branch": branch}))
    left, right = rows
    df = pd.concat([left, right.iloc[::-1]], ignore_index=True)
    sig, aa = df["sigma"].to_numpy(), df["a"].to_numpy()
    # slow-flow Jacobian: trace −2μ, det = μ² + (σ − κa²)(σ − 3κa²) (derived and asserted in
    # multiple_scales()["jacobian"])
    det = mu**2 + (sig - kap * aa**2) * (sig - 3 * kap * aa**2)
    df["stable"] = det > 0
    df["Omega"] = wn + sig
    c1, m1, k1 = params["c_1"], params["m_1"], params["k_1"]
    df["body"] = aa * np.abs(1j * c1 * wn + 0.75 * k1 * aa**2) / (m1 * wn**2)
    return df[["Omega", "sigma", "a", "body", "stable", "branch"]]


def jump_points(params, Y: float) -> pd.DataFrame:
    """Saddle-node (jump) points: where det J = 0 on the response curve.

    det J = μ² + (σ − κa²)(σ − 3κa²) = 0, i.e. with u = σ − κa²: u² − 2κa² u + μ² = 0; located
    numerically as the stability changes along the traced curve (4000 points per branch).
    A fold exists iff κ a_max² > 8μ/(3√3).  For each, the amplitude it jumps to is the other
    stable branch at the same Ω.  Returns rows ``Omega_jump, a_before, a_after, direction``
    (empty if no fold).
    """
    df = frequency_response_curve(params, Y, n=4000)
    st = df["stable"].to_numpy()
    rows = []
    idx = np.nonzero(st[1:] != st[:-1])[0]
    for i in idx:
        Om = float(df["Omega"].iloc[i])
        a_here = float(df["a"].iloc[i])
        # the other stable branch at the same Ω
        others = df[df["stable"]]
        Om_all = others["Omega"].to_numpy()
        cand = others.iloc[np.argsort(np.abs(Om_all - Om))]
        cand = cand[np.abs(cand["a"] - a_here) > 0.2 * a_here]
        a_to = float(cand["a"].iloc[0]) if len(cand) else np.nan
        direction = "down (sweep up)" if a_to < a_here else "up (sweep down)"
        rows.append({"Omega_jump": Om, "a_before": a_here, "a_after": a_to,
                     "direction": direction})
    return pd.DataFrame(rows, columns=["Omega_jump", "a_before", "a_after", "direction"])


def harmonic_sweep(model: NonlinearModel, Y: float, omegas, settle_periods: int = 20,
                   measure_periods: int = 5, rtol: float = 1e-7,
                   method: str = "DOP853", x0=None) -> pd.DataFrame:
    """Stepped-sine sweep of the full 2-DoF model with y = Y sin Ωt (m, rad/s).

    ``omegas`` is visited in the given order (ascending = sweep up); the first step starts
    from ``x0`` (state [x1, x2, ẋ1, ẋ2]; default rest), each further step from the previous
    final state, integrates ``settle_periods`` periods, then measures the
    half peak-to-peak of x1 and x2 over ``measure_periods`` periods.  Uses ``model.rhs``
    with solve_ivp (``method``; use "LSODA" for the stiff printed set, c1 = 37.5 kN s/m).
    Returns ``Omega, x1_amp, x2_amp`` (m) and ``x2_drift`` (m): the change of the x2
    half peak-to-peak from the first to the last measured period.  A drift that is not small
    against ``x2_amp`` means the step had not settled (slow transient, e.g. next to a fold,
    where the slow flow's decay rate goes to zero): that amplitude is not a steady state.
    """
    from scipy.integrate import solve_ivp

    x = np.zeros(4) if x0 is None else np.asarray(x0, float).copy()
    out = []
    for Om in omegas:
        Tp = 2 * math.pi / Om
        t0 = 0.0
        fun = lambda tt, xx: model.rhs(tt, xx, np.array([Y * math.sin(Om * tt)]),  # noqa
                                       np.array([Y * Om * math.cos(Om * tt)]))
        sol = solve_ivp(fun, (t0, settle_periods * Tp), x, method=method, rtol=rtol,
                        atol=1e-10)
        x = sol.y[:, -1]
        t1 = settle_periods * Tp
        te = np.linspace(t1, t1 + measure_periods * Tp, 40 * measure_periods + 1)
        sol = solve_ivp(fun, (t1, te[-1]), x, method=method, rtol=rtol, atol=1e-10,
                        t_eval=te)
        x = sol.y[:, -1]
        amp = (sol.y[:2].max(axis=1) - sol.y[:2].min(axis=1)) / 2
        first, last = sol.y[1, :41], sol.y[1, -41:]        # first and last measured period
        drift = (last.max() - last.min()) / 2 - (first.max() - first.min()) / 2
        out.append({"Omega": float(Om), "x1_amp": amp[0], "x2_amp": amp[1],
                    "x2_drift": float(drift)})
    df = pd.DataFrame(out)
    df.attrs["final_state"] = tuple(float(v) for v in x)      # a tuple: safe in pd.concat
    return df


def up_down_sweep(model: NonlinearModel, Y: float, omegas, **kw) -> tuple:
    """:func:`harmonic_sweep` upward over ``omegas`` (ascending) from rest, then downward,
    continuing from the upward sweep's final state; returns ``(up, down)``, each in its
    visiting order (so ``down`` starts, settled, at the highest frequency)."""
    omegas = np.sort(np.asarray(omegas, float))
    up = harmonic_sweep(model, Y, omegas, **kw)
    return up, harmonic_sweep(model, Y, omegas[::-1], x0=up.attrs["final_state"], **kw)


def settled(sweep: pd.DataFrame, rel: float = 0.01) -> pd.Series:
    """True where a sweep step had settled: |x2_drift| <= ``rel`` × x2_amp."""
    return sweep["x2_drift"].abs() <= rel * sweep["x2_amp"]


def hysteresis_summary(up: pd.DataFrame, down: pd.DataFrame, mms_peak: float,
                       gap_tol: float = 1e-3) -> dict:
    """Largest amplitudes of an up/down sweep pair, the MMS peak (m, all reported in mm), the
    largest up/down difference at equal Ω, the number of unsettled steps, and whether the
    difference exceeds ``gap_tol`` (m) — the hysteresis a fold produces."""
    gap = np.abs(up["x2_amp"].to_numpy() - down["x2_amp"].to_numpy()[::-1]).max()
    return {"max up [mm]": 1e3 * up["x2_amp"].max(), "max down [mm]": 1e3 * down["x2_amp"].max(),
            "MMS peak [mm]": 1e3 * mms_peak, "largest up/down gap [mm]": 1e3 * gap,
            "unsettled steps": int((~settled(up)).sum() + (~settled(down)).sum()),
            "hysteresis": bool(gap > gap_tol)}


def mms_amplitude(curve: pd.DataFrame, Omega: float, near: float) -> float:
    """Amplitude (m) of the stable branch of a :func:`frequency_response_curve` at ``Omega``
    (rad/s) closest to ``near`` (m): linear interpolation along each stable segment."""
    st = curve["stable"].to_numpy()
    cuts = np.nonzero(np.diff(st.astype(int)))[0] + 1
    best = np.nan
    for seg in np.split(np.arange(len(curve)), cuts):
        if not st[seg[0]]:
            continue
        Om, a = curve["Omega"].to_numpy()[seg], curve["a"].to_numpy()[seg]
        order = np.argsort(Om)
        if Om.min() <= Omega <= Om.max():
            val = float(np.interp(Omega, Om[order], a[order]))
            if np.isnan(best) or abs(val - near) < abs(best - near):
                best = val
    return best


def jump_bracket(sweep: pd.DataFrame, rel: float = 0.01) -> dict:
    """The two consecutive *settled* steps of a sweep with the largest amplitude change.

    Steps that had not settled (see :func:`settled`) are skipped: next to a fold the
    transient decays arbitrarily slowly, so such a step shows a value between the branches.
    Returns ``Omega_from, Omega_to`` (rad/s) and ``amp_from, amp_to`` (m).
    """
    ok = sweep[settled(sweep, rel)].reset_index(drop=True)
    i = int(np.argmax(np.abs(np.diff(ok["x2_amp"].to_numpy())))) + 1
    return {"Omega_from": ok["Omega"][i - 1], "Omega_to": ok["Omega"][i],
            "amp_from": ok["x2_amp"][i - 1], "amp_to": ok["x2_amp"][i]}


def plot_frc(ax, df: pd.DataFrame, column: str = "a", scale: float = 1e3, label=None,
             color=None):
    """Draw a :func:`frequency_response_curve`: stable solid, unstable dashed (mm)."""
    y = df[column].to_numpy() * scale
    x = df["Omega"].to_numpy()
    st = df["stable"].to_numpy()
    line, = ax.plot(np.where(st, x, np.nan), np.where(st, y, np.nan), "-", color=color,
                    label=label, lw=1.4)
    ax.plot(np.where(~st, x, np.nan), np.where(~st, y, np.nan), "--", color=line.get_color(),
            lw=1.0, label=None if label is None or st.all() else f"{label} (unstable)")
    return line


#: the peak amplitudes Sec. 5.1 prints for Figs 4-6 (m): hump -> (value, figure)
PUBLISHED_PEAKS = {"circular hump": (13.5e-3, "Fig. 4"), "speed bump": (13.0e-3, "Fig. 5"),
                   "trapezoidal hump": (10.5e-3, "Fig. 6")}


def mark_peaks(ax, ours=None):
    """Mark the three published peak amplitudes of Figs 4-6 (mm) on a panel, and our peak over
    the assumptions' range (``ours``: (lo, hi) in m, the ledger's ours_lo, ours_hi)."""
    from ..plotting import mark_published

    for k, (h, (v, fig)) in enumerate(PUBLISHED_PEAKS.items()):
        mark_published(ax, 1e3 * v, f"{fig}, {h}", color=f"C{k}", lw=0.9,
                       ours=None if ours is None or k else tuple(1e3 * x for x in ours))


def sweep_figure(curves: dict, sweeps: dict, title: str, column: str = "a",
                 published: bool = False, ours=None):
    """FRC(s) with up/down stepped-sine sweep points; ``sweeps = {label: (up, down)}``.

    Steps flagged by :func:`settled` as not settled are marked with a black x.
    ``published=True`` marks the peaks of Figs 4-6 (:func:`mark_peaks`, with ``ours``).
    """
    from ..plotting import subplots

    fig, ax = subplots(figsize=(6.4, 3.6))
    for label, df in curves.items():
        plot_frc(ax, df, column, label=f"MMS {label}")
    for label, (up, down) in sweeps.items():
        ax.plot(up["Omega"], up["x2_amp"] * 1e3, "^", ms=5, mfc="none",
                label=f"sweep up {label}")
        ax.plot(down["Omega"], down["x2_amp"] * 1e3, "v", ms=5, mfc="none",
                label=f"sweep down {label}")
        if "x2_drift" in up:
            bad = pd.concat([up[~settled(up)], down[~settled(down)]])
            if len(bad):
                ax.plot(bad["Omega"], bad["x2_amp"] * 1e3, "kx", ms=6,
                        label=f"not settled {label}".strip())
    if published:
        mark_peaks(ax, ours)
    ax.axvspan(*WINDOW, color="0.9", zorder=0)
    ax.set_xlabel("Ω [rad/s]  (σ = Ω − ωn)")
    ax.set_ylabel("wheel amplitude [mm]")
    ax.set_title(title, fontsize=10)
    ax.legend()
    fig.tight_layout()
    return fig, ax


def fold_steps(curve: pd.DataFrame, sweeps: dict, Omega_min: float) -> pd.DataFrame:
    """Step-by-step table of up/down sweeps against the MMS curve for Ω >= ``Omega_min``.

    ``sweeps = {label: (up, down)}`` from :func:`up_down_sweep`.  First label: the settled up
    and down amplitudes (mm; NaN where :func:`settled` is False) and the stable MMS branch
    nearest to each sweep value (:func:`mms_amplitude`); further labels (for comparison): their
    raw up and down amplitudes, settled or not.
    """
    rows = None
    for k, (label, (up, down)) in enumerate(sweeps.items()):
        down = down.iloc[::-1].reset_index(drop=True)          # ascending Ω, like ``up``
        keep = (up["Omega"] >= Omega_min).to_numpy()
        if rows is None:
            rows = pd.DataFrame({"Ω [rad/s]": up["Omega"][keep].to_numpy()})
        sfx = "" if k == 0 else f", {label}"
        for d, swp in (("up", up), ("down", down)):
            amp = (swp["x2_amp"].where(settled(swp)) if k == 0 else swp["x2_amp"])[keep]
            amp = amp.to_numpy()
            rows[f"{d}{sfx} [mm]"] = 1e3 * amp
            if k == 0:
                rows[f"MMS for {d} [mm]"] = [1e3 * mms_amplitude(curve, o, a) for o, a in
                                             zip(swp["Omega"][keep], swp["x2_amp"][keep])]
    return rows.set_index("Ω [rad/s]")


def frc_figure(frc: dict, sets, curve_demo: pd.DataFrame, jumps_demo: pd.DataFrame,
               ours=None):
    """cf. Figs 4-6: MMS curves for each parameter set (three humps each; ``frc[(set, hump)]``)
    with the published peaks of Figs 4-6 marked (:func:`mark_peaks`; ``ours``: our peak over
    the assumptions' range, m) and, last panel, the illustration set with its unstable branch
    and jump arrows."""
    from ..plotting import subplots

    fig, axes = subplots(1, len(sets) + 1, figsize=(12, 3.3))
    for ax, s in zip(axes[:-1], sets):
        for h in HUMPS:
            plot_frc(ax, frc[(s, h)], label=h)
        mark_peaks(ax, ours)
        mu_wn = frc_params(sets[s], 1.0)["mu"] / frc_params(sets[s], 1.0)["wn"]
        note = f"\nMMS outside its validity: μ/ωn = {mu_wn:.1f}" if mu_wn > 1 else ""
        ax.set_title(f"{s} set, Y = H/2 (three curves coincide){note}", fontsize=9)
        ax.set_xlim(20, 100)
    ax = axes[-1]
    plot_frc(ax, curve_demo, label="illustration set")
    for _, j in jumps_demo.iterrows():
        ax.annotate("", xy=(j["Omega_jump"], 1e3 * j["a_after"]),
                    xytext=(j["Omega_jump"], 1e3 * j["a_before"]),
                    arrowprops=dict(arrowstyle="->", color="k"))
    ax.set_xlim(50, 64)
    ax.set_title("illustration set (not the paper's): fold and jumps", fontsize=9)
    for ax in axes:
        ax.axvspan(*WINDOW, color="0.9", zorder=0)
        ax.set_xlabel("Ω [rad/s]")
        ax.legend()
    axes[0].set_ylabel("wheel amplitude a [mm]")
    fig.suptitle("cf. Figs 4-6 of the paper (which plots against the detuning σ = Ω − ωn, "
                 "ωn = 57.7 rad/s); grey: the paper's window", fontsize=10)
    fig.tight_layout()
    return fig, axes


def frc_summary(sets: dict, Y_by_hump: dict) -> tuple:
    """MMS curves and their key numbers for each parameter set and hump.

    ``sets = {name: params}``, ``Y_by_hump = {hump: Y (m)}``.  Returns ``(curves, table)``:
    ``curves[(set, hump)]`` from :func:`frequency_response_curve`, and a table indexed by
    (set, hump) with Y, μ/ωn, the peak wheel amplitude (mm) and its Ω, the body amplitude at
    the peak (mm), the backbone shift κ a_max² (rad/s), μ (1/s), the number of unstable
    points on the curve and the number of jumps (:func:`jump_points`).
    """
    curves, rows = {}, []
    for s, p in sets.items():
        for h, Y in Y_by_hump.items():
            df = curves[(s, h)] = frequency_response_curve(p, Y)
            f = frc_params(p, Y)
            i = df["a"].idxmax()
            rows.append({"set": s, "hump": h, "Y [m]": Y, "μ/ωn": f["mu"] / f["wn"],
                         "peak wheel amp [mm]": 1e3 * df.loc[i, "a"],
                         "Ω at peak [rad/s]": df.loc[i, "Omega"],
                         "body amp at peak [mm]": 1e3 * df.loc[i, "body"],
                         "κ a_max² [rad/s]": f["kappa"] * df.loc[i, "a"] ** 2,
                         "μ [1/s]": f["mu"], "unstable points": int((~df["stable"]).sum()),
                         "jumps": len(jump_points(p, Y))})
    return curves, pd.DataFrame(rows).set_index(["set", "hump"])


__all__ = ["PUBLISHED_PEAKS", "TAB3", "derived_eta", "eta_diff", "fold_steps", "frc_figure",
           "frc_params", "frc_summary", "frequency_response_curve", "harmonic_sweep",
           "hysteresis_summary", "jump_bracket", "jump_points", "mark_peaks", "mms_amplitude",
           "multiple_scales", "plot_frc", "printed_eta", "published_tab3", "settled",
           "sweep_figure", "tab3_residuals", "up_down_sweep"]
