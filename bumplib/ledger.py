"""The claims ledger (v2): published numbers next to ours, what each verdict rests on, and
the reproduction report.

A notebook records every claim of its paper with :meth:`Ledger.claim` (a number) or
:meth:`Ledger.check` (a statement: does it hold?), and everything it found that the paper
does not claim with :meth:`Ledger.finding`.  Each row says which assumptions of the paper's
table ``data/assumptions/<paper>.csv`` it rests on (``depends_on``) and which it helped to
choose or fit (``used_for``), and gives our value over the plausible range of those
assumptions (``ours_lo``, ``ours_hi``, from a sweep).  The status then follows from the
columns (:func:`expected_status`, enforced by a test on every committed CSV):

* ``used_for`` not empty -> ``calibrated`` (the row chose something, so it checks nothing);
* ``outside_domain`` not empty (e.g. a wheel lifts off in a linear model) ->
  ``not-reproducible``, unless the row uses a model that is valid there;
* a number: ``reproduced`` if the whole range [ours_lo, ours_hi] lies within ``tolerance``
  of the published value, ``differs`` if none of it does, else ``not-reproducible`` (the
  verdict flips inside the range; the range is written into the explanation);
* a statement: ``reproduced`` / ``differs`` if it holds / fails for every variant of its
  criterion's free choices and the assumptions, else ``not-reproducible``;
* ``not-reproducible`` may also be given explicitly, with the reason (an input is missing,
  the paper contradicts itself, the published value is a curve we cannot read).

A row with ``depends_on`` is *conditional* (it holds given the assumptions), one without it
*independent*; ``kind = "consistency"`` marks a check of the paper's own numbers or algebra
against each other (no model of ours involved).  :meth:`Ledger.save` writes
``results/claims/<paper>.csv`` and ``results/findings/<paper>.csv`` only when
``BUMPLIB_WRITE_RESULTS=1`` (``make reproduce``); ``python -m bumplib.ledger`` rebuilds
``REPRODUCTION.md`` from the committed CSVs.
"""
from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import pandas as pd

from . import assumptions, files
from .display import round_frame, round_percent, sig  # noqa: F401 (sig: the ledger's rounding rule)
from .paths import repo_root
from .registry import PAPERS

COLUMNS = ["id", "location", "quantity", "unit", "published", "ours", "ours_lo", "ours_hi",
           "rel_diff", "tolerance", "status", "depends_on", "used_for", "kind",
           "outside_domain", "explanation"]
#: the findings table: the claims' columns without the published side
FINDING_COLUMNS = ["id", "location", "quantity", "unit", "ours", "ours_lo", "ours_hi",
                   "depends_on", "used_for", "outside_domain", "explanation"]
STATUSES = ("reproduced", "differs", "not-reproducible", "calibrated")
#: result: a number or statement of the paper against our computation; consistency: the
#: paper's own numbers or algebra checked against each other
KINDS = ("result", "consistency")
WRITE_ENV = "BUMPLIB_WRITE_RESULTS"


def writing_enabled() -> bool:
    """True only under ``make reproduce`` (environment variable BUMPLIB_WRITE_RESULTS=1)."""
    return os.environ.get(WRITE_ENV) == "1"


# --------------------------------------------------------------------------------------------
# the status rule
def _is_number(v) -> bool:
    return isinstance(v, float) and math.isfinite(v)


def _empty(v) -> bool:
    return v is None or (isinstance(v, float) and math.isnan(v)) or v == ""


def range_verdict(published: float, lo: float, hi: float, tolerance: float) -> str:
    """``reproduced`` if all of [lo, hi] is within ``tolerance`` (relative) of
    ``published``, ``differs`` if none of it is, else ``not-reproducible``."""
    r_lo, r_hi = (lo - published) / abs(published), (hi - published) / abs(published)
    if r_lo >= -tolerance and r_hi <= tolerance:
        return "reproduced"
    if r_hi < -tolerance or r_lo > tolerance:
        return "differs"
    return "not-reproducible"


