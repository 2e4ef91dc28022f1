"""The claims ledger (v2) and the reproduction report."""
from pathlib import Path

import pandas as pd
import pytest

import bumplib as bl
from bumplib import ledger

ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture
def demo_paper(tmp_path, monkeypatch):
    """A paper 'demo' with an assumptions table in a temporary data directory."""
    data = tmp_path / "data" / "assumptions"
    data.mkdir(parents=True)
    (data / "demo.csv").write_text(
        "id,kind,what,why,alternatives,nominal,range,unit\n"
        "L,shape,bump 1 m long,not printed,0.5-2 m,1,0.5..2,m\n"
        "unit,reading,kN read as N,typical value,kN,N,,\n"
        "v_fit,fitted,speed fitted to a force,hypothesis,nominal speed,9,,km/h\n")
    monkeypatch.setattr(bl.assumptions, "data_dir", lambda: tmp_path / "data")
    return "demo"


def test_status_from_tolerance_and_explicit_statuses(demo_paper):
    led = bl.Ledger(demo_paper)
    assert led.claim("a", "Tab. 1", "x", "mm", 10.0, 10.4, 0.05)["status"] == "reproduced"
    assert led.claim("b", "Tab. 1", "y", "mm", 10.0, 12.0, 0.05)["status"] == "differs"
    assert led.claim("c", "Fig. 3", "z", "mm", 10.0, 10.0, 0.05,
                     used_for=["v_fit"])["status"] == "calibrated"
    assert led.check("d", "Sec. 4", "rear higher", False)["ours"] == "no"
    with pytest.raises(ValueError, match="twice"):
        led.claim("a", "Tab. 1", "x", "mm", 1.0, 1.0, 0.1)
    with pytest.raises(ValueError, match="status"):
        led.claim("e", "Tab. 1", "x", "mm", 1.0, 1.0, 0.1, status="close enough")
    with pytest.raises(ValueError, match="used_for"):
        led.claim("f", "Tab. 1", "x", "mm", 1.0, 1.0, 0.1, status="calibrated")
    with pytest.raises(ValueError, match="contradicts the columns"):
        led.claim("g", "Tab. 1", "x", "mm", 1.0, 2.0, 0.1, status="reproduced")
    t = led.table()
    assert t.loc["b", "rel_diff"] == pytest.approx(0.2)


def test_a_verdict_must_hold_over_the_whole_range(demo_paper):
    """Issue 19: reproduced/differs only when the verdict is the same over [ours_lo, ours_hi];
    a verdict that flips inside is not-reproducible, with the range in the explanation."""
    led = bl.Ledger(demo_paper)
    inside = led.claim("in", "Fig. 1", "x", "mm", 10.0, 10.2, 0.05, depends_on=["L"],
                       ours_range=[9.8, 10.4])
    assert inside["status"] == "reproduced"
    assert (inside["ours_lo"], inside["ours_hi"]) == (9.8, 10.4)
    out = led.claim("out", "Fig. 1", "x", "mm", 10.0, 13.0, 0.05, depends_on=["L"],
                    ours_range=[12.0, 15.0])
    assert out["status"] == "differs"
    flip = led.claim("flip", "Fig. 1", "x", "mm", 9.6, 9.42, 0.05, "bump spacing assumed",
                     depends_on=["L"], ours_range=[4.3, 16.9])
    assert flip["status"] == "not-reproducible"
    assert "verdict flips inside the range: ours 4.3 to 16.9 mm" in flip["explanation"]
    both_sides = led.claim("wide", "Fig. 1", "x", "mm", 10.0, 2.0, 0.05, depends_on=["L"],
                           ours_range=[1.0, 30.0])
    assert both_sides["status"] == "not-reproducible"      # differs at both ends, not inside
    assert led.claim("ours_in", "Fig. 1", "x", "mm", 10.0, 10.0, 0.05, depends_on=["L"],
                     ours_range=[10.1, 10.2])["ours_lo"] == 10.0   # ours is part of its range
    with pytest.raises(ValueError, match="no range"):
        led.claim("norange", "Fig. 1", "x", "mm", 10.0, 10.0, 0.05, depends_on=["L"])
    # an assumption with no plausible alternative needs no range
    assert led.claim("free", "Fig. 1", "x", "mm", 10.0, 10.0, 0.05,
                     depends_on=["unit"])["status"] == "reproduced"
    with pytest.raises(ValueError, match="depends_on"):
        led.claim("nodeps", "Fig. 1", "x", "mm", 10.0, 10.0, 0.05, ours_range=[9, 11])


