"""Both teaching editions executed end to end (``make test-editions``; CI runs it once).

* **Student edition** (``make student``): every notebook with its solutions stubbed runs
  without an error, and every checker says "not answered yet" — none fails, none is missing.
* **Try-it edition**: the published notebooks with every number in every ``try-it`` cell
  changed (×1.25, :func:`bumplib.exercises.edition.edit_try_it`) run without an error, and every
  checker still says "correct": the solutions and the checkers both follow the change.

Executing all notebooks twice is the expensive part (one kernel per notebook and edition), so
the executions run in two worker processes (the machine's two cores), longest first, inside
one test.  ``make test`` skips this module (it runs the published notebooks under nbval
already); ``make test-editions`` sets BUMPLIB_EDITIONS=1.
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
        for cid in CHECK.findall(cell.source):
            verdicts[cid] = " ".join(texts)
    return kind, name, verdicts, notes, time.perf_counter() - start


def _jobs():
    jobs = []
    for path in edition.notebooks():
        nb = nbformat.read(path, as_version=4)
        jobs.append(("student", path.stem, nbformat.writes(edition.student_notebook(nb))))
        edited, _ = edition.edit_try_it(nb)
        jobs.append(("try-it", path.stem, nbformat.writes(edited)))
    # longest first (the size of the stored notebook is a fair proxy for its run time)
    size = {p.stem: p.stat().st_size for p in edition.notebooks()}
    return sorted(jobs, key=lambda j: -size[j[1]])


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
        assert set(verdicts) == wanted, f"{kind} {name}: checked {sorted(verdicts)}"
        expect = "not answered yet" if kind == "student" else ": correct"
        wrong = {k: v for k, v in verdicts.items() if expect not in v}
        assert not wrong, f"{kind} edition of {name}: {wrong}"
        print(f"{kind:8s} {name}: {seconds:.0f} s, {len(verdicts)} checkers, {notes} try-it notes")
    print(f"both editions of {len(results) // 2} notebooks: {time.perf_counter() - start:.0f} s "
          "wall on 2 workers")
