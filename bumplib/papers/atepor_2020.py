"""Atepor 2020: the reproduction (notebook 04), apart from the multiple-scales analysis.

Beyond the declaration (:mod:`bumplib.models.atepor_2020`): the printed parameter set and
its plausibility, the excitation frequency of Eq. (6), the hump geometry of Eqs (7)-(18) and
the humps of Tab. 2 (``data/published/atepor_2020/tab2_humps.csv``), one crossing of each
hump and the figures of the humps and the crossings.  The method of multiple scales of
Sec. IV (slow flow, frequency-response curves, jumps, stepped-sine sweeps) is in
:mod:`bumplib.papers.atepor_2020_mms`.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import sympy as sm

from .. import published, roads
from ..constants import STANDARD_GRAVITY
from ..display import ranking as ordered
from ..models.atepor_2020 import PAPER, static_compression
from ..numeric import NonlinearModel
from ..params import Params, load_params
from ..simulation import simulate


def published_tab2() -> pd.DataFrame:
    """Tab. 2 as printed: ``hump, height, length`` (m), ``forcing_amplitude`` (printed "m")
    and ``omega`` (rad/s), from ``data/published/atepor_2020/tab2_humps.csv``."""
    return published.read(PAPER.id, "tab2_humps")


#: the three humps of Tab. 2 (height H and length L in m) and the speed of Sec. VI
HUMPS = {r.hump: (r.height, r.length) for r in published_tab2().itertuples()}
SPEED_KMH = 20.0
#: the paper's detuning window, Sec. 5.1 (rad/s)
WINDOW = (52.1, 61.7)


def printed_params() -> Params:
    """Tab. 1 exactly as printed (converted to SI), from the TOML's ``[printed]`` table."""
    p = load_params(PAPER.id)
    return Params({k: float(v) for k, v in p.printed.items()}, p.source,
                  {"all": "Tab. 1 as printed"}, PAPER.id + " (printed)")


def plausibility(params) -> dict:
    """Numbers that tell whether a parameter set can describe a car (SI in, SI out).

    Returns the cubic-spring force at 1 cm and 10 cm (N), the static compression of the
    cubic spring under the body weight (m) and its small-amplitude stiffness about that
    position 3 k1 δ² (N/m), the body frequency on that stiffness (Hz), the wheel-hop
    frequency sqrt(k2/m2) (Hz) = the paper's ωn, the wheel damping ratio
    (c1 + c2)/(2 sqrt(k2 m2)), the body damping ratio on 3 k1 δ², and the frequency and
    damping ratio of both masses locked together on the tyre (the limit c1 → ∞).
    """
    m1, m2, k1, k2, c1, c2 = (params[k] for k in ("m_1", "m_2", "k_1", "k_2", "c_1", "c_2"))
    d = static_compression(params)
    k_lin = 3 * k1 * d**2
    return {
        "spring force at 1 cm [N]": k1 * 0.01**3,
        "spring force at 10 cm [N]": k1 * 0.1**3,
        "static compression of cubic spring [m]": d,
        "linearised stiffness 3 k1 δ² [N/m]": k_lin,
        "body frequency on 3 k1 δ² [Hz]": math.sqrt(k_lin / m1) / (2 * math.pi),
        "body damping ratio on 3 k1 δ²": c1 / (2 * math.sqrt(k_lin * m1)),
        "wheel-hop frequency ωn [rad/s]": math.sqrt(k2 / m2),
        "wheel damping ratio (c1+c2)/(2√(k2 m2))": (c1 + c2) / (2 * math.sqrt(k2 * m2)),
        "locked masses on tyre [rad/s]": math.sqrt(k2 / (m1 + m2)),
        "locked masses damping ratio": c2 / (2 * math.sqrt(k2 * (m1 + m2))),
    }


# --------------------------------------------------------------------------------------------
# excitation frequency, Eqs. (4)-(6), Tab. 2
# excitation frequency, Eqs. (4)-(6), Tab. 2
def omega_eq6(speed_kmh: float, length: float) -> float:
    """Eq. (6): Ω = π V / (3.6 L) rad/s with V in km/h and L in m (half-wave of length L)."""
    if speed_kmh <= 0 or length <= 0:
        raise ValueError(f"speed ({speed_kmh} km/h) and length ({length} m) must be > 0")
    return math.pi * speed_kmh / (3.6 * length)


