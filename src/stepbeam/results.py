"""What a modal analysis returns: frozen result objects, never state on the beam."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from types import MappingProxyType
from typing import TYPE_CHECKING, Any, Literal, Self

import numpy as np

from ._plain import frozen_array, plain
from .errors import BeamError
from .model import Beam
from .model.beam import NODE_TOLERANCE

if TYPE_CHECKING:  # pragma: no cover
    import pandas as pd
    from matplotlib.figure import Figure

__all__ = [
    "BucklingResult",
    "ModalResult",
    "ModeShape",
    "Normalization",
    "RigidModeShape",
    "SolverInfo",
]

Normalization = Literal["max", "mass"]


@dataclass(frozen=True, kw_only=True)
class ModeShape:
    """The shape of one mode, evaluable at any x along the beam.

    Every method returns a subclass. Deflection w(x) is scaled as asked
    (``normalization="max"``: max |w| = 1 at its largest, positive, excursion;
    ``"mass"``: unit modal mass, w in m/sqrt(kg)); the other quantities follow
    from the same scale:

    - ``slope(x)``          w'(x) [1/m per unit of w]
    - ``bending_moment(x)`` M(x) = E I w''(x) [N*m per unit of w]
    - ``shear_force(x)``    V(x) = dM/dx [N per unit of w]

    Attributes
    ----------
    number : int
        Mode number, from 1 (rigid-body modes first).
    omega : float
        Angular frequency [rad/s].
    rigid : bool
        True for a rigid-body (zero-frequency) mode.
    scale : float
        Factor applied to the method's raw shape.
    span : float or None
        Length L of the beam [m]: the shape is evaluated on 0 <= x <= L only
        (`ModalResult` sets it; None leaves x unchecked).
    """

    number: int
    omega: float
    rigid: bool = False
    scale: float = 1.0
    span: float | None = None

    # -- to be provided by each method: the raw (unscaled) shape ------------------
    def _deflection(self, x: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def _slope(self, x: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def _bending_moment(self, x: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def _shear_force(self, x: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    def _modal_mass(self) -> float:
        """Kinetic-energy mass of the raw shape, sum m w^2 + J w'^2 [kg per unit of w^2]."""
        raise NotImplementedError

    def _sample_points(self) -> np.ndarray:
        """x [m] where the raw shape is sampled to find its largest deflection."""
        raise NotImplementedError

    def _samples(self) -> np.ndarray:
        """Raw deflections among which the largest is sought (default: at `_sample_points`)."""
        return self._deflection(self._sample_points())

    def _peak(self) -> float:
        """The raw value ``"max"`` scales to 1: the largest excursion of `_samples`."""
        values = self._samples()
        return float(largest_excursions(values, np.zeros(len(values), dtype=int), 1)[0])

    # -- public API ----------------------------------------------------------------
    def _at(self, x: float | Sequence[float] | np.ndarray) -> np.ndarray:
        """``x`` [m] as floats on the beam; within the node tolerance of an end, at it.

        Raises
        ------
        BeamError
            If ``x`` is not numbers, or lies off the beam (x < 0 or x > L).
        """
        try:
            at = np.asarray(x, dtype=float)
            if np.isnan(at).any() and any(v is None for v in np.asarray(x, dtype=object).flat):
                raise TypeError  # (None converts to NaN)
        except (TypeError, ValueError):
            shown = repr(x) if len(repr(x)) <= 80 else repr(x)[:77] + "..."
            raise BeamError(f"x must be a number or an array of numbers [m], got {shown}") from None
        span = self.span
        if span is None:
            return at
        tol = NODE_TOLERANCE * span
        outside = ~((at >= -tol) & (at <= span + tol))  # NaN is outside too
        if np.any(outside):
            bad = float(at[outside].flat[0]) if at.ndim else float(at)
            raise BeamError(
                f"x must lie on the beam, 0 <= x <= {span:g} m, got {bad!r}"
                + (f" (and {int(outside.sum()) - 1} more)" if outside.sum() > 1 else "")
            )
        clipped: np.ndarray = np.clip(at, 0.0, span)
        return clipped

    def deflection(self, x: float | Sequence[float] | np.ndarray) -> np.ndarray:
        """Deflection w at ``x`` [m], 0 <= x <= L."""
        return np.asarray(self.scale * self._deflection(self._at(x)))

    def slope(self, x: float | Sequence[float] | np.ndarray) -> np.ndarray:
        """Slope w' at ``x`` [m], 0 <= x <= L."""
        return np.asarray(self.scale * self._slope(self._at(x)))

    def bending_moment(self, x: float | Sequence[float] | np.ndarray) -> np.ndarray:
        """Bending moment M = E I w'' at ``x`` [m], 0 <= x <= L."""
        return np.asarray(self.scale * self._bending_moment(self._at(x)))

    def shear_force(self, x: float | Sequence[float] | np.ndarray) -> np.ndarray:
        """Shear force V = dM/dx at ``x`` [m], 0 <= x <= L."""
        return np.asarray(self.scale * self._shear_force(self._at(x)))

    @property
    def modal_mass(self) -> float:
        """Modal mass of the scaled shape [kg per unit of w^2]."""
        return self.scale**2 * self._modal_mass()

    @property
    def points(self) -> tuple[np.ndarray, np.ndarray] | None:
        """The method's own discrete points (x [m], w): RMB particles, FEM nodes, or None."""
        return None

    def _with(self, **changes: Any) -> Self:
        """A copy with ``changes`` to its fields (``scale``, ``span``).

        The copy keeps the values cached from the raw shape: they depend on neither.
        """
        new = object.__new__(type(self))
        new.__dict__.update(self.__dict__, **changes)
        return new

    def normalized(self, normalization: Normalization) -> Self:
        """A copy scaled to unit maximum deflection (``"max"``) or unit modal mass (``"mass"``)."""
        if normalization == "mass":
            raw = self._modal_mass()
            return self._with(scale=1.0 / math.sqrt(raw) if raw > 0 else 1.0)
        if normalization == "max":  # the largest excursion made positive
            peak = self._peak()
            return self._with(scale=1.0 / peak if peak != 0 else 1.0)
        raise ValueError(f"normalization must be 'max' or 'mass', got {normalization!r}")


