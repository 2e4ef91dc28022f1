"""Remove per-cell execution timestamps so `make reproduce` leaves no diff when nothing changed."""
import sys

import nbformat

from bumplib import files

for path in sys.argv[1:]:
    nb = nbformat.read(path, as_version=4)
    changed = False
    for cell in nb.cells:
        if "execution" in cell.get("metadata", {}):
            del cell.metadata["execution"]
            changed = True
    if changed:                 # as nbformat.write writes it, but atomically
        text = nbformat.writes(nb)
        files.write_text(path, text if text.endswith("\n") else text + "\n")
