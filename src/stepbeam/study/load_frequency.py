"""The first natural frequencies against the load factor, from 0 to buckling.

The classic curve of a loaded column: under compression every frequency falls, the
first one to zero at the critical load factor lambda_cr (for a pinned-pinned column
omega_1^2 falls linearly, omega_1^2(lambda) = omega_1^2(0) (1 - lambda / lambda_cr)).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from .._plain import frozen_array
from ..analysis import (
    DEFAULT_METHOD,
    DEFAULT_MODES,
    buckling_analysis,
    checked_call,
    modal_analysis,
)
from ..errors import AccuracyWarning, BeamError, check_instance
from ..model import Beam
from ..model._checks import positive

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["LoadFrequencyCurve", "load_frequency_curve"]

#: Most load levels of one curve.
MAX_LEVELS = 10_000


@dataclass(frozen=True)
class LoadFrequencyCurve:
    """Natural frequencies of a beam at load factors from 0 upwards.

    Attributes
    ----------
    beam : Beam
        The beam at load factor 1.
    method : str
        The method that computed the frequencies (and lambda_cr).
    factors : ndarray, shape (levels,)
        Load factors lambda [-], from 0, ascending.
    omega : ndarray, shape (levels, n_modes)
        Angular frequencies [rad/s] at each load factor.
    critical : float or None
        The first critical load factor lambda_cr [-] (None for a beam that cannot
        buckle: every force tensile).
    """

    beam: Beam
    method: str
    factors: np.ndarray
    omega: np.ndarray
    critical: float | None

    def __post_init__(self) -> None:
        object.__setattr__(self, "factors", frozen_array(self.factors))
        object.__setattr__(self, "omega", frozen_array(self.omega))

    @property
    def frequency(self) -> np.ndarray:
        """(levels, n_modes) natural frequencies [Hz]."""
        return frozen_array(self.omega / (2.0 * math.pi))

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON: the method, lambda_cr and one row per load level."""
        return {
            "method": self.method,
            "beam": self.beam.title,
            "critical_load_factor": self.critical,
            "levels": [
                {"load_factor": float(f), "frequency": [float(v) for v in row]}
                for f, row in zip(self.factors, self.frequency, strict=True)
            ],
        }

    def plot(self, ax: Axes | None = None) -> Figure:
        """Draw the curve (needs matplotlib); see `stepbeam.post.plots.load_frequency_plot`."""
        from ..post.plots import load_frequency_plot

        return load_frequency_plot(self, ax=ax)


