"""How well :func:`bumplib.identify.identify` recovers a car: errors on synthetic drives
whose truth is known, and the accuracy they give.

The drives are the seeded identification crossings of :mod:`bumplib.synthetic.cases`
(nonlinear full car with an occupant, tyre enveloping, class A roughness, the phone on a seat
cushion with its sensor noise), not the identification model; their truth is the generator's
own linearised body ride modes (:func:`bumplib.synthetic.cases.truth`) and its speed history.

Three sets of seeds, each with one use (tests/test_identify.py):

- :data:`DEVELOPMENT_SEEDS` — the method was developed on 1000-1023; the accuracy
  :data:`bumplib.identify.ACCURACY` is the 90th percentile of the errors on 1000-1047
  (stored, one row per seed and estimator, in ``data/validation/identify_errors.csv``);
- :data:`TEST_SEEDS` — the test's bounds and the coverage of that accuracy;
- 3000-3023 — run once, after both were fixed (reported, not asserted).

A second, wider set, for the speed bumps and humps people cross
(:func:`bumplib.synthetic.cases.bump_case`: four shapes, 5-12 cm, 0.3-4 m, 8-40 km/h),
gives :data:`bumplib.identify.ACCURACY_BUMPS`: :data:`BUMP_DEVELOPMENT_SEEDS` (errors in
:data:`BUMP_ERRORS_CSV`) and :data:`BUMP_TEST_SEEDS` for its coverage.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from . import files
from . import identify as idf
from . import measured as ms
from . import synthetic as syn
from .paths import data_dir
from .synthetic import cases

DEVELOPMENT_SEEDS = tuple(range(1000, 1048))
TEST_SEEDS = tuple(range(2000, 2024))
#: the estimators validated: one ride frequency for both axle impacts, and front and rear
#: ride frequencies fitted apart (compared by their mean, ``f_ride_mean_hz``)
ESTIMATORS = {"one frequency": {"two_frequencies": False},
              "two frequencies": {"two_frequencies": True}}
#: the quantities compared (relative error)
QUANTITIES = ("f_body_hz", "zeta", "speed_m_s")
#: per-seed errors on the development seeds, the source of bumplib.identify.ACCURACY
ERRORS_CSV = data_dir() / "validation" / "identify_errors.csv"
#: the speed bumps and humps (bumplib.synthetic.cases.bump_case): development seeds, the
#: source of bumplib.identify.ACCURACY_BUMPS, their stored errors, and the test's seeds
BUMP_DEVELOPMENT_SEEDS = tuple(range(4000, 4048))
BUMP_ERRORS_CSV = data_dir() / "validation" / "identify_errors_bumps.csv"
BUMP_TEST_SEEDS = tuple(range(5000, 5024))


def phone_recording(scenario, result) -> ms.Recording:
    """The phone channel of a simulated crossing as a user would prepare it: resampled to
    100 Hz, vehicle frame, gravity removed."""
    ts, a = result["channels"]["phone"]
    rec = ms.Recording(pd.DataFrame(a, columns=["ax", "ay", "az"], index=pd.Index(ts, name="t")),
                       meta={"forward_axis": syn.forward_axis(scenario.sensors[0])})
    return rec.resample(100.0).to_vehicle_frame().remove_gravity()


def crossing_speed(scenario, result) -> float:
    """The true mean speed while the axles cross (m/s; the generator's speed history)."""
    t, v = result["speed"]
    tb = result["info"]["t_front_axle_at_bump_s"]
    v0 = result["info"]["speed_actual_kmh"] / 3.6
    sel = (t >= tb) & (t <= tb + scenario.vehicle.wheelbase / v0)
    return float(v[sel].mean())


def identification_errors(seeds, speed_given: bool = False, speed_errors: tuple = (),
                          case=cases.identification_case,
                          estimators: tuple = tuple(ESTIMATORS)) -> pd.DataFrame:
    """Identify every seeded crossing with each of :data:`ESTIMATORS`: one row per (estimator,
    seed) with, per quantity, the truth, the fit, the error and the fit's standard error (both
    in % of the truth and of the fit).  The speed comes from the impact delay and the
    wheelbase; with ``speed_given`` each estimator also runs with the true crossing speed
    given as well (what a GPS without error would add), as estimator "<name>, speed given";
    for each relative error e of ``speed_errors`` (0.03: 3 % high), with that speed x (1 + e)
    given, as "<name>, speed given <e>" (a GPS that is off: phones' are by 1-3 %).  ``case``:
    the seeded crossings (:func:`bumplib.synthetic.cases.identification_case` or
    :func:`~bumplib.synthetic.cases.bump_case`).  ``estimators``: the names of those to run
    (default all)."""
    scs = [case(s) for s in seeds]
    chosen = {name: ESTIMATORS[name] for name in estimators}
    runs = [(name, options, None) for name, options in chosen.items()]
    for e in ((0.0,) if speed_given else ()) + tuple(speed_errors):
        label = ", speed given" + (f" {e:+.0%}" if e else "")
        runs += [(name + label, options, e) for name, options in chosen.items()]
    rows = []
    for sc, res in zip(scs, syn.simulate_all(scs)):
        rec = phone_recording(sc, res)
        true = dict(cases.truth(sc.vehicle), speed_m_s=crossing_speed(sc, res))
        for name, options, error in runs:
            given = None if error is None else true["speed_m_s"] * (1 + error)
            fit = idf.identify(rec, sc.bump, wheelbase=sc.vehicle.wheelbase, speed=given,
                               **options)
            got = {"f_body_hz": fit.f_ride_mean_hz, "zeta": fit.zeta,
                   "speed_m_s": fit.speed_m_s}
            row = {"estimator": name, "seed": sc.seed,
                   "tyre lift-off": res["info"]["tyre_lift_off"],
                   "tyre unloading": fit.tyre_unloading, "warned": fit.wheel_may_have_lifted}
            for k in QUANTITIES:
                row[f"{k} true"], row[f"{k} fit"] = true[k], got[k]
                row[f"{k} err %"] = 100 * (got[k] / true[k] - 1)
                # the mean of two fitted frequencies has no standard error of its own
                sd = fit.std.get(k) if fit.f_rear_hz is None or k != "f_body_hz" else None
                row[f"{k} sd %"] = np.nan if sd is None else 100 * sd / got[k]
            rows.append(row)
    return pd.DataFrame(rows).set_index(["estimator", "seed"]).sort_index()


def accuracy(errors: pd.DataFrame, level: float = 0.9) -> dict:
    """Per estimator and quantity: the ``level`` quantile of the absolute relative errors
    (a fraction, 0.05 = 5 %), taken as an observed error (numpy's "higher" quantile: the
    smallest error with at least ``level`` of the cases at or below it)."""
    out = {}
    for name in ESTIMATORS:
        tab = errors.xs(name, level="estimator")
        out[name] = {k: float(np.quantile(tab[f"{k} err %"].abs().to_numpy() / 100, level,
                                          method="higher")) for k in QUANTITIES}
    return out


def stored_errors(path=ERRORS_CSV) -> pd.DataFrame:
    """The development seeds' errors as stored in ``path`` (:data:`ERRORS_CSV`, or
    :data:`BUMP_ERRORS_CSV`)."""
    return pd.read_csv(path, comment="#").set_index(["estimator", "seed"]).sort_index()


#: what write_errors writes, per file: the seeds, the crossings and what they are the source of
_STORED = {ERRORS_CSV: (DEVELOPMENT_SEEDS, cases.identification_case, "identify.ACCURACY"),
           BUMP_ERRORS_CSV: (BUMP_DEVELOPMENT_SEEDS, cases.bump_case,
                             "identify.ACCURACY_BUMPS")}


def write_errors(path=ERRORS_CSV) -> pd.DataFrame:
    """Recompute the development seeds' errors of ``path`` (:data:`ERRORS_CSV` or
    :data:`BUMP_ERRORS_CSV`) and write them there (about a minute); then copy
    :func:`accuracy` of them into :data:`bumplib.identify.ACCURACY` (or ``ACCURACY_BUMPS``)."""
    seeds, case, target = _STORED[path]
    tab = identification_errors(seeds, case=case)
    path.parent.mkdir(parents=True, exist_ok=True)
    with files.replacing(path) as fh:              # atomic: the old table or the new one
        fh.write(f"# Errors of bumplib.identify.identify on the synthetic development seeds "
                 f"{seeds[0]}-{seeds[-1]} of bumplib.synthetic.cases.{case.__name__}, the "
                 f"source of bumplib.{target} (bumplib.validation.write_errors); % of the "
                 "truth\n")
        tab.to_csv(fh, float_format="%.6g", lineterminator="\n")
    return tab


__all__ = ["BUMP_DEVELOPMENT_SEEDS", "BUMP_ERRORS_CSV", "BUMP_TEST_SEEDS", "DEVELOPMENT_SEEDS",
           "ERRORS_CSV", "ESTIMATORS", "QUANTITIES", "TEST_SEEDS",
           "accuracy", "crossing_speed", "identification_errors", "phone_recording",
           "stored_errors", "write_errors"]
