"""The generator's inputs that no source gives, calibrated openly against one published row each.

Two inputs of the Viet Dung 2025 drives are missing from every source we have: the RAV4's
jounce (bump-stop) clearance and the split of the test trapezoid's "width of 20 cm" (Sec. 4)
into ramps and plateau.  Over bumps 10-15 cm high both decide whether the suspension reaches
its bump stops and how hard, i.e. the phone's peak.  Each was swept over its plausible range
against ONE comparison row and a value chosen by :data:`RULE`, stated before the sweep and
applied mechanically:

* the clearance (:data:`CALIBRATED`), on the semi-sine row: a value was found; that row is
  marked ``"status": "calibrated"`` in its sidecar
  (:func:`bumplib.synthetic.comparison.published_comparison`) and is no evidence that the
  generator is right;
* the ramp (:data:`NOT_CALIBRATED`), on the trapezoid row: no value of its recorded
  plausible range brings the row inside, so the earlier assumption stays and the row stays
  outside (and, having chosen nothing, evidence).

Every other row is evidence.  Notebook 07 Sec. 7 re-runs both sweeps and checks that the rule
still gives the shipped values.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

RULE = ("on a grid over the plausible range, the value nearest the earlier assumption for "
        "which the calibrating row is inside its published range; equally near: the smaller; "
        "none inside: keep the earlier assumption and leave the row outside")

#: inputs a sweep chose: name -> the record the calibrating row's sidecar entry carries as
#: ``calibrated_input`` (the sweep runs over ``plausible_range`` in steps of ``step``; ``chosen``
#: is what vehicle.SUV uses)
CALIBRATED = {
    "suv_jounce_clearance": {
        "name": "jounce clearance of the RAV4-like SUV: suspension compression from static "
                "to bump-stop contact (m)",
        "plausible_range": [0.060, 0.110], "step": 0.005,
        "range_reason": "no figure for the RAV4 found; 75-100 mm (3-4 in) of jounce travel "
                        "from the design load to the stop is the usual order for passenger cars "
                        "(an engineering estimate, not taken from a text we hold), widened by "
                        "15 mm at either end for where the elastomer stop starts to bear",
        "assumed_before": 0.070, "chosen": 0.085, "rule": RULE,
        "row": ["viet_dung_2025_semisine_30kmh", "phone"],
        "calibrating_row": "viet_dung_2025_semisine_30kmh / phone (the semi-sine has no other "
                           "missing input)",
        "verdict": "flips within the range (the semi-sine's peak falls steadily with the "
                   "clearance): the chosen value is the nearest to the earlier assumption at "
                   "which the row is inside, nothing more",
        "also_used_by": "viet_dung_2025_trapezoid_30kmh",
        "other_reading": "under the other reading of the published range (7-70 m/s², "
                         "comparison.READINGS) every value of the plausible range is inside and "
                         "the earlier 0.070 m would have stood: this calibration rests on the "
                         "7-21 m/s² reading"},
}

#: inputs swept by the same rule for which no plausible value brought the row inside: the
#: earlier assumption stays (``chosen``), the row stays outside and stays evidence
NOT_CALIBRATED = {
    "trapezoid_ramp": {
        "name": "ramp length of the Viet Dung 2025 test trapezoid, each side (m); plateau = "
                "0.20 m - 2 x ramp",
        "plausible_range": [0.02, 0.08], "step": 0.01,
        "range_reason": "the range recorded for the same input in data/assumptions/"
                        "viet_dung_2025.csv (test-trapezoid-ramp; Sec. 4 gives only 'a width of "
                        "20 cm and a height of 15 cm')",
        "assumed_before": 0.05, "chosen": 0.05, "rule": RULE,
        "row": ["viet_dung_2025_trapezoid_30kmh", "phone"],
        "outcome": "no value inside: every ramp of the range peaks above 21 m/s² with the "
                   "calibrated clearance; only ramps of 0.10 m, a triangle with no plateau "
                   "(outside the recorded range), come inside; the earlier 0.05 m is kept",
        "other_reading": "under the other reading of the published range (7-70 m/s², "
                         "comparison.READINGS) the ramps of 0.04-0.08 m are inside, the earlier "
                         "0.05 m among them, and the rule would have kept it"},
}

#: every swept input
SWEPT = {**CALIBRATED, **NOT_CALIBRATED}

#: the comparison row (stem, sensor) -> the input it chose (rows that chose nothing: absent)
CALIBRATING_ROW = {tuple(r["row"]): k for k, r in CALIBRATED.items()}
#: the comparison row -> the input swept on it without a value found
SWEPT_ONLY_ROW = {tuple(r["row"]): k for k, r in NOT_CALIBRATED.items()}


def grid(key: str) -> np.ndarray:
    """The sweep grid of input ``key`` (rounded to the step's decimals: exact grid values)."""
    (lo, hi), step = SWEPT[key]["plausible_range"], SWEPT[key]["step"]
    n = int(round((hi - lo) / step))
    return np.round(lo + step * np.arange(n + 1), 3)


def choose(values, peaks, low: float, high: float, before: float) -> float:
    """:data:`RULE`: the value nearest ``before`` among ``values`` whose ``peaks`` lie in
    [``low``, ``high``]; equally near: the smaller; none: ``before``."""
    v = np.asarray(values, float)
    ok = (np.asarray(peaks) >= low) & (np.asarray(peaks) <= high)
    if not ok.any():
        return float(before)
    cand = v[ok]
    dist = np.round(np.abs(cand - before), 9)
    return float(cand[np.lexsort((cand, dist))[0]])


def sweep(key: str) -> pd.DataFrame:
    """Re-run the calibrating row's drive over the grid of input ``key`` (all other inputs as
    shipped): columns value, peak (m/s², the sidecar's ``ours``), inside, and inside under
    the other reading of the range (``comparison.READINGS``); one batch."""
    from dataclasses import replace

    # imported here: vehicle and scenarios read the chosen values from this module
    from .comparison import VIET_DUNG_OTHER_RANGE_M_S2, VIET_DUNG_RANGE_M_S2
    from .scenarios import scenarios, simulate_all

    stem = SWEPT[key]["row"][0]
    base = next(s for s in scenarios() if s.stem == stem)
    vals = grid(key)
    if key == "suv_jounce_clearance":
        runs = [replace(base, vehicle=replace(base.vehicle, jounce_clearance=float(c)))
                for c in vals]
    else:
        runs = [replace(base, bump=dict(base.bump, ramp_m=float(r),
                                        plateau_m=round(0.20 - 2 * float(r), 3)))
                for r in vals]
    peaks = [r["peaks"]["phone"]["peak_abs_m_s2"] for r in simulate_all(runs)]
    (lo, hi), (lo2, hi2) = VIET_DUNG_RANGE_M_S2, VIET_DUNG_OTHER_RANGE_M_S2
    return pd.DataFrame({"value": vals, "peak": peaks,
                         "inside": [lo <= p <= hi for p in peaks],
                         "inside (other reading)": [lo2 <= p <= hi2 for p in peaks]})


__all__ = ["CALIBRATED", "CALIBRATING_ROW", "NOT_CALIBRATED", "RULE", "SWEPT", "SWEPT_ONLY_ROW",
           "choose", "grid", "sweep"]
