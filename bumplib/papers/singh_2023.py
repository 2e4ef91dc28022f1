"""Singh & Singh 2023: the reproduction (notebook 05): runs, metrics, hypotheses, figures.

Beyond the declaration (:mod:`bumplib.models.singh_2023`): the published Tables 2-7 and the
values quoted in Sec. 5 (``data/published/singh_2023/``), the bump crossings of Figs 3-8
(one :func:`bumplib.sweeps.sweep` per height), the response metrics (peak, settling times
in Singh's bands, successive extrema), the road-input hypotheses (the model is linear, so
peak/height depends only on shape, length and speed), the figures and small notebook
helpers.  The rules that flag the paper's contradictions, the ledger rows and the errata
grouping are in :mod:`bumplib.papers.singh_2023_claims`.
"""
from __future__ import annotations

import math
import warnings

import numpy as np
import pandas as pd
import sympy as sm

from .. import published
from .. import roads as _roads
from ..liftoff import lift_events
from ..models.singh_2023 import COORDINATES, INPUTS, PAPER, WHEELS
from ..simulation import WheelLiftWarning, simulate

#: bump heights (m) and speeds (km/h) of Figs 3-8 / Tables 2-7
HEIGHTS = (0.025, 0.050, 0.075, 0.100, 0.125, 0.150)
SPEEDS_KMH = (25, 50, 75, 100, 125)
#: Indian Roads Congress IRC:99-1988 speed breaker: circular hump, 3.7 m chord (0.10 m high)
IRC99_CHORD = 3.7
#: time (s) the car runs on flat road before the front wheels reach the bump
LEAD_TIME = 0.25


# --------------------------------------------------------------------------------------------
# published results (Tables 2-7 and Sec. 5, transcribed from the OCR text)

def published_tables() -> pd.DataFrame:
    """Tables 2-7 as printed: one row per amplitude/time pair (m, s); ``row`` 0 is a case's
    maximum amplitude and its "Time", rows 1.. the further pairs Tables 5-6 list."""
    return published.read(PAPER.id, "tables_2_7")


def published_text() -> pd.DataFrame:
    """The first-row values as quoted in the text of Sec. 5.1-5.6 (m, s)."""
    return published.read(PAPER.id, "text_first_rows")


def published_text_dieout() -> pd.DataFrame:
    """The second die-out times of Sec. 5.4-5.5 (s), one row per case."""
    return published.read(PAPER.id, "text_second_dieout")


def published_main() -> pd.DataFrame:
    """The 30 first rows (maximum amplitude and its time), indexed by (height, speed_kmh)."""
    df = published_tables()
    return df[df["row"] == 0].set_index(["height", "speed_kmh"])[["table", "amplitude",
                                                                 "time"]]


# --------------------------------------------------------------------------------------------
# road inputs and runs

#: road-input shapes of the hypotheses (see :func:`bump`)
SHAPES = ("arc", "haversine", "step", "ramp")


def bump(shape: str, height: float, length: float | None = None) -> _roads.Profile:
    """A road profile starting at x = 0 (m).

    ``arc``: circular hump of chord ``length`` (default IRC:99 3.7 m); ``haversine``: full
    1 − cos bump of ``length``; ``step``: kerb-like step up that stays up; ``ramp``: linear
    ramp over ``length`` that stays up.
    """
    if shape == "arc":
        return _roads.circular_arc(height, IRC99_CHORD if length is None else length)
    if shape == "haversine":
        return _roads.haversine(height, _need_length(shape, length))
    if shape == "step":
        return _roads.step(height)
    if shape == "ramp":
        return _roads.ramp(height, _need_length(shape, length))
    raise ValueError(f"unknown bump shape {shape!r}; use one of {SHAPES}")


def _need_length(shape, length):
    if length is None:
        raise ValueError(f"shape {shape!r} needs a length in metres (length=...)")
    return length


