"""Text of a recording file: decoding, header and body, numbers, time checks (shared by
every app reader)."""
from __future__ import annotations

import codecs
import io
import re
from pathlib import Path

import numpy as np
import pandas as pd

from ..constants import STANDARD_GRAVITY as G0  # m/s², converts readings in g
from ..plausibility import warn_outside

#: reader name -> what it reads (the app's own words); every error for an unknown file lists them
FORMATS = {
    "phyphox": 'phyphox CSV: "Time (s)","Acceleration x (m/s^2)",... or "Linear Acceleration '
               'x (m/s^2)"; separator , ; or tab; decimal point or comma',
    "phyphox-zip": "phyphox zipped CSV export: <set>.csv + meta/device.csv + meta/time.csv",
    "phyphox-xlsx": "phyphox Excel export (.xlsx): sheet <set> + 'Metadata Device', "
                    "'Metadata Time'",
    "sensorlog": "SensorLog (iOS): loggingTime(txt), accelerometerAccelerationX(G)... or "
                 "motionUserAccelerationX(G)...",
    "sensor-logger": "Sensor Logger, one CSV: time (ns), seconds_elapsed, z, y, x in m/s^2 "
                     "(TotalAcceleration.csv with gravity, Accelerometer.csv without)",
    "sensor-logger-export": "Sensor Logger zip or folder export: Metadata.csv + "
                            "TotalAcceleration.csv (Android) or Accelerometer.csv + "
                            "Gravity.csv (iOS, Android), Location.csv for the GPS speed",
    "physics-toolbox": "Physics Toolbox Sensor Suite g-Force Meter: time, gFx, gFy, gFz[, TgF] "
                       "in g",
    "physics-toolbox-linear": "Physics Toolbox Sensor Suite Linear Accelerometer: time, ax, ay, "
                              "az[, aT] in m/s^2 (gravity removed)",
    "generic": "generic CSV with units in the header: t [s], ax [m/s^2], ay [m/s^2], az [m/s^2] "
               "(units s/ms/us/ns and m/s^2/g/mg; optional <channel>_ prefix)",
}

TIME_UNITS = {"s": 1.0, "sec": 1.0, "ms": 1e-3, "us": 1e-6, "µs": 1e-6, "ns": 1e-9,
              "min": 60.0}
ACC_UNITS = {"m/s^2": 1.0, "m/s2": 1.0, "m/s²": 1.0, "m s^-2": 1.0, "m*s^-2": 1.0,
             "ms^-2": 1.0, "g": G0, "mg": 1e-3 * G0}
SPEED_UNITS = {"m/s": 1.0, "km/h": 1 / 3.6}

_NAN_WORDS = {"", "nan", "null", "none", "-", "n/a"}
#: the same words as the fast parser's tokens (it compares case-sensitively)
_NAN_TOKENS = sorted({v for w in _NAN_WORDS for v in (w, w.upper(), w.capitalize())}
                     | {"NaN", "N/A"})


class FormatError(ValueError):
    """The file is not a recording in any supported format, or its content is invalid."""


class RecordingWarning(UserWarning):
    """Something in a recording file was repaired while reading it (e.g. a truncated last
    row was dropped); the message says what."""

def _decode(raw: bytes, p: Path) -> str:
    """The text of a recording file.

    UTF-16 only when the file starts with its byte-order mark (guessing UTF-16 from an
    even length would turn a Latin-1 file into garbage); otherwise UTF-8 (with or without
    its BOM), else Windows-1252 (what Excel and older apps write on Windows), else
    Latin-1 (which decodes any bytes).  NUL characters left in the text mean UTF-16
    without a BOM, or not text at all: FormatError.
    """
    if raw.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        try:
            text = raw.decode("utf-16")
        except UnicodeDecodeError as e:
            raise FormatError(f"{p.name}: starts with a UTF-16 byte-order mark but is not "
                              f"UTF-16 ({e.reason} at byte {e.start})") from None
    else:
        for enc in ("utf-8-sig", "cp1252", "latin-1"):
            try:
                text = raw.decode(enc)
                break
            except UnicodeDecodeError:
                continue
    if "\x00" in text:
        raise FormatError(f"{p.name}: the text contains NUL characters: it is UTF-16 without "
                          "a byte-order mark, or not a text file. Save it as UTF-8 (or UTF-16 "
                          "with a BOM)")
    return text


