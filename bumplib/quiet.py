"""Quiet blocks: reduce a road sweep without evaluating the blocks that cannot matter.

Over bumps most of a run is free decay: in a block of L grid times where no wheel meets a
bump (a *quiet* block — no stored road row, no kink or step, no ṙ term), every output is
the free response y_(kL+j) = C Φ^j c_k of the block's carry c_k.  In modal coordinates,
Φ = V Λ V⁻¹ with |λ_i| ≤ 1 and ξ = V⁻¹ c_k, so for every j ≥ 0

    |C_q Φ^j c_k| = |Σ_i (C V)_qi λ_i^j ξ_i| ≤ Σ_i |(C V)_qi| |ξ_i| =: e_q(c_k),

the modal envelope of the block: one (ns × ns) product per block instead of L outputs.
:func:`reduce_rows` evaluates every *active* block exactly (as :func:`bumplib.scan.
scan_outputs` does), takes the running peak, max and min of each road from them, and then
evaluates only the quiet blocks whose envelope exceeds them — the others cannot change the
result.  Sums of squares (``rms``) of a quiet block need no samples at all:
Σ_j (C_q Φ^j c)² = cᵀ G_q c with G_q = P_q P_qᵀ (P_q the block's free-response rows).  The
die-out time (the last sample above a fraction of the peak) needs only the blocks whose
envelope exceeds that fraction.  Every reduced value equals the dense evaluation to
rounding (the tests check 1e-10 against the reference loop).

When it does not apply, :func:`modal_envelope` returns None and the sweep evaluates every
block (the dense path): an eigenvalue with |λ| > 1 (an unstable model: no decaying
envelope), or eigenvectors whose condition number (columns of unit length) exceeds
:data:`COND_LIMIT` = 1e6 — a defective (non-diagonalisable) Φ, such as a critically damped
mode, has a numerically singular V, and an ill-conditioned V makes ξ inaccurate.  Below
the limit the envelope is computed to about 1e-9 relative; it is enlarged by
:data:`SLACK` = 1e-6 (plus an absolute term for the rounding of ξ) before any block is
skipped, so a skipped block is below the running value with a wide margin.
"""
from __future__ import annotations

import numpy as np

from .blas import blas_threads
from .grid_road import GridRoad
from .scan import add_road_terms, rows_state
from .scan_plan import ScanPlan

#: largest condition number of the unit-column eigenvector matrix for the modal envelope
COND_LIMIT = 1e6
#: relative enlargement of the envelope before a block is skipped
SLACK = 1e-6
#: the statistics :func:`reduce_rows` gives per column (die-out as ("over", fraction))
STATS = ("peak", "max", "min", "sumsq")


class Envelope:
    """Bound of the free response from block carries: :meth:`of` (n, ns) -> (n, p)."""

    def __init__(self, Vinv, W):
        self.re = np.ascontiguousarray(Vinv.real.T)
        self.im = np.ascontiguousarray(Vinv.imag.T)
        self.W = np.ascontiguousarray(W.T)                    # (ns, p): |C V|ᵀ
        eps = np.finfo(float).eps
        # rounding of ξ: |δξ_i| ≲ ns eps ‖V⁻¹‖∞ ‖c‖∞ per mode (×10 margin)
        self.abs_per_c = 10 * Vinv.shape[0] * eps * np.abs(Vinv).sum(axis=1).max() * \
            W.sum(axis=1)                                     # (p,)

    def of(self, c):
        xi = np.hypot(c @ self.re, c @ self.im)               # |ξ_i| (n, ns)
        e = xi @ self.W
        return e * (1 + SLACK) + np.abs(c).max(axis=1)[:, None] * self.abs_per_c


def modal_envelope(plan: ScanPlan):
    """The :class:`Envelope` of a one-model plan, or None where it does not apply
    (|λ| > 1, or eigenvector condition number > :data:`COND_LIMIT`; see the module doc).

    A real Φ has its complex modes in conjugate pairs, whose |ξ| and |(C V)_q| are equal:
    one mode of each pair is kept, with twice the weight."""
    cached = getattr(plan, "_envelope", False)
    if cached is not False:
        return cached
    env = None
    lam, V = np.linalg.eig(plan.Phi[0])
    if np.all(np.isfinite(lam)) and np.abs(lam).max() <= 1.0:
        V = V / np.linalg.norm(V, axis=0)
        cond = np.linalg.cond(V)
        if np.isfinite(cond) and cond <= COND_LIMIT:
            keep = lam.imag >= 0
            weight = np.where(lam.imag > 0, 2.0, 1.0)[keep]
            # the pairs' partners must be there (numpy returns exact conjugates)
            if np.count_nonzero(lam.imag > 0) == np.count_nonzero(lam.imag < 0):
                env = Envelope(np.linalg.inv(V)[keep], np.abs(plan.Cy[0] @ V[:, keep]) *
                               weight)
    plan._envelope = env
    return env


def applies(plan: ScanPlan, road: GridRoad) -> bool:
    """True when :func:`reduce_rows` can reduce this batch: one model whose envelope
    exists, roads held as block rows of the plan's block length."""
    return (plan.Mb == 1 and road.rows is not None and road.rows.L == plan.L
            and modal_envelope(plan) is not None)