def final_height(shape: str, height: float) -> float:
    """Road height after the bump (m): 0 for humps, ``height`` for a step or ramp up."""
    return height if shape in ("step", "ramp") else 0.0


def event_length(shape: str, length: float | None) -> float:
    """Length of road (m) over which the profile changes."""
    if shape == "arc":
        return IRC99_CHORD if length is None else length
    return 0.0 if shape == "step" else float(length)


def run_case(model, height: float, speed_kmh: float, shape: str = "arc",
             length: float | None = None, dt: float = 1e-3, settle: float = 6.0,
             outputs=("z", "z_dot", "z_ddot", "theta", "phi"), both_tracks: bool = True):
    """Simulate one bump crossing; returns a DataFrame indexed by t (s).

    The front wheels reach the start of the bump at ``LEAD_TIME`` s; the column ``t_bump``
    is the time since then.  ``both_tracks`` puts the bump under both wheel tracks (a bump
    across the road); otherwise only the left track meets it.  The simulation runs until
    ``settle`` s after the rear wheels leave the changing part of the road.
    """
    V = _roads.kmh(speed_kmh)
    prof = bump(shape, height, length)
    wb = model.input_positions["r_rl"][0]
    t_end = LEAD_TIME + (event_length(shape, length) + wb) / V + settle
    t_end = math.ceil(t_end / dt) * dt
    knots = _roads.wheel_inputs(model, left=prof, right=prof if both_tracks else None,
                                speed=V, t_end=t_end, dt=dt, lead_time=LEAD_TIME)
    # wheel lift-off (tensile tyre force) is recorded, not printed: simulate keeps the events
    # in attrs["wheel_lift"] (see bumplib.liftoff) and the notebook lists them
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", WheelLiftWarning)
        res = simulate(model, knots, t_end=t_end, dt=dt, outputs=list(outputs))
    events = res.attrs["wheel_lift"]
    res["t_bump"] = res.index - LEAD_TIME
    res.attrs["wheel_lift"] = events
    return res


def _sweep_one_height(model, height, speeds_kmh, shape, length, dt, settle, outputs,
                      reducer, both_tracks=True):
    """One :func:`bumplib.sweeps.sweep` over the speeds for one bump; common t_end (s).

    Without the sweep's own wheel-lift check: :func:`run_cases` reports lift-off per case
    (:func:`bumplib.liftoff.lift_events`), and :func:`peak_ratios` runs at a reference height
    only."""
    from ..sweeps import sweep

    prof = bump(shape, height, length)
    wb = model.input_positions["r_rl"][0]
    v_min = _roads.kmh(min(speeds_kmh))
    t_end = math.ceil((LEAD_TIME + (event_length(shape, length) + wb) / v_min + settle) / dt) * dt
    return sweep(model, {"speed": [_roads.kmh(v) for v in speeds_kmh]}, outputs=list(outputs),
                 reducer=reducer, t_end=t_end, dt=dt, left=prof,
                 right=prof if both_tracks else None, lead_time=LEAD_TIME, workers=1,
                 progress=False, check_tyres=False)


