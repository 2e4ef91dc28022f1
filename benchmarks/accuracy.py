"""Accuracy of ``bl.simulate`` at the default dt = 1 ms (issue 17), for the README.

Piecewise-linear roads (trapezoids, rectangles, ramps, steps; knots anywhere) are
integrated exactly (first-order hold; property tests check 1e-9 against scipy.signal.lsim,
the benchmark 1e-15).  Smooth shapes are sampled every dt and joined linearly, an O(dt²)
approximation; this script measures that error against ``solve_ivp`` (DOP853, rtol 1e-12)
on the exact smooth road, for the shipped quarter car and Viet Dung 2025 8-DoF car, and
prints max |error| / max |value| per output at dt = 1 ms and 2 ms.

Run:  .venv/bin/python benchmarks/accuracy.py   (about 5 minutes: the reference is slow)
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

import bumplib as bl


def reference(model, profiles, speed, t_eval):
    """DOP853 at rtol 1e-12 driven by the exact profile heights and slopes."""
    tracks = bl.roads.wheel_tracks(model, profiles.get("left"), profiles.get("right"),
                                   profiles.get("profile"))
    n = len(model.coordinates)
    Minv = np.linalg.inv(model.M)

    def road(t):
        x = np.array([speed * t - a for _, a, _, _ in tracks])
        r = np.array([p.height(np.array([xi]))[0] for xi, (_, _, _, p) in zip(x, tracks)])
        rd = np.array([speed * p.slope(np.array([xi]))[0]
                       for xi, (_, _, _, p) in zip(x, tracks)])
        return r, rd

    def f(t, x):
        r, rd = road(t)
        return np.concatenate([x[n:], Minv @ (model.B_r @ r + model.B_rdot @ rd
                                              - model.C @ x[n:] - model.K @ x[:n])])
    kinks = sorted({(b + a) / speed for _, a, _, p in tracks for b in p.breakpoints()
                    if 0 < (b + a) / speed < t_eval[-1]})
    edges = np.unique([t_eval[0], *kinks, t_eval[-1]])
    x, Q, QD = np.zeros(2 * n), [], []
    for lo, hi in zip(edges[:-1], edges[1:]):
        last = hi == edges[-1]
        sel = t_eval[(t_eval >= lo) & ((t_eval < hi) | last)]
        sol = solve_ivp(f, (lo, hi), x, method="DOP853", rtol=1e-12, atol=1e-15,
                        t_eval=sel if last else np.append(sel, hi))
        X = sol.y.T[:len(sel)]
        Q.append(X[:, :n])
        QD.append(np.array([f(t, xx)[n:] for t, xx in zip(sel, X)]))
        x = sol.y[:, -1]
    return np.vstack(Q), np.vstack(QD), np.array(kinks)


def errors(model, profiles, speed, t_end, columns, dt):
    knots = bl.roads.wheel_inputs(model, speed=speed, t_end=t_end, dt=dt, **profiles)
    res = bl.simulate(model, knots, t_end=t_end, dt=dt, check_tyres=False)
    t = res.index.to_numpy()
    q, qdd, kinks = reference(model, profiles, speed, t)
    near = np.zeros(t.size, bool)        # q̈ jumps at a kink: compare one step away
    for k in kinks:
        near |= np.abs(t - k) < 1.5 * dt
    out = {}
    for c in columns:
        if c.endswith("_ddot"):
            ref = qdd[:, model.coordinates.index(c[:-5])]
            ours, ref_ok = res[c].to_numpy()[~near], ref[~near]
            out[c] = np.abs(ours - ref_ok).max() / np.abs(ref).max()
        else:
            ref = q[:, model.coordinates.index(c)]
            out[c] = np.abs(res[c].to_numpy() - ref).max() / np.abs(ref).max()
    return out


def main():
    qc = bl.models.quarter_car.build(bl.load_params("quarter_car"))
    vd = bl.models.viet_dung_2025
    car = vd.build(bl.load_params("viet_dung_2025"))
    semi = vd.road_profiles("semi-sine")
    cases = [
        ("quarter car, half-sine 0.08 x 0.5 m, 20 km/h", qc,
         {"profile": bl.roads.half_sine(0.08, 0.5, x0=2.0)}, bl.kmh(20), 3.0),
        ("quarter car, half-sine 0.10 x 2 m, 30 km/h", qc,
         {"profile": bl.roads.half_sine(0.10, 2.0, x0=2.0)}, bl.kmh(30), 3.0),
        ("quarter car, 1-cos 0.05 x 1 m, 40 km/h", qc,
         {"profile": bl.roads.haversine(0.05, 1.0, x0=2.0)}, bl.kmh(40), 3.0),
        ("quarter car, circular arc 0.10 x 3.7 m, 20 km/h", qc,
         {"profile": bl.roads.circular_arc(0.10, 3.7, x0=2.0)}, bl.kmh(20), 3.0),
        ("Viet Dung 8-DoF, semi-sine road (Eqs 9-10), 30 km/h", car,
         {"left": semi["left"], "right": semi["right"]}, bl.kmh(30), 6.0),
    ]
    print("max |error| / max |value| against DOP853 (rtol 1e-12) on the smooth road")
    for label, model, prof, v, t_end in cases:
        cols = [model.coordinates[0], model.coordinates[0] + "_ddot",
                model.coordinates[-1] + "_ddot"]
        e1 = errors(model, prof, v, t_end, cols, 1e-3)
        e2 = errors(model, prof, v, t_end, cols, 2e-3)
        print(f"{label}:")
        for c in cols:
            print(f"    {c:10s} dt = 1 ms: {e1[c]:.1e}   dt = 2 ms: {e2[c]:.1e}   "
                  f"ratio {e2[c] / e1[c]:.2f}")


if __name__ == "__main__":
    main()
