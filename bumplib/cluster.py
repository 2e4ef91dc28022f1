"""Sweeps on a Dask cluster: ``bl.sweep(..., client=client)``.

Dask is optional (``pip install -e .[cluster]`` installs ``dask[distributed]``); bumplib
imports and sweeps without it, and ``client=`` without it raises an ImportError that says
what to install.  :func:`sweep_on_client` is what :func:`bumplib.sweep` calls with a
``client``: it splits the cases into pieces, runs each piece as one Dask task — the same
:func:`bumplib.sweep` on the worker, with ``workers=1`` (Dask owns the parallelism) — and
returns the same tidy DataFrame as the serial sweep, rows in the order of the cases.

* **Where it runs**: ``Client()`` starts a ``LocalCluster`` on this machine; a real cluster
  is ``Client("tcp://scheduler-host:8786")`` (the scheduler's address, printed by
  ``dask scheduler`` or given by dask-jobqueue / dask-kubernetes / Coiled).  The workers need
  the same bumplib (and numpy/scipy) installed; nothing else changes.
* **The model**: a :class:`~bumplib.LinearModel` pickles without its caches (about 20 kB for
  the 8-DoF car) and is sent to every worker once (``client.scatter(..., broadcast=True)``);
  every piece a worker runs gets that worker's one copy, so its discretisation and scan
  plans are built once per worker and cached on it.  Road profiles hold lambdas: Dask's
  cloudpickle sends them.  To build the model on the worker instead (parameters from files
  there, a model that does not pickle), map your own function that builds it behind a
  per-process cache (``functools.cache``) and calls ``bl.sweep(model, piece, ...,
  workers=1)``, as this module does.
* **Warnings and errors**: the checks of the whole sweep (columns, parameter sets, time
  step) run here before any task is sent, so warnings about them are given once, here; a
  case that lifts a wheel is reported by one :class:`~bumplib.WheelLiftWarning` for the
  sweep, as in the serial sweep.  An exception on a worker reaches the caller as a
  :class:`CaseError` naming the first case of its piece that fails (its index in ``cases``
  and its values), with the worker's error as its cause.
* **Progress**: ``progress=True`` shows Dask's own progress bar
  (:func:`distributed.progress`, a text bar in a terminal, a widget in Jupyter); the
  scheduler's dashboard shows it too.
"""
from __future__ import annotations

import math

import pandas as pd

#: what to install when ``client=`` is used without Dask
INSTALL_HINT = ("bl.sweep(..., client=...) needs Dask: pip install 'dask[distributed]' "
                "(or, in a checkout, pip install -e .[cluster])")


class CaseError(RuntimeError):
    """A case of a sweep failed on a worker; ``index`` is its row in ``cases``, ``case``
    its values (a dict).  The worker's exception is the ``__cause__``."""

    def __init__(self, message: str, index=None, case=None):
        super().__init__(message)
        self.index, self.case = index, case

    def __reduce__(self):        # keeps index and case when Dask sends it back
        return (type(self), (self.args[0], self.index, self.case))


def require_distributed():
    """The ``distributed`` module, or an ImportError saying how to install it."""
    try:
        import distributed
    except ImportError as exc:
        raise ImportError(INSTALL_HINT) from exc
    return distributed


def piece_size(n_cases: int, threads: int, chunk: int) -> int:
    """Cases per task: about four tasks per worker thread (so a slow worker does not hold
    up the end), whole chunks, at least one chunk and at most about 20 000 cases."""
    per = math.ceil(n_cases / max(1, 4 * threads))
    whole = math.ceil(per / chunk) * chunk
    return int(max(chunk, min(whole, 20_000 // chunk * chunk)))


def run_piece(model, cases: pd.DataFrame, start: int, kwargs: dict) -> pd.DataFrame:
    """One task: :func:`bumplib.sweep` of ``cases`` (rows ``start`` … of the whole sweep)
    on this worker, in this thread.  Checks and warnings are left to the caller (it checked
    the whole sweep and reports wheel lift once); a failure is re-run case by case to name
    the case."""
    from .sweeps import checked_piece, sweep

    def run(part):
        with checked_piece():
            return sweep(model, part, workers=1, progress=False, **kwargs)
    try:
        return run(cases)
    except Exception as exc:                       # noqa: BLE001 - re-raised, named
        for i in range(len(cases)):
            try:
                run(cases.iloc[i:i + 1])
            except Exception as one:               # noqa: BLE001
                case = {k: _plain(v) for k, v in cases.iloc[i].items()}
                raise CaseError(f"case {start + i} of the sweep ({_fmt(case)}) failed on "
                                f"a Dask worker: {type(one).__name__}: {one}",
                                start + i, case) from one
        raise CaseError(f"cases {start}-{start + len(cases) - 1} failed together on a Dask "
                        f"worker (each alone runs): {type(exc).__name__}: {exc}") from exc


def _plain(v):
    return v.item() if hasattr(v, "item") else v


def _fmt(case: dict) -> str:
    return ", ".join(f"{k}={v:.6g}" if isinstance(v, float) else f"{k}={v!r}"
                     for k, v in case.items())


def sweep_on_client(client, model, cases: pd.DataFrame, kwargs: dict, *, chunk: int,
                    piece: int | None = None, progress: bool | None = None) -> pd.DataFrame:
    """The sweep of ``cases`` (already checked by :func:`bumplib.sweep`) as Dask tasks on
    ``client``'s workers; the rows of all pieces, in case order (see the module doc)."""
    distributed = require_distributed()
    if not isinstance(client, distributed.Client):
        raise TypeError(f"client must be a dask.distributed.Client, got "
                        f"{type(client).__name__}; e.g. Client('tcp://scheduler:8786') "
                        "or Client() for a local cluster")
    threads = sum(client.nthreads().values()) or 1
    size = int(piece) if piece else piece_size(len(cases), threads, chunk)
    if size < 1:
        raise ValueError(f"piece must be a positive number of cases, got {piece!r}")
    starts = list(range(0, len(cases), size))
    remote = client.scatter(model, broadcast=True, hash=False)
    futures = [client.submit(run_piece, remote, cases.iloc[s:s + size], s, kwargs,
                             pure=False) for s in starts]
    try:
        if progress:
            distributed.progress(futures)
        parts = client.gather(futures)
    finally:
        for f in futures:
            f.release()
    return pd.concat(parts, ignore_index=True)


__all__ = ["CaseError", "INSTALL_HINT", "piece_size", "require_distributed", "run_piece",
           "sweep_on_client"]
