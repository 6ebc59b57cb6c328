"""The methods, one package each, behind the registry `METHODS`.

``rmb/``, ``exact/``, ``fem/``: each package's docstring maps its files; ``_common.py``
holds what every method shares (rigid-body and soft-restraint modes, option and memory
checks), ``_batch.py`` what their batch paths share (`stepbeam.batch.evaluate_designs`).

Each entry is a function ``solve(beam, n_modes, *, ...options) -> ModalResult``;
`stepbeam.modal_analysis` is the front door that checks the options and times the run.
`BUCKLING` holds, for the methods that compute them, ``buckle(beam, n_modes,
*, ...options) -> BucklingResult`` (the same options as ``solve``), behind
`stepbeam.buckling_analysis`.
"""

from __future__ import annotations

from collections.abc import Callable

from ..results import BucklingResult, ModalResult
from . import exact, fem, rmb

__all__ = ["BUCKLING", "METHODS", "METHOD_LOADINGS", "METHOD_THEORIES"]

METHODS: dict[str, Callable[..., ModalResult]] = {
    "rmb": rmb.solve,
    "exact": exact.solve,
    "fem": fem.solve,
}

#: The beam theories each method models (`stepbeam.model.Theory`).
METHOD_THEORIES: dict[str, frozenset[str]] = {
    "rmb": rmb.THEORIES,
    "exact": exact.THEORIES,
    "fem": fem.THEORIES,
}

#: The loadings beyond free bending each method models (`stepbeam.model.LOADINGS`).
METHOD_LOADINGS: dict[str, frozenset[str]] = {
    "rmb": rmb.LOADINGS,
    "exact": exact.LOADINGS,
    "fem": fem.LOADINGS,
}

#: The buckling solvers, by method: ``buckle(beam, n_modes, **options) -> BucklingResult``.
BUCKLING: dict[str, Callable[..., BucklingResult]] = {
    "exact": exact.buckle,
    "fem": fem.buckle,
    "rmb": rmb.buckle,
}
