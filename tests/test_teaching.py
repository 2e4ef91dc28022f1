"""The teaching edition: notebook skeleton, exercises and their checkers, solution and try-it
cells, the student edition's transformation, the course guide, the mechanics display, try-it
notes and the bump explorer.  (Executing the editions end to end: tests/test_editions.py,
``make test-editions``; the browser: tests/test_browser.py, ``make test-browser``.)"""
import math
import re

import nbformat
import pytest

import bumplib as bl
from bumplib import exercises as ex
from bumplib.exercises import edition
from bumplib.paths import repo_root

NOTEBOOKS = edition.notebooks()
CHECK = re.compile(r"""bl\.exercises\.check\(\s*["']([\d.]+)["']\s*,\s*(\w+)""")
SKELETON = ("**Students will be able to…**", "**Prerequisites.**",
            "**Where this sits in the course.**")


def _read(path):
    return nbformat.read(path, as_version=4)


def _code(nb):
    return [c for c in nb.cells if c.cell_type == "code"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_notebook_opens_with_the_course_skeleton(path):
    first = _read(path).cells[0]
    assert first.cell_type == "markdown" and first.source.startswith("# ")
    where = [first.source.find(s) for s in SKELETON]
    assert -1 not in where, f"{path.name}: the opening cell lacks {SKELETON[where.index(-1)]}"
    assert where == sorted(where), f"{path.name}: objectives, prerequisites, course place: in order"
    assert "docs/course.md" in first.source


def _checks(nb):
    return [(i, *m.groups()) for i, c in enumerate(_code(nb)) for m in CHECK.finditer(c.source)]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_solution_cell_assigns_an_answer_that_the_next_cell_checks(path):
    code = _code(_read(path))
    for i, cell in enumerate(code):
        if "solution" not in cell.metadata.get("tags", []):
            continue
        names = edition.solution_answers(cell.source)
        assert names, f"{path.name}: solution cell without answer_…:\n{cell.source}"
        checked = [m.group(2) for m in CHECK.finditer(code[i + 1].source)]
        assert checked and set(checked) <= set(names), (
            f"{path.name}: the cell after a solution must check its answer:\n{code[i + 1].source}")


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_registered_exercise_is_checked_once_in_its_notebook(path):
    prefix = path.stem[:2]
    checked = [cid for _, cid, _ in _checks(_read(path))]
    assert len(checked) == len(set(checked)), f"{path.name}: an exercise is checked twice"
    if prefix not in ex.MODULES:
        assert not checked
        return
    cat = ex.catalogue(prefix)
    closed = sorted(cat.loc[cat["kind"] != "open", "id"])
    assert sorted(checked) == closed
    least = 5 if prefix in ("00", "06") else 3
    assert len(closed) >= least, f"notebook {prefix}: {len(closed)} checked exercises, want {least}"
    assert {1, 2, 3} <= {ex.get(i).level for i in closed} or prefix in ("02", "05"), \
        "exercises graded in difficulty"


def test_exercise_levels_are_graded_in_every_notebook():
    cat = ex.catalogue()
    for prefix, group in cat.groupby(cat["id"].str[:2]):
        assert group["level"].nunique() >= 2, f"notebook {prefix}: one difficulty only"


@pytest.fixture(scope="module")
def expected():
    """Each checked exercise's expected answer at the published parameters (computed once)."""
    cat = ex.catalogue()
    return {i: ex.get(i).expected(**ex.example_context(i))
            for i in cat.loc[cat["kind"] != "open", "id"]}


def _wrong(exercise, value):
    if exercise.kind == "number":
        return value * 1.5 + (1.0 if value == 0 else 0.0)
    if exercise.kind == "integer":
        return int(value) + 5
    if exercise.kind == "bool":
        return not value
    return next(c for c in exercise.choices if c != value)


def test_every_checker_can_say_correct_close_wrong_and_not_answered(expected):
    for i, value in expected.items():
        exercise = ex.get(i)
        assert exercise.judge(value, value)[0] == ex.CORRECT, i
        verdict, hint = exercise.judge(_wrong(exercise, value), value)
        assert verdict == ex.WRONG and hint, i
        if exercise.kind == "number":
            near = value * (1 + 2 * exercise.rtol) if value else 2 * exercise.atol
            assert exercise.judge(near, value)[0] == ex.CLOSE, i
        if exercise.kind == "integer":
            assert exercise.judge(int(value) + 1, value)[0] == ex.CLOSE, i
        assert ex.check(i, ..., **ex.example_context(i)).verdict == ex.NOT_ANSWERED


def test_a_verdict_never_shows_the_expected_answer(expected):
    from bumplib.display import sig_text

    for i, value in expected.items():
        exercise = ex.get(i)
        for answer in (_wrong(exercise, value), value * (1 + 2 * exercise.rtol)
                       if exercise.kind == "number" else _wrong(exercise, value)):
            shown = str(ex.Result(i, *exercise.judge(answer, value)))
            if exercise.kind in ("number", "integer"):
                for digits in (3, 4):        # (2 digits: "0.1" is in many a hint)
                    assert sig_text(value, digits) not in shown.replace(f"Exercise {i}", ""), i
            elif exercise.kind == "choice":
                assert f"'{value}'" not in shown.split("(got")[0], i


def test_check_runs_the_full_path_and_reports_bad_usage():
    ctx = ex.example_context("00.1")
    good = ex.get("00.1").expected(**ctx)
    assert ex.check("00.1", good, **ctx).correct
    assert "✔ Exercise 00.1: correct" == repr(ex.check("00.1", good, **ctx))
    assert ex.check("00.1", "fast", **ctx).verdict == ex.WRONG          # not a number: no crash
    assert ex.check("00.1", None, **ctx).verdict == ex.NOT_ANSWERED
    with pytest.raises(TypeError, match="missing"):
        ex.check("00.1", good, L=2.0)
    with pytest.raises(KeyError, match="00.1"):
        ex.check("00.99", good)
    with pytest.raises(ValueError, match="open"):
        ex.check("00.6", good)


def test_a_checker_follows_a_changed_parameter():
    ctx = ex.example_context("00.4")
    base = ex.get("00.4").expected(**ctx)
    higher = ex.get("00.4").expected(**{**ctx, "h": 2 * ctx["h"]})
    assert math.isclose(higher, 2 * base, rel_tol=1e-9)          # linear model
    assert ex.check("00.4", base, **{**ctx, "h": 2 * ctx["h"]}).verdict == ex.WRONG


def test_student_edition_stubs_solutions_clears_outputs_and_keeps_the_rest():
    nb = _read(repo_root() / "notebooks" / "00_primer_quarter_car.ipynb")
    student = edition.student_notebook(nb)
    assert len(student.cells) == len(nb.cells)
    for old, new in zip(nb.cells, student.cells):
        assert new.get("outputs", []) == [] and new.get("execution_count") is None
        if "solution" in old.metadata.get("tags", []):
            assert new.source.startswith(edition.STUB)
            assert all(f"{n} = ..." in new.source for n in edition.solution_answers(old.source))
            assert "bl.simulate" not in new.source and "sweep" not in new.source
        else:
            assert new.source == old.source and new.metadata == old.metadata
    assert "widgets" not in student.metadata


def test_make_student_writes_every_notebook(tmp_path):
    written = edition.write_student_edition(tmp_path)
    assert [p.name for p in written] == [p.name for p in NOTEBOOKS]
    assert all(not c.get("outputs") for p in written for c in _read(p).cells)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_notebook_has_try_it_cells_with_numbers_to_change(path):
    nb = _read(path)
    edited, n = edition.edit_try_it(nb)
    assert n >= 1, f"{path.name}: no cell tagged try-it"
    for old, new in zip(nb.cells, edited.cells):
        if "try-it" in old.metadata.get("tags", []):
            assert old.source.startswith("# try it")
            assert new.source != old.source


def test_try_it_edit_changes_numbers_not_comments():
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(
        "h, L = 0.07, 2.0   # 0.07 m\nn = 20\ny = 5e-4", metadata={"tags": ["try-it"]})])
    out, n = edition.edit_try_it(nb)
    assert n == 1 and out.cells[0].source == "h, L = 0.0875, 2.5   # 0.07 m\nn = 25\ny = 0.000625"


