"""Singh & Singh 2023: the paper's contradictions, the claims-ledger rows and the errata
grouping of notebook 05.

:func:`flag_rows` finds, by stated rules, the rows of Tables 2-7 that contradict the text or
themselves; :func:`claim_first_rows` and :func:`claim_further_rows` write the ledger rows of
the tables (published next to ours, a contradicted value ``not-reproducible``);
:func:`errata_summary` groups the rows of ``data/errata/singh_2023.csv`` for reading.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .singh_2023 import (
    HEIGHTS,
    published_main,
    published_tables,
    published_text,
    published_text_dieout,
    secondary_extrema,
)

# --------------------------------------------------------------------------------------------
# rows the paper contradicts

def flag_rows(max_bump: float = 2 * max(HEIGHTS)) -> pd.DataFrame:
    """Rows of Tables 2-7 that contradict the text or themselves, found by rule.

    Rules: (1) table value differs from the value the text quotes for the same case;
    (2) a negative time; (3) a displacement larger than ``max_bump`` (default twice the
    largest bump, 0.30 m: a damped car overshoots a bump, but not by a factor of two) in the
    table or the text; (4) within a case, times out of order (the row whose removal restores the
    order is flagged); (5) the text gives a second, different die-out time for a case whose
    first-row time it calls the die-out time
    (:func:`~bumplib.papers.singh_2023.published_text_dieout`; detail starts with "die-out",
    so it concerns the die-out reading of the "Time" only).
    """
    tab = published_tables()
    txt = published_text().set_index(["height", "speed_kmh"])
    flags = []
    for _, r in tab.iterrows():
        key = (r["height"], r["speed_kmh"])
        where = f"{r['table']} {r['height']:.3f} m, {r['speed_kmh']} km/h, row {r['row']}"
        if r["row"] == 0:
            q = txt.loc[key]
            for col, unit in (("amplitude", "m"), ("time", "s")):
                if not math.isclose(r[col], q[col], abs_tol=1e-9):
                    flags.append({"where": where, "rule": "table vs text",
                                  "detail": f"{col}: table {r[col]:g} {unit}, "
                                            f"{q['section']} text {q[col]:g} {unit}"})
            if abs(q["amplitude"]) > max_bump:
                flags.append({"where": where, "rule": "implausibly large",
                              "detail": f"{q['section']} text amplitude {q['amplitude']:g} m "
                                        f"> {max_bump:g} m"})
        if r["time"] < 0:
            flags.append({"where": where, "rule": "negative time",
                          "detail": f"time {r['time']:g} s"})
        if abs(r["amplitude"]) > max_bump:
            flags.append({"where": where, "rule": "implausibly large",
                          "detail": f"amplitude {r['amplitude']:g} m > {max_bump:g} m"})
    for key, g in tab.groupby(["table", "height", "speed_kmh"]):
        times = g.sort_values("row")["time"].to_numpy()
        for i in range(1, len(times)):
            if times[i] >= 0 and times[i - 1] >= 0 and times[i] < times[i - 1]:
                # blame the row whose removal restores the order of its neighbours
                j = i - 1 if (i < 2 or times[i - 2] <= times[i]) else i
                other = times[i] if j == i - 1 else times[i - 1]
                flags.append({"where": f"{key[0]} {key[1]:.3f} m, {key[2]} km/h, row {j}",
                              "rule": "time out of order",
                              "detail": f"time {times[j]:g} s is out of order with the "
                                        f"neighbouring row's {other:g} s"})
    for _, d in published_text_dieout().iterrows():
        key = (d["height"], d["speed_kmh"])
        r = tab[(tab["height"] == key[0]) & (tab["speed_kmh"] == key[1])
                & (tab["row"] == 0)].iloc[0]
        first = txt.loc[key, "time"]
        if not math.isclose(first, d["time"], abs_tol=1e-9):
            where = f"{r['table']} {r['height']:.3f} m, {r['speed_kmh']} km/h, row 0"
            flags.append({"where": where,
                          "rule": "two die-out times",
                          "detail": f"die-out: {d['section']} text calls {first:g} s the die-out "
                                    f"time, then says {d['time']:g} s (table {r['time']:g} s)"})
    return pd.DataFrame(flags, columns=["where", "rule", "detail"])


def flag_index(flags: pd.DataFrame | None = None) -> dict:
    """``{"Tab. 6 0.125 m, 25 km/h, row 1": [detail, ...]}`` from :func:`flag_rows`."""
    flags = flag_rows() if flags is None else flags
    out = {}
    for _, f in flags.iterrows():
        out.setdefault(f["where"], []).append(f["detail"])
    return out


def flag_note(flagged: dict, table: str, height: float, speed_kmh, row: int,
              quantity: str) -> str:
    """The flagged details of one table row that concern ``quantity`` ("amplitude"/"time")."""
    where = f"{table} {height:.3f} m, {speed_kmh} km/h, row {row}"
    return "; ".join(n for n in flagged.get(where, []) if n.startswith(quantity))


def case_id(table: str, height: float, speed_kmh) -> str:
    """Ledger id stem of one case, e.g. ``tab6_h125_v25``."""
    return f"{table.replace('. ', '').lower()}_h{int(round(height * 1000)):03d}_v{speed_kmh}"


# --------------------------------------------------------------------------------------------
# ledger rows of Tables 2-7

#: what every row of the tables rests on (ids of data/assumptions/singh_2023.csv)
INPUT = ["bump-shape", "k_t", "both-tracks", "c-unit", "c_t", "per-wheel"]
#: and its times on these
TIMES = ["time-origin"]
DIE_OUT = {"2pct": "die_2pct", "5pct": "die_5pct", "0.5mm": "die_05mm"}


def _lift_note(key, lift, variants) -> str:
    """Why the linear model is not valid for a case ("" if it is): a wheel lifts off in the
    case itself, or under some of the plausible road inputs."""
    if key in lift:
        return "a wheel lifts off in this case (tensile tyre force): the linear model is not valid"
    n = sum(bool(v.loc[key, "lifts"]) for v in variants)
    if n:
        return (f"a wheel lifts off under {n} of the {len(variants)} plausible road inputs: the "
                "linear model is not valid there")
    return ""


def _shifted(times, speed_kmh, runups) -> list:
    """Times (s) plus every plausible run-up x0/V (the paper's unknown time origin)."""
    V = speed_kmh / 3.6
    return [t + x0 / V for t in times for x0 in runups if np.isfinite(t)]


def claim_first_rows(led, base: pd.DataFrame, tol: float, note: str, lift=(),
                     flagged: dict | None = None, variants=(), runups=(0.0,)) -> list:
    """Ledger rows for the 30 first rows of Tables 2-7 (peak and "Time"); returns their ids.

    Published maximum ↔ our peak of z; published Time ↔ our ±2 % die-out time
    (``base`` from :func:`summarise`).  ``variants``: the case metrics under every plausible
    road input (:func:`~bumplib.papers.singh_2023.scaled_cases`), the rows' ranges; the time
    ranges also cover every die-out definition and every plausible run-up (``runups``, m).
    A value the paper contradicts (:func:`flag_rows`) is ``not-reproducible``; so is a case
    in which a wheel lifts off (``lift``: the (height, speed) cases of the nominal input) or
    would under some plausible input (the linear model is not valid there).
    """
    flagged = flag_index() if flagged is None else flagged
    ids = []
    for (h, v), row in published_main().iterrows():
        ours, tab, cid = base.loc[(h, v)], row["table"], case_id(row["table"], h, v)
        anote = flag_note(flagged, tab, h, v, 0, "amplitude")
        domain = _lift_note((h, v), lift, variants)
        led.claim(cid + "_peak", tab, f"max body displacement, {h:.3f} m bump, {v} km/h", "m",
                  row["amplitude"], ours["peak"], tol,
                  (f"Paper contradicts itself ({anote}). " if anote else "") + note,
                  status="not-reproducible" if anote else None, depends_on=INPUT,
                  ours_range=[m.loc[(h, v), "peak"] for m in variants] or None,
                  outside_domain=domain)
        tnote = "; ".join(n for n in (flag_note(flagged, tab, h, v, 0, "time"),
                                      flag_note(flagged, tab, h, v, 0, "die-out")) if n)
        times = _shifted([m.loc[(h, v), col] for m in variants for col in DIE_OUT.values()],
                         v, runups)
        led.claim(cid + "_dieout", tab, f"die-out time (±2 % settling), {h:.3f} m bump, {v} km/h",
                  "s", row["time"], ours["die_2pct"], tol,
                  (f"Paper contradicts itself ({tnote}). " if tnote else "")
                  + "Paper's time origin unknown; ours from the front wheels reaching the bump. "
                  + note, status="not-reproducible" if tnote else None,
                  depends_on=INPUT + ["dieout-def"] + TIMES, ours_range=times or None,
                  outside_domain=domain)
        ids += [cid + "_peak", cid + "_dieout"]
    return ids


def claim_further_rows(led, runs: pd.DataFrame, base: pd.DataFrame, tol: float, note: str,
                       flagged: dict | None = None, lift=(), variants=(), lobes_of=(),
                       runups=(0.0,)) -> list:
    """Ledger rows for the further amplitude/time pairs of Tables 5-6; returns their ids.

    Row k ↔ lobe k after the maximum (:func:`secondary_extrema` of the case in ``runs``); a
    printed "0.000 m" row ↔ our ±0.5 mm time (``base["die_05mm"]``).  ``variants`` /
    ``lobes_of``: the case metrics and lobes under every plausible road input (the ranges;
    times also over ``runups``).  A row the paper contradicts is ``not-reproducible``, as is
    a row later than our last lobe (under any plausible input) and a case with lift-off.
    """
    flagged = flag_index() if flagged is None else flagged
    tabs = published_tables()
    ids = []
    for (tab, h, v), g in tabs[tabs["row"] > 0].groupby(["table", "height", "speed_kmh"]):
        ours = secondary_extrema(runs[(runs["height"] == h) & (runs["speed_kmh"] == v)])
        domain = _lift_note((h, v), lift, variants)
        deps = INPUT + ["lobe-reading"]
        for _, r in g.iterrows():
            k = int(r["row"])
            cid = f"{case_id(tab, h, v)}_row{k}"
            bad = flagged.get(f"{tab} {h:.3f} m, {v} km/h, row {k}", [])
            if bad:
                for q, unit, col in (("amplitude", "m", "z"), ("time", "s", "t")):
                    led.claim(f"{cid}_{q}", tab, f"extremum {k} {q}, {h:.3f} m, {v} km/h", unit,
                              r[q], float(ours[col].get(k, np.nan)), tol,
                              "Paper contradicts itself: " + "; ".join(bad),
                              status="not-reproducible", depends_on=deps, outside_domain=domain)
                    ids.append(f"{cid}_{q}")
                continue
            if r["amplitude"] == 0:
                led.claim(f"{cid}_time", tab,
                          f"time |z| < 0.5 mm (row {k} '0.000 m'), {h:.3f} m, {v} km/h", "s",
                          r["time"], base.loc[(h, v), "die_05mm"], tol,
                          "Printed 0.000 m read as |z| < 0.5 mm; ours from the bump contact. "
                          + note, depends_on=deps + TIMES,
                          ours_range=_shifted([m.loc[(h, v), "die_05mm"] for m in variants],
                                              v, runups) or None, outside_domain=domain)
                ids.append(f"{cid}_time")
                continue
            have = k in ours.index
            have_all = all(k in lb.index for lb in (lob[(h, v)] for lob in lobes_of))
            for q, unit, col in (("amplitude", "m", "z"), ("time", "s", "t")):
                vals = [float(lb[(h, v)].loc[k, col]) for lb in lobes_of
                        if k in lb[(h, v)].index]
                if q == "time":
                    vals = _shifted(vals, v, runups)
                why = ("" if have else "our response has no lobe this late. ") + (
                    "" if have_all else "under some plausible road inputs our response has no "
                    "lobe this late. ")
                led.claim(f"{cid}_{q}", tab, f"extremum {k} {q}, {h:.3f} m, {v} km/h", unit, r[q],
                          float(ours.loc[k, col]) if have else np.nan, tol,
                          why + "Lobe k after the maximum; printed to 1 mm / 0.1 s. " + note,
                          status=None if have and have_all else "not-reproducible",
                          depends_on=deps + (TIMES if q == "time" else []),
                          ours_range=(vals or None) if have else None, outside_domain=domain)
                ids.append(f"{cid}_{q}")
    return ids


# --------------------------------------------------------------------------------------------
# errata, grouped for reading

#: reading order of :func:`errata_group`
ERRATA_GROUPS = (
    "Eqs (1)-(12): body missing",
    "Eqs (1)-(12): tyre and road missing",
    "Eqs (1)-(12): own-wheel stiffness/damping",
    "Eqs (1)-(12): wheel-to-wheel couplings",
    "Eq. (13) bounce: signs, duplicate k2, misplaced dots",
    "Eq. (14) pitch: k4 for k1, front sign, no bounce",
    "Eqs (5)-(15): steps, illegible, cut off",
    "Table-1, Sec. 4: missing or mis-unit inputs",
    "Tabs 5-7, Sec. 6, abstract: contradictions",
)
_OWN = {"Eq. (1)": "z_fl", "Eq. (2)": "z_rl", "Eq. (3)": "z_fr", "Eq. (4)": "z_rr",
        "Eq. (6)": "z_fl", "Eq. (11)": "z_fl", "Eq. (12)": "z_rr"}


def errata_group(row) -> str:
    """The group (one of :data:`ERRATA_GROUPS`) of one errata row, by rule on equation/term."""
    eq, term = row["equation"], row["term"]
    if term and eq in _OWN:
        base = term.replace("_ddot", "").replace("_dot", "")
        if base in ("z", "theta", "phi"):
            return ERRATA_GROUPS[0]
        if base.startswith("r_"):
            return ERRATA_GROUPS[1]
        return ERRATA_GROUPS[2] if base == _OWN[eq] else ERRATA_GROUPS[3]
    if term and eq == "Eq. (13)":
        return ERRATA_GROUPS[4]
    if term and eq == "Eq. (14)":
        return ERRATA_GROUPS[5]
    if eq.startswith("Eq."):
        return ERRATA_GROUPS[6]
    if eq.startswith(("Table-1", "Sec. 4")):
        return ERRATA_GROUPS[7]
    return ERRATA_GROUPS[8]


def errata_summary(errata: pd.DataFrame) -> pd.DataFrame:
    """One row per :data:`ERRATA_GROUPS` entry: number of rows, where, kinds."""
    g = errata.assign(group=errata.apply(errata_group, axis=1))
    rows = {}
    for name in ERRATA_GROUPS:
        part = g[g["group"] == name]
        if part.empty:
            continue
        rows[name] = {"rows": len(part),
                      "where": " ".join(e.replace("Eq. ", "")
                                        for e in dict.fromkeys(part["equation"])),
                      "kinds": ", ".join(sorted(set(part["kind"])))}
    return pd.DataFrame.from_dict(rows, orient="index").rename_axis("group")


__all__ = ["DIE_OUT", "ERRATA_GROUPS", "INPUT", "TIMES", "case_id", "claim_first_rows",
           "claim_further_rows", "errata_group", "errata_summary", "flag_index", "flag_note",
           "flag_rows"]
