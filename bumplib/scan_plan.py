"""The scan plan: every matrix the blocked evaluation needs, for one model or a stack.

With s_k the road just after t_k (right limit), a road linear over [t_k, t_k+1] gives
u_k = G1 s_k + G2 (s_k+1 − s_k).  The shifted state z_k = x_k − G2 s_k then obeys a
recursion with ONE road sample per step,

    z_k+1 = Φ z_k + Ĝ s_k + δ_k,     Ĝ = Φ G2 + G1 − G2,

where δ_k is non-zero only in the few intervals holding a knot strictly inside them or a
step at their end (exact corrections from the kinks and jumps, see
:meth:`ScanPlan.event_forcing`).  Every column (coordinates, rates, accelerations, inputs,
named outputs) is y_k = C_y x_k + D_y s_k + D_ẏ ṙ_k.  Over a block of L steps, y is one
matrix product of the block's L road samples with a fixed block-Toeplitz matrix (the impulse
response C_y Φ^j Ĝ), plus the free response C_y Φ^j z_bL of the carried state; the carries
obey z_(b+1)L = Φ^L z_bL + w_b, a scan of N/L steps.  :class:`ScanPlan` holds those matrices;
:mod:`bumplib.scan` runs the scan.
"""
from __future__ import annotations

import math

import numpy as np

from .discretisation import discretise, foh_matrices, output_rows


def matrix_powers(F, count):
    """``F^0 … F^(count−1)`` stacked on axis −3: F (…, n, n) -> (…, count, n, n)."""
    n = F.shape[-1]
    out = np.empty(F.shape[:-2] + (count, n, n))
    out[..., 0, :, :] = np.eye(n)
    for j in range(1, count):
        out[..., j, :, :] = out[..., j - 1, :, :] @ F
    return out


_SCAN_CACHE: dict = {}



