"""The Lagrange engine against an independent path (LagrangesMethod, dampers as forces)."""
import numpy as np
import pytest
import sympy as sm
from sympy.physics.mechanics import LagrangesMethod, Point, ReferenceFrame, dynamicsymbols

import bumplib as bl
from bumplib.lagrange import LagrangianSystem, NotLinearError, errata_coverage, t


def linear_parts(lm, q, r):
    """M, C, K, B_r, B_rdot of ``M q̈ = f`` from LagrangesMethod's mass matrix and forcing."""
    M = lm.mass_matrix
    f = lm.forcing
    qd = [qi.diff(t) for qi in q]
    rd = [ri.diff(t) for ri in r]
    C = -f.jacobian(qd)
    K = -f.jacobian(q)
    B_r = f.jacobian(r)
    B_rdot = f.jacobian(rd)
    return M, C, K, B_r, B_rdot


def dampers_as_forces(N, pairs):
    """Force list for linear dampers between vertical points: pairs (c, upper, lower vel)."""
    forces = []
    for i, (c, v_up, v_low) in enumerate(pairs):
        P_up, P_low = Point(f"U{i}"), Point(f"L{i}")
        P_up.set_vel(N, v_up * N.z)
        P_low.set_vel(N, v_low * N.z)
        F = c * (v_up - v_low)
        forces += [(P_up, -F * N.z), (P_low, F * N.z)]
    return forces


def assert_same(a, b):
    assert a.shape == b.shape
    assert sm.simplify(a - b) == sm.zeros(*a.shape)


def test_quarter_car_matches_lagranges_method():
    sym = bl.models.quarter_car.system()
    z_s, z_u = sym.coordinates
    (r,) = sym.inputs
    m_s, m_u, k_s, k_t, c_s, c_t = sm.symbols("m_s m_u k_s k_t c_s c_t")
    N = ReferenceFrame("N")
    L = sym.T - sym.V
    ground = Point("G")
    ground.set_vel(N, r.diff(t) * N.z)
    forces = dampers_as_forces(N, [(c_s, z_s.diff(t), z_u.diff(t)),
                                   (c_t, z_u.diff(t), r.diff(t))])
    lm = LagrangesMethod(L, [z_s, z_u], forcelist=forces, frame=N)
    lm.form_lagranges_equations()
    M, C, K, B_r, B_rdot = linear_parts(lm, [z_s, z_u], [r])
    mats = sym.matrices()
    for mine, theirs in zip((mats.M, mats.C, mats.K, mats.B_r, mats.B_rdot),
                            (M, C, K, B_r, B_rdot)):
        assert_same(mine, theirs)


def full_car_with_seat():
    """8-DoF full car + seat in small-angle kinematics, built only for this test.

    Body heave Z, pitch θ (nose down positive: front corner rises with −a θ... here front
    at +a with z = Z − a θ), roll φ (left at +w: z = Z + w φ); wheels z1..z4; seat za at
    (x_a, y_a) on the body.
    """
    Z, th, ph, z1, z2, z3, z4, za = dynamicsymbols("Z theta phi z1 z2 z3 z4 z_a")
    r1, r2, r3, r4 = dynamicsymbols("r1 r2 r3 r4")
    M_b, Jx, Jy, m1, m2, m3, m4, ma = sm.symbols("M_b J_x J_y m1 m2 m3 m4 m_a")
    a, b, w, xa, ya = sm.symbols("a b w x_a y_a")
    ks = sm.symbols("k1:5")
    cs = sm.symbols("c1:5")
    kt = sm.symbols("kt1:5")
    ct = sm.symbols("ct1:5")
    ka, ca = sm.symbols("k_a c_a")
    corners = [Z - a * th + w * ph, Z - a * th - w * ph, Z + b * th + w * ph,
               Z + b * th - w * ph]
    seat_pt = Z - xa * th + ya * ph
    wheels = [z1, z2, z3, z4]
    roads = [r1, r2, r3, r4]
    d = lambda e: e.diff(t)  # noqa: E731
    T = (M_b * d(Z)**2 + Jy * d(th)**2 + Jx * d(ph)**2 + ma * d(za)**2
         + sum(m * d(zw)**2 for m, zw in zip((m1, m2, m3, m4), wheels))) / 2
    V = (sum(k * (c - zw)**2 for k, c, zw in zip(ks, corners, wheels))
         + sum(k * (zw - rr)**2 for k, zw, rr in zip(kt, wheels, roads))
         + ka * (za - seat_pt)**2) / 2
    D = (sum(c * (d(cn) - d(zw))**2 for c, cn, zw in zip(cs, corners, wheels))
         + sum(c * (d(zw) - d(rr))**2 for c, zw, rr in zip(ct, wheels, roads))
         + ca * (d(za) - d(seat_pt))**2) / 2
    q = [Z, th, ph, z1, z2, z3, z4, za]
    sym = LagrangianSystem(T, V, D, q, roads, name="test full car")
    pairs = [(c, d(cn), d(zw)) for c, cn, zw in zip(cs, corners, wheels)]
    pairs += [(c, d(zw), d(rr)) for c, zw, rr in zip(ct, wheels, roads)]
    pairs += [(ca, d(za), d(seat_pt))]
    return sym, pairs


def test_full_car_with_seat_matches_lagranges_method():
    sym, pairs = full_car_with_seat()
    N = ReferenceFrame("N")
    lm = LagrangesMethod(sym.T - sym.V, sym.coordinates,
                         forcelist=dampers_as_forces(N, pairs), frame=N)
    lm.form_lagranges_equations()
    theirs = linear_parts(lm, sym.coordinates, sym.inputs)
    mats = sym.matrices()
    for mine, ref in zip((mats.M, mats.C, mats.K, mats.B_r, mats.B_rdot), theirs):
        assert_same(mine, ref)


