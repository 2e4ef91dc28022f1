"""One module per paper's model (plus ``quarter_car`` for the primer).

Each module has ``system()`` (the symbolic :class:`~bumplib.lagrange.LagrangianSystem`),
``build(params)`` (a numeric model) and, for papers, ``printed_equations()`` (the equations
transcribed as printed, for :meth:`~bumplib.lagrange.LagrangianSystem.errata`).
"""
from importlib import import_module

_MODULES = ["quarter_car", "viet_dung_2025", "comsol_full_car", "skoda_half_car",
            "atepor_2020", "singh_2023"]


def __getattr__(name):
    if name in _MODULES:
        return import_module(f"{__name__}.{name}")
    raise AttributeError(f"bumplib.models has no model {name!r}; models: {_MODULES}")


def available():
    import importlib.util
    return [m for m in _MODULES if importlib.util.find_spec(f"{__name__}.{m}") is not None]