def _split_header(line: str, sep: str) -> list[str]:
    import csv

    return [h.strip() for h in next(csv.reader([line], delimiter=sep, quotechar='"'))]


def _sniff_sep(header: str) -> str:
    counts = {s: header.count(s) for s in (",", ";", "\t")}
    sep = max(counts, key=counts.get)
    if counts[sep] == 0:
        raise FormatError("the header has no separator (comma, semicolon or tab); a recording "
                          "needs a time column and acceleration columns. Supported formats:\n"
                          + _format_list())
    return sep


def _format_list() -> str:
    return "\n".join(f"  - {k}: {v}" for k, v in FORMATS.items())


def parse_table(text: str, name: str):
    """The header's column names and the body as a DataFrame of one column per name."""
    header, body, header_line = _header_and_body(text)
    if header is None:
        raise FormatError(f"{name}: the file is empty")
    sep = _sniff_sep(header)
    cols = _split_header(header, sep)
    body = _drop_truncated_last_row(body, sep, cols, name, header_line)
    if not body or body.isspace():
        raise FormatError(f"{name}: only a header line, no samples")
    return cols, _parse_body(body, sep, cols, name, header_line)


def _header_and_body(text: str):
    """(first non-blank line, the text after it, its line number), without splitting the
    whole text into lines (a long recording has millions)."""
    pos, line = 0, 1
    while pos < len(text):
        end = text.find("\n", pos)
        end = len(text) if end < 0 else end
        if text[pos:end].strip():
            return text[pos:end].rstrip("\r"), text[end + 1:], line
        pos, line = end + 1, line + 1
    return None, "", line


def _drop_truncated_last_row(body: str, sep: str, cols, name: str, header_line: int) -> str:
    """The body without its last row if that row is cut short (fewer fields than the
    header, or an empty last field in a file that does not end with a line break): what a
    recording interrupted while being written or copied ends with.  Warns
    (:class:`RecordingWarning`) when it drops one.  A row cut inside its last number
    cannot be told from a complete one and is kept."""
    end = len(body)
    while end and body[end - 1] in " \t\r\n":     # (no copy of a long text)
        end -= 1
    if not end:
        return body
    start = body.rfind("\n", 0, end) + 1
    last = body[start:end]
    fields = _split_header(last, sep)
    n = len(cols)
    unfinished = not body.endswith(("\n", "\r"))
    if len(fields) < n or (unfinished and len(fields) == n and fields[-1] == ""):
        line = header_line + body.count("\n", 0, start) + 1
        what = (f"has {len(fields)} of {n} fields" if len(fields) < n else
                "ends in an empty field without a line break")
        warn_outside(f"{name}: the last row (line {line}, {last[:60]!r}) {what}: the file "
                     "looks truncated (a recording cut off while being written or copied); "
                     "that row was dropped", RecordingWarning)
        return body[:start]
    return body


def _parse_body(body: str, sep: str, cols, name: str, header_line: int = 1) -> pd.DataFrame:
    """Rows -> DataFrame, one column per header field (validated later per column).

    Fast path: pandas' C parser on the whole text; comma-separated numbers come out as
    floats (what ``_numeric`` would make of their text, to the bit), anything else as
    text.  Every row must have the header's fields: a short row inside the file is an
    error that names its line.  Quoted fields, short rows and blank lines with spaces take
    the careful line-by-line path.
    """
    table = None
    if '"' not in body:
        try:
            table = pd.read_csv(io.BytesIO(body.encode("utf-8")), sep=sep, header=None,
                                engine="c", encoding="utf-8",
                                dtype=None if sep == "," else str, na_values=_NAN_TOKENS,
                                keep_default_na=False, skipinitialspace=True,
                                skip_blank_lines=True, low_memory=False)
        except (pd.errors.ParserError, pd.errors.EmptyDataError, ValueError):
            table = None
        if table is not None and body.count(sep) != len(table) * (table.shape[1] - 1):
            table = None            # a row with fewer fields (or a blank line of spaces)
    if table is None:
        table = _parse_lines(body, sep, name, header_line)
    if table.shape[1] != len(cols):
        # trailing separators (Physics Toolbox) give an extra empty column
        extra = table.iloc[:, len(cols):]
        empty = extra.isna() | (extra.astype(str).apply(lambda c: c.str.strip()) == "")
        if table.shape[1] > len(cols) and empty.all().all():
            table = table.iloc[:, :len(cols)]
        else:
            raise FormatError(f"{name}: rows have {table.shape[1]} fields but the header has "
                              f"{len(cols)}")
    table.columns = cols
    table.attrs["sep"] = sep
    return table


