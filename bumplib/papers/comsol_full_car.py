"""COMSOL full-car ride-comfort paper (seed 001): the reproduction (notebook 02).

Beyond the declaration (:mod:`bumplib.models.comsol_full_car`): the single and continuous
bumps of Sec. I-E (dimensions in the TOML, calibrated: Figs 5-8 are missing), the runs, the
peaks of Sec. II-A and their calibration against the published peaks
(``data/published/comsol_full_car/single_bump_peaks.csv``), and the notebook's table helpers
(de Winkel's comfort points, ISO 2631-1 seat metrics).
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from .. import published, roads
from ..models.comsol_full_car import PAPER, build, system
from ..simulation import WheelLiftWarning, simulate

# ------------------------------------------------------------------------------------------
# roads of the paper (Sec. I-E; Figs 5-8 missing, dimensions in the TOML, calibrated)

def single_bump(kind: str, params, x0: float = 5.0):
    """The single rectangular (``"rect"``) or sinusoidal (``"sine"``, half-sine) bump.

    Height ``h_<kind>`` and length ``L_<kind>`` (m) come from the parameter set; the bump
    starts ``x0`` m ahead of the front axle at t = 0.  Only the left wheels meet it (Sec. I-E).
    """
    h, L = _bump_dims(kind, params)
    return (roads.rectangle if kind == "rect" else roads.half_sine)(h, L, x0=x0)


def continuous_bumps(kind: str, params, x0: float = 5.0):
    """``n_cont`` copies of the single bump, one every ``period_ratio_cont × L`` m (Sec. II-B).

    Figs 7-8 are missing, so the pitch and the number of bumps are assumptions of the TOML.
    """
    h, L = _bump_dims(kind, params)
    period, n = params["period_ratio_cont"] * L, int(params["n_cont"])
    if period < L:
        raise ValueError(f"period_ratio_cont = {params['period_ratio_cont']} < 1: bumps would "
                         "overlap; give a pitch of at least one bump length")
    shape = single_bump(kind, params, 0.0).components[0].shape
    return roads.sequence(shape, [x0 + k * period for k in range(n)])


def _bump_dims(kind, params):
    if kind not in ("rect", "sine"):
        raise ValueError(f"bump kind must be 'rect' or 'sine', got {kind!r}")
    return float(params[f"h_{kind}"]), float(params[f"L_{kind}"])


def run(model, profile, speed: float, t_end: float = 4.0, dt: float = 1e-3):
    """Simulate the car driving at ``speed`` (m/s) with ``profile`` under the left wheels only."""
    knots = roads.wheel_inputs(model, left=profile, right=roads.flat(), speed=speed,
                               t_end=t_end, dt=dt)
    return simulate(model, knots, t_end=t_end, dt=dt)


#: the reported quantities of Sec. II-A as (column of a result, reduction); used by the
#: calibration and by the ledger
PEAKS = {
    "roll": ("Phi", "absmax"), "pitch": ("theta", "absmax"), "heave": ("Z", "absmax"),
    "roll_rate": ("Phi_dot", "absmax"), "pitch_rate": ("theta_dot", "absmax"),
    "heave_vel": ("Z_dot", "absmax"), "seat_disp": ("Z_u5", "absmax"),
    "seat_acc": ("Z_u5_ddot", "absmax"),
}


def peaks(res: pd.DataFrame) -> pd.Series:
    """Peak |value| of every quantity in :data:`PEAKS` (SI: rad, m, rad/s, m/s, m/s²)."""
    return pd.Series({k: float(np.abs(res[col]).max()) for k, (col, _) in PEAKS.items()})


def ranges(res: pd.DataFrame, columns) -> pd.DataFrame:
    """min and max of each column (for the paper's "varies from −x to +y" statements)."""
    return pd.DataFrame({"min": res[list(columns)].min(), "max": res[list(columns)].max()})


# ------------------------------------------------------------------------------------------
# calibration of the unknowns (bump dimensions, seat) against the reported single-bump peaks

def published_targets() -> dict:
    """The published single-bump peaks ``{(bump, quantity): value}`` in SI (degrees of the
    print converted to rad), from ``data/published/comsol_full_car/single_bump_peaks.csv``."""
    tab = published.read(PAPER.id, "single_bump_peaks")
    return {(r.bump, r.quantity): np.deg2rad(r.value) if r.unit == "deg" else r.value
            for r in tab.itertuples()}


#: published single-bump peaks used as calibration targets (Sec. II-A and before Table 3), SI
TARGETS = published_targets()
#: the calibrated unknowns: name -> (low, high, TOML keys set to the value); plausible ranges
#: in SI.  ``C_front``/``C_rear`` tie the two dampers of an axle (left = right).
CALIBRATED = {"h_rect": (0.01, 0.15, ("h_rect",)), "L_rect": (0.2, 4.0, ("L_rect",)),
              "h_sine": (0.01, 0.15, ("h_sine",)), "L_sine": (0.2, 4.0, ("L_sine",)),
              "K_s5": (5e3, 2e5, ("K_s5",)), "C_s5": (200.0, 2000.0, ("C_s5",)),
              "C_front": (600.0, 3000.0, ("C_s1", "C_s2")),
              "C_rear": (500.0, 2500.0, ("C_s3", "C_s4"))}


#: the unknowns of the stored calibration (data/params/comsol_full_car.toml)
FITTED = ("h_rect", "L_rect", "h_sine", "L_sine", "K_s5", "C_s5")


def with_values(params, values):
    """``params`` with calibrated ``values`` (names of :data:`CALIBRATED`) written in."""
    changes = {}
    for name, v in values.items():
        if name not in CALIBRATED:
            raise KeyError(f"{name!r} is not a calibrated unknown; choose from {list(CALIBRATED)}")
        changes.update({k: float(v) for k in CALIBRATED[name][2]})
    return params.replace(**changes)


def residuals(params, speed, t_end=3.0, dt=2e-3, targets=None):
    """Relative residuals ``ours/published − 1`` of the single-bump peaks (Series)."""
    import warnings

    targets = TARGETS if targets is None else targets
    model = build(params)
    out = {}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WheelLiftWarning)
        for kind in ("rect", "sine"):
            pk = peaks(run(model, single_bump(kind, params), speed, t_end, dt))
            for (k, q), v in targets.items():
                if k == kind:
                    out[f"{k}:{q}"] = pk[q] / v - 1.0
    return pd.Series(out)


