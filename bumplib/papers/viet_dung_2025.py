"""Viet Dung, Macko & Ba Ngoc 2025: the reproduction (notebook 01).

Everything notebook 01 needs beyond the model declaration
(:mod:`bumplib.models.viet_dung_2025`): the staggered bump roads of Sec. 2.2 (Eqs (7)-(12))
and their check against the legible printed rows (``data/published/viet_dung_2025/``), the
linear model with tyres that can only push (lift-off), the six figures per profile of
Sec. 3.2 (Figs 5-22), the qualitative claims' helpers, and the Sec. 4 test drives with a
phone on the rear seat.  Speed loss over a bump (Eqs (13)-(15)) is
:func:`bumplib.roads.speed_loss`; lift-off reports are in :mod:`bumplib.liftoff`.
"""
from __future__ import annotations

import numpy as np
import pandas as pd
import sympy as sm

from .. import published, roads, unilateral
from ..constants import STANDARD_GRAVITY
from ..knots import Knots
from ..models.viet_dung_2025 import PAPER, WHEELS, system
from ..simulation import simulate


def parameter_table(params) -> pd.DataFrame:
    """Tab. 1 for display: value (SI), unit and whether an assumption applies, one row per name."""
    unit = system().parameter_units
    names = [n for n in params if n in unit]
    return pd.DataFrame({"value (SI)": [params[n] for n in names], "unit": [unit[n] for n in names],
                         "assumed / note": ["yes, see below" if n in params.assumptions else ""
                                            for n in names]},
                        index=pd.Index(names, name="Tab. 1"))


# --------------------------------------------------------------------------------------------
# roads, Eqs (7)-(12)

#: the printed tables are exact for 30 km/h (0.24 s = 2 m / V, 0.336 s = (a_1 + a_2) / V);
#: Tab. 1 prints V = 8.33 m/s, i.e. 30 km/h rounded
SPEED = 30 / 3.6

BUMP_LENGTH = 2.0                 # m, Sec. 2.2 "both with a width of 2 m" (0.24 s at V)

HEIGHTS = {"left": 0.10, "right": 0.15}   # m, Sec. 2.2

FIRST_BUMP_TIME = {"left": 1.2, "right": 1.8}   # s, front wheels, Eqs (7), (9)-(12)

BUMP_PERIOD = 1.44                # s between bumps on one side (12 m at 30 km/h)

N_BUMPS = 4

TRAPEZOID_STEP = 0.02             # m, Eq. (7) "0.02 (t = 1.2 s)"

TRAPEZOID_RAMP_TIME = 0.096       # s, Eq. (7) ramp 1.2 < t < 1.296 s

TRAPEZOID_PLATEAU_TIME = 0.048    # s, Eq. (7) plateau 1.296 <= t <= 1.344 s

KINDS = ("trapezoid", "semi-sine", "rectangle")


def bump(kind: str, side: str, x0: float = 0.0, speed: float = SPEED,
         step: float = TRAPEZOID_STEP):
    """One bump of Sec. 2.2 as a road profile starting at x0 (m).

    trapezoid (Eqs (7)-(8)): 0.02 m vertical step, ramp over 0.096 s · V = 0.8 m, plateau
    over 0.048 s · V = 0.4 m, ramp down, 0.02 m step down; on the left the ramp rises at
    (0.1 − 0.02)/0.096 = 5/6 m/s in time (printed "5t/6 − 0.98").  The right side (0.15 m)
    is not legible; with the same step and lengths its ramp rises at 0.13/0.096 = 65/48 m/s,
    which reproduces the one legible right-hand intercept "… − 4.3675" (3.24 < t s).
    semi-sine (Eqs (9)-(10)): h sin(π u / 2 m), i.e. h sin(13.09 (t − t0)) at 30 km/h.
    rectangle (Eqs (11)-(12)): height h over 2 m, steps at both ends.
    ``step`` (m) changes the trapezoid's vertical faces (an exercise: 0 removes them).
    """
    if side not in HEIGHTS:
        raise ValueError(f"side must be 'left' or 'right', got {side!r}")
    h = HEIGHTS[side]
    if kind == "trapezoid":
        return roads.trapezoid(h, TRAPEZOID_RAMP_TIME * speed, TRAPEZOID_PLATEAU_TIME * speed,
                               initial_step=step, x0=x0)
    if kind == "semi-sine":
        return roads.half_sine(h, BUMP_LENGTH, x0=x0)
    if kind == "rectangle":
        return roads.rectangle(h, BUMP_LENGTH, x0=x0)
    raise ValueError(f"unknown bump kind {kind!r}; use one of {KINDS}")