def largest_excursions(values: np.ndarray, group: np.ndarray, n_groups: int) -> np.ndarray:
    """The largest excursion of every group of ``values`` (none empty).

    The value of largest magnitude; of (near) ties, within 1e-9 relative, the last one
    (sample points in ascending x: the one farthest right).

    Parameters
    ----------
    values : ndarray, shape (n,)
        Raw deflections (or rotations) of several shapes.
    group : ndarray of int, shape (n,)
        The shape, 0 .. ``n_groups`` - 1, of every value.
    n_groups : int
        Number of shapes.

    Returns
    -------
    ndarray, shape (n_groups,)
    """
    size = np.abs(values)
    top = np.zeros(n_groups)
    np.maximum.at(top, group, size)
    near = np.flatnonzero(size >= (1 - 1e-9) * top[group])
    last = np.zeros(n_groups, dtype=int)
    np.maximum.at(last, group[near], near)
    out: np.ndarray = values[last]
    return out


@dataclass(frozen=True, kw_only=True)
class RigidModeShape(ModeShape):
    """A rigid-body mode w(x) = a + b x of an unrestrained beam (omega = 0).

    ``mass_matrix`` is the 2x2 matrix of the beam's kinetic energy in (a, b).
    """

    a: float
    b: float
    length: float
    mass_matrix: tuple[tuple[float, float], tuple[float, float]]
    rigid: bool = True

    def _deflection(self, x: np.ndarray) -> np.ndarray:
        return np.asarray(self.a + self.b * x)

    def _slope(self, x: np.ndarray) -> np.ndarray:
        return np.full_like(x, self.b)

    def _bending_moment(self, x: np.ndarray) -> np.ndarray:
        return np.zeros_like(x)

    def _shear_force(self, x: np.ndarray) -> np.ndarray:
        return np.zeros_like(x)

    def _modal_mass(self) -> float:
        v = np.array([self.a, self.b])
        return float(v @ np.array(self.mass_matrix) @ v)

    def _sample_points(self) -> np.ndarray:
        return np.array([0.0, self.length])


