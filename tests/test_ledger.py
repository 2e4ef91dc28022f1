"""The claims ledger and the reproduction report."""
from pathlib import Path

import pandas as pd
import pytest

import bumplib as bl
from bumplib import ledger

ROOT = Path(__file__).resolve().parents[1]


def test_status_from_tolerance_and_explicit_statuses():
    led = bl.Ledger("demo")
    assert led.claim("a", "Tab. 1", "x", "mm", 10.0, 10.4, 0.05)["status"] == "reproduced"
    assert led.claim("b", "Tab. 1", "y", "mm", 10.0, 12.0, 0.05)["status"] == "differs"
    assert led.claim("c", "Fig. 3", "z", "mm", 10.0, 10.0, 0.05,
                     status="calibrated")["status"] == "calibrated"
    assert led.check("d", "Sec. 4", "rear higher", False)["ours"] == "no"
    with pytest.raises(ValueError, match="twice"):
        led.claim("a", "Tab. 1", "x", "mm", 1.0, 1.0, 0.1)
    with pytest.raises(ValueError, match="status"):
        led.claim("e", "Tab. 1", "x", "mm", 1.0, 1.0, 0.1, status="close enough")
    t = led.table()
    assert t.loc["b", "rel_diff"] == pytest.approx(0.2)


def test_save_writes_only_under_make_reproduce(tmp_path, monkeypatch):
    led = bl.Ledger("demo")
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
    assert "| p1 | 1 | 0 | 0 | 0 | 1 |" in text
    assert "| a | Tab. 1 | x | mm | 10 | 10.2 | 0.02 | 0.05 | reproduced | why |" in text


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
    assert led.rows == []
