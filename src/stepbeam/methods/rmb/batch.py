"""The rigid multibody method for many designs at once: every design one by one (for now)."""

from collections.abc import Sequence
from typing import Any

import numpy as np

from ...model import Beam
from .._batch import Row


def settings(options: dict[str, Any]) -> Any | None:
    """None: no design is solved together yet."""
    return None


def design_row(beam: Beam, settings: Any, n_modes: int) -> Row | None:
    """None: every design is for the per-design method."""
    return None


def solve_rows(
    rows: Sequence[Row], n_modes: int, settings: Any
) -> tuple[np.ndarray, np.ndarray]:
    """Not reached (`design_row` gives no rows)."""
    raise NotImplementedError
