"""Benchmark of ``bumplib.measured.read`` (issue 17): a 10⁶-row generic CSV against plain
``pandas.read_csv`` of the same file, measured side by side in one run.

Run:  make benchmark   (or .venv/bin/python benchmarks/read_recording.py; about 15 s)

The file: ``t [s], ax [m/s^2], ay [m/s^2], az [m/s^2]`` at 1 kHz (17 minutes of a phone
recording), numbers with 5-6 significant digits as apps write them, 40 MB.  Both readers
are timed as the best of ``REPEATS`` alternating runs (the machine is shared).  The target
is ``read`` within 3× of ``read_csv``: ``read`` also decodes and checks the text (header,
units, separators, truncated rows, time order) and builds a :class:`Recording`.
Exits 1 if the target is missed.
"""
from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

ROWS = 1_000_000
REPEATS = 3
TARGET = 3.0


def write_file(path: Path, rows: int = ROWS) -> None:
    rng = np.random.default_rng(0)
    t = np.arange(rows) * 1e-3
    a = rng.normal([0.1, -0.2, 9.81], 0.5, (rows, 3))
    df = pd.DataFrame({"t [s]": t, "ax [m/s^2]": a[:, 0], "ay [m/s^2]": a[:, 1],
                       "az [m/s^2]": a[:, 2]})
    df.to_csv(path, index=False, float_format="%.6g")


def timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


def main() -> int:
    import bumplib as bl

    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / "long_recording.csv"
        write_file(path)
        size = path.stat().st_size / 1e6
        rec = bl.measured.read(path)            # warm-up; and the result is right
        plain = pd.read_csv(path)
        assert len(rec.data) == len(plain) == ROWS
        np.testing.assert_array_equal(rec.data["az"].to_numpy(), plain["az [m/s^2]"].to_numpy())
        t_pd, t_bl = [], []
        for _ in range(REPEATS):
            t_pd.append(timed(lambda: pd.read_csv(path)))
            t_bl.append(timed(lambda: bl.measured.read(path)))
    ratio = min(t_bl) / min(t_pd)
    ok = ratio <= TARGET
    print(f"file: generic CSV, {ROWS:,} rows x 4 columns, {size:.0f} MB")
    print(f"pandas.read_csv        best of {REPEATS}: {min(t_pd):.3f} s")
    print(f"bumplib.measured.read  best of {REPEATS}: {min(t_bl):.3f} s")
    print(f"ratio read / read_csv: {ratio:.2f}x (target <= {TARGET:g}x) "
          f"{'met' if ok else 'MISSED'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
