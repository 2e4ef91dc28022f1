"""Every notebook has a MyST markdown twin (jupytext) that says exactly what the .ipynb says.

The .md file is the reviewable text of a notebook (cells, tags, narrative; no outputs); the
.ipynb keeps the outputs that nbval compares.  Edit either one and run ``make sync`` (or work
in ``make lab``, where jupytext saves both); this test fails when they disagree.
"""
from pathlib import Path

import jupytext
import pytest

NOTEBOOKS = Path(__file__).resolve().parents[1] / "notebooks"
PAIRS = sorted(NOTEBOOKS.glob("*.ipynb"))


def test_every_notebook_and_every_text_has_its_pair():
    stems = {p.stem for p in PAIRS}
    texts = {p.stem for p in NOTEBOOKS.glob("*.md") if p.name != "README.md"}
    assert stems == texts, f"without a pair: {sorted(stems ^ texts)} (run make sync)"


@pytest.mark.parametrize("ipynb", PAIRS, ids=lambda p: p.stem)
def test_text_pair_is_in_sync(ipynb):
    expected = jupytext.writes(jupytext.read(ipynb), fmt="md:myst")
    text = ipynb.with_suffix(".md").read_text(encoding="utf-8")
    assert text == expected, (f"{ipynb.with_suffix('.md').name} and {ipynb.name} differ: "
                              "run `make sync` (the newer file wins), then make reproduce")
