"""bumplib: vehicle vibration over speed bumps.

Symbolic models and the Lagrange engine, lambdified numeric models, road and bump profiles,
an exact simulator, ISO 2631-1 comfort metrics, smartphone recording readers, plotting
helpers and the claims ledger.  SI units throughout (convert at the edges with ``kmh``).

``import bumplib as bl`` offers the stable set in ``__all__`` (the README's "Public API"
lists it, one line each): ``bl.simulate``, ``bl.sweep`` and ``bl.sweeps.grid``, the models
and papers, roads, comfort, lift-off, recordings, plotting, display and the ledger, the
bump-design map and the Dask helpers.  The
other modules (the simulation engine — ``bumplib.simulation``, ``discretisation``,
``knots``, ``grid_road``, ``scan_plan``, ``scan``, ``quiet``, ``road_batch``, ``stacks``,
``reducers``, ``workers``, ``blas`` — and ``numeric``, ``params``, ``plausibility``,
``published``, ``registry``, ``files``, ``equivalent_quarter_car``, ``validation``) import as
``bumplib.<module>`` but are internal:
their names may change between versions.
"""
from importlib import import_module

from . import constants, display, lagrange, ledger, liftoff, models, paths, roads, sweeps
from .lagrange import LagrangianSystem
from .ledger import Ledger
from .numeric import LinearModel, NonlinearModel, ParameterError
from .params import Params, load_params
from .plausibility import PlausibilityWarning
from .roads import kmh
from .simulation import TimeStepWarning, WheelLiftWarning, simulate
from .sweeps import sweep  # the function; bl.sweeps is the module (grid, ROAD_COLUMNS)

__version__ = "0.1.0"

# imported on first use: matplotlib (plotting) and the readers are not needed to simulate
_LAZY = ("plotting", "comfort", "measured", "recordings", "synthetic", "identify", "crossing",
         "papers", "exercises", "explorer", "mechanics", "tryit", "bump_map", "cluster",
         "unilateral")


def __getattr__(name):
    if name in _LAZY:
        return import_module(f"{__name__}.{name}")
    raise AttributeError(f"module 'bumplib' has no attribute {name!r}")


__all__ = ["LagrangianSystem", "Ledger", "LinearModel", "NonlinearModel", "ParameterError",
           "Params", "PlausibilityWarning", "TimeStepWarning", "WheelLiftWarning", "constants",
           "display", "kmh", "lagrange", "ledger", "liftoff", "load_params", "models",
           "paths", "roads", "simulate", "sweep", "sweeps", *_LAZY]
