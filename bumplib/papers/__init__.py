"""Reproduction code, one module (or two) per paper: what a paper's notebook needs beyond
the model declaration in :mod:`bumplib.models` — scenarios and roads, runs, published
tables (read from ``data/published/<paper>/``), figures, ledger helpers, recordings.

The modules are listed in the registry (:data:`bumplib.registry.PAPERS`, field
``reproduction``) and imported on first use: ``from bumplib.papers import singh_2023``.
:func:`errata_diff` is the term-by-term diff a paper's curated errata table must cover.
"""
from __future__ import annotations

from importlib import import_module

import pandas as pd

from ..registry import PAPERS, paper

MODULES = [m for p in PAPERS.values() for m in p.reproduction]


def __getattr__(name):
    if name in MODULES:
        return import_module(f"{__name__}.{name}")
    raise AttributeError(f"bumplib.papers has no module {name!r}; modules: {MODULES}")


def errata_diff(paper_id: str) -> pd.DataFrame:
    """Every term-by-term difference between what ``paper_id`` prints and what we derive:
    the equations of motion (``system().errata(printed_equations())`` of its model) and,
    where the registry names one (``errata_extra``), a further diff such as Atepor's slow
    flow.  ``data/errata/<paper_id>.csv`` must cover exactly these rows."""
    rec = paper(paper_id)
    model = rec.model_module()
    parts = [model.system().errata(model.printed_equations())]
    if rec.errata_extra:
        module, func = rec.errata_extra.rsplit(".", 1)
        parts.append(getattr(import_module(f"{__name__}.{module}"), func)())
    return pd.concat(parts, ignore_index=True) if len(parts) > 1 else parts[0]


__all__ = ["MODULES", "errata_diff"]
