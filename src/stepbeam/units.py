"""Engineering units at the edges: the units a beam file is written in, and unit strings.

The model is SI inside (m, N, kg, s). A beam file may declare the units its plain
numbers are in, by base unit or by a named system; each value is converted once, at load
time, by the factor its kind of quantity (stress, density, spring, ...) takes from the
declared length, force and mass units. A value may also be a string with its own unit
(``"200 mm"``, ``"210 GPa"``); those are parsed by `pint` (the optional extra
``stepbeam[units]``), which knows every unit an engineer may type and checks that the
unit fits the field (a length given in MPa is refused).

Named systems
-------------
``"SI"``
    m, N, kg: E in Pa, density in kg/m^3.
``"N-mm-t"``
    mm, N, t (tonne), as FE users know it: E in MPa (N/mm^2), density in t/mm^3
    (steel: 7.85e-9), masses in t, rotary inertia in t*mm^2, springs in N/mm and N*mm/rad.
``"US"``
    in, lbf, lb: E in psi, density in lb/in^3 (steel: 0.284), masses in lb, rotary
    inertia in lb*in^2, springs in lbf/in and lbf*in/rad.

Examples
--------
>>> units = UnitSystem.from_names(length="mm")
>>> units.to_si(200.0, "length")
0.2
>>> UnitSystem.named("N-mm-t").to_si(210e3, "stress")
210000000000.0
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, Literal

from .errors import BeamError

__all__ = [
    "FORCE_UNITS",
    "KINDS",
    "LENGTH_UNITS",
    "MASS_UNITS",
    "SYSTEMS",
    "Kind",
    "UnitSystem",
    "parse_quantity",
]

#: base units a file may declare, with their size in SI units
#: (exact decimal fractions, so that derived factors such as mm^4 are correctly rounded)
LENGTH_UNITS: dict[str, Fraction] = {
    "m": Fraction(1), "mm": Fraction("0.001"), "cm": Fraction("0.01"),
    "in": Fraction("0.0254"), "ft": Fraction("0.3048"),
}
FORCE_UNITS: dict[str, Fraction] = {
    "N": Fraction(1), "kN": Fraction(1000), "lbf": Fraction("4.4482216152605"),
}
MASS_UNITS: dict[str, Fraction] = {
    "kg": Fraction(1), "t": Fraction(1000), "lb": Fraction("0.45359237"),
}

#: named systems: (length, force, mass)
SYSTEMS: dict[str, tuple[str, str, str]] = {
    "SI": ("m", "N", "kg"),
    "N-mm-t": ("mm", "N", "t"),
    "US": ("in", "lbf", "lb"),
}

Kind = Literal[
    "length",
    "area",
    "second_moment",
    "stress",
    "density",
    "mass",
    "rotary_inertia",
    "translational_stiffness",
    "rotational_stiffness",
    "force",
    "foundation_modulus",
    "acceleration",
    "dimensionless",
]

#: each kind of quantity as exponents of (length, force, mass), and its SI unit for pint
KINDS: dict[str, tuple[tuple[int, int, int], str]] = {
    "length": ((1, 0, 0), "m"),
    "area": ((2, 0, 0), "m**2"),
    "second_moment": ((4, 0, 0), "m**4"),
    "stress": ((-2, 1, 0), "Pa"),
    "density": ((-3, 0, 1), "kg/m**3"),
    "mass": ((0, 0, 1), "kg"),
    "rotary_inertia": ((2, 0, 1), "kg*m**2"),
    "translational_stiffness": ((-1, 1, 0), "N/m"),
    "rotational_stiffness": ((1, 1, 0), "N*m"),
    "force": ((0, 1, 0), "N"),
    "foundation_modulus": ((-2, 1, 0), "N/m**2"),
    "acceleration": ((1, 0, 0), "m/s**2"),  # time always in s
    "dimensionless": ((0, 0, 0), ""),
}


@dataclass(frozen=True)
class UnitSystem:
    """The units of a beam file's plain numbers.

    Attributes
    ----------
    length, force, mass : str
        Names of the base units (keys of `LENGTH_UNITS`, `FORCE_UNITS`, `MASS_UNITS`).
        Time is always in seconds.
    """

    length: str = "m"
    force: str = "N"
    mass: str = "kg"

    def __post_init__(self) -> None:
        for name, value, table in (
            ("length", self.length, LENGTH_UNITS),
            ("force", self.force, FORCE_UNITS),
            ("mass", self.mass, MASS_UNITS),
        ):
            if not isinstance(value, str) or value not in table:
                raise BeamError(
                    f"units: {name} must be one of {', '.join(map(repr, table))}, got {value!r}"
                )

    @classmethod
    def named(cls, system: str) -> UnitSystem:
        """One of the named `SYSTEMS` (``"SI"``, ``"N-mm-t"``, ``"US"``)."""
        if not isinstance(system, str) or system not in SYSTEMS:
            raise BeamError(
                f"units: system must be one of {', '.join(map(repr, SYSTEMS))}, got {system!r}"
            )
        length, force, mass = SYSTEMS[system]
        return cls(length, force, mass)

    @classmethod
    def from_names(
        cls, *, system: str | None = None, length: str | None = None,
        force: str | None = None, mass: str | None = None,
    ) -> UnitSystem:
        """A system by name, with any base unit overridden."""
        base = cls.named(system) if system is not None else cls()
        return cls(length or base.length, force or base.force, mass or base.mass)

    @property
    def is_si(self) -> bool:
        """True for m, N, kg."""
        return (self.length, self.force, self.mass) == ("m", "N", "kg")

    def factor(self, kind: str) -> float:
        """Size of this system's unit of ``kind`` in SI units."""
        (el, ef, em), _ = KINDS[kind]
        return float(
            LENGTH_UNITS[self.length] ** el
            * FORCE_UNITS[self.force] ** ef
            * MASS_UNITS[self.mass] ** em
        )

    def to_si(self, value: float, kind: str) -> float:
        """A plain number of this system, in SI units (inf stays inf)."""
        return float(value) * self.factor(kind) if math.isfinite(value) else float(value)

    def from_si(self, value: float, kind: str) -> float:
        """An SI value in this system's units."""
        return float(value) / self.factor(kind) if math.isfinite(value) else float(value)

    def unit_name(self, kind: str) -> str:
        """The unit of ``kind`` in this system, as text (``"N/mm^2"``, ``"t/mm^3"``)."""
        (el, ef, em), _ = KINDS[kind]
        if kind == "acceleration":
            return f"{self.length}/s^2"
        if kind == "dimensionless":
            return "1"
        top: list[str] = []
        bottom: list[str] = []
        for name, exp in ((self.force, ef), (self.mass, em), (self.length, el)):
            if exp:
                text = name if abs(exp) == 1 else f"{name}^{abs(exp)}"
                (top if exp > 0 else bottom).append(text)
        name = "*".join(top) + ("/" + "/".join(bottom) if bottom else "")
        return name + ("/rad" if kind == "rotational_stiffness" else "")