def bump_positions(side: str, speed: float = SPEED) -> list:
    """Road positions (m) of the bump starts on one track, front axle at x = 0 at t = 0."""
    return [speed * (FIRST_BUMP_TIME[side] + k * BUMP_PERIOD) for k in range(N_BUMPS)]


def road_profiles(kind: str, speed: float = SPEED, align: bool = False,
                  step: float = TRAPEZOID_STEP) -> dict:
    """``{"left": Profile, "right": Profile}``: four bumps per track, staggered (Sec. 2.2).

    ``align=True`` puts the right bumps where the left ones are (an exercise)."""
    out = {}
    for side in ("left", "right"):
        pos = bump_positions("left" if align else side, speed)
        prof = roads.Profile([])
        for x0 in pos:
            prof = prof + bump(kind, side, x0, speed, step)
        out[side] = prof
    return out


def road_inputs(model, kind: str, speed: float = SPEED, t_end: float = 10.0,
                dt: float = 1e-3, patch_length: float | None = None,
                align: bool = False, step: float = TRAPEZOID_STEP):
    """Knots of q_1L, q_1R, q_2L, q_2R (m) for one profile kind; rear delay (a_1 + a_2)/V."""
    prof = road_profiles(kind, speed, align, step)
    return roads.wheel_inputs(model, left=prof["left"], right=prof["right"], speed=speed,
                              t_end=t_end, dt=dt, patch_length=patch_length)


def printed_road_rows() -> pd.DataFrame:
    """The legible rows of Eqs (7)-(12) as printed (``data/published/viet_dung_2025/
    road_rows.csv``): equation, kind, input, value (an expression in t), t_lo, lo_closed,
    t_hi, hi_closed, note.  Rows that contradict themselves or cannot be read are not there;
    they are in ``data/errata/viet_dung_2025.csv``."""
    rows = published.read(PAPER.id, "road_rows")
    return rows.assign(note=rows["note"].fillna(""))


def check_road_rows(knots_by_kind: dict, t_end: float = 10.0, n_inner: int = 9) -> pd.DataFrame:
    """Compare knots ``{kind: DataFrame}`` with every legible printed row.

    Inside each interval ``n_inner`` points are compared with the knots' value; at a closed
    end the printed value must equal one of the two one-sided limits (a step sits there).
    Returns the rows with ``max_error`` (m).
    """
    rows = printed_road_rows()
    errs = []
    for _, r in rows.iterrows():
        kn = knots_by_kind[r["kind"]]
        k = Knots(kn.index.to_numpy(float), kn[[r["input"]]].to_numpy(float))
        f = sm.lambdify(sm.Symbol("t"), sm.sympify(r["value"]), "numpy")
        value = lambda tt: np.broadcast_to(f(tt), np.shape(tt)).astype(float)  # noqa: E731
        hi = min(r["t_hi"], t_end)
        err = 0.0
        if hi > r["t_lo"]:
            tt = np.linspace(r["t_lo"], hi, n_inner + 2)[1:-1]
            err = float(np.max(np.abs(k.right(tt)[0][:, 0] - value(tt))))
        for end, closed in ((r["t_lo"], r["lo_closed"]), (r["t_hi"], r["hi_closed"])):
            if closed and np.isfinite(end):
                tt = np.array([end])
                v = value(tt)[0]
                lim = min(abs(k.left(tt)[0][0, 0] - v), abs(k.right(tt)[0][0, 0] - v))
                err = max(err, float(lim))
        errs.append(err)
    return rows.assign(max_error=errs)


# --------------------------------------------------------------------------------------------
# unilateral tyres (lift-off check): bumplib.unilateral on the Sec. 2.2 roads

