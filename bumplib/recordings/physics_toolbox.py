"""Physics Toolbox Sensor Suite (Vieyra Software) CSV exports.

g-Force Meter: ``time,gFx,gFy,gFz,TgF`` (g-force in g, gravity included); Linear
Accelerometer: ``time,ax,ay,az,aT`` (m/s², gravity removed).  ``time`` is seconds from the
start or a clock time ``HH:MM:SS:mmm``; rows end with a separator on some versions.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..constants import STANDARD_GRAVITY as G0
from .text import FormatError, _find, _frame, _numeric

GRAVITY_HINT = ("record with Physics Toolbox's 'g-Force Meter' (gravity included) instead of "
                "the 'Linear Accelerometer'")


def read_g_force(table, name, opts=None):
    """g-Force Meter: time, gFx, gFy, gFz[, TgF] in g, with gravity."""
    cols = list(table.columns)
    t = _clock_seconds(table[_find(cols, "time")], table, name)
    a = [G0 * _numeric(table, _find(cols, f"gF{c}"), name) for c in "xyz"]
    meta = {"app": "Physics Toolbox Sensor Suite", "tool": "g-Force Meter"}
    return _frame(t, *a), meta, True


def read_linear(table, name, opts=None):
    """Linear Accelerometer: time, ax, ay, az[, aT] in m/s², gravity removed by the phone."""
    cols = list(table.columns)
    t = _clock_seconds(table[_find(cols, "time")], table, name)
    a = [_numeric(table, _find(cols, f"a{c}"), name) for c in "xyz"]
    meta = {"app": "Physics Toolbox Sensor Suite", "tool": "Linear Accelerometer",
            "gravity_hint": GRAVITY_HINT}
    return _frame(t, *a), meta, False


def _clock_seconds(col, table, name):
    s = col.astype(str).str.strip()
    if s.str.fullmatch(r"[-+0-9.,eE]+").all():
        tmp = pd.DataFrame({"t": s})
        tmp.attrs["sep"] = table.attrs.get("sep", ",")
        return _numeric(tmp, "t", name)
    # clock time: HH:MM:SS:mmm, HH:MM:SS.fff or MM:SS.fff
    parts = s.str.split(r"[:]", regex=True)
    out = np.empty(len(s))
    for i, p in enumerate(parts):
        try:
            if len(p) == 4:
                h, m, sec, ms = p
                v = int(h) * 3600 + int(m) * 60 + int(sec) + int(ms) / 10 ** len(ms)
            elif len(p) == 3:
                v = int(p[0]) * 3600 + int(p[1]) * 60 + float(p[2].replace(",", "."))
            elif len(p) == 2:
                v = int(p[0]) * 60 + float(p[1].replace(",", "."))
            else:
                raise ValueError
        except ValueError:
            raise FormatError(f"{name}: cannot read time {s.iloc[i]!r} at data row {i + 1} "
                              "(seconds, HH:MM:SS:mmm or HH:MM:SS.fff)") from None
        out[i] = v
    # a recording may pass midnight
    wrap = np.concatenate([[0.0], np.cumsum(np.diff(out) < -43200) * 86400.0])
    return out + wrap


__all__ = ["GRAVITY_HINT", "read_g_force", "read_linear"]
