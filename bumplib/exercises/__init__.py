"""Exercises that check themselves.

Every exercise of the notebooks is registered here with an id ``"<notebook>.<n>"`` (``"00.3"``:
the primer's third), a difficulty (1-3 stars), the kind of answer (a number with a unit, a whole
number, one of a few choices, yes/no) and a hint.  A notebook asks

    bl.exercises.check("00.3", answer_3, model=model, bump=bump)

and gets one of four verdicts, shown in the cell: **correct**, **close** (within the wider
tolerance: a rounding or a reading off a plot), **wrong** (with the hint) or **not answered
yet** (the answer is ``...`` or None, as the student edition leaves it).  The verdict never
shows the expected answer.

Why the checker is given the model and the parameters: the expected answer is computed, not
stored — by the exercise's own function from what the notebook passes in — so it follows a
changed parameter in a "try it" cell (a student who changes the bump height still gets
"correct" for the right reasoning).  :func:`needs` says what an exercise wants.

The exercises of each notebook live in a module of this package (``primer``, ``iso2631``,
``viet_dung_2025``, ...); each module also gives ``example_context()``, the context of the
published parameter set, which the tests use to show that every checker can say "wrong".
"""
from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field
from importlib import import_module
from numbers import Integral, Real
from typing import Any, Callable

import numpy as np

__all__ = ["CLOSE", "CORRECT", "Exercise", "NOT_ANSWERED", "Result", "WRONG", "catalogue",
           "check", "example_context", "exercise", "get", "needs", "open_exercise",
           "unanswered"]

CORRECT, CLOSE, WRONG, NOT_ANSWERED = "correct", "close", "wrong", "not answered yet"
KINDS = ("number", "integer", "choice", "bool")
STARS = {1: "★", 2: "★★", 3: "★★★"}

#: notebook prefix -> module of this package holding its exercises
MODULES = {"00": "primer", "01": "viet_dung_2025", "02": "comsol_full_car",
           "03": "skoda_half_car", "04": "atepor_2020", "05": "singh_2023", "06": "iso2631"}

_REGISTRY: dict[str, "Exercise"] = {}


@dataclass(frozen=True)
class Exercise:
    """One exercise: how its expected answer is computed and how an answer is judged.

    ``expected(**context)`` returns the expected answer for the notebook's current model and
    parameters.  Numbers are ``correct`` within ``rtol`` (relative) or ``atol`` (absolute,
    for answers near zero) and ``close`` within ``close`` times that; whole numbers are
    correct when equal and close within ``close_by``; choices compare case- and
    space-insensitively; yes/no accepts True/False or "yes"/"no".
    """

    id: str
    title: str
    level: int
    kind: str
    expected: Callable[..., Any] | None
    hint: str
    unit: str = ""
    rtol: float = 0.01
    atol: float = 0.0
    close: float = 5.0
    close_by: int = 1
    choices: tuple[str, ...] = ()
    is_open: bool = False

    @property
    def notebook(self) -> str:
        return self.id.split(".")[0]

    @property
    def stars(self) -> str:
        return STARS[self.level]

    def judge(self, answer, expected) -> tuple[str, str]:
        """(verdict, message) for ``answer`` against ``expected``; never names ``expected``."""
        if self.kind == "number":
            return self._judge_number(answer, expected)
        if self.kind == "integer":
            return self._judge_integer(answer, expected)
        if self.kind == "choice":
            given = _normalise(answer)
            if given not in {_normalise(c) for c in self.choices}:
                return WRONG, f"answer one of {list(self.choices)} (got {answer!r})"
            return (CORRECT, "") if given == _normalise(expected) else (WRONG, self.hint)
        given = _as_bool(answer)
        if given is None:
            return WRONG, f"answer True or False (got {answer!r})"
        return (CORRECT, "") if given == bool(expected) else (WRONG, self.hint)

    def _judge_number(self, answer, expected):
        value = _as_float(answer)
        if value is None:
            return WRONG, f"answer a number{self._in_unit()} (got {type(answer).__name__})"
        err = abs(value - expected)
        scale = max(self.rtol * abs(expected), self.atol)
        if err <= scale:
            return CORRECT, ""
        if err <= self.close * scale:
            return CLOSE, (f"within {self._band(self.close * scale, expected)} but not "
                           f"{self._band(scale, expected)}: check rounding, the unit"
                           f"{self._in_unit()} or the record you read it from")
        return WRONG, self.hint

    def _judge_integer(self, answer, expected):
        value = _as_float(answer)
        if value is None or value != int(value):
            return WRONG, f"answer a whole number{self._in_unit()} (got {answer!r})"
        if int(value) == int(expected):
            return CORRECT, ""
        if abs(int(value) - int(expected)) <= self.close_by:
            return CLOSE, f"off by at most {self.close_by}{self._in_unit()}: look at the neighbours"
        return WRONG, self.hint

    def _in_unit(self):
        return f" in {self.unit}" if self.unit else ""

    def _band(self, width, expected):
        if expected != 0 and self.rtol * abs(expected) >= self.atol:      # a relative band
            return f"{100 * width / abs(expected):.2g} %"
        return f"{width:.2g}{' ' + self.unit if self.unit else ''}"


@dataclass(frozen=True)
class Result:
    """The verdict of one :func:`check`; shown as one line (text) or in colour (HTML)."""

    id: str
    verdict: str
    message: str = ""
    stars: str = field(default="", repr=False)

    @property
    def correct(self) -> bool:
        return self.verdict == CORRECT

    def __str__(self):
        mark = {CORRECT: "✔", CLOSE: "≈", WRONG: "✘", NOT_ANSWERED: "…"}[self.verdict]
        text = f"{mark} Exercise {self.id}: {self.verdict}"
        return f"{text} — {self.message}" if self.message else text

    def __repr__(self):           # what a notebook cell shows as text (and nbval compares)
        return str(self)

    def _repr_html_(self):
        colour = {CORRECT: "#1a7f37", CLOSE: "#9a6700", WRONG: "#cf222e",
                  NOT_ANSWERED: "#57606a"}[self.verdict]
        import html
        return (f'<div class="bumplib-exercise" data-verdict="{self.verdict}" '
                f'style="color:{colour}">{html.escape(str(self))}</div>')


