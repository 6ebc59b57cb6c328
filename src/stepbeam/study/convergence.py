"""Convergence studies in the layout of the paper's Table 1.

For a list of divisions p (RMB) or elements per segment (FEM), the frequency coefficients
lambda_i with their error against the exact solution (eq. 16 of Salinic & Nikolic 2013),

    error = (approximate value / exact value - 1) * 100 %,

the observed order of convergence, and a Richardson-extrapolated row built from the two
finest results with the method's theoretical order (`THEORETICAL_ORDER`).

A mode's Richardson value is *flagged* (kept in `ConvergenceStudy.richardson`, with its
reason in `ConvergenceStudy.richardson_flags`; the CLI table leaves it out and says why
in a footnote) unless the two finest rows are in the asymptotic range:

1. the observed order between them is measurable and within `ORDER_BAND` of the
   theoretical order (a mode that diverges, or whose error changes sign, is not);
2. the extrapolation moves the finest value by less than the last difference
   ``|fine - coarse|`` (it interpolates the trend, it does not leap beyond it);
3. where the exact solution is known, the extrapolated value is not farther from it than
   the finest row (beyond the `ROUNDING_FLOOR`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import TYPE_CHECKING, Any

import numpy as np

from .._plain import error_percent, frozen_array, plain, relative_error
from ..analysis import DEFAULT_MODES, modal_analysis
from ..errors import BeamError
from ..model import Beam, PointMass, Spring

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.figure import Figure

__all__ = [
    "DEFAULT_STEPS",
    "MAX_STUDY_DOFS",
    "ORDER_BAND",
    "SYMMETRIC_ORDER",
    "THEORETICAL_ORDER",
    "ConvergenceStudy",
    "convergence_study",
    "mirror_symmetric",
    "study_cost",
]

#: Relative errors below this are taken as rounding, not discretization, in order fits.
ROUNDING_FLOOR = 1e-12

_DISCRETIZATION = {"rmb": "divisions", "fem": "elements"}

#: Order of convergence of lambda_i (and omega_i) in the divisions per segment, by method
#: and option: RMB with the paper's disposition 3 (Salinic & Nikolic 2013, Table 1), with
#: Simpson's disposition 4; Hermite FEM with the consistent mass 4 (omega^2 ~ h^4, and
#: lambda ~ omega^(1/2) has the same order), with the lumped mass 2. Measured on the
#: paper's beam with all 16 pairs of classical end conditions (tests/test_convergence_flags.py).
#: A beam that is its own mirror image (`mirror_symmetric`) gains an order with the
#: paper's disposition (`SYMMETRIC_ORDER`).
THEORETICAL_ORDER: dict[tuple[str, str], int] = {
    ("rmb", "paper"): 3,
    ("rmb", "simpson"): 4,
    ("fem", "consistent"): 4,
    ("fem", "lumped"): 2,
}
_ORDER_OPTION = {"rmb": ("disposition", "paper"), "fem": ("mass", "consistent")}
#: RMB with the paper's disposition on a beam that is its own mirror image: order 4, the
#: leading error of its one-sided particle layout being odd under x -> L - x and
#: cancelling between the two halves (measured 3.95-4.25 on symmetric stepped beams:
#: clamped, pinned with two masses, free-free, the shaft example with its disc and
#: bearings, under axial force and on a foundation; tests/test_convergence_flags.py)
SYMMETRIC_ORDER = 4

#: A Richardson value is trusted only where the observed order is within this of the
#: theoretical order.
ORDER_BAND = 1.0

#: Largest total cost of a study, in degrees of freedom summed over its rows (each row
#: counted as at least `ROW_COST`): about 25 s of RMB (fast formulation) on a 2020 laptop.
MAX_STUDY_DOFS = 20_000_000
#: The fixed cost of one row (model set-up, eigensolver start), in degrees of freedom.
ROW_COST = 1000
#: Degrees of freedom per division of a segment, by method and option (an estimate made
#: before any model is built; rmb: 6 joint coordinates per division, 4 with Simpson's
#: disposition; fem: a deflection and a slope per node).
_DOFS_PER_DIVISION = {
    ("rmb", "paper"): 6,
    ("rmb", "simpson"): 4,
    ("fem", "consistent"): 2,
    ("fem", "lumped"): 2,
}


#: the orders `_difference_order` looks for a solution in
_ORDER_RANGE = (1e-3, 40.0)


def _difference_order(a: float, b: float, c: float, ratio: float) -> float:
    """The order q of lambda(p) = lambda_inf + C p^-q from three rows p = a < b < c.

    ``ratio`` is their differences' |lambda(b) - lambda(a)| / |lambda(c) - lambda(b)|. The
    root of (a^-q - b^-q) / (b^-q - c^-q) = ratio, which increases with q from
    ln(b/a) / ln(c/b) at q -> 0 (Brent's method, `scipy.optimize.brentq`); NaN where
    ``ratio`` is not finite or no order in `_ORDER_RANGE` fits it.
    """
    if not math.isfinite(ratio) or ratio <= 0.0:
        return math.nan
    from scipy.optimize import brentq

    def gap(q: float) -> float:
        return float((a**-q - b**-q) / (b**-q - c**-q) - ratio)

    low, high = _ORDER_RANGE
    if not gap(low) < 0.0 < gap(high):
        return math.nan
    return float(brentq(gap, low, high, xtol=1e-12, rtol=1e-12))


def mirror_symmetric(beam: Beam) -> bool:
    """Whether ``beam`` is its own mirror image (x -> L - x), segment by segment.

    The same segments in reverse order, the same support at both ends, and its masses and
    springs at mirrored positions (to 1e-9 of its length); a beam under gravity is not
    (its axial force varies one way). A uniform beam cut unevenly is not either: the
    divisions of its segments are not mirrored.
    """
    if beam.gravity or beam.left != beam.right or beam.segments != beam.segments[::-1]:
        return False
    mirror = beam.reversed()
    tolerance = 1e-9 * beam.length
    pairs: tuple[tuple[Sequence[PointMass | Spring], Sequence[PointMass | Spring]], ...] = (
        (beam.masses, mirror.masses), (beam.springs, mirror.springs))
    for own, mirrored in pairs:
        if len(own) != len(mirrored):
            return False
        ours = sorted(own, key=lambda item: item.position)
        theirs = sorted(mirrored, key=lambda item: item.position)
        for a, b in zip(ours, theirs, strict=True):
            if abs(a.position - b.position) > tolerance or replace(a, position=0.0) != replace(
                b, position=0.0
            ):
                return False
    return True


@dataclass(frozen=True)
class ConvergenceStudy:
    """Frequency coefficients of one method for a sequence of refinements.

    Attributes
    ----------
    beam : Beam
        The beam studied.
    method : str
        ``"rmb"`` or ``"fem"``.
    divisions : ndarray of int, shape (n_rows,)
        Divisions per segment (RMB) or elements per segment (FEM), ascending.
    lam : ndarray, shape (n_rows, n_modes)
        Frequency coefficients lambda_i of each row.
    degrees_of_freedom : ndarray of int, shape (n_rows,)
        Size of each model.
    times : ndarray, shape (n_rows,)
        Solution time of each row [s].
    exact : ndarray, shape (n_modes,) or None
        Exact lambda_i (the reference), None if it was not computed.
    options : Mapping
        The method options given for every row.
    row_options : tuple of Mapping
        The options each row ran with, defaults resolved (e.g. the formulation
        that ``formulation="auto"`` chose).
    """

    beam: Beam
    method: str
    divisions: np.ndarray
    lam: np.ndarray
    degrees_of_freedom: np.ndarray
    times: np.ndarray
    exact: np.ndarray | None
    options: Mapping[str, Any] = field(default_factory=dict)
    row_options: tuple[Mapping[str, Any], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "divisions", frozen_array(self.divisions, int))
        object.__setattr__(self, "lam", frozen_array(self.lam))
        object.__setattr__(self, "degrees_of_freedom", frozen_array(self.degrees_of_freedom, int))
        object.__setattr__(self, "times", frozen_array(self.times))
        if self.exact is not None:
            object.__setattr__(self, "exact", frozen_array(self.exact))
        object.__setattr__(self, "options", MappingProxyType(dict(self.options)))
        object.__setattr__(
            self, "row_options", tuple(MappingProxyType(dict(o)) for o in self.row_options)
        )

    @property
    def n_modes(self) -> int:
        """Number of modes in each row."""
        return int(self.lam.shape[1])

    @property
    def error_percent(self) -> np.ndarray | None:
        """(lambda / exact - 1) * 100 [%] (eq. 16), shape (n_rows, n_modes); None without exact."""
        if self.exact is None:
            return None
        return frozen_array(error_percent(self.lam, self.exact))

    @property
    def relative_error(self) -> np.ndarray | None:
        """|lambda / exact - 1|, shape (n_rows, n_modes); None without exact."""
        if self.exact is None:
            return None
        return frozen_array(np.abs(relative_error(self.lam, self.exact)))

    @property
    def local_order(self) -> np.ndarray:
        """Order between each row and the previous one, shape (n_rows, n_modes); NaN for row 1.

        From the errors against the exact solution where it is known (and both errors are
        above `ROUNDING_FLOOR`), else from the differences of three successive rows (any
        steps: `_difference_order`).
        """
        p = self.divisions.astype(float)
        out = np.full(self.lam.shape, np.nan)
        err = self.relative_error
        if err is not None:
            for i in range(1, len(p)):
                ok = (err[i - 1] > ROUNDING_FLOOR) & (err[i] > ROUNDING_FLOOR)
                with np.errstate(divide="ignore", invalid="ignore"):
                    order = np.log(err[i - 1] / err[i]) / np.log(p[i] / p[i - 1])
                out[i] = np.where(ok, order, np.nan)
            return frozen_array(out)
        for i in range(2, len(p)):
            d1 = np.abs(self.lam[i - 1] - self.lam[i - 2])
            d2 = np.abs(self.lam[i] - self.lam[i - 1])
            r1, r2 = p[i - 1] / p[i - 2], p[i] / p[i - 1]
            ok = (d2 > ROUNDING_FLOOR * np.abs(self.lam[i])) & (d1 > 0)
            if np.isclose(r1, r2):  # steps in a constant ratio: the order in closed form
                with np.errstate(divide="ignore", invalid="ignore"):
                    order = np.log(d1 / d2) / np.log(r2)
            else:
                with np.errstate(divide="ignore", invalid="ignore"):
                    order = np.array([_difference_order(p[i - 2], p[i - 1], p[i], q)
                                      for q in d1 / d2])
            out[i] = np.where(ok, order, np.nan)
        return frozen_array(out)

    @property
    def observed_order(self) -> np.ndarray:
        """Order of convergence of each mode from the finest rows it can be measured on."""
        local = self.local_order
        out = np.full(self.n_modes, np.nan)
        for k in range(self.n_modes):
            valid = np.flatnonzero(np.isfinite(local[:, k]))
            if len(valid):
                out[k] = local[valid[-1], k]
        return frozen_array(out)

    @property
    def theoretical_order(self) -> int | None:
        """Order of convergence of the method as run (`THEORETICAL_ORDER`), None if unknown."""
        if self.method not in _ORDER_OPTION:
            return None
        name, default = _ORDER_OPTION[self.method]
        used = self.row_options[-1] if self.row_options else self.options
        option = str(used.get(name, default))
        if (self.method, option) == ("rmb", "paper") and mirror_symmetric(self.beam):
            return SYMMETRIC_ORDER
        return THEORETICAL_ORDER.get((self.method, option))

    @property
    def richardson_order(self) -> int | None:
        """The integer order used for extrapolation, None without a measurable order.

        The method's `theoretical_order` (an unknown method: the rounded median of the
        observed orders).
        """
        orders = self.observed_order
        orders = orders[np.isfinite(orders)]
        if len(orders) == 0 or len(self.divisions) < 2:
            return None
        theory = self.theoretical_order
        if theory is not None:
            return theory
        return max(1, int(round(float(np.median(orders)))))

    @property
    def richardson(self) -> np.ndarray | None:
        """Richardson extrapolation of the two finest rows with `richardson_order`.

        Every mode is extrapolated; see `richardson_flags` for those not to be trusted.
        """
        order = self.richardson_order
        if order is None:
            return None
        p_c, p_f = float(self.divisions[-2]), float(self.divisions[-1])
        coarse, fine = self.lam[-2], self.lam[-1]
        return frozen_array(fine + (fine - coarse) / ((p_f / p_c) ** order - 1.0))

    @property
    def richardson_flags(self) -> tuple[str | None, ...] | None:
        """Per mode, why its Richardson value is not to be trusted (None: trusted).

        None when there is no Richardson row. The criteria are those of the module
        docstring: observed order within `ORDER_BAND` of the theoretical order, a
        correction smaller than the last difference, and no farther from the exact
        value than the finest row.
        """
        rich = self.richardson
        order = self.richardson_order
        if rich is None or order is None:
            return None
        observed = self.observed_order_finest
        theory = self.theoretical_order
        expected = theory if theory is not None else order
        fine, coarse = self.lam[-1], self.lam[-2]
        flags: list[str | None] = []
        for k in range(self.n_modes):
            if fine[k] == coarse[k]:
                flags.append(None)  # nothing to extrapolate (rigid-body mode, converged)
                continue
            q = float(observed[k])
            reason: str | None = None
            if not math.isfinite(q):
                reason = (
                    "order not measurable between the two finest rows (errors at "
                    "rounding level, or too few rows)"
                )
            elif abs(q - expected) > ORDER_BAND:
                reason = (
                    f"observed order {q:.2f} is not within {ORDER_BAND:g} of the "
                    f"theoretical order {expected}: not in the asymptotic range"
                )
            elif abs(rich[k] - fine[k]) >= abs(fine[k] - coarse[k]):
                reason = "the extrapolation moves more than the last difference"
            elif self.exact is not None:
                e_rich = abs(rich[k] - self.exact[k])
                e_fine = abs(fine[k] - self.exact[k])
                if e_rich > e_fine and e_rich > ROUNDING_FLOOR * abs(self.exact[k]):
                    reason = "the extrapolation is farther from the exact value than the finest row"
            flags.append(reason)
        return tuple(flags)

    @property
    def observed_order_finest(self) -> np.ndarray:
        """Order between the two finest rows, per mode (NaN where not measurable)."""
        if len(self.divisions) < 2:
            return frozen_array(np.full(self.n_modes, np.nan))
        return frozen_array(self.local_order[-1])

    @property
    def richardson_error_percent(self) -> np.ndarray | None:
        """Error of eq. (16) of the Richardson row [%]; None without exact values."""
        rich = self.richardson
        if rich is None or self.exact is None:
            return None
        return frozen_array(error_percent(rich, self.exact))

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON (undefined values, such as NaN orders, become None)."""
        clean = plain
        errors = self.error_percent
        local = self.local_order
        flags = self.richardson_flags
        rows = [
            {
                "divisions": int(p),
                "degrees_of_freedom": int(n),
                "time": float(t),
                "lambda": clean(self.lam[i]),
                "error_percent": clean(errors[i]) if errors is not None else None,
                "order": clean(local[i]),
                "options": dict(self.row_options[i]) if self.row_options else {},
            }
            for i, (p, n, t) in enumerate(
                zip(self.divisions, self.degrees_of_freedom, self.times, strict=True)
            )
        ]
        data: dict[str, Any] = plain({
            "method": self.method,
            "beam": self.beam.title,
            "n_modes": self.n_modes,
            "discretization": _DISCRETIZATION.get(self.method, "divisions"),
            "options": {k: v for k, v in self.options.items()},
            "exact": clean(self.exact),
            "rows": rows,
            "observed_order": clean(self.observed_order),
            "theoretical_order": self.theoretical_order,
            "richardson": {
                "order": self.richardson_order,
                "lambda": clean(self.richardson),
                "error_percent": clean(self.richardson_error_percent),
                "flagged": list(flags) if flags is not None else None,
            },
        })
        return data

    def to_dataframe(self) -> pd.DataFrame:
        """One row per (refinement, mode), index ``divisions`` (RMB) or ``elements`` (FEM).

        Columns ``frequency_hz`` [Hz], ``omega_rad_s`` [rad/s], ``lambda`` [-],
        ``error_percent`` [%], ``order`` [-], ``degrees_of_freedom``, ``time_s`` [s];
        the exact and Richardson values and the Richardson flags are in
        ``frame.attrs``. Needs pandas (``pip install 'stepbeam[dataframe]'``;
        without it ImportError says so).
        """
        from ..post.frames import study_frame

        return study_frame(self)

    def _repr_html_(self) -> str:
        """A notebook's view: f [Hz] per row and mode, the exact and Richardson rows."""
        from ..post.notebook import study_html

        return study_html(self)

    def plot(self, ax: Any = None) -> Figure:
        """Log-log error against degrees of freedom (needs matplotlib)."""
        from ..post.plots import convergence_plot

        return convergence_plot([self], ax=ax)


