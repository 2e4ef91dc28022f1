"""The blocked scan: the exact first-order-hold recursion evaluated L steps per product.

:func:`linear_scan` runs ``x_{k+1} = F x_k + w_k`` for a batch, ``block`` steps per matrix
product; :func:`scan_outputs` evaluates chosen columns of a model (or a stack of models) over
a :class:`~bumplib.grid_road.GridRoad` (one road, a batch of roads, or roads held as
:class:`~bumplib.grid_road.BlockRows`) with the matrices of a
:class:`~bumplib.scan_plan.ScanPlan` (its module doc derives the recursion).  Python then
runs O(N/L) small steps instead of O(N), a batch of roads or models shares every matrix
product, the kinks and steps between grid points enter as sparse exact state kicks, and the
road part of every flat block is skipped.  Everything here equals the plain one-step loop
(:func:`bumplib.simulation.recursion_reference`) to rounding; the tests check 1e-10.
"""
from __future__ import annotations

import math
import threading

import numpy as np

from .blas import blas_threads
from .grid_road import GridRoad
from .scan_plan import ScanPlan, matrix_powers

_SCAN_CACHE: dict = {}


def _scan_matrices(F, L):
    """Block matrices of ``linear_scan`` for F (cached while F is alive and unchanged)."""
    key = (id(F), F.shape, L)
    hit = _SCAN_CACHE.get(key)
    if hit is not None and hit[0] is F and np.array_equal(hit[1], F):
        return hit[2]
    n = F.shape[-1]
    Fp = matrix_powers(F, L + 1)                              # (…, L+1, n, n): F^0..F^L
    FpT = np.swapaxes(Fp, -1, -2)
    # carry inputs: c_{b+1} = F^L c_b + Σ_i F^(L−1−i) w_{bL+i}
    Wc = FpT[..., L - 1::-1, :, :].reshape(FpT.shape[:-3] + (L * n, n))
    # inside a block: x_{bL+j} = F^j c_b + Σ_{i<j} F^(j−1−i) w_{bL+i},  j = 1..L
    T = np.zeros(FpT.shape[:-3] + (L, n, L, n))
    for j in range(1, L + 1):
        for i in range(j):
            T[..., i, :, j - 1, :] = FpT[..., j - 1 - i, :, :]
    T = T.reshape(T.shape[:-4] + (L * n, L * n))
    P = np.moveaxis(FpT[..., 1:, :, :], -3, -2).reshape(FpT.shape[:-3] + (n, L * n))
    out = (np.ascontiguousarray(Fp[..., L, :, :]), Wc, T, P)
    if len(_SCAN_CACHE) > 32:
        _SCAN_CACHE.clear()
    _SCAN_CACHE[key] = (F, F.copy(), out)
    return out


