"""Checks that survive a "try it" change.

A notebook states facts about its results ("the rectangle gives the largest peak up to
50 km/h").  At the published parameters such a statement is a regression test and must fail
loudly when it stops holding.  After a reader changes a number in a cell tagged ``try-it``, the
same statement may well stop holding — that is what experimenting is for — and the notebook
should say so and go on, not stop at a bare ``AssertionError``:

    checks = bl.tryit.Baseline({"h": 0.07, "speed_kmh": 20}, h=h, speed_kmh=speed_kmh)
    checks.expect(rect_peak > sine_peak, "the rectangle gives the largest peak")

prints ``✔ the rectangle gives the largest peak`` when it holds, raises ``AssertionError`` when
it fails at the published values, and prints ``ⓘ differs from the published result —
expected, you changed h (0.07 → 0.1): the rectangle gives the largest peak`` otherwise.
Identities that hold for every parameter (linearity, an exact closed form) stay plain asserts.
"""
from __future__ import annotations

import math
from collections.abc import Mapping

from .display import sig_text

__all__ = ["Baseline"]


class Baseline:
    """The published values of the parameters a ``try-it`` cell sets, and their current ones.

    ``published`` maps name -> published value; ``current`` (keywords, or a second mapping
    such as a changed :class:`~bumplib.params.Params`) the values now in use.  Names only in
    ``published`` are taken as unchanged.  ``what`` names the reference in the notes ("the
    paper's value", "the published result").
    """

    def __init__(self, published: Mapping, current: Mapping | None = None, *,
                 what: str = "the published result", **values):
        self.published = dict(published)
        now = {**dict(current or {}), **values}
        unknown = sorted(set(now) - set(self.published))
        if unknown:
            raise KeyError(f"no published value for {unknown}; give one for every parameter "
                           f"the try-it cell sets (known: {sorted(self.published)})")
        self.current = {k: now.get(k, v) for k, v in self.published.items()}
        self.what = what

    @property
    def changed(self) -> dict:
        """name -> (published, current) for every parameter that differs."""
        return {k: (v, self.current[k]) for k, v in self.published.items()
                if not _same(v, self.current[k])}

    def describe(self) -> str:
        """``"h (0.07 → 0.1), speed_kmh (20 → 30)"``, or ``"nothing"``."""
        return ", ".join(f"{k} ({_text(a)} → {_text(b)})"
                         for k, (a, b) in self.changed.items()) or "nothing"

    def expect(self, holds, statement: str) -> None:
        """Print whether ``statement`` holds; fail only if it fails at the published values.

        Returns None, so that a call ending a cell shows its printed line and nothing else."""
        holds = bool(holds)
        if holds:
            print(f"✔ {statement}")
        elif not self.changed:
            raise AssertionError(f"{statement}: does not hold at the published parameters "
                                 "(a regression, not a try-it change)")
        else:
            print(f"ⓘ differs from {self.what} — expected, you changed {self.describe()}: "
                  f"not any more: {statement}")

    def __repr__(self):
        return f"Baseline(changed: {self.describe()})"


def _same(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0)
    return a == b


def _text(v) -> str:
    return sig_text(v) if isinstance(v, float) else str(v)