def _parse_lines(body: str, sep: str, name: str, header_line: int) -> pd.DataFrame:
    """The careful path of :func:`_parse_body`: blank lines dropped, every row checked."""
    import csv

    numbered = [(i, ln) for i, ln in enumerate(body.splitlines(), header_line + 1)
                if ln.strip()]
    rows = list(csv.reader((ln for _, ln in numbered), delimiter=sep, quotechar='"',
                           skipinitialspace=True))
    width = len(rows[0]) if rows else 0
    for (i, ln), row in zip(numbered, rows):
        if len(row) != width:
            raise FormatError(f"{name}: line {i} has {len(row)} fields, the first data row "
                              f"{width} ({ln[:60]!r}); every row needs one value per column "
                              "(an empty field for a missing value)")
    return pd.DataFrame(rows, dtype=str) if rows else pd.DataFrame()


_NAME_UNIT = re.compile(r"^\s*(?P<name>[^\[\(]+?)\s*[\[\(]\s*(?P<unit>[^\]\)]*?)\s*[\]\)]\s*$")
_ACC = re.compile(r"^(?:(?P<ch>.+?)[_ .])?(?:a|acc|accel|acceleration)[_ ]?(?P<axis>[xyz])$",
                  re.IGNORECASE)


def _name_unit(col):
    m = _NAME_UNIT.match(col.strip().strip('"'))
    return (m.group("name").strip(), m.group("unit").strip()) if m else None


def _acc_axis(name):
    m = _ACC.match(name.strip())
    return (m.group("ch"), m.group("axis").lower()) if m else None


def detect_format(columns) -> str:
    """Name of the reader for a header (list of column names); FormatError if none fits."""
    cols = [c.strip().strip('"') for c in columns]
    low = [c.lower() for c in cols]
    if any(c.startswith("loggingtime") or c.startswith("accelerometeracceleration")
           or c.startswith("motionuseracceleration") for c in low):
        return "sensorlog"
    if "time (s)" in low and any(re.fullmatch(r"(linear )?acceleration [xyz] \(m/s\^2\)", c)
                                 for c in low):
        return "phyphox"
    if "seconds_elapsed" in low and {"x", "y", "z"} <= set(low):
        return "sensor-logger"
    if {"gfx", "gfy", "gfz"} <= set(low):
        return "physics-toolbox"
    if {"time", "ax", "ay", "az"} <= set(low):
        return "physics-toolbox-linear"
    units = [_name_unit(c) for c in cols]
    if any(u and u[0].lower() in ("t", "time", "timestamp") for u in units) and \
            sum(1 for u in units if u and _acc_axis(u[0])) >= 3:
        return "generic"
    raise FormatError("unknown recording format (header: " + ", ".join(cols[:8])
                      + (" ..." if len(cols) > 8 else "") + "). Supported formats:\n"
                      + _format_list())


