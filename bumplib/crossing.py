"""Your own recording of one bump crossing, end to end (the steps of notebook 07).

:func:`analyse` runs them all; each step is also a function of its own, and each returns
what it found together with a plain-words ``note`` of what it found and assumed:

1. :func:`load` — read any supported export (:func:`bumplib.recordings.read`);
2. :func:`vehicle_frame` — rotate into ISO 8855 (x forward, y left, z up), remove gravity,
   resample to a uniform grid;
3. :func:`find_crossing` — the bump passage(s) (:func:`bumplib.recordings.detect_bump`);
4. :func:`identify_car` — speed (GPS where the file has it, else from the delay between the
   axle impacts and the wheelbase) and the equivalent quarter car
   (:func:`bumplib.identify.identify`);
5. :func:`simulate_match` — the textbook quarter car (``bumplib.models.quarter_car``) with
   the identified ride frequencies (front and rear) and damping, simulated by
   :func:`bumplib.simulate` over the bump the user describes, combined for both axles and
   aligned with the recording;
6. :func:`comfort_table` — ISO 2631-1 numbers of the recording and of the model side by side
   (:func:`bumplib.comfort.summary`), at the file's own rate where W_k needs it
   (:func:`full_rate`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from . import comfort, identify, recordings

#: the sampling rate the record is resampled to (Hz)
FS = 100.0


@dataclass
class Step:
    """What a step found (``value``) and the sentence that says so (``note``)."""

    value: object
    note: str

    def __repr__(self):
        return self.note


def load(path, crop_s=None, **read_options) -> Step:
    """Read ``path`` (:func:`bumplib.recordings.read` with ``read_options``), keeping only
    ``crop_s`` = (t0, t1) (s, the file's own times) if given: the drive without the phone
    being put down and picked up, or one crossing of several."""
    rec = recordings.read(path, **read_options)
    if crop_s is not None:
        t0, t1 = crop_s
        whole = (float(rec.data.index[0]), float(rec.data.index[-1]))
        rec = rec.crop(t0, t1)
        if len(rec.data) < 2:
            raise ValueError(f"crop_s = {crop_s!r} keeps no samples: the record runs from "
                             f"t = {whole[0]:.2f} s to {whole[1]:.2f} s")
    rep = rec.timing()
    bits = [f"read {rec.meta.get('file', path)} as {rec.format!r} "
            f"({recordings.FORMATS[rec.format].split(':')[0]})",
            f"{rep['n_samples']} samples over {rep['duration_s']:.1f} s at about "
            f"{rep['fs_median_hz']:.0f} Hz",
            "gravity included" if rec.gravity_included else "gravity removed by the app",
            f"source: {rec.source}" + (" (a SYNTHETIC recording, not a measurement)"
                                        if rec.is_synthetic else "")]
    if crop_s is not None:
        bits.append(f"kept t = {crop_s[0]:g} s to {crop_s[1]:g} s of the file")
    for key, what in (("channel", "sensor read"), ("axis_convention", "axes"),
                      ("files_used", "files used"),
                      ("duplicates_removed", "duplicate samples removed")):
        if key in rec.meta:
            bits.append(f"{what}: {rec.meta[key]}")
    if "speed" in rec.data.columns and rec.data["speed"].notna().any():
        bits.append("the file has a GPS speed column")
    return Step(rec, "; ".join(bits))


def vehicle_frame(rec, forward=None, up=None, fs: float = FS) -> Step:
    """Vehicle frame (ISO 8855), gravity removed, resampled to ``fs``."""
    veh = rec.to_vehicle_frame(forward=forward, up=up)
    if rec.gravity_included or {"gx", "gy", "gz"} <= set(rec.data):
        found = f"gravity {np.linalg.norm(rec.gravity()):.2f} m/s² found"
    else:
        found = f"gravity removed by the app; up given as {tuple(map(float, up))} (phone axes)"
    R = np.array(veh.meta["rotation"])
    tilt = math.degrees(math.acos(min(1.0, abs(R[2] @ np.array([0.0, 0.0, 1.0])))))
    out = veh.remove_gravity().resample(fs)
    rep = out.meta["resampled_from"]
    how = veh.meta.get("frame_method", "")
    fwd = forward if forward is not None else rec.meta.get("forward_axis", "from the data")
    note = (f"{found}; the phone's z axis was tilted "
            f"{tilt:.0f}° from vertical; x (forward) from the {how} with the phone axis "
            f"{fwd!r} pointing forward; gravity removed; resampled to {fs:g} Hz (timestamp "
            f"jitter {1e3 * rep['jitter_s']:.2g} ms, {rep['n_gaps']} gaps, longest interval "
            f"{1e3 * rep['longest_gap_s']:.0f} ms)")
    if rep.get("anti_alias_hz"):
        note += (f", low-passed at {rep['anti_alias_hz']:g} Hz first so that nothing above "
                 f"{fs / 2:g} Hz folds into the band (the file's own rate: about "
                 f"{rep['fs_median_hz']:.0f} Hz)")
    moved = _largest_tilt(rec, R[2])
    if moved is not None and moved[0] > MOVED_DEG:
        note += (f"; WARNING: the phone moved: its vertical turned {moved[0]:.0f}° away from "
                 f"the one used here around t = {moved[1]:.1f} s (braking or cornering tilt "
                 f"it by less than {MOVED_DEG:g}°), so part of the record is in the wrong "
                 "frame: keep only the part where the phone lay still (CROP_S = (t0, t1) in "
                 "notebook 07, or rec.crop(t0, t1))")
    return Step(out, note)


#: how far (degrees) the direction of the phone's low-passed specific force (2 s means) may
#: turn from the vertical the frame uses before the frame step says the phone moved: a
#: braking or cornering of 0.5 g tilts it by 27°
MOVED_DEG = 35.0


def _largest_tilt(rec, up, window: float = 2.0):
    """(largest angle in degrees, its time in s) between ``up`` (phone axes) and the
    ``window``-s mean of the specific force (the gravity channels if the file has them, else
    the acceleration when gravity is included); None when neither is there."""
    if {"gx", "gy", "gz"} <= set(rec.data):
        cols = ["gx", "gy", "gz"]
    elif rec.gravity_included:
        cols = ["ax", "ay", "az"]
    else:
        return None
    d = rec.data[cols].dropna()
    t = d.index.to_numpy(float)
    dt = 0.1
    n = int(round(window / dt))
    grid = np.arange(t[0], t[-1], dt)
    if grid.size <= n:
        return None
    v = np.column_stack([np.interp(grid, t, d[c].to_numpy(float)) for c in cols])
    mean = np.column_stack([np.convolve(v[:, j], np.ones(n) / n, mode="valid")
                            for j in range(3)])
    u = mean / np.linalg.norm(mean, axis=1, keepdims=True)
    angle = np.degrees(np.arccos(np.clip(u @ np.asarray(up, float), -1.0, 1.0)))
    i = int(np.argmax(angle))
    return float(angle[i]), float(grid[i] + 0.5 * (n - 1) * dt)


#: a burst this close to the record's start or end (s) may be the phone being put down or
#: picked up, and find_crossing says so
EDGE_S = 2.0


def find_crossing(rec) -> Step:
    """The strongest burst of vertical vibration (:func:`bumplib.recordings.detect_bumps`),
    with the other bursts listed and a warning when it lies at the record's start or end."""
    recordings.require_duration(rec, 4.0, "finding the crossing")
    bursts = recordings.detect_bumps(rec)
    bp = max(bursts, key=lambda b: b.peak)               # the earliest of equal peaks
    note = (f"strongest vertical burst from t = {bp.t_start:.2f} s to {bp.t_end:.2f} s (peak "
            f"{bp.peak:.3g} m/s² at {bp.t_peak:.2f} s): taken as the crossing, front and rear "
            "axle together")
    others = sorted((b for b in bursts if b is not bp), key=lambda b: -b.peak)
    if others:
        note += (f"; {len(others)} weaker burst{'s' if len(others) > 1 else ''}: "
                 + ", ".join(f"t = {b.t_start:.1f}-{b.t_end:.1f} s ({b.peak:.2g} m/s²)"
                             for b in others[:5]) + ("..." if len(others) > 5 else ""))
    t = rec.data.index if hasattr(rec, "data") else rec.index
    ends = [where for where, gap in (("start", bp.t_start - float(t[0])),
                                     ("end", float(t[-1]) - bp.t_end)) if gap < EDGE_S]
    if ends:
        note += (f"; WARNING: it lies within {EDGE_S:g} s of the record's {' and '.join(ends)}"
                 ": if that is the phone being put down or picked up, not the bump, keep only "
                 "the drive (CROP_S = (t0, t1) in notebook 07, or rec.crop(t0, t1))")
    return Step(bp, note)


def identify_car(rec, bump: dict, wheelbase: float | None = None,
                 speed: float | None = None, t_bump: float | None = None, **options) -> Step:
    ident = identify.identify(rec, bump, wheelbase=wheelbase, speed=speed, t_bump=t_bump,
                              **options)
    how = {"GPS": "the GPS speed in the file at the crossing",
           "given": "the speed you gave",
           "front-rear delay and the given wheelbase": (
               f"the delay between the front- and rear-axle impacts ({ident.delay_s:.3f} s) "
               f"and the wheelbase you gave ({ident.wheelbase_m:g} m)")}[ident.speed_source]
    note = (f"speed {ident.speed_kmh:.1f} km/h from {how}; " + ident.describe()
            + "; assumed: " + "; ".join(ident.assumptions))
    return Step(ident, note)


def quarter_car_params(ident, sprung_mass: float = 400.0, axle: str = "front"):
    """Parameters of the textbook quarter car with the identified ride frequency and damping
    of ``axle`` ("front" or "rear"; the rear one is the front one when a single frequency
    was fitted), a corner of ``sprung_mass`` kg; wheel per
    :data:`bumplib.identify.MASS_RATIO`, :data:`bumplib.identify.TYRE_RATIO`."""
    from .params import load_params

    if axle not in ("front", "rear"):
        raise ValueError(f"axle = {axle!r}: use 'front' or 'rear'")
    f_mode = ident.f_rear_hz if axle == "rear" and ident.f_rear_hz is not None \
        else ident.f_body_hz
    f_ride, zeta = _ride_from_mode(f_mode, ident.zeta)
    k_r = sprung_mass * (2 * math.pi * f_ride) ** 2
    k_t = identify.TYRE_RATIO * k_r
    k_s = k_r * k_t / (k_t - k_r)
    c_s = 2 * zeta * math.sqrt(k_r * sprung_mass)
    return load_params("quarter_car").replace(m_s=sprung_mass, m_u=identify.MASS_RATIO
                                              * sprung_mass, k_s=k_s, k_t=k_t, c_s=c_s)


def _ride_from_mode(f_mode: float, zeta_mode: float):
    """The (ride frequency, damping ratio) whose quarter car has this body mode (inverts
    :func:`bumplib.identify.body_mode` by a few Newton steps)."""
    x = np.array([f_mode, zeta_mode])
    for _ in range(20):
        fm, zm = identify.body_mode(*x)
        r = np.array([fm - f_mode, zm - zeta_mode])
        if np.abs(r).max() < 1e-10:
            break
        h = 1e-6
        J = np.column_stack([(np.array(identify.body_mode(x[0] + h, x[1])) - (fm, zm)) / h,
                             (np.array(identify.body_mode(x[0], x[1] + h)) - (fm, zm)) / h])
        x = x - np.linalg.solve(J, r)
    return float(x[0]), float(x[1])


def simulate_match(rec, ident, bump: dict, t_end: float | None = None) -> Step:
    """The textbook quarter car with the identified ride, simulated by ``bl.simulate`` over
    the described bump, front axle plus rear axle (each with its own identified frequency
    when two were fitted; the fitted amplitudes, the fitted delay),
    aligned with the recording (:func:`bumplib.recordings.align`)."""
    import warnings

    import bumplib as bl

    from . import models, roads

    WheelLiftWarning = bl.WheelLiftWarning
    prof = identify.described_bump(bump, x0=1.0)
    lead = 1.0 / ident.speed_m_s                   # the tyre reaches the bump at t = lead
    t_end = t_end or round(lead + ident.delay_s + 5.0, 1)
    axles = ("front",) if ident.f_rear_hz is None else ("front", "rear")
    body = {}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", WheelLiftWarning)
        for axle in axles:
            model = models.quarter_car.build(quarter_car_params(ident, axle=axle))
            road = roads.wheel_inputs(model, profile=prof, speed=ident.speed_m_s, t_end=t_end,
                                      patch_length=0.15)
            sim = bl.simulate(model, road, t_end, dt=1e-3, outputs=["z_s_ddot"])
            body[axle] = sim["z_s_ddot"].to_numpy()
    t = sim.index.to_numpy()
    rear = body.get("rear", body["front"])
    both = ident.amp_front * body["front"] + ident.amp_rear * np.interp(t - ident.delay_s, t,
                                                                        rear, left=0.0)
    model_df = pd.DataFrame({"az": both}, index=pd.Index(t, name="t"))
    shift = recordings.align(model_df, rec, channel="az", max_shift=float(rec.data.index[-1]))
    lift = any(issubclass(w.category, WheelLiftWarning) for w in caught)
    which = ("the identified body mode" if len(axles) == 1 else
             "the identified front-axle body mode, and for the rear axle one with the "
             "rear-axle mode")
    note = (f"textbook quarter car (400 kg corner) with ride frequency and damping giving "
            f"{which}, over the {bump['shape']} bump {bump['height_m']:g} m high "
            f"and {bump['length_m']:g} m long at {ident.speed_kmh:.1f} km/h, front axle plus "
            f"rear axle {ident.delay_s:.3f} s later (amplitudes {ident.amp_front:.2f} and "
            f"{ident.amp_rear:.2f}); aligned by cross-correlation: model time + "
            f"{shift:.2f} s = recording time" + ("; the model's tyre left the road"
                                                  if lift else ""))
    return Step({"model": model_df, "shift": shift}, note)


#: the sampling rate ISO 2631-1 asks for W_k (Hz): twice the upper end of its 0.5-80 Hz band
ISO_FS = 160.0


def full_rate(raw, rec, forward=None, up=None):
    """The record to evaluate ISO 2631-1 on: ``rec`` (the vehicle frame at :data:`FS`) when
    the file ``raw`` was recorded at FS or slower; else the vehicle frame at the file's own
    rate (to 1 Hz), which keeps what resampling to FS filters out (above 40 Hz: an engine's
    or a rough road's part of W_k, whose band goes to 80 Hz).  ``forward``/``up`` as for
    :func:`vehicle_frame`."""
    fs = round(recordings.processing.timing_report(raw.data.index)["fs_median_hz"])
    if not fs > FS:
        return rec
    return vehicle_frame(raw, forward=forward, up=up, fs=float(fs)).value


def comfort_table(rec, model_df, shift: float, window: float = 6.0) -> Step:
    """ISO 2631-1 (W_k, vertical) of the recording and of the model over the same window,
    starting 1 s before the model's crossing, at the rate of ``rec`` (:func:`full_rate`
    gives the record at the file's own rate when that is what W_k needs)."""
    t0 = shift + model_df.index[0]
    a_rec = rec.data["az"]
    a_rec = a_rec[(a_rec.index >= t0) & (a_rec.index <= t0 + window)]
    fs = 1.0 / float(np.median(np.diff(a_rec.index)))
    a_mod = pd.Series(model_df["az"].to_numpy(), index=model_df.index + shift, name="az")
    a_mod = comfort.resample(a_mod[(a_mod.index >= t0) & (a_mod.index <= t0 + window)], fs)
    label = "recording" + (" (synthetic)" if getattr(rec, "is_synthetic", False) else "")
    tab = comfort.summary({label: a_rec, "model": a_mod}, weighting="Wk",
                          min_fs=min(ISO_FS, fs))
    rep = rec.meta.get("resampled_from", {})
    if fs >= ISO_FS:
        how = f"evaluated at {fs:.0f} Hz, which W_k's band (to 80 Hz) needs"
    else:
        how = (f"evaluated at {fs:.0f} Hz: ISO asks for {ISO_FS:g} Hz for W_k, so the part "
               f"above {rep.get('anti_alias_hz') or fs / 2:g} Hz is missed (negligible for a "
               "body response; not for an engine's vibration")
        if rep.get("anti_alias_hz"):
            how += (f"; this file has about {rep['fs_median_hz']:.0f} Hz: pass "
                    "bl.crossing.full_rate(raw, rec) to evaluate at that rate")
        how += ")"
    return Step(tab, f"ISO 2631-1, vertical (W_k), over {window:g} s around the crossing; "
                     + how)


@dataclass
class Analysis:
    """Every step's result and note."""

    steps: dict = field(default_factory=dict)

    def __getitem__(self, name):
        return self.steps[name].value

    def notes(self) -> str:
        return "\n".join(f"{k}: {s.note}" for k, s in self.steps.items())


def analyse(path, bump: dict, wheelbase: float | None = None, speed: float | None = None,
            forward=None, up=None, read_options=None, identify_options=None,
            crop_s=None) -> Analysis:
    """All the steps on one file (see the module docstring)."""
    out = Analysis()
    out.steps["read"] = load(path, crop_s=crop_s, **(read_options or {}))
    out.steps["frame"] = vehicle_frame(out["read"], forward=forward, up=up)
    rec = out["frame"]
    out.steps["crossing"] = find_crossing(rec)
    out.steps["identify"] = identify_car(rec, bump, wheelbase=wheelbase, speed=speed,
                                         t_bump=out["crossing"].t_start,
                                         **(identify_options or {}))
    out.steps["model"] = simulate_match(rec, out["identify"], bump)
    m = out["model"]
    out.steps["comfort"] = comfort_table(full_rate(out["read"], rec, forward=forward, up=up),
                                         m["model"], m["shift"])
    return out


__all__ = ["Analysis", "EDGE_S", "FS", "ISO_FS", "MOVED_DEG", "Step", "analyse",
           "comfort_table", "find_crossing", "full_rate", "identify_car", "load",
           "quarter_car_params", "simulate_match", "vehicle_frame"]
