"""Validation helpers: every message names the field, its unit and the value.

Numbers are Python or numpy real scalars (not booleans). Besides being finite
and of the right sign, every quantity must lie in a physically meaningful range
for SI units (`LIMITS`), so that everything derived from it (areas, second
moments, stiffnesses, masses, frequencies) stays far inside the range of
double precision: a beam of 1e-300 m or a diameter of 1e200 m is a typing
error, not a beam. The ranges leave room for any real structure, from a
microcantilever to a bridge, and for the extreme ratios within one beam
(segment lengths 1e-6 of each other, diameters 1e-3 of each other).
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import numpy as np

from ..errors import BeamError

__all__ = ["LIMITS", "finite", "in_range", "non_negative", "positive", "shown", "to_float"]

#: Accepted range (lowest, highest) of each kind of quantity, in SI units.
LIMITS: dict[str, tuple[float, float]] = {
    "m": (1e-9, 1e6),  # section dimensions, the length of a beam
    # a segment: down to the node tolerance (1e-12) of the shortest beam, as splitting a
    # beam at its attachments makes them (see Beam)
    "m (segment)": (1e-21, 1e6),
    "m^2": (1e-20, 1e14),  # section area
    "m^4": (1e-40, 1e26),  # second moment of area
    "Pa": (1.0, 1e14),  # Young's modulus
    "kg/m^3": (1e-3, 1e6),  # density
    "kg": (0.0, 1e30),  # point masses (0: none)
    "kg*m^2": (0.0, 1e30),  # rotary inertia (0: none)
    "N/m": (0.0, 1e30),  # translational springs (0: none, inf: rigid)
    "N*m/rad": (0.0, 1e30),  # rotational springs (0: none, inf: rigid)
    "N": (0.0, 1e20),  # axial forces (magnitude) and a foundation's shear layer (0: none)
    "N/m^2": (0.0, 1e20),  # Winkler foundation modulus (0: none)
    "m/s^2": (0.0, 1e6),  # gravity (0: none)
}


def to_float(value: Any) -> float | None:
    """``value`` as a float if it is a real number (Python or numpy, not bool), else None."""
    if type(value) is float:  # the common case, without the ABC checks below
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        return None
    if isinstance(value, np.bool_):  # not a number here either
        return None
    try:
        return float(value)
    except (OverflowError, TypeError, ValueError):
        return None


def _g(value: float) -> str:
    """``value`` in short form: 1e-09 -> 1e-9, 1e+06 -> 1e6."""
    text = f"{value:g}"
    return text.replace("e+0", "e").replace("e-0", "e-").replace("e+", "e")


def shown(value: Any) -> str:
    """How a value is quoted in a message: numpy scalars as plain Python numbers."""
    if isinstance(value, np.generic):
        return repr(value.item())
    return repr(value)


def _range_text(unit: str) -> str:
    lo, hi = LIMITS[unit]
    return f"{_g(lo)} .. {_g(hi)}"


def positive(owner: str, field: str, value: Any, unit: str, *, limits: str = "") -> float:
    """Return ``value`` as a float if it is finite and > 0 (and in ``LIMITS[limits or unit]``).

    Raises
    ------
    BeamError
        Otherwise; the message names ``owner``, ``field``, the unit and the value.
    """
    number = to_float(value)
    if number is None or not math.isfinite(number) or number <= 0:
        raise BeamError(
            f"{owner}: {field} must be a finite number > 0 [{unit}], got {shown(value)}"
        )
    return in_range(owner, field, number, unit, limits=limits)


def non_negative(
    owner: str, field: str, value: Any, unit: str, *, allow_inf: bool = False
) -> float:
    """Return ``value`` as a float if it is >= 0 (and finite unless ``allow_inf``).

    A finite value must also lie in ``LIMITS[unit]`` when the unit has limits.
    """
    number = to_float(value)
    ok = number is not None and not math.isnan(number) and number >= 0
    if ok and not allow_inf and number is not None and math.isinf(number):
        ok = False
    if not ok or number is None:
        what = "a number >= 0 (or inf)" if allow_inf else "a finite number >= 0"
        raise BeamError(f"{owner}: {field} must be {what} [{unit}], got {shown(value)}")
    if math.isinf(number):
        return number
    return in_range(owner, field, number, unit, inf_allowed=allow_inf)


def finite(owner: str, field: str, value: Any, unit: str) -> float:
    """Return ``value`` as a float if it is a finite number."""
    number = to_float(value)
    if number is None or not math.isfinite(number):
        raise BeamError(f"{owner}: {field} must be a finite number [{unit}], got {shown(value)}")
    return number


def in_range(
    owner: str, field: str, value: float, unit: str, *, inf_allowed: bool = False,
    limits: str = "",
) -> float:
    """Return ``value`` if it is 0 (where 0 is allowed) or within ``LIMITS[limits or unit]``."""
    key = limits or unit
    if key not in LIMITS:
        return value
    lo, hi = LIMITS[key]
    if (lo == 0.0 and value == 0.0) or lo <= value <= hi:
        return value
    rigid = " (or inf for rigid)" if inf_allowed else ""
    raise BeamError(
        f"{owner}: {field} must lie in the physically meaningful range "
        f"{_range_text(key)} [{unit}]{rigid}, got {shown(value)}"
    )
