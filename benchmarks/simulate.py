"""Benchmark of bumplib's simulator (issues 5, 22): one line per target, exits 1 if missed.

Run:  make benchmark   (or .venv/bin/python benchmarks/simulate.py; about a minute on 2
cores).  Every comparison is measured side by side in this one run and printed as a ratio;
the machine's load (os.getloadavg) is printed at the start and the end.

Workload (issue 5): the Viet Dung 2025 8-DoF car + seat (Tab. 1), four half-sine bumps per
side (Eqs (9)-(10): 0.10 m left, 0.15 m right, 2 m long, staggered), 10 s at dt = 1 ms.

Definitions used below
* peak: the matrix-multiply rate of this machine, measured here with a large numpy matmul
  on all cores (best of a few).  Peak sims/s = peak FLOP/s / (2 N ns²): the cost of the
  bare state update x ← Φ x for N = 10 000 steps and ns = 16 states, done at full matmul
  speed.  "fraction of peak" = measured sims/s / peak sims/s.  An info line also gives it
  counting the whole first-order-hold update x ← Φ x + Γ1 u_k + Γ2 u_k+1 (m = 4 inputs),
  2 N ns (ns + 2m) per run, 1.5 times larger.
* single simulation: ``bl.simulate(model, knots, t_end=10, outputs=[Z_ddot, Z_a_ddot])``
  (the public DataFrame path, incl. the tyre-lift check) vs ``scipy.integrate.solve_ivp``
  RK45, rtol = 1e-8 (default atol), on the same piecewise-linear road (knots), with
  accelerations from its states, and vs ``scipy.signal.lsim`` (first-order hold on the
  grid, all states); all timed as the best of several runs.  Errors are
  max |a − a_ref| / max |a_ref| against lsim (an independent first-order-hold
  implementation, exact for this road).
* batches: ``bl.sweep(...)`` including building the road inputs from the profiles, with
  the outputs of the issue's workload only (``check_tyres=False``); one info line gives the
  rate with the default wheel-lift check (four tyre-force columns more), one the time spent
  building the road inputs alone (``road_batch``, chunks of 64 as in the sweep).
  Each batch is also run as a plain loop of ``bl.simulate`` (per case: ``wheel_inputs``
  and ``bl.simulate`` for roads, ``build`` and ``bl.simulate`` for parameter sets, then the
  peak), on the first 100 cases; the ratio is per case.
* cold start: a fresh interpreter running ``import bumplib`` and building every model in
  ``bumplib.models.available()`` from its parameter file.
* the 10⁵-case study: ``bumplib.bump_map.design_study()`` (notebook 08): five vehicles ×
  four shapes × 10 lengths × 10 heights × 50 speeds, 4 s each with the wheel-lift check,
  on all cores, building the vehicles included; its peak RSS.

Timings are noisy on a shared machine; the numbers are medians/best of a few runs.
"""
from __future__ import annotations

import os
import resource
import subprocess
import sys
import textwrap
import time
import warnings

import numpy as np
import pandas as pd

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import bumplib as bl  # noqa: E402
from bumplib.discretisation import output_rows, state_space  # noqa: E402
from bumplib.grid_road import grid_road  # noqa: E402
from bumplib.knots import Knots  # noqa: E402
from bumplib.road_batch import road_batch  # noqa: E402
from bumplib.scan_plan import ScanPlan  # noqa: E402
from bumplib.simulation import simulate_reference  # noqa: E402
from bumplib.workers import available_cores  # noqa: E402

T_END, DT = 10.0, 1e-3
OUTPUTS = ["Z_ddot", "Z_a_ddot"]
TARGETS = {"single_ratio": 100.0, "roads_fraction": 0.5, "params_sims_s": 2000.0,
           "cold_start_s": 3.0, "study_s": 30.0}
LOOP_CASES = 100     # cases of each batch also run through a plain loop of bl.simulate
RESULTS = []


