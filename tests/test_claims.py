"""Every committed claims and findings table follows the ledger v2 rules (issue 19).

The statuses follow mechanically from the columns (bumplib.ledger.status_problem): a row used
to choose or fit something is calibrated; reproduced/differs only when the verdict holds over
the whole range [ours_lo, ours_hi] of the assumptions the row rests on; rows outside the
model's domain are not reproducible; every cited assumption is in the paper's table, and the
TOML parameter sets cite the same table, so the reasons exist once.
"""
import re
import tomllib
from pathlib import Path

import pandas as pd
import pytest

import bumplib as bl
from bumplib import assumptions, ledger
from bumplib.registry import PAPERS

ROOT = Path(__file__).resolve().parents[1]
CLAIMS = sorted((ROOT / "results" / "claims").glob("*.csv"))
FINDINGS = sorted((ROOT / "results" / "findings").glob("*.csv"))


def read(path):
    return pd.read_csv(path, keep_default_na=False, na_values=[""])


def free_ids(paper):
    tab = assumptions.load(paper)
    return frozenset(tab.index[tab["range"].str.strip() == ""])


def test_every_paper_with_claims_is_registered_and_every_claims_file_is_v2():
    assert {p.stem for p in CLAIMS} <= set(PAPERS)
    for path in CLAIMS:
        assert list(read(path).columns) == ledger.COLUMNS, path.name
    for path in FINDINGS:
        assert list(read(path).columns) == ledger.FINDING_COLUMNS, path.name


@pytest.mark.parametrize("path", CLAIMS, ids=[p.stem for p in CLAIMS])
def test_statuses_follow_from_the_columns(path):
    df, paper = read(path), path.stem
    free = free_ids(paper)
    problems = [f"{r['id']}: {why}" for _, r in df.iterrows()
                if (why := ledger.status_problem(r.to_dict(), free))]
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("path", CLAIMS, ids=[p.stem for p in CLAIMS])
def test_no_reproduced_row_reaches_outside_its_tolerance(path):
    df = read(path)
    rep = df[(df["status"] == "reproduced") & df["ours_lo"].notna()
             & pd.to_numeric(df["published"], errors="coerce").notna()]
    for _, r in rep.iterrows():
        pub, tol = float(r["published"]), float(r["tolerance"])
        for end in (float(r["ours_lo"]), float(r["ours_hi"])):
            assert abs(end - pub) <= tol * abs(pub) * (1 + 1e-9), r["id"]


@pytest.mark.parametrize("path", CLAIMS + FINDINGS, ids=[f"{p.parent.name}/{p.stem}"
                                                         for p in CLAIMS + FINDINGS])
def test_every_cited_assumption_is_in_the_papers_table(path):
    df, paper = read(path), path.stem
    known = assumptions.ids(paper)
    for col in ("depends_on", "used_for"):
        for _, r in df.iterrows():
            unknown = [a for a in assumptions.split_ids(r[col]) if a not in known]
            assert not unknown, f"{r['id']}: {col} cites {unknown}"


@pytest.mark.parametrize("path", CLAIMS + FINDINGS, ids=[f"{p.parent.name}/{p.stem}"
                                                         for p in CLAIMS + FINDINGS])
def test_ranges_hold_our_value(path):
    df = read(path)
    for _, r in df.iterrows():
        lo, hi, ours = r["ours_lo"], r["ours_hi"], r["ours"]
        if pd.isna(lo):
            assert pd.isna(hi), r["id"]
            continue
        try:
            lo, hi, ours = float(lo), float(hi), float(ours)
        except (TypeError, ValueError):
            assert {lo, hi} <= {"yes", "no"}, r["id"]
            assert (lo == "yes") <= (ours == "yes") <= (hi == "yes"), r["id"]
            continue
        assert lo <= ours * (1 + 1e-9) + 1e-12 and ours <= hi * (1 + 1e-9) + 1e-12, r["id"]
        assert assumptions.split_ids(r["depends_on"]), f"{r['id']}: a range without assumptions"


def test_claims_and_findings_do_not_overlap():
    for path in FINDINGS:
        claims = ROOT / "results" / "claims" / path.name
        if claims.exists():
            assert not set(read(path)["id"]) & set(read(claims)["id"]), path.name