_NUMBER = re.compile(r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*$")


def parse_quantity(text: str, kind: str, field: str) -> float:
    """A value written with its unit (``"200 mm"``), in SI units.

    Parameters
    ----------
    text : str
        A number followed by a unit that `pint` reads (``"210 GPa"``, ``"7.85 g/cm^3"``,
        ``"1e7 N/m"``); ``"inf"`` for a rigid spring.
    kind : str
        The kind of quantity the field holds (a key of `KINDS`).
    field : str
        The field, for messages (``"segment 2: length"``).

    Raises
    ------
    BeamError
        When the text is not a number with a unit of the right kind, or when `pint`
        is not installed.
    """
    if text.strip().lower() in ("inf", "+inf", "infinity"):
        return math.inf
    if _NUMBER.match(text):
        raise BeamError(f"{field}: write a number without quotes, or with a unit, got {text!r}")
    if "," in text:  # pint reads "1,2 m" as 12 m and "0,5 m" as 0 m
        raise BeamError(
            f"{field}: a comma is not read in a number (write a decimal point, no thousands "
            f"separator: \"1.2 m\"), got {text!r}"
        )
    try:
        import pint
    except ImportError:  # pragma: no cover - depends on the environment
        raise BeamError(
            f"{field}: values with units ({text!r}) need pint: pip install 'stepbeam[units]'"
        ) from None
    registry = _registry(pint)
    _, si = KINDS[kind]
    try:
        quantity = registry.Quantity(text)
        value = float(quantity.to(si or "dimensionless").magnitude)
    except pint.DimensionalityError:
        raise BeamError(
            f"{field}: {text!r} is not a {kind.replace('_', ' ')} (expected a unit like {si})"
        ) from None
    except (pint.UndefinedUnitError, pint.errors.DefinitionSyntaxError, AttributeError,
            TypeError, ValueError, SyntaxError):
        raise BeamError(f"{field}: cannot read {text!r} as a number with a unit") from None
    if not math.isfinite(value):
        raise BeamError(f"{field}: must be a finite number, got {text!r}")
    return value


_REGISTRY: Any = None


def _registry(pint: Any) -> Any:
    global _REGISTRY
    if _REGISTRY is None:
        _REGISTRY = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    return _REGISTRY
