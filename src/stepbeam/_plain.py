"""Value conventions every layer shares: frozen arrays, eq. (16)'s error, JSON, CSV cells.

One definition of each, so that results, studies, reports and the command line agree.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import numpy as np

__all__ = ["csv_cell", "error_percent", "frozen_array", "plain", "relative_error"]


def frozen_array(values: Any, dtype: Any = float) -> np.ndarray:
    """A read-only copy of ``values`` as an array (results and models are immutable)."""
    array = np.array(values, dtype=dtype)
    array.flags.writeable = False
    return array


def relative_error(approximate: Any, exact: Any) -> np.ndarray:
    """approximate / exact - 1, elementwise, with one rule for the undefined cases.

    A rigid-body mode (both values exactly 0) has error 0; where only ``exact`` is 0,
    or either value is not finite, the error is NaN.

    >>> relative_error([2.0, 0.0, 1.0], [1.0, 0.0, 0.0]).tolist()
    [1.0, 0.0, nan]
    """
    a = np.asarray(approximate, dtype=float)
    e = np.asarray(exact, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = a / e - 1.0
    out = np.where(e == 0, np.where(a == 0, 0.0, np.nan), out)
    return np.where(np.isfinite(a) & np.isfinite(e), out, np.nan)


def error_percent(approximate: Any, exact: Any) -> np.ndarray:
    """The paper's eq. (16): (approximate / exact - 1) * 100 [%] (see `relative_error`)."""
    return np.asarray(relative_error(approximate, exact) * 100.0)


def plain(value: Any) -> Any:
    """A JSON-ready copy of ``value``, numpy scalars and arrays made Python.

    One rule for what strict JSON cannot hold: an undefined value (NaN) is ``null``, an
    infinite one (a rigid spring) the string ``"inf"`` or ``"-inf"``, which `float` and
    the beam-file reader take back.

    >>> plain({"a": np.float64(1.5), "b": [float("nan"), float("inf")]})
    {'a': 1.5, 'b': [None, 'inf']}
    """
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return [plain(v) for v in value.tolist()]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None if math.isnan(value) else str(value)
    return value


def csv_cell(value: Any) -> Any:
    """A CSV cell: floats (numpy's too) in shortest round-trip digits, numpy ints as ints.

    Anything else is returned as it is.

    >>> [csv_cell(v) for v in (np.float64(0.1), np.int64(3), "exact", 2)]
    ['0.1', 3, 'exact', 2]
    """
    if isinstance(value, float | np.floating):
        return repr(float(value))
    if isinstance(value, np.integer):
        return int(value)
    return value
