"""Remove what differs between runs but is not a result, so `make reproduce` leaves no diff.

Per-cell execution timestamps, the Python patch version in the notebook metadata (the
suite runs on Python 3.11-3.13; the stored notebooks should not change with it), and the state
of interactive widgets (the primer's bump explorer): its model ids are new random UUIDs on every
run, so the stored notebook keeps only the widget's text form (which nbval compares; it skips
the widget view anyway) and JupyterLab draws the widget again when the cell runs.  Warnings
name the cell's temporary file, ``/tmp/ipykernel_<pid>/<hash>.py``: the kernel's process id
changes on every run, so it is stored as 0 (nbval's sanitizer ignores the whole name anyway);
and they name library files by absolute path, which is the writer's checkout: stored relative
(``bumplib/simulation.py``), as ``notebooks/sanitize.cfg`` makes every run's output.
"""
import re
import sys

import nbformat

from bumplib import files

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
KERNEL_FILE = re.compile(r"ipykernel_\d+([/\\])")
CHECKOUT = re.compile(r"/[\w/.-]*/(?=(?:bumplib|notebooks|data)/)")     # as sanitize.cfg [regex4]

for path in sys.argv[1:]:
    nb = nbformat.read(path, as_version=4)
    changed = False
    for cell in nb.cells:
        if "execution" in cell.get("metadata", {}):
            del cell.metadata["execution"]
            changed = True
        for out in cell.get("outputs", []):
            if out.get("data", {}).pop(WIDGET_VIEW, None) is not None:
                changed = True
            if out.get("output_type") == "stream":
                text = CHECKOUT.sub("", KERNEL_FILE.sub(r"ipykernel_0\1", out.text))
                if text != out.text:
                    out.text, changed = text, True
    if nb.metadata.get("language_info", {}).pop("version", None) is not None:
        changed = True
    if nb.metadata.pop("widgets", None) is not None:
        changed = True
    if changed:                 # as nbformat.write writes it, but atomically
        text = nbformat.writes(nb)
        files.write_text(path, text if text.endswith("\n") else text + "\n")