def run_cases(model, heights=HEIGHTS, speeds_kmh=SPEEDS_KMH, shape="arc", length=None,
              dt=1e-3, settle=6.0, outputs=("z", "z_dot", "z_ddot"),
              engine: str = "sweep") -> pd.DataFrame:
    """All height × speed cases; tidy DataFrame of time series.

    ``engine="sweep"``: one :func:`bumplib.sweeps.sweep` per height over all speeds (same
    exact recursion, batched; every speed runs to the t_end of the slowest one);
    ``engine="loop"``: a plain loop over :func:`run_case` (:func:`bumplib.simulate`).
    Columns: height (m), speed_kmh, t (s), t_bump (s), and the ``outputs``;
    ``attrs["wheel_lift"]`` maps (height, speed) to the lift-off events of that case
    (:func:`bumplib.liftoff.lift_events`, one per wheel that lifts off).
    """
    if engine not in ("sweep", "loop"):
        raise ValueError(f"engine must be 'sweep' or 'loop', got {engine!r}")
    frames = []
    lift = {}
    tyres = [f"tyre_force_{w}" for w in WHEELS]
    for h in heights:
        if engine == "sweep":
            cols = list(dict.fromkeys([*outputs, *tyres]))
            ts = _sweep_one_height(model, h, speeds_kmh, shape, length, dt, settle, cols,
                                   reducer=None)
            ts.insert(0, "speed_kmh", np.round(ts.pop("speed") * 3.6, 9))
            for v in speeds_kmh:
                g = ts[np.isclose(ts["speed_kmh"], v)]
                events = lift_events(g.set_index("t")[tyres], model)
                if events:
                    lift[(h, v)] = events
                g = g.drop(columns=[c for c in tyres if c not in outputs])
                g = g.assign(speed_kmh=v)
                g.insert(0, "height", h)
                frames.append(g)
        else:
            for v in speeds_kmh:
                res = run_case(model, h, v, shape, length, dt, settle, outputs)
                if res.attrs["wheel_lift"]:
                    lift[(h, v)] = res.attrs["wheel_lift"]
                res = res.reset_index()
                res.attrs = {}
                res.insert(0, "speed_kmh", v)
                res.insert(0, "height", h)
                frames.append(res)
    out = pd.concat(frames, ignore_index=True)
    out["t_bump"] = out["t"] - LEAD_TIME
    cols = ["height", "speed_kmh", "t", "t_bump", *outputs]
    out = out[cols]
    out.attrs["wheel_lift"] = lift
    return out


# --------------------------------------------------------------------------------------------
# response metrics: maximum, settling time, successive extrema

def settling_time(t, z, band: float = 0.02, relative: bool = True, final: float = 0.0,
                 t0: float = 0.0) -> float:
    """Time after ``t0`` (s) of the last instant |z − final| exceeds the band.

    ``band`` is a fraction of the largest |z − final| (``relative=True``, a settling time
    with a ±2 % band by default) or an absolute displacement in m (``relative=False``).
    Returns NaN if z is still outside the band at the end of the record (not settled).
    """
    t = np.asarray(t, float)
    e = np.abs(np.asarray(z, float) - final)
    tol = band * e.max() if relative else band
    out = np.flatnonzero(e > tol)
    if out.size == 0:
        return 0.0
    if out[-1] == e.size - 1:
        return float("nan")
    return float(t[out[-1] + 1] - t0)


def lobes(t, z, after: float) -> pd.DataFrame:
    """Half-wave extrema after time ``after``: z is split at its zero crossings and the
    largest |z| of each lobe is kept (one row per lobe: t, z).  Small wiggles that do not
    cross zero (wheel hop seen at the body) do not start a new lobe.
    """
    t = np.asarray(t, float)
    z = np.asarray(z, float)
    keep = t > after
    t, z = t[keep], z[keep]
    if z.size == 0:
        return pd.DataFrame({"t": [], "z": []})
    sign = np.sign(z)
    for i in range(1, sign.size):  # exact zeros belong to the lobe before them
        if sign[i] == 0:
            sign[i] = sign[i - 1]
    edges = np.concatenate([[0], np.flatnonzero(sign[1:] != sign[:-1]) + 1, [z.size]])
    rows = []
    for a, b in zip(edges[:-1], edges[1:]):
        k = a + int(np.argmax(np.abs(z[a:b])))
        rows.append({"t": t[k], "z": z[k]})
    return pd.DataFrame(rows)


