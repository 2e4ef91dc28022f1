"""Generic CSV: a time column and acceleration columns with their units in the header,
``t [s], ax [m/s^2], ay [m/s^2], az [m/s^2]`` (or ``[g]``, ``(ms)`` ...), optionally several
sensors as ``<channel>_ax [g], <channel>_ay [g] ...`` and a ``speed [km/h]`` column."""
from __future__ import annotations

from .text import (
    ACC_UNITS,
    SPEED_UNITS,
    TIME_UNITS,
    FormatError,
    _acc_axis,
    _frame,
    _name_unit,
    _numeric,
    _sniff_sep,
    _split_header,
)


def read_table(table, name, opts=None):
    """A generic CSV with units in the header: (data, meta, gravity_included)."""
    channel = (opts or {}).get("channel")
    cols = list(table.columns)
    t_col, t_unit = None, None
    acc = {}  # channel -> {axis: (col, unit)}
    extra = {}
    for c in cols:
        nu = _name_unit(c)
        if nu is None:
            continue
        nm, unit = nu
        if nm.lower() in ("t", "time", "timestamp") and t_col is None:
            t_col, t_unit = c, unit
            continue
        ax = _acc_axis(nm)
        if ax:
            acc.setdefault(ax[0], {})[ax[1]] = (c, unit)
        elif nm.lower() in ("speed", "v", "velocity"):
            extra["speed"] = (c, unit)
    if t_unit not in TIME_UNITS:
        raise FormatError(f"{name}: unknown time unit [{t_unit}] in column {t_col!r}; use one "
                          f"of {sorted(TIME_UNITS)}")
    complete = {ch: ax for ch, ax in acc.items() if set(ax) == {"x", "y", "z"}}
    if not complete:
        raise FormatError(f"{name}: no complete set of ax, ay, az columns with units")
    if channel is None:
        if len(complete) > 1:
            raise ValueError(f"{name} holds several sensors {sorted(map(str, complete))}; "
                             "pass channel=<one of them> (notebook 07: READ_OPTIONS = "
                             "{'channel': ...})")
        channel = next(iter(complete))
    if channel not in complete:
        raise ValueError(f"{name}: no channel {channel!r}; channels are "
                         f"{sorted(map(str, complete))}")
    t = _numeric(table, t_col, name) * TIME_UNITS[t_unit]
    a = []
    for axis in "xyz":
        c, unit = complete[channel][axis]
        if unit not in ACC_UNITS:
            raise FormatError(f"{name}: unknown acceleration unit [{unit}] in column {c!r}; use "
                              f"one of {sorted(ACC_UNITS)}")
        a.append(_numeric(table, c, name) * ACC_UNITS[unit])
    kw = {}
    if "speed" in extra:
        c, unit = extra["speed"]
        if unit not in SPEED_UNITS:
            raise FormatError(f"{name}: unknown speed unit [{unit}] in column {c!r}; use one "
                              f"of {sorted(SPEED_UNITS)}")
        kw["speed"] = _numeric(table, c, name) * SPEED_UNITS[unit]
    meta = {"app": "generic CSV"}
    if len(complete) > 1 or channel:
        meta["channels"] = sorted(map(str, complete))
    return _frame(t, *a, **kw), meta, True


def channels_in_header(text: str) -> list[str]:
    """Sensor channels named in the first non-blank line of ``text`` ([] if none)."""
    header = next((ln for ln in text.splitlines() if ln.strip()), "")
    cols = _split_header(header, _sniff_sep(header))
    found = set()
    for c in cols:
        nu = _name_unit(c)
        if nu and _acc_axis(nu[0]) and _acc_axis(nu[0])[0]:
            found.add(_acc_axis(nu[0])[0])
    return sorted(found)


__all__ = ["channels_in_header", "read_table"]
