"""Results that do not depend on the CPU, the BLAS kernel or the Python version.

nbval compares the notebooks' stored text outputs on the reader's machine, so nothing a
notebook shows may depend on rounding: no printed round-off, no float with more digits than
it means, no label that rounding decides (``make test-portable`` runs the whole suite under
several BLAS kernels to prove it).
"""
import json
import re
from html.parser import HTMLParser
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import bumplib as bl
from bumplib.display import leaders, sig, sig_text

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
TEXT_KINDS = ("text/plain", "text/html", "text/markdown", "text/latex")
# a decimal number (not part of a word, a version or a file name), with an optional exponent
NUMBER = re.compile(r"(?<![\w.])-?(\d+\.\d+|\d+)(?:[eE]([-+]?\d+))?(?![\w.])")
MAX_DIGITS = 7     # a derived float shown with 8 or more significant figures shows round-off


def stored_texts(path):
    """(code cell number, text) of every stored text output of a notebook."""
    cells = [c for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "code"]
    for i, cell in enumerate(cells):
        for out in cell.get("outputs", []):
            if "text" in out:
                yield i, "".join(out["text"])
            for kind in TEXT_KINDS:
                if kind in out.get("data", {}):
                    yield i, "".join(out["data"][kind])


def significant_digits(mantissa: str) -> int:
    digits = mantissa.replace(".", "").lstrip("0")
    return len(digits) if "." in mantissa else len(digits.rstrip("0"))


def suspicious_numbers(text):
    """Numbers that are round-off (0 < |x| < 1e-10) or carry 8+ significant figures."""
    for m in NUMBER.finditer(text):
        value = float(m.group(0))
        if m.group(1) == "1" and m.group(2):
            continue                 # a power of ten is a stated bound ("below 1e-12"), not a value
        if value != 0 and abs(value) < 1e-10:
            yield m.group(0), "round-off"
        elif "." in m.group(1) and significant_digits(m.group(1)) > MAX_DIGITS:
            yield m.group(0), f"more than {MAX_DIGITS} significant figures"


def test_the_scanner_finds_what_it_should():
    found = dict(suspicious_numbers("residual 2.6368e-16, load 5277.2129 N, peak 6.289, 0.0, "
                                    "below 1e-12 m, version 3.11.7, n = 1000000, 1.5e-09, "
                                    "-3.2e-17"))
    assert found == {"2.6368e-16": "round-off", "5277.2129": "more than 7 significant figures",
                     "-3.2e-17": "round-off"}


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_stored_outputs_print_no_round_off(path):
    bad = [f"code cell {i}: {num} ({why})" for i, text in stored_texts(path)
           for num, why in suspicious_numbers(text)]
    assert not bad, ("stored outputs show numbers that depend on rounding (assert them, or show "
                     "them with bl.display): " + "; ".join(bad[:10]))


# --------------------------------------------------------------------------------------------
# labels decided by a rule, not by rounding

def quarter_car_pair(k_t2=None):
    """Two identical quarter cars side by side, coupled by a weak anti-roll spring."""
    p = bl.load_params("quarter_car")
    one = bl.models.quarter_car.build(p)
    Z = np.zeros((2, 2))
    M, C, K = (np.block([[A, Z], [Z, A]]) for A in (one.M, one.C, one.K))
    K[0, 2] = K[2, 0] = -0.05 * one.K[0, 0]
    K[0, 0] += 0.05 * one.K[0, 0]
    K[2, 2] += 0.05 * one.K[0, 0]
    if k_t2 is not None:
        K[3, 3] = k_t2
    B = np.zeros((4, 2))
    B[1, 0] = B[3, 1] = p["k_t"]
    return bl.LinearModel(M, C, K, B, coordinates=["z_sl", "z_ul", "z_sr", "z_ur"],
                          inputs=["r_l", "r_r"])


def perturbed(model, eps, seed):
    """The same model with M, C, K changed by a symmetric relative perturbation of size eps."""
    rng = np.random.default_rng(seed)

    def shake(A):
        D = rng.uniform(-1, 1, A.shape)
        return A * (1 + eps * (D + D.T) / 2)
    return bl.LinearModel(shake(model.M), shake(model.C), shake(model.K), model.B_r,
                          coordinates=model.coordinates, inputs=model.inputs)


def test_leaders_names_every_tie_in_the_order_given():
    assert leaders([1.0, 3.0, 3.0 * (1 + 1e-12), 2.0], list("abcd")) == "b/c"
    assert leaders([1.0, 3.0, 2.9, 2.0], list("abcd")) == "b"
    assert leaders([1.0, 3.0, 1.0], list("abc"), largest=False) == "a/c"
    with pytest.raises(ValueError, match="3 values for 2 names"):
        leaders([1, 2, 3], ["a", "b"])


def test_a_symmetric_model_and_its_1e13_perturbation_give_the_same_labels():
    sym = quarter_car_pair()
    labels = sym.modes()["dominant"].tolist()
    assert "z_sl/z_sr" in labels and "z_ul/z_ur" in labels      # symmetric pairs: both named
    for seed in range(5):
        assert perturbed(sym, 1e-13, seed).modes()["dominant"].tolist() == labels


def test_a_repeated_eigenvalue_gets_a_basis_independent_label():
    """Two uncoupled identical quarter cars: every eigenvalue is double, and LAPACK may
    return any mixture of the two cars as a mode shape; the label is that of the eigenspace."""
    p = bl.load_params("quarter_car")
    one = bl.models.quarter_car.build(p)
    Z = np.zeros((2, 2))
    M, C, K = (np.block([[A, Z], [Z, A]]) for A in (one.M, one.C, one.K))
    pair = bl.LinearModel(M, C, K, np.eye(4)[:, [1, 3]], coordinates=["a_s", "a_u", "b_s", "b_u"])
    modes = pair.modes()
    assert modes["dominant"].tolist() == ["a_s/b_s", "a_s/b_s", "a_u/b_u", "a_u/b_u"]