def linear_scan(F, w, x0, block: int = 16, loop_below: int = 48):
    """All states of ``x_{k+1} = F x_k + w_k`` for a batch, blocked (exact up to rounding).

    Parameters
    ----------
    F : array (n, n), or (B, n, n) for one transition matrix per batch member
    w : array (B, K, n) inputs;  x0 : array (B, n)

    Returns array (B, K+1, n).  Short scans run a plain loop over k (one matrix product
    per step for the whole batch); long ones do ``block`` steps per matrix product with the
    powers of F and recurse on the block carries.
    """
    B, K, n = w.shape
    shared = F.ndim == 2
    if K <= loop_below:
        x = np.empty((B, K + 1, n))
        x[:, 0] = x0
        Ft = np.swapaxes(F, -1, -2)
        for k in range(K):
            if shared:
                x[:, k + 1] = x[:, k] @ Ft + w[:, k]
            else:
                x[:, k + 1] = (x[:, k, None, :] @ Ft)[:, 0] + w[:, k]
        return x
    L = block
    nb = -(-K // L)
    wp = np.zeros((B, nb * L, n))
    wp[:, :K] = w
    FL, Wc, T, P = _scan_matrices(F, L)
    wb = wp.reshape(B, nb, L * n)
    c = linear_scan(FL, wb @ Wc, x0, block, loop_below)       # (B, nb+1, n)
    xs = wb @ T + c[:, :nb] @ P
    out = np.empty((B, K + 1, n))
    out[:, 0] = x0
    out[:, 1:] = xs.reshape(B, nb * L, n)[:, :K]
    return out


def recursion(Phi, u, x0):
    """``x_{k+1} = Φ x_k + u_k`` for k = 0..N−1 (all states; shape (N+1, 2n)), blocked.

    Same result as :func:`recursion_reference` (the plain loop) up to rounding.
    """
    u = np.asarray(u, float)
    return linear_scan(np.asarray(Phi, float), u[None], np.asarray(x0, float)[None])[0]


def scan_outputs(plan: ScanPlan, road: GridRoad, z0=None, skip_flat: bool = True, out=None,
                 consume=None, cache_bytes: float = 3e6):
    """Columns y (B, N+1, p) of the blocked recursion for a batch of roads or models.

    Either ``plan`` holds one model and ``road`` B roads, or ``plan`` holds B models and
    ``road`` one road.  ``z0`` (B, ns) is the shifted initial state x0 − G2 s_0
    (:func:`shifted_state`; default: rest at equilibrium).  ``skip_flat`` skips the road
    part of every (block, wheel) whose road samples are all zero — a flat road between
    bumps contributes nothing, exactly.  Runs with one BLAS thread (the products are small;
    for parallelism use processes, as :func:`bumplib.sweep` does).  ``out``: a work array
    to reuse (the result is then a view of it).  ``consume(b0, b1, y)``: called with the
    outputs of roads b0..b1−1 (a (b1 − b0, N+1, p) view, valid only during the call)
    instead of returning them — batches of roads held as block rows then keep each group's
    outputs (about ``cache_bytes``) in the CPU cache while they are reduced.
    """
    with blas_threads(1):
        return _scan_outputs(plan, road, z0, skip_flat, out, consume, cache_bytes)


def shifted_state(plan: ScanPlan, road: GridRoad, x0, n: int):
    """z0 = x0 − G2 s_0 for :func:`scan_outputs` from the initial ``[q, q̇]`` of an
    n-coordinate model: (2n,) for every case or (B, 2n), one row per case (the state uses
    v = q̇ − E r, r just after t_0); None (rest at equilibrium) stays None."""
    if x0 is None:
        return None
    B = max(road.shape[0], plan.Mb)
    x = np.asarray(x0, float)
    if x.shape not in ((2 * n,), (B, 2 * n)):
        raise ValueError(f"x0 must hold the 2n = {2 * n} initial values [q, q̇] (or one row "
                         f"per case, shape ({B}, {2 * n})); got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError("x0 contains NaN or inf; give finite initial values, or None for "
                         "rest")
    x0 = np.array(np.broadcast_to(x, (B, 2 * n)))
    E = plan.B[:, :n, :]                 # first block of B is E = M⁻¹ B_rdot
    s0 = road.s0
    x0[:, n:] -= np.einsum("bnm,bm->bn", np.broadcast_to(E, (x0.shape[0],) + E.shape[1:]),
                           np.broadcast_to(s0, (x0.shape[0], s0.shape[1])))
    G2 = np.broadcast_to(plan.G2, (x0.shape[0],) + plan.G2.shape[1:])
    return x0 - np.einsum("bnm,bm->bn", G2, np.broadcast_to(s0, (x0.shape[0], s0.shape[1])))


def _scan_outputs(plan: ScanPlan, road: GridRoad, z0=None, skip_flat: bool = True,
                  out=None, consume=None, cache_bytes: float = 3e6):
    """:func:`scan_outputs` (already with one BLAS thread)."""
    rows = road.rows
    if rows is not None and plan.Mb == 1 and rows.L == plan.L and skip_flat:
        return _scan_rows(plan, road, z0, out, consume, cache_bytes)
    if consume is not None:
        Y = _scan_outputs(plan, road, z0, skip_flat, out)
        consume(0, Y.shape[0], Y)
        return None
    s = road.s
    Bs, N1, m = s.shape
    Mb, L, p, ns = plan.Mb, plan.L, plan.p, plan.ns
    if Bs > 1 and Mb > 1:
        raise ValueError("scan_outputs: batch either roads or models, not both")
    B = max(Bs, Mb)
    N = N1 - 1
    nbf, nb = N1 // L, -(-N1 // L)
    s_w = np.moveaxis(s, 2, 1)                                 # (Bs, m, N1)
    if not s_w.flags.c_contiguous:
        s_w = np.ascontiguousarray(s_w)
    full = s_w[:, :, :nbf * L].reshape(Bs, m, nbf, L)          # a view, no copy
    tail = None
    if nb > nbf:                                               # last block: hold s_N
        tail = np.empty((Bs, m, L))
        tail[:, :, :N1 - nbf * L] = s_w[:, :, nbf * L:]
        tail[:, :, N1 - nbf * L:] = s_w[:, :, -1:]
    if z0 is None:
        z0 = -(s[:, 0] @ np.swapaxes(plan.G2[0], 0, 1)) if Mb == 1 else \
            -(plan.G2 @ s[0, 0])
    z0 = np.broadcast_to(np.asarray(z0, float), (B, ns))
    if skip_flat:                       # (road, input, block) holding a non-zero sample
        act = np.concatenate([full.any(axis=3)] + ([tail.any(axis=2)[:, :, None]]
                                                   if tail is not None else []), axis=2)
    else:
        act = np.ones((Bs, m, nb), bool)
    W = np.zeros((B, nb, ns))
    pieces = []
    if Bs == 1 and Mb == 1 and _all_inputs_at_once(act[0]):   # one product, all wheels
        rows = np.flatnonzero(act[0].any(axis=0))
        X = np.empty((rows.size, L * m))
        in_full = rows < nbf
        X[in_full] = np.ascontiguousarray(s[0, :nbf * L]).reshape(nbf, L * m)[rows[in_full]]
        if tail is not None and not in_full.all():
            X[~in_full] = np.swapaxes(tail[0], 0, 1).reshape(-1)
        zeros = np.zeros(rows.size, int)
        pieces.append((zeros, rows, X @ plan.T_im[0]))
        W[0, rows] += X @ plan.Wc_im[0]
        act = act[:, :0]                                 # done: skip the per-wheel loop
    for j in range(act.shape[1]):
        bb, kb = np.nonzero(act[:, j])
        if bb.size == 0:
            continue
        X = np.empty((bb.size, L))
        in_full = kb < nbf
        X[in_full] = full[bb[in_full], j, kb[in_full]]
        if tail is not None and not in_full.all():
            X[~in_full] = tail[bb[~in_full], j]
        if Mb == 1:
            pieces.append((bb, kb, X @ plan.Tw[0, j]))
            W[bb, kb] += X @ plan.Wcw[0, j]
        else:   # one road, many models: one wide product over all models' matrices
            Tj, Wj = plan.T_wide[j], plan.W_wide[j]
            pieces.append((slice(None), kb,
                           np.moveaxis((X @ Tj).reshape(kb.size, Mb, L * p), 1, 0)))
            W[:, kb] += np.moveaxis((X @ Wj).reshape(kb.size, Mb, ns), 1, 0)
    ev_Y = _event_kicks(plan, road, nb, W)
    F = plan.PhiL0 if Mb == 1 else plan.PhiL
    c = linear_scan(F, W, z0, loop_below=48 if B < 16 else 1 << 30)   # (B, nb+1, ns)
    if out is not None and out.shape == (B, nb, L * p):
        Y = np.matmul(c[:, :nb], plan.P[0] if Mb == 1 else plan.P, out=out)
    else:
        Y = c[:, :nb] @ (plan.P[0] if Mb == 1 else plan.P)          # (B, nb, L p)
    for bb, kb, piece in pieces:
        Y[bb, kb] += piece
    if ev_Y is not None:
        _add_kicks(Y, ev_Y, slice(None))
    Y = Y.reshape(B, nb * L, p)
    if np.any(plan.Dd):       # columns that feel the road rate directly (tyre forces, q̈_wheel)
        _rdot_columns(plan, road, Y.reshape(B, nb, L * p), s, nb, L, p, N, Mb)
    return Y[:, :N1]


def _all_inputs_at_once(act) -> bool:
    """One road, act (m, nb) its (input, block) pairs with a non-zero sample: True when one
    product over all inputs' samples does less work than one product per input.

    On a rough road every input is active in every block, and one product saves the
    per-input overhead; over separate bumps the wheels meet them at different times, and a
    joint product would multiply the zero samples of the wheels not on a bump.
    """
    return bool(act.any(axis=0).sum() * act.shape[0] <= 1.5 * act.sum())


def _scan_rows(plan: ScanPlan, road: GridRoad, z0=None, out=None, consume=None,
               cache_bytes: float = 3e6):
    """:func:`scan_outputs` for B roads held as :class:`BlockRows` (one model, no ṙ terms).

    Only the stored blocks enter the input products.  The carries are found for the whole
    batch, then the outputs a few roads at a time, so each group's outputs stay in the
    CPU cache (``cache_bytes``) while ``consume(b0, b1, y)`` reduces them (y: a (b1 − b0,
    N+1, p) view, each column contiguous).  Without ``consume``, the result is a (B, N+1,
    p) view of a (p, B, nb, L) array (``out`` to reuse one).
    """
    B, N1, m = road.shape
    L, p = plan.L, plan.p
    nb = -(-N1 // L)
    state = rows_state(plan, road, z0)
    cb = state.C.reshape(B * nb, -1)
    if consume is None:
        Y = out if out is not None and out.shape == (p, B, nb, L) else np.empty((p, B, nb, L))
    group = max(1, min(B, int(cache_bytes // (8 * p * nb * L))))
    for b0 in range(0, B, group):
        b1 = min(B, b0 + group)
        Yg = Y[:, b0:b1] if consume is None else _scratch("Yg", (p, b1 - b0, nb, L))
        Yt = Yg.reshape(p, (b1 - b0) * nb, L)
        for q in range(p):
            np.matmul(cb[b0 * nb:b1 * nb], plan.P_out[q], out=Yt[q])
        add_road_terms(Yt, lambda b, k, b0=b0: (b - b0) * nb + k, plan, state, b0, b1)
        if consume is not None:
            consume(b0, b1, np.moveaxis(Yg.reshape(p, b1 - b0, nb * L)[:, :, :N1], 0, 2))
    if consume is None:
        return np.moveaxis(Y.reshape(p, B, nb * L)[:, :, :N1], 0, 2)
    return None


class RowsState:
    """The carries of a batch of roads held as block rows, and the sparse terms that the
    outputs of the blocks still need (:func:`rows_state`, :func:`add_road_terms`)."""

    def __init__(self, **kw):
        self.__dict__.update(kw)


def rows_state(plan: ScanPlan, road: GridRoad, z0=None) -> RowsState:
    """Carries ``C`` (B, nb, ns) — the state at every block start, c_k+1 = Φ^L c_k + W_k —
    of B roads held as :class:`BlockRows`, with the kicks (between grid points) inside
    stored blocks (``hits``) and outside them (``misses``) and the ṙ terms (``rdot``)."""
    rows = road.rows
    B, N1, m = road.shape
    L, ns = plan.L, plan.ns
    nb = -(-N1 // L)
    if z0 is None:
        z0 = -(road.s0 @ plan.G2[0].T)
    z0 = np.broadcast_to(np.asarray(z0, float), (B, ns))
    Tcar = plan.rows_T[1]
    # 1. what each stored block and each kick adds to the carry, then all carries
    W = _scratch("W", (B, nb, ns), zero=True)
    for j in range(m):
        a, b = rows.bounds[j], rows.bounds[j + 1]
        if a < b:
            W[rows.road[a:b], rows.block[a:b]] += rows.X[a:b] @ Tcar[j]
    kicks = _kicks(plan, road, nb, W)
    hits = misses = None
    if kicks is not None:           # kicks inside a stored block join that block's row
        eb, ek, ej, dY = kicks
        q_key = (ej * B + eb) * nb + ek
        at = np.clip(np.searchsorted(rows.key, q_key), 0, max(rows.key.size - 1, 0))
        hit = rows.key[at] == q_key if rows.key.size else np.zeros(eb.size, bool)
        o = np.flatnonzero(hit)[np.argsort(at[hit], kind="stable")]
        hits = (at[o], o, dY)
        if not hit.all():
            miss = ~hit
            misses = (eb[miss], ek[miss], dY[miss])
    rdot = _rows_rdot_terms(plan, road) if np.any(plan.Dd) else None
    C = _scratch("C", (B, nb, ns))
    tmp = _scratch("tmp", (B, ns))
    FLt = np.ascontiguousarray(plan.PhiL0.T)
    C[:, 0] = z0
    for k in range(nb - 1):
        np.matmul(C[:, k], FLt, out=tmp)
        np.add(tmp, W[:, k], out=C[:, k + 1])
    return RowsState(C=C, hits=hits, misses=misses, rdot=rdot, rows=rows, nb=nb)


def add_road_terms(Yt, at, plan: ScanPlan, state: RowsState, b0: int, b1: int) -> None:
    """Add to block outputs ``Yt`` (p, S, L), which hold the free response of their carries,
    what the road adds in the blocks of roads b0 … b1−1: the stored rows' products, the
    kicks and the ṙ terms.  ``at(b, k)``: the index in S of block k of road b (every block
    these terms touch must be in S)."""
    rows, hits, misses, rdot = state.rows, state.hits, state.misses, state.rdot
    L, p, nb = plan.L, plan.p, state.nb
    Tout = plan.rows_T[0]
    for j in range(plan.m):
        a, b = rows.bounds[j], rows.bounds[j + 1]
        r0, r1 = a + np.searchsorted(rows.road[a:b], [b0, b1])
        if r0 == r1:
            continue
        prod = np.matmul(rows.X[r0:r1], Tout[j], out=_scratch("prod", (r1 - r0, p * L)))
        if hits is not None:
            h0, h1 = np.searchsorted(hits[0], [r0, r1])
            if h0 < h1:
                hr = hits[0][h0:h1] - r0
                dY = hits[2][hits[1][h0:h1]]
                if np.any(hr[1:] == hr[:-1]):      # several kicks in one row
                    np.add.at(prod, hr, dY)
                else:
                    prod[hr] += dY
        bb, kb = rows.road[r0:r1], rows.block[r0:r1]
        Yt[:, at(bb, kb)] += prod.reshape(-1, p, L).transpose(1, 0, 2)
        if rdot is not None:    # ṙ by central differences across the block edges
            half = plan.half_T[0, j][:, None]                        # (p, 1)
            X = rows.X[r0:r1]
            nxt, prv = kb >= 1, kb < nb - 1
            Yt[:, at(bb[nxt], kb[nxt] - 1), L - 1] += half * X[nxt, 0]
            Yt[:, at(bb[prv], kb[prv] + 1), 0] -= half * X[prv, L - 1]
    if misses is not None:
        sel = (misses[0] >= b0) & (misses[0] < b1)
        if sel.any():
            i = at(misses[0][sel], misses[1][sel])
            for q in range(p):
                np.add.at(Yt[q], i, misses[2][sel][:, q * L:(q + 1) * L])
    if rdot is not None:        # the ends, kinks and steps (GridRoad.rdot_terms)
        rb, rk, val = rdot
        sel = (rb >= b0) & (rb < b1)
        np.add.at(Yt, (slice(None), at(rb[sel], rk[sel] // L), rk[sel] % L), val[sel].T)


def _rows_rdot_terms(plan: ScanPlan, road: GridRoad):
    """ṙ feedthrough of block rows outside the blocks' own products and the block edges
    next to stored rows: (road, k, (n, p) values) — the sparse terms of
    :meth:`GridRoad.rdot_terms` and the central differences at t_0 and t_N, which use
    s_−1 = s_0 and s_N+1 = s_N."""
    B, N1, m = road.shape
    N = N1 - 1
    half = plan.half_T[0]                                        # (m, p)
    allb = np.arange(B)
    s0, sN = road.s0, road.samples(allb, np.full(B, N))
    rb, rk, rj, rv = road.rdot_terms()
    Dd = plan.Dd[0]                                              # (p, m)
    roads = [rb, allb, allb]
    ks = [rk, np.zeros(B, int), np.full(B, N)]
    # row 0: −½ s_0 / dt (s_−1 = s_0); row N: +½ s_N / dt (s_N+1 = s_N)
    vals = [Dd[:, rj].T * rv[:, None], -(s0 @ half), sN @ half]
    return np.concatenate(roads), np.concatenate(ks), np.concatenate(vals)


def _kicks(plan: ScanPlan, road: GridRoad, nb: int, W: np.ndarray):
    """One model: kinks/jumps between grid points as state kicks δ (exact forcing).

    Adds each kick's share of its block's carry, Φ^(L−1−i) δ, to W (B, nb, ns) in place
    and returns (road, block, input, dY) per kick, dY (E, p L) its outputs inside its
    block (columns (q, j), see :attr:`ScanPlan.kick_rows`); None without events.  One
    product per block position for all kicks there.
    """
    ev = road.events
    E = ev["k"].size
    if not E:
        return None
    L, ns, p = plan.L, plan.ns, plan.p
    order = np.argsort(ev["k"] % L, kind="stable")
    bi, k, j = ev["road"][order], ev["k"][order], ev["input"][order]
    delta = plan.event_forcing(ev["h"][order], j, ev["dslope"][order], ev["djump"][order])
    blk, pos = k // L, k % L
    cuts = np.searchsorted(pos, np.arange(L + 1))
    K = plan.kick_rows
    R = _scratch("kicks", (E, ns + p * L))       # valid until the next call
    for i in np.flatnonzero(cuts[1:] > cuts[:-1]):
        np.matmul(delta[cuts[i]:cuts[i + 1]], K[i], out=R[cuts[i]:cuts[i + 1]])
    key = bi * nb + blk
    by_key = np.argsort(key, kind="stable")
    ks = key[by_key]
    first = np.flatnonzero(np.r_[True, ks[1:] != ks[:-1]])
    # kicks sharing a block: summed first (np.add.at is slow)
    W.reshape(-1, ns)[ks[first]] += np.add.reduceat(R[by_key, :ns], first, axis=0)
    return bi, blk, j, R[:, ns:]


def _event_kicks(plan: ScanPlan, road: GridRoad, nb: int, W: np.ndarray):
    """Kinks/jumps between grid points as state kicks: added to the carries W in place.

    Returns (road, block, dY, first) for :func:`_add_kicks` (dY: (E, L p) outputs of the
    kicked blocks, columns (position, output); first: None when no two kicks share a
    block, else the index of each block's first kick), or None without events.
    """
    Mb, L, ns, p = plan.Mb, plan.L, plan.ns, plan.p
    ev = road.events
    E = ev["k"].size
    if not E:
        return None
    if Mb == 1:
        bi, blk, _, dY = _kicks(plan, road, nb, W)                      # columns (q, j)
        dY = dY.reshape(E, p, L).transpose(0, 2, 1).reshape(E, L * p)
        ukey, first = np.unique(bi * nb + blk, return_index=True)
        return bi, blk, dY, (None if ukey.size == E else first)
    # one road, many models: every model sees every event of the road
    bi = np.repeat(np.arange(Mb), E)
    k, j, h, dsl, djp = (np.tile(ev[key], Mb) for key in ("k", "input", "h", "dslope", "djump"))
    delta = plan.event_forcing(h, j, dsl, djp, bi)                       # (E', ns)
    blk, pos = k // L, k % L
    # a kick δ at block position i: Φ^(L−1−i) δ into the carry, C Φ^(j−1−i) δ into
    # the block's outputs j > i; computed per position (slices, no gathers)
    order = np.argsort(pos, kind="stable")
    bi, blk, pos, delta = bi[order], blk[order], pos[order], delta[order]
    cuts = np.flatnonzero(np.diff(pos, prepend=-1, append=L))
    dW = np.empty((delta.shape[0], ns))
    dY = np.empty((delta.shape[0], L * p))
    for a, b in zip(cuts[:-1], cuts[1:]):
        i, mm = pos[a], bi[a:b]
        dW[a:b] = np.einsum("en,emn->em", delta[a:b], plan.Fp[mm, L - 1 - i])
        dY[a:b] = np.einsum("en,enq->eq", delta[a:b], plan.Q[mm, i])
    ukey, first = np.unique(bi * nb + blk, return_index=True)
    if ukey.size == bi.size:                           # one event per block: plain adds
        W[bi, blk] += dW
        return bi, blk, dY, None
    np.add.at(W, (bi, blk), dW)
    return bi, blk, dY, first


def _add_kicks(Y, ev_Y, cols):
    """Y[road, block] += dY[:, cols] for the kicks of :func:`_event_kicks` (in place)."""
    eb, ek, dY, first = ev_Y
    dY = dY[:, cols]
    if first is None:
        Y[eb, ek] += dY
    else:                                              # a block holds several events
        rest = np.ones(eb.size, bool)
        rest[first] = False
        Y[eb[first], ek[first]] += dY[first]
        np.add.at(Y, (eb[rest], ek[rest]), dY[rest])


def _rdot_columns(plan, road, Y, s, nb, L, p, N, Mb):
    """Add the ṙ feedthrough that the block products leave out (in place)."""
    # central difference of ṙ across block edges: s_bL−1 into row 0, s_(b+1)L into row L−1
    s_prev = s[:, np.maximum(np.arange(nb) * L - 1, 0)]             # (Bs, nb, m)
    s_next = s[:, np.minimum(np.arange(1, nb + 1) * L, N)]
    if Mb == 1:
        Y[:, :, (L - 1) * p:] += s_next @ plan.half_T[0]
        Y[:, :, :p] -= s_prev @ plan.half_T[0]
    else:
        Y[:, :, (L - 1) * p:] += np.einsum("km,imp->ikp", s_next[0], plan.half_T)
        Y[:, :, :p] -= np.einsum("km,imp->ikp", s_prev[0], plan.half_T)
    Y = Y.reshape(Y.shape[0], nb * L, p)
    # ṙ beyond the central difference: kinks/steps inside intervals, steps, the end rows
    rb, rk, rj, rv = road.rdot_terms()
    if Mb == 1:
        np.add.at(Y, (rb, rk), plan.Dd[0][:, rj].T * rv[:, None])
    else:
        for k_, j_, v_ in zip(rk, rj, rv):
            Y[:, k_] += plan.Dd[:, :, j_] * v_


_LOCAL = threading.local()


def _scratch(name: str, shape, zero: bool = False) -> np.ndarray:
    """A work array of this thread, reused between calls (for arrays that do not escape).

    Sweeps call the scan chunk after chunk with the same shapes; fresh arrays of several MB
    each time cost page faults and cache misses.
    """
    pool = getattr(_LOCAL, "pool", None)
    if pool is None:
        pool = _LOCAL.pool = {}
    n = math.prod(shape)
    buf = pool.get(name)
    if buf is None or buf.size < n:
        buf = pool[name] = np.empty(n + n // 4)     # room for the next, slightly larger chunk
    a = buf[:n].reshape(shape)
    if zero:
        a.fill(0.0)
    return a


__all__ = ["RowsState", "add_road_terms", "linear_scan", "recursion", "rows_state",
           "scan_outputs", "shifted_state"]
