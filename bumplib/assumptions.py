"""The assumptions tables: every choice a reproduction had to make, as data.

``data/assumptions/<paper>.csv`` holds one row per choice made for a missing or ambiguous
input (a parameter the paper does not give, a unit or equation read one of two ways, a bump
shape, an output or sign definition, a fitted speed, a free choice of a qualitative
criterion).  Columns:

``id``            short name, unique in the paper (cited by the TOML's ``[assumptions]`` and
                  by the ledger's ``depends_on`` / ``used_for``)
``kind``          one of :data:`KINDS`
``what``          the choice made
``why``           the reason
``alternatives``  what else was considered (words)
``nominal``       the value used (SI, or a word for a discrete reading)
``range``         the plausible range: ``lo..hi`` (an interval, SI) or ``a|b|c`` (the set of
                  alternatives, nominal included), empty when nothing else is plausible
``unit``          SI unit of ``nominal`` and ``range`` (empty for words)

The ledger (:mod:`bumplib.ledger`) refuses a row citing an id that is not in its paper's
table; :func:`grid` gives the notebooks the values an uncertainty sweep runs over, so the
ranges of the table and of the sweeps cannot drift apart.
"""
from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np
import pandas as pd

from .paths import data_dir

COLUMNS = ["id", "kind", "what", "why", "alternatives", "nominal", "range", "unit"]

#: what an assumption is about
KINDS = ("value", "reading", "shape", "definition", "fitted", "criterion")


def path(paper: str) -> Path:
    """``data/assumptions/<paper>.csv`` (it need not exist)."""
    return data_dir() / "assumptions" / f"{paper}.csv"


@lru_cache(maxsize=None)
def _read(file: str, mtime: float) -> pd.DataFrame:
    df = pd.read_csv(file, comment="#", dtype=str, keep_default_na=False)
    missing = [c for c in COLUMNS if c not in df.columns]
    if missing:
        raise ValueError(f"{file}: columns {missing} are missing; an assumptions table has "
                         f"{COLUMNS}")
    dup = df["id"][df["id"].duplicated()].tolist()
    if dup:
        raise ValueError(f"{file}: assumption ids {dup} appear twice")
    bad = df.loc[~df["kind"].isin(KINDS), "id"].tolist()
    if bad:
        raise ValueError(f"{file}: assumptions {bad} have a kind that is not one of {KINDS}")
    for col in ("id", "what", "why"):
        empty = df.loc[df[col].str.strip() == "", "id"].tolist()
        if empty:
            raise ValueError(f"{file}: assumptions {empty or '(no id)'} have an empty {col!r}")
    for _, r in df.iterrows():
        _parse_range(r["range"], r["id"], file)
    return df.set_index("id", drop=False)


def load(paper: str) -> pd.DataFrame:
    """The assumptions table of ``paper`` indexed by id (an empty table if it has none)."""
    p = path(paper)
    if not p.exists():
        return pd.DataFrame(columns=COLUMNS).set_index("id", drop=False)
    return _read(str(p), p.stat().st_mtime).copy()


def ids(paper: str) -> set:
    """The assumption ids of ``paper``."""
    return set(load(paper).index)


def split_ids(value) -> list:
    """``"a b"`` / ``["a", "b"]`` / ``None`` -> ``["a", "b"]`` (the CSV stores ids
    separated by spaces)."""
    if value is None or (isinstance(value, float) and np.isnan(value)):
        return []
    if isinstance(value, str):
        return value.split()
    return [str(v) for v in value]


def check_ids(paper: str, cited, field: str = "depends_on", row: str = "") -> list:
    """``cited`` as a list of ids, after checking that each is in the paper's table."""
    out = split_ids(cited)
    known = ids(paper)
    unknown = [i for i in out if i not in known]
    if unknown:
        where = f"row {row!r} of {paper}: " if row else f"{paper}: "
        raise ValueError(f"{where}{field} cites {unknown}, which are not in {path(paper)} "
                         f"(known ids: {sorted(known) or 'none: the table is missing'}); add "
                         "the assumption to the table (id, kind, what, why, alternatives, "
                         "nominal, range, unit) or cite an existing one")
    return out


def _number(text: str):
    try:
        return float(text)
    except ValueError:
        return text.strip()


def _parse_range(text: str, aid: str = "", file: str = ""):
    text = (text or "").strip()
    if not text:
        return None
    if ".." in text:
        lo, _, hi = text.partition("..")
        try:
            lo, hi = float(lo), float(hi)
        except ValueError:
            raise ValueError(f"{file}: range {text!r} of {aid!r} must be 'lo..hi' with two "
                             "numbers (SI) or 'a|b|c'") from None
        if not lo < hi:
            raise ValueError(f"{file}: range {text!r} of {aid!r} needs lo < hi")
        return ("interval", lo, hi)
    return ("set", [_number(v) for v in text.split("|")])


def row(paper: str, aid: str) -> pd.Series:
    """One assumption (a clear error naming the table if ``aid`` is not in it)."""
    check_ids(paper, [aid], "lookup")
    return load(paper).loc[aid]


def nominal(paper: str, aid: str):
    """The value used (a float when it is a number)."""
    return _number(row(paper, aid)["nominal"])


def bounds(paper: str, aid: str) -> tuple:
    """``(lo, hi)`` of an interval range, or of a numeric set."""
    r = _parse_range(row(paper, aid)["range"], aid)
    if r is None:
        v = nominal(paper, aid)
        return (v, v)
    if r[0] == "interval":
        return r[1], r[2]
    nums = [v for v in r[1] if isinstance(v, float)]
    if len(nums) != len(r[1]):
        raise ValueError(f"assumption {aid!r} of {paper} is a set of words {r[1]}; it has no "
                         "bounds")
    return min(nums), max(nums)


def grid(paper: str, aid: str, n: int = 3) -> list:
    """The values an uncertainty sweep runs over: ``n`` evenly spaced values of an interval
    (the nominal value added if it is not among them), every member of a set, or just the
    nominal value when nothing else is plausible.  Sorted, numbers as floats."""
    r = _parse_range(row(paper, aid)["range"], aid)
    nom = nominal(paper, aid)
    if r is None:
        return [nom]
    if r[0] == "interval":
        vals = set(np.linspace(r[1], r[2], max(int(n), 2)).round(12).tolist())
        if isinstance(nom, float):
            vals.add(nom)
        return sorted(vals)
    vals = list(dict.fromkeys(r[1]))
    if all(isinstance(v, float) for v in vals):
        return sorted(vals)
    return vals


def text(paper: str, aid: str) -> str:
    """``"<id>: <what> (<why>)"`` for tables and printed lists."""
    r = row(paper, aid)
    return f"{aid}: {r['what']} ({r['why']})"


def table(paper: str) -> pd.DataFrame:
    """The table for display in a notebook: what, nominal, range, unit, alternatives, why."""
    df = load(paper)
    return df[["kind", "what", "nominal", "range", "unit", "alternatives", "why"]]


__all__ = ["COLUMNS", "KINDS", "bounds", "check_ids", "grid", "ids", "load", "nominal", "path",
           "row", "split_ids", "table", "text"]
