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

from dataclasses import dataclass, field
from functools import cached_property
from typing import Iterable, Mapping, Sequence

import pandas as pd
import sympy as sm
from sympy.physics.mechanics import dynamicsymbols

t = dynamicsymbols._t  # the time symbol every dynamicsymbol depends on

#: kinds of parameter; numeric models check each value against its kind
PARAMETER_KINDS = ("mass", "inertia", "stiffness", "damping", "length", "other")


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


@dataclass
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
        self.coordinates = list(self.coordinates)
        self.inputs = list(self.inputs)
        self.T, self.V, self.D = (sm.sympify(e) for e in (self.T, self.V, self.D))
        self.V_gravity = sm.sympify(self.V_gravity)
        for s, kind in self.parameter_kinds.items():
            if kind not in PARAMETER_KINDS:
                raise ValueError(f"parameter {s}: kind {kind!r} is not one of {PARAMETER_KINDS}")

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

    # -- equations -------------------------------------------------------------------------
    @cached_property
    def _equations(self) -> list[sm.Expr]:
        L = self.T - self.V
        eqs = []
        for q, qd in zip(self.coordinates, self.qd):
            e = L.diff(qd).diff(t) - L.diff(q) + self.D.diff(qd)
            eqs.append(sm.expand(e))
        return eqs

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
    def _linear_vars(self):
        return [*self.qdd, *self.qd, *self.coordinates, *self.rd, *self.inputs]

    @cached_property
    def _matrices(self) -> LinearMatrices:
        qdd, qd, q, rd, r = self.qdd, self.qd, self.coordinates, self.rd, self.inputs
        allvars = self._linear_vars()
        # Replace derivatives by plain symbols so the coefficient extraction is exact.
        plain = {v: sm.Dummy(name_of(v)) for v in allvars}
        order = sorted(allvars, key=lambda v: -sm.count_ops(v))  # derivatives first
        subs = [(v, plain[v]) for v in order]
        rows = []
        for i, e in enumerate(self._equations):
            ep = sm.expand(e.subs(subs))
            gens = [plain[v] for v in allvars]
            poly = sm.Poly(ep, *gens) if gens else None
            if poly is not None and poly.total_degree() > 1:
                bad = [m for m in poly.monoms() if sum(m) > 1]
                raise NotLinearError(
                    f"equation of {self.coordinate_names[i]} is not linear in the coordinates "
                    f"and inputs ({len(bad)} nonlinear term(s), e.g. "
                    f"{sm.Mul(*[g**k for g, k in zip(gens, bad[0])])}); use "
                    "bumplib.NonlinearModel instead of linear matrices")
            leftover = ep.subs({g: 0 for g in gens})
            if leftover.free_symbols & {t}:
                raise NotLinearError(f"equation of {self.coordinate_names[i]} depends "
                                     "explicitly on time or on an undeclared function of t")
            rows.append([ep.coeff(plain[v]) for v in allvars] + [leftover])
        n, m = len(q), len(r)

        def block(a, b):
            return sm.Matrix([[row[j] for j in range(a, b)] for row in rows])

        M = block(0, n)
        C = block(n, 2 * n)
        K = block(2 * n, 3 * n)
        B_rdot = -block(3 * n, 3 * n + m) if m else sm.zeros(n, 0)
        B_r = -block(3 * n + m, 3 * n + 2 * m) if m else sm.zeros(n, 0)
        const = sm.Matrix([row[-1] for row in rows])
        if any(c != 0 for c in const):
            raise NotLinearError("the equations contain constant terms (a preload in V?); keep "
                                 "gravity in V_gravity and measure coordinates from equilibrium")
        # generalised gravity force, constant for linear kinematics
        G = sm.Matrix([-sm.expand(self.V_gravity.diff(qi)) for qi in q])
        if any(g.free_symbols & set(q) for g in G):
            raise NotLinearError("V_gravity is not linear in the coordinates")
        return LinearMatrices(M, C, K, B_r, B_rdot, G)

    def matrices(self) -> LinearMatrices:
        """``M, C, K, B_r, B_rdot, G`` of ``M q̈ + C q̇ + K q = B_r r + B_rdot ṙ + G``.

        Raises :class:`NotLinearError` with the offending term when the system is nonlinear.
        """
        return self._matrices

    def output_rows(self) -> dict[str, dict[str, sm.Matrix]]:
        """Each output as coefficient rows over q, q̇, q̈, r, ṙ (for the numeric layer)."""
        groups = {"q": self.coordinates, "q_dot": self.qd, "q_ddot": self.qdd,
                  "r": self.inputs, "r_dot": self.rd}
        allvars = [v for vs in groups.values() for v in vs]
        plain = {v: sm.Dummy(name_of(v)) for v in allvars}
        order = sorted(allvars, key=lambda v: -sm.count_ops(v))
        out = {}
        for name, expr in self.outputs.items():
            ep = sm.expand(sm.sympify(expr).subs([(v, plain[v]) for v in order]))
            rows = {g: sm.Matrix([[ep.coeff(plain[v]) for v in vs]]) for g, vs in groups.items()}
            rest = sm.expand(ep - sum(c * plain[v] for g, vs in groups.items()
                                      for c, v in zip(rows[g], vs)))
            if rest.free_symbols & set(plain.values()):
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
    order = sorted(variables, key=lambda v: -sm.count_ops(v))
    plain = {v: sm.Symbol(name_of(v)) for v in variables}
    subs = [(v, plain[v]) for v in order]
    gens = [plain[v] for v in variables]
    pa = sm.Poly(sm.expand(sm.sympify(a).subs(subs)), *gens)
    pb = sm.Poly(sm.expand(sm.sympify(b).subs(subs)), *gens)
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
    from .params import data_dir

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


__all__ = ["LagrangianSystem", "LinearMatrices", "NotLinearError", "normal_form",
           "compare_coefficients", "errata_coverage", "load_errata", "symbols_with_kinds",
           "name_of", "dynamicsymbols", "t"]
