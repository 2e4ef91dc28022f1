"""SensorLog (iOS, Bernd Thomas) CSV export.

Wide rows, one per logging tick: ``loggingTime(txt)``, ``loggingSample(N)``,
``accelerometerTimestamp_sinceReboot(s)``, ``accelerometerAccelerationX(G)`` ... (raw
accelerometer in g, with gravity), ``motionUserAccelerationX(G)`` and ``motionGravityX(G)``
(Core Motion's split), ``locationSpeed(m/s)`` (−1 when invalid).  Core Motion reports
acceleration with the opposite sign of the specific force (a phone face up at rest reads
z = −1 g), so every acceleration is multiplied by −g0.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from ..constants import STANDARD_GRAVITY as G0
from .text import FormatError, _find, _frame, _numeric

GRAVITY_HINT = ("enable 'Accelerometer' (raw, with gravity) or 'Motion' (user acceleration and "
                "gravity) in SensorLog's settings")


def read_table(table, name, opts=None):
    """A SensorLog CSV table: (data, meta, gravity_included)."""
    cols = list(table.columns)
    total = [_find(cols, rf"accelerometerAcceleration{a}\(G\)") for a in "XYZ"]
    user = [_find(cols, rf"motionUserAcceleration{a}\(G\)") for a in "XYZ"]
    grav_c = [_find(cols, rf"motionGravity{a}\(G\)") for a in "XYZ"]
    if None not in total:
        acc, grav = total, True
    elif None not in user:
        acc, grav = user, False
    else:
        raise FormatError(f"{name}: SensorLog file without accelerometerAcceleration[XYZ](G) "
                          "or motionUserAcceleration[XYZ](G); enable the accelerometer or "
                          "motion sensor in SensorLog")
    ts = _find(cols, r"accelerometerTimestamp_sinceReboot\(s\)") if grav else \
        _find(cols, r"motionTimestamp_sinceReboot\(s\)")
    if ts is not None:
        t = _numeric(table, ts, name)
    else:
        lt = _find(cols, r"loggingTime\(txt\)")
        if lt is None:
            raise FormatError(f"{name}: SensorLog file without loggingTime(txt) or sensor "
                              "timestamps")
        t = _iso_seconds(table[lt], name)
    # iOS reports acceleration with the opposite sign of specific force: multiply by -g0
    a = [-G0 * _numeric(table, c, name) for c in acc]
    extra = {}
    if None not in grav_c:
        g = [-G0 * _numeric(table, c, name) for c in grav_c]
        extra = dict(gx=g[0], gy=g[1], gz=g[2])  # the frame uses them either way
    sp = _find(cols, r"locationSpeed\(m/s\)")
    if sp is not None:
        v = _numeric(table, sp, name)
        extra["speed"] = np.where(v < 0, np.nan, v)  # iOS writes -1 when speed is invalid
    meta = {"app": "SensorLog", "gravity_hint": GRAVITY_HINT}
    lt = _find(cols, r"loggingTime\(txt\)")
    if lt is not None:
        meta["start_time"] = str(table[lt].iloc[0]).strip()
    return _frame(t, *a, **extra), meta, grav


def _iso_seconds(col: pd.Series, name) -> np.ndarray:
    s = col.astype(str).str.strip()
    ts = pd.to_datetime(s, format="ISO8601", utc=True, errors="coerce")
    if ts.isna().any():
        # SensorLog writes "2025-01-01 12:00:00.000 +0100"
        ts2 = pd.to_datetime(s, format="%Y-%m-%d %H:%M:%S.%f %z", utc=True, errors="coerce")
        ts = ts.fillna(ts2)
    if ts.isna().any():
        i = int(np.flatnonzero(ts.isna().to_numpy())[0])
        raise FormatError(f"{name}: cannot read time {s.iloc[i]!r} at data row {i + 1} "
                          "(expected ISO 8601 with offset, e.g. 2025-01-01T12:00:00.000+01:00)")
    ns = ts.astype("int64").to_numpy()
    return (ns - ns[0]) * 1e-9


__all__ = ["GRAVITY_HINT", "read_table"]