def test_qualitative_verdicts_over_the_criterion_choices(demo_paper):
    led = bl.Ledger(demo_paper)
    assert led.check("all", "Sec. 3", "s", True, depends_on=["L"],
                     holds_over=[True, True])["status"] == "reproduced"
    assert led.check("none", "Sec. 3", "s", False, depends_on=["L"],
                     holds_over=[False])["status"] == "differs"
    some = led.check("some", "Sec. 3", "s", True, depends_on=["L"], holds_over=[True, False])
    assert some["status"] == "not-reproducible"
    assert (some["ours_lo"], some["ours_hi"]) == ("no", "yes")
    assert "holds for some variants" in some["explanation"]
    with pytest.raises(ValueError, match="no range"):
        led.check("unvaried", "Sec. 3", "s", True, depends_on=["L"])


def test_unknown_assumptions_are_refused(demo_paper):
    led = bl.Ledger(demo_paper)
    with pytest.raises(ValueError, match=r"cites \['bump-height'\], which are not in"):
        led.claim("a", "Tab. 1", "x", "mm", 1.0, 1.0, 0.1, depends_on=["bump-height"],
                  ours_range=[1, 1])
    with pytest.raises(ValueError, match="used_for cites"):
        led.claim("b", "Tab. 1", "x", "mm", 1.0, 1.0, 0.1, used_for="speed")


def test_outside_the_domain_is_not_reproducible(demo_paper):
    led = bl.Ledger(demo_paper)
    row = led.claim("lift", "Tab. 2", "x", "m", 1.0, 1.0, 0.1, "IRC hump",
                    outside_domain="a wheel lifts off in the linear model")
    assert row["status"] == "not-reproducible"
    assert row["explanation"].startswith("outside the model's domain: a wheel lifts off")
    with pytest.raises(ValueError, match="contradicts"):
        led.claim("lift2", "Tab. 2", "x", "m", 1.0, 1.0, 0.1, status="reproduced",
                  outside_domain="a wheel lifts off")


def test_findings_are_kept_apart_and_counted(demo_paper, tmp_path, monkeypatch):
    led = bl.Ledger(demo_paper)
    led.claim("a", "Tab. 1", "x", "mm", 10.0, 10.2, 0.05)
    led.claim("b", "Tab. 1", "x", "mm", 10.0, 10.2, 0.05, depends_on=["L"],
              ours_range=[10.1, 10.3])
    led.check("c", "Sec. 1", "the sum is right", True, kind="consistency")
    led.claim("d", "Tab. 1", "x", "mm", 10.0, 10.2, 0.05, used_for=["v_fit"])
    f = led.finding("tyres", "Eq. (1)", "tyres stay on the road", "", False, "not claimed")
    assert f["ours"] == "no" and "published" not in f
    with pytest.raises(ValueError, match="twice"):
        led.finding("a", "x", "y", "", 1.0)
    s = led.summary().loc[demo_paper]
    assert s["claims"] == 4 and s[("independent", "reproduced")] == 1
    assert s[("conditional", "reproduced")] == 1 and s["calibrated"] == 1
    assert s[("consistency", "reproduced")] == 1 and s["findings"] == 1
    assert ledger.count_text(s) == "1/0/0 · 1/0/0 · 1 · 1/0/0 · 1"
    root = tmp_path / "repo"
    monkeypatch.delenv(ledger.WRITE_ENV, raising=False)
    assert led.save(root) is None and not root.exists()
    monkeypatch.setenv(ledger.WRITE_ENV, "1")
    led.save(root)
    claims = pd.read_csv(root / "results" / "claims" / "demo.csv")
    findings = pd.read_csv(root / "results" / "findings" / "demo.csv")
    assert list(claims.columns) == ledger.COLUMNS
    assert list(findings.columns) == ledger.FINDING_COLUMNS
    text = ledger.build_report(root)
    assert "| demo | 4 | 1 / 0 / 0 | 1 / 0 / 0 | 1 | 1 / 0 / 0 | 1 |" in text
    assert "# Findings (not claims of the papers)" in text and "| tyres | Eq. (1) |" in text