def _numeric(table: pd.DataFrame, col: str, name: str) -> np.ndarray:
    """Column of strings -> float array; NaN words allowed; decimal comma handled when the
    separator is not a comma; mixed decimal separators and non-numbers are errors.
    Columns the fast parser already read as numbers are returned as they are."""
    column = table[col]
    if column.dtype.kind in "fiu":
        return column.to_numpy(float)
    text = column.astype(str).to_numpy(dtype=object)
    joined = "\n".join(text)                      # one pass over the text, not one per value
    if re.search(r'^[ \t\r"]|[ \t\r"]$', joined, flags=re.MULTILINE):
        text = np.array([v.strip().strip('"') for v in text], dtype=object)
        joined = "\n".join(text)
    sep = table.attrs.get("sep", ",")
    if sep != ",":
        table.attrs.setdefault("decimal", set())
        if "," in joined:
            table.attrs["decimal"].add(",")
        if re.search(r"\d\.\d|^\.\d|\d\.$|\.\d*[eE]", joined, flags=re.MULTILINE):
            table.attrs["decimal"].add(".")
        if table.attrs["decimal"] == {",", "."}:
            raise FormatError(f"{name}: mixed decimal separators (both '.' and ',' appear in "
                              f"numbers, e.g. column {col!r}); re-export with one locale")
        if "," in joined:
            text = np.array(joined.replace(",", ".").split("\n"), dtype=object)
    vals = pd.to_numeric(pd.Series(text), errors="coerce").to_numpy(float)
    for i in np.flatnonzero(np.isnan(vals)):         # NaN words are allowed, nothing else
        if text[i].lower() not in _NAN_WORDS:
            raise FormatError(f"{name}: non-numeric value {text[i]!r} in column {col!r} at "
                              f"data row {i + 1} (line {i + 2})")
    return vals


def _check_time(t, name):
    t = np.asarray(t, float)
    if np.isnan(t).any():
        i = int(np.flatnonzero(np.isnan(t))[0])
        raise FormatError(f"{name}: missing time at data row {i + 1}")
    dt = np.diff(t)
    if (dt < 0).any():
        i = int(np.flatnonzero(dt < 0)[0])
        raise FormatError(f"{name}: time decreases at data row {i + 2} ({t[i]:.6g} s -> "
                          f"{t[i + 1]:.6g} s); sort the file or split it into runs")


ON_DUPLICATE = ("error", "drop", "mean")


def merge_duplicates(data: pd.DataFrame, name: str, on_duplicate: str = "error"):
    """Samples that share a timestamp: ``"error"`` (FormatError naming the rows), ``"drop"``
    (keep the first of each group) or ``"mean"`` (their mean).  Returns (data, number of
    samples removed)."""
    if on_duplicate not in ON_DUPLICATE:
        raise ValueError(f"on_duplicate={on_duplicate!r}: use one of {ON_DUPLICATE}")
    t = data.index.to_numpy(float)
    dup = np.diff(t) == 0
    if not dup.any():
        return data, 0
    if on_duplicate == "error":
        i = int(np.flatnonzero(dup)[0])
        raise FormatError(f"{name}: duplicate time {t[i]:.6g} s at data rows {i + 1} and "
                          f"{i + 2} ({int(dup.sum())} duplicate samples in all); remove them, "
                          'or read with on_duplicate="drop" (keep the first) or "mean" '
                          "(notebook 07: READ_OPTIONS = {'on_duplicate': 'drop'})")
    if on_duplicate == "drop":
        out = data[~data.index.duplicated(keep="first")]
    else:
        out = data.groupby(level=0, sort=False).mean()
        out.index.name = data.index.name
    return out, int(len(data) - len(out))


def _frame(t, ax, ay, az, **extra) -> pd.DataFrame:
    t = np.asarray(t, float)
    d = {"ax": ax, "ay": ay, "az": az}
    d.update({k: v for k, v in extra.items() if v is not None})
    return pd.DataFrame(d, index=pd.Index(t - t[0] if t.size else t, name="t"))


def _find(cols, pattern):
    for c in cols:
        if re.fullmatch(pattern, c.strip().strip('"'), flags=re.IGNORECASE):
            return c
    return None


__all__ = ["ACC_UNITS", "FORMATS", "FormatError", "ON_DUPLICATE", "RecordingWarning",
           "SPEED_UNITS", "TIME_UNITS", "detect_format", "merge_duplicates", "parse_table"]