def expected_status(row) -> str | None:
    """The status a row's columns imply, or None when they imply none (then only an explicit
    ``not-reproducible`` with its reason is allowed).  ``row``: a mapping with the
    :data:`COLUMNS` (a CSV row or a ledger row)."""
    if assumptions.split_ids(row.get("used_for")):
        return "calibrated"
    if not _empty(row.get("outside_domain")):
        return "not-reproducible"
    pub, our = _value(row.get("published")), _value(row.get("ours"))
    lo, hi = _value(row.get("ours_lo")), _value(row.get("ours_hi"))
    tol = _value(row.get("tolerance"))
    if _is_number(pub) and _is_number(our) and _is_number(tol) and pub != 0:
        lo = our if _empty(lo) else lo
        hi = our if _empty(hi) else hi
        return range_verdict(pub, float(lo), float(hi), tol)
    if pub == "yes" and our in ("yes", "no"):
        lo = our if _empty(lo) else lo
        hi = our if _empty(hi) else hi
        if lo == hi:
            return "reproduced" if lo == "yes" else "differs"
        return "not-reproducible"
    return None


def status_problem(row, free_assumptions=frozenset()) -> str:
    """Why a row's status does not follow from its columns ("" if it does).

    ``free_assumptions``: ids whose table row has no plausible alternative (empty range), so
    a row resting only on them needs no range.
    """
    status = row.get("status")
    if status not in STATUSES:
        return f"status {status!r} is not one of {STATUSES}"
    exp = expected_status(row)
    if exp == "calibrated" and status != "calibrated":
        return f"{status}, but the row was used for {row.get('used_for')}: it is calibrated"
    deps = [d for d in assumptions.split_ids(row.get("depends_on")) if d not in free_assumptions]
    has_range = not (_empty(row.get("ours_lo")) or _empty(row.get("ours_hi")))
    if status == "calibrated" and exp != "calibrated":
        return "calibrated, but used_for names no assumption it helped choose or fit"
    if status in ("reproduced", "differs"):
        if exp is None:
            return f"{status}, but published/ours/tolerance give no verdict"
        if deps and not has_range:
            return (f"{status} rests on {deps} but gives no range ours_lo..ours_hi over "
                    "their plausible values")
        if status != exp:
            return f"{status}, but the columns give {exp}"
    if status == "not-reproducible" and exp != "not-reproducible":
        if _empty(row.get("explanation")):
            return "not-reproducible without a reason in the explanation"
    if not _empty(row.get("outside_domain")) and status in ("reproduced", "differs"):
        return f"{status} outside the model's domain ({row.get('outside_domain')})"
    return ""


