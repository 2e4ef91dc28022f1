"""``read``: any supported export -> :class:`Recording`, with read-time plausibility checks."""
from __future__ import annotations

import io
import math
import zipfile
from pathlib import Path

import numpy as np

from ..paths import measured_dir, repo_root
from ..plausibility import warn_outside
from . import generic, phyphox, physics_toolbox, sensor_logger, sensorlog
from .processing import timing_report
from .recording import Recording
from .sidecar import load_sidecar, sidecar_path
from .text import (
    FormatError,
    RecordingWarning,
    _check_time,
    _decode,
    detect_format,
    merge_duplicates,
    parse_table,
)

#: reader of each CSV format: (table, name, opts) -> (data, meta, gravity_included)
TABLE_READERS = {
    "phyphox": phyphox.read_table, "sensorlog": sensorlog.read_table,
    "sensor-logger": sensor_logger.read_table, "physics-toolbox": physics_toolbox.read_g_force,
    "physics-toolbox-linear": physics_toolbox.read_linear, "generic": generic.read_table,
}

#: sampling rates a phone accelerometer plausibly writes (Hz)
RATE_RANGE_HZ = (5.0, 2000.0)


def read(path, channel: str | None = None, sidecar=True, on_duplicate: str = "error",
         check: bool = True) -> Recording:
    """Read a recording, detecting the app format from its content.

    ``path``: a CSV/TXT file, a phyphox ``.zip`` or ``.xlsx`` export, a Sensor Logger ``.zip``
    export or its unzipped folder; a bare name is also looked up in ``data/measured``.
    ``channel``: for generic files holding several sensors (``<channel>_ax [g]``...), which
    one.  ``sidecar``: merge ``<stem>.json`` (the name up to its first dot + ``.json``) into
    ``meta``.  ``on_duplicate``: samples sharing a timestamp are an error (``"error"``),
    or all but the first are dropped (``"drop"``) or they are averaged (``"mean"``); the
    number removed is in ``meta["duplicates_removed"]``.  ``check``: the read-time
    plausibility checks (:func:`check_plausible`: units of time and acceleration).
    """
    p = _resolve(path)
    meta = _load_sidecar(p) if sidecar else {}
    opts = {"channel": channel, "sidecar": meta}
    if p.is_dir():
        data, fmeta, fmt, grav = _read_folder(p, meta)
    else:
        raw = p.read_bytes()
        if not raw or raw.isspace():
            raise FormatError(f"{p.name}: the file is empty")
        if raw[:4] == b"PK\x03\x04":
            data, fmeta, fmt, grav = _read_zip(p, raw, meta)
        else:
            text = _decode(raw, p)
            if fmt_is_sensor_logger_file(p):
                opts["metadata"] = sensor_logger.sibling_metadata(p)
            data, fmeta, fmt, grav = _read_text(text, p.name, opts)
    data, n_dup = merge_duplicates(data, p.name, on_duplicate)
    _check_time(data.index.to_numpy(), p.name)
    meta = {**fmeta, **meta}
    if n_dup:
        meta["duplicates_removed"] = n_dup
        meta["on_duplicate"] = on_duplicate
    if channel is not None:
        meta["channel"] = channel
    if "gravity_included" in meta and fmt == "sensor-logger":
        grav = bool(meta["gravity_included"])
    meta.setdefault("file", p.name)
    if check:
        check_plausible(data, grav, fmt, p.name)
    return Recording(data=data, meta=meta, format=fmt, frame="phone", gravity_included=grav)


def fmt_is_sensor_logger_file(p: Path) -> bool:
    return p.name in sensor_logger.SENSOR_FILES


def _read_text(text: str, name: str, opts: dict):
    cols, table = parse_table(text, name)
    fmt = detect_format(cols)
    data, meta, grav = TABLE_READERS[fmt](table, name, opts)
    return data, meta, fmt, grav


def _read_zip(p: Path, raw: bytes, sidecar_meta: dict):
    try:
        zf = zipfile.ZipFile(io.BytesIO(raw))
    except zipfile.BadZipFile as e:
        raise FormatError(f"{p.name}: corrupt zip file ({e})") from None
    names = zf.namelist()
    if any(Path(n).suffix.lower() == ".xml" and "sheet" in n for n in names):
        return (*_xlsx(p, raw),)
    if sensor_logger.is_export(names):
        data, meta, grav = sensor_logger.read_export(sensor_logger.files_of_zip(zf), p.name,
                                                     sidecar_meta)
        return data, meta, "sensor-logger-export", grav
    if any(n.startswith("meta/") for n in names) or not any(
            Path(n).name in sensor_logger.SENSOR_FILES for n in names):
        data, meta, grav = phyphox.read_zip(p, zf)
        return data, meta, "phyphox-zip", grav
    raise FormatError(f"{p.name}: a zip bumplib does not recognise (it holds {names[:6]}); "
                      "supported: the phyphox zipped CSV export and the Sensor Logger zip "
                      "export")


