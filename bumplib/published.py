"""Tables transcribed from the papers: ``data/published/<paper>/<name>.csv``.

Each file starts with one or more comment lines (``# ...``) that cite where the numbers are
printed (table, section, page), then an ordinary CSV header and rows, values as printed (SI
unless a ``unit`` column says otherwise).  :func:`read` returns the table with the citation
in ``attrs["source"]``, so a notebook can show both.
"""
from __future__ import annotations

import io
from pathlib import Path

import pandas as pd

from .paths import published_dir


def path(paper: str, name: str) -> Path:
    """``data/published/<paper>/<name>.csv``."""
    return published_dir() / paper / f"{name}.csv"


def available(paper: str) -> list[str]:
    """The table names stored for ``paper``."""
    return sorted(p.stem for p in (published_dir() / paper).glob("*.csv"))


def read(paper: str, name: str) -> pd.DataFrame:
    """One published table; ``attrs["source"]`` holds its leading comment (the citation)."""
    file = path(paper, name)
    if not file.exists():
        raise FileNotFoundError(f"no published table {file}; {paper!r} has "
                                f"{available(paper) or 'none'}")
    lines = file.read_text(encoding="utf-8").splitlines(keepends=True)
    n = 0
    while n < len(lines) and lines[n].startswith("#"):
        n += 1
    if n == 0:
        raise ValueError(f"{file}: the first line must be a comment citing the source "
                         "(# Tab. 2, p. 5 ...)")
    df = pd.read_csv(io.StringIO("".join(lines[n:])), float_precision="round_trip")
    df.attrs["source"] = " ".join(line.lstrip("#").strip() for line in lines[:n])
    return df


__all__ = ["available", "path", "read"]
