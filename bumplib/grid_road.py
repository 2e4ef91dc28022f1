"""Roads on the time grid: samples just after each grid time plus sparse kink/jump events.

The blocked scan (:mod:`bumplib.scan`) consumes a road as its samples ``s_k`` (the road just
after t_k = k dt) and the few *events* between grid points (kinks and steps, with their time
before the end of their interval), which it turns into exact state kicks.  Together they are
the same piecewise-linear road as the knots, exactly.  :class:`GridRoad` holds one road or a
batch of B roads; :class:`BlockRows` holds batched samples only in the blocks of L grid times
where an input is non-zero (roads over bumps are mostly flat).  :func:`grid_road` converts
:class:`~bumplib.knots.Knots`; :func:`bumplib.road_batch.road_batch` builds batches directly
from road profiles.
"""
from __future__ import annotations

import numpy as np

from .knots import Knots


class BlockRows:
    """Road samples kept only in the blocks of L grid times where an input is non-zero.

    Row r holds the samples s at t_k, k = block[r]·L … block[r]·L + L − 1, of input
    ``input[r]`` of road ``road[r]`` (zero past t_N).  Rows are sorted by
    (input, road, block), one row per key; ``bounds[j]:bounds[j+1]`` are input j's rows.
    Batched roads over bumps are mostly flat, so this is what the blocked scan consumes.
    """

    def __init__(self, L, B, m, nb, road, input, block, X):
        self.L, self.B, self.m, self.nb = int(L), int(B), int(m), int(nb)
        self.road, self.input, self.block = (np.asarray(a, np.intp) for a in (road, input, block))
        self.X = np.asarray(X, float).reshape(-1, self.L)
        self.key = (self.input * B + self.road) * nb + self.block
        if self.key.size > 1 and np.any(self.key[1:] <= self.key[:-1]):
            raise ValueError("BlockRows must be sorted by (input, road, block), one row each")
        self.bounds = np.searchsorted(self.input, np.arange(m + 1))

    @classmethod
    def merge(cls, L, B, m, nb, parts):
        """Rows from pieces (road, input, block, X) in any order; repeated keys are summed."""
        if not parts:
            return cls(L, B, m, nb, [], [], [], np.zeros((0, L)))
        if len(parts) == 1:
            road, inp, blk, X = parts[0]
        else:
            road, inp, blk = (np.concatenate([p_[i] for p_ in parts]) for i in range(3))
            X = np.concatenate([p_[3] for p_ in parts])
        key = (inp * B + road) * nb + blk
        step = np.diff(key)
        if np.any(step < 0):            # not built in order (overlapping components)
            order = np.argsort(key, kind="stable")
            key, X = key[order], X[order]
            step = np.diff(key)
        first = np.r_[True, step != 0]
        if not first.all():             # bumps sharing a block: add their rows
            X = np.add.reduceat(X, np.flatnonzero(first), axis=0)
            key = key[first]
        blk, rest = key % nb, key // nb
        return cls(L, B, m, nb, rest % B, rest // B, blk, X)

    def values(self, b, k, j):
        """s of road b, input j at grid index k (arrays of equal length)."""
        b, k, j = np.broadcast_arrays(*(np.asarray(a, np.intp) for a in (b, k, j)))
        out = np.zeros(b.shape)
        if self.key.size == 0 or b.size == 0:
            return out
        q = (j * self.B + b) * self.nb + k // self.L
        pos = np.clip(np.searchsorted(self.key, q), 0, self.key.size - 1)
        hit = self.key[pos] == q
        out[hit] = self.X[pos[hit], k[hit] % self.L]
        return out

    def dense(self, shape):
        """(B, N+1, m) samples."""
        B, N1, m = shape
        s_w = np.zeros((B, m, self.nb, self.L))
        s_w[self.road, self.input, self.block] = self.X
        return s_w.reshape(B, m, self.nb * self.L)[:, :, :N1].transpose(0, 2, 1)


class GridRoad:
    """Piecewise-linear road(s) on the time grid: samples plus sparse kink/jump events.

    Attributes
    ----------
    s : array (B, N+1, m)  road just after each grid time t_k = k dt (m); for a road given
        as ``rows`` (:class:`BlockRows`, only the blocks near bumps) built on first use
    shape : (B, N+1, m)
    rdot_end : array (B, m)  road slope just before t_N (m/s)
    events : dict of arrays, one entry per event: ``road`` (batch index), ``k`` (the grid
        interval [t_k, t_k+1] holding it), ``input`` (column), ``h`` = t_k+1 − τ (s, in
        [0, dt): time from the event to the end of its interval), ``dslope`` (m/s, slope
        after − before) and ``djump`` (m, value after − before).  A step at a grid time
        t_k+1 is an event of interval k with h = 0; kinks on the grid need no event.
    """

    def __init__(self, s, dt, rdot_end=None, events=None, rows=None, shape=None):
        if s is None:                       # samples given as block rows (see BlockRows)
            if rows is None or shape is None:
                raise ValueError("GridRoad needs samples s or block rows with their shape")
            self._s = None
            B, N1, m = self.shape = tuple(int(v) for v in shape)
        else:
            self._s = np.asarray(s, float)
            if self._s.ndim == 2:
                self._s = self._s[None]
            B, N1, m = self.shape = self._s.shape
        self.rows = rows
        self.dt = float(dt)
        self.rdot_end = np.zeros((B, m)) if rdot_end is None else \
            np.asarray(rdot_end, float).reshape(B, m)
        keys = ("road", "k", "input", "h", "dslope", "djump")
        ev = events or {}
        self.events = {key: np.asarray(ev.get(key, ()), int if key in keys[:3] else float)
                       for key in keys}

    @property
    def s(self):
        """(B, N+1, m) road samples (built from the block rows on first use)."""
        if self._s is None:
            self._s = self.rows.dense(self.shape)
        return self._s

    @property
    def s0(self):
        """(B, m) road just after t_0."""
        if self._s is None:
            B, _, m = self.shape
            return self.rows.values(np.repeat(np.arange(B), m), np.zeros(B * m, int),
                                    np.tile(np.arange(m), B)).reshape(B, m)
        return self._s[:, 0]

    @property
    def n_steps(self):
        return self.shape[1] - 1

    def _interval_sums(self, road, k):
        """Per queried interval (road, k): Σ −(dslope h + djump)/dt and Σ dslope, (Q, m)."""
        ev, (_, N1, m) = self.events, self.shape
        Q = len(road)
        cR, D = np.zeros((Q, m)), np.zeros((Q, m))
        if ev["k"].size == 0 or Q == 0:
            return cR, D
        N = N1 - 1
        ekey = ev["road"] * N + ev["k"]
        uk, inv = np.unique(ekey, return_inverse=True)
        cr_e = -(ev["dslope"] * ev["h"] + ev["djump"]) / self.dt
        sum_cR, sum_D = np.zeros((uk.size, m)), np.zeros((uk.size, m))
        np.add.at(sum_cR, (inv, ev["input"]), cr_e)
        np.add.at(sum_D, (inv, ev["input"]), ev["dslope"])
        qkey = np.asarray(road) * N + np.asarray(k)
        pos = np.clip(np.searchsorted(uk, qkey), 0, uk.size - 1)
        hit = (uk[pos] == qkey) & (np.asarray(k) >= 0) & (np.asarray(k) < N)
        cR[hit], D[hit] = sum_cR[pos[hit]], sum_D[pos[hit]]
        return cR, D

    def step_rows(self):
        """(road, k) of grid times 1..N−1 where some input steps (ṙ is the right slope)."""
        ev, N = self.events, self.n_steps
        at = (ev["h"] == 0) & (ev["djump"] != 0) & (ev["k"] + 1 < N)
        key = np.unique(ev["road"][at] * (N + 1) + ev["k"][at] + 1)
        return key // (N + 1), key % (N + 1)

    def rdot_terms(self):
        """ṙ at the grid as ½(s_k+1 − s_k−1)/dt plus sparse terms (road, k, input, value).

        ṙ at a grid time is the mean of the slopes just before and after it (second order
        for a sampled smooth road, the mean of both limits at a kink), the slope just after
        at a step (any input), the slope after at t_0 and before at t_N (as in
        ``_assemble``); the central difference uses s_−1 = s_0 and s_N+1 = s_N.
        """
        ev, dt = self.events, self.dt
        B, N1, m = self.shape
        N = N1 - 1
        at = self.samples
        allb = np.arange(B)
        if ev["k"].size == 0 and N >= 1:     # no events: only the end rows differ
            ar = np.arange(m)
            zero, last = np.zeros(B, int), np.full(B, N)
            v0 = 0.5 * (at(allb, zero + 1) - at(allb, zero)) / dt
            vN = self.rdot_end - 0.5 * (at(allb, last) - at(allb, last - 1)) / dt
            return (np.repeat(np.arange(B), 2 * m), np.tile(np.r_[np.zeros(m, int),
                                                                  np.full(m, N)], B),
                    np.tile(np.r_[ar, ar], B), np.concatenate([v0, vN], axis=1).reshape(-1))
        cr_e = -(ev["dslope"] * ev["h"] + ev["djump"]) / dt
        # events of interval k: ½ cR into row k, ½ (cR + dslope) into row k + 1
        rb = [ev["road"], ev["road"]]
        rk = [ev["k"], ev["k"] + 1]
        rj = [ev["input"], ev["input"]]
        rv = [0.5 * cr_e, 0.5 * (cr_e + ev["dslope"])]
        g = lambda b, k: (at(b, k + 1) - at(b, k)) / dt  # noqa: E731  (B', m)
        # row 0: the slope after t_0
        cR0, _ = self._interval_sums(allb, np.zeros(B, int))
        fixes = [(allb, np.zeros(B, int), 0.5 * g(allb, 0) + 0.5 * cR0)] if N else []
        # row N: the slope before t_N
        if N:
            cRl, Dl = self._interval_sums(allb, np.full(B, N - 1))
            fixes.append((allb, np.full(B, N), self.rdot_end -
                          0.5 * (g(allb, N - 1) + cRl + Dl)))
        sb, sk = self.step_rows()
        if sb.size:
            cRk, _ = self._interval_sums(sb, sk)
            cRp, Dp = self._interval_sums(sb, sk - 1)
            fixes.append((sb, sk, 0.5 * (g(sb, sk) + cRk) - 0.5 * (g(sb, sk - 1) + cRp + Dp)))
        for b, k, val in fixes:
            rb.append(np.repeat(b, m))
            rk.append(np.repeat(k, m))
            rj.append(np.tile(np.arange(m), len(b)))
            rv.append(val.reshape(-1))
        return tuple(np.concatenate(a) for a in (rb, rk, rj, rv))

    def samples(self, b, k):
        """s of roads b at grid indices k, all inputs: (len, m)."""
        b, k = np.broadcast_arrays(np.asarray(b, np.intp), np.asarray(k, np.intp))
        if self._s is not None:
            return self._s[b, k]
        m = self.shape[2]
        return np.stack([self.rows.values(b, k, np.full(b.shape, j)) for j in range(m)],
                        axis=-1)

    def rdot(self):
        """Road slope at every grid time (B, N+1, m), the convention of :meth:`rdot_terms`."""
        s, dt = self.s, self.dt
        rd = np.zeros_like(s)
        if s.shape[1] > 2:
            rd[:, 1:-1] = 0.5 * (s[:, 2:] - s[:, :-2]) / dt
        if s.shape[1] > 1:
            rd[:, 0] = 0.5 * (s[:, 1] - s[:, 0]) / dt
            rd[:, -1] = 0.5 * (s[:, -1] - s[:, -2]) / dt
        b, k, j, v = self.rdot_terms()
        np.add.at(rd, (b, k, j), v)
        return rd


def _left_slope(kt, kv, tq):
    """Slope just before the time tq (as ``Knots.left(tq)[1]``), shape (m,)."""
    i = int(np.searchsorted(kt, tq, side="left")) - 1
    if i < 0 or i + 1 >= kt.size:
        return np.zeros(kv.shape[1])
    span = kt[i + 1] - kt[i]
    return (kv[i + 1] - kv[i]) / span if span > 0 else np.zeros(kv.shape[1])


def _right_values(kt, kv, tq):
    """Knot interpolation just after each tq (as ``Knots.right``), in few array passes."""
    K = kt.size
    if K == 1:
        return np.repeat(kv, tq.size, axis=0)
    if K == tq.size and kt[-1] == tq[-1] and np.array_equal(kt, tq):
        return kv                        # the knots are the grid
    if K >= tq.size and tq.size > 1:     # knots on every grid time (wheel_inputs does that)
        dt = tq[1] - tq[0]
        kk = np.rint(kt / dt)
        last = np.r_[kt[1:] != kt[:-1], True]           # the right value of a step pair
        on = (kk * dt == kt) & (kk >= 0) & (kk < tq.size) & last
        if np.count_nonzero(on) == tq.size and np.array_equal(kk[on] * dt, tq):
            return kv[on]
    if np.all(kt[1:] > kt[:-1]):         # no steps: np.interp is the same (held outside)
        return np.column_stack([np.interp(tq, kt, kv[:, j]) for j in range(kv.shape[1])])
    i0 = np.clip(np.searchsorted(kt, tq, side="right") - 1, 0, K - 2)
    span = np.diff(kt)
    slope = np.zeros((K - 1, kv.shape[1]))
    ok = span > 0
    slope[ok] = np.diff(kv, axis=0)[ok] / span[ok, None]
    val = kv[i0] + (np.clip(tq, kt[0], kt[-1]) - kt[i0])[:, None] * slope[i0]
    val[tq >= kt[-1]] = kv[-1]
    return val


def grid_road(knots: Knots, n_steps: int, dt: float) -> GridRoad:
    """The knots' road as grid samples plus kink/jump events (exact, same road)."""
    tk = np.arange(n_steps + 1) * dt
    kt, kv = knots.t, knots.v
    m = kv.shape[1]
    if kt.size == tk.size and kt.size > 1 and np.array_equal(kt, tk):
        # one knot per grid time (as wheel_inputs on a road of straight pieces): no events
        return GridRoad(kv, dt, (kv[-1] - kv[-2]) / (kt[-1] - kt[-2]))
    s = _right_values(kt, kv, tk)
    s_left = s
    pair = np.flatnonzero(kt[1:] == kt[:-1])          # steps: rows pair, pair + 1
    if pair.size:
        s_left = s.copy()
        g = np.searchsorted(tk, kt[pair])
        on = g < tk.size
        on[on] = tk[g[on]] == kt[pair[on]]
        s_left[g[on]] = kv[pair[on]]
    rdot_end = _left_slope(kt, kv, tk[-1])
    ev = {k: [] for k in ("road", "k", "input", "h", "dslope", "djump")}

    def add(k, j, h, dslope, djump):
        ev["road"].append(np.zeros(len(k), int))
        ev["k"].append(k)
        ev["input"].append(j)
        ev["h"].append(h)
        ev["dslope"].append(dslope)
        ev["djump"].append(djump)

    # steps on grid times t_1..t_N: interval k−1, h = 0
    kk = np.zeros(0, int)
    if s_left is not s:
        jump = s - s_left
        kk, jj = np.nonzero(jump[1:])
    if kk.size:
        add(kk, jj, np.zeros(kk.size), np.zeros(kk.size), jump[1:][kk, jj])
    # knots strictly inside an interval (same test as forcing_terms)
    k_idx = np.floor(kt / dt + 1e-9).astype(int)
    inner = (kt > k_idx * dt + 1e-12) & (kt < (k_idx + 1) * dt - 1e-12) & \
        (k_idx >= 0) & (k_idx < n_steps)
    if inner.any():
        span = np.diff(kt)
        seg = np.zeros((kt.size + 1, m))     # slope of segment i−1 .. i (0 outside)
        ok = span > 0
        seg[1:-1][ok] = np.diff(kv, axis=0)[ok] / span[ok, None]
        tau, first = np.unique(kt[inner], return_index=True)
        idx_first = np.flatnonzero(inner)[first]
        idx_last = np.searchsorted(kt, tau, side="right") - 1
        dslope = seg[idx_last + 1] - seg[idx_first]            # (n_tau, m)
        djump = kv[idx_last] - kv[idx_first]
        k_tau = k_idx[idx_first]
        h = (k_tau + 1) * dt - tau
        ti, jj = np.nonzero((dslope != 0) | (djump != 0))
        if ti.size:
            add(k_tau[ti], jj, h[ti], dslope[ti, jj], djump[ti, jj])
    events = {k: np.concatenate(v) for k, v in ev.items()} if ev["k"] else None
    return GridRoad(s, dt, rdot_end, events)



__all__ = ["BlockRows", "GridRoad", "grid_road"]
