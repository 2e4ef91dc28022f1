"""The catalogue of recordings in ``data/measured`` and the choice of recordings by scenario."""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from ..paths import measured_dir, repo_root
from .sidecar import load_sidecar

CATALOG_COLUMNS = ["file", "path", "paper", "scenario", "source", "speed_kmh", "channel",
                   "placement", "format", "bump", "sample_rate_hz", "seed", "licence",
                   "bump_shape", "bump_height_m", "bump_length_m"]


def catalog(directory=None) -> pd.DataFrame:
    """Every recording in ``data/measured`` (or ``directory``) with its sidecar fields.

    One row per recording file and sensor channel (multi-channel generic files give one row
    per channel; read them with ``read(row.path, channel=row.channel)``).  ``path`` is
    relative to the repository root (``read`` resolves it from anywhere).  Sorted by file
    and channel.  Example::

        bl.measured.catalog().query("paper == 'skoda_half_car' and speed_kmh == 20")
    """
    d = Path(directory) if directory is not None else measured_dir()
    rows = []
    for sc in sorted(d.glob("*.json")):
        stem = sc.name.split(".")[0]
        meta = load_sidecar(sc)
        files = sorted(f for f in d.iterdir()
                       if f.name.split(".")[0] == stem and f.suffix != ".json")
        for f in files:
            chans = meta.get("channels") or [meta.get("channel")]
            for ch in chans:
                try:
                    rel = str(f.resolve().relative_to(repo_root()))
                except ValueError:
                    rel = str(f)
                bump = meta.get("bump") or {}
                rows.append({
                    "file": f.name, "path": rel, "paper": meta.get("paper"),
                    "scenario": meta.get("scenario"), "source": meta.get("source"),
                    "speed_kmh": meta.get("speed_kmh"), "channel": ch,
                    "placement": (meta.get("placements") or {}).get(ch, meta.get("placement")),
                    "format": meta.get("format"),
                    "bump": _bump_text(bump), "sample_rate_hz": meta.get("sample_rate_hz"),
                    "seed": meta.get("seed"), "licence": meta.get("licence"),
                    "bump_shape": bump.get("shape"), "bump_height_m": bump.get("height_m"),
                    "bump_length_m": bump.get("length_m")})
    return pd.DataFrame(rows, columns=CATALOG_COLUMNS)


def _bump_text(b):
    if not b:
        return None
    parts = [b.get("shape", "?")]
    for k in ("height_m", "length_m"):
        if isinstance(b.get(k), (int, float)):
            parts.append(f"{k[:-2]} {b[k]:g} m")
    return ", ".join(parts)



#: order of sources in :func:`recordings_for`: real recordings first
SOURCE_ORDER = {"measured": 0, "unknown": 1, None: 1, "synthetic": 2}


def recordings_for(paper: str, bump: str | None = None, speed_kmh: float | None = None,
                   scenario: str | None = None, channel: str | None = None,
                   speed_tolerance: float = 0.1, directory=None) -> pd.DataFrame:
    """The catalogue rows of every recording of ``paper`` that matches the scenario,
    measured recordings first (then unknown, then synthetic; within each by file, channel).

    ``bump``: the sidecar's bump shape (e.g. ``"trapezoid"``, ``"1-cos"``); ``speed_kmh``:
    nominal speed, matched within ``speed_tolerance`` (relative); ``scenario``: a substring
    of the sidecar's scenario; ``channel``: one sensor of multi-channel files.  An empty
    frame (with the catalogue's columns) if nothing matches: a notebook then says so instead
    of failing.  Every notebook that overlays recordings chooses them here, so adding a real
    recording to ``data/measured`` makes it appear in each notebook it belongs to.
    """
    cat = catalog(directory)
    sel = cat["paper"] == paper
    if bump is not None:
        sel &= cat["bump_shape"] == bump
    if speed_kmh is not None:
        v = pd.to_numeric(cat["speed_kmh"], errors="coerce")
        sel &= (v - speed_kmh).abs() <= speed_tolerance * abs(speed_kmh)
    if scenario is not None:
        sel &= cat["scenario"].astype(str).str.contains(scenario, regex=False)
    if channel is not None:
        sel &= cat["channel"] == channel
    out = cat[sel].copy()
    out["_order"] = out["source"].map(lambda s: SOURCE_ORDER.get(s, 1))
    out = out.sort_values(["_order", "file", "channel"], kind="mergesort", na_position="first")
    return out.drop(columns="_order").reset_index(drop=True)


__all__ = ["CATALOG_COLUMNS", "SOURCE_ORDER", "catalog", "recordings_for"]
