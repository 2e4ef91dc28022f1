"""Parameter sets: ``data/params/<name>.toml`` -> :class:`Params` (SI floats + provenance).

Each TOML file has ``[source]`` (paper, table), ``[values]`` in SI units with a comment per
line giving the printed value and unit when it was converted, and ``[assumptions]`` naming,
for every value the paper does not give (or that we read one of two ways), the id of its row
in the paper's assumptions table ``data/assumptions/<paper>.csv`` (:mod:`bumplib.assumptions`),
which holds the reason, the alternatives and the plausible range: one source for the text,
so the TOML and the table cannot disagree.  Optional ``[printed]`` keeps values exactly as
printed when we had to correct them.
"""
from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping

from .paths import data_dir


class Params(Mapping):
    """Read-only mapping ``name -> float`` (SI) with ``.source``, ``.assumptions``, ``.name``.

    ``.assumptions`` maps a parameter to the text of its assumption (``"<id>: what (why)"``),
    ``.assumption_ids`` to the id in the paper's assumptions table.

    ``p.replace(k_t=2e5)`` returns a modified copy; unknown names are refused so a typo
    cannot silently leave the original value in place.
    """

    def __init__(self, values: Mapping[str, float], source=None, assumptions=None,
                 name: str = "", printed=None, extra=None, assumption_ids=None):
        clean = {}
        for k, v in values.items():
            if isinstance(v, bool) or not isinstance(v, (int, float)):
                raise TypeError(f"parameter {k!r} of {name or 'this set'} must be a number "
                                f"in SI units, got {v!r}")
            if not math.isfinite(v):
                raise ValueError(f"parameter {k!r} of {name or 'this set'} is {v}; "
                                 "give a finite value")
            clean[k] = float(v)
        self._values = clean
        self.source = dict(source or {})
        self.assumptions = dict(assumptions or {})
        self.assumption_ids = dict(assumption_ids or {})
        self.printed = dict(printed or {})
        self.extra = dict(extra or {})
        self.name = name

    def __getitem__(self, key):
        try:
            return self._values[key]
        except KeyError:
            raise KeyError(f"{key!r} is not in parameter set {self.name!r}; it has "
                           f"{sorted(self._values)}") from None

    def __iter__(self):
        return iter(self._values)

    def __len__(self):
        return len(self._values)

    def replace(self, **changes) -> "Params":
        unknown = sorted(set(changes) - set(self._values))
        if unknown:
            raise KeyError(f"cannot replace {unknown}: not in parameter set {self.name!r} "
                           f"(it has {sorted(self._values)})")
        vals = {**self._values, **changes}
        return Params(vals, self.source, self.assumptions, self.name, self.printed,
                      self.extra, self.assumption_ids)

    def table(self):
        """The values as a DataFrame (name, value, assumption) for display in notebooks."""
        import pandas as pd

        return pd.DataFrame({"value (SI)": self._values,
                             "assumption": {k: self.assumptions.get(k, "")
                                            for k in self._values}}).rename_axis("name")

    def __repr__(self):
        return f"Params({self.name!r}, {len(self)} values, source={self.source.get('paper')!r})"


def available() -> list[str]:
    """The parameter sets in ``data/params``."""
    return sorted(p.stem for p in (data_dir() / "params").glob("*.toml"))


def load_params(name: str) -> Params:
    """Load ``data/params/<name>.toml``.  Raises with the list of available sets."""
    path = data_dir() / "params" / f"{name}.toml"
    if not path.exists():
        raise FileNotFoundError(f"no parameter set {name!r} ({path}); available: {available()}")
    with open(path, "rb") as fh:
        doc = tomllib.load(fh)
    if "values" not in doc or "source" not in doc:
        raise ValueError(f"{path}: needs a [source] and a [values] table (see DESIGN.md)")
    extra = {k: v for k, v in doc.items()
             if k not in ("values", "source", "assumptions", "printed")}
    refs = dict(doc.get("assumptions") or {})
    texts = {}
    if refs:
        from . import assumptions

        paper = paper_of(name)
        for key, aid in refs.items():
            if key not in doc["values"] and key not in (doc.get("printed") or {}):
                raise ValueError(f"{path}: [assumptions] names {key!r}, which is not in "
                                 "[values] or [printed]")
            if not isinstance(aid, str):
                raise ValueError(f"{path}: [assumptions] {key} = {aid!r}: give the id of the "
                                 f"assumption in {assumptions.path(paper)}")
            assumptions.check_ids(paper, [aid], f"{path.name} [assumptions] {key}")
            texts[key] = assumptions.text(paper, aid)
    return Params(doc["values"], doc["source"], texts, name, doc.get("printed"), extra,
                  refs)


def paper_of(name: str) -> str:
    """The paper (registry id) whose parameter set is ``name`` (the name itself otherwise)."""
    from .registry import PAPERS

    return next((p.id for p in PAPERS.values() if p.params == name), name)


__all__ = ["Params", "available", "load_params", "paper_of"]
