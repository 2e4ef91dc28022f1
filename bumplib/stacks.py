"""Model stacks: one symbolic system for many parameter sets, as stacked arrays.

A parameter sweep runs B variants of one vehicle at once.  :func:`model_stack` evaluates the
model's own lambdified system (:func:`bumplib.numeric.numeric_arrays`, the same function
:func:`bumplib.numeric.from_system` calls for one set) once with arrays of parameter values
and returns a :class:`ModelStack`: the attributes of a :class:`~bumplib.numeric.LinearModel`
with a leading batch axis, so :mod:`bumplib.discretisation` and
:class:`~bumplib.scan_plan.ScanPlan` treat it like one model — no B LinearModel objects are
built.  :func:`check_stack` checks every set before any work (what ``from_system`` checks
for one); :func:`simulate_models` drives all models over one road.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import Sequence

import numpy as np
import pandas as pd

from . import plausibility as pl
from .discretisation import requested_columns
from .grid_road import GridRoad
from .numeric import (
    OUTPUT_GROUPS,
    Output,
    ParameterError,
    check_parameters,
    frozen,
    numeric_arrays,
    parameter_kinds,
)
from .scan import scan_outputs, shifted_state
from .scan_plan import ScanPlan

#: block length of the scan over a stack (one road, many models)
STACK_BLOCK = 32


class ModelStack:
    """B linear models of one symbolic system, one per parameter set (read-only arrays).

    ``M``, ``C``, ``K`` (B, n, n), ``B_r``, ``B_rdot`` (B, n, m), ``gravity`` (B, n);
    ``coordinates``, ``inputs``, ``name``, ``system``; ``params``: the B parameter sets, a
    DataFrame with one column per parameter of the system; ``outputs``: name ->
    :class:`~bumplib.numeric.Output` with rows (B, ·) and the static offsets (B,).
    Build it with :func:`model_stack`.
    """

    def __init__(self, system, params: pd.DataFrame, arrays: Mapping, outputs: Mapping,
                 name: str = ""):
        for key in ("M", "C", "K", "B_r", "B_rdot"):
            setattr(self, key, frozen(arrays[key]))
        try:
            np.linalg.cholesky(self.M)
        except np.linalg.LinAlgError:
            raise ValueError("a mass matrix of the stack is not positive definite") from None
        self.gravity = frozen(arrays["G"].reshape(len(params), -1))
        self.system, self.params, self.name = system, params, name or system.name
        self.coordinates = list(system.coordinate_names)
        self.inputs = list(system.input_names)
        self.tyre_forces = dict(system.tyre_forces)
        self._cache = {}
        q0 = self.static_deflection() if outputs else None
        self.outputs = MappingProxyType({
            key: Output(rows, np.einsum("bn,bn->b", rows["q"], q0))
            for key, rows in outputs.items()})

    def __len__(self):
        return self.M.shape[0]

    def __repr__(self):
        return (f"ModelStack({self.name!r}: {len(self)} parameter sets, "
                f"{len(self.coordinates)} coordinates)")

    def cached(self, key, build):
        """``build()`` computed once per stack and key (discretisations, scan plans)."""
        hit = self._cache.get(key)
        if hit is None:
            hit = self._cache[key] = build()
        return hit

    def solve_mass(self, Y) -> np.ndarray:
        """``M⁻¹ Y`` for every model (Y (B, n, k))."""
        return np.linalg.solve(self.M, Y)

    def static_deflection(self) -> np.ndarray:
        """``q0 = K⁻¹ G`` of every set (B, n); a singular K raises ParameterError (case)."""
        try:
            return np.linalg.solve(self.K, self.gravity[..., None])[..., 0]
        except np.linalg.LinAlgError:
            self.check_static_equilibrium()
            raise

    def _eigenvalues(self):
        """ω² of ``K φ = ω² M φ`` per set (B, n), ascending."""
        def find():
            Kt, _ = pl.mass_scaled(self.M, self.K)
            return np.linalg.eigvalsh(0.5 * (Kt + np.swapaxes(Kt, -1, -2)))
        return self.cached("eigenvalues", find)

    def natural_frequencies_hz(self) -> np.ndarray:
        """Undamped natural frequencies of every set (B, n), ascending, in Hz."""
        return np.sqrt(np.clip(self._eigenvalues(), 0.0, None)) / (2 * math.pi)

    def dominant(self, i: int, j: int) -> str:
        """The coordinate(s) dominating mode j of set i (:func:`plausibility.dominant`)."""
        f, phi = pl.mode_frequencies(self.M[i], self.K[i])
        return pl.dominant(f, phi, self.M[i], j, self.coordinates)

    def fastest_mode(self) -> tuple[float, str]:
        """``(Hz, dominant coordinate)`` of the highest natural frequency of any set."""
        f = self.natural_frequencies_hz()
        i = int(np.argmax(f[:, -1]))
        return float(f[i, -1]), self.dominant(i, f.shape[1] - 1)

    def check_static_equilibrium(self) -> None:
        """Raise :class:`ParameterError` naming the first set whose stiffness matrix is
        singular (no static equilibrium under gravity)."""
        w2 = self._eigenvalues()
        singular = w2[:, 0] <= pl.SINGULAR_RTOL * np.abs(w2).max(axis=1)
        if singular.any():
            i = int(np.argmax(singular))
            names = list(self.params.columns)
            pl.check_static_equilibrium(
                self.M[i], self.K[i], self.coordinates, f"{self.name}: case {i}",
                pl.parameter_hints(names, parameter_kinds(self.system),
                                   self.params.iloc[i].to_numpy(float)))


def _sets_frame(param_sets) -> pd.DataFrame:
    """Parameter sets as a DataFrame: a DataFrame, a mapping of columns, or mappings."""
    if isinstance(param_sets, pd.DataFrame):
        return param_sets.reset_index(drop=True)
    if isinstance(param_sets, Mapping):
        return pd.DataFrame({k: np.atleast_1d(v) for k, v in param_sets.items()})
    return pd.DataFrame([dict(p) for p in param_sets])


def no_system_message(model) -> str:
    """Why a model without a symbolic system cannot take other parameter values."""
    return (f"{model.name or 'this model'} has no symbolic system to take other parameter "
            "values from (it was built from matrices, or changed with replace()); build it "
            "from its system, e.g. bl.models.quarter_car.build(params), to sweep parameters")


def model_stack(model, param_sets, outputs: Sequence[str] | None = None) -> ModelStack:
    """The model for many parameter sets: a :class:`ModelStack`.

    ``model``: a :class:`~bumplib.numeric.LinearModel` built from a symbolic system
    (``model.system``); ``param_sets``: a DataFrame with one column per changed parameter
    (or a mapping of such columns, or a list of mappings), one row per set — parameters
    not given keep the model's values (``model.params``).  ``outputs``: the named outputs
    to keep (default all); outputs added to the model with ``add_output`` keep their rows
    in every set.  One call of the lambdified system for all sets.
    """
    system = model.system
    if system is None:
        raise ValueError(no_system_message(model))
    names = [s.name for s in system.parameters]
    frame = _sets_frame(param_sets)
    if len(frame) == 0:
        raise ValueError("no parameter sets")
    unknown = [c for c in frame.columns if c not in names]
    if unknown:
        raise ParameterError(f"{system.name}: unknown parameter(s) {unknown} (the model uses "
                             f"{names})")
    missing = [n for n in names if n not in frame and (model.params is None
                                                       or n not in model.params)]
    if missing:
        raise ParameterError(f"{system.name}: missing parameter(s) {missing}; needed: {names}")
    B = len(frame)
    columns = {}
    for n in names:
        try:
            columns[n] = frame[n].to_numpy(float) if n in frame else \
                np.full(B, float(model.params[n]))
        except (TypeError, ValueError):
            raise ParameterError(f"parameter {n!r} of the sets is not a number") from None
    sets = pd.DataFrame(columns)
    table = sets.to_numpy()
    kinds = parameter_kinds(system)
    bad = ~np.isfinite(table)
    for i, n in enumerate(names):
        if kinds.get(n) in ("mass", "inertia"):
            bad[:, i] |= table[:, i] <= 0
        elif kinds.get(n) in ("stiffness", "damping"):
            bad[:, i] |= table[:, i] < 0
    if bad.any():
        r, i = np.argwhere(bad)[0]
        check_parameters(system, dict(zip(names, table[r])), warn=False)   # the message
        raise ParameterError(f"parameter {names[i]!r} = {table[r, i]} of set {r} is invalid")
    arrays = numeric_arrays(system, table)
    n, m = len(system.coordinate_names), len(system.input_names)
    sizes = {"q": n, "q_dot": n, "q_ddot": n, "r": m, "r_dot": m}
    wanted = list(model.outputs) if outputs is None else \
        [o for o in outputs if o in model.outputs]
    rows = {}
    for name in wanted:
        if name in system.outputs:          # rows follow the parameters
            rows[name] = {g: arrays[(name, g)].reshape(B, sizes[g]) for g in OUTPUT_GROUPS}
        else:                               # added with add_output: the same in every set
            rows[name] = {g: np.broadcast_to(r, (B,) + r.shape)
                          for g, r in model.outputs[name].rows.items()}
    return ModelStack(system, sets, {k: np.ascontiguousarray(v) for k, v in arrays.items()
                                     if isinstance(k, str)}, rows, model.name)


def check_stack(stack: ModelStack, dt: float) -> None:
    """Before any work, for all parameter sets at once (what :func:`from_system` checks for
    one): values outside the ranges of road vehicles and natural frequencies outside
    0.3–100 Hz (one :class:`PlausibilityWarning` each, counting the sets), a singular
    stiffness matrix (:class:`ParameterError`, naming the case) and the time step against
    the fastest mode of any set (:class:`~bumplib.simulation.TimeStepWarning`).  About 15 ms
    per 1000 sets of an 8-DoF car."""
    from .simulation import check_time_step

    name, sets = stack.name, stack.params
    pl.warn_values(list(sets.columns), parameter_kinds(stack.system), sets.to_numpy(),
                   f"{name}: ")
    stack.check_static_equilibrium()
    freqs = stack.natural_frequencies_hz()
    lo, hi = pl.FREQUENCY_RANGE_HZ
    for side, bad in (("low", freqs < lo), ("high", freqs > hi)):
        rows = np.flatnonzero(bad.any(axis=1))
        if rows.size:
            i = rows[0]
            j = int(np.flatnonzero(bad[i])[0 if side == "low" else -1])
            where = f"{name}: in {rows.size} of {len(sets)} parameter sets (e.g. case {i}) a "
            pl.warn_outside(pl.frequency_messages([freqs[i, j]], [stack.dominant(i, j)],
                                                  where)[0])
    check_time_step(stack, dt)


def simulate_models(stack: ModelStack, road: GridRoad, outputs: Sequence[str], x0=None,
                    models=None) -> np.ndarray:
    """Columns (B, N+1, p) for the models of a stack driven by one road (a GridRoad of
    batch size 1); ``models``: an index array to run only some of them."""
    if road.shape[0] != 1:
        raise ValueError("simulate_models takes ONE road (a GridRoad of batch size 1)")
    plan = ScanPlan.for_model(stack, road.dt, requested_columns(stack, outputs),
                              block=STACK_BLOCK)
    if models is not None:
        plan = plan.take(np.asarray(models))
    return scan_outputs(plan, road, shifted_state(plan, road, x0, len(stack.coordinates)))


__all__ = ["STACK_BLOCK", "ModelStack", "check_stack", "model_stack", "no_system_message",
           "simulate_models"]
