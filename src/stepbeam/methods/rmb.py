"""Placeholder while the rmb method is being written."""

from __future__ import annotations

from typing import Any

from ..errors import SolverError
from ..model import Beam
from ..results import ModalResult


def solve(beam: Beam, n_modes: int, **options: Any) -> ModalResult:
    raise SolverError("method 'rmb' is not written yet")
