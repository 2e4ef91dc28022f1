"""Sensor Logger (Kelvin Choi, iOS and Android): one CSV, or the zip / folder export.

Checked against the app's documentation (github.com/tszheichoi/awesome-sensor-logger:
README "Understanding Timestamps" and "Accessing Recording Metadata", UNITS.md,
COORDINATES.md, CROSSPLATFORM.md):

- every sensor CSV has ``time`` (ns since the epoch, UTC) and ``seconds_elapsed`` (s since
  the start tap, may be negative), then the values; acceleration files ``z, y, x`` in m/s²;
- ``Accelerometer.csv`` is acceleration *without* gravity on both platforms;
  ``TotalAcceleration.csv`` (with gravity) exists on Android only; ``Gravity.csv`` is the
  gravity vector in m/s² — on an iPhone, "create acceleration with gravity by combining the
  Accelerometer and Gravity sensor readings" (UNITS.md), which :func:`read_export` does;
- ``Metadata.csv``: ``version, device name, recording time, platform`` (iOS or Android),
  and in newer versions the app version and the "Standardise Units & Frames" setting;
- iOS and Android differ by a sign in all three acceleration axes and in gravity (a phone
  flat on a table: gravity along −z on iOS, +z on Android) unless "Standardise Units &
  Frames" (version 1.29+) was on, which converts iOS to the Android convention.  bumplib
  returns the Android convention (specific force, +z up for a phone face up at rest), so an
  iOS recording without standardisation is multiplied by −1;
- ``Location.csv``: ``speed`` in m/s (negative = invalid), the GPS speed.
"""
from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np

from ..plausibility import warn_outside
from .text import FormatError, RecordingWarning, _decode, _find, _frame, _numeric, parse_table

APP = "Sensor Logger"
GRAVITY_HINT = ("in Sensor Logger also log 'Gravity' (Settings > Sensor Configuration), and "
                "read the whole export (the zip or the folder), so Accelerometer.csv + "
                "Gravity.csv give the acceleration with gravity")
SENSOR_FILES = ("TotalAcceleration.csv", "Accelerometer.csv", "Gravity.csv", "Location.csv",
                "Metadata.csv")
_TRUE = {"true", "1", "yes", "on", "standardised", "standardized"}
_FALSE = {"false", "0", "no", "off", "", "none"}


def _axes(table, name):
    """(t in s, [x, y, z] in m/s²) of one Sensor Logger sensor table."""
    cols = list(table.columns)
    found = {a: _find(cols, a) for a in ("x", "y", "z")}
    missing = [a for a, c in found.items() if c is None]
    if missing:
        raise FormatError(f"{name}: Sensor Logger file without the column(s) {missing}; "
                          "expected time, seconds_elapsed, z, y, x")
    t = _times(table, name)
    return t, [_numeric(table, found[a], name) for a in "xyz"]


def _times(table, name):
    cols = list(table.columns)
    tn, se = _find(cols, "time"), _find(cols, "seconds_elapsed")
    if tn is not None:
        t = _numeric(table, tn, name) * 1e-9
        if np.isfinite(t).all():
            return t
    if se is None:
        raise FormatError(f"{name}: Sensor Logger file without 'time' or 'seconds_elapsed'")
    return _numeric(table, se, name)


def platform_sign(info: dict, name: str) -> tuple[float, str]:
    """(+1 or −1, what was decided) from Metadata.csv / the sidecar: −1 for iOS without
    "Standardise Units & Frames"."""
    plat = str(info.get("platform", "")).strip().lower()
    std_raw = info.get("standardisation", info.get("standardise", None))
    std = None
    if std_raw is not None:
        v = str(std_raw).strip().lower()
        std = True if v in _TRUE else False if v in _FALSE else None
        if std is None:
            warn_outside(f"{name}: Metadata.csv says standardisation = {std_raw!r}, which "
                         "bumplib cannot interpret; assumed 'Standardise Units & Frames' OFF",
                         RecordingWarning)
            std = False
    if plat in ("ios", "ipados"):
        if std:
            return 1.0, "iOS with 'Standardise Units & Frames' on: Android convention kept"
        return -1.0, ("iOS without 'Standardise Units & Frames': all axes multiplied by -1 "
                      "(Android convention, +z up for a phone face up at rest)")
    if plat == "android":
        return 1.0, "Android convention (as recorded)"
    return 1.0, ("platform unknown (no Metadata.csv, no 'platform' in the sidecar): Android "
                 "convention assumed; an iPhone file without standardisation would have every "
                 "axis reversed")


def read_table(table, name, opts=None):
    """One Sensor Logger CSV (TotalAcceleration.csv, Accelerometer.csv): data, meta, gravity.

    Whether gravity is included: the sidecar's ``gravity_included``, else the file name
    (TotalAcceleration / Accelerometer), else the mean magnitude.  The platform (sign) comes
    from a ``Metadata.csv`` beside the file or the sidecar's ``platform``.
    """
    opts = opts or {}
    sidecar_meta = opts.get("sidecar", {})
    t, a = _axes(table, name)
    low = Path(name).name.lower()
    if "gravity_included" in sidecar_meta:
        grav, how = bool(sidecar_meta["gravity_included"]), "sidecar"
    elif "totalacceleration" in low:
        grav, how = True, "file name TotalAcceleration"
    elif low.startswith("accelerometer"):
        grav, how = False, "file name Accelerometer"
    else:
        grav = abs(float(np.nanmean(np.sqrt(a[0]**2 + a[1]**2 + a[2]**2))) - 9.81) < 3.0
        how = "mean magnitude"
    info = dict(opts.get("metadata") or {})
    info.setdefault("platform", sidecar_meta.get("platform", ""))
    sign, rule = platform_sign(info, name)
    meta = {"app": APP, "gravity_included_from": how, "axis_convention": rule,
            "gravity_hint": GRAVITY_HINT}
    meta.update({k: v for k, v in info.items() if v not in ("", None)})
    return _frame(t, *(sign * x for x in a)), meta, grav


