"""Smartphone acceleration recordings: readers for real app exports, frames, sync, catalogue.

``read(path)`` recognises the exporting app from the content and returns a
:class:`Recording` with ``.data`` (DataFrame indexed by time ``t`` in s from the first
sample, columns ``ax, ay, az`` in m/s² in the *phone* frame, plus ``speed`` in m/s and
gravity columns ``gx, gy, gz`` when the app wrote them), ``.meta`` (the JSON sidecar merged
with what the file says about itself) and ``.format`` (which reader was used, a key of
:data:`FORMATS`).

Sign conventions.  Every reader returns the *specific force* the accelerometer measures, in
the Android convention: a phone lying face up at rest reads ``az = +9.81 m/s²``.  iOS
reports the opposite sign (SensorLog always; Sensor Logger unless "Standardise Units &
Frames" was on), which the readers undo.  The vehicle frame
(:meth:`Recording.to_vehicle_frame`) is ISO 8855: x forward, y to the left, z up; a car at
rest reads ``az = +g``; braking gives ``ax < 0``.

One module per concept: :mod:`.text` (decoding, header, numbers, time checks),
:mod:`.phyphox`, :mod:`.sensorlog`, :mod:`.sensor_logger`, :mod:`.physics_toolbox`,
:mod:`.generic` (one per app format), :mod:`.reading` (``read`` and its plausibility
checks), :mod:`.sidecar` (sidecars and labelling rules), :mod:`.recording` (the
:class:`Recording` and its frame, gravity, resampling and filter steps),
:mod:`.processing` (gravity estimate, bump passages, alignment) and :mod:`.catalogue`
(``catalog``, ``recordings_for``).  ``bumplib.measured`` is the same API under its old name.
Nothing here writes files.
"""
from ..constants import STANDARD_GRAVITY as G0  # m/s², converts readings in g
from .catalogue import CATALOG_COLUMNS, SOURCE_ORDER, catalog, recordings_for
from .processing import (
    BumpPassage,
    align,
    detect_bump,
    detect_bumps,
    estimate_gravity,
    require_duration,
    timing_report,
)
from .reading import RATE_RANGE_HZ, channels, check_plausible, read
from .recording import ANTI_ALIAS_CUTOFF, ANTI_ALIAS_RATIO, MAX_GAP, Recording
from .sidecar import (
    PROTOCOL_FIELDS,
    SIDECAR_TYPES,
    SYNTHETIC_FIELDS,
    labelling_problems,
    load_sidecar,
    sidecar_path,
)
from .text import (
    ACC_UNITS,
    FORMATS,
    ON_DUPLICATE,
    SPEED_UNITS,
    TIME_UNITS,
    FormatError,
    RecordingWarning,
    detect_format,
)

__all__ = ["ACC_UNITS", "ANTI_ALIAS_CUTOFF", "ANTI_ALIAS_RATIO", "BumpPassage", "CATALOG_COLUMNS",
           "FORMATS", "FormatError", "G0", "MAX_GAP", "ON_DUPLICATE", "PROTOCOL_FIELDS",
           "RATE_RANGE_HZ", "Recording",
           "RecordingWarning", "SIDECAR_TYPES", "SOURCE_ORDER", "SPEED_UNITS",
           "SYNTHETIC_FIELDS", "TIME_UNITS", "align", "catalog", "channels", "check_plausible",
           "detect_bump", "detect_bumps", "detect_format", "estimate_gravity", "labelling_problems",
           "load_sidecar", "read", "recordings_for", "require_duration", "sidecar_path",
           "timing_report"]
