"""Physical constants, one home for each (SI units).

``STANDARD_GRAVITY`` is a float for numeric code; symbolic code (the gravity potentials of
the model declarations) uses ``STANDARD_GRAVITY_SYMBOLIC``, the same value as a SymPy Float.
"""
from __future__ import annotations

import sympy as sm

#: standard acceleration of gravity g_n (m/s², ISO 80000-3); also "1 g" in recordings
STANDARD_GRAVITY = 9.80665
STANDARD_GRAVITY_SYMBOLIC = sm.Float(STANDARD_GRAVITY)

__all__ = ["STANDARD_GRAVITY", "STANDARD_GRAVITY_SYMBOLIC"]