def test_a_clear_winner_is_named_alone():
    asym = quarter_car_pair(k_t2=3e5)          # a stiffer right tyre breaks the symmetry
    labels = asym.modes()["dominant"].tolist()
    assert "z_ur" in labels and not any("/" in lab for lab in labels if "u" in lab)


def shipped_linear_models():
    for name in bl.models.available():
        model = getattr(bl.models, name).build(bl.load_params(name))
        if isinstance(model, bl.LinearModel):
            yield name, model


@pytest.mark.parametrize("name,model", list(shipped_linear_models()), ids=lambda v: str(v)[:20])
def test_shipped_models_label_their_modes_the_same_under_round_off(name, model):
    labels = model.modes()["dominant"].tolist()
    for seed in range(3):
        assert perturbed(model, 1e-13, seed).modes()["dominant"].tolist() == labels, name


class _Tables(HTMLParser):
    """Header and body cells of every HTML table in a text (pandas' to_html layout)."""

    def __init__(self, text):
        super().__init__()
        self.tables, self._row, self._cell = [], None, None
        self.feed(text)

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append([])
        elif tag == "tr":
            self._row = []
        elif tag in ("td", "th"):
            self._cell = ""

    def handle_data(self, data):
        if self._cell is not None:
            self._cell += data

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._row is not None:
            self._row.append(self._cell.strip())
            self._cell = None
        elif tag == "tr" and self._row is not None and self.tables:
            self.tables[-1].append(self._row)
            self._row = None


def stored_mode_tables(path):
    """(natural_hz, dominant) pairs of every stored modes table of a notebook."""
    for i, text in stored_texts(path):
        if "<table" not in text or "dominant" not in text:
            continue
        for rows in _Tables(text).tables:
            header = next((r for r in rows if "dominant" in r and "natural_hz" in r), None)
            if header is None:
                continue
            offset = len(rows[-1]) - len(header)       # index cells in front of the header
            col_f, col_d = header.index("natural_hz"), header.index("dominant")
            for r in rows[rows.index(header) + 1:]:
                if len(r) == len(header) + offset and r[col_d + offset]:
                    yield i, float(r[col_f + offset]), r[col_d + offset]


def test_the_mode_table_reader_reads_what_pandas_writes():
    df = quarter_car_pair().modes()
    got = list(_Tables(df.to_html()).tables[0])
    assert got[0][-1] == "dominant" and got[1][-1] == df["dominant"][0]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_stored_dominant_labels_follow_the_tie_rule(path):
    """Every stored mode label is the tie-rule label of a shipped model's mode of that
    frequency (4 significant figures); a single name where the rule names a pair is a label
    that rounding decided on the machine that wrote the outputs."""
    rules = {}
    for _, model in shipped_linear_models():
        for f, lab in zip(model.modes()["natural_hz"], model.modes()["dominant"]):
            rules.setdefault(sig_text(f, 4), set()).add(lab)
    for i, f, label in stored_mode_tables(path):
        expected = rules.get(sig_text(sig(f, 4), 4))
        if expected is None:
            continue                               # a variant model of the notebook's own
        assert label in expected, (f"{path.name} code cell {i}: mode at {f} Hz labelled "
                                   f"{label!r}; the tie rule gives {sorted(expected)}")
        pairs = [lab for lab in expected if "/" in lab]
        assert not pairs or label in pairs, f"{path.name} code cell {i}: {label!r} is tie-decided"


def test_ranking_states_ties_in_index_order():
    import pandas as pd

    from bumplib.display import ranking
    assert ranking(pd.Series({"c": 3.0, "a": 1.0, "b": 2.0})) == "a < b < c"
    tie = pd.Series({"hump": 2.0 * (1 + 1e-13), "bump": 1.0, "trapezoid": 2.0})
    assert ranking(tie) == "bump < hump = trapezoid"
    assert ranking(tie.iloc[::-1]) == "bump < trapezoid = hump"


def test_percentages_are_rounded_to_a_hundredth_and_never_show_minus_zero():
    from bumplib.display import round_percent
    assert round_percent(-0.6676499) == round_percent(-0.6676501) == -0.67
    assert str(round_percent(-0.001)) == "0.0" and round_percent("yes") == "yes"
    frame = round_percent(pd.DataFrame({"a": [16.666, -0.004]}))
    assert frame["a"].tolist() == [16.67, 0.0]


def test_a_kernel_that_does_not_answer_is_started_once_more(monkeypatch):
    import importlib.util

    import nbval.kernel

    # loading the hook again wraps nbval's function once more: undone after the test
    monkeypatch.setattr(nbval.kernel, "start_new_kernel", nbval.kernel.start_new_kernel)
    spec = importlib.util.spec_from_file_location("nb_conftest",
                                                  ROOT / "notebooks" / "conftest.py")
    hook = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(hook)
    calls = []

    def flaky(*args, **kwargs):
        calls.append(kwargs)
        if len(calls) == 1:
            raise RuntimeError("Kernel didn't respond in 300 seconds")
        return "km", "kc"

    monkeypatch.setattr(hook, "_start_new_kernel", flaky)
    assert hook._start_with_one_retry(kernel_name="k") == ("km", "kc") and len(calls) == 2
    calls.clear()
    monkeypatch.setattr(hook, "_start_new_kernel",
                        lambda **kw: (_ for _ in ()).throw(RuntimeError("dead")))
    with pytest.raises(RuntimeError, match="dead"):          # twice: still an error
        hook._start_with_one_retry(kernel_name="k")
