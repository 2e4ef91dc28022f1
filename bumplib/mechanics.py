"""Show the mechanics: T, V and D as the reader would write them, one Euler–Lagrange step by
hand, and long equations one coordinate per line.

Every paper notebook shows, before its full derivation, the energies of its model (built from
the model's :class:`~bumplib.lagrange.LagrangianSystem`, not retyped) and the four pieces of
the equation of one coordinate q,

    ∂L/∂q̇,   d/dt ∂L/∂q̇,   ∂L/∂q,   ∂D/∂q̇      →   d/dt ∂L/∂q̇ − ∂L/∂q + ∂D/∂q̇ = 0,

worked from T, V, D independently of :mod:`bumplib.lagrange`'s faster route (plain symbols,
chain rule) and checked against it.  The objects returned display as LaTeX in Jupyter (MathJax)
and as plain text elsewhere (that is what nbval compares); sums longer than a few terms are
broken over several lines so that no equation runs off the page.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sm

from .lagrange import LagrangianSystem, name_of, t

__all__ = ["Display", "LagrangeStep", "energies", "equations", "lagrange_step", "latex_lines"]

#: terms per line of a broken sum
TERMS_PER_LINE = 3


@dataclass(frozen=True)
class Display:
    """Equations to show: ``rows = [(left side LaTeX, right side expression), ...]``."""

    rows: tuple
    text: str

    def _repr_latex_(self):
        body = r" \\ ".join(rf"{lhs} &= {latex_lines(rhs)}" for lhs, rhs in self.rows)
        return rf"$$\begin{{aligned}}{body}\end{{aligned}}$$"

    def __repr__(self):
        return self.text


def latex_lines(expr, per_line: int = TERMS_PER_LINE) -> str:
    """LaTeX of ``expr``; a sum of more than ``per_line`` terms is broken after every
    ``per_line`` terms (continuation lines aligned under the first)."""
    expr = sm.sympify(expr)
    terms = sm.Add.make_args(expr) if isinstance(expr, sm.Add) else (expr,)
    if len(terms) <= per_line:
        return _latex(expr)
    terms = sorted(terms, key=sm.default_sort_key)
    chunks = [terms[i:i + per_line] for i in range(0, len(terms), per_line)]
    lines = []
    for k, chunk in enumerate(chunks):
        text = _latex(sm.Add(*chunk, evaluate=False))
        if k and not text.startswith("-"):
            text = "+ " + text
        lines.append(text)
    return r" \\ &\quad ".join(lines)


def _latex(expr) -> str:
    return sm.latex(_readable(expr, latex=True), order="none")


def _readable(expr, latex=False):
    """``expr`` with q(t) written q and its derivatives q̇, q̈ (LaTeX accents, or ``q_dot``
    in text), as a reader writes them."""
    subs = {}
    for f in expr.atoms(sm.Derivative):
        order = sum(n for _, n in f.variable_count)
        if latex and order in (1, 2):
            head, _, sub = sm.latex(_base_symbol(f.expr)).partition("_")
            accent = {1: r"\dot", 2: r"\ddot"}[order]
            # braces sort after letters: a coefficient is written before the rate (c q̇)
            subs[f] = sm.Symbol(f"{{{accent}{{{head}}}{'_' + sub if sub else ''}}}")
        else:
            subs[f] = sm.Symbol(name_of(f))
    for f in expr.atoms(sm.Function):
        if f.args == (t,):
            subs[f] = _base_symbol(f)
    return expr.xreplace(subs)


def _base_symbol(f):
    return sm.Symbol(f.func.__name__) if isinstance(f, sm.Function) else f


def _plain(expr) -> str:
    # SymPy's canonical term order: the same text on every machine
    return sm.sstr(_readable(sm.sympify(expr)))


def energies(sym: LagrangianSystem) -> Display:
    """T, V and D of ``sym`` (as declared in its model), one per line."""
    rows = (("T", sym.T), ("V", sym.V), ("D", sym.D))
    text = "\n".join(f"{name} = {_plain(e)}" for name, e in rows)
    return Display(rows, text)


@dataclass(frozen=True)
class LagrangeStep:
    """The Euler–Lagrange equation of one coordinate, piece by piece (functions of t)."""

    coordinate: str
    dL_dqdot: sm.Expr
    ddt_dL_dqdot: sm.Expr
    dL_dq: sm.Expr
    dD_dqdot: sm.Expr

    @property
    def equation(self) -> sm.Expr:
        """``d/dt ∂L/∂q̇ − ∂L/∂q + ∂D/∂q̇`` (meaning ``= 0``), expanded."""
        return sm.expand(self.ddt_dL_dqdot - self.dL_dq + self.dD_dqdot)

    def rows(self):
        q = sm.latex(sm.Symbol(self.coordinate))
        head, _, sub = q.partition("_")
        qd = rf"\dot{{{head}}}" + (f"_{sub}" if sub else "")
        return ((rf"\frac{{\partial L}}{{\partial {qd}}}", self.dL_dqdot),
                (rf"\frac{{d}}{{dt}}\frac{{\partial L}}{{\partial {qd}}}", self.ddt_dL_dqdot),
                (rf"\frac{{\partial L}}{{\partial {q}}}", self.dL_dq),
                (rf"\frac{{\partial D}}{{\partial {qd}}}", self.dD_dqdot),
                (rf"0 = \frac{{d}}{{dt}}\frac{{\partial L}}{{\partial {qd}}} - "
                 rf"\frac{{\partial L}}{{\partial {q}}} + "
                 rf"\frac{{\partial D}}{{\partial {qd}}}", self.equation))

    def _repr_latex_(self):
        return Display(self.rows(), "")._repr_latex_()

    def __repr__(self):
        q = self.coordinate
        parts = [(f"dL/d{q}_dot", self.dL_dqdot), (f"d/dt dL/d{q}_dot", self.ddt_dL_dqdot),
                 (f"dL/d{q}", self.dL_dq), (f"dD/d{q}_dot", self.dD_dqdot),
                 (f"equation of {q} (= 0)", self.equation)]
        return "\n".join(f"{name} = {_plain(e)}" for name, e in parts)


def lagrange_step(sym: LagrangianSystem, coordinate) -> LagrangeStep:
    """Work the Euler–Lagrange equation of ``coordinate`` by hand from T, V, D.

    Differentiates with respect to q(t) and q̇(t) directly (SymPy allows it) and takes d/dt
    of ∂L/∂q̇ as a total derivative — the textbook route, independent of the engine's.
    Raises ``AssertionError`` if the result differs from ``sym.equation(coordinate)``.
    """
    i = sym._index(coordinate)
    q = sym.coordinates[i]
    qd = q.diff(t)
    L = sym.T - sym.V
    dL_dqd = sm.expand(L.diff(qd))
    step = LagrangeStep(name_of(q), dL_dqd, sm.expand(dL_dqd.diff(t)),
                        sm.expand(L.diff(q)), sm.expand(sym.D.diff(qd)))
    if sm.expand(step.equation - sym.equation(q)) != 0:
        raise AssertionError(f"{sym.name}: the hand-worked equation of {step.coordinate} "
                             "differs from bumplib.lagrange's")
    return step


def equations(sym: LagrangianSystem, coordinates=None) -> Display:
    """The equations of motion, one coordinate per line (``… = 0``), long sums broken."""
    names = sym.coordinate_names if coordinates is None else [
        c if isinstance(c, str) else name_of(c) for c in coordinates]
    rows = tuple((rf"\text{{[}}{sm.latex(sm.Symbol(n))}\text{{]}}\quad 0", sym.equation(n))
                 for n in names)
    text = "\n".join(f"[{n}] 0 = {_plain(sym.equation(n))}" for n in names)
    return Display(rows, text)
