"""Fast sweeps: one model over many roads, or many parameter sets over one road.

Everything here runs the same exact first-order-hold recursion as :func:`bumplib.simulate`
(blocked: :func:`bumplib.simulate.scan_outputs`), for a whole batch at once, and keeps only
the columns asked for.  Three layers:

* :func:`road_batch` — a vectorised :func:`bumplib.roads.wheel_inputs` for many speeds and
  height scales of one road layout, straight onto the time grid (no knots DataFrame).
* :func:`simulate_roads` / :func:`simulate_models` — arrays ``(B, N+1, p)`` of the chosen
  columns for B roads (one model) or B parameter sets (one road).
* :func:`sweep` — a tidy DataFrame, one row per case: the case's columns plus reduced
  metrics (peak |y|, rms, ISO 2631 a_w, die-out time …) per output; in chunks (memory
  stays at one chunk of time series), on all cores when that is faster (processes with one
  BLAS thread each), with a progress line on stderr when it runs long.

Examples::

    import bumplib as bl
    from bumplib.models import viet_dung_2025 as vdm     # the model declaration
    from bumplib.papers import viet_dung_2025 as vd      # the paper's roads and runs
    car = vdm.build(bl.load_params("viet_dung_2025"))
    prof = vd.road_profiles("semi-sine")                 # four bumps per side, Eqs (9)-(10)
    cases = bl.sweeps.grid(speed=bl.kmh(np.arange(10, 55, 5)), scale=[0.5, 1, 1.5])
    res = bl.sweep(car, cases, outputs=["Z_ddot", "Z_a_ddot"], reducer=["peak", "a_w"],
                   t_end=10.0, left=prof["left"], right=prof["right"])
    # many vehicles, one road: parameter columns (the model keeps its symbolic system)
    stiff = bl.sweeps.grid(K_1L=[1.5e4, 1.8e4, 2.1e4], C_a=[1500.0, 2500.0])
    res2 = bl.sweep(car, stiff, outputs=["Z_a_ddot"], t_end=10.0,
                    road=vd.road_inputs(car, "semi-sine"))

(``bl.sweeps`` is this module; ``bl.sweep`` is its :func:`sweep` function.)

Running a sweep on a Dask cluster (optional; Dask is not a dependency of bumplib): split the
cases into pieces and map :func:`sweep` over them, e.g.::

    from dask.distributed import Client
    client = Client("scheduler-address:8786")        # or Client() for a local cluster
    pieces = [cases.iloc[i:i + 2000] for i in range(0, len(cases), 2000)]
    futures = client.map(lambda c: bl.sweep(model_factory(), c, t_end=10.0, left=...,
                                            right=..., outputs=[...], reducer="peak",
                                            workers=1),
                         pieces)
    result = pd.concat(client.gather(futures), ignore_index=True)

Build the model and the profiles *inside* the mapped function (``model_factory``): profiles
hold lambdas, which do not pickle.  ``workers=1`` leaves the parallelism to Dask.
"""
from __future__ import annotations

import gc
import importlib
import math
import os
import sys
import time
import warnings
from typing import Callable, Mapping, Sequence

import numpy as np
import pandas as pd

from .roads import Placed, Profile, _finite_geometry, check_speed, wheel_tracks

_simulate = importlib.import_module("bumplib.simulate")   # bl.simulate is the function
GridRoad, ScanPlan, scan_outputs = (_simulate.GridRoad, _simulate.ScanPlan,
                                    _simulate.scan_outputs)

SNAP = 1e-9        # s: knots this close to a grid time are put on it (as wheel_inputs)


set_blas_threads, blas_threads = _simulate.set_blas_threads, _simulate.blas_threads


