"""What the papers published about measured accelerations, and how a synthetic run compares.

Only two papers measured: Viet Dung 2025 Sec. 4.1 (phone on the rear seat of a RAV4, 30 km/h
over a 0.15 m trapezoid: "the largest amplitudes exceeding 7 m/s²") and the Skoda paper
(seed 002) Sec. 5 (rear axle, pelvis and head at 10, 20, 30 km/h; the text quotes the
simulated peak-to-peak values, and Fig. 14 says measured and simulated differ by at most
22 %, so the measured values lie within ±22 % of the quoted ones).  The ranges below follow
from those sentences; the sidecar of every synthetic recording states its own values next to
them and whether they fall inside.  Both sentences can be read two ways (:data:`READINGS`):
each row is judged under both, and its ``verdict`` is "not-reproducible" where they disagree.
Nothing here tunes the generator; two inputs no source
gives were swept openly against one row each (:mod:`.calibration`); the row that chose a value
says ``"status": "calibrated"`` and carries the record, every other row says ``"evidence"``.
"""
from __future__ import annotations

from .. import published
from .calibration import CALIBRATED, CALIBRATING_ROW, NOT_CALIBRATED, SWEPT_ONLY_ROW

#: Viet Dung 2025 Sec. 4.1: "> 7 m/s²"; "same order" read as at most 3 x that (21 m/s²)
VIET_DUNG_RANGE_M_S2 = (7.0, 21.0)
#: the other reading: the same order of magnitude, less than 10 x (70 m/s²)
VIET_DUNG_OTHER_RANGE_M_S2 = (7.0, 70.0)
VIET_DUNG_SOURCE = ("Viet Dung 2025 Sec. 4.1 (Figs 30-31): vertical acceleration at the phone, "
                    "'largest amplitudes exceeding 7 m/s²'; range read as 7-21 m/s² (> 7, same "
                    "order)")
#: Skoda Fig. 14: measured within ±22 % of the simulated values quoted in Sec. 5
SKODA_TOLERANCE = 0.22
#: The sentences the ranges rest on can be read two ways; every row is judged under the reading
#: used from the start and under the other plausible one.  A row inside under one and outside
#: under the other has the verdict "not-reproducible": the paper's words do not decide it.
READINGS = {
    "skoda_half_car": {
        "used": "Fig. 14's percentage difference taken relative to the simulated value s: the "
                "measured value within [0.78 s, 1.22 s]",
        "other": "relative to the measured value m: |m - s| <= 0.22 m, i.e. m within "
                 "[s / 1.22, s / 0.78]",
        "why": "Fig. 14 plots 'percentage differences of the measured values and data obtained "
               "by numerical simulation' without saying which of the two is the base"},
    "viet_dung_2025": {
        "used": "'exceeding 7 m/s²' and of the same order: at most 3 x, 7-21 m/s²",
        "other": "of the same order of magnitude: less than 10 x, 7-70 m/s²",
        "why": "Sec. 4.1 gives only a lower bound ('the largest amplitudes exceeding 7 m/s²'); "
               "how far above it a phone's peak is still 'the same order' is a reading"},
}
SKODA_POINT = {"rear_axle_left": "a_rear_pp", "rear_axle_right": "a_rear_pp",
               "pelvis": "a_pelvis_pp", "head": "a_head_pp"}


#: why a value is outside its range, as far as we know (notebook 07, Sec. 7 shows the runs)
WHY_OUTSIDE = {
    ("viet_dung_2025", "phone"): (
        "the generator's suspension reaches its bump stops over this bump (simulation."
        "bump_stop_contact); its jounce clearance was calibrated on the semi-sine's row, and "
        "no ramp/plateau split of the plausible range brings this row inside "
        "(bumplib.synthetic.calibration.NOT_CALIBRATED); nothing was softened to match"),
    ("skoda_half_car", "pelvis"): (
        "the generator's seat passes on less of the body's motion to the pelvis at 20 and "
        "30 km/h than the paper's values imply (their pelvis is 0.7-0.9 x their rear value); "
        "the paper's own Muksian-Nash passenger (Tab. 3) on the same seat motion, or a hump "
        "twice as long, stays below too (notebook 07 Sec. 7); not fitted"),
}


