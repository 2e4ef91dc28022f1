"""Road knots: a piecewise-linear road with steps, and the time grid it is simulated on.

A road input is a DataFrame of knots indexed by time (s), one column per model input (m):
linear between knots, a repeated time is a step (first row: the value before, second: after),
held constant before the first and after the last knot (:func:`bumplib.roads.wheel_inputs`
builds it).  :class:`Knots` holds it as arrays and gives one-sided values and slopes at any
time; :meth:`Knots.of` checks a DataFrame against a model and puts knots that lie a rounding
error off the time grid exactly on it (:func:`snap_to_grid`).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd


def step_count(t_end: float, dt: float) -> int:
    """N with ``t_end = N dt``: the number of time steps (checked: positive, finite, whole)."""
    if not (dt > 0 and math.isfinite(dt)):
        raise ValueError(f"dt must be a positive time step in s, got {dt!r}")
    if not (t_end > 0 and math.isfinite(t_end)):
        raise ValueError(f"t_end must be a positive duration in s, got {t_end!r}")
    n = int(round(t_end / dt))
    if abs(n * dt - t_end) > 1e-9 * max(1.0, t_end):
        raise ValueError(f"t_end = {t_end} s is not a whole number of steps dt = {dt} s")
    return n


def snap_to_grid(t, dt):
    """Knot times within min(1e-9 s, 1e-6 dt) of a grid time k dt are put exactly on it.

    (``wheel_inputs`` does the same.)  Without it a step at 0.0031 s with dt = 1e-4 s
    (grid time 31 * 1e-4 = 0.0031000000000000003 s) would fall a rounding error before
    the grid time and be smeared over the previous step instead of acting as an impulse.
    """
    k = np.rint(t / dt)
    on = np.abs(t - k * dt) <= min(1e-9, 1e-6 * dt)
    if not on.any():
        return t
    t = t.copy()
    t[on] = k[on] * dt
    return t


def _checked_frame(model, road) -> pd.DataFrame:
    """The knots DataFrame with the model's input columns, in order; clear errors."""
    if isinstance(road, pd.Series):
        road = road.to_frame(road.name if road.name in model.inputs else model.inputs[0])
    if not isinstance(road, pd.DataFrame):
        raise TypeError("road input must be a DataFrame of knots indexed by time (s) with "
                        f"one column per model input {model.inputs}; got {type(road).__name__}")
    missing = [c for c in model.inputs if c not in road.columns]
    unknown = [c for c in road.columns if c not in model.inputs]
    if missing or unknown:
        raise ValueError(f"road input columns do not match the model inputs {model.inputs}: "
                         f"missing {missing}, unknown {unknown}")
    t = np.asarray(road.index, float)
    if t.size == 0:
        raise ValueError("road input has no rows")
    if np.any(~np.isfinite(t)) or np.any(~np.isfinite(road.to_numpy(float))):
        raise ValueError("road input contains NaN or inf")
    if np.any(np.diff(t) < 0):
        raise ValueError("road input times must be non-decreasing (a repeated time is a step)")
    same = t[1:] == t[:-1]
    if np.any(same[1:] & same[:-1]):
        raise ValueError("a time appears more than twice in the road input; a step is "
                         "written as exactly two rows (value before, value after)")
    if list(road.columns) == list(model.inputs):
        return road
    return road[model.inputs]


class Knots:
    """Piecewise-linear road with steps: one-sided values and slopes at any time."""

    def __init__(self, times, values):
        self.t = np.asarray(times, float)
        self.v = np.asarray(values, float).reshape(self.t.size, -1)

    @classmethod
    def of(cls, model, road, dt: float) -> "Knots":
        """The knots DataFrame ``road`` for ``model`` (columns = its inputs, checked), with
        the times a rounding error off the dt grid put on it (:func:`snap_to_grid`)."""
        frame = _checked_frame(model, road)
        return cls(snap_to_grid(frame.index.to_numpy(float), dt), frame.to_numpy(float))

    def _interp(self, tq, i0):
        # i0: index of the knot starting the segment holding tq
        t, v = self.t, self.v
        i0 = np.clip(i0, 0, t.size - 1)
        i1 = np.clip(i0 + 1, 0, t.size - 1)
        span = t[i1] - t[i0]
        with np.errstate(invalid="ignore", divide="ignore"):
            w = np.where(span > 0, (tq - t[i0]) / np.where(span > 0, span, 1.0), 0.0)
        w = np.clip(w, 0.0, 1.0)[:, None]
        val = v[i0] * (1 - w) + v[i1] * w
        safe_span = np.where(span > 0, span, 1.0)[:, None]
        slope = np.where((span > 0)[:, None], (v[i1] - v[i0]) / safe_span, 0.0)
        before = tq < t[0]
        after = tq > t[-1]
        val[before] = v[0]
        val[after] = v[-1]
        slope[before | after] = 0.0
        return val, slope

    def right(self, tq):
        """Value and slope just after tq."""
        tq = np.asarray(tq, float)
        i0 = np.searchsorted(self.t, tq, side="right") - 1
        val, slope = self._interp(tq, i0)
        at_end = tq >= self.t[-1]
        slope[at_end] = 0.0
        return val, slope

    def left(self, tq):
        """Value and slope just before tq."""
        tq = np.asarray(tq, float)
        i0 = np.searchsorted(self.t, tq, side="left") - 1
        val, slope = self._interp(tq, i0)
        val[tq <= self.t[0]] = self.v[0]
        slope[tq <= self.t[0]] = 0.0      # nothing before the first knot: flat
        return val, slope

    def on_grid(self, tk):
        """Road and road rate reported at output times tk (the first and last are the ends).

        The value is the one just after tk.  The rate is the mean of the two one-sided
        slopes (second-order for a sampled smooth road; at a kink the mean of both limits),
        except at a step, where everything is reported just after it; the end points use
        their only side.  Outputs that contain ṙ (q̈, damper and tyre forces) use this.
        """
        r, rdot_right = self.right(tk)
        r_left, rdot_left = self.left(tk)
        rdot = 0.5 * (rdot_left + rdot_right)
        at_step = np.any(r_left != r, axis=1)
        rdot[at_step] = rdot_right[at_step]
        rdot[0], rdot[-1] = rdot_right[0], rdot_left[-1]
        return r, rdot


__all__ = ["Knots", "snap_to_grid", "step_count"]