def test_matrices_are_symmetric_and_definite():
    sym, _ = full_car_with_seat()
    mats = sym.matrices()
    rng = np.random.default_rng(1)
    vals = {s: rng.uniform(0.5, 2.0) for s in set().union(*(m.free_symbols for m in mats))}
    for name in ("M", "C", "K"):
        A = np.array(getattr(mats, name).subs(vals), dtype=float)
        assert np.allclose(A, A.T), name
        eig = np.linalg.eigvalsh(A)
        assert eig.min() > (1e-9 if name == "M" else -1e-9), (name, eig)


def test_quarter_car_equation_by_hand():
    sym = bl.models.quarter_car.system()
    z_s, z_u = sym.coordinates
    (r,) = sym.inputs
    m_s, k_s, c_s = sm.symbols("m_s k_s c_s")
    expected = m_s * z_s.diff(t, 2) + c_s * (z_s.diff(t) - z_u.diff(t)) + k_s * (z_s - z_u)
    assert sm.simplify(sym.equation("z_s") - expected) == 0


def printed_quarter_car():
    sym = bl.models.quarter_car.system()
    z_s, z_u = sym.coordinates
    (r,) = sym.inputs
    m_s, m_u, k_s, k_t, c_s, c_t = sm.symbols("m_s m_u k_s k_t c_s c_t")
    d = lambda e: e.diff(t)  # noqa: E731
    body = sm.Eq(m_s * z_s.diff(t, 2), -k_s * (z_s - z_u) - c_s * (d(z_s) - d(z_u)))
    wheel = sm.Eq(-m_u * z_u.diff(t, 2), -k_s * (z_s - z_u) - c_s * (d(z_s) - d(z_u))
                  + k_t * (z_u - r) + c_t * (d(z_u) - d(r)))
    return sym, {"Eq. (1)": ("z_s", body), "Eq. (2)": ("z_u", wheel)}, locals()


def test_errata_empty_for_correct_transcription():
    sym, printed, _ = printed_quarter_car()
    diff = sym.errata(printed)
    assert diff.empty, diff


def test_errata_finds_planted_sign_error_and_wrong_symbol():
    sym, printed, v = printed_quarter_car()
    z_s, z_u, r, d = v["z_s"], v["z_u"], v["r"], v["d"]
    k_s, c_s, m_s, k_t, c_t, m_u = (v[k] for k in ("k_s", "c_s", "m_s", "k_t", "c_t", "m_u"))
    # sign error on the body spring, and z_u where ż_u belongs in the tyre damper
    printed["Eq. (1)"] = ("z_s", sm.Eq(m_s * z_s.diff(t, 2),
                                       +k_s * (z_s - z_u) - c_s * (d(z_s) - d(z_u))))
    printed["Eq. (2)"] = ("z_u", sm.Eq(-m_u * z_u.diff(t, 2),
                                       -k_s * (z_s - z_u) - c_s * (d(z_s) - d(z_u))
                                       + k_t * (z_u - r) + c_t * (z_u - d(r))))
    diff = sym.errata(printed)
    got = set(zip(diff["equation"], diff["term"]))
    assert got == {("Eq. (1)", "z_s"), ("Eq. (1)", "z_u"),
                   ("Eq. (2)", "z_u_dot"), ("Eq. (2)", "z_u")}, diff
    row = diff[(diff.equation == "Eq. (1)") & (diff.term == "z_s")].iloc[0]
    assert row.printed == "-k_s" and row.derived == "k_s"


def test_errata_coverage_detects_uncovered_and_stale():
    import pandas as pd

    diff = pd.DataFrame({"equation": ["E1", "E1"], "coordinate": ["x", "x"],
                         "term": ["x", "x_dot"], "printed": ["1", "2"], "derived": ["3", "4"]})
    curated = pd.DataFrame({"equation": ["E1", "E2", "E3"], "term": ["x", "y", ""],
                            "printed": "", "corrected": "", "kind": "sign", "explanation": ""})
    uncovered, stale = errata_coverage(diff, curated)
    assert list(uncovered.term) == ["x_dot"]
    assert list(stale.equation) == ["E2"]


def test_nonlinear_system_refuses_linear_matrices():
    x = dynamicsymbols("x")
    m, k3 = sm.symbols("m k3")
    sym = LagrangianSystem(m * x.diff(t)**2 / 2, k3 * x**4 / 4, 0, [x], name="cubic")
    with pytest.raises(NotLinearError, match="not linear"):
        sym.matrices()
    # but the errata diff still works for it, monomial by monomial
    printed = {"Eq. (1)": ("x", sm.Eq(m * x.diff(t, 2) + k3 * x**2, 0))}
    diff = sym.errata(printed)
    assert set(diff.term) == {"x**3", "x**2"}


def test_unknown_coordinate_is_a_clear_error():
    sym = bl.models.quarter_car.system()
    with pytest.raises(KeyError, match="coordinates are"):
        sym.equation("theta")


@pytest.mark.parametrize("name", [m for m in bl.models.available()
                                  if m != "atepor_2020"])  # atepor: nonlinear by design
def test_hessian_matrices_equal_collected_euler_lagrange(name):
    """The fast path (Hessians of T, V, D) gives the same matrices as the full equations."""
    sym = getattr(bl.models, name).system()
    quick = sym._quadratic_matrices()
    assert quick is not None, f"{name}: energies are not recognised as quadratic forms"
    full = sym._collected_matrices()
    for a, b, label in zip(quick, full, ("M", "C", "K", "B_r", "B_rdot")):
        assert sm.expand(a - b) == sm.zeros(*a.shape), (name, label)