def simulate_unilateral(model, kind: str | None, speed: float = SPEED, t_end: float = 10.0,
                        dt: float = 1e-3, patch_length: float | None = None,
                        align: bool = False, rtol: float = 1e-6, atol: float = 1e-8,
                        profiles: dict | None = None):
    """:func:`bumplib.unilateral.simulate_unilateral` on the Sec. 2.2 road ``kind``, or on
    ``profiles`` ({"left": Profile, "right": Profile}; ``kind`` is then ignored)."""
    prof = profiles if profiles is not None else road_profiles(kind, speed, align)
    return unilateral.simulate_unilateral(model, prof, speed, t_end=t_end, dt=dt,
                                          patch_length=patch_length, rtol=rtol, atol=atol)


def valid_run(model, kind: str | None = None, t_end: float = 10.0, dt: float = 1e-3,
              profiles: dict | None = None, patch_length: float | None = None):
    """:func:`bumplib.unilateral.valid_run` at 30 km/h on the Sec. 2.2 road ``kind`` (or
    ``profiles``): ``(DataFrame, "linear" | "unilateral tyres")``."""
    prof = profiles if profiles is not None else road_profiles(kind)
    return unilateral.valid_run(model, prof, SPEED, t_end=t_end, dt=dt,
                                patch_length=patch_length)


def max_wheel_acceleration(results) -> float:
    """Largest |Z_i''| (m/s²) of the four wheels over a simulation (divide by g for 'g')."""
    return float(results[[f"Z_{w}_ddot" for w in WHEELS]].abs().max().max())


# --------------------------------------------------------------------------------------------
# figures 5-22

#: (first figure number, profile) for Sec. 3.2; each profile has six figures in this order
FIGURES = {"trapezoid": 5, "semi-sine": 11, "rectangle": 17}

PANELS = [  # (title, [(column, label)], unit)
    ("Vertical displacements Z, Z_a", [("Z", "Z"), ("Z_a", "Z_a")], "m"),
    ("Roll and pitch angular vibrations", [("phi", "φ (roll)"), ("theta", "θ (pitch)")], "rad"),
    ("Vertical acceleration Z''", [("Z_ddot", "Z''")], "m/s²"),
    ("Vertical acceleration Z_a''", [("Z_a_ddot", "Z_a''")], "m/s²"),
    ("Pitch angular acceleration", [("theta_ddot", "θ''")], "rad/s²"),
    ("Roll angular acceleration", [("phi_ddot", "φ''")], "rad/s²"),
]


def plot_figures(results: dict, kind: str, xlim=(0, 10)):
    """The six figures of one profile (Figs 5-10, 11-16 or 17-22) as a 3 x 2 grid.

    ``results`` maps a label ("ideal", "enveloped", "unilateral" …) to a simulation
    DataFrame; the first is drawn solid, the others dashed.
    """
    from ..plotting import subplots

    first = FIGURES[kind]
    fig, axes = subplots(3, 2, figsize=(11, 7.5), sharex=True)
    styles = ["-", "--", ":", "-."]
    for k, (ax, (title, cols, unit)) in enumerate(zip(axes.flat, PANELS)):
        for i, (label, res) in enumerate(results.items()):
            for c, clabel in cols:
                name = clabel if len(results) == 1 else f"{clabel} {label}"
                ax.plot(res.index, res[c], styles[i % 4], lw=0.9, label=name)
        ax.set_title(f"Fig. {first + k}  {title} ({kind})", fontsize=9)
        ax.set_ylabel(unit)
        ax.legend(loc="upper right")
        ax.set_xlim(*xlim)
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.tight_layout()
    return fig, axes