# --------------------------------------------------------------------------------------------
class Ledger:
    """Claims and findings of one paper: ``Ledger("viet_dung_2025")``."""

    def __init__(self, paper: str):
        self.paper = paper
        self.rows: list[dict] = []
        self.findings: list[dict] = []
        self._table = assumptions.load(paper)

    # ---- helpers --------------------------------------------------------------------------
    def _ids(self, cited, field, rid):
        return assumptions.check_ids(self.paper, cited, field, rid)

    def _free(self, deps) -> bool:
        """True when none of ``deps`` has a plausible alternative (no range needed)."""
        return all(not str(self._table.loc[d, "range"]).strip() for d in deps)

    def _unique(self, rid):
        if any(r["id"] == rid for r in self.rows + self.findings):
            raise ValueError(f"claim id {rid!r} recorded twice in {self.paper}")

    @staticmethod
    def _span(rid, ours, ours_range, ours_lo, ours_hi):
        if ours_range is not None and (ours_lo is not None or ours_hi is not None):
            raise ValueError(f"claim {rid!r}: give ours_range or ours_lo/ours_hi, not both")
        if ours_range is not None:
            vals = np.asarray(list(ours_range) if not np.ndim(ours_range) == 0
                              else [ours_range], float).ravel()
        elif ours_lo is not None or ours_hi is not None:
            if ours_lo is None or ours_hi is None:
                raise ValueError(f"claim {rid!r}: give both ours_lo and ours_hi")
            vals = np.array([ours_lo, ours_hi], float)
        else:
            return None, None
        if not isinstance(ours, float):
            raise ValueError(f"claim {rid!r}: a range needs a number for ours, got {ours!r}")
        if vals.size == 0 or not np.all(np.isfinite(vals)):
            raise ValueError(f"claim {rid!r}: the range of ours has no values or contains "
                             "NaN/inf; a sweep case failed — fix it before recording")
        return float(min(vals.min(), ours)), float(max(vals.max(), ours))

    # ---- claims ---------------------------------------------------------------------------
    def claim(self, id: str, location: str, quantity: str, unit: str, published, ours,
              tolerance: float | None = 0.05, explanation: str = "",
              status: str | None = None, *, depends_on=(), used_for=(), ours_range=None,
              ours_lo=None, ours_hi=None, outside_domain: str = "",
              kind: str = "result") -> dict:
        """Record a quantitative claim.

        ``published`` is the paper's value (cite it in ``location``: "Tab. 5", "Fig. 19",
        "Sec. 4"), ``ours`` the value the notebook computed.  ``depends_on``: ids of the
        assumptions the row rests on; ``used_for``: ids it helped choose or fit (the row is
        then ``calibrated``); ``ours_range``: our value under every combination of those
        assumptions' plausible values (or ``ours_lo``/``ours_hi``), from a sweep; it is
        required when the row is conditional and its verdict could depend on them.
        ``outside_domain``: why the model is not valid for this row (e.g. "a wheel lifts
        off"), which makes it ``not-reproducible``.  The status follows from the columns
        (module doc); ``status="not-reproducible"`` may be given with a reason.
        """
        if status is not None and status not in STATUSES:
            raise ValueError(f"status {status!r} is not one of {STATUSES}")
        if kind not in KINDS:
            raise ValueError(f"claim {id!r}: kind {kind!r} is not one of {KINDS}")
        self._unique(id)
        pub, our = _number(published), _number(ours)
        for label, v in (("published", pub), ("ours", our)):
            if isinstance(v, float) and not math.isfinite(v):
                raise ValueError(
                    f"claim {id!r}: {label} = {v}, not a number to compare: "
                    + ("the computation failed or diverged; fix it before recording the "
                       "claim, or record what happened as text with an explicit status"
                       if label == "ours" else "give the value the paper prints (with its "
                       "location), or text such as 'not given' with an explicit status"))
        deps = self._ids(depends_on, "depends_on", id)
        used = self._ids(used_for, "used_for", id)
        lo, hi = self._span(id, our, ours_range, ours_lo, ours_hi)
        if lo is not None and not deps:
            raise ValueError(f"claim {id!r}: a range ours_lo..ours_hi is a range over "
                             "assumptions; name them in depends_on")
        rel = None
        if isinstance(pub, float) and isinstance(our, float) and pub != 0:
            rel = (our - pub) / abs(pub)
        row = {"id": id, "location": location, "quantity": quantity, "unit": unit,
               "published": pub, "ours": our, "ours_lo": lo, "ours_hi": hi, "rel_diff": rel,
               "tolerance": tolerance, "status": None, "depends_on": " ".join(deps),
               "used_for": " ".join(used), "kind": kind, "outside_domain": outside_domain,
               "explanation": explanation}
        return self._finish(row, status, deps)

    def check(self, id: str, location: str, quantity: str, holds: bool,
              explanation: str = "", status: str | None = None, *, depends_on=(),
              used_for=(), holds_over=None, outside_domain: str = "",
              kind: str = "result") -> dict:
        """Record a qualitative claim ("rear pitch peaks higher than front"): does it hold?

        ``holds_over``: whether it holds under each variant of its criterion's free choices
        and of the assumptions it rests on (``depends_on``); ``ours_lo``/``ours_hi`` become
        "yes" only if it holds for all / any of them.
        """
        holds = bool(holds)
        lo = hi = None
        if holds_over is not None:
            over = [bool(h) for h in np.ravel(np.asarray(list(holds_over), dtype=object))]
            over.append(holds)
            lo, hi = ("yes" if all(over) else "no"), ("yes" if any(over) else "no")
        return self._check_row(id, location, quantity, holds, explanation, status,
                               depends_on, used_for, lo, hi, outside_domain, kind)

    def _check_row(self, id, location, quantity, holds, explanation, status, depends_on,
                   used_for, lo, hi, outside_domain, kind):
        if kind not in KINDS:
            raise ValueError(f"check {id!r}: kind {kind!r} is not one of {KINDS}")
        if status is not None and status not in STATUSES:
            raise ValueError(f"status {status!r} is not one of {STATUSES}")
        self._unique(id)
        deps = self._ids(depends_on, "depends_on", id)
        used = self._ids(used_for, "used_for", id)
        if lo is not None and not deps:
            raise ValueError(f"check {id!r}: holds_over varies assumptions or criteria; name "
                             "them in depends_on")
        row = {"id": id, "location": location, "quantity": quantity, "unit": "",
               "published": "yes", "ours": "yes" if holds else "no", "ours_lo": lo,
               "ours_hi": hi, "rel_diff": None, "tolerance": None, "status": None,
               "depends_on": " ".join(deps), "used_for": " ".join(used), "kind": kind,
               "outside_domain": outside_domain, "explanation": explanation}
        return self._finish(row, status, deps)

    def _finish(self, row, status, deps) -> dict:
        """Decide (or validate an explicit) status by :func:`expected_status`, then store."""
        rid, exp = row["id"], expected_status(row)
        if status is None:
            if exp is None:
                raise ValueError(f"claim {rid!r}: cannot compare {row['published']!r} with "
                                 f"{row['ours']!r}"
                                 + ("" if row["tolerance"] is not None else " (no tolerance)")
                                 + "; give numbers and a tolerance, or an explicit status "
                                 "'not-reproducible' with the reason")
            status = exp
        elif status == "calibrated" and exp != "calibrated":
            raise ValueError(f"claim {rid!r}: 'calibrated' needs used_for (the ids of the "
                             "assumptions this row helped choose or fit)")
        elif status in ("reproduced", "differs") and status != exp:
            raise ValueError(f"claim {rid!r}: status {status!r} contradicts the columns, "
                             f"which give {exp!r}; leave status=None")
        elif status == "not-reproducible" and exp == "calibrated":
            raise ValueError(f"claim {rid!r}: a row used for {row['used_for']} is calibrated")
        if status == "not-reproducible" and exp != "not-reproducible" \
                and not row["explanation"]:
            raise ValueError(f"claim {rid!r}: not-reproducible needs the reason in the "
                             "explanation")
        if status in ("reproduced", "differs") and deps and row["ours_lo"] is None \
                and not self._free(deps):
            raise ValueError(
                f"claim {rid!r} rests on {deps} but has no range: give our value over their "
                "plausible values (ours_range from a bl.sweep over assumptions.grid(...), or "
                "holds_over for a statement), or make it not-reproducible with the reason")
        row["status"] = status
        row["explanation"] = _explain(row)
        self.rows.append(row)
        return row

    # ---- findings -------------------------------------------------------------------------
    def finding(self, id: str, location: str, quantity: str, unit: str, ours,
                explanation: str = "", *, depends_on=(), used_for=(), ours_range=None,
                holds_over=None, outside_domain: str = "") -> dict:
        """Record something we found that the paper does not claim (no published value).

        ``ours`` a number (with ``unit``) or a bool (a statement); ``ours_range`` /
        ``holds_over`` as for :meth:`claim` / :meth:`check`.  Written to
        ``results/findings/<paper>.csv`` and listed under its own heading in the report.
        """
        self._unique(id)
        deps = self._ids(depends_on, "depends_on", id)
        used = self._ids(used_for, "used_for", id)
        if isinstance(ours, (bool, np.bool_)):
            val = "yes" if ours else "no"
            lo = hi = None
            if holds_over is not None:
                over = [bool(h) for h in holds_over] + [bool(ours)]
                lo, hi = ("yes" if all(over) else "no"), ("yes" if any(over) else "no")
        else:
            val = _number(ours)
            if isinstance(val, float) and not math.isfinite(val):
                raise ValueError(f"finding {id!r}: ours = {val} is not a number; the "
                                 "computation failed")
            lo, hi = self._span(id, val, ours_range, None, None)
        if lo is not None and not deps:
            raise ValueError(f"finding {id!r}: a range needs the assumptions it is over "
                             "(depends_on)")
        row = {"id": id, "location": location, "quantity": quantity, "unit": unit,
               "ours": val, "ours_lo": lo, "ours_hi": hi, "depends_on": " ".join(deps),
               "used_for": " ".join(used), "outside_domain": outside_domain,
               "explanation": explanation}
        if outside_domain:
            row["explanation"] = f"outside the model's domain: {outside_domain}. " \
                                 + explanation
        self.findings.append(row)
        return row

    # ---- views ----------------------------------------------------------------------------
    def frame(self) -> pd.DataFrame:
        return pd.DataFrame(self.rows, columns=COLUMNS)

    def findings_frame(self) -> pd.DataFrame:
        return pd.DataFrame(self.findings, columns=FINDING_COLUMNS)

    def table(self, ids=None, digits: int = 4, columns=None) -> pd.DataFrame:
        """The rows (or those with the given ids / id prefix) for display, 4 significant
        digits; ``columns`` picks columns (default: all but kind and an empty
        outside_domain)."""
        return _display(self.frame(), ids, digits, columns, "rel_diff")

    def findings_table(self, ids=None, digits: int = 4, columns=None) -> pd.DataFrame:
        """The findings for display (same selection rules as :meth:`table`)."""
        return _display(self.findings_frame(), ids, digits, columns, None)

    def counts(self) -> pd.Series:
        return self.frame()["status"].value_counts().reindex(STATUSES, fill_value=0)

    def summary(self) -> pd.DataFrame:
        """Independent / conditional / calibrated / consistency rows by status, and the
        number of findings (the numbers of REPRODUCTION.md)."""
        return count_table({self.paper: self.frame()},
                           {self.paper: self.findings_frame()})

    def save(self, root: Path | None = None) -> Path | None:
        """Write ``results/claims/<paper>.csv`` (and ``results/findings/<paper>.csv``)
        under make reproduce; otherwise nothing."""
        if not writing_enabled():
            return None
        root = Path(root or repo_root())
        path = root / "results" / "claims" / f"{self.paper}.csv"
        path.parent.mkdir(parents=True, exist_ok=True)
        out = files.write_text(path, round_frame(self.frame(), 6).to_csv(index=False))
        fpath = root / "results" / "findings" / f"{self.paper}.csv"
        if self.findings:
            fpath.parent.mkdir(parents=True, exist_ok=True)
            files.write_text(fpath, round_frame(self.findings_frame(), 6).to_csv(index=False))
        elif fpath.exists():
            fpath.unlink()          # generated output of this notebook: none any more
        return out