def secondary_extrema(res: pd.DataFrame, column: str = "z",
                      min_abs: float = 1e-5) -> pd.DataFrame:
    """The lobes (see :func:`lobes`) after the one holding the maximum, from the bump on.

    Row k (k = 1, 2, ...) is compared with row k of Tables 5-6.  Lobes smaller than
    ``min_abs`` (m) are dropped (numerical sign flips of a settled record).
    """
    t = res["t_bump"].to_numpy()
    z = res[column].to_numpy()
    lb = lobes(t, z, after=-1e-12)
    lb = lb[lb["z"].abs() >= min_abs].reset_index(drop=True)
    if lb.empty:
        return lb
    k = int(np.argmax(lb["z"].to_numpy()))
    out = lb.iloc[k + 1:].reset_index(drop=True)
    out.index = out.index + 1
    return out.rename_axis("row")


def case_metrics(res: pd.DataFrame, shape: str = "arc", height: float | None = None,
                 column: str = "z") -> dict:
    """Peak, its time and three die-out definitions for one :func:`run_case` result.

    ``die_2pct`` (primary): settling time into ±2 % of the peak deviation; ``die_5pct``:
    ±5 %; ``die_05mm``: into ±0.5 mm (the tables print mm, so "0.000 m" means |z| < 0.5 mm).
    Times are measured from the front wheels reaching the bump (``t_bump``).  For a step or
    ramp the deviation is taken from the new level ``height``.
    """
    t = res["t_bump"].to_numpy()
    z = res[column].to_numpy()
    final = final_height(shape, height) if height is not None else 0.0
    i = int(np.argmax(z))
    return {"peak": float(z[i]), "t_peak": float(t[i]),
            "die_2pct": settling_time(t, z, 0.02, True, final),
            "die_5pct": settling_time(t, z, 0.05, True, final),
            "die_05mm": settling_time(t, z, 0.0005, False, final)}


def summarise(tidy: pd.DataFrame, shape: str = "arc", column: str = "z") -> pd.DataFrame:
    """:func:`case_metrics` for every case of :func:`run_cases`, indexed by (height, speed)."""
    rows = {}
    for (h, v), g in tidy.groupby(["height", "speed_kmh"], sort=True):
        rows[(h, v)] = case_metrics(g, shape, h, column)
    out = pd.DataFrame.from_dict(rows, orient="index")
    out.index = pd.MultiIndex.from_tuples(out.index, names=["height", "speed_kmh"])
    return out


# --------------------------------------------------------------------------------------------
# road-input hypotheses: the model is linear, so peak/height depends on shape, length, speed

def peak_ratios(model, shape: str, length: float | None = None, speeds_kmh=SPEEDS_KMH,
                dt: float = 2e-3, settle: float = 4.0, h_ref: float = 0.1) -> pd.DataFrame:
    """Peak body displacement / bump height, peak time and ±2 % die-out time per speed.

    One batched sweep over the speeds.  Valid for every height at once because the model is
    linear and the shapes scale with their height (the response to ``h·shape`` is ``h`` times
    the response to ``shape``; the fixed-chord circular arc only nearly).  Times are from the
    front wheels reaching the bump.
    """
    final = final_height(shape, h_ref)

    def t_peak(y, t):
        return t[np.argmax(y, axis=1)] - LEAD_TIME

    def die_2pct(y, t):
        return np.array([settling_time(t, row, 0.02, True, final, LEAD_TIME) for row in y])

    red = {"max": lambda y, t: y.max(axis=1), "t_peak": t_peak, "die_2pct": die_2pct}
    out = _sweep_one_height(model, h_ref, speeds_kmh, shape, length, dt, settle, ["z"], red)
    return pd.DataFrame({"speed_kmh": list(speeds_kmh), "ratio": out["z_max"] / h_ref,
                         "t_peak": out["z_t_peak"], "die_2pct": out["z_die_2pct"]}
                        ).set_index("speed_kmh")