def test_course_guide_names_every_exercise_and_notebook():
    guide = (repo_root() / "docs" / "course.md").read_text(encoding="utf-8")
    for i in ex.catalogue()["id"]:
        assert i in guide, f"docs/course.md does not set exercise {i}"
    for path in NOTEBOOKS:
        assert path.stem[:2] + " " in guide or path.stem in guide, path.stem
    assert "07_your_recording" in guide
    lessons = re.findall(r"^\| (\d+) \|", guide, flags=re.M)
    assert [int(w) for w in lessons] == list(range(1, 13))


def test_readme_starts_with_start_here():
    readme = (repo_root() / "README.md").read_text(encoding="utf-8")
    headings = re.findall(r"^## (.+)$", readme, flags=re.M)
    assert headings[0] == "Start here"
    assert "docs/course.md" in readme and "benchmarks/README.md" in readme
    assert "../shared" not in readme, "link only to files inside the repository"


# -- mechanics, try-it notes, explorer ---------------------------------------------------------
def test_lagrange_step_by_hand_equals_the_engine_for_every_model():
    for paper in bl.registry.with_model():
        sym = paper.model_module().system()
        step = bl.mechanics.lagrange_step(sym, sym.coordinates[-1])
        assert (step.equation - sym.equation(sym.coordinates[-1])).expand() == 0
        text = step._repr_latex_()
        assert "Derivative" not in text and r"\frac{\partial L}" in text