@dataclass(frozen=True)
class SolverInfo:
    """Facts about one solver run.

    Attributes
    ----------
    method : str
        ``"rmb"``, ``"exact"`` or ``"fem"``.
    options : Mapping
        The options the method ran with, defaults filled in.
    degrees_of_freedom : int
        Size of the discrete model (RMB: joint coordinates; FEM: free nodal
        displacements; exact: unknowns of the assembled dynamic stiffness).
    time : float
        Wall-clock time of the run [s].
    iterations : int or None
        Iterations of the eigensolver or root finder, where it counts them.
    warnings : tuple of str
        Accuracy trouble the method noticed (also issued as `AccuracyWarning`).
    details : Mapping
        Method-specific facts (formulation, ranks, condition numbers ...).
    """

    method: str
    options: Mapping[str, Any] = field(default_factory=dict)
    degrees_of_freedom: int = 0
    time: float = 0.0
    iterations: int | None = None
    warnings: tuple[str, ...] = ()
    details: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "options", MappingProxyType(dict(self.options)))
        object.__setattr__(self, "details", MappingProxyType(dict(self.details)))
        object.__setattr__(self, "warnings", tuple(self.warnings))

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON (options and details made JSON-ready)."""
        return {
            "method": self.method,
            "options": plain(dict(self.options)),
            "degrees_of_freedom": self.degrees_of_freedom,
            "time": self.time,
            "iterations": self.iterations,
            "warnings": list(self.warnings),
            "details": plain(dict(self.details)),
        }


@dataclass(frozen=True)
class ModalResult:
    """Natural frequencies and mode shapes of a beam, from one method.

    Attributes
    ----------
    beam : Beam
        The beam analysed (unchanged).
    method : str
        The method's name.
    shapes : tuple of ModeShape
        One shape per mode, lowest first (each carries its omega and rigid flag).
    info : SolverInfo
        Solver facts: degrees of freedom, time, warnings.
    omega : ndarray, shape (n_modes,)
        Angular frequencies [rad/s], ascending; rigid-body modes (0) first.
    rigid : ndarray of bool, shape (n_modes,)
        True for rigid-body modes.

    Examples
    --------
    >>> from stepbeam import modal_analysis, paper_beam
    >>> result = modal_analysis(paper_beam(), method="rmb", n_modes=3, divisions=1)
    >>> result.lam.round(5).tolist()
    [2.50875, 4.41772, 5.75408]
    """

    beam: Beam
    method: str
    shapes: tuple[ModeShape, ...]
    info: SolverInfo

    def __post_init__(self) -> None:
        length = self.beam.length
        shapes = tuple(
            s if s.span is not None else s._with(span=length) for s in self.shapes
        )
        object.__setattr__(self, "shapes", shapes)

    @cached_property
    def omega(self) -> np.ndarray:
        """Angular frequencies [rad/s], shape (n_modes,), ascending; rigid-body modes first."""
        return frozen_array([s.omega for s in self.shapes])

    @cached_property
    def rigid(self) -> np.ndarray:
        """True for rigid-body modes, shape (n_modes,)."""
        return frozen_array([s.rigid for s in self.shapes], dtype=bool)

    @property
    def n_modes(self) -> int:
        """Number of modes, rigid-body modes included."""
        return len(self.shapes)

    @property
    def frequency(self) -> np.ndarray:
        """Natural frequencies f = omega / (2 pi) [Hz]."""
        return frozen_array(self.omega / (2.0 * math.pi))

    @property
    def lam(self) -> np.ndarray:
        """Frequency coefficients lambda_i = (omega_i^2 rho_1 A_1 L^4 / (E_1 I_1))^(1/4) [-]."""
        return frozen_array(self.beam.frequency_coefficient(self.omega))

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON: method, beam title, modes and solver facts."""
        modes = [
            {
                "number": int(k + 1),
                "omega": float(w),
                "frequency": float(f),
                "lambda": float(lam),
                "rigid": bool(r),
            }
            for k, (w, f, lam, r) in enumerate(
                zip(self.omega, self.frequency, self.lam, self.rigid, strict=True)
            )
        ]
        return {
            "method": self.method,
            "beam": self.beam.title,
            "modes": modes,
            "info": self.info.to_dict(),
        }

    def to_dataframe(self) -> pd.DataFrame:
        """One row per mode (index ``mode``, from 1), units in the column names.

        Columns ``frequency_hz`` [Hz], ``omega_rad_s`` [rad/s], ``lambda`` [-],
        ``rigid``; ``frame.attrs`` holds the units, the method, the beam's title and
        the options. Needs pandas (``pip install 'stepbeam[dataframe]'``).

        Raises
        ------
        ImportError
            Without pandas, with the line to install it.
        """
        from .post.frames import result_frame

        return result_frame(self)

    def _repr_html_(self) -> str:
        """A notebook's view: the frequencies in Hz first, then omega and lambda."""
        from .post.notebook import result_html

        return result_html(self)

    def plot(
        self, modes: Sequence[int] | None = None, ax: Any = None, **options: Any
    ) -> Figure:
        """Plot the mode shapes (needs matplotlib); see `stepbeam.post.plots.mode_shapes_plot`.

        ``options`` are those of `mode_shapes_plot` (``panels``, ``lam``, ``markers`` ...).
        """
        from .post.plots import mode_shapes_plot

        return mode_shapes_plot(self, modes=modes, ax=ax, **options)

    def __repr__(self) -> str:
        hz = ", ".join(f"{v:.6g}" for v in self.frequency)
        return (
            f"ModalResult(method={self.method!r}, n_modes={self.n_modes}, "
            f"frequency_hz=[{hz}], dofs={self.info.degrees_of_freedom}, "
            f"time={self.info.time:.3g} s)"
        )