def fig_roads(knots: dict, model, xlim=(0, 8)):
    """Figs 2-4: the four wheels' road inputs per profile, with every legible printed row of
    Eqs (7)-(12) drawn over them (black: "published, Eqs (7)-(12)", sampled over its
    interval).  ``knots``: ``{kind: knots DataFrame}`` from :func:`road_inputs`."""
    import sympy as sm

    from ..plotting import mark_published, subplots

    rows = printed_road_rows()
    fig, axes = subplots(len(knots), 1, figsize=(10, 6.5), sharex=True, squeeze=False)
    for ax, (kind, kn) in zip(axes[:, 0], knots.items()):
        for col in model.inputs:
            ax.plot(kn.index, kn[col], lw=1, label=col)
        for _, r in rows[rows["kind"] == kind].iterrows():
            f = sm.lambdify(sm.Symbol("t"), sm.sympify(r["value"]), "numpy")
            hi = min(r["t_hi"], xlim[1])
            if not hi > r["t_lo"]:
                continue
            tt = np.linspace(r["t_lo"], hi, 7)
            ax.plot(tt, np.broadcast_to(f(tt), tt.shape), "k.", ms=3,
                    label="_nolegend_" if ax.get_legend_handles_labels()[1].count(
                        "published, Eqs (7)-(12)") else "published, Eqs (7)-(12)")
        for side, h in HEIGHTS.items():
            mark_published(ax, h, "Sec. 2.2", label=f"published, Sec. 2.2: {side} {h:g} m",
                           lw=0.6, ls=":")
        ax.set_ylabel("q [m]")
        ax.set_title(f"{kind} (Figs 2-4, Eqs (7)-(12))", fontsize=9)
    axes[0, 0].legend(ncol=4)
    axes[-1, 0].set_xlabel("t [s]")
    axes[-1, 0].set_xlim(*xlim)
    fig.tight_layout()
    return fig, axes


#: the numbers Sec. 4 gives for its recordings: the spike windows (s) and the bound on the
#: vertical acceleration over the trapezoidal bump (m/s²)
SEC4_WINDOWS = {"trapezoid": (9.5, 11.5), "semi-sine": (9.0, 10.0)}
SEC4_AZ_BOUND = 7.0


def fig_sec4(drives: dict, ranges: dict | None = None, xlim=(8.0, 13.0)):
    """Sec. 4 (Figs 30-31, 36-37) as the model sees it: the phone's vertical acceleration
    over each test bump, with what the paper gives marked: the spike windows of Sec. 4.1
    and 4.2 (bands) and "amplitudes exceeding 7 m/s²" (Sec. 4.1, levels ±7 m/s²).
    ``ranges``: ``{kind: (lo, hi)}``, our peak |a_z| over the assumptions' range (drawn as
    a band at ± the range)."""
    from ..plotting import mark_published, subplots

    fig, axes = subplots(len(drives), 1, figsize=(9, 2.6 * len(drives)), sharex=True,
                         squeeze=False)
    for ax, (kind, d) in zip(axes[:, 0], drives.items()):
        ax.plot(d.index, d["az"], lw=0.9, label="model, phone a_z")
        sec = "Sec. 4.1" if kind == "trapezoid" else "Sec. 4.2"
        mark_published(ax, SEC4_WINDOWS[kind], f"{sec}: spike", orientation="v")
        if kind == "trapezoid":
            mark_published(ax, SEC4_AZ_BOUND, "Sec. 4.1: |a_z| > 7 m/s²", both_signs=True,
                           ours=(ranges or {}).get(kind))
        elif ranges and kind in ranges:
            mark_published(ax, None, sec, ours=ranges[kind], both_signs=True)
        ax.set_ylabel("a_z [m/s²]")
        ax.set_title(f"{kind} test bump, 30 km/h ({sec})", fontsize=9)
        ax.legend(loc="upper right")
    axes[-1, 0].set_xlim(*xlim)
    axes[-1, 0].set_xlabel("t [s]")
    fig.tight_layout()
    return fig, axes


def peak_table(results: dict) -> pd.DataFrame:
    """Max and min of every plotted quantity per profile: rows "quantity [unit]", columns
    (kind, stat)."""
    cols = [c for _, cs, _ in PANELS for c, _ in cs]
    units = {c: unit for _, cs, unit in PANELS for c, _ in cs}
    out = {}
    for kind, res in results.items():
        out[(kind, "max")] = res[cols].max()
        out[(kind, "min")] = res[cols].min()
    return pd.DataFrame(out).rename(index=lambda c: f"{c} [{units[c]}]")


# --------------------------------------------------------------------------------------------
# helpers for the qualitative claims of Sec. 3.2