def _explain(row) -> str:
    """The explanation, with the range appended when the range makes the verdict flip and
    the domain note first when the model is not valid for the row."""
    text = row["explanation"]
    if row["outside_domain"] and not row["used_for"]:
        text = f"outside the model's domain: {row['outside_domain']}. " + text
    if row["status"] == "not-reproducible" and not row["outside_domain"] \
            and row["ours_lo"] is not None and expected_status(row) == "not-reproducible":
        if isinstance(row["ours_lo"], float):
            tol = row["tolerance"]
            lo, hi = (_shown(row[c], row["unit"]) for c in ("ours_lo", "ours_hi"))
            span = (f"ours {lo:g} to {hi:g} {row['unit']} "
                    f"over the assumptions' plausible range, published {row['published']:g}"
                    f" ± {100 * tol:g} %")
        else:
            span = "the statement holds for some variants of its criterion and assumptions " \
                   "and fails for others"
        text = (text + "; " if text else "") + f"verdict flips inside the range: {span}"
    return text


def _display(df, ids, digits, columns, rel_col):
    if isinstance(ids, str):
        df = df[df["id"].str.startswith(ids)]
    elif ids is not None:
        df = df[df["id"].isin(list(ids))]
    df = df.copy()
    if rel_col:
        # a relative difference is a fraction: below 1e-6 it is round-off, shown as 0
        df[rel_col] = df[rel_col].map(lambda v: 0.0 if v is not None and not pd.isna(v)
                                      and abs(v) < 1e-6 else v)
    if "unit" in df:
        # percentages to 0.01 % (display.round_percent says why)
        pct = df["unit"] == "%"
        for col in ("published", "ours", "ours_lo", "ours_hi"):
            if col in df:
                df.loc[pct, col] = df.loc[pct, col].map(lambda v: _shown(v, "%"))
    if columns is None:
        drop = ["kind"] if "kind" in df else []
        if "outside_domain" in df and not df["outside_domain"].astype(bool).any():
            drop.append("outside_domain")
        columns = [c for c in df.columns if c not in drop]
    return round_frame(df[list(columns)].set_index("id"), digits)


