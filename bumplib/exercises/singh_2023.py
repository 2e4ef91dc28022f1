"""Exercises of notebook 05 (Singh & Singh 2023, 7-DoF full car).

Context: ``p`` (Table-1's parameters), ``model`` (built from them), the try-it cell's hump
height ``h`` (m) and speed ``speed_kmh`` (km/h).
"""
from __future__ import annotations

import math

from . import exercise, open_exercise


def _peak(model, h, speed_kmh, **kw):
    from ..papers import singh_2023 as S

    return S.run_case(model, h, speed_kmh, "arc", dt=1e-3, settle=6.0, **kw)


@exercise("05.1", "damping ratio of a front corner if Table-1's damping unit (kN s/m) is taken "
          "literally", level=1, kind="number", unit="-", rtol=0.01,
          hint="ζ = c / (2 √(k m_corner)) with c = 1000 × c_f in N s/m; S.body_mass_per_corner "
               "gives m_corner")
def literal_damping_ratio(p):
    from ..papers import singh_2023 as S

    return S.corner_damping_ratio(1e3 * p["c_f"], p["k_f"], S.body_mass_per_corner(p)["front"])


@exercise("05.2", "maximum body displacement (m) over an IRC hump of height h at the try-it "
          "speed, predicted by linearity from a 0.100 m run", level=2, kind="number", unit="m",
          rtol=0.01, hint="peak(h) ≈ h / 0.100 × peak(0.100 m) at the same speed: "
                          "S.case_metrics(S.run_case(...), 'arc', 0.100)['peak']")
def linear_prediction(model, h, speed_kmh):
    from ..papers import singh_2023 as S

    return float(S.case_metrics(_peak(model, h, speed_kmh), "arc", h)["peak"])


@exercise("05.3", "largest roll angle (degrees) with the hump of height h under the left track "
          "only, at the try-it speed", level=2, kind="number", unit="deg", rtol=0.01,
          hint="S.run_case(..., both_tracks=False); the column phi is in radians")
def one_track_roll(model, h, speed_kmh):
    return math.degrees(float(_peak(model, h, speed_kmh, both_tracks=False)["phi"].abs().max()))


open_exercise("05.4", "why do the times of Tables 2-4 multiplied by the speed give nearly the "
              "same distance (about 28 m), and which rows break the pattern?", level=2)


def example_context() -> dict:
    from ..models import singh_2023 as SM
    from ..params import load_params

    p = load_params("singh_2023")
    return {"p": p, "model": SM.build(p), "h": 0.200, "speed_kmh": 75}


__all__ = ["example_context", "linear_prediction", "literal_damping_ratio", "one_track_roll"]