def scaled_cases(model, shape: str, length: float | None = None, heights=HEIGHTS,
                 speeds_kmh=SPEEDS_KMH, dt: float = 2e-3, settle: float = 6.0,
                 h_ref: float = 0.1) -> tuple:
    """Every height × speed case of one road input from one run per speed (the model is
    linear: the response to a bump of height h is h/h_ref times that to h_ref; the
    fixed-chord arc only nearly).  Returns ``(metrics, lobes)``:

    ``metrics`` indexed by (height, speed_kmh): :func:`case_metrics` (peak, t_peak, die_2pct,
    die_5pct, die_05mm; the absolute ±0.5 mm band is scaled to each height) and ``lifts``
    (a tyre's total force becomes tensile at that height: static load + h/h_ref × the
    minimum dynamic force < 0); ``lobes[(height, speed)]`` the :func:`secondary_extrema`.
    """
    tyres = [f"tyre_force_{w}" for w in WHEELS]
    ref = run_cases(model, [h_ref], speeds_kmh, shape, length, dt, settle,
                    outputs=("z", *tyres))
    static = np.array([model.outputs[o].static for o in tyres])
    rows, lob = {}, {}
    for v, g in ref.groupby("speed_kmh", sort=True):
        f_min = g[tyres].min().to_numpy()
        for h in heights:
            k = h / h_ref
            gh = g.assign(z=g["z"] * k)
            m = case_metrics(gh, shape, h)
            m["lifts"] = bool(np.any(static + k * f_min < 0))
            rows[(h, v)] = m
            lob[(h, v)] = secondary_extrema(gh)
    out = pd.DataFrame.from_dict(rows, orient="index")
    out.index = pd.MultiIndex.from_tuples(out.index, names=["height", "speed_kmh"])
    return out, lob


def misfit(ratios: pd.Series, published: pd.DataFrame | None = None) -> float:
    """RMS relative error of the 30 peak displacements predicted as ``ratio(speed)·height``."""
    pub = published_main() if published is None else published
    h = pub.index.get_level_values("height").to_numpy()
    v = pub.index.get_level_values("speed_kmh").to_numpy()
    pred = ratios.reindex(v).to_numpy() * h
    rel = pred / pub["amplitude"].to_numpy() - 1
    return float(np.sqrt(np.mean(rel**2)))


def linear_floor(published: pd.DataFrame | None = None) -> tuple[pd.Series, float]:
    """Best ratio per speed any linear model could reach, and the misfit it leaves.

    A linear model predicts peak = ratio(speed)·height, so at each speed the 6 heights must
    share one ratio; the least-squares relative-error ratio is Σ(p/h)/Σ(p/h)² … computed
    exactly here by minimising Σ(ratio·h/p − 1)² per speed.
    """
    pub = published_main() if published is None else published
    best = {}
    for v, g in pub.groupby(level="speed_kmh"):
        x = g.index.get_level_values("height").to_numpy() / g["amplitude"].to_numpy()
        best[v] = float(np.sum(x) / np.sum(x**2))
    s = pd.Series(best, name="ratio").rename_axis("speed_kmh")
    return s, misfit(s, pub)


def fit_grid(model_for_kt, shape: str, lengths, k_t_values, speeds_kmh=SPEEDS_KMH,
             dt: float = 2e-3, settle: float = 4.0) -> pd.DataFrame:
    """Misfit over a grid of bump lengths (m) × tyre stiffnesses (N/m).

    ``model_for_kt(k_t)`` returns the model for one tyre stiffness.  ``lengths`` may be
    ``[None]`` for a shape without a length (step).  One simulation per speed and grid point
    (batched in one sweep).
    """
    rows = []
    for kt in k_t_values:
        model = model_for_kt(kt)
        for L in lengths:
            pr = peak_ratios(model, shape, L, speeds_kmh, dt, settle)
            rows.append({"shape": shape, "length": np.nan if L is None else L, "k_t": kt,
                         "misfit": misfit(pr["ratio"]),
                         **{f"ratio_{v}": pr.loc[v, "ratio"] for v in speeds_kmh}})
    return pd.DataFrame(rows)