def verdict(inside: bool, inside_other: bool) -> str:
    """"inside" or "outside" when both readings agree, else "not-reproducible"."""
    if inside == inside_other:
        return "inside" if inside else "outside"
    return "not-reproducible"


def _entry(paper, sensor, quantity, ours, lo, hi, source, stem, other):
    inside, inside_other = bool(lo <= ours <= hi), bool(other[0] <= ours <= other[1])
    e = {"quantity": quantity, "ours": ours, "published_range": [lo, hi],
         "inside": inside, "source": source, "status": "evidence",
         "reading": READINGS[paper]["used"],
         "other_reading": {"reading": READINGS[paper]["other"], "why": READINGS[paper]["why"],
                           "published_range": list(other), "inside": inside_other},
         "verdict": verdict(inside, inside_other)}
    key = CALIBRATING_ROW.get((stem, sensor))
    if key is not None:     # this row chose an input: it cannot also confirm the generator
        e["status"] = "calibrated"
        e["calibrated_input"] = dict(CALIBRATED[key], key=key)
    swept = SWEPT_ONLY_ROW.get((stem, sensor))
    if swept is not None:            # swept on this row, nothing chosen: still evidence
        e["swept_input"] = dict(NOT_CALIBRATED[swept], key=swept)
    if not e["inside"]:
        e["outside"] = ("above" if ours > hi else "below") + ": " + WHY_OUTSIDE.get(
            (paper, sensor), "the generator's value from sourced vehicle data, not fitted to "
                             "the range")
    return e


def published_comparison(paper: str, speed_kmh: float, peaks: dict,
                         stem: str | None = None) -> dict:
    """The sidecar's ``published_comparison``: per sensor, our value, the published range
    and its source, ``inside`` (true/false) under the ``reading`` used, the same under the
    ``other_reading`` of :data:`READINGS`, the ``verdict`` of both (:func:`verdict`),
    ``status`` ("evidence", or "calibrated" with the ``calibrated_input`` record for a row
    that chose an input; ``swept_input`` on a row an input was swept on without finding a
    value, :mod:`.calibration`; ``stem`` is the recording's name) and, when outside,
    ``outside`` (above or below, and why as far as we know); ``{"published": "none"}`` for a
    paper that published no measured acceleration."""
    if paper == "viet_dung_2025":
        lo, hi = VIET_DUNG_RANGE_M_S2
        return {"phone": _entry(paper, "phone", "peak |vertical acceleration| (m/s²)",
                                peaks["phone"]["peak_abs_m_s2"], lo, hi, VIET_DUNG_SOURCE,
                                stem, VIET_DUNG_OTHER_RANGE_M_S2)}
    if paper == "skoda_half_car":
        tab = published.read("skoda_half_car", "sec5_peaks")
        out = {}
        for name, qty in SKODA_POINT.items():
            if name not in peaks:
                continue
            row = tab[(tab["group"] == "pp") & (tab["quantity"] == qty)
                      & (tab["speed_kmh"] == round(speed_kmh))]
            if row.empty:
                continue
            v = float(row["value"].iloc[0])
            lo, hi = v * (1 - SKODA_TOLERANCE), v * (1 + SKODA_TOLERANCE)
            out[name] = _entry(paper, name, "peak-to-peak vertical acceleration (g)",
                               peaks[name]["peak_to_peak_g"], lo, hi,
                               f"Skoda paper Sec. 5 ({qty} = {v:g} g at {round(speed_kmh)} "
                               "km/h, simulated) with Fig. 14's ±22 % between measured and "
                               "simulated", stem,
                               (v / (1 + SKODA_TOLERANCE), v / (1 - SKODA_TOLERANCE)))
        return out
    return {"published": "none: the paper reports no measured acceleration"}


__all__ = ["READINGS", "SKODA_POINT", "SKODA_TOLERANCE", "VIET_DUNG_OTHER_RANGE_M_S2",
           "VIET_DUNG_RANGE_M_S2", "VIET_DUNG_SOURCE", "WHY_OUTSIDE", "published_comparison",
           "verdict"]
