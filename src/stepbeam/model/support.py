"""End supports, each one as a pair of spring stiffnesses.

A support restrains the end's deflection with a translational spring k_t [N/m]
and its slope with a rotational spring k_r [N*m/rad]; each is 0 (free), finite
(elastic) or ``inf`` (rigid). The classical supports are the four corners:

=========  ====  ====  ============================
kind       k_t   k_r   conditions at the end
=========  ====  ====  ============================
clamped    inf   inf   w = 0, w' = 0
pinned     inf   0     w = 0, M = 0
free       0     0     M = 0, V = 0
sliding    0     inf   w' = 0, V = 0 (guided end)
=========  ====  ====  ============================
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, get_args

from ..errors import BeamError
from ._checks import non_negative

__all__ = ["CLAMPED", "FREE", "PINNED", "SLIDING", "Support", "SupportKind", "SupportName"]

#: the names a support may be given by (in code and in beam files)
SupportName = Literal["clamped", "pinned", "free", "sliding"]
#: what `Support.kind` says of a support: its name, or "elastic" for any other springs
SupportKind = Literal[SupportName, "elastic"]
_NAMED: dict[str, tuple[float, float]] = {
    "clamped": (math.inf, math.inf),
    "pinned": (math.inf, 0.0),
    "free": (0.0, 0.0),
    "sliding": (0.0, math.inf),
}


@dataclass(frozen=True)
class Support:
    """A support at one end of the beam.

    Parameters
    ----------
    translational : float
        Translational spring stiffness k_t [N/m], 0 <= k_t <= inf.
    rotational : float
        Rotational spring stiffness k_r [N*m/rad], 0 <= k_r <= inf.

    Examples
    --------
    >>> Support.from_name("pinned").kind
    'pinned'
    >>> Support(translational=1e5, rotational=0.0).kind
    'elastic'
    """

    translational: float = 0.0
    rotational: float = 0.0

    def __post_init__(self) -> None:
        for field in ("translational", "rotational"):
            unit = "N/m" if field == "translational" else "N*m/rad"
            value = non_negative("support", field, getattr(self, field), unit, allow_inf=True)
            object.__setattr__(self, field, value)

    @classmethod
    def from_name(cls, name: str) -> Support:
        """The classical support called ``name`` (clamped, pinned, free or sliding).

        An elastic support has no name: give its springs, ``Support(k_t, k_r)``.
        """
        try:
            k_t, k_r = _NAMED[name]
        except (KeyError, TypeError):
            names = ", ".join(_NAMED)
            raise BeamError(f"support must be one of {names} or springs, got {name!r}") from None
        return cls(k_t, k_r)

    @property
    def kind(self) -> SupportKind:
        """The support's name: a classical kind, or ``"elastic"``."""
        for name, pair in _NAMED.items():
            if (self.translational, self.rotational) == pair:
                return name  # type: ignore[return-value]
        return "elastic"

    @property
    def fixes_deflection(self) -> bool:
        """True if the deflection is rigidly held (k_t = inf)."""
        return math.isinf(self.translational)

    @property
    def fixes_slope(self) -> bool:
        """True if the slope is rigidly held (k_r = inf)."""
        return math.isinf(self.rotational)

    def to_value(self) -> str | dict[str, float]:
        """Beam-file form: the name of a classical support, else the springs."""
        kind = self.kind
        if kind != "elastic":
            return kind
        return {"translational": self.translational, "rotational": self.rotational}

    def __str__(self) -> str:
        kind = self.kind
        if kind != "elastic":
            return kind
        return f"elastic(k_t={self.translational:g} N/m, k_r={self.rotational:g} N*m/rad)"


assert set(_NAMED) == set(get_args(SupportName))

CLAMPED = Support.from_name("clamped")
PINNED = Support.from_name("pinned")
FREE = Support.from_name("free")
SLIDING = Support.from_name("sliding")
