"""State space and first-order-hold matrices of a linear model — or of a stack of models.

For ``M q̈ + C q̇ + K q = B_r r(t) + B_rdot ṙ(t)`` the simulator's state is
``x = [q, v]``, ``v = q̇ − E r``, ``E = M⁻¹ B_rdot``, so the road velocity leaves the state
equation (DESIGN.md):

    ẋ = A x + B r,   A = [[0, I], [−M⁻¹K, −M⁻¹C]],   B = [[E], [M⁻¹(B_r − C E)]],

and a road linear over a step h is integrated exactly by the first-order-hold matrix
exponential, ``x(t+h) = Φ x + Γ1 r0 + Γ2 (r1 − r0)``.  Every column the simulator returns is
``y = C_y x + D_y r + D_ẏ ṙ`` (:func:`output_rows`).

Each function takes one model (:class:`bumplib.LinearModel`) or a stack of B models of one
system (:class:`bumplib.stacks.ModelStack`): the same attributes (``M``, ``C``, ``K``,
``B_r``, ``B_rdot``, ``coordinates``, ``inputs``, ``outputs``, ``solve_mass``) with a leading
batch axis, and the results get that axis too.
"""
from __future__ import annotations

import numpy as np
import scipy.linalg as sla

from .blas import blas_threads


def state_matrix(model) -> np.ndarray:
    """``A = [[0, I], [−M⁻¹K, −M⁻¹C]]`` (2n, 2n), or (B, 2n, 2n) for a stack."""
    n = len(model.coordinates)
    A = np.zeros(np.shape(model.M)[:-2] + (2 * n, 2 * n))
    A[..., :n, n:] = np.eye(n)
    A[..., n:, :n] = -model.solve_mass(model.K)
    A[..., n:, n:] = -model.solve_mass(model.C)
    return A


def state_space(model):
    """``A, B`` of the continuous state equation and ``E = M⁻¹B_rdot`` (see module doc)."""
    E = model.solve_mass(model.B_rdot)
    B = np.concatenate([E, model.solve_mass(model.B_r - model.C @ E)], axis=-2)
    return state_matrix(model), B, E


def foh_matrices(A, B, h):
    """``Φ, Γ1, Γ2`` with ``x(t+h) = Φ x + Γ1 r0 + Γ2 (r1 − r0)`` for r linear over h.

    One matrix exponential of the augmented matrix ``[[A h, B h, 0], [0, 0, I], [0, 0, 0]]``
    (of each model, for stacked A (B, ns, ns) and B (B, ns, m)).
    """
    ns, m = np.shape(B)[-2:]
    Z = np.zeros(np.shape(A)[:-2] + (ns + 2 * m, ns + 2 * m))
    Z[..., :ns, :ns] = A * h
    Z[..., :ns, ns:ns + m] = B * h
    Z[..., ns:ns + m, ns + m:] = np.eye(m)
    with blas_threads(1):           # small matrices (many, for a stack): no BLAS threads
        F = sla.expm(Z)
    return F[..., :ns, :ns], F[..., :ns, ns:ns + m], F[..., :ns, ns + m:]


class Discretisation:
    """FOH matrices of one model (or a stack) for one dt, with a cache for odd sub-steps."""

    def __init__(self, model, dt: float):
        # (no reference back to the model: it caches this, and a cycle would keep a
        # stack of models with its plans alive until the garbage collector runs)
        self.dt = dt
        self.A, self.B, self.E = state_space(model)
        self.Phi, self.G1, self.G2 = foh_matrices(self.A, self.B, dt)
        self._sub = {}

    def sub(self, h):
        """``Φ, Γ1, Γ2`` for a sub-step h < dt (a knot between grid times), cached."""
        key = round(h, 13)
        if key not in self._sub:
            self._sub[key] = foh_matrices(self.A, self.B, h)
        return self._sub[key]


def discretise(model, dt: float) -> Discretisation:
    """The model's FOH matrices for dt, cached on the (immutable) model itself."""
    return model.cached(("discretisation", float(dt)), lambda: Discretisation(model, dt))


# -- columns as rows on (x, r, ṙ) -------------------------------------------------------------
def column_names(model) -> list:
    """Every column :func:`bumplib.simulate` can return, in its default order."""
    cols = []
    for name in model.coordinates:
        cols += [name, name + "_dot", name + "_ddot"]
    return cols + list(model.inputs) + list(model.outputs)


