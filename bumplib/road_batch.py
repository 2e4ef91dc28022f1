"""Road batches: many speeds and height scales of one road layout, straight onto the grid.

:func:`road_batch` is a vectorised :func:`bumplib.roads.wheel_inputs` for B cases at once:
it writes the road samples of every wheel only in the blocks of grid times where a bump is
(:class:`~bumplib.grid_road.BlockRows`) plus the kinks and steps between grid points as
events — a :class:`~bumplib.grid_road.GridRoad`, without a knots DataFrame per case.
:func:`simulate_roads` runs one model over such a batch (arrays of the chosen columns);
:func:`grid_road_knots` turns one case back into knots for :func:`bumplib.simulate`.
"""
from __future__ import annotations

from typing import Sequence

import numpy as np
import pandas as pd

from .discretisation import requested_columns
from .grid_road import BlockRows, GridRoad
from .knots import Knots, step_count
from .roads import Placed, Profile, check_geometry, check_speed, wheel_tracks
from .scan import scan_outputs, shifted_state
from .scan_plan import ScanPlan

SNAP = 1e-9        # s: knots this close to a grid time are put on it (as wheel_inputs)


def _tracks(model, left, right, profile):
    return [(j, a, side, prof) for j, (_, a, side, prof) in
            enumerate(wheel_tracks(model, left, right, profile))]


def _as_array(x, B, name):
    a = np.asarray(x, float)
    if a.ndim == 0:
        a = np.full(B, float(a))
    if a.shape != (B,):
        raise ValueError(f"{name} must be a number or an array of {B} values, got shape "
                         f"{a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} contains NaN or inf")
    return a


def _window(comp):
    """Road interval (x_lo, x_hi) in m where a component can be non-zero."""
    if isinstance(comp, Placed):
        return comp.x0, comp.x1
    if hasattr(comp, "x_start") and hasattr(comp, "x_end"):
        return float(comp.x_start), float(comp.x_end)
    raise TypeError(f"road_batch cannot place a {type(comp).__name__}; use "
                    "bumplib.roads.wheel_inputs per case")


_TEMPLATES: dict = {}


def _knot_template(prof):
    """Breakpoints and steps of a profile with their one-sided heights.

    Cached by content: a profile's ``components`` list can change, so the key is the
    components themselves (immutable :class:`~bumplib.roads.Placed` bumps and
    roughness), each kept alive by the cache so their ids cannot be reused.
    """
    comps = tuple(prof.components)
    key = tuple(id(c) for c in comps)
    hit = _TEMPLATES.get(key)
    if hit is not None and all(a is b for a, b in zip(hit[0], comps)):
        return hit[1]
    X = np.unique(np.concatenate([prof.breakpoints(), prof.steps()]))
    out = (X, prof.height(X, side="left"), prof.height(X, side="right"))
    if len(_TEMPLATES) > 64:
        _TEMPLATES.clear()
    _TEMPLATES[key] = (comps, out)
    return out


