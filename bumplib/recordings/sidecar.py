"""Sidecars: the JSON file beside each recording, its types, and the labelling rules
(synthetic recordings say so in their name; every other file is measured and says how)."""
from __future__ import annotations

import json
from pathlib import Path

from .text import FormatError


def sidecar_path(path) -> Path:
    """``<dir>/<file name up to the first dot>.json``."""
    p = Path(path)
    return p.with_name(p.name.split(".")[0] + ".json")


def _load_sidecar(p: Path) -> dict:
    sc = sidecar_path(p)
    if sc.exists() and sc != p:
        return load_sidecar(sc)
    return {}


#: sidecar fields bumplib reads, and the JSON types they must have (others are kept as
#: given); see data/measured/README.md
SIDECAR_TYPES = {
    "source": (str,), "paper": (str,), "scenario": (str,), "format": (str,),
    "channel": (str,), "placement": (str,), "licence": (str,), "file": (str,),
    "gravity_included": (bool,), "forward_axis": (str, list),
    "speed_kmh": (int, float, type(None)), "sample_rate_hz": (int, float, type(None)),
    "seed": (int, type(None)), "channels": (list,), "placements": (dict,), "bump": (dict,),
    "platform": (str,), "vehicle": (dict,),
}
_JSON_NAMES = {str: "a string", bool: "true/false", list: "a list", dict: "an object {...}",
               int: "a number", float: "a number", type(None): "null"}


def load_sidecar(path) -> dict:
    """The JSON sidecar of a recording as a dict, its types checked (FormatError naming
    the field otherwise): it must be one JSON object, and the fields bumplib uses
    (:data:`SIDECAR_TYPES`) must have their types."""
    sc = Path(path)
    try:
        meta = json.loads(sc.read_text(encoding="utf-8"))
    except json.JSONDecodeError as e:
        raise FormatError(f"sidecar {sc.name} is not valid JSON: {e}") from None
    except UnicodeDecodeError as e:
        raise FormatError(f"sidecar {sc.name} is not UTF-8 text ({e.reason} at byte "
                          f"{e.start}); save it as UTF-8") from None
    if not isinstance(meta, dict):
        raise FormatError(f"sidecar {sc.name} holds {_JSON_NAMES.get(type(meta), 'a value')}"
                          ', but a sidecar is one JSON object: {"source": "measured", '
                          '"speed_kmh": 20, ...} (see data/measured/README.md)')
    for key, types in SIDECAR_TYPES.items():
        if key not in meta:
            continue
        v = meta[key]
        ok = isinstance(v, types) and not (isinstance(v, bool) and bool not in types)
        if ok and key == "channels":
            ok = all(isinstance(c, str) for c in v)
        if ok and key == "forward_axis" and isinstance(v, list):
            ok = len(v) == 3 and all(isinstance(c, (int, float)) and not isinstance(c, bool)
                                     for c in v)
        if not ok:
            want = " or ".join(dict.fromkeys(_JSON_NAMES[t] for t in types))
            if key == "channels":
                want = "a list of strings"
            elif key == "forward_axis":
                want = 'a phone axis such as "+y" or a list of 3 numbers'
            raise FormatError(f"sidecar {sc.name}: {key!r} must be {want}, got {v!r}")
    return meta


#: what a measured recording's sidecar must state (data/measured/README.md, "Adding a real
#: recording"): enough to reproduce the run and to cite it
PROTOCOL_FIELDS = ("source", "paper", "scenario", "app", "format", "device", "placement",
                   "forward_axis", "vehicle", "speed_kmh", "speed_method", "bump",
                   "sample_rate_hz", "recorded_by", "licence")
#: what a synthetic recording's sidecar must state (generator, version and seed reproduce it)
SYNTHETIC_FIELDS = ("source", "generator", "generator_version", "seed", "app", "format",
                    "placement", "vehicle", "speed_kmh", "bump", "sample_rate_hz", "licence",
                    "paper", "scenario")


def labelling_problems(path) -> list[str]:
    """What is wrong with the labelling of recording ``path`` ([] if nothing).

    A file whose name contains ``.synthetic.`` must have a sidecar saying ``"source":
    "synthetic"`` with the generator's fields; any other file must have a sidecar saying
    ``"source": "measured"`` with the protocol's fields (:data:`PROTOCOL_FIELDS`)."""
    p = Path(path)
    sc = sidecar_path(p)
    if not sc.exists():
        return [f"{p.name}: no sidecar {sc.name}"]
    meta = load_sidecar(sc)
    synthetic = ".synthetic." in p.name + "."
    want, fields = ("synthetic", SYNTHETIC_FIELDS) if synthetic else ("measured",
                                                                      PROTOCOL_FIELDS)
    out = []
    if meta.get("source") != want:
        out.append(f"{p.name}: sidecar says source {meta.get('source')!r}, but a file "
                   + ("named .synthetic." if synthetic else "without .synthetic. in its name")
                   + f" must say {want!r}")
    out += [f"{p.name}: sidecar {sc.name} lacks {k!r}" for k in fields if k not in meta]
    return out


__all__ = ["PROTOCOL_FIELDS", "SIDECAR_TYPES", "SYNTHETIC_FIELDS", "labelling_problems",
           "load_sidecar", "sidecar_path"]
