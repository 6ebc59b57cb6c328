"""Exceptions and warnings shared by every layer of stepbeam."""

from __future__ import annotations

__all__ = [
    "AccuracyWarning",
    "BeamError",
    "PlausibilityWarning",
    "SolverError",
    "UnstableError",
    "check_instance",
]


class BeamError(ValueError):
    """A beam, a beam file or a solver option is invalid.

    The message names the offending field and value in the user's words,
    e.g. ``"segment 3: length must be a finite number > 0 [m], got -0.2"``.
    """


class UnstableError(BeamError):
    """The beam buckles under its axial forces: it has no free vibration about that state.

    A method raises it when its stiffness under the axial forces is not positive
    definite (a negative omega^2, or a Wittrick-Williams count above zero at omega = 0);
    `stepbeam.modal_analysis` turns it into a message naming the critical load factor.
    """


class SolverError(RuntimeError):
    """A method could not compute what was asked (no convergence, singular model)."""


class AccuracyWarning(UserWarning):
    """A method delivered a result, but not to the accuracy that was asked for.

    The same text is kept in ``ModalResult.info.warnings``.
    """


class PlausibilityWarning(UserWarning):
    """A valid input that is unlikely to be what was meant, or outside the theory.

    A Young's modulus or density outside the range of engineering materials (most
    often a unit mistake), a section deeper than the beam is long, a stubby segment
    or a mode shorter than a section is deep (Euler-Bernoulli theory no longer
    holds). The input is used as given; the text names the field, the value and
    the likely mistake.
    """


def check_instance(name: str, value: object, kind: type | tuple[type, ...]) -> None:
    """Raise `BeamError` naming ``name`` unless ``value`` is a ``kind``.

    >>> check_instance("length", "2 m", float)
    Traceback (most recent call last):
    ...
    stepbeam.errors.BeamError: length must be a float, got str
    """
    if not isinstance(value, kind):
        kinds = kind if isinstance(kind, tuple) else (kind,)
        wanted = " or ".join(k.__name__ for k in kinds)
        raise BeamError(f"{name} must be a {wanted}, got {type(value).__name__}")