def test_save_writes_only_under_make_reproduce(tmp_path, monkeypatch, demo_paper):
    led = bl.Ledger(demo_paper)
    led.claim("a", "Tab. 1", "x", "mm", 10.0, 10.123456789, 0.05)
    monkeypatch.delenv(ledger.WRITE_ENV, raising=False)
    assert led.save(tmp_path) is None
    assert not (tmp_path / "results").exists()
    monkeypatch.setenv(ledger.WRITE_ENV, "1")
    path = led.save(tmp_path)
    df = pd.read_csv(path)
    assert list(df.columns) == ledger.COLUMNS and df.loc[0, "ours"] == pytest.approx(10.1235)


def test_committed_report_matches_committed_claims():
    """REPRODUCTION.md is generated from results/claims/*.csv and may not go stale."""
    committed = (ROOT / "REPRODUCTION.md").read_text()
    assert committed == ledger.build_report(ROOT), (
        "REPRODUCTION.md is stale: run `make reproduce` (or python -m bumplib.ledger)")


def test_report_lists_every_claim(tmp_path):
    (tmp_path / "results" / "claims").mkdir(parents=True)
    led = bl.Ledger("p1")
    led.claim("a", "Tab. 1", "x", "mm", 10.0, 10.2, 0.05, "why")
    led.frame().to_csv(tmp_path / "results" / "claims" / "p1.csv", index=False)
    text = ledger.build_report(tmp_path)
    assert "| p1 | 1 | 1 / 0 / 0 | 0 / 0 / 0 | 0 | 0 / 0 / 0 | 0 |" in text
    assert ("| a | Tab. 1 | x | mm | 10 | 10.2 |  |  | 0.02 | 0.05 | reproduced |  |  | why |"
            in text)


@pytest.mark.parametrize("bad", [float("nan"), float("inf"), -float("inf")])
def test_a_claim_that_is_not_a_number_is_refused(bad):
    """NaN or inf would be recorded as 'differs' (issue 17): a failed computation is an
    error, not a verdict."""
    led = bl.Ledger("demo")
    with pytest.raises(ValueError, match=r"claim 'a': ours = .*not a number.*computation "
                                         r"failed or diverged"):
        led.claim("a", "Tab. 1", "x", "mm", 10.0, bad, 0.05)
    with pytest.raises(ValueError, match=r"claim 'b': published = .*not a number"):
        led.claim("b", "Tab. 1", "x", "mm", bad, 10.0, 0.05, status="not-reproducible")
    import numpy as np
    with pytest.raises(ValueError, match="not a number"):
        led.claim("c", "Tab. 1", "x", "mm", 10.0, np.float32(bad), 0.05)
    with pytest.raises(ValueError, match="NaN"):
        led.claim("d", "Tab. 1", "x", "mm", 10.0, 10.0, 0.05, ours_range=[1.0, bad])
    assert led.rows == []


def test_percentages_are_shown_to_a_hundredth_whatever_the_round_off(demo_paper):
    # 100 (a/b - 1) of two solver results moves by ~1e-6 between BLAS kernels; 4 significant
    # figures of -0.66765 would show that (notebook 02, equal bumps, under Nehalem)
    shown = []
    for ours in (-0.6676499, -0.6676501):
        led = bl.Ledger(demo_paper)
        led.claim("p", "Sec. 3", "rect higher by", "%", 16.7, ours, 0.2, ours_range=[ours, 5.0],
                  depends_on=["L"])
        led.claim("q", "Tab. 1", "x", "mm", 10.0, ours, 0.05)
        shown.append(led.table())
    assert shown[0].loc["p", "ours"] == shown[1].loc["p", "ours"] == -0.67
    assert shown[0].loc["p", "ours_lo"] == -0.67 and shown[0].loc["p", "published"] == 16.7
    assert shown[0].loc["q", "ours"] == -0.6676      # other units: 4 significant figures