def _xlsx(p: Path, raw: bytes):
    data, meta, grav = phyphox.read_xlsx(p, raw)
    return data, meta, "phyphox-xlsx", grav


def _read_folder(p: Path, sidecar_meta: dict):
    files = sensor_logger.files_of_folder(p)
    if not sensor_logger.is_export(files):
        raise FormatError(f"{p} is a directory but not a Sensor Logger export (no Metadata.csv, "
                          "TotalAcceleration.csv or Accelerometer.csv + Gravity.csv in it); "
                          "pass one recording file")
    data, meta, grav = sensor_logger.read_export(files, p.name, sidecar_meta)
    return data, meta, "sensor-logger-export", grav


def check_plausible(data, gravity_included: bool, fmt: str, name: str) -> None:
    """Read-time checks of units: FormatError for a sampling rate outside
    :data:`RATE_RANGE_HZ` (time unit wrong by 1000) and for a gravity magnitude off by a
    factor g (g written as m/s² or the reverse); RecordingWarning when the magnitude is
    merely far from g."""
    t = data.index.to_numpy(float)
    if t.size >= 3:
        fs = timing_report(t)["fs_median_hz"]
        lo, hi = RATE_RANGE_HZ
        head = "the time header" if fmt == "generic" else "how the time column was converted"
        if math.isfinite(fs) and fs > hi:
            raise FormatError(
                f"{name}: the time column gives {fs:.4g} samples per second, more than a "
                f"phone writes ({lo:g}-{hi:g} Hz): the times look 1000 x too small, e.g. "
                f"seconds written under a [ms] header; check {head} (s <-> ms)")
        if fs < lo:
            raise FormatError(
                f"{name}: the time column gives {fs:.4g} samples per second, fewer than a "
                f"phone writes ({lo:g}-{hi:g} Hz): the times look 1000 x too large, e.g. "
                f"milliseconds written under a [s] header; check {head} (ms <-> s)")
    A = data[["ax", "ay", "az"]].to_numpy(float)
    mag = np.sqrt((A**2).sum(axis=1))
    mag = mag[np.isfinite(mag)]
    if mag.size < 3:
        return
    m = float(np.median(mag))
    if gravity_included:
        if 0.5 < m < 1.6:
            raise FormatError(
                f"{name}: the median |a| is {m:.3g} m/s², but a phone at rest or in a car "
                f"reads about 9.81 m/s² with gravity: the values look like g written as "
                "m/s²; use a [g] header (or multiply by 9.81)")
        if 60 < m < 160:
            raise FormatError(
                f"{name}: the median |a| is {m:.3g} m/s², about 9.81 x gravity: the values "
                "look like m/s² written as g; use an [m/s^2] header (or divide by 9.81)")
        if not 7.0 < m < 13.0:
            warn_outside(f"{name}: the median |a| is {m:.3g} m/s², far from gravity "
                         "(9.81 m/s²) though the format includes gravity: check the units, "
                         "and that the phone was fixed (not sliding or falling)",
                         RecordingWarning)
    elif 7.0 < m < 13.0:
        warn_outside(f"{name}: the format has gravity removed, but the median |a| is "
                     f"{m:.3g} m/s², about g: the file seems to include gravity; if so, set "
                     '"gravity_included": true in its sidecar', RecordingWarning)


def channels(path) -> list[str]:
    """Sensor channels in a generic multi-channel file ([] for single-sensor files)."""
    p = _resolve(path)
    if p.is_dir():
        return []
    raw = p.read_bytes()
    if raw[:4] == b"PK\x03\x04":
        return []
    return generic.channels_in_header(_decode(raw, p))


def _resolve(path) -> Path:
    p = Path(path)
    if p.exists():
        return p
    for base in (repo_root(), measured_dir()):
        q = base / p
        if q.exists():
            return q
    raise FileNotFoundError(f"no recording at {path!s} (also looked in {measured_dir()})")


def _load_sidecar(p: Path) -> dict:
    sc = sidecar_path(p)
    if sc.exists() and sc != p:
        return load_sidecar(sc)
    return {}


__all__ = ["RATE_RANGE_HZ", "TABLE_READERS", "channels", "check_plausible", "read"]