def _shown(v, unit):
    """A number as the ledger shows it: a percentage to 0.01 % (:func:`display.round_percent`),
    anything else to 4 significant figures."""
    v = _value(v)
    if not isinstance(v, float) or not np.isfinite(v):
        return v
    return round_percent(v) if unit == "%" else sig(v)


def _value(v):
    """A cell as the rule reads it: numbers (also numbers read back from a CSV as text) as
    float, everything else as it is."""
    if isinstance(v, str):
        try:
            return float(v)
        except ValueError:
            return v
    return _number(v)


def _number(v):
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, float, np.integer, np.floating)):
        return float(v)
    return v


# --------------------------------------------------------------------------------------------
# counting and the report
def paper_title(paper: str) -> str:
    """The heading of ``paper`` in ``REPRODUCTION.md``: its registry title, else its id."""
    return PAPERS[paper].title if paper in PAPERS else paper


def _split(df: pd.DataFrame):
    deps = df["depends_on"].map(lambda v: bool(assumptions.split_ids(v)))
    kind = df["kind"].fillna("result") if "kind" in df else pd.Series("result", df.index)
    calibrated = df["status"] == "calibrated"
    result = (kind == "result") & ~calibrated
    return {"independent": df[result & ~deps], "conditional": df[result & deps],
            "calibrated": df[calibrated], "consistency": df[(kind == "consistency")
                                                          & ~calibrated]}