def calibrate(params, speed, names=FITTED, t_end=3.0, dt=2e-3, max_nfev=25):
    """Least squares (log-parameters within the :data:`CALIBRATED` ranges) of the relative
    peak residuals.  Returns ``(values dict, residual Series, scipy result)``.  Cost: about
    ``max_nfev × (len(names) + 1) × 2`` simulations of ``t_end/dt`` steps (~10 ms each).
    """
    from scipy.optimize import least_squares

    lo = np.log([CALIBRATED[n][0] for n in names])
    hi = np.log([CALIBRATED[n][1] for n in names])
    x0 = np.clip(np.log([params[CALIBRATED[n][2][0]] for n in names]), lo + 1e-9, hi - 1e-9)

    def fun(x):
        return residuals(with_values(params, dict(zip(names, np.exp(x)))), speed, t_end,
                         dt).to_numpy()

    sol = least_squares(fun, x0, bounds=(lo, hi), max_nfev=max_nfev, diff_step=1e-3)
    values = dict(zip(names, np.exp(sol.x)))
    return values, residuals(with_values(params, values), speed, t_end, dt), sol


# ------------------------------------------------------------------------------------------
# helpers of the notebook's tables

_ROAD_UNITS = {"h_rect": "m", "L_rect": "m", "h_sine": "m", "L_sine": "m",
               "period_ratio_cont": "-", "n_cont": "-"}


def parameter_table(params) -> pd.DataFrame:
    """The parameter set as a table: value (SI), unit, calibrated (bool) and the stated basis."""
    units = system().parameter_units | _ROAD_UNITS
    tab = params.table()
    tab.insert(1, "unit", [units.get(n, "?") for n in tab.index])
    tab.insert(2, "calibrated", [n in FITTED for n in tab.index])
    return tab.rename(columns={"assumption": "basis"})


