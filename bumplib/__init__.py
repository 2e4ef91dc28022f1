"""bumplib: vehicle vibration over speed bumps.

Symbolic models and the Lagrange engine, lambdified numeric models, road and bump profiles,
an exact simulator, ISO 2631-1 comfort metrics, smartphone recording readers, plotting
helpers and the claims ledger.  SI units throughout (convert at the edges with ``kmh``).
"""
from . import lagrange, ledger, models, numeric, params, plotting, roads
from .lagrange import LagrangianSystem
from .ledger import Ledger
from .numeric import LinearModel, NonlinearModel, ParameterError
from .params import Params, load_params
from .roads import kmh
from .simulate import WheelLiftWarning, simulate

__version__ = "0.1.0"

__all__ = ["LagrangianSystem", "LinearModel", "NonlinearModel", "ParameterError", "Params",
           "Ledger", "WheelLiftWarning", "kmh", "lagrange", "ledger", "plotting", "load_params", "models", "numeric",
           "params", "roads", "simulate"]
