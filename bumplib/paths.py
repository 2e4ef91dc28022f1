"""Where things are in a checkout: one home for the repository's folders.

bumplib is installed in editable mode (``pip install -e .``), so the repository root is the
folder above the package.  Every module that reads or writes a repository file asks here.
"""
from __future__ import annotations

from pathlib import Path


def repo_root() -> Path:
    """The repository's root folder (the one holding ``bumplib/``, ``data/``, ``notebooks/``)."""
    return Path(__file__).resolve().parent.parent


def data_dir() -> Path:
    """``data/``: parameter sets, errata, published tables, recordings."""
    return repo_root() / "data"


def measured_dir() -> Path:
    """``data/measured``: smartphone recordings and their sidecars."""
    return data_dir() / "measured"


def published_dir() -> Path:
    """``data/published``: tables transcribed from the papers, one folder per paper."""
    return data_dir() / "published"


__all__ = ["data_dir", "measured_dir", "published_dir", "repo_root"]
