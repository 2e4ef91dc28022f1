"""The student edition, and the "try it" edit the tests apply.

``python -m bumplib.exercises.edition [out_dir]`` (``make student``) writes every notebook of
``notebooks/`` to ``build/student/`` with

* each cell tagged ``solution`` replaced by a stub: ``# your answer here`` and, for every
  ``answer_… =`` the solution assigns, the line ``answer_… = ...`` (so the checker cell after
  it runs and reports "not answered yet");
* every output and execution count cleared;
* everything else — text, tags, other code cells — unchanged.

:func:`edit_try_it` changes every number in the cells tagged ``try-it`` (×1.25, whole numbers
stay whole), as a reader trying something would; the tests run the notebooks edited so.
"""
from __future__ import annotations

import copy
import io
import re
import sys
import tokenize
from pathlib import Path

__all__ = ["ANSWER", "STUB", "edit_try_it", "notebooks", "solution_answers", "student_notebook",
           "write_student_edition"]

STUB = "# your answer here"
#: a top-level assignment of an answer variable in a solution cell
ANSWER = re.compile(r"^(answer_\w+)\s*=", re.MULTILINE)


def notebooks(root: Path | None = None) -> list[Path]:
    """The collection's notebooks (``notebooks/*.ipynb``), sorted."""
    from ..paths import repo_root

    return sorted(((root or repo_root()) / "notebooks").glob("*.ipynb"))


def _tags(cell) -> list:
    return list(cell.get("metadata", {}).get("tags", []))


def solution_answers(source: str) -> list[str]:
    """The ``answer_…`` names a solution cell assigns at top level, in order, once each."""
    return list(dict.fromkeys(ANSWER.findall(source)))


def student_notebook(nb):
    """A copy of ``nb`` (nbformat v4) as the student edition has it."""
    out = copy.deepcopy(nb)
    for cell in out.cells:
        if cell.cell_type != "code":
            continue
        if "solution" in _tags(cell):
            names = solution_answers(cell.source)
            if not names:
                raise ValueError("a cell tagged 'solution' assigns no answer_… variable, so "
                                 "its checker would have nothing to check:\n" + cell.source)
            cell.source = "\n".join([STUB, *(f"{n} = ..." for n in names)])
        cell.outputs = []
        cell.execution_count = None
        cell.metadata.pop("execution", None)
    out.metadata.pop("widgets", None)
    return out


def write_student_edition(out_dir: Path | None = None, sources=None) -> list[Path]:
    """Write the student edition of every notebook (or of ``sources``) to ``out_dir``
    (default ``build/student``); returns the paths written."""
    import nbformat

    from .. import files
    from ..paths import repo_root

    out_dir = Path(out_dir or repo_root() / "build" / "student")
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for src in sources or notebooks():
        nb = student_notebook(nbformat.read(src, as_version=4))
        path = out_dir / Path(src).name
        files.write_text(path, nbformat.writes(nb) + "\n")
        written.append(path)
    return written


def _changed_number(text: str, factor: float) -> str:
    value = float(text.replace("_", ""))
    if re.fullmatch(r"[0-9_]+", text):                     # whole numbers stay whole
        new = int(round(value * factor))
        return str(new if new != int(value) else new + 1)
    return f"{value * factor:.6g}"


def edit_try_it(nb, factor: float = 1.25):
    """A copy of ``nb`` with every number literal of every ``try-it`` cell multiplied by
    ``factor`` (comments and strings untouched); returns (notebook, number of cells edited)."""
    out = copy.deepcopy(nb)
    edited = 0
    for cell in out.cells:
        if cell.cell_type != "code" or "try-it" not in _tags(cell):
            continue
        tokens = list(tokenize.generate_tokens(io.StringIO(cell.source).readline))
        lines = cell.source.splitlines(keepends=True)
        for tok in reversed(tokens):                       # right to left: offsets stay valid
            if tok.type == tokenize.NUMBER and not tok.string.lower().endswith("j"):
                row, col = tok.start
                line = lines[row - 1]
                lines[row - 1] = (line[:col] + _changed_number(tok.string, factor)
                                  + line[tok.end[1]:])
        new = "".join(lines)
        if new == cell.source:
            raise ValueError("a cell tagged 'try-it' has no number to change:\n" + cell.source)
        cell.source = new
        edited += 1
    return out, edited


if __name__ == "__main__":
    for written in write_student_edition(sys.argv[1] if len(sys.argv) > 1 else None):
        print("wrote", written)