def convergence_study(
    beam: Beam,
    method: str = "rmb",
    n_modes: int = DEFAULT_MODES,
    *,
    divisions: Sequence[int] | None = None,
    elements: Sequence[int] | None = None,
    reference: bool = True,
    progress: Callable[[int, int, int], None] | None = None,
    **options: Any,
) -> ConvergenceStudy:
    """Run ``method`` for every number of divisions and compare with the exact solution.

    Parameters
    ----------
    beam : Beam
        The beam.
    method : {"rmb", "fem"}
        The discrete method to study.
    n_modes : int
        Number of modes in each row.
    divisions : sequence of int, optional
        RMB: the divisions per segment of the rows (default 1, 2, 3: Table 1).
    elements : sequence of int, optional
        FEM: the elements per segment of the rows (default 1, 2, 4, 8).
        Each list is sorted ascending, duplicates removed; a method is refined only by
        its own option (``divisions`` for RMB, ``elements`` for FEM).
    reference : bool
        Compute the exact solution as the reference (default True).
    progress : callable, optional
        Called as ``progress(row, n_rows, divisions)`` after each row.
    **options
        Further options of the method (``formulation``, ``disposition``, ``mass`` ...).

    Returns
    -------
    ConvergenceStudy

    Raises
    ------
    BeamError
        For an invalid option, or a study whose estimated cost (degrees of freedom
        summed over the rows) exceeds `MAX_STUDY_DOFS`.

    Examples
    --------
    >>> from stepbeam import paper_beam
    >>> study = convergence_study(paper_beam(), "rmb", 3, divisions=[1, 2, 3])
    >>> study.error_percent[0].round(3).tolist()
    [-0.054, -0.623, -1.126]
    """
    if method not in _DISCRETIZATION:
        raise BeamError(
            f"method must be one of 'rmb', 'fem' for a convergence study, got {method!r}"
        )
    key = _DISCRETIZATION[method]
    given = {"divisions": divisions, "elements": elements}
    other = next(k for k in given if k != key)
    if given[other] is not None:
        raise BeamError(
            f"{other} applies to method {'fem' if other == 'elements' else 'rmb'!r}; "
            f"method {method!r} is refined by {key}"
        )
    steps = given[key]
    if steps is None:
        steps = DEFAULT_STEPS[method]
    if isinstance(steps, int | np.integer) or isinstance(steps, str):
        raise BeamError(f"{key} must be a list of integers >= 1, got {steps!r}")
    try:
        values = sorted({_whole(p) for p in steps})
    except (TypeError, ValueError):
        values = []
    if not values or values[0] < 1:
        raise BeamError(f"{key} must be a list of integers >= 1, got {list(steps)!r}")
    _check_cost(beam, method, values, options)
    lam, dofs, times = [], [], []
    resolved: list[dict[str, Any]] = []
    for row, p in enumerate(values, start=1):
        result = modal_analysis(beam, method, n_modes, **{key: p}, **options)
        lam.append(result.lam)
        dofs.append(result.info.degrees_of_freedom)
        times.append(result.info.time)
        resolved.append({k: v for k, v in result.info.options.items() if k != key})
        if progress is not None:
            progress(row, len(values), p)
    exact = modal_analysis(beam, "exact", n_modes).lam if reference else None
    return ConvergenceStudy(
        beam=beam,
        method=method,
        divisions=np.array(values),
        lam=np.array(lam),
        degrees_of_freedom=np.array(dofs),
        times=np.array(times),
        exact=exact,
        options=options,
        row_options=tuple(resolved),
    )


