"""Work in parallel: chunks of a sweep on all cores, in forked processes (or threads).

:func:`run_chunks` splits a list of chunks into contiguous shares, runs the last share in
this process and every other share in a forked copy of it (nothing is pickled on the way
in — the child has this process's memory; only the results come back), or in threads where
fork is unavailable or unsafe (:func:`can_fork`).  :class:`Progress` is the one-line
progress report on stderr that :func:`bumplib.sweep` shows when it runs long.
"""
from __future__ import annotations

import gc
import os
import sys
import time
from typing import Callable

import numpy as np


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity, else the CPU count)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


def can_fork() -> bool:
    """Fork workers only where the OS can, and only from the main thread: forking while
    other threads run (a Dask worker's, a second sweep's) can copy a lock they hold into
    the child, which then waits for it forever.  Elsewhere the workers are threads."""
    import multiprocessing as mp
    import threading

    return ("fork" in mp.get_all_start_methods()
            and threading.current_thread() is threading.main_thread())


def peak_rss_mb() -> float | None:
    """Largest resident memory (MB) of this process or of any child it waited for (the
    sweep's forked workers); None where the OS does not say (no ``resource`` module)."""
    try:
        import resource
    except ImportError:
        return None
    scale = 1024 * 1024 if sys.platform == "darwin" else 1024      # bytes on macOS, else kB
    return max(resource.getrusage(who).ru_maxrss for who in
               (resource.RUSAGE_SELF, resource.RUSAGE_CHILDREN)) / scale


class Progress:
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



def run_chunks(run: Callable, bounds, workers: int, bar: Progress, done: int) -> list:
    """``[run(i0, i1) for (i0, i1) in bounds]``, on ``workers`` cores.

    The chunks are split into ``workers`` contiguous shares: this process runs the last
    (the smallest), forked copies of it the others (no pool, no pickling of the model; only
    the results come back, and an exception in a child is raised here).  Without fork
    (Windows, macOS spawn, or outside the main thread, see :func:`can_fork`): threads,
    which overlap less.  ``bar`` shows the progress from ``done`` cases on."""
    shares = [[bounds[i] for i in idx] for idx in
              np.array_split(np.arange(len(bounds)), workers) if idx.size]
    if not can_fork():
        from concurrent.futures import ThreadPoolExecutor

        with ThreadPoolExecutor(workers) as pool:
            out = []
            parts = pool.map(lambda b: run(*b), bounds)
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
            # fork: the child gets this process's memory, run included (nothing is pickled)
            proc = ctx.Process(target=_child, args=(run, share, send), daemon=True)
            proc.start()
            send.close()
            children.append((proc, recv, share))
        own = []
        for i0, i1 in mine:
            own.append(run(i0, i1))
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


def _child(run, share, conn):
    try:
        conn.send(("ok", [run(i0, i1) for i0, i1 in share]))
    except BaseException as exc:            # noqa: BLE001 - re-raised in the parent
        try:
            conn.send(("error", exc))
        except Exception:                   # an exception that does not pickle
            conn.send(("error", RuntimeError(f"{type(exc).__name__}: {exc}")))
    finally:
        conn.close()


__all__ = ["Progress", "available_cores", "can_fork", "peak_rss_mb", "run_chunks"]
