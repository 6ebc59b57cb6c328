"""Exceptions and warnings shared by every layer of stepbeam."""

from __future__ import annotations

__all__ = ["AccuracyWarning", "BeamError", "SolverError"]


class BeamError(ValueError):
    """A beam, a beam file or a solver option is invalid.

    The message names the offending field and value in the user's words,
    e.g. ``"segment 3: length must be a finite number > 0 [m], got -0.2"``.
    """


class SolverError(RuntimeError):
    """A method could not compute what was asked (no convergence, singular model)."""


class AccuracyWarning(UserWarning):
    """A method delivered a result, but not to the accuracy that was asked for.

    The same text is kept in ``ModalResult.info.warnings``.
    """