def report(name, value, target, ok, unit="", note=""):
    status = "ok" if ok else ("MISSED" if ok is False else "info")
    RESULTS.append((name, ok))
    tgt = "" if target is None else f"  (target {target})"
    print(f"{name:<44s} {value:>12s} {unit:<8s}{tgt}  [{status}] {note}", flush=True)


# --------------------------------------------------------------------------------------------
def workload():
    """Model and road of the issue: Viet Dung 2025 Tab. 1 car, four semi-sine bumps per side."""
    from bumplib.papers import viet_dung_2025 as vd
    vdm = bl.models.viet_dung_2025
    model = vdm.build(bl.load_params("viet_dung_2025"))
    prof = vd.road_profiles("semi-sine")                 # Eqs (9)-(10)
    return model, prof["left"], prof["right"], "Viet Dung 2025 8-DoF + seat (Tab. 1)"


# --------------------------------------------------------------------------------------------
def matmul_peak():
    """FLOP/s of a large matmul on all cores (best of 3)."""
    n = 2000
    rng = np.random.default_rng(0)
    a, b = rng.random((n, n)), rng.random((n, n))
    a @ b
    best = np.inf
    for _ in range(3):
        t = time.perf_counter()
        a @ b
        best = min(best, time.perf_counter() - t)
    return 2 * n**3 / best


def timeit(f, repeat=7, number=1):
    f()
    ts = []
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(number):
            f()
        ts.append((time.perf_counter() - t) / number)
    return float(np.median(ts)), float(np.min(ts))


def accelerations(model, X, knots, tk):
    """Z_ddot, Z_a_ddot from states x = [q, q̇ − E r] (same ṙ convention as bl.simulate)."""
    road = grid_road(Knots(knots.index.to_numpy(float), knots.to_numpy(float)), tk.size - 1,
                     DT)
    Cy, Dy, Dd = output_rows(model, OUTPUTS)
    return X @ Cy.T + road.s[0] @ Dy.T + road.rdot()[0] @ Dd.T


def single(model, left, right):
    from scipy import signal
    from scipy.integrate import solve_ivp

    V = 30 / 3.6
    knots = bl.roads.wheel_inputs(model, left, right, speed=V, t_end=T_END, dt=DT)
    tk = np.arange(int(round(T_END / DT)) + 1) * DT
    A, B, E = state_space(model)
    tkn, vkn = knots.index.to_numpy(float), knots.to_numpy(float)
    dv = np.diff(vkn, axis=0)
    span = np.diff(tkn)
    slope = np.divide(dv, span[:, None], out=np.zeros_like(dv), where=span[:, None] > 0)

    def road(t):
        i = min(max(int(np.searchsorted(tkn, t, side="right")) - 1, 0), tkn.size - 2)
        return vkn[i] + (t - tkn[i]) * slope[i]

    def rhs(t, x):
        return A @ x + B @ road(t)

    x0 = np.zeros(A.shape[0])
    t_rk = np.inf
    for _ in range(3):                      # best of 3 (shared machine)
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, T_END), x0, method="RK45", rtol=1e-8, t_eval=tk)
        t_rk = min(t_rk, time.perf_counter() - t0)
    if not sol.success:
        raise RuntimeError(sol.message)
    # reference: scipy.signal.lsim, first-order hold on the grid (knots are the grid here)
    on_grid = np.allclose(tkn, tk) if tkn.size == tk.size else False
    u_grid = Knots(tkn, vkn).right(tk)[0]
    ns = A.shape[0]
    sys_ss = (A, B, np.eye(ns), np.zeros((ns, B.shape[1])))
    t_lsim = np.inf
    for _ in range(3):                      # best of 3
        t0 = time.perf_counter()
        _, _, X_ref = signal.lsim(sys_ss, u_grid, tk, X0=x0, interp=True)
        t_lsim = min(t_lsim, time.perf_counter() - t0)
    a_ref = accelerations(model, X_ref, knots, tk)
    a_rk = accelerations(model, sol.y.T, knots, tk)
    warnings.simplefilter("ignore", bl.WheelLiftWarning)
    med, best = timeit(lambda: bl.simulate(model, knots, t_end=T_END, dt=DT, outputs=OUTPUTS),
                       repeat=30)
    ours = bl.simulate(model, knots, t_end=T_END, dt=DT, outputs=OUTPUTS).to_numpy()
    err = lambda a: np.max(np.abs(a - a_ref).max(0) / np.abs(a_ref).max(0))  # noqa: E731
    e_rk, e_ours = err(a_rk), err(ours)
    ratio = t_rk / best
    report("single: RK45 rtol=1e-8 time (best of 3)", f"{t_rk * 1e3:.1f}", None, None, "ms",
           f"{sol.nfev} rhs calls, default atol 1e-6")
    report("single: bl.simulate time (best of 30)", f"{best * 1e3:.2f}", None, None, "ms",
           f"median {med * 1e3:.2f} ms")
    report("single: speed-up over RK45", f"{ratio:.0f}x", f">= {TARGETS['single_ratio']:.0f}x",
           ratio >= TARGETS["single_ratio"], "", f"(median/median about {t_rk / med:.0f}x)")
    report("single: scipy.signal.lsim time (best of 3)", f"{t_lsim * 1e3:.1f}", None, None,
           "ms", f"bl.simulate is {t_lsim / best:.0f}x faster (lsim: all {ns} states)")
    note = "" if on_grid else "(reference lsim samples the knots on the grid)"
    report("single: accel error ours vs RK45", f"{e_ours:.1e}", "<= RK45's", e_ours <= e_rk,
           "rel", f"RK45 {e_rk:.1e} {note}")
    ref_loop = timeit(lambda: simulate_reference(model, knots, t_end=T_END, dt=DT,
                                                 outputs=OUTPUTS), repeat=2)[0]
    report("single: reference loop (info)", f"{ref_loop * 1e3:.1f}", None, None, "ms",
           f"blocked scan is {ref_loop / med:.0f}x faster")
    return knots


