"""Run the whole suite (tests + nbval) under several numeric environments: same green everywhere.

    python scripts/portable.py                       # pip route in a fresh venv, every kernel
    python scripts/portable.py --venv .venv --kernels nehalem-sse   # one kernel, existing venv
    python scripts/portable.py --python python3.13 --kernels default

Why: nbval compares the notebooks' stored outputs on the reader's machine.  OpenBLAS picks a
kernel by CPU (Haswell with FMA here; SkylakeX with AVX-512, Sandybridge without FMA, ... on
others), and numpy dispatches its own loops by CPU features; results then differ at round-off.
This script emulates other machines on this one by forcing OpenBLAS's kernel
(``OPENBLAS_CORETYPE``), numpy's CPU features (``NPY_DISABLE_CPU_FEATURES``) and the BLAS
thread count.  A kernel this CPU cannot execute dies with "Illegal instruction" in a probe
process: it is skipped and said so; every other failure is a failure.

Without ``--venv`` it first sets up a temporary virtual environment exactly as the README's
route without make does (``python -m venv``, ``pip install -r requirements.txt``,
``pip install -e .[cluster]``), so that route is tested too.  Exit status 0 only if every pass
that ran was green.
"""
from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
NO_AVX = "AVX512F AVX512CD AVX512_SKX AVX512_CLX AVX512_CNL AVX512_ICL AVX2 FMA3 F16C AVX"

# name -> (what it stands for, environment variables)
KERNELS = {
    "default": ("what OpenBLAS and numpy choose for this CPU, 2 BLAS threads",
                {"OPENBLAS_NUM_THREADS": "2"}),
    "default-1thread": ("the same with 1 BLAS thread", {"OPENBLAS_NUM_THREADS": "1"}),
    "skylakex": ("AVX-512 kernels (recent Intel / AMD Zen 4)",
                 {"OPENBLAS_CORETYPE": "SkylakeX"}),
    "sandybridge": ("AVX without FMA (Intel 2011-2013)", {"OPENBLAS_CORETYPE": "Sandybridge"}),
    "nehalem-sse": ("SSE4.2 only, numpy's AVX/FMA loops off too (pre-2011 CPUs)",
                    {"OPENBLAS_CORETYPE": "Nehalem", "NPY_DISABLE_CPU_FEATURES": NO_AVX}),
    "prescott": ("SSE3 kernels (the oldest x86-64)", {"OPENBLAS_CORETYPE": "Prescott"}),
}
PROBE = ("import numpy as np; a = np.random.default_rng(0).normal(size=(96, 96)); "
         "b = a @ a; np.linalg.eig(b); np.exp(a).sum()")


def environment(extra: dict) -> dict:
    env = {k: v for k, v in os.environ.items()
           if not k.startswith(("OPENBLAS_", "NPY_", "OMP_", "MKL_"))}
    env.update(extra)
    env["PYTHONHASHSEED"] = "0"
    return env


def runs_here(python: str, env: dict) -> tuple[bool, str]:
    """Probe the kernel in a child process; (False, why) if this CPU cannot execute it."""
    probe = subprocess.run([python, "-c", PROBE], env={**env, "OPENBLAS_VERBOSE": "2"},
                           capture_output=True, text=True)
    if probe.returncode in (-signal.SIGILL, 128 + signal.SIGILL):
        return False, "dies with 'Illegal instruction' on this CPU"
    if probe.returncode != 0:
        raise SystemExit(f"probe failed ({probe.returncode}): {probe.stderr.strip()[-400:]}")
    core = next((line.split(":", 1)[1].strip() for line in probe.stdout.splitlines()
                 + probe.stderr.splitlines() if line.startswith("Core:")), "?")
    return True, f"OpenBLAS core {core}"


def pip_route(python: str, where: Path) -> str:
    """The README's set-up without make, in a fresh venv; returns its python."""
    venv = where / "venv"
    steps = [[python, "-m", "venv", str(venv)]]
    py = str(venv / ("Scripts" if os.name == "nt" else "bin") / "python")
    steps += [[py, "-m", "pip", "install", "--quiet", "-r", "requirements.txt"],
              [py, "-m", "pip", "install", "--quiet", "-e", ".[cluster]"]]
    for cmd in steps:
        print("$", " ".join(cmd), flush=True)
        subprocess.run(cmd, cwd=ROOT, check=True)
    return py


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--venv", help="use this existing venv instead of a fresh pip-route one")
    ap.add_argument("--python", default=sys.executable,
                    help="interpreter for the fresh venv (e.g. python3.12)")
    ap.add_argument("--kernels", default=",".join(KERNELS),
                    help=f"comma-separated, from: {', '.join(KERNELS)}")
    ap.add_argument("pytest_args", nargs="*", help="passed to pytest (after --)")
    args = ap.parse_args(argv)
    names = [k.strip() for k in args.kernels.split(",") if k.strip()]
    unknown = [k for k in names if k not in KERNELS]
    if unknown:
        ap.error(f"unknown kernel(s) {unknown}; choose from {list(KERNELS)}")

    with tempfile.TemporaryDirectory(prefix="bumplib-portable-") as tmp:
        if args.venv:
            python = str(Path(args.venv).resolve() / "bin" / "python")
        else:
            python = pip_route(args.python, Path(tmp))
        version = subprocess.run([python, "-c", "import sys; print(sys.version.split()[0])"],
                                 capture_output=True, text=True, check=True).stdout.strip()
        report = []
        for name in names:
            what, extra = KERNELS[name]
            env = environment(extra)
            ok, why = runs_here(python, env)
            if not ok:
                report.append((name, "skipped", why))
                print(f"\n== {name}: SKIPPED, {why}", flush=True)
                continue
            print(f"\n== {name} ({what}; {why}; Python {version})", flush=True)
            start = time.perf_counter()
            rc = subprocess.run([python, "-m", "pytest", "-q", *args.pytest_args],
                                cwd=ROOT, env=env).returncode
            took = time.perf_counter() - start
            report.append((name, "green" if rc == 0 else f"FAILED (exit {rc})",
                           f"{why}, {took:.0f} s"))
    print(f"\nPython {version}:")
    for name, status, why in report:
        print(f"  {name:16s} {status:18s} {why}")
    return 0 if all(s in ("green", "skipped") for _, s, _ in report) else 1


if __name__ == "__main__":
    sys.exit(main())
