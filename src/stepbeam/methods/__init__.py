"""The methods, one file each, behind the registry `METHODS`.

Each entry is a function ``solve(beam, n_modes, *, ...options) -> ModalResult``;
`stepbeam.modal_analysis` is the front door that checks the options and times the run.
"""

from __future__ import annotations

from collections.abc import Callable

from ..results import ModalResult
from . import exact, fem, rmb

__all__ = ["METHODS"]

METHODS: dict[str, Callable[..., ModalResult]] = {
    "rmb": rmb.solve,
    "exact": exact.solve,
    "fem": fem.solve,
}