def exercise(id: str, title: str, *, level: int, kind: str, hint: str, **options):
    """Decorator registering ``expected(**context)`` as exercise ``id``."""
    if kind not in KINDS:
        raise ValueError(f"exercise {id}: kind {kind!r} is not one of {KINDS}")
    if level not in STARS:
        raise ValueError(f"exercise {id}: level {level} is not 1, 2 or 3")
    if kind == "choice" and not options.get("choices"):
        raise ValueError(f"exercise {id}: a choice needs choices=(...)")

    def register(fn):
        _add(Exercise(id, title, level, kind, fn, hint, **options))
        return fn
    return register


def open_exercise(id: str, title: str, *, level: int, hint: str = ""):
    """Register an open exercise (no single answer, so no checker): listed in the catalogue
    and the course guide, marked "open"."""
    _add(Exercise(id, title, level, "choice", None, hint, is_open=True))


def _add(ex: Exercise):
    if ex.id in _REGISTRY and _REGISTRY[ex.id].title != ex.title:
        raise ValueError(f"exercise id {ex.id} is registered twice")
    _REGISTRY[ex.id] = ex


def _load(prefix: str | None = None):
    for key, module in MODULES.items():
        if prefix is None or key == prefix:
            import_module(f"{__name__}.{module}")


def get(id: str) -> Exercise:
    """The registered exercise ``id`` (a clear error listing the ids otherwise)."""
    prefix = str(id).split(".")[0]
    if prefix not in MODULES:
        raise KeyError(f"no exercise {id!r}: ids start with one of {sorted(MODULES)} "
                       "(the notebook number), e.g. '00.3'")
    _load(prefix)
    try:
        return _REGISTRY[id]
    except KeyError:
        ids = sorted(k for k in _REGISTRY if k.startswith(prefix + "."))
        raise KeyError(f"no exercise {id!r}; notebook {prefix} has {ids}") from None


def needs(id: str) -> list[str]:
    """The context names exercise ``id``'s checker needs (``check(id, answer, **context)``)."""
    ex = get(id)
    if ex.expected is None:
        return []
    return [n for n, par in inspect.signature(ex.expected).parameters.items()
            if par.default is inspect.Parameter.empty]      # defaults are the exercise's own


def unanswered(answer) -> bool:
    """True for the student edition's placeholder ``...`` and for None."""
    return answer is Ellipsis or answer is None


def check(id: str, answer, **context) -> Result:
    """Judge ``answer`` to exercise ``id``: correct / close / wrong (with a hint) / not
    answered yet.  ``context`` is what the exercise's expected answer is computed from (the
    notebook's model, parameter set, bump, ...; :func:`needs` lists it)."""
    ex = get(id)
    if ex.is_open:
        raise ValueError(f"exercise {id} is open (no single answer): it has no checker")
    if unanswered(answer):
        return Result(id, NOT_ANSWERED, "replace the ... with your answer and run the cell",
                      ex.stars)
    wanted = needs(id)
    missing = [n for n in wanted if n not in context]
    extra = sorted(set(context) - set(wanted))
    if missing or extra:
        raise TypeError(f"check({id!r}, answer, ...) takes the context "
                        f"{', '.join(f'{n}=' for n in wanted) or 'nothing'}"
                        + (f"; missing {missing}" if missing else "")
                        + (f"; unexpected {extra}" if extra else ""))
    verdict, message = ex.judge(answer, ex.expected(**context))
    return Result(id, verdict, message, ex.stars)


def catalogue(prefix: str | None = None):
    """Every registered exercise (or one notebook's) as a DataFrame: id, level, kind, unit,
    title, checker context (``open`` for open exercises)."""
    import pandas as pd

    _load(prefix)
    rows = [{"id": ex.id, "level": ex.stars, "kind": "open" if ex.is_open else ex.kind,
             "unit": ex.unit, "title": ex.title,
             "context": "" if ex.is_open else ", ".join(needs(ex.id))}
            for key, ex in sorted(_REGISTRY.items(), key=lambda kv: _order(kv[0]))
            if prefix is None or ex.notebook == prefix]
    return pd.DataFrame(rows)


def example_context(id: str) -> dict:
    """The context of exercise ``id`` for the published parameters (the module's
    ``example_context()``), for tests and for trying a checker outside its notebook."""
    ex = get(id)
    module = import_module(f"{__name__}.{MODULES[ex.notebook]}")
    ctx = module.example_context()
    return {n: ctx[n] for n in needs(id)}


def _order(id):
    head, _, tail = id.partition(".")
    return (head, int(tail) if tail.isdigit() else math.inf, tail)


def _normalise(text) -> str:
    return " ".join(str(text).lower().split())


def _as_float(x):
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (Real, np.floating, np.integer)):
        if hasattr(x, "item") and getattr(x, "size", 2) == 1:       # a 1-element array
            return _as_float(x.item())
        return None
    v = float(x)
    return v if math.isfinite(v) else None


def _as_bool(x):
    if isinstance(x, (bool, np.bool_)):
        return bool(x)
    if isinstance(x, str) and _normalise(x) in ("yes", "no", "true", "false"):
        return _normalise(x) in ("yes", "true")
    if isinstance(x, Integral) and x in (0, 1):
        return bool(x)
    return None
