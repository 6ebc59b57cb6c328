"""The front door: `modal_analysis` runs any method on any beam."""

from __future__ import annotations

import functools
import inspect
import numbers
import re
import time
import typing
import warnings
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from .errors import AccuracyWarning, BeamError, UnstableError, check_instance
from .methods import BUCKLING, METHOD_LOADINGS, METHODS
from .model import Beam
from .results import BucklingResult, ModalResult

__all__ = [
    "DEFAULT_METHOD",
    "DEFAULT_MODES",
    "METHODS",
    "OptionSpec",
    "buckling_analysis",
    "method_options",
    "modal_analysis",
    "option_specs",
]

#: Number of modes when none is asked for: the API's ``n_modes`` and the CLI's
#: ``--modes`` everywhere (the paper's Table 1 has three).
DEFAULT_MODES = 3

#: The method when none is asked for (`modal_analysis`, ``stepbeam solve``): the exact
#: solution, the accurate one. ``stepbeam convergence`` keeps the paper's RMB table.
DEFAULT_METHOD = "exact"


@dataclass(frozen=True)
class OptionSpec:
    """One keyword option of the methods, as the signatures and docstrings define it.

    Attributes
    ----------
    name : str
        The keyword (``divisions``, ``mass`` ...).
    default : Any
        Its default; the same in every method that takes it.
    kind : type
        ``int``, ``float`` or ``str``.
    choices : tuple of str or None
        The values of a closed vocabulary (from the option's ``Literal`` type).
    methods : tuple of str
        The methods that take it.
    help : str
        Its description in the docstring of the first method that takes it.
    """

    name: str
    default: Any
    kind: type
    choices: tuple[str, ...] | None
    methods: tuple[str, ...]
    help: str


@functools.cache
def option_specs() -> dict[str, OptionSpec]:
    """Every keyword option of every method: the one vocabulary the CLI is built from.

    Examples
    --------
    >>> spec = option_specs()["disposition"]
    >>> spec.choices, spec.default, spec.methods
    (('paper', 'simpson'), 'paper', ('rmb',))
    """
    specs: dict[str, OptionSpec] = {}
    for method, solver in METHODS.items():
        hints = typing.get_type_hints(solver)
        described = _described_parameters(solver.__doc__ or "")
        for name, default in method_options(method).items():
            hint = hints[name]
            choices = typing.get_args(hint) if typing.get_origin(hint) is typing.Literal else None
            kind = str if choices else hint
            if name in specs:
                known = specs[name]
                if (known.default, known.kind, known.choices) != (default, kind, choices):
                    raise RuntimeError(  # pragma: no cover - a programming error
                        f"option {name!r} differs between methods {known.methods} and {method!r}"
                    )
                specs[name] = replace(known, methods=(*known.methods, method))
                continue
            if name not in described:  # pragma: no cover - a programming error
                raise RuntimeError(f"{method}: option {name!r} is not described in its docstring")
            specs[name] = OptionSpec(name, default, kind, choices, (method,), described[name])
    return specs


def _described_parameters(doc: str) -> dict[str, str]:
    """Each parameter's description in a numpydoc docstring, as one line."""
    section = re.search(r"Parameters\n\s*-+\n(.*?)(?:\n\s*\n\s*[A-Z][a-z]+\n\s*-+\n|\Z)", doc, re.S)
    out: dict[str, str] = {}
    if section is None:
        return out
    lines = section.group(1).splitlines()
    indent = min((len(x) - len(x.lstrip()) for x in lines if x.strip()), default=0)
    name = None
    for line in lines:
        if not line.strip():
            continue
        if len(line) - len(line.lstrip()) == indent:
            name = line.split(":")[0].strip()
            out[name] = ""
        elif name is not None:
            out[name] = (out[name] + " " + line.strip()).strip()
    return {
        key: re.sub(r"\s*\(default [^)]*\)", "", text.replace("``", "")).rstrip(".")
        for key, text in out.items()
    }


def method_options(method: str) -> dict[str, Any]:
    """The options of ``method`` with their defaults."""
    return dict(_keyword_defaults(_solver(method)))


@functools.cache
def _keyword_defaults(solver: Any) -> tuple[tuple[str, Any], ...]:
    """The keyword-only parameters of ``solver`` and their defaults (read once)."""
    return tuple(
        (name, p.default)
        for name, p in inspect.signature(solver).parameters.items()
        if p.kind is inspect.Parameter.KEYWORD_ONLY
    )


def _solver(method: str) -> Any:
    try:
        return METHODS[method]
    except (KeyError, TypeError):
        raise BeamError(
            f"method must be one of {', '.join(map(repr, METHODS))}, got {method!r}"
        ) from None


def checked_call(method: str, n_modes: Any, options: dict[str, Any]) -> tuple[Any, int]:
    """Check a call's method, mode count and options (not its beam).

    Returns
    -------
    tuple
        The method's solver and ``n_modes`` as an int.

    Raises
    ------
    BeamError
        An unknown method or option, or ``n_modes`` not an integer >= 1.
    """
    solver = _solver(method)
    # any integer, numpy's too (not a bool, not a float however round)
    if isinstance(n_modes, bool | np.bool_) or not isinstance(n_modes, numbers.Integral):
        raise BeamError(f"n_modes must be an integer >= 1, got {n_modes!r}")
    count = int(n_modes)
    if count < 1:
        raise BeamError(f"n_modes must be an integer >= 1, got {n_modes!r}")
    allowed = method_options(method) if options else {}
    for name in options:
        if name not in allowed:
            raise BeamError(
                f"unknown option {name!r} for method {method!r} "
                f"(options: {', '.join(allowed) or 'none'})"
            )
    return solver, count