def apparent_frequencies(pk) -> pd.Series:
    """"Apparent frequencies" (Hz) of a set of peaks (a Series keyed like :data:`PEAKS`, SI).

    peak rate / peak value / 2π for heave, pitch and roll, and sqrt(peak acc / peak disp) / 2π
    for the seat.  For a response dominated by one harmonic these equal its frequency; in a
    bump transient they are only a time scale (peaks of value and rate need not coincide).
    """
    two_pi = 2 * np.pi
    return pd.Series({"heave: Z_dot/Z": pk["heave_vel"] / pk["heave"] / two_pi,
                      "pitch: theta_dot/theta": pk["pitch_rate"] / pk["pitch"] / two_pi,
                      "roll: Phi_dot/Phi": pk["roll_rate"] / pk["roll"] / two_pi,
                      "seat: sqrt(acc/disp)": np.sqrt(pk["seat_acc"] / pk["seat_disp"]) / two_pi})


def published_peaks(kind: str) -> pd.Series:
    """The published single-bump peaks of :data:`TARGETS` for ``kind`` (SI), as a Series."""
    return pd.Series({q: v for (k, q), v in TARGETS.items() if k == kind})


#: de Winkel et al.'s points on the acceleration scale as the paper quotes them (Sec. II-B,
#: ref. [14]), m/s²: up to 0.28 "excellent", 1.23 the average "so-so", above 2.12 "terrible"
DE_WINKEL = {"excellent": 0.28, "so-so": 1.23, "terrible": 2.12}


def de_winkel_label(a_peak: float) -> str:
    """The paper's reading of de Winkel's thresholds applied to a *peak* acceleration (m/s²)."""
    if a_peak > DE_WINKEL["terrible"]:
        return "terrible"
    if a_peak > DE_WINKEL["so-so"]:
        return "worse than so-so"
    return "better than so-so" if a_peak > DE_WINKEL["excellent"] else "excellent"


def range_claims(led, prefix, location, what, res, col, lo, hi, tol, status=None, note=""):
    """A printed range "from lo to hi" of signal ``res[col]`` as two ledger rows (min, max)."""
    unit = "N" if col.startswith("F") else "m/s^2"
    for end, pub_v, ours in (("min", lo, res[col].min()), ("max", hi, res[col].max())):
        led.claim(f"{prefix}_{end}", location, f"{what} {end}", unit, pub_v, ours, tol, note,
                  status=status)


def seat_metrics(acc, fs: float = 100.0, jerk_cutoff: float = 10.0) -> dict:
    """Peak, ISO 2631-1 (W_k) a_w, MTVV, VDV and low-passed max jerk of a seat acceleration.

    ``acc``: unweighted vertical acceleration (m/s², Series indexed by t in s) sampled at
    ``fs`` Hz.  ``min_fs=fs`` tells :mod:`bumplib.comfort` that the W_k band above fs/2 is
    missing on purpose (a 100 Hz phone record and the model resampled alike); the jerk is
    taken after a ``jerk_cutoff`` Hz low pass (:func:`bumplib.comfort.jerk`).
    """
    from .. import comfort

    kw = {"weighting": "Wk", "min_fs": fs}
    return {"peak |a| [m/s²]": float(acc.abs().max()), "a_w (Wk) [m/s²]": comfort.rms(acc, **kw),
            "MTVV [m/s²]": comfort.mtvv(acc, **kw), "VDV [m/s^1.75]": comfort.vdv(acc, **kw),
            f"max |jerk|, {jerk_cutoff:g} Hz low pass [m/s³]":
                float(comfort.jerk(acc, cutoff=jerk_cutoff).abs().max())}


__all__ = ["CALIBRATED", "DE_WINKEL", "FITTED", "PEAKS", "TARGETS", "apparent_frequencies",
           "calibrate", "continuous_bumps", "de_winkel_label", "parameter_table", "peaks",
           "published_peaks", "published_targets", "range_claims", "ranges", "residuals", "run",
           "seat_metrics", "single_bump", "with_values"]