def road_cases(n=1000, seed=1):
    rng = np.random.default_rng(seed)
    return pd.DataFrame({"speed": rng.uniform(25, 40, n) / 3.6,
                         "left_scale": rng.uniform(0.5, 1.5, n),
                         "right_scale": rng.uniform(0.5, 1.5, n)})


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def sweep_rates(name, run, n, peak_sims):
    """Sims/s of ``run(workers)`` in one process and on all cores (best of 3 each)."""
    rates, res = {}, None
    for label, workers in (("1 process", 1), ("all cores", available_cores())):
        best = np.inf
        for _ in range(3):                  # best of 3 (shared machine)
            t = time.perf_counter()
            res = run(workers)
            best = min(best, time.perf_counter() - t)
        rates[label] = n / best
        report(f"{name}: sims/s ({label})", f"{rates[label]:.0f}", None, None, "sims/s",
               f"{rates[label] / peak_sims:.0%} of peak")
    return rates, res


def batch_roads(model, left, right, peak_sims):
    cases = road_cases()
    kw = dict(outputs=OUTPUTS, reducer="peak", t_end=T_END, dt=DT, left=left, right=right,
              progress=False, check_tyres=False)
    rates, res = sweep_rates("roads x1000", lambda w: bl.sweep(model, cases, workers=w, **kw),
                             len(cases), peak_sims)
    assert len(res) == len(cases) and np.all(np.isfinite(res.filter(like="_peak")))
    frac = max(rates.values()) / peak_sims
    report("roads x1000: fraction of 2-core matmul peak", f"{frac:.0%}",
           f">= {TARGETS['roads_fraction']:.0%}", frac >= TARGETS["roads_fraction"], "",
           "incl. building the road inputs")
    ns, m = 2 * len(model.coordinates), len(model.inputs)
    report("roads x1000: same, counting x <- Phi x + G u", f"{frac * (ns + 2 * m) / ns:.0%}",
           None, None, "", f"(2 N ns (ns + 2m) per run, {m} inputs at both interval ends)")
    # where the time goes: the road inputs alone, built chunk by chunk as bl.sweep does
    L = ScanPlan.for_model(model, DT, OUTPUTS).L

    def roads_only():
        for i in range(0, len(cases), 64):
            part = cases.iloc[i:i + 64]
            road_batch(model, left, right, speed=part["speed"].to_numpy(), t_end=T_END,
                       dt=DT, left_scale=part["left_scale"].to_numpy(),
                       right_scale=part["right_scale"].to_numpy(), block=L)
    per_run = min(timed(roads_only) for _ in range(3)) / len(cases)
    one = 1.0 / rates["1 process"]
    report("roads x1000: building the road inputs alone", f"{per_run * 1e6:.0f}", None, None,
           "us/run", f"({per_run / one:.0%} of the 1-process time, {one * 1e6:.0f} us/run; "
           "the rest is the scan and the reduction)")
    sides = {name: side for name, (_, side) in model.input_positions.items()}
    left_cols = [c for c in model.inputs if sides[c] == "left"]
    right_cols = [c for c in model.inputs if sides[c] == "right"]

    def loop():                             # the same cases, one bl.simulate each
        out = []
        for row in cases.iloc[:LOOP_CASES].itertuples():
            knots = bl.roads.wheel_inputs(model, left, right, speed=row.speed, t_end=T_END,
                                          dt=DT)
            knots[left_cols] *= row.left_scale          # heights scale the road inputs
            knots[right_cols] *= row.right_scale
            res = bl.simulate(model, knots, t_end=T_END, dt=DT, outputs=OUTPUTS,
                              check_tyres=False)
            out.append(res.abs().max().to_numpy())
        return np.array(out)
    per_loop = min(timed(loop) for _ in range(2)) / LOOP_CASES
    report("roads x1000: vs a plain loop of bl.simulate", f"{per_loop * rates['1 process']:.0f}x",
           None, None, "", f"(loop {per_loop * 1e3:.2f} ms/case incl. wheel_inputs, on "
           f"{LOOP_CASES} cases; sweep in one process)")
    warnings.simplefilter("ignore", bl.WheelLiftWarning)
    kw["check_tyres"] = True
    best = min(timed(lambda: bl.sweep(model, cases, **kw)) for _ in range(2))
    report("roads x1000: with the wheel-lift check", f"{len(cases) / best:.0f}", None, None,
           "sims/s", "(bl.sweep's default: 4 tyre forces more per run)")


