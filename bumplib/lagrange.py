"""Euler-Lagrange equations from T, V and D, linear matrices, and the errata diff.

A model is described by its kinetic energy T, potential energy V (springs; gravity is kept
apart in ``V_gravity`` because coordinates are measured from static equilibrium) and Rayleigh
dissipation function D, written with :func:`sympy.physics.mechanics.dynamicsymbols` for the
generalised coordinates q(t) and the road inputs r(t).  The equation of coordinate q_i is

    d/dt(dL/dq̇_i) - dL/dq_i + dD/dq̇_i = 0,        L = T - V,

and for a linear system the equations are collected as

    M q̈ + C q̇ + K q = B_r r + B_rdot ṙ.

``errata`` compares equations *as printed* in a paper with the derived ones, coefficient by
coefficient, so a notebook can list every typo in a machine-readable table.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass, field, fields
from functools import cached_property
from types import MappingProxyType
from typing import Mapping, Sequence

import numpy as np
import pandas as pd
import sympy as sm

t = sm.Symbol("t")  # the time symbol, the same as sympy.physics.mechanics.dynamicsymbols._t


def dynamicsymbols(names: str, level: int = 0):
    """Functions of time ``z(t)``, as :func:`sympy.physics.mechanics.dynamicsymbols` makes them.

    The same objects (``Function(name)(t)`` with ``t = Symbol("t")``), without importing
    ``sympy.physics`` (which costs 0.2 s because it loads the unit system).
    """
    fs = sm.symbols(names, cls=sm.Function)
    if isinstance(fs, (tuple, list)):
        return type(fs)(f(t).diff(t, level) if level else f(t) for f in fs)
    return fs(t).diff(t, level) if level else fs(t)

#: kinds of parameter; numeric models check each value against its kind
PARAMETER_KINDS = ("mass", "inertia", "stiffness", "damping", "length", "other")
#: the SI unit of a parameter of each kind
KIND_UNITS = {"mass": "kg", "inertia": "kg m²", "stiffness": "N/m", "damping": "N s/m",
              "length": "m", "other": ""}


class NotLinearError(ValueError):
    """Raised when linear matrices are asked of equations that are not linear."""


@dataclass(frozen=True)
class LinearMatrices:
    """Symbolic ``M q̈ + C q̇ + K q = B_r r + B_rdot ṙ + G`` (G: generalised gravity force)."""

    M: sm.Matrix
    C: sm.Matrix
    K: sm.Matrix
    B_r: sm.Matrix
    B_rdot: sm.Matrix
    G: sm.Matrix

    def __iter__(self):  # allows  M, C, K, B_r, B_rdot, G = sym.matrices()
        return iter((self.M, self.C, self.K, self.B_r, self.B_rdot, self.G))


def name_of(f) -> str:
    """Readable name of a dynamicsymbol or one of its derivatives: ``z_s``, ``z_s_dot``."""
    if isinstance(f, sm.Derivative):
        order = sum(n for _, n in f.variable_count)
        base = name_of(f.expr)
        return base + {1: "_dot", 2: "_ddot"}.get(order, f"_d{order}")
    if isinstance(f, sm.Function):
        return f.func.__name__
    return str(f)


@dataclass(frozen=True, eq=False)
class LagrangianSystem:
    """A mechanical model given by its energies.

    Parameters
    ----------
    T, V, D : sympy expressions
        Kinetic energy, spring potential energy (about static equilibrium) and Rayleigh
        dissipation function.
    coordinates : sequence of dynamicsymbols
        Generalised coordinates q(t), in the order of the equations and matrices.
    inputs : sequence of dynamicsymbols
        Prescribed road displacements r(t) (one per tyre contact).
    V_gravity : sympy expression, optional
        Gravity potential (e.g. ``m*g*z``); only used for static loads (tyre preload), never
        in the dynamic matrices, because coordinates are measured from static equilibrium.
    parameter_kinds : mapping symbol -> kind, optional
        One of :data:`PARAMETER_KINDS` per parameter symbol, so numeric models can reject a
        negative stiffness or a zero mass with a clear message.
    outputs : mapping name -> expression, optional
        Named linear outputs (a point on the body, a suspension deflection, a tyre force) in
        q, q̇, q̈, r, ṙ and parameters.
    tyre_forces : mapping input name -> output name, optional
        Which outputs are the dynamic tyre forces (compression positive); used to warn when a
        wheel would leave the road.
    name, source : str
        Short name and citation (paper and equation numbers).
    """

    T: sm.Expr
    V: sm.Expr
    D: sm.Expr
    coordinates: Sequence[sm.Function]
    inputs: Sequence[sm.Function] = ()
    V_gravity: sm.Expr = sm.S.Zero
    parameter_kinds: Mapping[sm.Symbol, str] = field(default_factory=dict)
    outputs: Mapping[str, sm.Expr] = field(default_factory=dict)
    tyre_forces: Mapping[str, str] = field(default_factory=dict)
    input_positions: Mapping[str, tuple] = field(default_factory=dict)
    name: str = ""
    source: str = ""

    def __post_init__(self):
        # immutable (frozen, tuples, read-only mappings): numeric models cache what is
        # lambdified from a system per system object, which must therefore never change
        fix = functools.partial(object.__setattr__, self)
        fix("coordinates", tuple(self.coordinates))
        fix("inputs", tuple(self.inputs))
        for key in ("T", "V", "D", "V_gravity"):
            fix(key, sm.sympify(getattr(self, key)))
        for key in ("parameter_kinds", "outputs", "tyre_forces", "input_positions"):
            fix(key, MappingProxyType(dict(getattr(self, key))))
        for s, kind in self.parameter_kinds.items():
            if kind not in PARAMETER_KINDS:
                raise ValueError(f"parameter {s}: kind {kind!r} is not one of {PARAMETER_KINDS}")

    def __reduce__(self):
        # pickled as its constructor arguments (a mappingproxy does not pickle; derived
        # matrices are recomputed on demand), so a model that keeps its system pickles too
        args = {f.name: getattr(self, f.name) for f in fields(self)}
        for key in ("parameter_kinds", "outputs", "tyre_forces", "input_positions"):
            args[key] = dict(args[key])
        return (functools.partial(LagrangianSystem, **args), ())

    # -- names -----------------------------------------------------------------------------
    @property
    def coordinate_names(self) -> list[str]:
        return [name_of(q) for q in self.coordinates]

    @property
    def input_names(self) -> list[str]:
        return [name_of(r) for r in self.inputs]

    @property
    def qd(self):
        return [q.diff(t) for q in self.coordinates]

    @property
    def qdd(self):
        return [q.diff(t, 2) for q in self.coordinates]

    @property
    def rd(self):
        return [r.diff(t) for r in self.inputs]

    @cached_property
    def parameters(self) -> list[sm.Symbol]:
        """Every parameter symbol in the energies, outputs and positions, sorted by name."""
        exprs = [self.T, self.V, self.D, self.V_gravity, *self.outputs.values()]
        for pos in self.input_positions.values():
            exprs.extend(sm.sympify(v) for v in pos if v is not None and not isinstance(v, str))
        syms = set().union(*(e.free_symbols for e in exprs)) - {t}
        return sorted(syms, key=lambda s: s.name)

    @cached_property
    def symbols(self) -> dict[str, sm.Basic]:
        """Every parameter symbol, coordinate and road input by name: ``sys.symbols["M"]``,
        ``sys.symbols["Z"]`` (a dynamicsymbol), ``sys.symbols["q_1L"]``."""
        named = {}
        for s in [*self.parameters, *self.coordinates, *self.inputs]:
            name = s.name if isinstance(s, sm.Symbol) else name_of(s)
            if name in named:
                raise ValueError(f"{self.name}: the name {name!r} is both a parameter and a "
                                 "coordinate or input")
            named[name] = s
        return named

    @property
    def parameter_units(self) -> dict[str, str]:
        """The SI unit of every parameter with a kind, by name (:data:`KIND_UNITS`)."""
        return {s.name: KIND_UNITS[k] for s, k in self.parameter_kinds.items()}

    # -- equations -------------------------------------------------------------------------
    @cached_property
    def plain_symbols(self) -> dict[str, list[sm.Symbol]]:
        """Plain symbols standing for q, q̇, q̈, r, ṙ, r̈ (groups ``q, q_dot, q_ddot, r,
        r_dot, r_ddot``).  The derivation works on these: differentiating plain symbols is
        much cheaper than differentiating functions of time."""
        groups = {"q": self.coordinates, "q_dot": self.qd, "q_ddot": self.qdd,
                  "r": self.inputs, "r_dot": self.rd,
                  "r_ddot": [r.diff(t, 2) for r in self.inputs]}
        return {g: [sm.Dummy(name_of(f)) for f in fs] for g, fs in groups.items()}

    @cached_property
    def _to_plain(self) -> dict:
        dyn = [*self.coordinates, *self.qd, *self.qdd, *self.inputs, *self.rd,
               *[r.diff(t, 2) for r in self.inputs]]
        ps = self.plain_symbols
        plain = [*ps["q"], *ps["q_dot"], *ps["q_ddot"], *ps["r"], *ps["r_dot"], *ps["r_ddot"]]
        return dict(zip(dyn, plain))

    def to_plain(self, expr) -> sm.Expr:
        """``expr`` with q(t), q̇, q̈, r(t), ṙ, r̈ replaced by :attr:`plain_symbols`."""
        return sm.sympify(expr).xreplace(self._to_plain)

    def from_plain(self, expr) -> sm.Expr:
        return sm.sympify(expr).xreplace({v: k for k, v in self._to_plain.items()})

    @cached_property
    def _plain_equations(self) -> list[sm.Expr]:
        ps = self.plain_symbols
        L = self.to_plain(self.T - self.V)
        D = self.to_plain(self.D)
        leftover = (L.free_symbols | D.free_symbols) & {t}
        if leftover or any(isinstance(a, sm.Derivative) for a in
                           sm.preorder_traversal(L + D)):
            raise ValueError(f"{self.name}: T, V or D contain functions of time that are "
                             "neither coordinates nor inputs; declare them")
        # d/dt of ∂L/∂q̇ by the chain rule over (q, q̇, r, ṙ)
        chain = [*zip(ps["q"], ps["q_dot"]), *zip(ps["q_dot"], ps["q_ddot"]),
                 *zip(ps["r"], ps["r_dot"]), *zip(ps["r_dot"], ps["r_ddot"])]
        eqs = []
        for q, qd in zip(ps["q"], ps["q_dot"]):
            p = L.diff(qd)
            dp_dt = sum((p.diff(x) * xd for x, xd in chain if x in p.free_symbols), sm.S.Zero)
            eqs.append(sm.expand(dp_dt - L.diff(q) + D.diff(qd)))
        return eqs

    def plain_equations(self) -> list[sm.Expr]:
        """The Euler-Lagrange equations in :attr:`plain_symbols` (each meaning ``expr = 0``)."""
        return list(self._plain_equations)

    @cached_property
    def _equations(self) -> list[sm.Expr]:
        return [self.from_plain(e) for e in self._plain_equations]

    def equations(self) -> list[sm.Expr]:
        """Euler-Lagrange equations, one expression per coordinate, each meaning ``expr = 0``."""
        return list(self._equations)

    def equation(self, coordinate) -> sm.Expr:
        return self._equations[self._index(coordinate)]

    def _index(self, coordinate) -> int:
        names = self.coordinate_names
        key = coordinate if isinstance(coordinate, str) else name_of(coordinate)
        if key not in names:
            raise KeyError(f"{key!r} is not a coordinate of {self.name or 'this system'}; "
                           f"coordinates are {names}")
        return names.index(key)

    # -- linear matrices -------------------------------------------------------------------
    def _quadratic_matrices(self):
        """M, C, K, B_r, B_rdot as Hessians of T, V, D when they are quadratic forms.

        For T = ½ q̇ᵀ M q̇, V = ½ [q; r]ᵀ (…) [q; r] and D = ½ [q̇; ṙ]ᵀ (…) [q̇; ṙ] with
        constant coefficients, the Euler-Lagrange equations are exactly
        M q̈ + C q̇ + K q = B_r r + B_rdot ṙ with M = ∂²T/∂q̇², K = ∂²V/∂q², B_r = −∂²V/∂q∂r,
        C = ∂²D/∂q̇², B_rdot = −∂²D/∂q̇∂ṙ — far cheaper than expanding the equations.
        Returns None when the energies are not of that form (the caller then collects the
        full equations, and reports what is not linear).
        """
        ps = self.plain_symbols
        q, qd, r, rd = ps["q"], ps["q_dot"], ps["r"], ps["r_dot"]
        T, V, D = (self.to_plain(e) for e in (self.T, self.V, self.D))
        state = set().union(*ps.values())
        if (T.free_symbols & (state - set(qd)) or V.free_symbols & (state - set(q) - set(r))
                or D.free_symbols & (state - set(qd) - set(rd))):
            return None
        if any(isinstance(a, sm.Derivative) or a == t
               for e in (T, V, D) for a in sm.preorder_traversal(e)):
            return None

        n, m = len(q), len(r)
        H_T, H_V, H_D = (hessian_of_quadratic_form(e, xs) for e, xs in
                         ((T, qd), (V, [*q, *r]), (D, [*qd, *rd])))
        if H_T is None or H_V is None or H_D is None:
            return None                               # not quadratic forms: full path
        M = H_T
        K, C = H_V[:n, :n], H_D[:n, :n]
        B_r = -H_V[:n, n:] if m else sm.zeros(n, 0)
        B_rdot = -H_D[:n, n:] if m else sm.zeros(n, 0)
        return M, C, K, B_r, B_rdot

    @cached_property
    def _matrices(self) -> LinearMatrices:
        quick = self._quadratic_matrices()
        if quick is not None:
            return LinearMatrices(*quick, self._gravity_vector())
        return self._collected_matrices()

    def _collected_matrices(self) -> LinearMatrices:
        """The matrices by collecting coefficients of the full Euler-Lagrange equations."""
        ps = self.plain_symbols
        E = sm.Matrix(self._plain_equations)
        n, m = len(ps["q"]), len(ps["r"])
        allvars = set().union(*ps.values())
        M = E.jacobian(ps["q_ddot"])
        C = E.jacobian(ps["q_dot"])
        K = E.jacobian(ps["q"])
        B_rdot = -E.jacobian(ps["r_dot"]) if m else sm.zeros(n, 0)
        B_r = -E.jacobian(ps["r"]) if m else sm.zeros(n, 0)
        for label, A in (("M", M), ("C", C), ("K", K), ("B_rdot", B_rdot), ("B_r", B_r)):
            for (i, j), a in np.ndenumerate(np.array(A, dtype=object)) if A.shape[1] else ():
                bad = a.free_symbols & allvars
                if bad:
                    raise NotLinearError(
                        f"equation of {self.coordinate_names[i]} is not linear in the "
                        f"coordinates and inputs: its {label} coefficient {a} depends on "
                        f"{sorted(str(b) for b in bad)}; use bumplib.NonlinearModel instead "
                        "of linear matrices")
        rest = sm.expand(E - M * sm.Matrix(ps["q_ddot"]) - C * sm.Matrix(ps["q_dot"])
                         - K * sm.Matrix(ps["q"])
                         + (B_rdot * sm.Matrix(ps["r_dot"]) + B_r * sm.Matrix(ps["r"])
                            if m else sm.zeros(n, 1)))
        for i, e in enumerate(rest):
            if e != 0:
                what = ("road acceleration" if e.free_symbols & set(ps["r_ddot"]) else
                        "a constant term (a preload in V? keep gravity in V_gravity and "
                        "measure coordinates from equilibrium)")
                raise NotLinearError(f"equation of {self.coordinate_names[i]} contains {what}"
                                     f": {e}")
        return LinearMatrices(M, C, K, B_r, B_rdot, self._gravity_vector())

    def _gravity_vector(self) -> sm.Matrix:
        """Generalised gravity force G = −∂V_gravity/∂q, constant for linear kinematics."""
        ps = self.plain_symbols
        Vg = self.to_plain(self.V_gravity)
        G = sm.Matrix([-sm.expand(Vg.diff(qi)) for qi in ps["q"]])
        if any(g.free_symbols & set().union(*ps.values()) for g in G):
            raise NotLinearError("V_gravity is not linear in the coordinates")
        return G

    def matrices(self) -> LinearMatrices:
        """``M, C, K, B_r, B_rdot, G`` of ``M q̈ + C q̇ + K q = B_r r + B_rdot ṙ + G``.

        Raises :class:`NotLinearError` with the offending term when the system is nonlinear.
        """
        return self._matrices

    def output_rows(self) -> dict[str, dict[str, sm.Matrix]]:
        """Each output as coefficient rows over q, q̇, q̈, r, ṙ (for the numeric layer)."""
        ps = self.plain_symbols
        groups = {g: ps[g] for g in ("q", "q_dot", "q_ddot", "r", "r_dot")}
        allvars = set().union(*ps.values())
        out = {}
        for name, expr in self.outputs.items():
            ep = sm.expand(self.to_plain(expr))
            rows = {g: sm.Matrix([[ep.coeff(v) for v in vs]]) for g, vs in groups.items()}
            if any(c.free_symbols & allvars for r in rows.values() for c in r):
                raise NotLinearError(f"output {name!r} is not linear in q, q̇, q̈, r, ṙ")
            rest = sm.expand(ep - sum((c * v for g, vs in groups.items()
                                       for c, v in zip(rows[g], vs)), sm.S.Zero))
            if rest.free_symbols & allvars:
                raise NotLinearError(f"output {name!r} is not linear in q, q̇, q̈, r, ṙ")
            if rest != 0:
                raise NotLinearError(f"output {name!r} has a constant part {rest}")
            out[name] = rows
        return out

    # -- errata ----------------------------------------------------------------------------
    def errata(self, printed: Mapping[str, tuple], simplify: bool = True) -> pd.DataFrame:
        """Term-by-term difference between printed and derived equations.

        Parameters
        ----------
        printed : mapping label -> (coordinate, equation)
            ``label`` names the printed equation (e.g. ``"Eq. (5) Z"``); ``coordinate`` the
            coordinate whose Euler-Lagrange equation it should equal; ``equation`` a
            :class:`sympy.Eq` (or an expression meaning ``expr = 0``) written with the same
            coordinate, input and parameter symbols as the system, transcribed as printed.

        Returns
        -------
        DataFrame with one row per differing coefficient: ``equation, coordinate, term,
        printed, derived``.  ``term`` is the monomial (``Z_dot``, ``theta``, ``r_FL``,
        ``x1**3`` …) and the coefficients are given after bringing both equations to the same
        normal form: ``lhs - rhs`` expanded, signed so the coefficient of the equation's own
        acceleration is positive.  An empty frame means the transcription matches.
        """
        rows = []
        for label, (coord, eq) in printed.items():
            i = self._index(coord)
            p = normal_form(eq, self.qdd[i])
            d = normal_form(self._equations[i], self.qdd[i])
            for term, (cp, cd) in compare_coefficients(p, d, self._term_vars(),
                                                       simplify).items():
                rows.append({"equation": label, "coordinate": self.coordinate_names[i],
                             "term": term, "printed": str(cp), "derived": str(cd)})
        return pd.DataFrame(rows, columns=["equation", "coordinate", "term", "printed",
                                           "derived"])

    def _term_vars(self):
        return [*self.qdd, *self.qd, *self.coordinates, *self.rd, *self.inputs]


def hessian_of_quadratic_form(expr, xs):
    """Symmetric H with ``expr = ½ xᵀ H x`` if ``expr`` is a quadratic form in ``xs``, else None.

    Reads the coefficients off the expanded expression term by term (much faster than
    differentiating twice); any term of another degree in ``xs`` (a constant, a linear
    preload, a cubic spring) gives None.
    """
    index = {x: i for i, x in enumerate(xs)}
    n = len(xs)
    H = [[sm.S.Zero] * n for _ in range(n)]
    for term in sm.Add.make_args(sm.expand(expr)):
        if term == 0:
            continue
        coeff, found = [], []
        for factor in sm.Mul.make_args(term):
            base, power = factor.as_base_exp()
            if base in index:
                if not power.is_Integer:
                    return None
                found += [index[base]] * int(power)
            elif factor.free_symbols & set(xs):
                return None
            else:
                coeff.append(factor)
        if len(found) != 2:
            return None
        c = sm.Mul(*coeff)
        i, j = found
        if i == j:
            H[i][i] += 2 * c
        else:
            H[i][j] += c
            H[j][i] += c
    return sm.Matrix(H)


def normal_form(eq, inertia_term) -> sm.Expr:
    """``lhs - rhs`` expanded, with the coefficient of ``inertia_term`` made positive."""
    expr = eq.lhs - eq.rhs if isinstance(eq, sm.Equality) else sm.sympify(eq)
    expr = sm.expand(expr)
    c = expr.coeff(inertia_term)
    if c != 0 and c.could_extract_minus_sign():
        expr = -expr
    return sm.expand(expr)


def compare_coefficients(a: sm.Expr, b: sm.Expr, variables, simplify=True) -> dict:
    """Coefficients of every monomial in ``variables`` where ``a`` and ``b`` differ.

    Returns ``{term_name: (coef_in_a, coef_in_b)}``; a term absent from one side has
    coefficient 0 there.
    """
    plain = {v: sm.Symbol(name_of(v)) for v in variables}
    gens = [plain[v] for v in variables]
    # xreplace is structural: q̈, q̇ and q are distinct subtrees, replaced independently
    pa = sm.Poly(sm.expand(sm.sympify(a).xreplace(plain)), *gens)
    pb = sm.Poly(sm.expand(sm.sympify(b).xreplace(plain)), *gens)
    da, db = dict(pa.terms()), dict(pb.terms())
    diff = {}
    for mono in sorted(set(da) | set(db), key=lambda m: (-sum(m), m)):
        ca, cb = da.get(mono, sm.S.Zero), db.get(mono, sm.S.Zero)
        delta = ca - cb
        if simplify:
            delta = sm.simplify(delta)
        if delta != 0:
            term = sm.Mul(*[g**k for g, k in zip(gens, mono)])
            diff["1" if term == 1 else str(term)] = (ca, cb)
    return diff


def errata_coverage(diff: pd.DataFrame, curated: pd.DataFrame) -> tuple[pd.DataFrame,
                                                                          pd.DataFrame]:
    """Compare the symbolic diff with a curated errata table.

    ``curated`` is ``data/errata/<paper>.csv`` (columns ``equation, term, printed,
    corrected, kind, explanation``).  Rows whose ``term`` is empty describe defects outside
    the term diff (illegible passages, road tables) and are not matched.  Returns
    ``(uncovered, stale)``: diff rows no errata row names, and errata rows naming an
    ``(equation, term)`` the diff no longer finds.  Both empty means the table is current.
    """
    cur = curated.copy()
    cur["term"] = cur["term"].fillna("").astype(str).str.strip()
    named = cur[cur["term"] != ""]
    have = set(zip(named["equation"], named["term"]))
    found = set(zip(diff["equation"], diff["term"]))
    uncovered = diff[[(e, s) not in have for e, s in zip(diff["equation"], diff["term"])]]
    stale = named[[(e, s) not in found for e, s in zip(named["equation"], named["term"])]]
    return uncovered.reset_index(drop=True), stale.reset_index(drop=True)


def load_errata(paper: str) -> pd.DataFrame:
    """Read the curated ``data/errata/<paper>.csv`` (see DESIGN.md for the columns)."""
    from .paths import data_dir

    path = data_dir() / "errata" / f"{paper}.csv"
    if not path.exists():
        raise FileNotFoundError(f"no errata table {path}; available: "
                                f"{sorted(p.stem for p in path.parent.glob('*.csv'))}")
    df = pd.read_csv(path, dtype=str, keep_default_na=False)
    need = ["equation", "term", "printed", "corrected", "kind", "explanation"]
    missing = [c for c in need if c not in df.columns]
    if missing:
        raise ValueError(f"{path}: missing column(s) {missing}; expected {need}")
    kinds = {"sign", "wrong-symbol", "missing-term", "extra-term", "unit", "illegible",
             "inconsistent"}
    bad = sorted(set(df["kind"]) - kinds)
    if bad:
        raise ValueError(f"{path}: unknown kind(s) {bad}; use one of {sorted(kinds)}")
    return df


def four_wheel_positions(wheelbase, front_left: str, front_right: str, rear_left: str,
                         rear_right: str) -> dict:
    """``input_positions`` of a four-wheel car: front tyres at the front axle (0), rear tyres
    a ``wheelbase`` behind it (m, a number or a symbolic expression), each on its track."""
    return {front_left: (0, "left"), front_right: (0, "right"),
            rear_left: (wheelbase, "left"), rear_right: (wheelbase, "right")}


def symbols_with_kinds(spec: Mapping[str, str]) -> tuple[list[sm.Symbol], dict]:
    """Create parameter symbols from ``{"m_s k_s": "mass", ...}`` style specs.

    The symbols carry no assumptions, so a printed equation transcribed with
    ``sympy.symbols("m_s")`` uses the very same symbols.

    Returns the symbols in order and the ``parameter_kinds`` mapping for a system.
    """
    out, kinds = [], {}
    for names, kind in spec.items():
        syms = sm.symbols(names)
        syms = syms if isinstance(syms, tuple) else (syms,)
        for s in syms:
            out.append(s)
            kinds[s] = kind
    return out, kinds


__all__ = ["KIND_UNITS", "PARAMETER_KINDS", "LagrangianSystem", "LinearMatrices", "NotLinearError",
           "compare_coefficients", "dynamicsymbols", "errata_coverage", "four_wheel_positions",
           "hessian_of_quadratic_form", "load_errata", "name_of", "normal_form",
           "symbols_with_kinds", "t"]
