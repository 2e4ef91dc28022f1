"""bumplib.assumptions: the tables of every choice a reproduction made (issue 19)."""
import pytest

import bumplib as bl
from bumplib import assumptions


@pytest.fixture
def table(tmp_path, monkeypatch):
    d = tmp_path / "data" / "assumptions"
    d.mkdir(parents=True)
    monkeypatch.setattr(assumptions, "data_dir", lambda: tmp_path / "data")
    return d


def write(d, text, name="demo"):
    (d / f"{name}.csv").write_text("# a comment\nid,kind,what,why,alternatives,nominal,range,unit\n"
                                   + text)


def test_grid_bounds_and_text(table):
    write(table, "L,shape,bump 1 m,missing,0.5-2 m,1,0.5..2,m\n"
                 "s,reading,one reading,ambiguous,other,a,a|b,\n"
                 "k,value,spring,typical,none,3,,N/m\n")
    assert assumptions.grid("demo", "L") == [0.5, 1.0, 1.25, 2.0]
    assert assumptions.grid("demo", "L", 2) == [0.5, 1.0, 2.0]
    assert assumptions.grid("demo", "s") == ["a", "b"]
    assert assumptions.grid("demo", "k") == [3.0]
    assert assumptions.bounds("demo", "L") == (0.5, 2.0)
    assert assumptions.bounds("demo", "k") == (3.0, 3.0)
    assert assumptions.text("demo", "L") == "L: bump 1 m (missing)"
    with pytest.raises(ValueError, match="set of words"):
        assumptions.bounds("demo", "s")
    with pytest.raises(ValueError, match=r"cites \['x'\]"):
        assumptions.row("demo", "x")
    assert assumptions.ids("no-such-paper") == set()


@pytest.mark.parametrize("bad, message", [
    ("a,colour,x,y,z,1,,\n", "kind"),
    ("a,value,x,y,z,1,2..1,\n", "lo < hi"),
    ("a,value,x,y,z,1,one..two,\n", "two numbers"),
    ("a,value,x,y,z,1,,\na,value,x,y,z,1,,\n", "twice"),
    ("a,value,,y,z,1,,\n", "empty 'what'"),
])
def test_a_malformed_table_is_refused_with_the_reason(table, bad, message):
    write(table, bad)
    with pytest.raises(ValueError, match=message):
        assumptions.load("demo")


def test_a_toml_citing_an_unknown_id_is_refused_clearly(table, tmp_path, monkeypatch):
    write(table, "k,value,spring,typical,none,3,,N/m\n", name="toyparams")
    params = tmp_path / "data" / "params"
    params.mkdir()
    (params / "toyparams.toml").write_text('[source]\npaper = "x"\n[values]\nk = 3.0\nm = 1.0\n'
                                           '[assumptions]\nk = "k"\nm = "mass"\n')
    monkeypatch.setattr(bl.params, "data_dir", lambda: tmp_path / "data")
    with pytest.raises(ValueError, match=r"toyparams.toml \[assumptions\] m cites \['mass'\]"):
        bl.load_params("toyparams")
    (params / "toyparams.toml").write_text('[source]\npaper = "x"\n[values]\nk = 3.0\n'
                                           '[assumptions]\nk = "k"\n')
    p = bl.load_params("toyparams")
    assert p.assumption_ids == {"k": "k"} and p.assumptions["k"] == "k: spring (typical)"
    assert p.replace(k=4.0).assumption_ids == {"k": "k"}
