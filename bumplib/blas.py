"""OpenBLAS thread control: a tiny threadpoolctl for the simulator's small matrix products.

The products of the blocked scan (:mod:`bumplib.scan`) are small; OpenBLAS threads only add
overhead to them, so :func:`bumplib.simulate` and :func:`bumplib.sweep` run with one BLAS
thread (parallel sweeps use processes instead, see :mod:`bumplib.workers`).  Works on every
OpenBLAS loaded in the process (numpy's and scipy's may be two); a no-op without OpenBLAS.
"""
from __future__ import annotations

_BLAS_LIBS = None


def _openblas_libs():
    """(set, get) thread-count functions of every OpenBLAS loaded in this process."""
    global _BLAS_LIBS
    if _BLAS_LIBS is not None:
        return _BLAS_LIBS
    import ctypes

    libs = []
    try:
        with open("/proc/self/maps") as fh:
            paths = sorted({line.split()[-1] for line in fh if "openblas" in line.lower()
                            and line.split()[-1].startswith("/")})
    except OSError:
        paths = []
    for path in paths:
        try:
            lib = ctypes.CDLL(path)
        except OSError:
            continue
        for setter, getter in (("scipy_openblas_set_num_threads64_",
                                "scipy_openblas_get_num_threads64_"),
                               ("scipy_openblas_set_num_threads",
                                "scipy_openblas_get_num_threads"),
                               ("openblas_set_num_threads", "openblas_get_num_threads")):
            if hasattr(lib, setter) and hasattr(lib, getter):
                libs.append((getattr(lib, setter), getattr(lib, getter)))
                break
    _BLAS_LIBS = libs
    return libs


def set_blas_threads(n: int) -> list:
    """Set the OpenBLAS thread count of this process (no-op without OpenBLAS); old counts."""
    old = []
    for setter, getter in _openblas_libs():
        old.append(int(getter()))
        # only when it changes: setting it also (re)starts OpenBLAS's thread pool, and a
        # forked sweep worker must stay single-threaded (copy-on-write page faults in a
        # multi-threaded process cost 2-3x more here: TLB shoot-downs)
        if old[-1] != int(n):
            setter(int(n))
    return old


class blas_threads:
    """``with blas_threads(1): …`` — the OpenBLAS thread count for a block of code."""

    def __init__(self, n: int = 1):
        self.n = n

    def __enter__(self):
        self.old = set_blas_threads(self.n)
        return self

    def __exit__(self, *exc):
        for (setter, getter), o in zip(_openblas_libs(), self.old):
            if int(getter()) != o:
                setter(o)


__all__ = ["blas_threads", "set_blas_threads"]