@dataclass(frozen=True)
class BucklingResult:
    """Critical load factors and buckled shapes of a beam, from one method.

    The load factor lambda multiplies every axial force of the beam (the segments' own
    and gravity's): the beam buckles under lambda times its loads.

    Attributes
    ----------
    beam : Beam
        The beam analysed, at load factor 1 (unchanged).
    method : str
        The method's name.
    load_factors : ndarray, shape (n_modes,)
        Critical load factors lambda_cr [-], ascending, all > 0.
    shapes : tuple of ModeShape
        One buckled shape per load factor (``omega`` is 0; scaled to max |w| = 1).
    info : SolverInfo
        Solver facts.
    """

    beam: Beam
    method: str
    load_factors: np.ndarray
    shapes: tuple[ModeShape, ...]
    info: SolverInfo

    def __post_init__(self) -> None:
        object.__setattr__(self, "load_factors", frozen_array(self.load_factors))
        length = self.beam.length
        shapes = tuple(
            s if s.span is not None else s._with(span=length) for s in self.shapes
        )
        object.__setattr__(self, "shapes", shapes)
        if len(shapes) != self.load_factors.size:
            raise BeamError(
                f"buckling result: {self.load_factors.size} load factors but {len(shapes)} shapes"
            )

    @property
    def n_modes(self) -> int:
        """Number of buckling modes."""
        return int(self.load_factors.size)

    @cached_property
    def max_compression(self) -> np.ndarray:
        """The largest compressive force along the beam at each critical load [N], > 0."""
        return frozen_array(self.load_factors * -self.beam.min_axial_force)

    def to_dict(self) -> dict[str, Any]:
        """Plain data for JSON: method, beam title, modes (load factors) and solver facts."""
        modes = [
            {"number": k + 1, "load_factor": float(f), "max_compression": float(p)}
            for k, (f, p) in enumerate(zip(self.load_factors, self.max_compression, strict=True))
        ]
        return {
            "method": self.method,
            "beam": self.beam.title,
            "modes": modes,
            "info": self.info.to_dict(),
        }

    def __repr__(self) -> str:
        factors = ", ".join(f"{v:.6g}" for v in self.load_factors)
        return (
            f"BucklingResult(method={self.method!r}, load_factors=[{factors}], "
            f"dofs={self.info.degrees_of_freedom}, time={self.info.time:.3g} s)"
        )
