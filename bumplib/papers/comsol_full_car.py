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
    """The parameter set as a table: value (SI), unit, calibrated (bool), the assumption id
    (``data/assumptions/comsol_full_car.csv``) and its stated basis."""
    units = system().parameter_units | _ROAD_UNITS
    tab = params.table()
    tab.insert(1, "unit", [units.get(n, "?") for n in tab.index])
    tab.insert(2, "calibrated", [n in FITTED for n in tab.index])
    tab.insert(3, "assumption id", [params.assumption_ids.get(n, "") for n in tab.index])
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


def range_claims(led, prefix, location, what, res, col, lo, hi, tol, status=None, note="",
                 spans=None, **row):
    """A printed range "from lo to hi" of signal ``res[col]`` as two ledger rows (min, max).

    ``spans``: ``{"min": values, "max": values}``, our min and max over the assumptions'
    plausible range (the rows' ``ours_range``); ``row``: further ledger fields
    (``depends_on``, ``used_for``, ``outside_domain``) for both rows.
    """
    unit = "N" if col.startswith("F") else "m/s^2"
    for end, pub_v, ours in (("min", lo, res[col].min()), ("max", hi, res[col].max())):
        extra = dict(row)
        if callable(extra.get("used_for")):
            extra["used_for"] = extra["used_for"](end)
        led.claim(f"{prefix}_{end}", location, f"{what} {end}", unit, pub_v, ours, tol, note,
                  status=status, ours_range=None if spans is None else spans[end], **extra)


# ------------------------------------------------------------------------------------------
# the reconstructed car as assumptions: a seeded Monte Carlo over their plausible ranges

#: assumption ids of data/assumptions/comsol_full_car.csv -> the TOML keys each sets (left =
#: right, assumption "symmetric"; b follows a, the wheelbase being manufacturer data)
CAR = {"M": ("M",), "I_yy": ("I_yy",), "I_xx": ("I_xx",), "m_front": ("m_1", "m_2"),
       "m_rear": ("m_3", "m_4"), "m_5": ("m_5",), "K_front": ("K_s1", "K_s2"),
       "K_rear": ("K_s3", "K_s4"), "C_front": ("C_s1", "C_s2"), "C_rear": ("C_s3", "C_s4"),
       "K_t": ("K_t1", "K_t2", "K_t3", "K_t4"), "a": ("a",), "e": ("e",), "f": ("f",),
       "e_r": ("e_r",)}
WHEELBASE = 2.512   # m, Octavia A4 (manufacturer data): b = WHEELBASE - a


def car_samples(params, n: int = 24, seed: int = 2631) -> pd.DataFrame:
    """Parameter sets of the reconstructed car: the nominal set (row 0) and ``n`` sets drawn
    uniformly (seeded) from the plausible range of every :data:`CAR` assumption
    (``bumplib.assumptions.bounds``).  Columns are TOML keys (``b`` follows ``a``)."""
    from .. import assumptions

    rng = np.random.default_rng(seed)
    rows = [{k: params[k] for keys in CAR.values() for k in keys}]
    for _ in range(n):
        row = {}
        for aid, keys in CAR.items():
            lo, hi = assumptions.bounds(PAPER.id, aid)
            v = rng.uniform(lo, hi)
            row.update({k: v for k in keys})
        rows.append(row)
    out = pd.DataFrame(rows)
    out["b"] = WHEELBASE - out["a"]
    return out


#: the outputs every uncertainty sweep keeps (peaks, extremes, forces, floor points)
SWEEP_OUTPUTS = ("Phi", "theta", "Z", "Phi_dot", "theta_dot", "Z_dot", "Z_u5", "Z_u5_ddot",
                 "F_s2", "F_c2", "F_s5", "F_c5", "floor_RL", "floor_FR", "floor_FR_acc",
                 "floor_RL_acc")


def sweep_car(model, profile, samples: pd.DataFrame, speed: float, t_end: float = 4.0,
              dt: float = 1e-3, reducer=("peak", "max", "min"), outputs=SWEEP_OUTPUTS):
    """One ``bl.sweep`` of the car over ``samples`` (rows of :func:`car_samples`) with
    ``profile`` under the left wheels only: one row per parameter set, ``<output>_<reducer>``
    columns (plus the lift-off columns of ``bl.sweep``)."""
    from ..sweeps import sweep

    cases = samples.assign(speed=speed)
    return sweep(model, cases, outputs=list(outputs), reducer=reducer, t_end=t_end, dt=dt,
                 left=profile, right=roads.flat(), progress=False)


def jerk_reducer(fs: float, cutoff):
    """A ``bl.sweep`` reducer: max |jerk| (m/s³) of each run's signal resampled to ``fs`` Hz
    and low-passed at ``cutoff`` Hz (``"none"``/None: unfiltered), as
    :func:`bumplib.comfort.jerk` computes it."""
    from .. import comfort

    cut = None if cutoff in (None, "none") else float(cutoff)

    def reduce(y, t):
        return np.array([comfort.jerk(comfort.resample(pd.Series(row, index=t), fs),
                                      cutoff=cut).abs().max() for row in y])
    reduce.__name__ = f"jerk_{fs:g}Hz_{cutoff}"
    return reduce


def spans(frame: pd.DataFrame, column: str, scale: float = 1.0) -> np.ndarray:
    """``frame[column] * scale`` as an array (a ledger row's ``ours_range``)."""
    return frame[column].to_numpy(float) * scale