def reduce_rows(plan: ScanPlan, road: GridRoad, wants, z0=None) -> list:
    """Statistics per column of a batch of B roads, evaluating only the blocks that matter.

    ``wants``: one tuple per column of the plan, naming what to compute: ``"peak"`` (max
    |y|), ``"max"``, ``"min"``, ``"sumsq"`` (Σ y² over the N+1 samples) and
    ``("over", f)`` (index of the last sample with |y| > f · peak, −1 if none; needs
    ``"peak"``).  Returns one dict per column, ``{want: (B,) array}``.  Needs
    :func:`applies`.  Runs with one BLAS thread, as :func:`bumplib.scan.scan_outputs`.
    """
    with blas_threads(1):
        return _reduce_rows(plan, road, wants, z0)


def _reduce_rows(plan, road, wants, z0):
    B, N1, _ = road.shape
    L, p = plan.L, plan.p
    env = modal_envelope(plan)
    state = rows_state(plan, road, z0)
    nb = state.nb
    cb = state.C.reshape(B * nb, -1)
    act = _active_blocks(state, road, B, nb, L)
    akey = np.flatnonzero(act.reshape(-1))
    ab, ak = np.divmod(akey, nb)
    Ya = np.empty((p, akey.size, L))
    for q in range(p):
        np.matmul(cb[akey], plan.P_out[q], out=Ya[q])
    where = np.empty(B * nb, np.intp)         # block (b, k) -> its row in Ya
    where[akey] = np.arange(akey.size)
    add_road_terms(Ya, lambda b, k: where[b * nb + k], plan, state, 0, B)
    valid = N1 - (nb - 1) * L              # samples of the last block inside the run
    last = ak == nb - 1
    starts = np.searchsorted(akey, np.arange(B) * nb)      # block 0 of every road is active
    qkey = np.flatnonzero(~act.reshape(-1))
    qb = qkey // nb
    E = env.of(cb[qkey]) if qkey.size else np.zeros((0, p))
    out = []
    for q in range(p):
        want = wants[q]
        y = Ya[q]
        res = {}
        hi, lo = y.max(axis=1), y.min(axis=1)
        hi[last] = y[last, :valid].max(axis=1)
        lo[last] = y[last, :valid].min(axis=1)
        rmax = np.maximum.reduceat(hi, starts)
        rmin = np.minimum.reduceat(lo, starts)
        need = np.zeros(qkey.size, bool)
        if "max" in want:
            need |= E[:, q] > rmax[qb]
        if "min" in want:
            need |= -E[:, q] < rmin[qb]
        peak_wanted = "peak" in want or any(isinstance(w, tuple) for w in want)
        if peak_wanted:
            need |= E[:, q] > np.maximum(rmax, -rmin)[qb]
        if need.any():                     # quiet blocks that may hold a new extreme
            yq = cb[qkey[need]] @ plan.P_out[q]
            np.maximum.at(rmax, qb[need], yq.max(axis=1))
            np.minimum.at(rmin, qb[need], yq.min(axis=1))
        res["max"], res["min"] = rmax, rmin
        peak = np.maximum(rmax, -rmin) + 0.0
        res["peak"] = peak
        if "sumsq" in want:
            sq = np.einsum("bl,bl->b", y, y)
            sq[last] = np.einsum("bl,bl->b", y[last, :valid], y[last, :valid])
            total = np.add.reduceat(sq, starts)
            if qkey.size:                  # quiet blocks: cᵀ (P Pᵀ) c, no samples
                c = cb[qkey]
                G = plan.P_out[q] @ plan.P_out[q].T
                total += np.bincount(qb, weights=np.einsum("bi,bi->b", c @ G, c),
                                     minlength=B)
            res["sumsq"] = total
        for w in want:
            if isinstance(w, tuple):
                res[w] = _last_over(w[1] * peak, y, ab, ak, last, valid, cb, qkey, qb,
                                    E[:, q], plan.P_out[q], B, nb, L)
        out.append(res)
    return out


def _active_blocks(state, road, B, nb, L):
    """(B, nb) True where a block needs its exact evaluation: it holds a stored road row,
    a kick or a ṙ term (or is next to a row, for the ṙ central differences); block 0 and
    the last block (it runs past t_N) always."""
    rows = state.rows
    act = np.zeros((B, nb), bool)
    act[:, 0] = act[:, nb - 1] = True
    act[rows.road, rows.block] = True
    ev = road.events
    if ev["k"].size:
        act[ev["road"], ev["k"] // L] = True
    if state.rdot is not None:
        act[rows.road, np.maximum(rows.block - 1, 0)] = True
        act[rows.road, np.minimum(rows.block + 1, nb - 1)] = True
        rb, rk, _ = state.rdot
        act[rb, rk // L] = True
    return act


def _last_over(thr, y, ab, ak, last, valid, cb, qkey, qb, e, P, B, nb, L):
    """Per road: index of the last sample with |y| > thr (−1 if none), from the active
    blocks' outputs y and the quiet blocks whose envelope e exceeds thr."""
    best = np.full(B, -1)
    a = np.abs(y)
    a[last, valid:] = 0.0
    over = a > thr[ab][:, None]
    hit = over.any(axis=1)
    j = L - 1 - np.argmax(over[:, ::-1], axis=1)
    np.maximum.at(best, ab[hit], (ak * L + j)[hit])
    cand = e > thr[qb]
    if cand.any():
        yq = np.abs(cb[qkey[cand]] @ P)
        over = yq > thr[qb[cand]][:, None]
        hit = over.any(axis=1)
        j = L - 1 - np.argmax(over[:, ::-1], axis=1)
        np.maximum.at(best, qb[cand][hit], ((qkey[cand] % nb) * L + j)[hit])
    return best


__all__ = ["COND_LIMIT", "Envelope", "SLACK", "STATS", "applies", "modal_envelope",
           "reduce_rows"]