# ---- the assumptions tables and the TOML parameter sets --------------------------------------
TABLES = sorted((ROOT / "data" / "assumptions").glob("*.csv"))


@pytest.mark.parametrize("path", TABLES, ids=[p.stem for p in TABLES])
def test_assumption_tables_are_complete(path):
    tab = assumptions.load(path.stem)             # parses ranges, checks kinds and ids
    assert path.stem in PAPERS and len(tab) > 0
    for aid, r in tab.iterrows():
        assert re.fullmatch(r"[A-Za-z0-9_\-]+", aid), aid
        assert r["alternatives"].strip(), f"{aid}: say which alternatives were considered"
        if r["range"].strip():
            values = assumptions.grid(path.stem, aid)
            assert len(values) >= 2, aid
            nominal = assumptions.nominal(path.stem, aid)
            if isinstance(nominal, float) and ".." in r["range"]:
                lo, hi = assumptions.bounds(path.stem, aid)
                assert lo <= nominal <= hi, f"{aid}: nominal {nominal} outside {lo}..{hi}"
            elif "|" in r["range"]:
                assert nominal in values, f"{aid}: nominal {nominal!r} not among {values}"


@pytest.mark.parametrize("name", bl.params.available())
def test_toml_assumptions_cite_the_table_and_do_not_repeat_it(name):
    """One source for every reason: the TOML's [assumptions] hold ids of the paper's table
    (data/assumptions/<paper>.csv), the text lives only there."""
    doc = tomllib.loads((ROOT / "data" / "params" / f"{name}.toml").read_text())
    refs = doc.get("assumptions", {})
    paper = bl.params.paper_of(name)
    known = assumptions.ids(paper)
    for key, aid in refs.items():
        assert aid in known, f"{name}.toml [assumptions] {key} = {aid!r} is not an id of {paper}"
    p = bl.load_params(name)
    assert set(p.assumptions) == set(refs)
    for key, aid in refs.items():
        assert p.assumptions[key] == assumptions.text(paper, aid)


def test_papers_with_claims_have_an_assumptions_table_when_they_cite_one():
    for path in CLAIMS:
        df = read(path)
        cited = {a for v in df["depends_on"].tolist() + df["used_for"].tolist()
                 for a in assumptions.split_ids(v)}
        if cited:
            assert PAPERS[path.stem].assumptions_file is not None, path.stem


def test_the_readme_counts_the_claims_as_the_ledger_does():
    """The README's notebooks table shows the counts of REPRODUCTION.md (issue 19, item 5)."""
    readme = (ROOT / "README.md").read_text()
    claims = {p.stem: read(p) for p in CLAIMS}
    findings = {p.stem: read(p) for p in FINDINGS}
    counts = ledger.count_table(claims, findings)
    for paper, row in counts.iterrows():
        nb = PAPERS[paper].notebook.removesuffix(".ipynb")
        line = next((ln for ln in readme.splitlines() if ln.startswith(f"| `{nb}`")), None)
        assert line is not None, nb
        assert f"| {ledger.count_text(row)} |" in line, (nb, ledger.count_text(row))


def test_status_rule_examples():
    """The rule on single rows, as the test above applies it to every committed row."""
    base = {"id": "x", "published": 9.6, "ours": 9.42, "tolerance": 0.2, "depends_on": "p",
            "used_for": "", "outside_domain": "", "explanation": "pitch assumed"}
    assert ledger.status_problem({**base, "status": "reproduced"}).startswith("reproduced rests")
    flip = {**base, "ours_lo": 4.3, "ours_hi": 16.9}
    assert ledger.expected_status(flip) == "not-reproducible"
    problem = ledger.status_problem({**flip, "status": "reproduced"})
    assert "columns give not-reproducible" in problem
    assert ledger.status_problem({**flip, "status": "not-reproducible"}) == ""
    assert ledger.status_problem({**flip, "used_for": "p", "status": "reproduced"}) \
        .endswith("it is calibrated")
    assert ledger.status_problem({**base, "status": "calibrated"}).startswith("calibrated, but")
    assert ledger.range_verdict(10, 9.5, 10.5, 0.05) == "reproduced"
