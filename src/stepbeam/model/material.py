"""Linear elastic, isotropic material."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import BeamError
from ._checks import positive, shown, to_float

__all__ = ["Material", "STEEL", "SHEAR_AGREEMENT"]

#: relative tolerance within which a given shear modulus must equal E / (2 (1 + nu))
SHEAR_AGREEMENT = 1e-9


@dataclass(frozen=True)
class Material:
    """Material of a beam segment.

    Parameters
    ----------
    youngs_modulus : float
        Young's modulus E [Pa].
    density : float
        Mass density rho [kg/m^3].
    poisson_ratio : float, optional
        Poisson's ratio nu [-], in (-1, 0.5]; gives G = E / (2 (1 + nu)) and the Cowper
        shear coefficient of the shaped sections.
    shear_modulus : float, optional
        Shear modulus G [Pa]. Either or both of ``poisson_ratio`` and ``shear_modulus``
        (both: they must agree to `SHEAR_AGREEMENT`); needed by Timoshenko theory only.
        Given ``poisson_ratio`` alone, ``shear_modulus`` is set to the derived value.

    Examples
    --------
    >>> Material(youngs_modulus=2.068e11, density=7850.0).density
    7850.0
    >>> round(Material(2.1e11, 7850.0, poisson_ratio=0.3).shear_modulus / 1e9, 4)
    80.7692
    """

    youngs_modulus: float
    density: float
    poisson_ratio: float | None = None
    shear_modulus: float | None = None

    def __post_init__(self) -> None:
        e = positive("material", "youngs_modulus", self.youngs_modulus, "Pa")
        object.__setattr__(self, "youngs_modulus", e)
        object.__setattr__(self, "density", positive("material", "density", self.density, "kg/m^3"))
        nu = self.poisson_ratio
        if nu is not None:
            number = to_float(nu)
            if number is None or not (math.isfinite(number) and -1.0 < number <= 0.5):
                raise BeamError(
                    f"material: poisson_ratio must be a finite number in (-1, 0.5] [-], "
                    f"got {shown(nu)}"
                )
            object.__setattr__(self, "poisson_ratio", number)
        g = self.shear_modulus
        if g is not None:
            g = positive("material", "shear_modulus", g, "Pa")
            if self.poisson_ratio is not None:
                derived = e / (2.0 * (1.0 + self.poisson_ratio))
                if abs(g - derived) > SHEAR_AGREEMENT * derived:
                    raise BeamError(
                        f"material: shear_modulus {g!r} Pa and poisson_ratio "
                        f"{self.poisson_ratio!r} disagree: E / (2 (1 + nu)) = {derived!r} Pa "
                        "(give one of them, or both consistent)"
                    )
            object.__setattr__(self, "shear_modulus", g)
        elif self.poisson_ratio is not None:
            object.__setattr__(self, "shear_modulus", e / (2.0 * (1.0 + self.poisson_ratio)))

    @property
    def effective_poisson_ratio(self) -> float | None:
        """nu [-]: as given, else E / (2 G) - 1 from the shear modulus, else None."""
        if self.poisson_ratio is not None:
            return self.poisson_ratio
        if self.shear_modulus is not None:
            return self.youngs_modulus / (2.0 * self.shear_modulus) - 1.0
        return None


#: The steel of the paper's numerical example (Salinic & Nikolic 2013).
STEEL = Material(youngs_modulus=2.068e11, density=7850.0)