def time_offset_fit(t_model: pd.Series, published: pd.DataFrame | None = None,
                    column: str = "time") -> tuple[float, float]:
    """Bump start x0 (m) that best explains the published times as ``t_model(v) + x0/v``.

    Least squares over the rows of ``published`` (default: the 30 first rows of Tables 2-7);
    returns (x0, RMS time misfit in s over those rows).  A published time measured from the
    simulation start would include the run-up distance x0.
    """
    pub = published_main() if published is None else published
    v = pub.index.get_level_values("speed_kmh").to_numpy()
    x = 1.0 / np.array([_roads.kmh(s) for s in v])
    y = pub[column].to_numpy() - t_model.reindex(v).to_numpy()
    x0 = float(np.sum(x * y) / np.sum(x * x))
    return x0, time_rms(t_model, x0, pub, column)


def time_rms(t_model: pd.Series, x0: float, published: pd.DataFrame | None = None,
             column: str = "time") -> float:
    """RMS (s) of published time − (t_model(v) + x0/v) over the rows of ``published``."""
    pub = published_main() if published is None else published
    v = pub.index.get_level_values("speed_kmh").to_numpy()
    x = 1.0 / np.array([_roads.kmh(s) for s in v])
    y = pub[column].to_numpy() - t_model.reindex(v).to_numpy()
    return float(np.sqrt(np.mean((y - x0 * x) ** 2)))


# --------------------------------------------------------------------------------------------
# figures

def figure_grid(tidy: pd.DataFrame, column: str = "z", scale: float = 1e3,
                unit: str = "mm", t_max: float = 6.0, title: str | None = None,
                published: pd.DataFrame | None = None, ranges: dict | None = None):
    """Figs 3-8 in one grid: one panel per bump height, the five speeds overlaid.

    ``published``: the rows of Tables 2-7 (:func:`published_tables`), marked at their printed
    (time, amplitude) in the colour of their speed ("published, Tab. N"; the paper's time
    origin is unknown); ``ranges``: ``{(height, speed_kmh): (lo, hi)}``, our peak over the
    assumptions' range (m), drawn as a bar at the published maximum's time.
    """
    from ..plotting import mark_published, subplots

    heights = sorted(tidy["height"].unique())
    ncols = 3
    nrows = int(math.ceil(len(heights) / ncols))
    fig, axes = subplots(nrows, ncols, figsize=(11, 3.0 * nrows), sharex=True,
                         squeeze=False)
    for ax, h, fig_no in zip(axes.flat, heights, range(3, 3 + len(heights))):
        g = tidy[tidy["height"] == h]
        for v, gv in g.groupby("speed_kmh"):
            line, = ax.plot(gv["t_bump"], gv[column] * scale, lw=1, label=f"{v} km/h")
            if published is None:
                continue
            rows = published[np.isclose(published["height"], h) & (published["speed_kmh"] == v)]
            for _, r in rows.sort_values("row").iterrows():
                ours = (ranges or {}).get((h, v)) if r["row"] == 0 else None
                mark_published(ax, r["amplitude"] * scale, r["table"], at=r["time"],
                               color=line.get_color(),
                               ours=None if ours is None else tuple(scale * x for x in ours))
        ax.axhline(h * scale, color="k", lw=0.6, ls=":", label="bump height")
        ax.set_title(f"Fig. {fig_no}: bump {h:.3f} m", fontsize=10)
        ax.set_xlim(-LEAD_TIME, t_max)
        ax.set_ylabel(f"{column} [{unit}]")
    for ax in axes[-1]:
        ax.set_xlabel("t from front wheels at bump [s]")
    axes.flat[0].legend()
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig, axes


