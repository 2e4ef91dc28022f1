"""Numeric models: ``LinearModel`` (M, C, K, B_r, B_rdot as numpy) and ``NonlinearModel``.

Symbolic systems are lambdified once (``cse=True``, :func:`lambdified`) and cached per
system, so building a model for a new parameter set costs one call of the generated
function — with numbers for one model (:func:`from_system`) or with arrays of values for a
stack of models (:func:`bumplib.stacks.model_stack`); :func:`numeric_arrays` is that call.
A model built from a system keeps it (``model.system``) and its parameter set
(``model.params``), so a parameter sweep needs nothing else.

A :class:`LinearModel` is immutable: its matrices are read-only, so what the simulator
caches for it (discretisations, scan plans) can never go stale.  Change a parameter by
building a new model (``build(params.replace(k_s=...))``) or a matrix with
:meth:`LinearModel.replace`.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

import numpy as np
import pandas as pd
import scipy.linalg as sla

from . import plausibility
from .discretisation import state_matrix
from .plausibility import ParameterError, PlausibilityWarning  # noqa: F401 (public here)

OUTPUT_GROUPS = ("q", "q_dot", "q_ddot", "r", "r_dot")

#: what a LinearModel's read-only arrays say when someone tries to change them
REBUILD_HINT = ("a LinearModel is immutable (simulations cache its discretisation). To "
                "change a parameter, build a new model from the changed parameter set, e.g. "
                "bl.models.quarter_car.build(p.replace(k_s=2 * p['k_s'])); to change a "
                "matrix itself, model.replace(K=new_K) returns a new model")


class ModelArray(np.ndarray):
    """A read-only array of a :class:`LinearModel`: changing it in place raises a
    ``ValueError`` that says how to get a changed model (:data:`REBUILD_HINT`).

    Anything computed from it (``2 * m.K``, ``np.linalg.solve(m.K, g)``, ``m.K.copy()``
    aside) is a plain, writable numpy array.
    """

    def __array_ufunc__(self, ufunc, method, *inputs, out=None, **kwargs):
        if out is not None:
            if any(isinstance(o, ModelArray) and not o.flags.writeable for o in out):
                raise ValueError(f"cannot change a model matrix in place: {REBUILD_HINT}")
            kwargs["out"] = tuple(o.view(np.ndarray) if isinstance(o, ModelArray) else o
                                  for o in out)
        inputs = tuple(a.view(np.ndarray) if isinstance(a, ModelArray) else a
                       for a in inputs)
        return getattr(ufunc, method)(*inputs, **kwargs)

    def __array_wrap__(self, array, context=None, return_scalar=False):
        array = array.view(np.ndarray)
        return array[()] if return_scalar else array

    def __setitem__(self, key, value):
        if not self.flags.writeable:
            raise ValueError(f"cannot change a model matrix in place: {REBUILD_HINT}")
        super().__setitem__(key, value)


def frozen(a) -> ModelArray:
    """A read-only float copy of ``a`` (see :class:`ModelArray`)."""
    out = np.array(a, dtype=float).view(ModelArray)
    out.flags.writeable = False
    return out


@dataclass(frozen=True)
class Output:
    """A linear output ``y = Σ_g rows[g] · g`` over q, q̇, q̈, r, ṙ, plus a static offset.

    Immutable: ``rows`` is a read-only mapping of read-only arrays.
    """

    rows: Mapping
    static: float = 0.0
    unit: str = ""

    def __post_init__(self):
        object.__setattr__(self, "rows", MappingProxyType(
            {g: r if isinstance(r, ModelArray) and not r.flags.writeable else frozen(r)
             for g, r in self.rows.items()}))

    def __reduce__(self):          # MappingProxyType does not pickle
        return (Output, (dict(self.rows), self.static, self.unit))


class LinearModel:
    """``M q̈ + C q̇ + K q = B_r r + B_rdot ṙ`` with named coordinates, inputs and outputs.

    Parameters
    ----------
    M, C, K : array (n, n)
        Mass, damping and stiffness matrices (SI). M must be symmetric positive definite.
    B_r, B_rdot : array (n, m)
        Road displacement and road velocity input matrices.
    coordinates : list of n str;  inputs : list of m str
    outputs : mapping name -> Output or dict of rows, optional
    gravity : array (n,), optional
        Generalised gravity force G; the static state is ``q0 = K⁻¹ G`` and tyre-force
        outputs get their static preload from it.
    tyre_forces : mapping input -> output name, optional
        Dynamic tyre force outputs (compression positive) checked for lift-off in simulate.
    input_positions : mapping input -> (distance behind the front axle [m], side)
        Where each tyre contact is, for :func:`bumplib.roads.wheel_inputs`.
    name : str
    params : mapping, optional
        The parameter set the matrices were computed from.
    system : LagrangianSystem, optional
        The symbolic system they were computed from (with ``params``): what
        :func:`bumplib.sweep` re-evaluates for other parameter values.

    Build it from numpy matrices directly (a textbook model needs no SymPy) or from a
    symbolic system with :func:`from_system` (which sets ``params`` and ``system``).

    The model is immutable: M, C, K, B_r, B_rdot, gravity and the output rows are read-only
    arrays (:class:`ModelArray`) that cannot be reassigned either (nor ``params`` and
    ``system``), so ``m.K *= 2`` raises a ``ValueError`` instead of leaving the simulator's
    cached discretisation stale.  To
    change a parameter of a model built from a parameter set, rebuild it
    (``bl.models.quarter_car.build(p.replace(k_s=3e4))``: outputs such as tyre forces
    follow the new values); to change a matrix itself, :meth:`replace` returns a new model.
    :meth:`add_output` is the one change allowed in place (it adds a column and drops the
    cached plans).
    """

    #: arrays fixed at construction (read-only; reassigning raises)
    FROZEN = ("M", "C", "K", "B_r", "B_rdot", "gravity")

    def __init__(self, M, C, K, B_r, B_rdot=None, coordinates=None, inputs=None,
                 outputs=None, gravity=None, tyre_forces=None, input_positions=None,
                 name: str = "", params=None, system=None):
        M, C, K = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (M, C, K))
        n = M.shape[0]
        B_r = np.asarray(B_r, dtype=float).reshape(n, -1)
        m = B_r.shape[1]
        B_rdot = np.zeros((n, m)) if B_rdot is None else np.asarray(B_rdot, float).reshape(n, m)
        for label, a, shape in (("M", M, (n, n)), ("C", C, (n, n)), ("K", K, (n, n)),
                                ("B_r", B_r, (n, m)), ("B_rdot", B_rdot, (n, m))):
            if a.shape != shape:
                raise ValueError(f"{label} has shape {a.shape}; expected {shape}")
            if not np.all(np.isfinite(a)):
                raise ValueError(f"{label} contains NaN or inf; check the parameters")
        if not np.allclose(M, M.T, rtol=1e-10, atol=0):
            raise ValueError("M is not symmetric")
        try:
            self._chol = sla.cho_factor(M)
        except sla.LinAlgError:
            raise ValueError("M is not positive definite: a mass or inertia is zero or "
                             "negative") from None
        for label, a in (("M", M), ("C", C), ("K", K), ("B_r", B_r), ("B_rdot", B_rdot)):
            object.__setattr__(self, label, frozen(a))
        self._cache = {}
        self._outputs: dict[str, Output] = {}
        self.coordinates = list(coordinates or [f"q{i}" for i in range(n)])
        self.inputs = list(inputs or [f"r{j}" for j in range(m)])
        if len(self.coordinates) != n or len(self.inputs) != m:
            raise ValueError(f"{len(self.coordinates)} coordinate names for {n} coordinates "
                             f"or {len(self.inputs)} input names for {m} inputs")
        self.name = name
        object.__setattr__(self, "params", params)
        object.__setattr__(self, "system", system)
        G = None if gravity is None else frozen(np.asarray(gravity, float).reshape(n))
        object.__setattr__(self, "gravity", G)
        if G is not None:      # q0 = K⁻¹ G must exist (numpy's bare LinAlgError otherwise)
            plausibility.check_static_equilibrium(M, K, self.coordinates, name)
        self.tyre_forces = dict(tyre_forces or {})
        self.input_positions = dict(input_positions or {})
        for key, out in (outputs or {}).items():
            self.add_output(key, **(out.rows if isinstance(out, Output) else out),
                            unit=getattr(out, "unit", ""))
        missing = [o for o in self.tyre_forces.values() if o not in self.outputs]
        if missing:
            raise ValueError(f"tyre force output(s) {missing} are not defined outputs")

    # -- outputs -----------------------------------------------------------------------------
    def add_output(self, name, q=None, q_dot=None, q_ddot=None, r=None, r_dot=None, unit=""):
        """Add ``y = q·q + q_dot·q̇ + q_ddot·q̈ + r·r + r_dot·ṙ`` (rows; omitted = 0)."""
        n, m = len(self.coordinates), len(self.inputs)
        sizes = {"q": n, "q_dot": n, "q_ddot": n, "r": m, "r_dot": m}
        given = {"q": q, "q_dot": q_dot, "q_ddot": q_ddot, "r": r, "r_dot": r_dot}
        rows = {}
        for g, v in given.items():
            row = np.zeros(sizes[g]) if v is None else np.asarray(v, float).reshape(-1)
            if row.shape != (sizes[g],):
                raise ValueError(f"output {name!r}: row {g} has {row.size} entries, "
                                 f"expected {sizes[g]}")
            rows[g] = row
        static = 0.0
        if self.gravity is not None:
            static = float(rows["q"] @ self.static_deflection())
        self._outputs[name] = Output(rows, static, unit)
        self._cache.clear()          # plans hold the rows of the columns they compute
        return self

    @property
    def outputs(self) -> Mapping[str, Output]:
        """Named outputs, name -> :class:`Output` (read-only; add with :meth:`add_output`)."""
        return MappingProxyType(self._outputs)

    def replace(self, **changes) -> "LinearModel":
        """A new model with some constructor arguments changed (this one is unchanged).

        ``m.replace(K=2 * m.K)``, ``m.replace(C=C_new, name="stiffer dampers")``.  Accepts
        M, C, K, B_r, B_rdot, gravity, coordinates, inputs, tyre_forces, input_positions,
        name, params and system.  Named outputs keep their rows (static offsets are
        recomputed): rows are not derived from the matrices, so a tyre force ``k_t (r −
        z_u)`` keeps the old k_t when K changes.  ``params`` and ``system`` become None
        unless given (or only ``name`` changes), because the changed model no longer
        follows from them.  For a model built from a parameter set, rebuilding with the
        changed parameter is usually what you want.
        """
        args = {key: getattr(self, key) for key in
                ("M", "C", "K", "B_r", "B_rdot", "coordinates", "inputs", "gravity",
                 "tyre_forces", "input_positions", "name", "params", "system")}
        unknown = sorted(set(changes) - set(args))
        if unknown:
            raise TypeError(f"replace() got unknown argument(s) {unknown}; it accepts "
                            f"{sorted(args)}")
        if set(changes) - {"name"}:         # the model no longer follows from its system
            args["params"] = args["system"] = None
        args.update(changes)
        args["outputs"] = {key: out for key, out in self._outputs.items()}
        return LinearModel(**args)

    def __setattr__(self, key, value):
        if key in self.FROZEN or key in ("params", "system", "outputs", "_cache"):
            if key in self.__dict__ or key == "outputs":
                raise AttributeError(f"cannot assign {key!r}: {REBUILD_HINT}")
        object.__setattr__(self, key, value)

    def __getstate__(self):           # pickling: without the cached discretisations
        return {**self.__dict__, "_cache": {}}

    def __setstate__(self, state):    # unpickling: the arrays come back writable
        for key in self.FROZEN:
            if state.get(key) is not None:
                state[key] = frozen(state[key])
        object.__getattribute__(self, "__dict__").update(state)

    def cached(self, key, build):
        """``build()`` computed once per model and key: what the simulator derives from the
        (immutable) model — discretisations, scan plans, the fastest mode."""
        hit = self._cache.get(key)
        if hit is None:
            if len(self._cache) > 64:
                self._cache.clear()
            hit = self._cache[key] = build()
        return hit

    def static_deflection(self) -> np.ndarray:
        """``q0 = K⁻¹ G``: the static equilibrium under gravity (zero without gravity)."""
        if self.gravity is None:
            return np.zeros(len(self.coordinates))
        return np.linalg.solve(self.K, self.gravity)

    # -- modal analysis ----------------------------------------------------------------------
    def natural_frequencies_hz(self) -> np.ndarray:
        """Undamped natural frequencies from ``K φ = ω² M φ``, ascending, in Hz."""
        w2 = sla.eigh(self.K, self.M, eigvals_only=True)
        return np.sqrt(np.clip(w2, 0.0, None)) / (2 * math.pi)

    def fastest_mode(self) -> tuple[float, str]:
        """``(frequency in Hz, dominant coordinate)`` of the highest undamped natural
        frequency: what a time step must resolve."""
        def find():
            f, phi = plausibility.mode_frequencies(self.M, self.K)
            return float(f[-1]), plausibility.dominant(f, phi, self.M, f.size - 1,
                                                       self.coordinates)
        return self.cached("fastest_mode", find)

    def solve_mass(self, Y) -> np.ndarray:
        """``M⁻¹ Y`` (by the Cholesky factor of M computed once)."""
        return sla.cho_solve(self._chol, Y)

    def state_matrix(self) -> np.ndarray:
        """``A = [[0, I], [−M⁻¹K, −M⁻¹C]]`` of ``ẋ = A x + B r``, x = [q, q̇ − M⁻¹B_rdot r]."""
        return state_matrix(self)

    def modes(self) -> pd.DataFrame:
        """Damped modes: natural frequency |λ|/2π, damped frequency Im λ/2π, damping ratio.

        One row per oscillatory mode (sorted by natural frequency) and per real (overdamped)
        eigenvalue, with the coordinate that dominates its mode shape (largest |φ_i|·√M_ii).

        Ties are decided by a rule, not by rounding (:func:`bumplib.display.leaders`):
        coordinates whose weights are within 1e-6 of the largest are all named, in
        coordinate order (``"Z_1R/Z_2R"``: a symmetric pair).  Eigenvalues equal to within
        1e-6 (a repeated mode, whose shape LAPACK may return as any mixture) get the weights
        of their whole eigenspace, so both rows carry the same basis-independent label.
        Rows are ordered by natural frequency (7 significant figures), then label.
        """
        from .display import TIE_RTOL, leaders, sig

        lam, vec = np.linalg.eig(self.state_matrix())
        n = len(self.coordinates)
        keep = np.flatnonzero(lam.imag >= -1e-12 * np.maximum(np.abs(lam), 1.0))
        lam, vec = lam[keep], vec[:n, keep]
        scale = np.sqrt(np.diag(self.M))
        weights = np.empty((lam.size, n))
        for group in _equal_groups(lam, TIE_RTOL):
            # an orthonormal basis of the (possibly repeated) eigenspace: its row norms are
            # the same for any basis LAPACK returns
            basis = np.linalg.qr(vec[:, group] * scale[:, None])[0]
            weights[group] = np.sqrt(np.sum(np.abs(basis) ** 2, axis=1))
        rows = []
        for k, lam_k in enumerate(lam):
            wn = abs(lam_k)
            rows.append({"natural_hz": wn / (2 * math.pi),
                         "damped_hz": abs(lam_k.imag) / (2 * math.pi),
                         "damping_ratio": -lam_k.real / wn if wn > 0 else np.nan,
                         "dominant": leaders(weights[k], self.coordinates)})
        df = pd.DataFrame(rows)
        # equal frequencies are ordered by label, not by the order LAPACK returned them in
        keys = {"_f": df["natural_hz"].map(lambda v: sig(v, 7)),
                "_d": df["damped_hz"].map(lambda v: sig(v, 7))}
        return (df.assign(**keys).sort_values(["_f", "dominant", "_d"], kind="stable")
                .drop(columns=list(keys)).reset_index(drop=True))

    def frequency_response(self, output: str, input: str, f) -> np.ndarray:
        """Complex transfer function from road input ``input`` (m) to ``output`` at f (Hz).

        E.g. body displacement over road displacement is the transmissibility.
        """
        f = np.atleast_1d(np.asarray(f, float))
        if output in self.coordinates:
            rows = {g: np.zeros(len(self.coordinates)) for g in ("q", "q_dot", "q_ddot")}
            rows["q"][self.coordinates.index(output)] = 1.0
            rows.update(r=np.zeros(len(self.inputs)), r_dot=np.zeros(len(self.inputs)))
        elif output in self.outputs:
            rows = self.outputs[output].rows
        else:
            raise KeyError(f"unknown output {output!r}; coordinates {self.coordinates}, "
                           f"outputs {sorted(self.outputs)}")
        if input not in self.inputs:
            raise KeyError(f"unknown input {input!r}; inputs are {self.inputs}")
        j = self.inputs.index(input)
        H = np.empty(f.size, complex)
        for i, w in enumerate(2 * math.pi * f):
            Z = -w**2 * self.M + 1j * w * self.C + self.K
            Q = np.linalg.solve(Z, self.B_r[:, j] + 1j * w * self.B_rdot[:, j])
            H[i] = ((rows["q"] + 1j * w * rows["q_dot"] - w**2 * rows["q_ddot"]) @ Q
                    + rows["r"][j] + 1j * w * rows["r_dot"][j])
        return H

    def wheelbase_positions(self):
        return self.input_positions

    def __repr__(self):
        return (f"LinearModel({self.name!r}: {len(self.coordinates)} coordinates "
                f"{self.coordinates}, inputs {self.inputs}, {len(self.outputs)} outputs)")


def _equal_groups(lam, rtol):
    """Indices of ``lam`` grouped by equality within ``rtol`` (relative), in first-seen order."""
    groups, seen = [], np.zeros(lam.size, bool)
    for k in range(lam.size):
        if seen[k]:
            continue
        same = np.flatnonzero(~seen & (np.abs(lam - lam[k]) <= rtol * max(abs(lam[k]), 1e-300)))
        seen[same] = True
        groups.append(same)
    return groups


# --------------------------------------------------------------------------------------------
# from symbolic systems

def _per_system(build):
    """Cache ``build(system)`` per system object (lambdifying is the slow part of a build).

    Keyed by identity, which is content here: a :class:`~bumplib.lagrange.LagrangianSystem`
    is frozen (its energies, coordinates and mappings cannot change after construction),
    and the cache keeps each system alive, so its id is never reused.
    """
    cache: dict[int, tuple] = {}

    @functools.wraps(build)
    def cached(system):
        hit = cache.get(id(system))
        if hit is None or hit[0] is not system:
            hit = cache[id(system)] = (system, build(system))
        return hit[1]
    return cached


@_per_system
def lambdified(system):
    """``(f, layout)``: every entry of M, C, K, B_r, B_rdot, G, the output rows and the
    input positions as one flat list of scalar expressions, lambdified once (cse=True);
    cached per system.

    ``f([p_1, …, p_P])`` takes numbers (one model) or equal-length arrays (one value per
    parameter set: a stack) and returns one number or array per entry, so many parameter
    sets cost one call.  ``layout`` lists ``(name, shape)`` in order; output rows are named
    ``(output, group)``, input positions ``("position", input)``.
    """
    import sympy as sm

    mats = system.matrices()
    outs = system.output_rows()
    parts = [("M", mats.M), ("C", mats.C), ("K", mats.K), ("B_r", mats.B_r),
             ("B_rdot", mats.B_rdot), ("G", mats.G)]
    parts += [((o, g), outs[o][g]) for o in outs for g in OUTPUT_GROUPS]
    for k, p in system.input_positions.items():    # (distance [expression], side [str])
        distance = [sm.sympify(v) for v in p if v is not None and not isinstance(v, str)]
        if distance:
            parts.append((("position", k), [distance[:1]]))
    layout, flat = [], []
    for name, expr in parts:
        m = sm.Matrix(expr) if not isinstance(expr, sm.MatrixBase) else expr
        layout.append((name, m.shape))
        flat.extend(m)
    return sm.lambdify([system.parameters], flat, modules="numpy", cse=True), layout


def numeric_arrays(system, values) -> dict:
    """Every numeric array of a linear system: ``{name: array}`` with the names of
    :func:`lambdified`'s layout, for one parameter set (``values`` (P,) in the order of
    ``system.parameters``: arrays of their shapes) or B sets (``values`` (B, P): arrays
    (B, …))."""
    fn, layout = lambdified(system)
    values = np.asarray(values, float)
    if values.ndim == 1:                   # one model: plain numbers in, plain numbers out
        flat = [float(v) for v in fn([float(v) for v in values])]
        out, at = {}, 0
        for name, (r, c) in layout:
            out[name] = np.array(flat[at:at + r * c], float).reshape(r, c)
            at += r * c
        return out
    B = values.shape[0]
    flat = np.empty((sum(r * c for _, (r, c) in layout), B))
    for i, v in enumerate(fn([values[:, j] for j in range(values.shape[1])])):
        flat[i] = v                        # an array over the sets, or a constant entry
    out, at = {}, 0
    for name, (r, c) in layout:
        out[name] = flat[at:at + r * c].T.reshape(B, r, c)
        at += r * c
    return out


def check_parameters(system, params: Mapping[str, float], strict: bool = True,
                     warn: bool = True) -> list:
    """Validate a parameter mapping against a system: names, finiteness, signs by kind,
    and (``warn``) one :class:`PlausibilityWarning` per value outside the generous ranges
    of road vehicles (:data:`bumplib.plausibility.RANGES`, with the likely unit mistake)."""
    names = [s.name for s in system.parameters]
    missing = [n for n in names if n not in params]
    if missing:
        raise ParameterError(f"{system.name}: missing parameter(s) {missing}; needed: {names}")
    unknown = sorted(set(params) - set(names))
    if strict and unknown:
        raise ParameterError(f"{system.name}: unknown parameter(s) {unknown} (the model uses "
                             f"{names}); remove them or pass strict=False")
    kinds = parameter_kinds(system)
    vals = []
    for n in names:
        v = params[n]
        try:
            v = float(v)
        except (TypeError, ValueError):
            raise ParameterError(f"parameter {n!r} = {v!r} is not a number") from None
        if not math.isfinite(v):
            raise ParameterError(f"parameter {n!r} is {v}; give a finite value")
        kind = kinds.get(n, "other")
        if kind in ("mass", "inertia") and v <= 0:
            raise ParameterError(f"parameter {n!r} is a {kind} and must be > 0, got {v}")
        if kind in ("stiffness", "damping") and v < 0:
            raise ParameterError(f"parameter {n!r} is a {kind} and must be >= 0, got {v}")
        vals.append(v)
    if warn:
        plausibility.warn_values(names, kinds, vals, f"{system.name}: ")
    return vals


def parameter_kinds(system) -> dict:
    """``{parameter name: kind}`` of a symbolic system (kinds of :mod:`bumplib.lagrange`)."""
    return {s.name: k for s, k in system.parameter_kinds.items()}


def from_system(system, params: Mapping[str, float], strict: bool = True) -> LinearModel:
    """Numeric :class:`LinearModel` of a symbolic linear system for one parameter set.

    Checks the parameters (:func:`check_parameters`), refuses a tyre without stiffness and
    a singular stiffness matrix (:class:`ParameterError`: no static equilibrium), and
    warns (:class:`PlausibilityWarning`) about natural frequencies outside 0.3–100 Hz.
    The model keeps ``system`` and ``params``.
    """
    vals = check_parameters(system, params, strict)
    names, kinds = [s.name for s in system.parameters], parameter_kinds(system)
    hints = plausibility.parameter_hints(names, kinds, vals)
    arrays = numeric_arrays(system, vals)
    outputs = {name: {g: arrays[(name, g)].reshape(-1) for g in OUTPUT_GROUPS}
               for name in system.outputs}
    inputs = system.input_names
    for wheel, oname in system.tyre_forces.items():
        k_road = outputs[oname]["r"][inputs.index(wheel)]   # ∂F_tyre/∂r: the tyre stiffness
        if k_road == 0:
            raise ParameterError(
                f"{system.name}: the tyre at {wheel} has no stiffness (its force does not "
                "depend on the road height), so the wheel does not rest on the road and has "
                "no static equilibrium; give the tyre a vertical stiffness (a car tyre: "
                f"about 2e5 N/m){hints}")
    positions = {}
    for k, p in system.input_positions.items():
        side = next((s for s in p if isinstance(s, str)), None)
        distance = arrays.get(("position", k))
        positions[k] = (float(distance[0, 0]) if distance is not None else 0.0, side)
    try:
        model = LinearModel(*(arrays[k] for k in ("M", "C", "K", "B_r", "B_rdot")),
                            system.coordinate_names, inputs, gravity=arrays["G"].reshape(-1),
                            name=system.name, tyre_forces=None, input_positions=positions,
                            params=params, system=system)
    except ParameterError as e:
        raise ParameterError(f"{e}{hints}") from None
    for name, rows in outputs.items():
        model.add_output(name, **rows)
    model.tyre_forces = dict(system.tyre_forces)
    plausibility.check_model_frequencies(model.M, model.K, model.coordinates,
                                         f"{system.name}: ", hints)
    return model


# --------------------------------------------------------------------------------------------
@_per_system
def _nonlinear_functions(system):
    """Lambdified M(q, q̇, r, ṙ), F(q, q̇, r, ṙ), the ṙ jacobian J and the outputs of a
    nonlinear system (checked: linear in q̈, ṙ entering linearly with constant factors)."""
    import sympy as sm

    ps = system.plain_symbols
    eqs = sm.Matrix(system.plain_equations())
    q, qd, qdd, r, rd = (ps[g] for g in ("q", "q_dot", "q_ddot", "r", "r_dot"))
    if any(e.free_symbols & set(ps["r_ddot"]) for e in eqs):
        raise ValueError(f"{system.name}: the equations contain the road acceleration")
    Mq = eqs.jacobian(qdd)
    if any(e.free_symbols & set(qdd) for e in Mq):
        raise ValueError(f"{system.name}: the equations are not linear in q̈")
    F = sm.expand(-(eqs - Mq * sm.Matrix(qdd)))
    J = F.jacobian(rd) if rd else sm.zeros(len(q), 0)
    if any(e.free_symbols & set([*rd, *qd, *q]) for e in J):
        raise ValueError(f"{system.name}: the road velocity enters nonlinearly or "
                         "through a state-dependent damper; road steps are undefined")
    args = [[*q, *qd], list(r), list(rd), system.parameters]
    outs = [system.to_plain(e) for e in system.outputs.values()]
    return (sm.lambdify(args, Mq, cse=True), sm.lambdify(args, F, cse=True),
            sm.lambdify([system.parameters], J, cse=True),
            sm.lambdify([[*q, *qd], list(r), list(rd), list(qdd), system.parameters],
                        outs, cse=True))


class NonlinearModel:
    """``M(q) q̈ = F(q, q̇, r, ṙ)`` lambdified once, for models such as a cubic spring.

    ``rhs(t, x, r, r_dot)`` is the first-order right-hand side with ``x = [q, q̇]`` (shape
    (2n,)); ``r`` and ``r_dot`` have shape (m,).  ``impulse_matrix`` maps a road step Δr to
    the velocity jump Δq̇ (dampers acting on ṙ give an impulse).
    """

    def __init__(self, system, params: Mapping[str, float], strict: bool = True):
        vals = check_parameters(system, params, strict)
        self.system = system
        self.name = system.name
        self.params = params
        self.coordinates = system.coordinate_names
        self.inputs = system.input_names
        self._Mfn, self._Ffn, self._Jfn, self._outfn = _nonlinear_functions(system)
        self.output_names = list(system.outputs)
        self._vals = vals
        n = len(self.coordinates)
        self._n = n
        m = len(self.inputs)
        x0 = np.zeros(2 * n)
        self._const_mass = None
        M0 = np.asarray(self._Mfn(x0, np.zeros(m), np.zeros(m), vals), float)
        if not np.all(np.linalg.eigvalsh(0.5 * (M0 + M0.T)) > 0):
            raise ParameterError("mass matrix is not positive definite")
        self._M0 = M0
        self.impulse_matrix = np.linalg.solve(M0, np.asarray(self._Jfn(vals), float)
                                              .reshape(n, m))

    def evaluate_outputs(self, X, r, r_dot, q_ddot) -> dict:
        """Named outputs (may be nonlinear) along a trajectory: arrays of shape (N,).

        ``X`` (N, 2n) states [q, q̇]; ``r``, ``r_dot`` (N, m); ``q_ddot`` (N, n).
        """
        if not self.output_names:
            return {}
        N = X.shape[0]
        vals = self._outfn(list(X.T), list(np.asarray(r).T), list(np.asarray(r_dot).T),
                           list(np.asarray(q_ddot).T), self._vals)
        return {name: np.broadcast_to(np.asarray(v, float), (N,)).copy()
                for name, v in zip(self.output_names, vals)}

    def rhs(self, t, x, r, r_dot):
        """ẋ for x = [q, q̇] (shape (2n,)), road r and ṙ (shape (m,))."""
        n = self._n
        Mq = np.asarray(self._Mfn(x, r, r_dot, self._vals), float)
        F = np.asarray(self._Ffn(x, r, r_dot, self._vals), float).reshape(n)
        return np.concatenate([x[n:], np.linalg.solve(Mq, F)])

    def __repr__(self):
        return f"NonlinearModel({self.name!r}: coordinates {self.coordinates})"


__all__ = ["OUTPUT_GROUPS", "REBUILD_HINT", "LinearModel", "ModelArray", "NonlinearModel",
           "Output", "ParameterError", "PlausibilityWarning", "check_parameters", "frozen",
           "from_system", "lambdified", "numeric_arrays", "parameter_kinds"]
