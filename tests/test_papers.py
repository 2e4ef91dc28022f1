"""The registry of papers, and what every paper must have: a current errata table, a model
declaration, reproduction modules, cited published tables."""
import importlib
from pathlib import Path

import pandas as pd
import pytest

from bumplib import ledger, models, papers, published, registry
from bumplib import params as parameter_sets
from bumplib.lagrange import errata_coverage, load_errata

ROOT = Path(__file__).resolve().parents[1]
WITH_ERRATA = [p.id for p in registry.with_errata()]


def test_every_paper_with_a_model_has_an_errata_table_except_the_primer():
    assert WITH_ERRATA == ["viet_dung_2025", "comsol_full_car", "skoda_half_car",
                           "atepor_2020", "singh_2023"]


@pytest.mark.parametrize("paper_id", WITH_ERRATA)
def test_errata_table_is_current(paper_id):
    """data/errata/<paper>.csv covers exactly the rows the term-by-term diff finds."""
    diff = papers.errata_diff(paper_id)
    uncovered, stale = errata_coverage(diff, load_errata(paper_id))
    assert uncovered.empty, f"diff rows missing from data/errata/{paper_id}.csv:\n{uncovered}"
    assert stale.empty, f"errata rows of {paper_id} the diff no longer finds:\n{stale}"


@pytest.mark.parametrize("rec", list(registry.PAPERS.values()), ids=list(registry.PAPERS))
def test_registry_points_at_what_exists(rec):
    assert rec.notebook_file.exists(), rec.notebook
    if rec.params:
        assert rec.params in parameter_sets.available()
    if rec.model:
        mod = rec.model_module()
        assert mod.PAPER is rec
        assert callable(mod.system) and callable(mod.build)
        assert set(mod.COORDINATES) == set(mod.system().coordinate_names)
        assert list(mod.INPUTS) == mod.system().input_names
        if rec.errata_file is not None:
            assert callable(mod.printed_equations)
    for name in rec.reproduction:
        mod = importlib.import_module(f"bumplib.papers.{name}")
        assert mod.__all__ and all(hasattr(mod, n) for n in mod.__all__)


def test_models_and_ledger_read_the_registry():
    assert models.available() == [p.model for p in registry.with_model()]
    for path in (ROOT / "results" / "claims").glob("*.csv"):
        assert path.stem in registry.PAPERS, f"{path.name} has no registry record"
        assert ledger.paper_title(path.stem) == registry.PAPERS[path.stem].title
    with pytest.raises(KeyError, match="registered"):
        registry.paper("no_such_paper")


def test_published_tables_cite_their_source():
    files = sorted((ROOT / "data" / "published").glob("*/*.csv"))
    assert len(files) >= 8
    for f in files:
        assert f.parent.name in registry.PAPERS, f
        tab = published.read(f.parent.name, f.stem)
        assert len(tab) > 0 and tab.attrs["source"], f
        assert any(w in tab.attrs["source"] for w in ("Tab", "Sec.", "Eq")), f


def test_published_read_refuses_an_uncited_table(tmp_path, monkeypatch):
    (tmp_path / "demo").mkdir()
    (tmp_path / "demo" / "t.csv").write_text("a,b\n1,2\n")
    monkeypatch.setattr(published, "published_dir", lambda: tmp_path)
    with pytest.raises(ValueError, match="comment citing the source"):
        published.read("demo", "t")
    with pytest.raises(FileNotFoundError, match="has"):
        published.read("demo", "missing")
    assert published.available("demo") == ["t"]


def test_system_symbols_by_name():
    s = models.viet_dung_2025.system()
    assert s.symbols["M"] in s.parameters
    assert s.symbols["Z"] == s.coordinates[0] and s.symbols["q_1L"] == s.inputs[0]
    assert isinstance(pd.Series(s.symbols), pd.Series)


def test_mark_published_labels_the_published_value_and_our_range():
    """plotting.mark_published (issue 19): a level, a band or a marker labelled
    'published, <source>', our range beside it, one legend entry per label."""
    import matplotlib

    matplotlib.use("Agg")
    from bumplib import plotting

    fig, ax = plotting.subplots()
    ax.plot([0, 1], [0, 1])
    level = plotting.mark_published(ax, 8.5, "Fig. 19", both_signs=True, ours=(4.0, 5.0))
    assert len(level) == 4                       # ±8.5 and our range at ± (4, 5)
    band = plotting.mark_published(ax, (-600.0, 800.0), "Fig. 27")
    marker = plotting.mark_published(ax, 2914.0, "Sec. 5", at=10.0, ours=(3452.0, 3649.0))
    labels = [h.get_label() for h in ax.get_lines() + list(ax.collections) + list(ax.patches)]
    assert labels.count("published, Fig. 19") == 1 and "published, Fig. 27" in labels
    assert "published, Sec. 5" in labels and len(band) == 1 and len(marker) == 2
    assert plotting.mark_published(ax, None, "x", ours=(1.0, 2.0))      # our range alone
    with pytest.raises(ValueError, match="orientation"):
        plotting.mark_published(ax, 1.0, "x", orientation="diagonal")
    import matplotlib.pyplot as plt
    plt.close(fig)