def batch_params(model, knots, peak_sims):
    rng = np.random.default_rng(2)
    n = 1000
    p0 = model.params
    names = [k for k in ("K_1L", "K_1R", "K_2L", "K_2R", "C_1L", "C_1R", "C_2L", "C_2R",
                         "K_a", "C_a") if k in p0]
    cases = pd.DataFrame({k: p0[k] * rng.uniform(0.7, 1.3, n) for k in names})
    kw = dict(outputs=OUTPUTS, reducer="peak", t_end=T_END, dt=DT, road=knots, progress=False,
              check_tyres=False)
    rates, _ = sweep_rates("params x1000", lambda w: bl.sweep(model, cases, workers=w, **kw),
                           n, peak_sims)
    best = max(rates.values())
    report("params x1000: sims/s", f"{best:.0f}", f">= {TARGETS['params_sims_s']:.0f}",
           best >= TARGETS["params_sims_s"], "sims/s", f"{best / peak_sims:.0%} of peak")
    build = bl.models.viet_dung_2025.build

    def loop():                             # the same sets, one build + bl.simulate each
        for row in cases.iloc[:LOOP_CASES].itertuples(index=False):
            car = build(p0.replace(**row._asdict()))
            bl.simulate(car, knots, t_end=T_END, dt=DT, outputs=OUTPUTS, check_tyres=False)
    per_loop = min(timed(loop) for _ in range(2)) / LOOP_CASES
    report("params x1000: vs a plain loop of bl.simulate", f"{per_loop * rates['1 process']:.0f}x",
           None, None, "", f"(loop {per_loop * 1e3:.2f} ms/case incl. building the model, on "
           f"{LOOP_CASES} sets; sweep in one process)")