COUNT_STATUSES = ("reproduced", "differs", "not-reproducible")


def count_table(claims: dict, findings: dict | None = None) -> pd.DataFrame:
    """One row per paper: total claims, independent and conditional rows by status
    (reproduced / differs / not-reproducible), calibrated rows, consistency checks of the
    paper's own numbers by status, and findings."""
    findings = findings or {}
    rows = {}
    for paper, df in claims.items():
        parts = _split(df)
        row = {"claims": len(df)}
        for part in ("independent", "conditional", "consistency"):
            vc = parts[part]["status"].value_counts()
            for s in COUNT_STATUSES:
                row[(part, s)] = int(vc.get(s, 0))
        row["calibrated"] = len(parts["calibrated"])
        f = findings.get(paper)
        row["findings"] = 0 if f is None else len(f)
        rows[paper] = row
    out = pd.DataFrame.from_dict(rows, orient="index")
    out.index.name = "paper"
    return out


def count_text(row) -> str:
    """The README's claims column for one paper: ``independent r/d/n · conditional r/d/n ·
    calibrated · consistency r/d/n · findings``."""
    def trio(part):
        return "/".join(str(int(row[(part, s)])) for s in COUNT_STATUSES)
    return (f"{trio('independent')} · {trio('conditional')} · {int(row['calibrated'])} · "
            f"{trio('consistency')} · {int(row['findings'])}")


def _read_dir(root: Path, sub: str) -> dict:
    out = {}
    for f in sorted((root / "results" / sub).glob("*.csv")):
        out[f.stem] = pd.read_csv(f, keep_default_na=False, na_values=[""])
    return out


