"""Linear elastic, isotropic material."""

from __future__ import annotations

from dataclasses import dataclass

from ._checks import positive

__all__ = ["Material", "STEEL"]


@dataclass(frozen=True)
class Material:
    """Material of a beam segment.

    Parameters
    ----------
    youngs_modulus : float
        Young's modulus E [Pa].
    density : float
        Mass density rho [kg/m^3].

    Examples
    --------
    >>> Material(youngs_modulus=2.068e11, density=7850.0).density
    7850.0
    """

    youngs_modulus: float
    density: float

    def __post_init__(self) -> None:
        object.__setattr__(
            self,
            "youngs_modulus",
            positive("material", "youngs_modulus", self.youngs_modulus, "Pa"),
        )
        object.__setattr__(self, "density", positive("material", "density", self.density, "kg/m^3"))


#: The steel of the paper's numerical example (Salinic & Nikolic 2013).
STEEL = Material(youngs_modulus=2.068e11, density=7850.0)