def check_loadings(beam: Beam, method: str) -> None:
    """Refuse, in one line, a beam whose loadings ``method`` does not model.

    Raises
    ------
    BeamError
        ``method 'rmb' does not model axial_force yet; use method='exact'`` (the methods
        that do, from `stepbeam.methods.METHOD_LOADINGS`), or none does.
    """
    missing = sorted(beam.loadings - METHOD_LOADINGS[method])
    if not missing:
        return
    others = [m for m, known in METHOD_LOADINGS.items() if beam.loadings <= known]
    where = (
        "use " + " or ".join(f"method={m!r}" for m in others)
        if others
        else "no method models it yet"
    )
    raise BeamError(f"method {method!r} does not model {' and '.join(missing)} yet; {where}")


def modal_analysis(
    beam: Beam, method: str = DEFAULT_METHOD, n_modes: int = DEFAULT_MODES, **options: Any
) -> ModalResult:
    """Natural frequencies and mode shapes of a stepped beam.

    Parameters
    ----------
    beam : Beam
        The beam (see `stepbeam.load_beam`, `stepbeam.paper_beam`).
    method : {"exact", "rmb", "fem"}
        Default ``"exact"``. ``"rmb"``: the rigid multibody method of Salinic & Nikolic (2013);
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
    >>> modal_analysis(paper_beam()).method
    'exact'
    """
    solver, n_modes = checked_call(method, n_modes, options)
    check_instance("beam", beam, Beam)
    check_loadings(beam, method)
    start = time.perf_counter()
    try:
        result: ModalResult = solver(beam, n_modes, **options)
    except UnstableError as err:
        raise BeamError(_unstable_message(beam, method, options, str(err))) from None
    elapsed = time.perf_counter() - start
    for text in result.info.warnings:
        warnings.warn(text, AccuracyWarning, stacklevel=2)
    return replace(result, info=replace(result.info, time=elapsed))


def _unstable_message(beam: Beam, method: str, options: dict[str, Any], reason: str) -> str:
    """Why a modal analysis is refused: the loads exceed the first critical load."""
    try:
        first = buckling_analysis(beam, method, 1, **options).load_factors[0]
    except BeamError:  # no buckling solver, or none found: the method's reason stands
        return f"the beam buckles under its axial forces ({reason}): no free vibration"
    value = f"{first:.6g}" if abs(first - 1.0) > 1e-5 else f"{first:.12g}"  # (not "1")
    if first > 1.0:  # refused, but below the critical load: too close to it to resolve
        return (
            f"the beam is within {first - 1.0:.2g} of its first critical load (lambda_cr = "
            f"{value} of its axial forces) and the method cannot resolve its stability "
            f"there ({reason}): no modal analysis this close to buckling"
        )
    return (
        "compressive axial force above the first critical load: the beam buckles at load "
        f"factor lambda_cr = {value} of its axial forces ({reason}); a modal analysis "
        "needs lambda_cr > 1"
    )


def buckling_analysis(
    beam: Beam, method: str = DEFAULT_METHOD, n_modes: int = DEFAULT_MODES, **options: Any
) -> BucklingResult:
    """Critical load factors and buckled shapes of a stepped beam under its axial forces.

    Parameters
    ----------
    beam : Beam
        The beam, with its axial forces (`Segment.axial_force`, `Beam.gravity`) at load
        factor 1.
    method : {"exact", "rmb", "fem"}
        As for `modal_analysis` (default ``"exact"``).
    n_modes : int
        Number of buckling loads, lowest first.
    **options
        The method's keyword options, as for `modal_analysis`.

    Returns
    -------
    BucklingResult
        load_factors lambda_cr [-] (the beam buckles under lambda_cr times every axial
        force, gravity's included), shapes, info.

    Raises
    ------
    BeamError
        A beam with no axial force, or with no compression anywhere (it cannot buckle);
        a method that does not compute buckling loads; an invalid option.

    Notes
    -----
    Point masses do not change buckling loads (except through their weight under
    gravity); springs, supports and foundations do.
    """
    _, n_modes = checked_call(method, n_modes, options)
    check_instance("beam", beam, Beam)
    if not beam.has_axial_force:
        raise BeamError(
            "buckling: the beam carries no axial force, so it has no buckling load; give a "
            "segment an axial_force (compression < 0) or [loads] gravity"
        )
    least = beam.min_axial_force
    if least >= 0.0:
        raise BeamError(
            "buckling: every axial force is tensile or zero (the least is "
            f"{least:.6g} N), so the beam has no buckling load"
        )
    check_loadings(beam, method)
    if method not in BUCKLING:
        others = " or ".join(f"method={m!r}" for m in BUCKLING) or "no method does yet"
        raise BeamError(f"method {method!r} does not compute buckling loads yet; {others}")
    start = time.perf_counter()
    result = BUCKLING[method](beam, n_modes, **options)
    elapsed = time.perf_counter() - start
    for text in result.info.warnings:
        warnings.warn(text, AccuracyWarning, stacklevel=2)
    return replace(result, info=replace(result.info, time=elapsed))