def smear_steps(knots: pd.DataFrame, width: float) -> pd.DataFrame:
    """Replace every step (repeated time) of road knots by a ramp of ``width`` seconds.

    A Simulink ``Derivative`` block fed with a stepped signal outputs Δr / h for one solver
    step h: the damper then sees a pulse of height C Δr / h instead of an impulse, with the
    same area.  A ramp of width h reproduces that (the spring sees a ramp instead of a step,
    a difference of order h).  ``width`` must be smaller than the gaps between knots.
    """
    t = knots.index.to_numpy(float).copy()
    dup = np.flatnonzero(np.diff(t) == 0) + 1
    gaps = np.diff(np.unique(t))
    if width <= 0 or (gaps.size and width > gaps.min() * (1 + 1e-9)):
        raise ValueError(f"width must be in (0, {gaps.min() if gaps.size else np.inf:g}] s "
                         f"(the smallest gap between knots), got {width}")
    t[dup] += width
    out = knots.set_axis(pd.Index(t, name=knots.index.name)).sort_index(kind="stable")
    # a ramp ending on the next knot: keep one row (the values are equal there)
    tt = out.index.to_numpy(float)
    same = np.r_[np.isclose(tt[1:], tt[:-1], rtol=0, atol=1e-12), False]
    out = out[~same]
    return out.set_axis(pd.Index(np.round(out.index.to_numpy(float), 12),
                                 name=knots.index.name))


def burst_count(series: pd.Series, window: float = 0.3, prominence: float = 0.25) -> int:
    """Number of vibration 'ranges': peaks of the running RMS (``window`` s) of a signal
    whose prominence is at least ``prominence`` times the largest RMS value."""
    from scipy.signal import find_peaks

    dt = float(series.index[1] - series.index[0])
    n = max(int(round(window / dt)), 1)
    env = np.sqrt((series**2).rolling(n, center=True, min_periods=1).mean().to_numpy())
    peaks, _ = find_peaks(env, prominence=prominence * env.max())
    return len(peaks)


def spike_window(acc: pd.Series, threshold: float = 0.1, window: float = 0.1) -> tuple:
    """``(start, end)`` (s) of the spike in a record: the first and last time the running
    r.m.s. of ``acc`` over ``window`` s exceeds ``threshold`` times its largest value (how
    Sec. 4.1/4.2 read "the acceleration values spike" off a plot)."""
    dt = float(acc.index[1] - acc.index[0])
    n = max(int(round(window / dt)), 1)
    env = np.sqrt((acc**2).rolling(n, center=True, min_periods=1).mean().to_numpy())
    over = np.flatnonzero(env > threshold * env.max())
    t = acc.index.to_numpy(float)
    return float(t[over[0]]), float(t[over[-1]])


def one_track_runs(model, kind: str, t_end: float = 10.0, dt: float = 1e-3,
                   valid: bool = False) -> dict:
    """Responses to the left bumps only and to the right bumps only (the other track flat):
    ``{"left": DataFrame, "right": DataFrame}``.  Linear by default (they then add up to the
    full response); ``valid=True`` uses :func:`valid_run`, i.e. tyres that can lift off
    where a linear tyre would pull."""
    prof = road_profiles(kind)
    out = {}
    for side in ("left", "right"):
        one = {"left": roads.Profile([]), "right": roads.Profile([]), side: prof[side]}
        if valid:
            out[side] = valid_run(model, kind, t_end, dt, profiles=one)[0]
            continue
        kn = roads.wheel_inputs(model, speed=SPEED, t_end=t_end, dt=dt, **{side: prof[side]})
        out[side] = simulate(model, kn, t_end=t_end, dt=dt, check_tyres=False)
    return out


# --------------------------------------------------------------------------------------------
# Sec. 4: single bumps and the phone on the rear seat

#: Sec. 4 test bumps (both wheel tracks), crossed at 30 km/h.  The paper gives width and
#: height only; the trapezoid's 0.05 m ramps / 0.10 m plateau split is an assumption.
TEST_BUMPS = {"trapezoid": {"height": 0.15, "length": 0.20, "ramp": 0.05, "plateau": 0.10},
              "semi-sine": {"height": 0.10, "length": 0.30}}

#: phone position on the rear seat relative to G (m): x forward, y LEFT, h up.  Assumed: the
#: paper says only "at the rear seat position"; 0.85 m behind the driver's seat (r_x = 0.65 m
#: ahead of G), on the right-hand cushion, 0.25 m above G; the phone is taken as fixed to
#: the body (no cushion dynamics).
PHONE = {"x": -0.20, "y": -0.35, "h": 0.25}