# --------------------------------------------------------------------------------------------
# batched road inputs on the grid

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
    Returns a :class:`bumplib.simulate.GridRoad` (``road.s`` (B, N+1, m) on demand).
    """
    n_steps = _simulate._grid(t_end, dt)
    _finite_geometry(x_start, lead_time)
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
    rows = _simulate.BlockRows.merge(L, B, m, nb, [(*index, X_all)])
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
    Knots = _simulate.Knots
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


# --------------------------------------------------------------------------------------------
# batched simulation

def _columns(model, outputs):
    cols = _simulate.output_names(outputs)
    if cols is None:
        raise ValueError("name the output columns to compute, e.g. outputs=['Z_ddot']")
    allowed = _simulate.column_names(model)
    unknown = [c for c in cols if c not in allowed]
    if unknown:
        raise KeyError(f"unknown output(s) {unknown}; available: {allowed}")
    if not cols:
        raise ValueError("ask for at least one output column")
    return cols


def simulate_roads(model, road: GridRoad, outputs: Sequence[str], x0=None,
                   out=None) -> np.ndarray:
    """Chosen columns for every road of a batch: array (B, N+1, p), t_k = k dt.

    Same numbers as ``bl.simulate(model, knots_b, …, outputs=outputs)`` for each road (to
    rounding); nothing but the requested columns is ever stored.  ``x0`` (2n,) or (B, 2n):
    initial ``[q, q̇]`` (default rest at equilibrium).
    """
    cols = _columns(model, outputs)
    plan = _simulate._plan(model, road.dt, cols)
    return scan_outputs(plan, road, _z0(plan, road, x0, len(model.coordinates)), out=out)


def _z0(plan, road, x0, n):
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


def model_stack(system, param_sets: Sequence[Mapping[str, float]], outputs=None):
    """Numeric matrices of one symbolic system for many parameter sets (stacked arrays).

    ``param_sets``: mappings, or a DataFrame with one column per parameter.  Returns a
    dict with M, C, K, B_r, B_rdot (B, n, ·) and ``outputs``: name -> rows dict of
    stacked arrays, plus coordinates and inputs — what :func:`plan_stack` needs.  One
    call of the cached, flat lambdified function for all sets (each entry evaluated on an
    array of the sets' parameter values); no LinearModel objects are built.
    """
    from .numeric import OUTPUT_GROUPS, check_parameters, lambdified

    names = [s.name for s in system.parameters]
    if isinstance(param_sets, pd.DataFrame):          # one column per parameter (fast)
        frame = param_sets
        param_sets = _Rows(frame)
    else:
        param_sets = list(param_sets)
        frame = None
    if not len(param_sets):
        raise ValueError("no parameter sets")
    check_parameters(system, param_sets[0], warn=False)   # names, kinds: once, in full
    table = frame[names].to_numpy(float) if frame is not None else \
        np.array([[float(p[n]) for n in names] for p in param_sets])
    kinds = {s.name: k for s, k in system.parameter_kinds.items()}
    bad = ~np.isfinite(table)
    for i, n in enumerate(names):
        if kinds.get(n) in ("mass", "inertia"):
            bad[:, i] |= table[:, i] <= 0
        elif kinds.get(n) in ("stiffness", "damping"):
            bad[:, i] |= table[:, i] < 0
    if bad.any():
        r, i = np.argwhere(bad)[0]
        check_parameters(system, param_sets[r], warn=False)   # raises the precise message
        raise ValueError(f"parameter {names[i]!r} = {table[r, i]} of set {r} is invalid")
    fn, layout = lambdified(system)
    B = len(table)
    flat = np.empty((sum(r * c for _, (r, c) in layout), B))
    for i, v in enumerate(fn([table[:, j] for j in range(len(names))])):
        flat[i] = v                     # an array over the sets, or a constant entry
    arrays, at = {}, 0
    for name, (r, c) in layout:
        arrays[name] = flat[at:at + r * c].T.reshape(B, r, c)
        at += r * c
    n, m = len(system.coordinate_names), len(system.input_names)
    stack = {k: np.ascontiguousarray(arrays[k]) for k in ("M", "C", "K", "B_r", "B_rdot")}
    stack.update(G=arrays["G"].reshape(B, n), coordinates=list(system.coordinate_names),
                 inputs=list(system.input_names))
    sizes = {"q": n, "q_dot": n, "q_ddot": n, "r": m, "r_dot": m}
    wanted = None if outputs is None else set(outputs)
    stack["outputs"] = {
        name: {g: arrays[(name, g)].reshape(B, sizes[g]) for g in OUTPUT_GROUPS}
        for name in system.outputs if wanted is None or name in wanted}
    return stack


class _Rows:
    """Rows of a DataFrame as mappings, on demand (for messages about one set)."""

    def __init__(self, frame):
        self.frame = frame

    def __len__(self):
        return len(self.frame)

    def __getitem__(self, i):
        return self.frame.iloc[int(i)].to_dict()


def plan_stack(stack, dt: float, columns: Sequence[str], block: int | None = None) -> ScanPlan:
    """One :class:`~bumplib.simulate.ScanPlan` for a stack of models (see model_stack)."""
    import scipy.linalg as sla

    M, C, K, B_r, B_rdot = (stack[k] for k in ("M", "C", "K", "B_r", "B_rdot"))
    Bm, n, m = B_r.shape
    try:
        np.linalg.cholesky(M)                        # validation only
    except np.linalg.LinAlgError:
        raise ValueError("a mass matrix of the stack is not positive definite") from None

    def Minv(Y):
        return np.linalg.solve(M, Y)

    E = Minv(B_rdot)
    MK, MC = Minv(K), Minv(C)
    A = np.zeros((Bm, 2 * n, 2 * n))
    A[:, :n, n:] = np.eye(n)
    A[:, n:, :n] = -MK
    A[:, n:, n:] = -MC
    Bs = np.concatenate([E, Minv(B_r - C @ E)], axis=1)
    ns = 2 * n
    Z = np.zeros((Bm, ns + 2 * m, ns + 2 * m))
    Z[:, :ns, :ns] = A * dt
    Z[:, :ns, ns:ns + m] = Bs * dt
    Z[:, ns:ns + m, ns + m:] = np.eye(m)
    with blas_threads(1):                            # many small matrices
        F = sla.expm(Z)
    Phi, G1, G2 = F[:, :ns, :ns], F[:, :ns, ns:ns + m], F[:, :ns, ns + m:]
    # rows of every requested column, stacked
    In, Im = np.eye(n), np.eye(m)
    groups = {
        "q": (np.broadcast_to(np.hstack([In, np.zeros((n, n))]), (Bm, n, 2 * n)),
              np.zeros((Bm, n, m)), np.zeros((Bm, n, m))),
        "q_dot": (np.broadcast_to(np.hstack([np.zeros((n, n)), In]), (Bm, n, 2 * n)), E,
                  np.zeros((Bm, n, m))),
        "q_ddot": (np.concatenate([-MK, -MC], axis=2), Minv(B_r - C @ E), E),
        "r": (np.zeros((Bm, m, 2 * n)), np.broadcast_to(Im, (Bm, m, m)),
              np.zeros((Bm, m, m))),
        "r_dot": (np.zeros((Bm, m, 2 * n)), np.zeros((Bm, m, m)),
                  np.broadcast_to(Im, (Bm, m, m))),
    }
    coords, inputs = stack["coordinates"], stack["inputs"]
    p = len(columns)
    Cy, Dy, Dd = np.zeros((Bm, p, 2 * n)), np.zeros((Bm, p, m)), np.zeros((Bm, p, m))
    for c, col in enumerate(columns):
        if col in coords:
            g, i = "q", coords.index(col)
        elif col.endswith("_ddot") and col[:-5] in coords:
            g, i = "q_ddot", coords.index(col[:-5])
        elif col.endswith("_dot") and col[:-4] in coords:
            g, i = "q_dot", coords.index(col[:-4])
        elif col in inputs:
            g, i = "r", inputs.index(col)
        elif col in stack["outputs"]:
            rows = stack["outputs"][col]
            for k, target in enumerate((Cy, Dy, Dd)):
                target[:, c] = sum(np.einsum("bi,bik->bk", rows[gg], groups[gg][k])
                                   for gg in rows)
            continue
        else:
            raise KeyError(f"unknown output {col!r}")
        Cy[:, c], Dy[:, c], Dd[:, c] = (a[:, i] for a in groups[g])
    return ScanPlan(A, Bs, Phi, G1, G2, Cy, Dy, Dd, dt,
                    block or _simulate.default_block(p))


def simulate_models(plan: ScanPlan, road: GridRoad, x0=None) -> np.ndarray:
    """Columns (B, N+1, p) for the B models of a stacked plan driven by one road."""
    if road.s.shape[0] != 1:
        raise ValueError("simulate_models takes ONE road (a GridRoad of batch size 1)")
    n = plan.ns // 2
    return scan_outputs(plan, road, _z0(plan, road, x0, n))


# --------------------------------------------------------------------------------------------
# reducers: (B, N+1) time series of one column -> (B,) metric

def _peak(y, t):
    # max |y| without an |y| copy; + 0.0 turns the −0.0 of an all-zero run into 0.0
    return np.maximum(y.max(axis=1), -y.min(axis=1)) + 0.0


def _rms(y, t):
    return np.sqrt(np.mean(y ** 2, axis=1))


def die_out_time(fraction: float = 0.05) -> Callable:
    """Reducer: the last time (s) |y| exceeds ``fraction`` of its peak (NaN if never)."""
    def reduce(y, t):
        a = np.abs(y)
        over = a > fraction * a.max(axis=1, keepdims=True)
        last = y.shape[1] - 1 - np.argmax(over[:, ::-1], axis=1)
        out = t[last].astype(float)
        out[~over.any(axis=1)] = np.nan
        return out
    reduce.__name__ = f"die_out_{fraction:g}"
    return reduce


def _a_w(weighting):
    def reduce(y, t):
        from . import comfort
        return np.array([comfort.rms(pd.Series(row, index=t), weighting=weighting)
                         for row in y])
    return reduce


REDUCERS = {
    "peak": _peak,                                  # max |y| over the run
    "max": lambda y, t: y.max(axis=1),
    "min": lambda y, t: y.min(axis=1),
    "rms": _rms,                                    # unweighted rms over the run
    "die_out": die_out_time(0.05),                  # last time |y| > 5 % of its peak (s)
    "a_w": _a_w("Wk"),                              # ISO 2631-1 Wk-weighted rms (m/s²)
    "a_w_Wd": _a_w("Wd"),
}


def _reducers(reducer) -> dict:
    if reducer is None:
        return {}
    if isinstance(reducer, str) or callable(reducer):
        reducer = [reducer]
    if isinstance(reducer, Mapping):
        items = list(reducer.items())
    else:
        items = [(r if isinstance(r, str) else getattr(r, "__name__", "metric"), r)
                 for r in reducer]
    out = {}
    for name, r in items:
        if isinstance(r, str):
            if r not in REDUCERS:
                raise ValueError(f"unknown reducer {r!r}; use one of {sorted(REDUCERS)} or "
                                 "a function f(y (B, N+1), t (N+1,)) -> (B,)")
            r = REDUCERS[r]
        if not callable(r):
            raise TypeError(f"reducer {name!r} is not callable")
        out[name] = r
    return out


# --------------------------------------------------------------------------------------------
# the sweep

ROAD_COLUMNS = ("speed", "left_scale", "right_scale", "scale")


class _Progress:
    """A one-line progress report on stderr, only once a run has taken ``after`` seconds."""

    def __init__(self, total: int, label: str = "sweep", after: float = 3.0,
                 enabled: bool | None = None, stream=None):
        self.total, self.label, self.after = total, label, after
        self.enabled = enabled
        self.t0 = time.perf_counter()
        self.last = 0.0
        self.shown = False
        self.stream = stream or sys.stderr

    def update(self, done: int):
        if self.enabled is False:
            return
        now = time.perf_counter() - self.t0
        if (self.enabled or now >= self.after) and (now - self.last >= 1.0 or done == self.total):
            rate = done / now if now > 0 else 0.0
            left = (self.total - done) / rate if rate > 0 else float("nan")
            self.stream.write(f"\r{self.label}: {done}/{self.total} cases, {now:.1f} s, "
                              f"~{left:.0f} s left ")
            self.stream.flush()
            self.last, self.shown = now, True

    def close(self):
        if self.shown:
            self.stream.write("\n")
            self.stream.flush()


def _cases_frame(cases) -> pd.DataFrame:
    if isinstance(cases, pd.DataFrame):
        df = cases.reset_index(drop=True)
    elif isinstance(cases, Mapping):       # numbers are broadcast to the arrays' length
        cols = {k: np.atleast_1d(np.asarray(v)) for k, v in cases.items()}
        sizes = {k: v.size for k, v in cols.items() if v.size != 1 or np.ndim(cases[k])}
        if len(set(sizes.values())) > 1:
            raise ValueError(f"case columns have different lengths {sizes}; give every "
                             "column one value per case (or one number for all), or build "
                             "all combinations with bl.sweeps.grid(...)")
        n = next(iter(sizes.values()), 1)
        df = pd.DataFrame({k: np.broadcast_to(v.reshape(-1), (n,)) for k, v in cols.items()})
    else:
        df = pd.DataFrame(list(cases))
    if len(df) == 0:
        raise ValueError("no cases to sweep")
    return df


def grid(**columns) -> pd.DataFrame:
    """All combinations of the given values: ``grid(speed=[5, 10], K_1L=[1e4, 2e4])``."""
    names = list(columns)
    mesh = np.meshgrid(*[np.atleast_1d(columns[k]) for k in names], indexing="ij")
    return pd.DataFrame({k: v.reshape(-1) for k, v in zip(names, mesh)})


class _Job:
    """Everything a chunk of cases needs: one per :func:`sweep` call, handed to every chunk
    (and, by fork, to the worker processes), so concurrent sweeps never share state."""

    def __init__(self, **kw):
        self.__dict__.update(kw)


def _run_chunk(job: _Job, i0: int, i1: int) -> pd.DataFrame:
    cases = job.cases.iloc[i0:i1]
    B = len(cases)
    t = np.arange(job.n_steps + 1) * job.dt
    static = {w: np.full(B, job.model.outputs[o].static) for w, o in job.tyres.items()}
    if job.param_cols:
        Y, static = _chunk_params(job, cases)
    elif job.road is None and job.reducers:      # reduce each cache-sized group of roads
        groups = []

        def consume(b0, b1, y):
            groups.append((b0, b1, _metrics(job, y, t), _tyre_minima(job, y)))
        _chunk_roads(job, cases, consume)
        metrics = {k: np.empty(B) for k in groups[0][2]}
        minima = {w: np.empty(B) for w in job.tyres}
        for b0, b1, mt, mn in groups:
            for k, v in mt.items():
                metrics[k][b0:b1] = v
            for w, v in mn.items():
                minima[w][b0:b1] = v
        return _frame(job, cases, metrics, minima, static, t)
    else:
        Y = _chunk_roads(job, cases)
    metrics = _metrics(job, Y, t) if job.reducers else Y
    return _frame(job, cases, metrics, _tyre_minima(job, Y), static, t)


def _tyre_minima(job, Y) -> dict:
    """{wheel: (B,) minimum dynamic tyre force (N)} from the tyre-force columns of Y."""
    return {w: Y[:, :, job.columns.index(o)].min(axis=1) for w, o in job.tyres.items()}


def _frame(job, cases, metrics, minima, static, t) -> pd.DataFrame:
    """The chunk's rows: case columns, metrics (or the long time series), tyre check."""
    tyre = {}
    if job.tyres:
        totals = np.stack([static[w] + minima[w] for w in job.tyres], axis=1)   # (B, wheels)
        tyre = {"min_tyre_force_N": totals.min(axis=1),
                "wheels_lifting": np.array([" ".join(w for w, on in zip(job.tyres, row) if on)
                                            for row in totals < 0])}
    if job.reducers:        # one constructor call: inserting columns one by one is slow
        return pd.DataFrame({**{c: cases[c].to_numpy() for c in cases.columns}, **metrics,
                             **tyre})
    out = _long_format(job, cases, metrics, t)
    reps = len(out) // len(cases)                     # one row per case and time step
    for key, value in tyre.items():
        out[key] = np.repeat(value, reps)
    return out


def _road_args(job, cases):
    B = len(cases)
    col = lambda name, default: (cases[name].to_numpy(float) if name in cases  # noqa: E731
                                 else np.full(B, default))
    both = col("scale", 1.0)
    return dict(speed=col("speed", np.nan), left_scale=col("left_scale", 1.0) * both,
                right_scale=col("right_scale", 1.0) * both)


def _chunk_roads(job, cases, consume=None):
    if job.road is not None:       # one fixed road for every case: nothing to batch
        road = job.road
        return np.repeat(simulate_roads(job.model, road, job.columns, job.x0), len(cases), 0)
    args = _road_args(job, cases)
    if np.isnan(args["speed"]).any():
        raise ValueError("cases need a 'speed' column (m/s) to drive the road layout, or "
                         "pass road=<knots DataFrame> for one fixed road")
    plan = _simulate._plan(job.model, job.dt, job.columns)
    road = road_batch(job.model, job.left, job.right, profile=job.profile, t_end=job.t_end,
                      dt=job.dt, x_start=job.x_start, lead_time=job.lead_time, block=plan.L,
                      **args)
    z0 = _z0(plan, road, job.x0, len(job.model.coordinates))
    if consume is not None:
        return scan_outputs(plan, road, z0, consume=consume)
    return scan_outputs(plan, road, z0)


def _chunk_params(job, cases):
    """(Y (B, N+1, columns), {wheel: (B,) static tyre force}) of a chunk of parameter sets."""
    base = dict(job.base_params)
    psets = [{**base, **{k: float(v) for k, v in row.items()}}
             for row in cases[job.param_cols].to_dict("records")]
    stack = model_stack(job.system, psets, job.columns)
    plan = plan_stack(stack, job.dt, job.columns, block=32)
    static = {}
    if job.tyres:           # the preload moves with the parameters: q0 = K⁻¹ G per set
        q0 = np.linalg.solve(stack["K"], stack["G"][..., None])[..., 0]
        static = {w: np.einsum("bn,bn->b", stack["outputs"][o]["q"], q0)
                  for w, o in job.tyres.items()}
    road_cols = [c for c in ROAD_COLUMNS if c in cases]
    if job.road is not None and not road_cols:
        road = _road_from_knots(job.model, job.road, job.n_steps, job.dt)
        return simulate_models(plan, road, job.x0), static
    # one road per distinct road setting in the chunk
    Y = np.empty((len(cases), job.n_steps + 1, len(job.columns)))
    keys = cases[road_cols].to_numpy(float) if road_cols else np.zeros((len(cases), 0))
    uniq, inv = np.unique(keys, axis=0, return_inverse=True)
    inv = inv.reshape(-1)
    for u in range(len(uniq)):
        idx = np.flatnonzero(inv == u)
        args = _road_args(job, cases.iloc[idx[:1]])
        road = road_batch(job.model, job.left, job.right, profile=job.profile,
                          t_end=job.t_end, dt=job.dt, x_start=job.x_start,
                          lead_time=job.lead_time, **args)
        sub = _subplan(plan, idx)
        Y[idx] = simulate_models(sub, road, job.x0)
    return Y, static


def _subplan(plan, idx):
    if len(idx) == plan.Mb:
        return plan
    return ScanPlan(plan.A[idx], plan.B[idx], plan.Phi[idx], plan.G1[idx], plan.G2[idx],
                    plan.Cy[idx], plan.Dy[idx], plan.Dd[idx], plan.dt, plan.L)


def _road_from_knots(model, knots, n_steps, dt):
    kdf = _simulate._as_knots(model, knots)
    kn = _simulate.Knots(kdf.index.to_numpy(float), kdf.to_numpy(float))
    return _simulate.grid_road(kn, n_steps, dt)


def _long_format(job, cases, Y, t):
    """Case columns and the time series Y (B, N+1, ·) of the requested outputs, one row
    per case and time."""
    out = cases.reset_index(drop=True)
    B, N1, _ = Y.shape
    long = out.loc[np.repeat(np.arange(B), N1)].reset_index(drop=True)
    long.insert(len(long.columns), "t", np.tile(t, B))
    for c, name in enumerate(job.outputs):
        long[name] = Y[:, :, c].reshape(-1)
    return long


def _metrics(job, Y, t) -> dict:
    """``{"<output>_<reducer>": (B,) values}`` of time series Y (B, N+1, p)."""
    B = Y.shape[0]
    out = {}
    for c, name in enumerate(job.outputs):
        for rname, fn in job.reducers.items():
            v = fn(Y[:, :, c], t)
            try:
                v = np.asarray(v, float)
            except (TypeError, ValueError):
                raise TypeError(f"reducer {rname!r} returned {type(v).__name__}, not numbers; "
                                f"{REDUCER_CONTRACT}") from None
            if v.shape != (B,):
                raise ValueError(f"reducer {rname!r} returned shape {v.shape} for {B} runs of "
                                 f"{Y.shape[1]} samples; {REDUCER_CONTRACT}")
            out[f"{name}_{rname}"] = v
    return out


#: what every reducer must do (said by the errors about one that does not)
REDUCER_CONTRACT = ("a reducer takes y (runs, samples) and t (samples,) and returns one value "
                    "per run, shape (runs,), e.g. lambda y, t: y.max(axis=1)")


def _available_cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def sweep(model, cases, *, outputs: Sequence[str], reducer="peak", t_end: float,
          dt: float = 1e-3, left: Profile | None = None, right: Profile | None = None,
          profile: Profile | None = None, road: pd.DataFrame | None = None,
          x0=None, x_start: float = 0.0, lead_time: float = 0.0,
          chunk: int | None = None, workers: int | None = None,
          progress: bool | None = None, check_tyres: bool = True) -> pd.DataFrame:
    """Simulate many cases of one model and reduce each run to a few numbers.

    Parameters
    ----------
    model : LinearModel
        The vehicle (for parameter sweeps: the base vehicle, built from its symbolic
        system — every model of ``bumplib.models`` is; its ``params`` are the defaults of
        every case, its ``system`` gives the matrices of the others).
    cases : DataFrame, dict of arrays or list of dicts, one row per case.  Columns:
        ``speed`` (m/s) with ``left``/``right``/``profile`` road layouts; ``left_scale``,
        ``right_scale``, ``scale`` (height factors, default 1); any other column is a model
        parameter (SI).  :func:`grid` builds full factorials.
    outputs : column names as in :func:`bumplib.simulate` (e.g. ``["Z_ddot", "Z_a_ddot"]``);
        only these are computed and kept.
    reducer : name, function, list or dict of them; names: ``peak`` (max |y|), ``max``,
        ``min``, ``rms``, ``die_out`` (last time |y| > 5 % of its peak, s), ``a_w`` (ISO
        2631-1 Wk-weighted rms, m/s²), ``a_w_Wd``; a function takes ``y`` (B, N+1) and
        ``t`` (N+1,) and returns (B,).  ``None`` returns the time series in long format
        (one row per case and time step; large).
    t_end, dt : s.  road : a knots DataFrame used for every case instead of a layout.
    x0 : initial [q, q̇] (2n,), default rest.  x_start, lead_time : as in ``wheel_inputs``.
    chunk : cases simulated together; default 64 roads or 32 parameter sets.  Memory
        holds the road samples of one chunk near its bumps and, for parameter sets or
        ``reducer=None``, chunk × (N+1) × len(outputs) floats of time series (road
        sweeps with reducers reduce a few roads at a time, inside the CPU cache).
    workers : processes (each with one BLAS thread): this one and forked copies, each
        taking an equal share of the chunks (threads where fork is unavailable or the
        sweep runs outside the main thread); default: all cores when the first chunk (a
        quarter of ``chunk``, run alone) says the rest would take more than about 1 s.
        Sweeps in several threads at once are independent (each call holds its own job).
    progress : show a progress line (default: only when the sweep runs longer than 3 s).
    check_tyres : for a model with gravity and tyre-force outputs (every model in
        ``bumplib.models``), also compute the tyre forces and add the columns
        ``min_tyre_force_N`` (the smallest total tyre force, static + dynamic, of any wheel
        over the run) and ``wheels_lifting`` (the inputs whose tyre force becomes tensile,
        space-separated, "" if none), with one :class:`~bumplib.simulate.WheelLiftWarning`
        for the sweep when any case lifts a wheel: the linear result is not physical there.
        It costs one more output column per wheel; ``False`` skips it.

    Returns
    -------
    DataFrame, one row per case: the case's columns, then ``<output>_<reducer>`` columns.

    Large studies: see the module docstring for running pieces of ``cases`` on a Dask
    cluster.
    """
    df = _cases_frame(cases)
    n_steps = _simulate._grid(t_end, dt)
    outputs = _columns(model, outputs)
    reducers = _reducers(reducer)
    param_cols = [c for c in df.columns if c not in ROAD_COLUMNS]
    base_params = {}
    system = None
    if param_cols:
        system = getattr(model, "system", None)
        if system is None:
            raise ValueError(f"columns {param_cols} are not road settings {ROAD_COLUMNS}, so "
                             "they must be model parameters, but the model has no symbolic "
                             "system to take other parameter values from (it was built from "
                             "matrices, or changed with replace()); build it from its "
                             "system, e.g. bl.models.quarter_car.build(params), to sweep "
                             "parameters")
        names = [s.name for s in system.parameters]
        unknown = [c for c in param_cols if c not in names]
        if unknown:
            raise ValueError(f"case columns {unknown} are neither road settings "
                             f"{ROAD_COLUMNS} nor parameters of {system.name!r} ({names})")
        if model.params is None:
            raise ValueError("the model has no params to take the defaults from; build it "
                             "with from_system/build(params)")
        base_params = dict(model.params)
    if road is None and left is None and right is None and profile is None:
        raise ValueError("give a road layout (left=/right=/profile= Profiles with a 'speed' "
                         "column in cases) or one fixed road=<knots DataFrame>")
    if road is not None and any(c in df for c in ROAD_COLUMNS):
        raise ValueError("road= is one fixed road; cases cannot also set speed/scales")
    if x0 is not None:
        x0 = _simulate.initial_state(model, x0)
    if param_cols:
        _check_parameter_sets(system, base_params, df, param_cols, dt)
    else:
        _simulate.check_time_step(model, dt)
    chunk = int(chunk or (32 if param_cols else 64))
    tyres = dict(model.tyre_forces) if check_tyres and model.gravity is not None else {}
    columns = outputs + [o for o in tyres.values() if o not in outputs]
    job = _Job(model=model, cases=df, outputs=outputs, columns=columns, tyres=tyres,
                reducers=reducers, t_end=t_end,
                dt=dt, n_steps=n_steps, left=left, right=right, profile=profile, road=road,
                system=system, base_params=base_params, param_cols=param_cols, x0=x0,
                x_start=x_start, lead_time=lead_time)
    # a short first chunk: it runs alone, to estimate whether forking the rest pays off
    first = min(len(df), max(1, chunk // 4))
    bounds = [(0, first)] + [(i, min(i + chunk, len(df))) for i in range(first, len(df), chunk)]
    bar = _Progress(len(df), enabled=progress)
    try:
        with blas_threads(1):      # many small products: BLAS threads only add overhead
            t0 = time.perf_counter()
            parts = [_run_chunk(job, *bounds[0])]
            bar.update(bounds[0][1])
            rest = bounds[1:]
            est = (time.perf_counter() - t0) * (len(df) - first) / first
            cores = _available_cores()
            if workers is None:
                workers = cores if (est > 1.0 and cores > 1) else 1
            workers = max(1, min(int(workers), len(rest) or 1))
            if workers > 1 and rest:
                parts += _run_parallel(job, rest, workers, bar, bounds[0][1])
            else:
                for i0, i1 in rest:
                    parts.append(_run_chunk(job, i0, i1))
                    bar.update(i1)
    finally:
        bar.close()
    res = pd.concat(parts, ignore_index=True)
    if tyres:
        _warn_wheel_lift(model, res, len(df))
    return res


def _check_parameter_sets(system, base_params, df, param_cols, dt):
    """Before any work, for all parameter sets at once (what :func:`from_system` checks for
    one): values outside the ranges of road vehicles and natural frequencies outside
    0.3–100 Hz (one :class:`PlausibilityWarning` each, counting the sets), a singular
    stiffness matrix (:class:`ParameterError`, naming the case) and the time step against
    the fastest mode of any set (:class:`~bumplib.simulate.TimeStepWarning`).  About 15 ms
    per 1000 sets of an 8-DoF car."""
    from . import plausibility as pl
    from .numeric import parameter_kinds

    names = [s.name for s in system.parameters]
    kinds = parameter_kinds(system)
    sets = pd.DataFrame({n: df[n].to_numpy(float) if n in df else
                         np.full(len(df), float(base_params[n])) for n in names})
    stack = model_stack(system, sets, outputs=[])
    table = sets.to_numpy()
    pl.warn_values(names, kinds, table, f"{system.name}: ")
    M, K, coords = stack["M"], stack["K"], stack["coordinates"]
    Kt, _ = pl.mass_scaled(M, K)
    w2 = np.linalg.eigvalsh(0.5 * (Kt + np.swapaxes(Kt, -1, -2)))    # (sets, n), ascending
    singular = w2[:, 0] <= pl.SINGULAR_RTOL * np.abs(w2).max(axis=1)
    if singular.any():
        i = int(np.argmax(singular))
        pl.check_static_equilibrium(M[i], K[i], coords, f"{system.name}: case {i}",
                                    pl.parameter_hints(names, kinds, table[i]))
    freqs = np.sqrt(np.clip(w2, 0.0, None)) / (2 * math.pi)

    def name(i, j):                       # the dominant coordinate(s) of mode j of set i
        f, phi = pl.mode_frequencies(M[i], K[i])
        return pl.dominant(f, phi, M[i], j, coords)
    lo, hi = pl.FREQUENCY_RANGE_HZ
    for side, bad in (("low", freqs < lo), ("high", freqs > hi)):
        rows = np.flatnonzero(bad.any(axis=1))
        if rows.size:
            i = rows[0]
            j = int(np.flatnonzero(bad[i])[0 if side == "low" else -1])
            where = (f"{system.name}: in {rows.size} of {len(sets)} parameter sets "
                     f"(e.g. case {i}) a ")
            pl.warn_outside(pl.frequency_messages([freqs[i, j]], [name(i, j)], where)[0])
    i = int(np.argmax(freqs[:, -1]))
    _simulate.check_time_step(_FastestMode(system.name, float(freqs[i, -1]),
                                           name(i, freqs.shape[1] - 1)), dt)


class _FastestMode:
    """What :func:`bumplib.simulate.check_time_step` needs of a model: name, fastest mode."""

    def __init__(self, name, hz, coordinate):
        self.name, self._mode = name, (hz, coordinate)

    def fastest_mode(self):
        return self._mode


def _warn_wheel_lift(model, res, n_cases):
    lifting = res["wheels_lifting"].to_numpy() != ""
    if "t" in res.columns:                       # long format: one flag per case
        lifting = lifting.reshape(n_cases, -1)[:, 0]
        worst = res["min_tyre_force_N"].to_numpy().reshape(n_cases, -1)[:, 0]
    else:
        worst = res["min_tyre_force_N"].to_numpy()
    if lifting.any():
        wheels = sorted(set(" ".join(res["wheels_lifting"]).split()))
        warnings.warn(
            f"{model.name}: {int(lifting.sum())} of {n_cases} cases lift a wheel "
            f"({', '.join(wheels)}; lowest total tyre force {worst.min():.0f} N): the linear "
            "result is not physical there — see the columns wheels_lifting and "
            "min_tyre_force_N", _simulate.WheelLiftWarning, stacklevel=3)


def _run_parallel(job, bounds, workers, bar, done):
    """Chunks split into ``workers`` contiguous shares: this process runs the first, forked
    copies of it the others (no pool, no pickling of the model; only the reduced frames
    come back).  Without fork (Windows, macOS spawn, or outside the main thread, see
    :func:`_fork_ok`): threads, which overlap less."""
    shares = [[bounds[i] for i in idx] for idx in
              np.array_split(np.arange(len(bounds)), workers) if idx.size]
    if not _fork_ok():
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(workers) as pool:
            out = []
            parts = pool.map(lambda b: _run_chunk(job, *b), bounds)
            for (i0, i1), part in zip(bounds, parts):
                out.append(part)
                done += i1 - i0
                bar.update(done)
        return out
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    children = []
    mine = shares[-1]  # array_split makes the last share the smallest: this process ran
    #                    the first chunk already, so it takes that one
    gc.freeze()        # the children's collector must not touch (and so copy) every page
    try:
        for share in shares[:-1]:
            recv, send = ctx.Pipe(duplex=False)
            # fork: the child gets this process's memory, job included (nothing is pickled)
            proc = ctx.Process(target=_child, args=(job, share, send), daemon=True)
            proc.start()
            send.close()
            children.append((proc, recv, share))
        own = []
        for i0, i1 in mine:
            own.append(_run_chunk(job, i0, i1))
            done += (i1 - i0) * len(shares)          # the others run as fast
            bar.update(min(done, bar.total))
        out = []
        for proc, recv, share in children:
            try:
                status, payload = recv.recv()
            except EOFError:
                raise RuntimeError(f"a sweep worker process died (exit code "
                                   f"{proc.exitcode}) on cases {share[0][0]}-{share[-1][1] - 1}")
            proc.join()
            if status == "error":
                raise payload
            out += payload
        return out + own
    finally:
        gc.unfreeze()
        for proc, recv, _ in children:
            if proc.is_alive():
                proc.terminate()
            recv.close()


def _child(job, share, conn):
    try:
        conn.send(("ok", [_run_chunk(job, i0, i1) for i0, i1 in share]))
    except BaseException as exc:            # noqa: BLE001 - re-raised in the parent
        try:
            conn.send(("error", exc))
        except Exception:                   # an exception that does not pickle
            conn.send(("error", RuntimeError(f"{type(exc).__name__}: {exc}")))
    finally:
        conn.close()


def _fork_ok() -> bool:
    """Fork workers only where the OS can, and only from the main thread: forking while
    other threads run (a Dask worker's, a second sweep's) can copy a lock they hold into
    the child, which then waits for it forever.  Elsewhere the workers are threads."""
    import multiprocessing as mp
    import threading

    return ("fork" in mp.get_all_start_methods()
            and threading.current_thread() is threading.main_thread())