def load_frequency_curve(
    beam: Beam,
    method: str = DEFAULT_METHOD,
    n_modes: int = DEFAULT_MODES,
    *,
    levels: int = 50,
    max_factor: float | None = None,
    **options: Any,
) -> LoadFrequencyCurve:
    """The first natural frequencies at ``levels`` load factors from 0 towards buckling.

    Parameters
    ----------
    beam : Beam
        The beam at load factor 1 (its axial forces and gravity are scaled).
    method : {"exact", "rmb", "fem"}
        The method of every analysis, the buckling one included (default ``"exact"``).
    n_modes : int
        Number of modes at each level.
    levels : int
        Number of load factors, evenly spaced from 0 (included) to ``max_factor``
        (excluded when it is lambda_cr, where the first frequency is 0 and the beam has
        no free vibration).
    max_factor : float, optional
        The largest load factor. Default: the first critical load factor lambda_cr,
        which a beam that cannot buckle (no compression) does not have: it must then
        be given. A value at or above lambda_cr is refused.
    **options
        The method's options, as for `stepbeam.modal_analysis`.

    Returns
    -------
    LoadFrequencyCurve
        factors [-], omega [rad/s], critical (lambda_cr) [-].

    Raises
    ------
    BeamError
        A beam with no axial force, ``levels`` < 2 or above `MAX_LEVELS`, a
        ``max_factor`` missing (no compression) or at or beyond lambda_cr.

    Examples
    --------
    >>> from stepbeam import paper_beam
    >>> column = paper_beam().with_supports("pinned", "pinned")
    >>> column = column.with_segment(0, axial_force=-1.0)
    >>> curve = load_frequency_curve(column, "fem", 2, levels=3, elements=8)
    >>> curve.factors.shape, curve.omega.shape
    ((3,), (3, 2))
    """
    _, n_modes = checked_call(method, n_modes, options)
    check_instance("beam", beam, Beam)
    if isinstance(levels, bool) or not isinstance(levels, int | np.integer) or not (
        2 <= levels <= MAX_LEVELS
    ):
        raise BeamError(f"levels must be an integer in 2 .. {MAX_LEVELS}, got {levels!r}")
    if not beam.has_axial_force:
        raise BeamError(
            "load-frequency: the beam carries no axial force, so its frequencies do not "
            "change with a load factor; give a segment an axial_force or [loads] gravity"
        )
    critical = None
    if beam.min_axial_force < 0.0:
        critical = float(buckling_analysis(beam, method, 1, **options).load_factors[0])
    if max_factor is None:
        if critical is None:
            raise BeamError(
                "load-frequency: every axial force is tensile, so the beam does not buckle: "
                "give max_factor (--max-factor), the largest load factor"
            )
        top, endpoint = critical, False
    else:
        top = positive("load-frequency", "max_factor", max_factor, "-")
        if critical is not None and top >= critical:
            raise BeamError(
                f"load-frequency: max_factor must be below the critical load factor "
                f"lambda_cr = {critical:.6g}, got {max_factor!r}"
            )
        endpoint = True
    factors = np.linspace(0.0, top, int(levels), endpoint=endpoint)
    if method == "exact":
        omega = _exact_levels(beam, factors, n_modes, options)
    else:
        omega = np.array(
            [modal_analysis(beam.with_load_factor(f), method, n_modes, **options).omega
             for f in factors]
        )
    return LoadFrequencyCurve(beam, method, factors, omega, critical)


#: relative half-width of the first guessed brackets (the next level guessed equal to the
#: first), and the bounds of the later ones (a multiple of the last guess's error)
_FIRST_WIDTH = 0.1
_WIDTHS = (1e-6, 0.2)
_SAFETY = 8.0


def _exact_levels(
    beam: Beam, factors: np.ndarray, n_modes: int, options: dict[str, Any]
) -> np.ndarray:
    """The exact method's frequencies [rad/s] at every load factor, (levels, n_modes).

    Frequencies only (`stepbeam.methods.exact.frequencies`), each level from brackets
    around the roots extrapolated from the previous levels (omega^2 quadratic in the load
    factor through the last three), of a half-width `_SAFETY` times the last
    extrapolation's error; the Wittrick-Williams count decides every bracket, so the
    guesses only save time.
    """
    from ..methods.exact import frequencies

    tolerance = options.get("tolerance", 1e-12)
    rows: list[np.ndarray] = []
    width = np.full(n_modes, _FIRST_WIDTH)
    guess = None
    for level, factor in enumerate(factors):
        hint = None
        if rows:
            known = min(len(rows), 3)
            x = factors[level - known : level]
            y = np.array(rows[-known:]) ** 2
            coefficients = np.polyfit(x, y, known - 1)
            squared = np.array([np.polyval(c, factor) for c in coefficients.T])
            guess = np.sqrt(np.maximum(squared, 0.0))  # rigid-body modes: 0, not used
            hint = (guess, width)
        found = frequencies(beam.with_load_factor(float(factor)), n_modes, tolerance, hint)
        for text in found.warnings:
            warnings.warn(text, AccuracyWarning, stacklevel=3)
        if guess is not None:
            scale = np.maximum(found.omega, np.finfo(float).tiny)
            error = np.abs(guess - found.omega) / scale
            width = np.clip(_SAFETY * error, *_WIDTHS)
        rows.append(found.omega)
    return np.array(rows)