class ScanPlan:
    """Matrices for evaluating chosen columns L steps at a time, for one or many models.

    Built from stacked (M_, …) discretisations so a sweep over parameter sets shares every
    matrix product.  :meth:`for_model` builds (and caches) the plan of a model or a
    :class:`~bumplib.stacks.ModelStack` for columns named as in
    :func:`~bumplib.discretisation.column_names`.
    """

    def __init__(self, A, B, Phi, G1, G2, Cy, Dy, Dd, dt, block):
        A, B, Phi, G1, G2, Cy, Dy, Dd = (np.asarray(a, float) for a in
                                         (A, B, Phi, G1, G2, Cy, Dy, Dd))
        if Phi.ndim == 2:
            A, B, Phi, G1, G2, Cy, Dy, Dd = (a[None] for a in (A, B, Phi, G1, G2, Cy, Dy, Dd))
        Mb, ns, m = B.shape
        p = Cy.shape[1]
        L = int(block)
        self.dt, self.L, self.ns, self.m, self.p, self.Mb = float(dt), L, ns, m, p, Mb
        self.A, self.B, self.Phi, self.G1, self.G2 = A, B, Phi, G1, G2
        self.Cy, self.Dy, self.Dd = Cy, Dy, Dd
        self.Ghat = Phi @ G2 + G1 - G2
        Fp = matrix_powers(Phi, L + 1)                           # (Mb, L+1, ns, ns)
        self.Fp = Fp
        self.PhiL = np.ascontiguousarray(Fp[:, L])
        self.PhiL0 = np.ascontiguousarray(Fp[0, L])   # one object: linear_scan caches on it
        # (Φ^(L−1−i))ᵀ for i = 0..L−1: carries of state kicks
        self.FpT_rev0 = np.ascontiguousarray(np.swapaxes(Fp[0, L - 1::-1], -1, -2))
        CF = Cy[:, None] @ Fp[:, :L]                             # (Mb, L, p, ns): C Φ^j
        H = CF @ self.Ghat[:, None]                              # (Mb, L, p, m):  C Φ^j Ĝ
        # block Toeplitz by one gather: input i -> output j uses d = j − 1 − i (j > i)
        ii, jj = np.meshgrid(np.arange(L), np.arange(L), indexing="ij")
        d_idx = jj - 1 - ii
        lower = d_idx >= 0
        Hg = H[:, np.where(lower, d_idx, 0)]                     # (Mb, i, j, p, m)
        Hg[:, ~lower] = 0.0
        ar = np.arange(L)
        diag = np.swapaxes(Cy @ G2 + Dy, -1, -2)                 # (Mb, m, p)
        Hg[:, ar, ar] = np.swapaxes(diag, -1, -2)[:, None]       # (p, m) blocks
        # ṙ_k = (s_k+1 − s_k−1) / (2 dt) on the grid (GridRoad.rdot_terms adds the rest)
        half = np.swapaxes(Dd / (2 * dt), -1, -2)                # (Mb, m, p)
        Hg[:, ar[1:], ar[:-1]] += (Dd / (2 * dt))[:, None]       # input i -> output i − 1
        Hg[:, ar[:-1], ar[1:]] -= (Dd / (2 * dt))[:, None]       # input i -> output i + 1
        self.half_T = half
        # carry inputs: rows i = (Φ^(L−1−i) Ĝ)ᵀ
        W = Fp[:, L - 1::-1] @ self.Ghat[:, None]                # (Mb, L, ns, m)
        if Mb == 1:
            T = np.transpose(Hg, (0, 1, 4, 2, 3))                # (1, i, m, j, p)
            self.T_im = np.ascontiguousarray(T).reshape(1, L * m, L * p)   # rows (i, input)
            # per input wheel: rows = position i, columns = (output position j, p)
            self.Tw = np.ascontiguousarray(np.transpose(Hg, (0, 4, 1, 2, 3))).reshape(
                1, m, L, L * p)
            self.Wcw = np.ascontiguousarray(np.moveaxis(W, 3, 1))        # (1, m, L, ns)
            self.Wc_im = np.swapaxes(W, -1, -2).reshape(1, L * m, ns)
        else:    # one road, many models: per wheel, all models side by side in columns
            self.T_wide = np.ascontiguousarray(np.transpose(Hg, (4, 1, 0, 2, 3))).reshape(
                m, L, Mb * L * p)
            self.W_wide = np.ascontiguousarray(np.transpose(W, (3, 1, 0, 2))).reshape(
                m, L, Mb * ns)
        # free response of a carry: columns j = (C Φ^j)ᵀ
        self.P = np.moveaxis(np.swapaxes(CF, -1, -2), 1, 2).reshape(Mb, ns, L * p)
        # response inside a block to a state kick δ at position i: (C Φ^(j−1−i))ᵀ, j > i
        self._CFt = np.swapaxes(CF, -1, -2)                      # (Mb, L, ns, p)
        self._d_idx, self._Q = d_idx, None
        # Taylor terms A^j B for the event forcing (exact sub-interval integrals)
        self.taylor = self._taylor_terms(A, B, dt)

    @property
    def Q(self):
        """(Mb, L, ns, L p): outputs j > i of a state kick at block position i (lazy)."""
        if self._Q is None:
            d_idx = self._d_idx
            lower = d_idx >= 0
            Qg = self._CFt[:, np.where(lower, d_idx, 0)]             # (Mb, i, j, ns, p)
            Qg[:, ~lower] = 0.0
            self._Q = np.ascontiguousarray(np.transpose(Qg, (0, 1, 3, 2, 4))).reshape(
                self.Mb, self.L, self.ns, self.L * self.p)
        return self._Q

    @property
    def kick_rows(self):
        """(L, ns, ns + p L) for one model: a state kick δ at block position i, times row i,
        gives its carry (Φ^(L−1−i) δ)ᵀ and its outputs C_q Φ^(j−1−i) δ at the positions
        j > i of its block, columns (q, j) as in :attr:`rows_T` (lazy)."""
        if getattr(self, "_kick_rows", None) is None:
            L, p, ns = self.L, self.p, self.ns
            K = np.empty((L, ns, ns + p * L))
            K[:, :, :ns] = self.FpT_rev0
            K[:, :, ns:] = self.Q[0].reshape(L, ns, L, p).transpose(0, 1, 3, 2).reshape(
                L, ns, p * L)                                          # (j, q) -> (q, j)
            self._kick_rows = K
        return self._kick_rows

    @property
    def rows_T(self):
        """Per input: (m, L, p L) block outputs (one contiguous L-column group per output
        column) and (m, L, ns) the block's carry, for roads held as block rows."""
        if getattr(self, "_rows_T", None) is None:
            L, p, m = self.L, self.p, self.m
            Tq = self.Tw[0].reshape(m, L, L, p).transpose(0, 1, 3, 2).reshape(m, L, p * L)
            self._rows_T = (np.ascontiguousarray(Tq), np.ascontiguousarray(self.Wcw[0]))
        return self._rows_T

    @property
    def P_out(self):
        """(p, ns, L): :attr:`P` of the one model per output column (free response C_q Φ^j)."""
        if getattr(self, "_P_out", None) is None:
            L, p = self.L, self.p
            self._P_out = np.ascontiguousarray(
                self.P[0].reshape(self.ns, L, p).transpose(2, 0, 1))
        return self._P_out

    @staticmethod
    def _taylor_terms(A, B, dt, max_terms=40):
        """``A^j B`` for j < J, J where the terms (dt^j / j!) have died out; None if slow.

        The sub-interval integrals are power series in h ≤ dt with these terms; if they do
        not fall below 1e-18 of the leading one within ``max_terms`` (a very stiff model
        or a long dt), the events fall back to one matrix exponential each.
        """
        AB = [B]
        scale = np.max(np.abs(B)) or 1.0
        small = 0
        coef = 1.0
        for j in range(1, max_terms):
            AB.append(A @ AB[-1])
            coef *= dt / (j + 1)
            if np.max(np.abs(AB[-1])) * coef * dt ** 0 <= 1e-18 * scale:
                small += 1
                if small >= 3:
                    return np.stack(AB, axis=1)
            else:
                small = 0
        return None

    @classmethod
    def for_model(cls, model, dt, columns=None, block=None) -> "ScanPlan":
        """The plan of a model (or a stack) for these columns (``None``: the state x
        itself), cached on the model.  The key holds the names, so renamed coordinates
        cannot hit a plan built for others; :meth:`LinearModel.add_output` drops the
        model's plans."""
        key = ("plan", float(dt), None if columns is None else tuple(columns),
               tuple(model.coordinates), tuple(model.inputs), block)

        def build():
            disc = discretise(model, dt)
            if columns is None:
                ns, m = disc.B.shape[-2:]
                lead = disc.B.shape[:-2]
                Cy = np.broadcast_to(np.eye(ns), lead + (ns, ns))
                Dy = Dd = np.zeros(lead + (ns, m))
            else:
                Cy, Dy, Dd = output_rows(model, columns, disc.E)
            return cls(disc.A, disc.B, disc.Phi, disc.G1, disc.G2, Cy, Dy, Dd, dt,
                       block or default_block(Cy.shape[-2]))
        return model.cached(key, build)

    def take(self, models) -> "ScanPlan":
        """The plan of some of the models of a stacked plan (an index array)."""
        if len(models) == self.Mb:
            return self
        return ScanPlan(self.A[models], self.B[models], self.Phi[models], self.G1[models],
                        self.G2[models], self.Cy[models], self.Dy[models], self.Dd[models],
                        self.dt, self.L)

    def event_forcing(self, h, inputs, dslope, djump, model_index=None):
        """δ (E, ns): exact forcing of kinks/jumps at time h before their interval's end.

        With Γ1(h) = ∫_0^h e^{Aσ} B dσ and R(h) = ∫_0^h e^{Aσ} B (h − σ) dσ
        (so G1 = Γ1(dt), G2 = R(dt)/dt), a slope change Δ at h adds (R(h) − R(dt) h/dt) Δ and
        a jump Δ adds (Γ1(h) − R(dt)/dt) Δ to what the regular grid formula already contains.
        """
        dt = self.dt
        mi = np.zeros(len(h), int) if model_index is None else model_index
        if self.taylor is not None:
            J = self.taylor.shape[1]
            pw = np.arange(J)
            fact1 = np.array([math.factorial(j + 1) for j in pw], float)
            fact2 = fact1 * (pw + 2)
            hp = np.cumprod(np.broadcast_to(h[:, None], (len(h), J + 1)), axis=1)  # h^1..
            dtp = dt ** (pw + 1)
            ck = (hp[:, 1:] - dtp * h[:, None]) / fact2
            cj = hp[:, :-1] / fact1 - dtp / fact2
            coef = ck * dslope[:, None] + cj * djump[:, None]        # (E, J)
            if self.Mb == 1:                                         # per input: no gather
                out = np.empty((len(h), self.ns))
                for j in range(self.m):
                    sel = inputs == j
                    if sel.any():
                        out[sel] = coef[sel] @ self.taylor[0, :, :, j]
                return out
            ABj = self.taylor[mi, :, :, inputs]                      # (E, J, ns)
            return np.einsum("ej,ejn->en", coef, ABj)
        out = np.empty((len(h), self.ns))                           # large ‖A dt‖: expm
        R_dt = self.G2 * dt
        for e in range(len(h)):
            b, j = mi[e], inputs[e]
            if h[e] > 0:
                _, g1, g2 = foh_matrices(self.A[b], self.B[b], h[e])
            else:
                g1 = g2 = np.zeros((self.ns, self.m))
            out[e] = ((g2 * h[e] - R_dt[b] * h[e] / dt)[:, j] * dslope[e]
                      + (g1 - R_dt[b] / dt)[:, j] * djump[e])
        return out


def default_block(p: int) -> int:
    """Block length: longer blocks amortise Python, but cost grows with outputs × L."""
    return 64 if p <= 8 else 16



__all__ = ["ScanPlan", "default_block", "matrix_powers"]
