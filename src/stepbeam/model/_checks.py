"""Validation helpers: every message names the field, its unit and the value."""

from __future__ import annotations

import math
from typing import Any

from ..errors import BeamError


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def positive(owner: str, field: str, value: Any, unit: str) -> float:
    """Return ``value`` as a float if it is finite and > 0, else raise `BeamError`."""
    if not _is_number(value) or not math.isfinite(value) or value <= 0:
        raise BeamError(f"{owner}: {field} must be a finite number > 0 [{unit}], got {value!r}")
    return float(value)


def non_negative(
    owner: str, field: str, value: Any, unit: str, *, allow_inf: bool = False
) -> float:
    """Return ``value`` as a float if it is >= 0 (and finite unless ``allow_inf``)."""
    ok = _is_number(value) and not math.isnan(value) and value >= 0
    if ok and not allow_inf and math.isinf(value):
        ok = False
    if not ok:
        what = "a number >= 0 (or inf)" if allow_inf else "a finite number >= 0"
        raise BeamError(f"{owner}: {field} must be {what} [{unit}], got {value!r}")
    return float(value)


def finite(owner: str, field: str, value: Any, unit: str) -> float:
    """Return ``value`` as a float if it is a finite number."""
    if not _is_number(value) or not math.isfinite(value):
        raise BeamError(f"{owner}: {field} must be a finite number [{unit}], got {value!r}")
    return float(value)