def metadata(text: str, name: str = "Metadata.csv") -> dict:
    """Metadata.csv (one header row, one data row) as a dict of stripped strings."""
    cols, table = parse_table(text, name)
    row = table.iloc[0]
    return {c.strip(): str(row[c]).strip() for c in cols}


def read_export(files: dict, where: str, sidecar_meta: dict | None = None):
    """A Sensor Logger export: ``files`` maps file names (no folders) to bytes.

    TotalAcceleration.csv if present (Android), else Accelerometer.csv + Gravity.csv summed
    sample by sample (gravity interpolated onto the accelerometer's times), else
    Accelerometer.csv alone (gravity removed: the frame then needs ``up=``).  The Gravity
    channels are kept as ``gx, gy, gz``; Location.csv's ``speed`` becomes ``speed``.
    """
    sidecar_meta = sidecar_meta or {}
    have = sorted(files)

    def table(fname):
        return parse_table(_decode(files[fname], Path(fname)), f"{where}:{fname}")[1]

    info = metadata(_decode(files["Metadata.csv"], Path("Metadata.csv")),
                    f"{where}:Metadata.csv") if "Metadata.csv" in files else {}
    if not info and sidecar_meta.get("platform"):
        info = {"platform": sidecar_meta["platform"]}
    sign, rule = platform_sign(info, where)
    grav = None
    if "Gravity.csv" in files:
        grav = _axes(table("Gravity.csv"), f"{where}:Gravity.csv")
    if "TotalAcceleration.csv" in files:
        used = "TotalAcceleration.csv"
        t, a = _axes(table(used), f"{where}:{used}")
        included = True
    elif "Accelerometer.csv" in files:
        t, a = _axes(table("Accelerometer.csv"), f"{where}:Accelerometer.csv")
        if grav is not None:
            used = "Accelerometer.csv + Gravity.csv"
            g_on_t = [np.interp(t, grav[0], g) for g in grav[1]]
            a = [x + g for x, g in zip(a, g_on_t)]
            included = True
        else:
            used, included = "Accelerometer.csv (no Gravity.csv)", False
    else:
        raise FormatError(f"{where}: a Sensor Logger export without TotalAcceleration.csv or "
                          f"Accelerometer.csv (it holds {have}); enable the Accelerometer in "
                          "Sensor Logger and export the recording as a zip")
    extra = {}
    if grav is not None:
        extra.update(gx=np.interp(t, grav[0], grav[1][0]), gy=np.interp(t, grav[0], grav[1][1]),
                     gz=np.interp(t, grav[0], grav[1][2]))
        extra = {k: sign * v for k, v in extra.items()}
    if "Location.csv" in files:
        loc = table("Location.csv")
        sp_col = _find(list(loc.columns), "speed")
        if sp_col is not None:
            tl = _times(loc, f"{where}:Location.csv")
            v = _numeric(loc, sp_col, f"{where}:Location.csv")
            ok = np.isfinite(v) & (v >= 0)              # negative = invalid (UNITS.md)
            if ok.sum() >= 2:
                inside = (t >= tl[ok][0]) & (t <= tl[ok][-1])
                extra["speed"] = np.where(inside, np.interp(t, tl[ok], v[ok]), np.nan)
    meta = {"app": APP, "files_used": used, "axis_convention": rule,
            "export_files": have, "gravity_hint": GRAVITY_HINT}
    meta.update({k: v for k, v in info.items() if v not in ("", None)})
    return _frame(t, *(sign * x for x in a), **extra), meta, included


def files_of_zip(zf: zipfile.ZipFile) -> dict:
    """{base name: bytes} of the CSV files in a Sensor Logger zip (folders ignored)."""
    return {Path(n).name: zf.read(n) for n in zf.namelist()
            if n.lower().endswith(".csv") and not n.endswith("/")}


def files_of_folder(folder: Path) -> dict:
    return {f.name: f.read_bytes() for f in sorted(folder.iterdir())
            if f.is_file() and f.suffix.lower() == ".csv"}


def is_export(names) -> bool:
    """Whether a set of file names looks like a Sensor Logger export."""
    names = {Path(n).name for n in names}
    return bool(names & {"Metadata.csv", "TotalAcceleration.csv"}) or \
        {"Accelerometer.csv", "Gravity.csv"} <= names


def sibling_metadata(p: Path) -> dict:
    """Metadata.csv next to a single Sensor Logger CSV (a folder export), else {}."""
    m = p.with_name("Metadata.csv")
    if m.exists() and m != p:
        return metadata(_decode(m.read_bytes(), m), str(m.name))
    return {}


__all__ = ["APP", "GRAVITY_HINT", "SENSOR_FILES", "files_of_folder", "files_of_zip",
           "is_export", "metadata", "platform_sign", "read_export", "read_table",
           "sibling_metadata"]