def output_names(outputs, what: str = "outputs"):
    """``outputs`` as a list of column names: one name (a str) is a list of one; None stays
    None.  Anything else must be an iterable of str."""
    if outputs is None or isinstance(outputs, str):
        return outputs if outputs is None else [outputs]
    try:
        names = list(outputs)
    except TypeError:
        raise TypeError(f"{what} must be a column name or a list of them, got "
                        f"{type(outputs).__name__}") from None
    bad = [o for o in names if not isinstance(o, str)]
    if bad:
        raise TypeError(f"{what} must be column names (str); got {bad!r}")
    return names


def requested_columns(model, outputs) -> list:
    """The columns a batch computes: ``outputs`` checked against :func:`column_names`
    (at least one, each known)."""
    cols = output_names(outputs)
    if cols is None:
        raise ValueError("name the output columns to compute, e.g. outputs=['Z_ddot']")
    allowed = column_names(model)
    unknown = [c for c in cols if c not in allowed]
    if unknown:
        raise KeyError(f"unknown output(s) {unknown}; available: {allowed}")
    if not cols:
        raise ValueError("ask for at least one output column")
    return cols


def _through(row, G):
    """``Σ_i row_i G_ik``: a row over one group times that group's rows on (x, r, ṙ)."""
    return G.T @ row if G.ndim == 2 else np.einsum("bi,bik->bk", row, G)


def output_rows(model, columns, E=None):
    """``C_y (p, 2n), D_y (p, m), D_ẏ (p, m)`` with ``y = C_y x + D_y r + D_ẏ ṙ`` per column
    (with a leading batch axis for a stack).

    ``x = [q, q̇ − E r]`` is the simulator's state (module doc); unknown names raise KeyError.
    """
    n, m = len(model.coordinates), len(model.inputs)
    lead = np.shape(model.M)[:-2]
    if E is None:
        E = model.solve_mass(model.B_rdot)
    Minv = model.solve_mass

    def fixed(a):                               # the same rows for every model of a stack
        return np.broadcast_to(a, lead + a.shape)
    In, Im = np.eye(n), np.eye(m)
    Zn, Znm = np.zeros((n, n)), np.zeros((n, m))
    groups = {  # group -> (rows on x, rows on r, rows on ṙ)
        "q": (fixed(np.hstack([In, Zn])), fixed(Znm), fixed(Znm)),
        "q_dot": (fixed(np.hstack([Zn, In])), E, fixed(Znm)),
        "q_ddot": (np.concatenate([-Minv(model.K), -Minv(model.C)], axis=-1),
                   Minv(model.B_r - model.C @ E), E),
        "r": (fixed(np.zeros((m, 2 * n))), fixed(Im), fixed(np.zeros((m, m)))),
        "r_dot": (fixed(np.zeros((m, 2 * n))), fixed(np.zeros((m, m))), fixed(Im)),
    }
    p = len(columns)
    Cy, Dy, Dd = (np.zeros(lead + (p, k)) for k in (2 * n, m, m))
    suffix = {"": "q", "_dot": "q_dot", "_ddot": "q_ddot"}
    for c, col in enumerate(columns):
        rows = None
        for sfx, g in sorted(suffix.items(), key=lambda kv: -len(kv[0])):
            base = col[:len(col) - len(sfx)] if sfx else col
            if (not sfx or col.endswith(sfx)) and base in model.coordinates:
                i = model.coordinates.index(base)
                rows = tuple(a[..., i, :] for a in groups[g])
                break
        if rows is None and col in model.inputs:
            j = model.inputs.index(col)
            rows = tuple(a[..., j, :] for a in groups["r"])
        if rows is None and col in model.outputs:
            out = model.outputs[col]
            rows = tuple(sum(_through(row, groups[g][k]) for g, row in out.rows.items())
                         for k in range(3))
        if rows is None:
            raise KeyError(f"unknown output {col!r}; available: {column_names(model)}")
        Cy[..., c, :], Dy[..., c, :], Dd[..., c, :] = rows
    return Cy, Dy, Dd


__all__ = ["Discretisation", "column_names", "discretise", "foh_matrices", "output_names",
           "output_rows", "requested_columns", "state_matrix", "state_space"]
