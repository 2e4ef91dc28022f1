"""Model declarations, one module per paper's model (plus ``quarter_car`` for the primer).

Each module holds only the declaration, in the PyDy ``models.py`` style: the paper's
``PAPER`` record (:class:`bumplib.registry.Paper`), ``system()`` (the symbolic
:class:`~bumplib.lagrange.LagrangianSystem`, with an ASCII diagram, coordinates, parameters,
equation numbers and source in its module docstring), ``build(params)`` (a numeric model)
and, for papers, ``printed_equations()`` (the equations transcribed as printed, for
:meth:`~bumplib.lagrange.LagrangianSystem.errata`).  Parameters, coordinates and inputs are
the system's own ``.parameters``, ``.coordinates``, ``.inputs`` (by name: ``.symbols``).
Scenarios, runs, figures and ledger helpers are in :mod:`bumplib.papers`.
"""
from importlib import import_module

from ..registry import with_model

MODULES = [p.model for p in with_model()]


def __getattr__(name):
    if name in MODULES:
        return import_module(f"{__name__}.{name}")
    raise AttributeError(f"bumplib.models has no model {name!r}; models: {MODULES}")


def available() -> list[str]:
    """The model modules of the registry, in its order."""
    return list(MODULES)


__all__ = ["MODULES", "available"]
