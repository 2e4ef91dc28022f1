"""bumplib: vehicle vibration over speed bumps.

Symbolic models and the Lagrange engine, lambdified numeric models, road and bump profiles,
an exact simulator, ISO 2631-1 comfort metrics, smartphone recording readers, plotting
helpers and the claims ledger.  SI units throughout (convert at the edges with ``kmh``).
"""
from importlib import import_module

from . import (
    constants,
    display,
    files,
    lagrange,
    ledger,
    liftoff,
    models,
    numeric,
    params,
    paths,
    plausibility,
    published,
    registry,
    roads,
    sweeps,
)
from .lagrange import LagrangianSystem
from .ledger import Ledger
from .numeric import LinearModel, NonlinearModel, ParameterError
from .params import Params, load_params
from .plausibility import PlausibilityWarning
from .roads import kmh
from .simulate import TimeStepWarning, WheelLiftWarning, simulate
from .sweeps import sweep  # the function; the batch machinery is bumplib.sweeps

__version__ = "0.1.0"

# imported on first use: matplotlib (plotting) and the readers are not needed to simulate
_LAZY = ("plotting", "comfort", "measured", "recordings", "synthetic", "identify", "crossing",
         "papers")


def __getattr__(name):
    if name in _LAZY:
        return import_module(f"{__name__}.{name}")
    raise AttributeError(f"module 'bumplib' has no attribute {name!r}")


__all__ = ["LagrangianSystem", "Ledger", "LinearModel", "NonlinearModel", "ParameterError",
           "Params", "PlausibilityWarning", "TimeStepWarning", "WheelLiftWarning", "constants",
           "display", "files", "kmh", "lagrange", "ledger", "liftoff", "load_params", "models",
           "numeric", "params", "paths", "plausibility", "published", "registry", "roads",
           "simulate", "sweep", "sweeps", *_LAZY]
