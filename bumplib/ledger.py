"""The claims ledger: published numbers next to ours, and the reproduction report.

A notebook records every quantitative (or qualitative) claim of its paper with
:meth:`Ledger.claim` / :meth:`Ledger.check`, shows :meth:`Ledger.table` (so nbval compares
it) and calls :meth:`Ledger.save`, which writes ``results/claims/<paper>.csv`` only when
``BUMPLIB_WRITE_RESULTS=1`` (set by ``make reproduce``), never under ``make test``.
``python -m bumplib.ledger`` rebuilds ``REPRODUCTION.md`` from the committed CSVs.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pandas as pd

from . import files
from .display import round_frame, sig  # noqa: F401 (sig: the ledger's rounding rule)
from .paths import repo_root
from .registry import PAPERS

COLUMNS = ["id", "location", "quantity", "unit", "published", "ours", "rel_diff", "tolerance",
           "status", "explanation"]
STATUSES = ("reproduced", "differs", "not-reproducible", "calibrated")
WRITE_ENV = "BUMPLIB_WRITE_RESULTS"


def writing_enabled() -> bool:
    """True only under ``make reproduce`` (environment variable BUMPLIB_WRITE_RESULTS=1)."""
    return os.environ.get(WRITE_ENV) == "1"


class Ledger:
    """Claims of one paper: ``Ledger("viet_dung_2025")``."""

    def __init__(self, paper: str):
        self.paper = paper
        self.rows: list[dict] = []

    def claim(self, id: str, location: str, quantity: str, unit: str, published, ours,
              tolerance: float | None = 0.05, explanation: str = "",
              status: str | None = None) -> dict:
        """Record a quantitative claim.

        ``published`` is the paper's value (cite it in ``location``: "Tab. 5", "Fig. 19",
        "Sec. 4"), ``ours`` the value the notebook computed.  ``rel_diff = (ours −
        published)/|published|``; status is ``reproduced`` when ``|rel_diff| <= tolerance``,
        else ``differs`` — unless given as ``not-reproducible`` (an input is missing, the
        paper contradicts itself) or ``calibrated`` (the value was used to fit a parameter,
        so it checks nothing).
        """
        if status is not None and status not in STATUSES:
            raise ValueError(f"status {status!r} is not one of {STATUSES}")
        if any(r["id"] == id for r in self.rows):
            raise ValueError(f"claim id {id!r} recorded twice in {self.paper}")
        pub = _number(published)
        our = _number(ours)
        for label, v in (("published", pub), ("ours", our)):
            if isinstance(v, float) and not math.isfinite(v):
                raise ValueError(
                    f"claim {id!r}: {label} = {v}, not a number to compare: "
                    + ("the computation failed or diverged; fix it before recording the "
                       "claim, or record what happened as text with an explicit status"
                       if label == "ours" else "give the value the paper prints (with its "
                       "location), or text such as 'not given' with an explicit status"))
        rel = None
        if isinstance(pub, float) and isinstance(our, float) and pub != 0:
            rel = (our - pub) / abs(pub)
        if status is None:
            if rel is None:
                raise ValueError(f"claim {id!r}: cannot compare {published!r} with {ours!r}; "
                                 "give numbers or an explicit status")
            if tolerance is None:
                raise ValueError(f"claim {id!r}: a tolerance is needed to decide the status")
            status = "reproduced" if abs(rel) <= tolerance else "differs"
        row = {"id": id, "location": location, "quantity": quantity, "unit": unit,
               "published": pub, "ours": our, "rel_diff": rel, "tolerance": tolerance,
               "status": status, "explanation": explanation}
        self.rows.append(row)
        return row

    def check(self, id: str, location: str, quantity: str, holds: bool,
              explanation: str = "") -> dict:
        """Record a qualitative claim ("rear pitch peaks higher than front"): does it hold?"""
        holds = bool(holds)
        return self.claim(id, location, quantity, "", "yes", "yes" if holds else "no",
                          None, explanation, "reproduced" if holds else "differs")

    def frame(self) -> pd.DataFrame:
        return pd.DataFrame(self.rows, columns=COLUMNS)

    def table(self, ids=None, digits: int = 4) -> pd.DataFrame:
        """The rows (or those with the given ids / id prefix) for display, 4 significant digits."""
        df = self.frame()
        if isinstance(ids, str):
            df = df[df["id"].str.startswith(ids)]
        elif ids is not None:
            df = df[df["id"].isin(list(ids))]
        # a relative difference is a fraction: below 1e-6 it is round-off, shown as 0
        df["rel_diff"] = df["rel_diff"].map(lambda v: 0.0 if v is not None and abs(v) < 1e-6
                                            else v)
        return round_frame(df.set_index("id"), digits)

    def counts(self) -> pd.Series:
        return self.frame()["status"].value_counts().reindex(STATUSES, fill_value=0)

    def save(self, root: Path | None = None) -> Path | None:
        """Write ``results/claims/<paper>.csv`` under ``make reproduce``; otherwise nothing."""
        if not writing_enabled():
            return None
        path = Path(root or repo_root()) / "results" / "claims" / f"{self.paper}.csv"
        path.parent.mkdir(parents=True, exist_ok=True)
        return files.write_text(path, round_frame(self.frame(), 6).to_csv(index=False))


def _number(v):
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, float, np.integer, np.floating)):
        return float(v)
    return v


# --------------------------------------------------------------------------------------------
def paper_title(paper: str) -> str:
    """The heading of ``paper`` in ``REPRODUCTION.md``: its registry title, else its id."""
    return PAPERS[paper].title if paper in PAPERS else paper


def _md_cell(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, float):
        return f"{sig(v):g}"
    return str(v).replace("|", "\\|").replace("\n", " ")


def build_report(root: Path | None = None) -> str:
    """Text of ``REPRODUCTION.md`` from ``results/claims/*.csv`` (deterministic)."""
    root = Path(root or repo_root())
    files = sorted((root / "results" / "claims").glob("*.csv"))
    lines = ["# Reproduction report", "",
             "Generated by `python -m bumplib.ledger` from `results/claims/*.csv` (written by "
             "the notebooks during `make reproduce`). Do not edit by hand; a test keeps it "
             "equal to the CSVs.", "",
             "Status: **reproduced** within tolerance; **differs** (reason given); "
             "**not-reproducible** (an input is missing or the paper contradicts itself); "
             "**calibrated** (used to fit a missing parameter, so no check at all).", "",
             "| paper | " + " | ".join(STATUSES) + " | total |",
             "|---|" + "---|" * (len(STATUSES) + 1)]
    frames = {}
    for f in files:
        df = pd.read_csv(f, keep_default_na=False, na_values=[""])
        frames[f.stem] = df
        counts = df["status"].value_counts()
        lines.append(f"| {f.stem} | " + " | ".join(str(int(counts.get(s, 0))) for s in STATUSES)
                     + f" | {len(df)} |")
    for paper, df in frames.items():
        lines += ["", f"## {paper_title(paper)}", "",
                  "| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
        for _, row in df.iterrows():
            lines.append("| " + " | ".join(_md_cell(row[c]) for c in COLUMNS) + " |")
    return "\n".join(lines) + "\n"


def write_report(root: Path | None = None) -> Path:
    root = Path(root or repo_root())
    return files.write_text(root / "REPRODUCTION.md", build_report(root))


__all__ = ["COLUMNS", "Ledger", "STATUSES", "WRITE_ENV", "build_report", "paper_title",
           "writing_enabled", "write_report"]


if __name__ == "__main__":
    print(f"wrote {write_report()}")