def fresh_process(name, code, timeout):
    """The JSON that ``code`` prints last, run in a fresh interpreter; None (and a missed
    line) if it fails."""
    import json

    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         cwd=ROOT, timeout=timeout)
    if out.returncode != 0:
        report(name, "failed", None, False, "", out.stderr.strip()[-200:])
        return None
    return json.loads(out.stdout.strip().splitlines()[-1])


def cold_start():
    code = textwrap.dedent("""
        import time, json, warnings
        t0 = time.perf_counter()
        import bumplib
        t_import = time.perf_counter() - t0
        per = {}
        for name in bumplib.models.available():
            t = time.perf_counter()
            try:
                mod = getattr(bumplib.models, name)
                mod.build(bumplib.load_params(name))
                per[name] = time.perf_counter() - t
            except Exception as exc:
                per[name] = f"failed: {type(exc).__name__}: {exc}"[:120]
        print(json.dumps({"import": t_import, "models": per,
                          "total": time.perf_counter() - t0}))
    """)
    info = fresh_process("cold start", code, timeout=120)
    if info is None:
        return
    report("cold start: import bumplib", f"{info['import']:.2f}", None, None, "s")
    for name, v in info["models"].items():
        shown = f"{v:.2f}" if isinstance(v, float) else "error"
        report(f"cold start: build {name}", shown, None, None, "s",
               "" if isinstance(v, float) else v)
    report("cold start: import + build all models", f"{info['total']:.2f}",
           f"<= {TARGETS['cold_start_s']:.0f} s", info["total"] <= TARGETS["cold_start_s"], "s")


def study():
    """The 10⁵-case bump-design map of notebook 08, in a fresh process (all cores)."""
    code = textwrap.dedent("""
        import json, time, warnings
        t0 = time.perf_counter()
        from bumplib.bump_map import design_study
        from bumplib.workers import peak_rss_mb
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            res = design_study()
        rss = peak_rss_mb()
        print(json.dumps({"n": len(res), "s": time.perf_counter() - t0, "rss": rss}))
    """)
    info = fresh_process("10^5-case study", code, timeout=600)
    if info is None:
        return
    report(f"study: {info['n']} cases (notebook 08), all cores", f"{info['s']:.1f}",
           f"<= {TARGETS['study_s']:.0f} s", info["s"] <= TARGETS["study_s"], "s",
           f"{info['n'] / info['s']:.0f} cases/s incl. import and building 5 vehicles; "
           f"peak RSS {info['rss']:.0f} MB")


def load():
    return " ".join(f"{v:.2f}" for v in os.getloadavg())


def main():
    t_start = time.perf_counter()
    print(f"load average (1, 5, 15 min) at the start: {load()}")
    model, left, right, label = workload()
    ns = 2 * len(model.coordinates)
    n_steps = int(round(T_END / DT))
    peak = matmul_peak()
    peak_sims = peak / (2 * n_steps * ns**2)
    print(f"workload: {label}; {n_steps + 1} samples, {ns} states, outputs {OUTPUTS}")
    report("matmul peak (all cores)", f"{peak / 1e9:.1f}", None, None, "GFLOP/s",
           f"-> peak {peak_sims:.0f} sims/s")
    knots = single(model, left, right)
    batch_roads(model, left, right, peak_sims)
    batch_params(model, knots, peak_sims)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    rss_c = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    all_states = 1000 * (n_steps + 1) * ns * 8 / 2**20
    report("peak RSS (this process / largest child)", f"{rss:.0f}/{rss_c:.0f}", None, None,
           "MB", f"(all states of 1000 runs would be {all_states:.0f} MB; road sweeps keep "
           "the metrics, a 64-run chunk of road samples near the bumps and the outputs of "
           "a few runs at a time)")
    cold_start()
    study()
    print(f"load average (1, 5, 15 min) at the end: {load()}")
    missed = [n for n, ok in RESULTS if ok is False]
    print(f"total benchmark time {time.perf_counter() - t_start:.0f} s; "
          f"{'all targets met' if not missed else 'MISSED: ' + ', '.join(missed)}")
    return 1 if missed else 0


if __name__ == "__main__":
    sys.exit(main())
