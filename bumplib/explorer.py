"""The primer's bump explorer: sliders for bump shape, height, length and speed, and what a
crossing does to the body — peak acceleration, VDV, and the ISO 2631-1 comfort label.

:func:`evaluate` is the computation (plain numbers in, a dict out; tested without a browser);
:func:`bump_explorer` wraps it in ipywidgets.  Stated choices: the bump's front is 3 m ahead of
the tyre at t = 0; the record is 10 s long (the comfort label of a single bump depends on the
record length, notebook 06 §3); the body acceleration ``z_s_ddot`` stands in for the seat's, so
the weighting is Wk; a trapezoid has ramps of 30 % and a plateau of 40 % of its length.
"""
from __future__ import annotations

import html
import warnings

from . import roads
from .simulation import WheelLiftWarning, simulate

__all__ = ["RECORD_S", "SHAPES", "bump_explorer", "evaluate", "make_bump"]

#: the record length of every evaluation (s)
RECORD_S = 10.0
#: the bump's front, ahead of the tyre at t = 0 (m)
X0 = 3.0
SHAPES = ("half-sine", "1 − cos", "circular arc", "trapezoid", "rectangle")


def make_bump(shape: str, height: float, length: float, x0: float = X0):
    """A bump of ``shape`` (one of :data:`SHAPES`), ``height`` and ``length`` in metres."""
    if shape == "half-sine":
        return roads.half_sine(height, length, x0)
    if shape == "1 − cos":
        return roads.haversine(height, length, x0)
    if shape == "circular arc":
        return roads.circular_arc(height, length, x0)
    if shape == "trapezoid":
        return roads.trapezoid(height, ramp_length=0.3 * length, plateau_length=0.4 * length,
                               x0=x0)
    if shape == "rectangle":
        return roads.rectangle(height, length, x0)
    raise ValueError(f"unknown bump shape {shape!r}; choose one of {SHAPES}")


def label(shape: str, height: float, length: float, speed_kmh: float) -> str:
    """``"half-sine 0.07 m × 2 m at 20 km/h"``: the setting, from the values themselves."""
    return f"{shape} {height:.3g} m × {length:.3g} m at {speed_kmh:.3g} km/h"


def evaluate(model, shape: str = "half-sine", height: float = 0.07, length: float = 2.0,
             speed_kmh: float = 20.0, dt: float = 1e-3) -> dict:
    """One crossing of the quarter car ``model``: peak |z̈_s| (m/s²), VDV (m/s^1.75), a_w
    (m/s², over :data:`RECORD_S`), its ISO 2631-1 Annex C label, and whether the tyre would
    leave the road (the linear model's limit)."""
    from . import comfort

    bump = make_bump(shape, height, length)
    u = roads.wheel_inputs(model, profile=bump, speed=roads.kmh(speed_kmh), t_end=RECORD_S,
                           dt=dt)
    with warnings.catch_warnings():          # reported in the result instead
        warnings.simplefilter("ignore", WheelLiftWarning)
        res = simulate(model, u, t_end=RECORD_S, dt=dt)
    body = res["z_s_ddot"]
    a_w = comfort.rms(body)
    return {"setting": label(shape, height, length, speed_kmh),
            "peak body acceleration (m/s²)": float(body.abs().max()),
            "VDV (m/s^1.75)": float(comfort.vdv(body)),
            "a_w over 10 s (m/s²)": float(a_w),
            "ISO 2631-1 comfort": comfort.comfort_reaction(a_w),
            "tyre leaves the road": bool(res.attrs.get("wheel_lift"))}


def _html(result: dict) -> str:
    from .display import sig_text

    rows = []
    for key, value in result.items():
        if key == "setting":
            continue
        text = sig_text(value) if isinstance(value, float) else ("yes" if value is True else
                                                                 "no" if value is False
                                                                 else str(value))
        css = "peak" if key.startswith("peak") else key.split(" ")[0].lower()
        rows.append(f"<tr><td>{html.escape(key)}</td>"
                    f'<td class="bumplib-{css}">{html.escape(text)}</td></tr>')
    return (f'<div class="bumplib-explorer"><b>{html.escape(result["setting"])}</b>'
            f"<table>{''.join(rows)}</table></div>")


def bump_explorer(model, shape: str = "half-sine", height: float = 0.07, length: float = 2.0,
                  speed_kmh: float = 20.0):
    """Sliders for shape, height (m), length (m) and speed (km/h) over the quarter car
    ``model``; the table under them follows every change.  Needs ipywidgets (pinned in
    requirements.txt); in a notebook that is not running (or under nbval) the text form shows
    the start setting."""
    import ipywidgets as w

    class BumpExplorer(w.VBox):
        def __repr__(self):          # the text form: what nbval compares, no widget ids
            return f"bump explorer: {self.result['setting']}"

        def update(self, change=None):
            self.result = evaluate(model, shape_w.value, height_w.value, length_w.value,
                                   speed_w.value)
            view.value = _html(self.result)

    style = {"description_width": "9em"}
    shape_w = w.Dropdown(options=SHAPES, value=shape, description="bump shape", style=style)
    height_w = w.FloatSlider(value=height, min=0.01, max=0.15, step=0.01,
                             description="height (m)", style=style, readout_format=".2f")
    length_w = w.FloatSlider(value=length, min=0.3, max=6.0, step=0.1,
                             description="length (m)", style=style, readout_format=".1f")
    speed_w = w.FloatSlider(value=speed_kmh, min=5.0, max=60.0, step=5.0,
                            description="speed (km/h)", style=style, readout_format=".0f")
    view = w.HTML()
    box = BumpExplorer([shape_w, height_w, length_w, speed_w, view])
    box.update()
    for control in (shape_w, height_w, length_w, speed_w):
        control.observe(box.update, names="value")
    return box


__all__ = ["RECORD_S", "SHAPES", "X0", "bump_explorer", "evaluate", "label", "make_bump"]