def test_energies_and_long_equations_are_broken_over_lines():
    sym = bl.models.viet_dung_2025.system()
    latex = bl.mechanics.energies(sym)._repr_latex_()
    assert latex.count(r"\\ &\quad") >= 3 and "Derivative" not in latex
    assert repr(bl.mechanics.energies(sym)).startswith("T = ")
    eqs = bl.mechanics.equations(sym, ["Z"])
    assert "[Z] 0 = " in repr(eqs)


def test_tryit_baseline_fails_at_published_values_and_notes_after_a_change(capsys):
    same = bl.tryit.Baseline({"h": 0.07}, h=0.07)
    assert same.expect(True, "holds") is None
    with pytest.raises(AssertionError, match="regression"):
        same.expect(False, "a published fact")
    changed = bl.tryit.Baseline({"h": 0.07, "v": 20}, h=0.1)
    changed.expect(False, "a published fact")
    out = capsys.readouterr().out
    assert "✔ holds" in out and "you changed h (0.07 → 0.1)" in out and "v (" not in out
    with pytest.raises(KeyError, match="no published value"):
        bl.tryit.Baseline({"h": 0.07}, L=2.0)


def test_explorer_evaluates_and_follows_a_slider():
    model = bl.models.quarter_car.build(bl.load_params("quarter_car"))
    one = bl.explorer.evaluate(model, "half-sine", 0.05, 2.0, 20)
    two = bl.explorer.evaluate(model, "half-sine", 0.10, 2.0, 20)
    key = "peak body acceleration (m/s²)"
    assert math.isclose(two[key], 2 * one[key], rel_tol=1e-9)
    assert one["setting"] == "half-sine 0.05 m × 2 m at 20 km/h"
    with pytest.raises(ValueError, match="choose one of"):
        bl.explorer.make_bump("sinus", 0.05, 2.0)
    box = bl.explorer.bump_explorer(model, "half-sine", 0.05, 2.0, 20)
    before = box.children[-1].value
    box.children[1].value = 0.10                                   # the height slider
    assert box.children[-1].value != before and "bumplib-peak" in before
    assert repr(box) == "bump explorer: half-sine 0.1 m × 2 m at 20 km/h"


def test_plotting_style_is_legible():
    style = bl.plotting.STYLE
    assert style["figure.dpi"] >= 110 and style["savefig.dpi"] >= 110
    assert min(v for k, v in style.items() if "size" in k) >= 9
    for path in NOTEBOOKS:
        text = path.with_suffix(".md").read_text(encoding="utf-8")
        assert 'rcParams["figure.dpi"]' not in text, path.name
        assert "bl.plotting.use_style()" in text, path.name