def test_bump(kind: str, x0: float = 0.0, **dims):
    """One Sec. 4 bump as a profile starting at x0 (m); same on both tracks.  ``dims``
    override entries of :data:`TEST_BUMPS` (e.g. ``ramp=0.03``: the trapezoid's plateau
    is then the rest of its 0.20 m width; ``height=``, ``length=`` for another bump)."""
    b = TEST_BUMPS.get(kind)
    if b is None:
        raise ValueError(f"Sec. 4 tested {sorted(TEST_BUMPS)}, not {kind!r}")
    unknown = sorted(set(dims) - set(b))
    if unknown:
        raise ValueError(f"{kind} has dimensions {sorted(b)}, not {unknown}")
    b = {**b, **dims}
    if kind == "trapezoid" and "ramp" in dims and "plateau" not in dims:
        b["plateau"] = b["length"] - 2 * b["ramp"]
        if b["plateau"] < 0:
            raise ValueError(f"ramps of {b['ramp']} m do not fit a {b['length']} m wide bump")
    if kind == "trapezoid":
        return roads.trapezoid(b["height"], b["ramp"], b["plateau"], x0=x0)
    return roads.half_sine(b["height"], b["length"], x0=x0)


def body_point_acceleration(results: pd.DataFrame, x: float, y: float, h: float,
                            g: float = STANDARD_GRAVITY) -> pd.DataFrame:
    """What an accelerometer fixed to the body at (x fwd, y left, h up from G) reads, in the
    vehicle frame (ISO 8855, x forward, y left, z up), with the static 1 g removed.

    Small angles, θ nose down and φ right side up (Eq. (4))::

        a_x = h θ'' − g θ        (pitch moves the point forward; the tilted x axis sees g θ)
        a_y = h φ'' − g φ        (roll moves it to the left; the tilted y axis sees g φ)
        a_z = Z'' − x θ'' − y φ''

    Returns a DataFrame ``ax, ay, az`` (m/s²) on the index of ``results``.
    """
    th, ph = results["theta"], results["phi"]
    thdd, phdd = results["theta_ddot"], results["phi_ddot"]
    return pd.DataFrame({"ax": h * thdd - g * th, "ay": h * phdd - g * ph,
                         "az": results["Z_ddot"] - x * thdd - y * phdd})


def test_drive(model, kind: str, t_bump: float = 10.0, t_end: float = 20.0,
               dt: float = 1e-3, patch_length: float | None = 0.2,
               phone: dict | None = None, unilateral: bool = False,
               bump: dict | None = None) -> pd.DataFrame:
    """Sec. 4 run: 30 km/h over one test bump on both tracks, front axle at the bump at
    ``t_bump``; the simulation plus the phone's ``ax, ay, az`` (vehicle frame, no gravity).
    ``unilateral=True`` uses :func:`simulate_unilateral` (tyres cannot pull); ``bump``
    overrides dimensions of the test bump (:func:`test_bump`)."""
    prof = test_bump(kind, x0=SPEED * t_bump, **(bump or {}))
    kn = roads.wheel_inputs(model, left=prof, right=prof, speed=SPEED, t_end=t_end, dt=dt,
                            patch_length=patch_length)
    if unilateral:
        res = simulate_unilateral(model, kind, t_end=t_end, dt=dt, patch_length=patch_length,
                                  profiles={"left": prof, "right": prof})
    else:
        res = simulate(model, kn, t_end=t_end, dt=dt, check_tyres=False)
    ph = dict(PHONE, **(phone or {}))
    return res.join(body_point_acceleration(res, ph["x"], ph["y"], ph["h"]))


__all__ = ["BUMP_LENGTH", "BUMP_PERIOD", "FIGURES", "FIRST_BUMP_TIME", "HEIGHTS", "KINDS",
           "N_BUMPS", "PANELS", "PHONE", "SEC4_AZ_BOUND", "SEC4_WINDOWS", "SPEED", "TEST_BUMPS",
           "TRAPEZOID_PLATEAU_TIME", "TRAPEZOID_RAMP_TIME", "TRAPEZOID_STEP",
           "body_point_acceleration", "bump", "bump_positions", "burst_count", "check_road_rows",
           "fig_roads", "fig_sec4", "max_wheel_acceleration", "one_track_runs", "parameter_table",
           "peak_table", "plot_figures", "printed_road_rows", "road_inputs", "road_profiles",
           "simulate_unilateral", "smear_steps", "spike_window", "test_bump", "test_drive",
           "valid_run"]
