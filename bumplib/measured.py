"""Smartphone acceleration recordings (the historical name of :mod:`bumplib.recordings`).

``bl.measured.read``, ``bl.measured.catalog``, ``bl.measured.recordings_for``,
:class:`Recording` and the rest are those of :mod:`bumplib.recordings`, which holds one
module per app format plus the catalogue, the sidecar rules and the processing steps.
"""
from .recordings import *  # noqa: F403  (the same public API)
from .recordings import __all__  # noqa: F401