class _Windows:
    """Grid samples k_lo … k_hi of each component of a track for every road, (B, comps)
    arrays (empty window: k_hi < k_lo), and the blocks of L they touch."""

    def __init__(self, comps, V, a, x_start, lead_time, dt, N1, L):
        x_lo, x_hi = np.array([_window(comp) for comp in comps], float).reshape(-1, 2).T
        t_lo = lead_time + (x_lo + a - x_start) / V[:, None]
        t_hi = lead_time + (x_hi + a - x_start) / V[:, None]
        self.k_lo = np.clip(np.ceil(t_lo / dt - 1e-6).astype(int), 0, N1)
        self.k_hi = np.clip(np.floor(t_hi / dt + 1e-6).astype(int), -1, N1 - 1)
        self.kb0 = self.k_lo // L
        self.nblk = np.where(self.k_hi >= self.k_lo, self.k_hi // L - self.kb0 + 1, 0)


def _harmonic_rows(X, rows, comps, road, comp, block, first, last, V, c, a, x_start,
                   lead_time, dt, L, tables):
    """Rows ``rows`` of X whose component (``comp``: index into the track) is one of the
    sinusoidal ``comps`` ((index, Placed) pairs); ``road``/``block``: of every row of X.

    h = a0 + a_s sin(θ) + a_c cos(θ) at θ = k (x − x0), by angle addition from the phase
    at each row's first sample and per-road tables of cos/sin(k V dt i), i < L: the same
    numbers as ``comp.height(x, side="right")`` to rounding, with two trigonometric calls
    per row instead of one per sample.  ``first``/``last``: (row, column) of each
    window's end samples, which follow the exact one-sided rules of ``Placed.height``.
    """
    for kw, group in _by_wavenumber(comps):
        sel = rows if len(group) == len(comps) else \
            rows[np.isin(comp[rows], [ci for ci, _ in group])]
        ci = comp[sel]
        par = np.array([(*cp.shape.harmonic[:3], cp.x0) for _, cp in group])
        lut = np.full(_lut_size(comps), -1)
        lut[[g for g, _ in group]] = np.arange(len(group))
        a0, a_s, a_c, x0 = par[lut[ci]].T
        b = road[sel]
        cb = c[b]
        theta = kw * (x_start + V[b] * (block[sel] * L * dt - lead_time) - a - x0)
        st, ct = np.sin(theta), np.cos(theta)
        cosT, sinT = tables[kw]
        whole = sel.size == X.shape[0]           # rows = all of X, in order: no copies
        out = X if whole else np.empty((sel.size, L))
        np.take(cosT, b, axis=0, out=out)
        out *= ((a_s * st + a_c * ct) * cb)[:, None]
        tmp = np.take(sinT, b, axis=0)
        tmp *= ((a_s * ct - a_c * st) * cb)[:, None]
        out += tmp
        if np.any(a0):
            out += (a0 * cb)[:, None]
        if not whole:
            X[sel] = out
    # the window ends: exactly at a bump's end the one-sided rule decides
    x0 = np.zeros(_lut_size(comps))
    length = np.ones(x0.size)
    for g, cp in comps:
        x0[g], length[g] = cp.x0, cp.shape.length
    for rr, cc, comp_idx, xe, cb in (first, last):
        u = xe - x0[comp_idx]
        fix = np.flatnonzero(~((u > 1e-12) & (u < length[comp_idx] - 1e-12)))
        for g, cp in comps if fix.size else ():
            at = fix[comp_idx[fix] == g]
            if at.size:
                X[rr[at], cc[at]] = cp.height(xe[at], side="right") * cb[at]


def _lut_size(comps):
    return max(g for g, _ in comps) + 1


def _by_wavenumber(comps):
    groups = {}
    for g, cp in comps:
        groups.setdefault(cp.shape.harmonic[3], []).append((g, cp))
    return groups.items()


def _track_rows(j, comps, V, c, a, x_start, lead_time, dt, N1, L, nb, tables, wins,
                out=None):
    """Block rows (road, input, block, X) of all components of track j, sorted (X written
    into ``out`` if given: (rows, L), as many rows as the :class:`_Windows` ``wins``
    hold)."""
    B, C = V.size, len(comps)
    nblk = wins.nblk                                                  # (B, comps)
    n_w = nblk.reshape(-1)                                            # windows (road, comp)
    total = int(n_w.sum())
    if total == 0:
        return None
    start = np.cumsum(n_w) - n_w
    win = np.repeat(np.arange(B * C), n_w)                            # window of each row
    road, comp = win // C, win % C
    kb0 = wins.kb0.reshape(-1)
    block = kb0[win] + (np.arange(total) - start[win])
    X = np.empty((total, L)) if out is None else out
    # the end samples of each non-empty window: (row, column, component, x, scale)
    has = np.flatnonzero(n_w > 0)
    hb, hc = has // C, has % C
    k_lo, k_hi = wins.k_lo.reshape(-1)[has], wins.k_hi.reshape(-1)[has]
    row_lo, row_hi = start[has], start[has] + n_w[has] - 1
    col_lo, col_hi = k_lo - kb0[has] * L, k_hi - block[row_hi] * L
    x_of = lambda k: x_start + V[hb] * (k * dt - lead_time) - a        # noqa: E731
    ends = [(row_lo, col_lo, hc, x_of(k_lo), c[hb]), (row_hi, col_hi, hc, x_of(k_hi), c[hb])]
    harmonic = [(g, cp) for g, cp in enumerate(comps)
                if isinstance(cp, Placed) and getattr(cp.shape, "harmonic", None) is not None]
    if harmonic:
        hset = np.zeros(C, bool)
        hset[[g for g, _ in harmonic]] = True
        rows = np.arange(total) if hset.all() else np.flatnonzero(hset[comp])
        ends_h = [tuple(e[hset[hc]] for e in end) for end in ends]
        _harmonic_rows(X, rows, harmonic, road, comp, block, *ends_h, V, c, a, x_start,
                       lead_time, dt, L, tables)
    for g, cp in enumerate(comps):                  # other shapes: their own h, per window
        if harmonic and hset[g]:
            continue
        at = np.flatnonzero(comp == g)
        if at.size == 0:
            continue
        k = block[at][:, None] * L + np.arange(L)
        x = x_start + V[road[at]][:, None] * (k * dt - lead_time) - a
        w = hc == g
        lo = np.zeros(at.size, int)
        hi = np.full(at.size, L - 1)
        pos = np.searchsorted(at, row_lo[w])
        lo[pos] = col_lo[w]
        pos = np.searchsorted(at, row_hi[w])
        hi[pos] = col_hi[w]
        X[at] = _height_rows(cp, x, lo, hi) * c[road[at]][:, None]
    # zero outside each window: only its first and last row are partial
    i = np.arange(L)
    X[row_lo] *= i >= col_lo[:, None]
    X[row_hi] *= i <= col_hi[:, None]
    return road, np.full(total, j), block, X


def _height_rows(comp, x, first, last):
    """``comp.height(x, side="right")`` for rows of increasing positions (same numbers).

    Row b is valid from column ``first[b]`` to ``last[b]``.  The ends of a shape can only be
    met by the first or last valid position of a row, so only those are checked against the
    exact one-sided rules of :meth:`Placed.height`.
    """
    if not isinstance(comp, Placed):
        return comp.height(x.ravel(), side="right").reshape(x.shape)
    shape = comp.shape
    u = x - comp.x0
    inside = (u > 0) & (u < shape.length)
    with np.errstate(all="ignore"):
        out = np.where(inside, shape.h(np.clip(u, 0.0, shape.length)), 0.0)
    if any(0.0 < uj < shape.length for uj in shape.jumps):    # interior steps: check all
        near = np.zeros(u.shape, bool)
        for us in (0.0, shape.length, *shape.jumps):
            near |= np.abs(u - us) <= 1e-12
        rows, cols = np.nonzero(near)
    else:
        r = np.arange(x.shape[0])
        rows = np.tile(r, 2)
        cols = np.concatenate([first, last])
        uu = u[rows, cols]
        keep = (np.abs(uu) <= 1e-12) | (np.abs(uu - shape.length) <= 1e-12)
        rows, cols = rows[keep], cols[keep]
    if rows.size:
        out[rows, cols] = comp.height(x[rows, cols], side="right")
    return out


def road_batch(model, left: Profile | None = None, right: Profile | None = None, *,
               speed, t_end: float, dt: float = 1e-3, left_scale=1.0, right_scale=1.0,
               profile: Profile | None = None, x_start: float = 0.0,
               lead_time: float = 0.0, block: int = 64) -> GridRoad:
    """Road inputs of B cases at once: one road layout, per case a speed and height scales.

    Case b drives the layout at ``speed[b]`` (m/s) with the left track's heights multiplied
    by ``left_scale[b]`` and the right track's by ``right_scale[b]`` (inputs without a side
    read ``profile`` or ``left`` and use ``left_scale``).  Geometry as in
    :func:`bumplib.roads.wheel_inputs`: the contact of input i, a_i behind the front axle,
    is at ``x_start + V (t − lead_time) − a_i``.

    The result is the exact piecewise-linear road through the shape's heights at every grid
    time and at every breakpoint (kink) and step of that wheel's own track, steps as
    repeated times — what ``wheel_inputs`` builds, except that ``wheel_inputs`` also puts a
    knot on every *other* wheel's breakpoint times.  For piecewise-linear shapes
    (trapezoid, rectangle, ramp, step) the two roads are identical; for curved shapes they
    differ between grid points by O(dt²) (the sampling error of either).

    Parameters: ``speed``, ``left_scale``, ``right_scale`` numbers or arrays of B values;
    ``t_end`` (s, required) and ``dt`` (s) give the grid; ``block``: the samples are kept
    only in the blocks of this many grid times where a bump is (the scan's block length).
    Returns a :class:`~bumplib.grid_road.GridRoad` (``road.s`` (B, N+1, m) on demand).
    """
    n_steps = step_count(t_end, dt)
    check_geometry(x_start, lead_time)
    V = np.atleast_1d(np.asarray(speed, float))
    B = V.size
    for v in V:
        check_speed(v)
    scale = {"left": _as_array(left_scale, B, "left_scale"),
             "right": _as_array(right_scale, B, "right_scale")}
    m = len(model.inputs)
    N1 = n_steps + 1
    tN = n_steps * dt
    L = int(block)
    nb = -(-N1 // L)
    tracks = _tracks(model, left, right, profile)
    wins = [_Windows(prof.components, V, a, x_start, lead_time, dt, N1, L)
            for _, a, _, prof in tracks]
    # cos/sin(k V dt i), i < L, per road for each sinusoidal wavenumber k
    tables = {}
    for _, _, _, prof in tracks:
        for comp in prof.components:
            hm = getattr(getattr(comp, "shape", None), "harmonic", None)
            if hm is not None and isinstance(comp, Placed) and hm[3] not in tables:
                arg = np.multiply.outer(hm[3] * V * dt, np.arange(L))
                tables[hm[3]] = (np.cos(arg), np.sin(arg))
    parts = []          # block rows (road, input, block), X: rows of all tracks
    counts = [int(w.nblk.sum()) for w in wins]
    X_all = np.empty((sum(counts), L))
    ends = np.cumsum(counts)
    ev_parts = []       # knots off the grid: (road, input, tau, v_left, v_right)
    grid_jumps = []     # steps on grid times: (road, input, g)
    for (j, a, side, prof), ws, n, end in zip(tracks, wins, counts, ends):
        c = scale["right" if side == "right" else "left"]
        piece = _track_rows(j, prof.components, V, c, a, x_start, lead_time, dt, N1, L, nb,
                            tables, ws, out=X_all[end - n:end]) if n else None
        if piece is not None:
            parts.append(piece[:3])
        # knots of this wheel: breakpoints and steps, heights from the template (one-sided)
        X, hl, hr = _knot_template(prof)
        if X.size == 0:
            continue
        tau = lead_time + (X[None, :] + a - x_start) / V[:, None]            # (B, nX)
        g = np.round(tau / dt)
        snapped = np.abs(tau - g * dt) < SNAP
        jump = hr != hl
        # steps on a grid time: the value there is the right limit already; record them
        bb, xx = np.nonzero(snapped & jump[None, :] & (g >= 1) & (g <= n_steps))
        if bb.size:
            gg = g[bb, xx].astype(int)
            xg = x_start + V[bb] * (gg * dt - lead_time) - a
            dj = (prof.height(xg, side="right") - prof.height(xg, side="left")) * c[bb]
            grid_jumps.append((bb, np.full(bb.size, j), gg, dj))
        bb, xx = np.nonzero(~snapped & (tau > 0) & (tau < tN))
        if bb.size:
            ev_parts.append((bb, np.full(bb.size, j), tau[bb, xx], hl[xx] * c[bb],
                             hr[xx] * c[bb]))
    index = [np.concatenate([p_[i] for p_ in parts]) if parts else np.zeros(0, int)
             for i in range(3)]
    rows = BlockRows.merge(L, B, m, nb, [(*index, X_all)])
    return _assemble_events(rows.values, (B, N1, m), dt, ev_parts, grid_jumps, rows)


def _assemble_events(sample, shape, dt, ev_parts, grid_jumps, rows):
    """GridRoad from block rows plus off-grid knots (one-sided values) and grid steps.

    ``sample(b, k, j)``: the road samples s (right values at grid times) of the rows.
    """
    B, N1, m = shape
    N = N1 - 1
    def cat(parts, i, dtype=float):
        return (np.concatenate([p[i] for p in parts]).astype(dtype) if parts
                else np.zeros(0, dtype))
    jb, jj, jg, jd = (cat(grid_jumps, 0, int), cat(grid_jumps, 1, int),
                      cat(grid_jumps, 2, int), cat(grid_jumps, 3))
    keep = jd != 0
    jb, jj, jg, jd = jb[keep], jj[keep], jg[keep], jd[keep]
    eb, ej, tau, vl, vr = (cat(ev_parts, 0, int), cat(ev_parts, 1, int), cat(ev_parts, 2),
                           cat(ev_parts, 3), cat(ev_parts, 4))
    # left limit at a grid time = right limit − the step there
    jkey = (jb * N1 + jg) * m + jj
    order = np.argsort(jkey)
    jkey, jd_sorted = jkey[order], jd[order]

    def left_at(b, k, j):
        v = sample(b, k, j)
        if jkey.size:
            q = (b * N1 + k) * m + j
            pos = np.clip(np.searchsorted(jkey, q), 0, jkey.size - 1)
            hit = jkey[pos] == q
            v[hit] -= jd_sorted[pos[hit]]
        return v

    bm, jm = np.repeat(np.arange(B), m), np.tile(np.arange(m), B)
    rdot_end = (left_at(bm, np.full(B * m, N), jm)
                - sample(bm, np.full(B * m, N - 1), jm)).reshape(B, m) / dt
    events = {"road": [jb], "k": [jg - 1], "input": [jj], "h": [np.zeros(jb.size)],
              "dslope": [np.zeros(jb.size)], "djump": [jd]}
    if tau.size:
        k = np.floor(tau / dt + 1e-9).astype(int)
        # grouped by (input, road, interval), times increasing: as road_batch lists them
        grp = (ej * B + eb) * N1 + k
        d = np.diff(grp)
        if np.any(d < 0) or np.any((d == 0) & (np.diff(tau) < 0)):
            order = np.lexsort((tau, k, eb, ej))
            eb, ej, tau, vl, vr, k, grp = (a[order] for a in (eb, ej, tau, vl, vr, k, grp))
        first = np.r_[True, grp[1:] != grp[:-1]]
        last = np.r_[grp[1:] != grp[:-1], True]
        # previous knot: the grid time t_k (right value) or the previous event's right side
        t_prev = np.where(first, k * dt, np.r_[0.0, tau[:-1]])
        v_prev = np.where(first, sample(eb, k, ej), np.r_[0.0, vr[:-1]])
        t_next = np.where(last, (k + 1) * dt, np.r_[tau[1:], 0.0])
        v_next = np.where(last, left_at(eb, k + 1, ej), np.r_[vl[1:], 0.0])
        before = (vl - v_prev) / (tau - t_prev)
        after = (v_next - vr) / (t_next - tau)
        events["road"].append(eb)
        events["k"].append(k)
        events["input"].append(ej)
        events["h"].append((k + 1) * dt - tau)
        events["dslope"].append(after - before)
        events["djump"].append(vr - vl)
        # the slope just before t_N when the last interval holds knots
        lastN = last & (k == N - 1)
        rdot_end[eb[lastN], ej[lastN]] = after[lastN]
    ev = {key: np.concatenate(v) for key, v in events.items()}
    return GridRoad(None, dt, rdot_end, ev, rows=rows, shape=shape)


def grid_road_knots(road: GridRoad, b: int, inputs: Sequence[str]) -> pd.DataFrame:
    """The knots DataFrame (for :func:`bumplib.simulate`) of case ``b`` of a GridRoad.

    For checking a batch against the reference simulator: the same piecewise-linear road,
    with a knot at every grid time and at every event of any input (repeated at steps).
    """
    s, dt, N = road.s[b], road.dt, road.n_steps
    ev = road.events
    sel = ev["road"] == b
    k, j, h, dsl, djp = (ev[key][sel] for key in ("k", "input", "h", "dslope", "djump"))
    tk = np.arange(N + 1) * dt
    left = s.copy()
    on = h == 0
    np.add.at(left, (k[on] + 1, j[on]), -djp[on])
    per_input = []
    for col in range(s.shape[1]):
        ts, vs = [tk], [s[:, col]]
        g = np.unique(k[on & (j == col)] + 1)
        ts.insert(0, tk[g])            # left values first at a repeated time
        vs.insert(0, left[g, col])
        mine = ~on & (j == col)
        for ki in np.unique(k[mine]):
            here = mine & (k == ki)
            tau = (ki + 1) * dt - h[here]
            o = np.argsort(tau)
            tau, d_e, j_e, h_e = tau[o], dsl[here][o], djp[here][o], h[here][o]
            slope = (left[ki + 1, col] - s[ki, col] - np.sum(d_e * h_e) - np.sum(j_e)) / dt
            v, t0 = s[ki, col], ki * dt
            for te, de, je in zip(tau, d_e, j_e):
                v = v + slope * (te - t0)
                ts.insert(0, [te])
                vs.insert(0, [v])
                if je:
                    v = v + je
                    ts.append([te])
                    vs.append([v])
                slope, t0 = slope + de, te
        t_c = np.concatenate([np.atleast_1d(np.asarray(a, float)) for a in ts])
        v_c = np.concatenate([np.atleast_1d(np.asarray(a, float)) for a in vs])
        o = np.argsort(t_c, kind="stable")
        per_input.append(Knots(t_c[o], v_c[o]))
    T = np.unique(np.concatenate([kn.t for kn in per_input]))
    pair = np.zeros(T.size, bool)
    for kn in per_input:
        dup = kn.t[1:][kn.t[1:] == kn.t[:-1]]
        pair |= np.isin(T, dup)
    right = np.column_stack([kn.right(T)[0][:, 0] for kn in per_input])
    lft = np.column_stack([kn.left(T)[0][:, 0] for kn in per_input])
    t_all = np.concatenate([T, T[pair]])
    v_all = np.concatenate([right, lft[pair]])
    first = np.concatenate([np.zeros(T.size, bool), np.ones(pair.sum(), bool)])
    o = np.lexsort((~first, t_all))
    return pd.DataFrame(v_all[o], index=pd.Index(t_all[o], name="t"), columns=list(inputs))



def simulate_roads(model, road: GridRoad, outputs: Sequence[str], x0=None,
                   out=None) -> np.ndarray:
    """Chosen columns for every road of a batch: array (B, N+1, p), t_k = k dt.

    Same numbers as ``bl.simulate(model, knots_b, …, outputs=outputs)`` for each road (to
    rounding); nothing but the requested columns is ever stored.  ``x0`` (2n,) or (B, 2n):
    initial ``[q, q̇]`` (default rest at equilibrium).
    """
    plan = ScanPlan.for_model(model, road.dt, requested_columns(model, outputs))
    return scan_outputs(plan, road, shifted_state(plan, road, x0, len(model.coordinates)),
                        out=out)


__all__ = ["SNAP", "grid_road_knots", "road_batch", "simulate_roads"]
