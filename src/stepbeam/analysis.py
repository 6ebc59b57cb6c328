"""The front door: `modal_analysis` runs any method on any beam."""

from __future__ import annotations

import inspect
import numbers
import time
import warnings
from dataclasses import replace
from typing import Any

import numpy as np

from .errors import AccuracyWarning, BeamError
from .methods import METHODS
from .model import Beam
from .results import ModalResult

__all__ = ["METHODS", "method_options", "modal_analysis"]


def method_options(method: str) -> dict[str, Any]:
    """The options of ``method`` with their defaults."""
    solver = _solver(method)
    return {
        name: p.default
        for name, p in inspect.signature(solver).parameters.items()
        if p.kind is inspect.Parameter.KEYWORD_ONLY
    }


def _solver(method: str) -> Any:
    try:
        return METHODS[method]
    except (KeyError, TypeError):
        raise BeamError(
            f"method must be one of {', '.join(map(repr, METHODS))}, got {method!r}"
        ) from None


def modal_analysis(
    beam: Beam, method: str = "rmb", n_modes: int = 5, **options: Any
) -> ModalResult:
    """Natural frequencies and mode shapes of a stepped beam.

    Parameters
    ----------
    beam : Beam
        The beam (see `stepbeam.load_beam`, `stepbeam.paper_beam`).
    method : {"rmb", "exact", "fem"}
        ``"rmb"``: the rigid multibody method of Salinic & Nikolic (2013);
        ``"exact"``: the transcendental solution (dynamic stiffness with the
        Wittrick-Williams count); ``"fem"``: cubic Hermite finite elements.
    n_modes : int
        Number of modes, lowest first; rigid-body modes count.
    **options
        Keyword options of the method, named in full; see `method_options`
        (e.g. ``divisions=3`` for ``"rmb"``, ``elements=50`` for ``"fem"``).
        Every method takes ``normalization="max"`` or ``"mass"`` for its shapes.

    Returns
    -------
    ModalResult
        omega [rad/s], frequency [Hz], lam (frequency coefficient), shapes, info.

    Raises
    ------
    BeamError
        Unknown method or option, or an invalid value.

    Warns
    -----
    AccuracyWarning
        When the method could not deliver its accuracy (the text is also in
        ``result.info.warnings``).

    References
    ----------
    S. Salinic, A. Nikolic, On the free vibration of a multiple-stepped
    cantilever beam, 4th Serbian Congress on Theoretical and Applied
    Mechanics, Vrnjacka Banja, 2013, A-15.
    S. Naguleswaran, Vibration of an Euler-Bernoulli beam on elastic end
    supports and with up to three step changes in cross-section, Int. J. Mech.
    Sci. 44 (2002) 2541-2555.

    Examples
    --------
    >>> from stepbeam import modal_analysis, paper_beam
    >>> result = modal_analysis(paper_beam(), method="exact", n_modes=3)
    >>> result.lam.round(5).tolist()
    [2.5101, 4.44542, 5.81961]
    """
    solver = _solver(method)
    if not isinstance(beam, Beam):
        raise BeamError(f"beam must be a Beam, got {type(beam).__name__}")
    # any integer, numpy's too (not a bool, not a float however round)
    if isinstance(n_modes, bool | np.bool_) or not isinstance(n_modes, numbers.Integral):
        raise BeamError(f"n_modes must be an integer >= 1, got {n_modes!r}")
    n_modes = int(n_modes)
    if n_modes < 1:
        raise BeamError(f"n_modes must be an integer >= 1, got {n_modes!r}")
    allowed = method_options(method)
    for name in options:
        if name not in allowed:
            raise BeamError(
                f"unknown option {name!r} for method {method!r} "
                f"(options: {', '.join(allowed) or 'none'})"
            )
    start = time.perf_counter()
    result: ModalResult = solver(beam, n_modes, **options)
    elapsed = time.perf_counter() - start
    for text in result.info.warnings:
        warnings.warn(text, AccuracyWarning, stacklevel=2)
    return replace(result, info=replace(result.info, time=elapsed))
