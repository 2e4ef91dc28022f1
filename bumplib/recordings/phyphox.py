"""phyphox exports: CSV (one data set), the zipped CSV export and the Excel (.xlsx) export.

Checked against phyphox-android ``DataExport.java`` (``CsvFormat``: header of quoted
buffer names, numbers as ``0.000000000E0``, ``NaN`` for a missing cell, zip entries
``<set>.csv``, ``meta/device.csv`` (``"property","value"``) and ``meta/time.csv``
(``"event","experiment time","system time","system time text"``); ``ExcelFormat``: one sheet
per data set with the buffer names in row 1 and numbers below (``NaN`` as text), then the
sheets ``Metadata Device`` and ``Metadata Time`` with the same fields).  The Excel export is
read with openpyxl (pandas' own Excel engine, pinned in requirements.txt) because it is
phyphox's default export: re-exporting as CSV should not be a student's first task.
"""
from __future__ import annotations

import csv
import io
import zipfile
from pathlib import Path

import numpy as np
import pandas as pd

from .text import (
    FormatError,
    _decode,
    _find,
    _frame,
    _numeric,
    _sniff_sep,
    detect_format,
    parse_table,
)

GRAVITY_HINT = ("record the phyphox experiment 'Acceleration with g' instead of 'Linear "
                "Acceleration' (gravity shows which way is up)")


def read_table(table, name, opts=None):
    """A phyphox CSV table: (data, meta, gravity_included)."""
    cols = list(table.columns)
    tcol = _find(cols, r"time \(s\)")
    lin = _find(cols, r"linear acceleration x \(m/s\^2\)") is not None
    pre = "Linear Acceleration" if lin else "Acceleration"
    axes = [_find(cols, rf"{pre} {a} \(m/s\^2\)") for a in "xyz"]
    if None in axes:
        raise FormatError(f"{name}: phyphox file lacks one of '{pre} x/y/z (m/s^2)'")
    t = _numeric(table, tcol, name)
    a = [_numeric(table, c, name) for c in axes]
    meta = {"app": "phyphox", "experiment": "Linear Acceleration" if lin
            else "Acceleration with g", "gravity_hint": GRAVITY_HINT}
    return _frame(t, *a), meta, not lin


def read_zip(p: Path, zf: zipfile.ZipFile):
    """The phyphox zipped CSV export (the first data set, with meta/device.csv and
    meta/time.csv)."""
    names = zf.namelist()
    sets = [n for n in names if n.lower().endswith(".csv") and not n.startswith("meta/")]
    if not sets:
        raise FormatError(f"{p.name}: zip without a data .csv; a phyphox export holds "
                          "<set>.csv plus meta/device.csv and meta/time.csv")
    name = f"{p.name}:{sets[0]}"
    cols, table = parse_table(_decode(zf.read(sets[0]), p), name)
    if detect_format(cols) != "phyphox":
        raise FormatError(f"{name}: not a phyphox data set (header {', '.join(cols[:4])}); "
                          "export 'Acceleration with g' from phyphox again")
    data, meta, grav = read_table(table, name)
    meta = dict(meta, set=sets[0])
    if "meta/device.csv" in names:
        dev = _kv_csv(zf.read("meta/device.csv").decode("utf-8-sig"))
        meta["device"] = dev
    if "meta/time.csv" in names:
        meta["time_events"] = _time_events(zf.read("meta/time.csv").decode("utf-8-sig"))
    return data, meta, grav


def _kv_csv(text):
    rows = [r for r in csv.reader(io.StringIO(text), delimiter=_sniff_sep(text.splitlines()[0]))
            if r]
    return {r[0]: r[1] if len(r) > 1 else "" for r in rows[1:]}


def _time_events(text):
    lines = text.splitlines()
    rows = [r for r in csv.reader(io.StringIO(text), delimiter=_sniff_sep(lines[0])) if r]
    head = [h.strip() for h in rows[0]]
    return [dict(zip(head, (c.strip() for c in r))) for r in rows[1:]]


def read_xlsx(p: Path, raw: bytes):
    """The phyphox Excel export: the first sheet that is not a metadata sheet."""
    try:
        import openpyxl
    except ImportError:                                   # pragma: no cover
        raise FormatError(f"{p.name}: reading phyphox's Excel export needs openpyxl (pip "
                          "install -r requirements.txt), or re-export from phyphox as "
                          "'CSV (Comma, decimal point)'") from None
    try:
        wb = openpyxl.load_workbook(io.BytesIO(raw), read_only=True, data_only=True)
    except Exception as e:  # openpyxl raises several types for a damaged workbook
        raise FormatError(f"{p.name}: not a readable Excel workbook ({type(e).__name__}: "
                          f"{e}); re-export from phyphox as 'CSV (Comma, decimal point)'") \
            from None
    try:
        sheets = [ws.title for ws in wb.worksheets]
        data_sheets = [n for n in sheets if not n.startswith("Metadata")]
        if not data_sheets:
            raise FormatError(f"{p.name}: workbook without a data sheet (sheets: {sheets}); "
                              "a phyphox Excel export has one sheet per data set")
        rows = [r for r in wb[data_sheets[0]].iter_rows(values_only=True)
                if any(c is not None for c in r)]
        meta_rows = {n: [r for r in wb[n].iter_rows(values_only=True) if r and r[0] is not None]
                     for n in ("Metadata Device", "Metadata Time") if n in sheets}
    finally:
        wb.close()
    name = f"{p.name}:{data_sheets[0]}"
    if len(rows) < 2:
        raise FormatError(f"{name}: only a header row, no samples")
    cols = [str(c).strip() if c is not None else "" for c in rows[0]]
    if detect_format(cols) != "phyphox":
        raise FormatError(f"{name}: sheet is not a phyphox acceleration data set (header "
                          f"{', '.join(cols[:4])}); export 'Acceleration with g' from phyphox")
    body = np.array([[_cell(c) for c in r[:len(cols)]] + [np.nan] * (len(cols) - len(r))
                     for r in rows[1:]], dtype=float)
    table = pd.DataFrame(body, columns=cols)
    data, meta, grav = read_table(table, name)
    meta = dict(meta, set=data_sheets[0])
    if "Metadata Device" in meta_rows:
        meta["device"] = {str(r[0]): "" if len(r) < 2 or r[1] is None else str(r[1])
                          for r in meta_rows["Metadata Device"][1:]}
    if "Metadata Time" in meta_rows:
        head = [str(h) for h in meta_rows["Metadata Time"][0]]
        meta["time_events"] = [dict(zip(head, (str(c) for c in r)))
                               for r in meta_rows["Metadata Time"][1:]]
    return data, meta, grav


def _cell(c) -> float:
    """An Excel cell as a number: phyphox writes missing values as the text NaN."""
    if c is None or isinstance(c, bool):
        return np.nan
    if isinstance(c, (int, float)):
        return float(c)
    try:
        return float(str(c).strip().replace(",", "."))
    except ValueError:
        return np.nan


__all__ = ["GRAVITY_HINT", "read_table", "read_xlsx", "read_zip"]
