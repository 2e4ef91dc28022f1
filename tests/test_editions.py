"""The teaching editions executed end to end (``make test-editions``; CI runs it once).

One kernel per notebook runs, in this order:

1. **the student edition** (``make student``: solutions stubbed as ``answer_… = ...``, outputs
   cleared) **with every number of every ``try-it`` cell changed** (×1.25,
   :func:`bumplib.exercises.edition.edit_try_it`), end to end: no cell may fail, and every
   checker must say "not answered yet" (none fails, none is missing);
2. then, appended after the last cell, each solution of the (equally edited) teacher's edition
   followed by its checker: every checker must now say "correct" — the solutions and the
   checkers both follow the changed numbers.

Why one run and not two (student edition as published, then the try-it edition): executing
every notebook is the expensive part (04 alone takes about a minute), and the two runs would
share all their non-solution cells.  This run executes every non-solution cell without the
solutions' names (so no later cell may depend on a solution) and with changed numbers (so no
try-it change may break one), and every solution with changed numbers; the published numbers
of the same cells are what nbval runs in ``make test``.  Exercises sit at the end of each
notebook, before the ledger cells only, so a solution appended after the last cell sees the
state it sees in place.  The notebooks run in two worker processes (the machine's two cores),
longest first, inside one test.  ``make test`` skips this module; ``make test-editions`` sets
BUMPLIB_EDITIONS=1.
"""
import os
import re
import time
from concurrent.futures import ProcessPoolExecutor

import nbformat
import pytest

from bumplib import exercises as ex
from bumplib.exercises import edition
from bumplib.paths import repo_root

pytestmark = pytest.mark.skipif(os.environ.get("BUMPLIB_EDITIONS") != "1",
                                reason="make test-editions runs both editions end to end")

CHECK = re.compile(r"""bl\.exercises\.check\(\s*["']([\d.]+)["']""")
NOTE = "ⓘ differs from"
APPENDED = "appended-solution"


def _execute(job):
    """Run one notebook (edition, name, nb JSON); return (edition, name, verdicts, notes, s)."""
    import nbclient

    kind, name, text = job
    nb = nbformat.reads(text, as_version=4)
    start = time.perf_counter()
    env_before = os.environ.pop("BUMPLIB_WRITE_RESULTS", None)    # never rewrite claims
    try:
        nbclient.NotebookClient(nb, timeout=600, kernel_name="python3",
                                resources={"metadata": {"path": str(repo_root() / "notebooks")}}
                                ).execute()
    except nbclient.exceptions.CellExecutionError as err:
        return kind, name, None, str(err)[-3000:], time.perf_counter() - start
    finally:
        if env_before is not None:
            os.environ["BUMPLIB_WRITE_RESULTS"] = env_before
    verdicts, notes = {}, 0
    for cell in nb.cells:
        if cell.cell_type != "code":
            continue
        texts = [o.get("data", {}).get("text/plain", "") or o.get("text", "")
                 for o in cell.outputs]
        notes += sum(t.count(NOTE) for t in texts)
        where = "solved" if APPENDED in cell.metadata.get("tags", []) else "student"
        for cid in CHECK.findall(cell.source):
            verdicts[(where, cid)] = " ".join(texts)
    return kind, name, verdicts, notes, time.perf_counter() - start


def _job(path):
    nb = nbformat.read(path, as_version=4)
    edited, _ = edition.edit_try_it(nb)
    run = edition.student_notebook(edited)
    code = [c for c in edited.cells if c.cell_type == "code"]
    for i, cell in enumerate(code):
        if "solution" in cell.metadata.get("tags", []):
            for original in (cell, code[i + 1]):             # the solution, then its checker
                again = nbformat.v4.new_code_cell(original.source,
                                                  metadata={"tags": [APPENDED]})
                run.cells.append(again)
    return "student+try-it", path.stem, nbformat.writes(run)


def _jobs():
    # longest first (the size of the stored notebook is a fair proxy for its run time)
    return [_job(p) for p in sorted(edition.notebooks(), key=lambda p: -p.stat().st_size)]


def test_student_and_try_it_editions_run_end_to_end():
    start = time.perf_counter()
    with ProcessPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(_execute, _jobs()))
    failures = [f"{kind} edition of {name}:\n{err}" for kind, name, v, err, _ in results
                if v is None]
    assert not failures, "\n\n".join(failures)
    for kind, name, verdicts, notes, seconds in results:
        prefix = name[:2]
        wanted = set()
        if prefix in ex.MODULES:
            cat = ex.catalogue(prefix)
            wanted = set(cat.loc[cat["kind"] != "open", "id"])
        for where, expect in (("student", "not answered yet"), ("solved", ": correct")):
            seen = {cid: text for (w, cid), text in verdicts.items() if w == where}
            assert set(seen) == wanted, f"{name} ({where}): checked {sorted(seen)}"
            wrong = {k: v for k, v in seen.items() if expect not in v}
            assert not wrong, f"{name}, {where} checkers with try-it numbers changed: {wrong}"
        print(f"{name}: {seconds:.0f} s, {len(wanted)} checkers not answered, then correct; "
              f"{notes} try-it notes")
    print(f"{len(results)} notebooks: {time.perf_counter() - start:.0f} s wall on 2 workers")
