"""Buckling loads of the exact method: the Wittrick-Williams count on the stability functions.

At omega = 0 the members of `.loaded` with ``P = lambda N + k_G`` have the exact
stiffness K(lambda) (the "stability functions" of the member); the beam buckles at the
load factors lambda where the assembled K(lambda) is singular. The Wittrick-Williams
count ``J(lambda) = sum J0(lambda) + s{K(lambda)}`` is the number of buckling loads
below lambda (J0: the members' clamped-clamped buckling loads below lambda, in closed
form, `.loaded.pinned_count`), so the same machinery as for frequencies
(`.roots.find_roots`: brackets from the count, Brent on the pole-free shooting
determinant, the count checked on both sides of every root) finds every buckling load
in order, repeated ones included, none missed. Point masses do no work (omega = 0);
springs, supports and foundations do. A varying axial force (gravity) is refined as for
frequencies (`.loads.converge`).

References
----------
F. W. Williams, W. H. Wittrick, An automatic computational procedure for calculating
natural frequencies of skeletal structures, Int. J. Mech. Sci. 12 (1970) 781-791.
W. H. Wittrick, F. W. Williams, A general algorithm for computing natural frequencies of
elastic structures, Q. J. Mech. Appl. Math. 24 (1971) 263-284.
S. P. Timoshenko, J. M. Gere, Theory of Elastic Stability, 2nd ed., McGraw-Hill, 1961.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ...errors import BeamError, SolverError, check_instance
from ...model import Beam
from ...results import BucklingResult, SolverInfo
from .._common import check_choice, check_count, check_theory
from .method import _LOG_RANGE, THEORIES
from .sweep import MemberChain

__all__ = ["buckle", "weyl_load"]

_TINY = 1e-300


def weyl_load(chain: MemberChain, n: int) -> float:
    """A load factor with about n + 2 buckling loads below it.

    Weyl: the compressed members' ``sum l sqrt(|N| / E I)`` times sqrt(lambda) is about
    n pi.
    """
    m = chain.members
    assert m.axial is not None
    compressed = np.maximum(-m.axial, 0.0)
    if not np.any(compressed > 0.0):
        raise SolverError("exact: no member is in compression, so there is no buckling load")
    per_sqrt = float(np.sum(m.length * np.sqrt(compressed / m.stiffness)))
    # log10 of the load factor: lambda N l^2 / E I ~ ((n + 2) pi)^2 must stay in range
    exponent = 2.0 * (math.log10(math.pi * (n + 2)) - math.log10(max(per_sqrt, _TINY)))
    if exponent > _LOG_RANGE:
        raise BeamError(
            f"buckling: the compression is too weak for the exact method's range: the "
            f"critical load factor is about 10^{exponent:.0f} (more than 10^{_LOG_RANGE:g}; "
            f"the largest compression is {float(compressed.max()):.3g} N); scale the "
            "axial forces up"
        )
    return float((math.pi * (n + 2) / per_sqrt) ** 2)


def buckle(
    beam: Beam,
    n_modes: int,
    *,
    normalization: str = "max",
    tolerance: float = 1e-12,
) -> BucklingResult:
    """The lowest critical load factors and buckled shapes by the exact method.

    Parameters
    ----------
    beam : Beam
        Any `THEORIES`, supports, springs, foundations; its axial forces (segments' own
        and gravity's) at load factor 1, some in compression.
    n_modes : int
        Number of buckling loads, lowest first.
    normalization : {"max"}
        Buckled shapes have max |w| = 1 (a mass normalization has no meaning here).
    tolerance : float
        Relative accuracy of lambda, 1e-15 .. 1e-3 (the same option as `solve`).

    Returns
    -------
    BucklingResult
        ``load_factors`` ascending; shapes `ExactModeShape` with omega = 0;
        ``info.details`` the chain and, under gravity, the refinement.

    Raises
    ------
    BeamError
        Bad options; no compression; supports that leave a rigid-body motion at zero load
        (a mechanism, which any compression moves: its critical load is 0).

    Examples
    --------
    >>> from stepbeam import Beam, GenericSection, Material, Segment
    >>> column = Beam([Segment(1.0, GenericSection(area=1.0, second_moment=1.0),
    ...                        Material(1.0, 1.0), axial_force=-1.0)]).with_supports(
    ...     "pinned", "pinned")
    >>> round(float(buckle(column, 1).load_factors[0] / 3.141592653589793**2), 12)
    1.0
    """
    from .loads import solve_loaded

    check_instance("beam", beam, Beam)
    check_theory(beam, "exact", THEORIES)
    n_modes = check_count("n_modes", n_modes)
    check_choice("normalization", normalization, ("max", "mass"))
    if normalization != "max":
        raise BeamError(
            "buckling: normalization must be 'max' (a buckled shape has no modal mass), "
            f"got {normalization!r}"
        )
    if (
        isinstance(tolerance, bool)
        or not isinstance(tolerance, int | float)
        or not 1e-15 <= tolerance <= 1e-3
    ):
        raise BeamError(f"tolerance must be a number from 1e-15 to 1e-3, got {tolerance!r}")
    tolerance = float(tolerance)
    least = beam.min_axial_force
    if not least < 0.0:
        raise BeamError(
            "buckling: every axial force is tensile or zero (the least is "
            f"{least:.6g} N), so the beam has no buckling load"
        )
    if len(beam.with_load_factor(0.0).rigid_body_modes()):
        raise BeamError(
            "buckling: the supports leave a rigid-body motion at zero load (a mechanism): "
            "any compression moves it, its critical load factor is 0"
        )
    found = solve_loaded(beam, 0, n_modes, "max", tolerance, buckling=True)
    factors = found.values
    details: dict[str, Any] = {"loadings": sorted(beam.loadings), **found.details}
    info = SolverInfo(
        method="exact",
        options={"normalization": normalization, "tolerance": tolerance},
        degrees_of_freedom=found.degrees_of_freedom,
        iterations=found.evaluations,
        warnings=tuple(found.warnings),
        details=details,
    )
    return BucklingResult(beam=beam, method="exact", load_factors=factors,
                          shapes=tuple(found.shapes), info=info)