def comfort_map_figure(values: pd.DataFrame, title: str, unit: str,
                       paper_band: tuple | None = (50, 75)):
    """Heat map of a comfort metric over bump height (rows) × speed (columns).

    The lowest value of each row (the most comfortable speed for that bump) is boxed in red;
    ``paper_band`` (km/h, inclusive; dashed orange) outlines the speeds the paper calls most
    comfortable (Sec. 6: 50-75 km/h); ``None`` leaves it out.
    """
    from matplotlib.patches import Rectangle

    from ..plotting import subplots

    fig, ax = subplots(figsize=(6.6, 4.1), grid=False)
    im = ax.imshow(values.to_numpy(), origin="lower", aspect="auto", cmap="viridis")
    ax.set_xticks(range(values.shape[1]), [f"{c}" for c in values.columns])
    ax.set_yticks(range(values.shape[0]), [f"{r:.3f}" for r in values.index])
    ax.set_xlabel("speed [km/h]")
    ax.set_ylabel("bump height [m]")
    for i in range(values.shape[0]):
        for j in range(values.shape[1]):
            ax.text(j, i, f"{values.iat[i, j]:.2g}", ha="center", va="center", color="w",
                    fontsize=9)
    handles = []
    for i, j in enumerate(np.argmin(values.to_numpy(), axis=1)):
        box = ax.add_patch(Rectangle((j - 0.45, i - 0.45), 0.9, 0.9, fill=False, ec="red",
                                     lw=1.5))
    handles.append(box)
    labels = ["lowest per bump height (ours)"]
    if paper_band is not None:
        cols = [k for k, c in enumerate(values.columns) if paper_band[0] <= c <= paper_band[1]]
        band = ax.add_patch(Rectangle((min(cols) - 0.5, -0.5), len(cols), values.shape[0],
                                      fill=False, ec="orange", lw=2, ls="--"))
        handles.append(band)
        labels.append(f"paper: best comfort {paper_band[0]}-{paper_band[1]} km/h (Sec. 6)")
    ax.legend(handles, labels, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2,
              fontsize=9, frameon=False)
    fig.colorbar(im, ax=ax, label=unit)
    ax.set_title(title)
    fig.tight_layout()
    return fig, ax


# --------------------------------------------------------------------------------------------
# small notebook helpers

def corner_damping_ratio(c: float, k: float, m_corner: float) -> float:
    """ζ = c / (2 √(k m_corner)) of one suspension corner (c N s/m, k N/m, m kg)."""
    return c / (2 * math.sqrt(k * m_corner))


def body_mass_per_corner(params) -> dict:
    """Static body mass on one front and one rear corner (kg), lever rule over a + b."""
    wb = params["a"] + params["b"]
    return {"front": params["m_s"] * params["b"] / wb / 2,
            "rear": params["m_s"] * params["a"] / wb / 2}


def coupled_coordinates(expr) -> str:
    """Comma-separated coordinates and road inputs an expression involves (model order)."""
    from ..lagrange import name_of

    names = {name_of(f.expr if isinstance(f, sm.Derivative) else f)
             for f in expr.atoms(sm.Function, sm.Derivative)}
    return ", ".join(n for n in [*COORDINATES, *INPUTS] if n in names)


def body_acceleration(res: pd.DataFrame, window=(-LEAD_TIME, 6.0),
                      column: str = "z_ddot") -> pd.Series:
    """Body acceleration (m/s²) in a window of ``t_bump`` (s), re-indexed to start at 0 s."""
    g = res[(res["t_bump"] >= window[0] - 1e-9) & (res["t_bump"] <= window[1] + 1e-9)]
    return pd.Series(g[column].to_numpy(), index=g["t_bump"].to_numpy() - window[0],
                     name=column)


__all__ = ["HEIGHTS", "IRC99_CHORD", "LEAD_TIME", "SHAPES", "SPEEDS_KMH", "body_acceleration",
           "body_mass_per_corner", "bump", "case_metrics", "comfort_map_figure",
           "corner_damping_ratio", "coupled_coordinates", "event_length", "figure_grid",
           "final_height", "fit_grid", "linear_floor", "lobes", "misfit", "peak_ratios",
           "published_main", "published_tables", "published_text", "published_text_dieout",
           "run_case", "run_cases", "scaled_cases", "secondary_extrema", "settling_time",
           "summarise", "time_offset_fit", "time_rms"]