#: The rows of a study when none are given, per method (RMB: the paper's Table 1).
DEFAULT_STEPS: dict[str, tuple[int, ...]] = {"rmb": (1, 2, 3), "fem": (1, 2, 4, 8)}


def _whole(value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise TypeError(value)
    return int(value)


def study_cost(beam: Beam, method: str, divisions: Sequence[int], **options: Any) -> int:
    """Estimated cost of a study: degrees of freedom summed over its rows.

    Each row counts ``k * n * p`` unknowns (``n`` segments after the cuts at point masses
    and springs, ``p`` divisions, ``k`` unknowns per division: `_DOFS_PER_DIVISION`), and
    at least `ROW_COST`. Computed before any model is built.
    """
    name, default = _ORDER_OPTION[method]
    per = _DOFS_PER_DIVISION.get((method, str(options.get(name, default))), 6)
    pieces = beam.split_at_attachments().n_segments
    return int(sum(max(per * pieces * int(p), ROW_COST) for p in divisions))


def _check_cost(beam: Beam, method: str, divisions: Sequence[int], options: Any) -> None:
    cost = study_cost(beam, method, divisions, **options)
    if cost > MAX_STUDY_DOFS:
        raise BeamError(
            f"divisions: {len(divisions)} rows up to {max(divisions)} per segment would solve "
            f"about {cost:.3g} degrees of freedom in all, more than the limit of "
            f"{MAX_STUDY_DOFS:.3g} (MAX_STUDY_DOFS); give fewer or coarser rows"
        )