# --------------------------------------------------------------------------------------------
# hump geometry, Eqs. (7)-(18)
# hump geometry, Eqs. (7)-(18)
def eq15_roots():
    """Roots z = cos α of Eq. (15) in symbols H, L (positive), and R from Eq. (9).

    Returns ``(roots, R_of_root)``: the two roots (z = 1 is spurious, introduced by squaring
    Eq. (13)) and the radius H/(1 − z) of the non-trivial root.
    """
    H, L, z = sm.symbols("H L z", positive=True)
    eq15 = (L**2 / 4 + H**2) * z**2 - L**2 / 2 * z + (L**2 / 4 - H**2)
    roots = sm.solve(eq15, z)
    nontrivial = [r for r in roots if sm.simplify(r - 1) != 0]
    return roots, sm.simplify(H / (1 - nontrivial[0]))


def eq7_height(x, height: float, length: float):
    """Eq. (7) as printed: Y = sqrt(R² − (L/2 − x)²) − R cos α (m), for 0 ≤ x ≤ L."""
    R = roads.arc_radius(height, length)
    cos_alpha = (R - height) / R          # Eq. (9)
    x = np.asarray(x, float)
    return np.sqrt(np.maximum(R**2 - (length / 2 - x) ** 2, 0.0)) - R * cos_alpha


def trapezoid_printed(x, height: float, length: float, l1: float, l2: float):
    """Eqs. (16)-(18) as printed: Y = 0.5x; Y = H; Y = 0.5x + L/2 (m)."""
    x = np.asarray(x, float)
    return np.where(x <= l1, 0.5 * x, np.where(x <= l1 + l2, height, 0.5 * x + length / 2))


def trapezoid_corrected(x, height: float, length: float, slope: float = 0.5):
    """Eqs. (16)-(18) corrected: ramps of slope 0.5 (l1 = l3 = H/0.5), plateau between.

    Y = 0.5 x on [0, l1], H on [l1, L − l1], 0.5 (L − x) on [L − l1, L].
    """
    x = np.asarray(x, float)
    return np.clip(np.minimum(slope * x, slope * (length - x)), 0.0, height) * \
        ((x >= 0) & (x <= length))


def hump_profile(name: str, x0: float = 0.0) -> roads.Profile:
    """The Tab. 2 hump ``name`` as a road profile starting at x0 (m).

    Circular hump and speed bump: circular arcs of chord L and height H (Eq. (7), R from
    Eq. (15)).  Trapezoidal hump: ramps of slope 0.5 (Eq. (16)) up to H, plateau, ramp down.
    """
    if name not in HUMPS:
        raise KeyError(f"unknown hump {name!r}; Tab. 2 has {list(HUMPS)}")
    H, L = HUMPS[name]
    if name == "trapezoidal hump":
        l1 = H / 0.5
        return roads.trapezoid(H, l1, L - 2 * l1, x0=x0)
    return roads.circular_arc(H, L, x0=x0)


# --------------------------------------------------------------------------------------------
# one crossing of a hump (beyond the paper)
def thin_knots(knots: pd.DataFrame) -> pd.DataFrame:
    """Drop interior knots on flat road (value equal to both neighbours): exact for the
    piecewise-linear road, and the nonlinear simulator restarts solve_ivp only where needed."""
    v = knots.to_numpy(float)
    keep = np.ones(len(knots), bool)
    same_prev = np.all(v[1:-1] == v[:-2], axis=1)
    same_next = np.all(v[1:-1] == v[2:], axis=1)
    keep[1:-1] = ~(same_prev & same_next)
    out = knots[keep]
    out.attrs = dict(knots.attrs)
    return out


def crossing(model: NonlinearModel, hump: str, speed_kmh: float = SPEED_KMH,
             t_end: float = 3.0, dt: float = 5e-3, lead: float = 0.5) -> pd.DataFrame:
    """Time response to one crossing of a Tab. 2 hump at ``speed_kmh`` (km/h).

    The tyre reaches the hump after ``lead`` s.  Returns the :func:`bumplib.simulate` frame
    (x1, x2, their rates and accelerations, y) plus ``tyre_force`` (N, dynamic).
    """
    V = roads.kmh(speed_kmh)
    prof = hump_profile(hump, x0=V * lead)
    knots = thin_knots(roads.wheel_inputs(model, profile=prof, speed=V, t_end=t_end, dt=dt))
    res = simulate(model, knots, t_end=t_end, dt=dt)
    k2, c2 = model.params["k_2"], model.params["c_2"]
    ydot = np.gradient(res["y"].to_numpy(), res.index.to_numpy())
    res["tyre_force"] = k2 * (res["y"] - res["x2"]) + c2 * (ydot - res["x2_dot"])
    return res