def _md_cell(v) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    if isinstance(v, float):
        return f"{sig(v):g}"
    return str(v).replace("|", "\\|").replace("\n", " ")


REPORT_COLUMNS = ["id", "location", "quantity", "unit", "published", "ours", "ours_lo",
                  "ours_hi", "rel_diff", "tolerance", "status", "depends_on", "used_for",
                  "explanation"]
REPORT_FINDING_COLUMNS = ["id", "location", "quantity", "unit", "ours", "ours_lo", "ours_hi",
                          "depends_on", "used_for", "explanation"]


def _md_table(df, columns) -> list:
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    for _, row in df.iterrows():
        lines.append("| " + " | ".join(_md_cell(row[c]) for c in columns) + " |")
    return lines


def build_report(root: Path | None = None) -> str:
    """Text of ``REPRODUCTION.md`` from ``results/claims/*.csv`` and
    ``results/findings/*.csv`` (deterministic)."""
    root = Path(root or repo_root())
    claims, findings = _read_dir(root, "claims"), _read_dir(root, "findings")
    counts = count_table(claims, findings)
    head = ["paper", "claims", "independent: reproduced / differs / not-reproducible",
            "conditional: reproduced / differs / not-reproducible", "calibrated",
            "consistency checks: reproduced / differs / not-reproducible", "findings"]
    lines = ["# Reproduction report", "",
             "Generated by `python -m bumplib.ledger` from `results/claims/*.csv` and "
             "`results/findings/*.csv` (written by the notebooks during `make reproduce`). "
             "Do not edit by hand; a test keeps it equal to the CSVs.", "",
             "Status: **reproduced** — our value lies within the tolerance over the whole "
             "plausible range of every assumption the row rests on; **differs** — outside it "
             "over the whole range (reason given); **not-reproducible** — the verdict flips "
             "inside that range (range given), the model leaves its domain (e.g. a wheel "
             "lifts off), an input is missing or the paper contradicts itself; "
             "**calibrated** — the row was used to choose or fit an assumption (`used_for`), "
             "so it checks nothing.", "",
             "**Independent** rows rest on no assumption; **conditional** rows rest on the "
             "assumptions in `depends_on` (ids of `data/assumptions/<paper>.csv`), and "
             "`ours_lo`…`ours_hi` is our value over their plausible ranges. **Consistency "
             "checks** test the paper's own numbers or algebra against each other (no model "
             "of ours). **Findings** are results of ours that the paper does not claim; they "
             "are listed under their own heading and counted apart.", "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for paper, r in counts.iterrows():
        trio = {part: " / ".join(str(int(r[(part, s)])) for s in COUNT_STATUSES)
                for part in ("independent", "conditional", "consistency")}
        lines.append(f"| {paper} | {int(r['claims'])} | {trio['independent']} | "
                     f"{trio['conditional']} | {int(r['calibrated'])} | "
                     f"{trio['consistency']} | {int(r['findings'])} |")
    for paper, df in claims.items():
        lines += ["", f"## {paper_title(paper)}", ""] + _md_table(df, REPORT_COLUMNS)
    if findings:
        lines += ["", "# Findings (not claims of the papers)", "",
                  "What the notebooks found that the papers do not state: no published value, "
                  "so no status; the range is over the same assumptions as for claims."]
        for paper, df in findings.items():
            lines += ["", f"## Findings: {paper_title(paper)}", ""] \
                + _md_table(df, REPORT_FINDING_COLUMNS)
    return "\n".join(lines) + "\n"


def write_report(root: Path | None = None) -> Path:
    root = Path(root or repo_root())
    return files.write_text(root / "REPRODUCTION.md", build_report(root))


__all__ = ["COLUMNS", "COUNT_STATUSES", "FINDING_COLUMNS", "KINDS", "Ledger", "STATUSES",
           "WRITE_ENV", "build_report", "count_table", "count_text", "expected_status",
           "paper_title", "range_verdict", "status_problem", "writing_enabled",
           "write_report"]


if __name__ == "__main__":
    print(f"wrote {write_report()}")
