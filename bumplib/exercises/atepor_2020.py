"""Exercises of notebook 04 (Atepor 2020, the cubic quarter car).

Context: ``p`` (the corrected parameter set), ``p_demo`` and ``Y`` (the illustration set and
the road amplitude of the try-it cell, m), ``L`` (the speed bump's length of the try-it cell, m).
"""
from __future__ import annotations

import math

from . import exercise


@exercise("04.1", "speed (km/h) at which the speed bump's Eq. (6) frequency equals the "
          "wheel-hop frequency ωn = √(k_2/m_2)", level=1, kind="number", unit="km/h",
          rtol=0.01, hint="Eq. (6): Ω = π V / (3.6 L) with V in km/h; solve Ω = ωn for V")
def resonance_speed(p, L):
    return 3.6 * L * math.sqrt(p["k_2"] / p["m_2"]) / math.pi


@exercise("04.2", "ratio of the peak amplitudes of the first-order frequency-response curves "
          "for 2Y and for Y (illustration set)", level=2, kind="number", unit="-", rtol=1e-3,
          hint="atmms.frequency_response_curve(p_demo, Y)['a'].max() for both amplitudes")
def amplitude_ratio(p_demo, Y):
    from ..papers import atepor_2020_mms as atmms

    peak = [atmms.frequency_response_curve(p_demo, y)["a"].max() for y in (Y, 2 * Y)]
    return float(peak[1] / peak[0])


@exercise("04.3", "smallest cubic stiffness k_1 (N/m³) for which the illustration set at "
          "amplitude Y has jumps (the fold onset)", level=3, kind="number", unit="N/m³",
          rtol=0.02, close=10.0,
          hint="bisect on k_1 (geometric mean of the bracket) with "
               "len(atmms.jump_points(p_demo.replace(k_1=k1), Y)) > 0; the criterion "
               "κ a_max² = 8μ/(3√3) is only first order")
def fold_onset(p_demo, Y):
    from ..papers import atepor_2020_mms as atmms

    lo, hi = 1e3, 1e10
    if atmms.jump_points(p_demo.replace(k_1=lo), Y).shape[0] or \
            not atmms.jump_points(p_demo.replace(k_1=hi), Y).shape[0]:
        raise ValueError("the fold onset is not inside 1e3-1e10 N/m³ for this amplitude")
    while hi / lo > 1 + 1e-4:
        mid = math.sqrt(lo * hi)
        lo, hi = (lo, mid) if len(atmms.jump_points(p_demo.replace(k_1=mid), Y)) else (mid, hi)
    return hi


def example_context() -> dict:
    from ..params import load_params

    p = load_params("atepor_2020")
    return {"p": p, "p_demo": p.replace(c_1=37.5, c_2=0.0, k_1=2e7), "Y": 5e-4, "L": 0.6}


__all__ = ["amplitude_ratio", "example_context", "fold_onset", "resonance_speed"]