def crossing_metrics(res: pd.DataFrame, params) -> dict:
    """Peak numbers of one :func:`crossing`: body displacement (m), |acceleration| (m/s²),
    minimum total tyre force (N, static m-weight + dynamic; < 0 means the wheel lifts off,
    where a bilateral tyre spring is no longer valid)."""
    static = (params["m_1"] + params["m_2"]) * STANDARD_GRAVITY
    return {"x1_peak [m]": float(res["x1"].max()),
            "x1_ddot_peak [m/s²]": float(res["x1_ddot"].abs().max()),
            "x2_peak [m]": float(res["x2"].max()),
            "min tyre force [N]": float(static + res["tyre_force"].min())}


def ranking(table: pd.DataFrame, model: str, column: str) -> str:
    """Humps of ``table.loc[model]`` ordered by ``column``, smallest first: "a < b < c"."""
    return ordered(table.loc[model, column])


def humps_figure():
    """Eqs (16)-(18) printed vs corrected (left) and the three Tab. 2 humps used (right)."""
    from ..plotting import subplots

    H, L = HUMPS["trapezoidal hump"]
    l1 = H / 0.5
    xs = np.linspace(0, L, 501)
    fig, axes = subplots(1, 2, figsize=(9, 2.8))
    axes[0].plot(xs, trapezoid_printed(xs, H, L, l1, L - 2 * l1), label="Eqs (16)-(18) as printed")
    axes[0].plot(xs, trapezoid_corrected(xs, H, L), label="corrected: 0.5 (L − x)")
    axes[0].set_title("trapezoidal hump, Eqs (16)-(18)", fontsize=10)
    axes[0].set_xlabel("x [m]")
    axes[0].set_ylabel("Y [m]")
    xx = np.linspace(-0.2, 2.7, 800)
    for name in HUMPS:
        axes[1].plot(xx, hump_profile(name).height(xx) * 100, label=name)
    axes[1].set_title("the three humps of Tab. 2 used below", fontsize=10)
    axes[1].set_xlabel("x [m]")
    axes[1].set_ylabel("height [cm]")
    for ax in axes:
        ax.legend()
    fig.tight_layout()
    return fig, axes


def crossing_figure(runs: dict, models, speed_kmh: float = SPEED_KMH):
    """Body displacement (cm) and acceleration (m/s²) for each hump (columns) and model
    (lines); ``runs[(model, hump)]`` are :func:`crossing` frames."""
    from ..plotting import subplots

    fig, axes = subplots(2, 3, figsize=(12, 5), sharex=True)
    for j, h in enumerate(HUMPS):
        for label in models:
            r = runs[(label, h)]
            axes[0, j].plot(r.index, r["x1"] * 100, lw=1, label=label)
            axes[1, j].plot(r.index, r["x1_ddot"], lw=1, label=label)
        axes[0, j].plot(r.index, r["y"] * 100, "k:", lw=1, label="road y")
        axes[0, j].set_title(h, fontsize=10)
        axes[1, j].set_xlabel("t [s]")
    axes[0, 0].set_ylabel("body x1 [cm]")
    axes[1, 0].set_ylabel("body ẍ1 [m/s²]")
    axes[0, 0].legend()
    fig.suptitle(f"one crossing of each hump at {speed_kmh:g} km/h (beyond the paper)",
                 fontsize=10)
    fig.tight_layout()
    return fig, axes


__all__ = ["HUMPS", "SPEED_KMH", "WINDOW", "crossing", "crossing_figure", "crossing_metrics",
           "eq15_roots", "eq7_height", "hump_profile", "humps_figure", "omega_eq6", "plausibility",
           "printed_params", "published_tab2", "ranking", "thin_knots", "trapezoid_corrected",
           "trapezoid_printed"]