# ------------------------------------------------------------------------------------------
# figures: our runs with the published values of the paper marked

#: the values the paper prints for plotted quantities: column -> [(bump, value or (lo, hi),
#: source, both_signs)]; in the paper's units (deg, mm, rad/s, m/s, m/s², N), see UNIT_SCALE
PUBLISHED_MARKS = {
    "Phi": [("rect", 0.5, "Fig. 17", True), ("sine", 0.4, "Fig. 17", True)],
    "theta": [("rect", 0.13, "Fig. 18", True), ("sine", 0.25, "Fig. 18", True)],
    "Z": [("rect", 8.5, "Fig. 19", True), ("sine", 5.6, "Fig. 19", True)],
    "Phi_dot": [("rect", 0.105, "Fig. 20", True), ("sine", 0.09, "Fig. 20", True)],
    "theta_dot": [("rect", 0.06, "Fig. 21", True), ("sine", 0.05, "Fig. 21", True)],
    "Z_dot": [("rect", 0.06, "Fig. 22", True), ("sine", 0.055, "Fig. 22", True)],
    "Z_u5": [("rect", 22.0, "Fig. 23", True), ("sine", 15.2, "Fig. 23", True)],
    "Z_u5_ddot": [("rect", (-2.0, 2.0), "Fig. 25", False),
                  ("sine", (-1.5, 1.62), "Fig. 25", False)],
    "floor_FR_acc": [("rect", (-1.25, 1.75), "Fig. 25 (FR seat)", False),
                     ("sine", (-1.0, 1.4), "Fig. 25 (FR seat)", False)],
    "F_s2": [("rect", (-600.0, 800.0), "Fig. 27", False),
             ("sine", (-400.0, 750.0), "Fig. 27", False)],
    "F_c2": [("rect", (-1600.0, 1600.0), "Fig. 28", False),
             ("sine", (-1400.0, 1050.0), "Fig. 28", False)],
    "F_s5": [("rect", (-170.0, 230.0), "Sec. II after Fig. 16", False),
             ("rect", (-35.0, 35.0), "Figs 29-30", False)],
    "F_c5": [("rect", 22.0, "Sec. II after Fig. 16", True), ("rect", 220.0, "Figs 29-30", True)],
}
#: continuous bumps (Figs 31-33), same layout
PUBLISHED_MARKS_CONT = {
    "Z": [("rect", 9.6, "Fig. 31", True), ("sine", 18.7, "Fig. 31", True)],
    "Z_u5": [("rect", 19.2, "Fig. 32", True), ("sine", 40.0, "Fig. 32", True)],
    "F_s2": [("rect", (-3000.0, 2000.0), "Fig. 32", False),
             ("sine", (-520.0, 410.0), "Fig. 32", False)],
    "F_c2": [("rect", (-550.0, 900.0), "Fig. 32", False),
             ("sine", (-570.0, 550.0), "Fig. 32", False)],
}
#: our SI columns -> the plotted unit (the paper's)
UNIT_SCALE = {"Phi": 180 / np.pi, "theta": 180 / np.pi, "Z": 1e3, "Z_u5": 1e3, "floor_RL": 1e3}
KIND_COLOR = {"rect": "C0", "sine": "C1"}


def fig_panels(runs: dict, columns, marks=None, ranges=None, **panels):
    """:func:`bumplib.plotting.time_panels` of ``runs`` (``{"rect": DataFrame, "sine": ...}``)
    with every value the paper prints for a plotted column marked ("published, Fig. N", in
    the colour of its bump) and our range over the assumptions (``ranges``: ``{(kind,
    column): (lo, hi)}`` in SI, of the peak magnitude) as a light band.  ``marks`` defaults
    to :data:`PUBLISHED_MARKS`; ``panels`` go to ``time_panels``."""
    from ..plotting import mark_published, time_panels

    marks = PUBLISHED_MARKS if marks is None else marks
    labelled = {LABELS.get(k, k): v for k, v in runs.items()}
    scale = {c: UNIT_SCALE.get(c, 1.0) for c in columns}
    fig, axes = time_panels(labelled, columns, scale=scale, **panels)
    for ax, col in zip(np.ravel(axes), columns):
        for kind, value, source, both in marks.get(col, []):
            ours = (ranges or {}).get((kind, col))
            if ours is not None:
                ours = tuple(scale[col] * v for v in ours)
            mark_published(ax, value, f"{source}, {LABELS[kind]}", both_signs=both,
                           color=KIND_COLOR[kind], ours=ours if both else None)
        ax.legend(loc="upper right")
    return fig, axes


#: the two bumps' names in figures and ledger rows
LABELS = {"rect": "rectangular", "sine": "sinusoidal"}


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


__all__ = ["CALIBRATED", "CAR", "DE_WINKEL", "FITTED", "KIND_COLOR", "LABELS", "PEAKS",
           "PUBLISHED_MARKS", "PUBLISHED_MARKS_CONT", "SWEEP_OUTPUTS", "TARGETS", "UNIT_SCALE",
           "WHEELBASE", "apparent_frequencies", "calibrate", "car_samples", "continuous_bumps",
           "de_winkel_label", "fig_panels", "jerk_reducer", "parameter_table", "peaks",
           "published_peaks", "published_targets", "range_claims", "ranges", "residuals", "run",
           "seat_metrics", "single_bump", "spans", "sweep_car", "with_values"]
