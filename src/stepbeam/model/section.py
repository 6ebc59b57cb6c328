"""Cross-sections: the area and second moment of area that bending needs.

Every section is an immutable value with ``area`` [m^2], ``second_moment`` [m^4]
(about the bending axis), ``depth`` [m] (its extent in the plane of bending, used
for drawing) and ``to_dict()`` (the beam-file form).

For Timoshenko theory a section also has a shear coefficient kappa [-] (the shear
area is kappa A): given as ``shear_coefficient`` or ``shear_area`` (at most one),
else Cowper's (1966) value for the circle, the tube and the rectangle
(`shear_factor`, which needs Poisson's ratio). A `GenericSection` has no shape, so it
needs one of them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

from ..errors import BeamError
from ._checks import in_range, positive, shown, to_float

__all__ = [
    "BUILT_IN_SECTIONS",
    "Circle",
    "GenericSection",
    "Rectangle",
    "Section",
    "Tube",
    "shear_factor",
]


def _shear_data(section: object) -> None:
    """Check the optional ``shear_coefficient`` / ``shear_area`` of a section."""
    kappa = getattr(section, "shear_coefficient", None)
    area = getattr(section, "shear_area", None)
    if kappa is not None and area is not None:
        raise BeamError(
            "section: give shear_coefficient or shear_area, not both, got "
            f"shear_coefficient = {shown(kappa)} and shear_area = {shown(area)}"
        )
    if kappa is not None:
        number = to_float(kappa)
        if number is None or not (math.isfinite(number) and 0.0 < number <= 2.0):
            raise BeamError(
                f"section: shear_coefficient must be a finite number in (0, 2] [-], "
                f"got {shown(kappa)}"
            )
        object.__setattr__(section, "shear_coefficient", number)
    if area is not None:
        object.__setattr__(section, "shear_area", positive("section", "shear_area", area, "m^2"))


def _shear_dict(section: object) -> dict[str, float | str]:
    out: dict[str, float | str] = {}
    for key in ("shear_coefficient", "shear_area"):
        value = getattr(section, key, None)
        if value is not None:
            out[key] = value
    return out


def shear_factor(section: Section, poisson_ratio: float | None) -> float | None:
    """The shear coefficient kappa [-] of a section (kappa A is its shear area).

    Parameters
    ----------
    section : Section
        Any section; ``shear_coefficient`` or ``shear_area`` if it has them.
    poisson_ratio : float or None
        nu [-] of the material, for Cowper's coefficients.

    Returns
    -------
    float or None
        The given coefficient, ``shear_area / area``, or Cowper's (1966) value for a
        circle 6 (1 + nu) / (7 + 6 nu), a rectangle 10 (1 + nu) / (12 + 11 nu) or a tube;
        None when it cannot be known (a generic section, or no nu for a shape).
    """
    kappa = getattr(section, "shear_coefficient", None)
    if kappa is not None:
        return float(kappa)
    area = getattr(section, "shear_area", None)
    if area is not None:
        return float(area) / float(section.area)
    if poisson_ratio is None:
        return None
    # Cowper's formulas live with the member functions (imported here, not at the top:
    # the methods import the model)
    from ..methods._timoshenko import cowper_circle, cowper_rectangle, cowper_tube

    if isinstance(section, Circle):
        return cowper_circle(poisson_ratio)
    if isinstance(section, Rectangle):
        return cowper_rectangle(poisson_ratio)
    if isinstance(section, Tube):
        return cowper_tube(poisson_ratio, section.inner_diameter / section.outer_diameter)
    return None


@runtime_checkable
class Section(Protocol):
    """What every cross-section provides."""

    @property
    def area(self) -> float:
        """Area A [m^2]."""
        ...

    @property
    def second_moment(self) -> float:
        """Second moment of area I about the bending axis [m^4]."""
        ...

    @property
    def depth(self) -> float:
        """Extent of the section in the plane of bending [m] (for drawing)."""
        ...

    def to_dict(self) -> dict[str, float | str]:
        """The section as a beam-file table."""
        ...


@dataclass(frozen=True)
class Circle:
    """Solid circle of diameter ``diameter`` [m].

    >>> round(Circle(0.03).second_moment * 1e9, 4)  # pi d^4 / 64, in mm^4 / 1e-3
    39.7608
    """

    diameter: float
    shear_coefficient: float | None = None
    shear_area: float | None = None

    def __post_init__(self) -> None:
        _shear_data(self)
        object.__setattr__(self, "diameter", positive("section", "diameter", self.diameter, "m"))

    @property
    def area(self) -> float:
        """Cross-section area A [m^2]."""
        d = self.diameter
        return math.pi / 4.0 * d * d

    @property
    def second_moment(self) -> float:
        """Second moment of area I about the bending axis [m^4]."""
        d2 = self.diameter * self.diameter
        return math.pi / 64.0 * d2 * d2

    @property
    def depth(self) -> float:
        """Depth of the section in the plane of bending [m]."""
        return self.diameter

    def to_dict(self) -> dict[str, float | str]:
        """The section as a beam-file table."""
        out: dict[str, float | str] = {"shape": "circle", "diameter": self.diameter}
        return out | _shear_dict(self)


@dataclass(frozen=True)
class Tube:
    """Circular tube of outer and inner diameters [m] (inner < outer; inner may be 0)."""

    outer_diameter: float
    inner_diameter: float
    shear_coefficient: float | None = None
    shear_area: float | None = None

    def __post_init__(self) -> None:
        _shear_data(self)
        outer = positive("section", "outer_diameter", self.outer_diameter, "m")
        inner = to_float(self.inner_diameter)
        if inner is None or not (math.isfinite(inner) and 0.0 <= inner < outer):
            raise BeamError(
                f"section: inner_diameter must be a finite number >= 0 and < outer_diameter "
                f"({outer!r}) [m], got {shown(self.inner_diameter)}"
            )
        object.__setattr__(self, "outer_diameter", outer)
        object.__setattr__(self, "inner_diameter", inner)
        # a wall so thin that A or I leave their range is a typing error
        in_range("section", "area of the tube", self.area, "m^2")
        in_range("section", "second_moment of the tube", self.second_moment, "m^4")

    @property
    def area(self) -> float:
        """Cross-section area A [m^2]."""
        # (D - d)(D + d): no cancellation for a thin wall, no overflow
        outer, inner = self.outer_diameter, self.inner_diameter
        return math.pi / 4.0 * (outer - inner) * (outer + inner)

    @property
    def second_moment(self) -> float:
        """Second moment of area I about the bending axis [m^4]."""
        outer, inner = self.outer_diameter, self.inner_diameter
        return math.pi / 64.0 * (outer - inner) * (outer + inner) * (outer * outer + inner * inner)

    @property
    def depth(self) -> float:
        """Depth of the section in the plane of bending [m]."""
        return self.outer_diameter

    def to_dict(self) -> dict[str, float | str]:
        """The section as a beam-file table."""
        out: dict[str, float | str] = {
            "shape": "tube",
            "outer_diameter": self.outer_diameter,
            "inner_diameter": self.inner_diameter,
        }
        return out | _shear_dict(self)


@dataclass(frozen=True)
class Rectangle:
    """Solid rectangle; ``height`` [m] lies in the plane of bending, ``width`` [m] across it."""

    width: float
    height: float
    shear_coefficient: float | None = None
    shear_area: float | None = None

    def __post_init__(self) -> None:
        _shear_data(self)
        object.__setattr__(self, "width", positive("section", "width", self.width, "m"))
        object.__setattr__(self, "height", positive("section", "height", self.height, "m"))

    @property
    def area(self) -> float:
        """Cross-section area A [m^2]."""
        return self.width * self.height

    @property
    def second_moment(self) -> float:
        """Second moment of area I about the bending axis [m^4]."""
        h = self.height
        return self.width * h * h * h / 12.0

    @property
    def depth(self) -> float:
        """Depth of the section in the plane of bending [m]."""
        return self.height

    def to_dict(self) -> dict[str, float | str]:
        """The section as a beam-file table."""
        out: dict[str, float | str] = {"shape": "rectangle", "width": self.width}
        return out | {"height": self.height} | _shear_dict(self)


@dataclass(frozen=True)
class GenericSection:
    """Any section given by its area A [m^2] and second moment of area I [m^4]."""

    area: float
    second_moment: float
    shear_coefficient: float | None = None
    shear_area: float | None = None

    def __post_init__(self) -> None:
        _shear_data(self)
        object.__setattr__(self, "area", positive("section", "area", self.area, "m^2"))
        object.__setattr__(
            self, "second_moment", positive("section", "second_moment", self.second_moment, "m^4")
        )

    @property
    def depth(self) -> float:
        """Depth of the rectangle with the same A and I, sqrt(12 I / A) [m]."""
        return math.sqrt(12.0 * self.second_moment / self.area)

    def to_dict(self) -> dict[str, float | str]:
        """The section as a beam-file table."""
        out: dict[str, float | str] = {"area": self.area, "second_moment": self.second_moment}
        return out | _shear_dict(self)


#: The sections stepbeam defines: each is a `Section`, which ``isinstance`` against the
#: runtime-checkable protocol takes 0.1 ms to tell (a tenth of building a 4-segment beam
#: from a beam file), so that a model checks this set first.
BUILT_IN_SECTIONS: frozenset[type] = frozenset({Circle, Tube, Rectangle, GenericSection})
