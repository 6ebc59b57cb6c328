"""Beams under axial force and on elastic foundations: the exact method's loaded solve.

Constant axial force per segment: the members of `.loaded` in the chain of `.sweep`
(count) and `.shoot` (refinement, shapes), the chain's members cut in 2^j equal pieces
so that every piece is short (`.loaded.S_SERIES`) at the highest trial of interest
(`refined_chain`). The count at omega -> 0+ tells whether the beam is stable
(`check_stable`).

Varying axial force (gravity): the beam is replaced by members of constant force, the
force of each its midpoint value (= its mean, N being linear between segment ends and
point masses), ``2^level`` members per segment, level = 0, 1, 2, ... The eigenvalues of
these approximations converge as h^2 (h the members' length; the midpoint rule's error
expands in even powers of h), so the sequence is extrapolated by Richardson's rule
(Romberg's table in h^2) until two successive extrapolations differ by less than the
tolerance (`converge`); the levels used and the last change go to ``info.details``. A
coarse level can buckle where the beam does not (a standing column's one member at its
midpoint force buckles at 0.63 of Greenhill's load): such a level is passed over, the table
starting at the first stable level after it, and only the finest level's refusal stands.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ...errors import BeamError, SolverError, UnstableError
from ...model import Beam
from .loaded import refinement
from .shape import ExactModeShape
from .sweep import MemberChain, build_chain, count_trials, subdivided, sweep

__all__ = [
    "MAX_LEVEL",
    "Converged",
    "check_stable",
    "constant_force_beam",
    "converge",
    "hinted_roots",
    "refined_chain",
    "stability_probe",
    "stable",
    "upper_trial",
]

#: at most 2^MAX_LEVEL members of constant force per segment under gravity
MAX_LEVEL = 9


def constant_force_beam(beam: Beam, pieces: int) -> Beam:
    """``beam`` in members of constant axial force, without gravity.

    Each segment (between attachments) is cut in ``pieces`` equal members whose axial
    force is N(x) at their midpoint.
    """
    split = beam.split_at_attachments()
    cuts = [
        x0 + seg.length * j / pieces
        for seg, x0 in zip(split.segments, split.boundaries[:-1], strict=True)
        for j in range(1, pieces)
    ]
    fine = split.split_at(cuts) if cuts else split
    bounds = np.asarray(fine.boundaries, dtype=float)
    force = beam.axial_force(0.5 * (bounds[:-1] + bounds[1:]))
    segments = tuple(
        replace(s, axial_force=float(n)) for s, n in zip(fine.segments, force, strict=True)
    )
    return replace(fine, segments=segments, gravity=0.0)


def upper_trial(chain: MemberChain, last: int) -> float:
    """A trial with at least ``last`` eigenvalues below it.

    The trial is omega, or the load factor of a buckling chain; from Weyl's estimate,
    grown until the count confirms it.
    """
    from .roots import _weyl_upper

    upper = _weyl_upper(chain, last)
    for _ in range(200):
        found = int(sweep(chain, np.array([upper])).count[0])
        if found >= last:
            return upper
        upper *= (1.2 * (last + 2) / found) ** 2 if found > 0 else 4.0
    raise SolverError(f"exact: no trial above eigenvalue {last} found (reached {upper:g})")


#: time of a loaded solve per member of its refined chain, and per mode and member [s],
#: measured: 3 modes of the two-span example under 1e12 N of tension (10240 members) in
#: 5.3 s, 500 buckling loads of a pinned column (1024 members) in 20 s
_SECONDS_PER_LOADED_MEMBER = 4.0e-4
_SECONDS_PER_MODE_LOADED_MEMBER = 3.8e-5


def refined_chain(chain: MemberChain, top: float, modes: int = 1) -> MemberChain:
    """``chain`` with its members cut in 2^j pieces, each short at the trial ``top``.

    Raises `BeamError` before building it where ``modes`` modes of it would take more
    than `.method.MAX_SECONDS` (a huge axial force, or very many modes).
    """
    from .method import MAX_SECONDS

    pieces = refinement(chain.kind_members.loaded_parameters(np.array([top])))[:, 0]
    if np.all(pieces == 1):
        return chain
    members = int(np.sum(pieces[chain.kinds]))
    seconds = members * (_SECONDS_PER_LOADED_MEMBER + _SECONDS_PER_MODE_LOADED_MEMBER * modes)
    if seconds > MAX_SECONDS:
        raise BeamError(
            f"exact: the axial forces and foundations need the beam cut into {members} "
            f"members for {modes} mode{'s' if modes > 1 else ''} (about {seconds:.3g} s, more "
            f"than the cap of {MAX_SECONDS:g} s): ask for fewer modes, check the loads' size, "
            "or use method 'fem'"
        )
    return subdivided(chain, pieces[chain.kinds])


def check_stable(chain: MemberChain, n_low: int) -> None:
    """Raise `UnstableError` where the count at omega -> 0+ exceeds the rigid modes.

    Without rigid-body modes K(0) is regular and the count at omega = 0 is the number
    of modes with omega^2 < 0. With them, the count is taken at 1e-4 of the beam's
    frequency scale ``sqrt(min E I / (rho A L^4))`` (the rigid modes' zero eigenvalue
    is then 1e-8 of the stiffness, far above rounding).
    """
    probe = stability_probe(chain, n_low)
    stable(int(sweep(chain, np.array([probe])).count[0]), n_low, probe)


def stability_probe(chain: MemberChain, n_low: int) -> float:
    """The trial omega [rad/s] of `check_stable` (0 without rigid-body modes)."""
    if n_low == 0:
        return 0.0
    m = chain.members
    span = float(chain.x[-1] - chain.x[0])
    return 1e-4 * math.sqrt(float(np.min(m.stiffness / m.mass)) / span**4)


def stable(count: int, n_low: int, probe: float) -> None:
    """Raise `UnstableError` if the count at `stability_probe` exceeds ``n_low``."""
    if count > n_low:
        where = "omega = 0" if probe == 0.0 else f"omega = {probe:.3g} rad/s"
        raise UnstableError(
            f"the Wittrick-Williams count at {where} is {count - n_low} (omega^2 < 0 "
            "for the lowest mode)"
        )


@dataclass
class Converged:
    """The result of the refinement under gravity (or of the one constant-force solve)."""

    values: np.ndarray  # eigenvalues (omega^2 or load factors), extrapolated
    last: Any  # what the finest level's solve returned
    levels: int  # levels used (1: constant force, no refinement)
    members: int  # members of constant force per segment at the finest level
    change: float  # relative change of the last extrapolation (0 for constant force)
    order: float  # observed order of the raw sequence in h (nan if under 3 levels)
    converged: bool


def converge(
    beam: Beam, tolerance: float, solve: Callable[[Beam], tuple[np.ndarray, Any]]
) -> Converged:
    """Eigenvalues of ``beam``, refined under gravity (module docstring).

    ``solve`` maps a constant-force beam to (values, extra); under gravity the levels
    go on until the Romberg extrapolation changes less than the tolerance.
    """
    if not beam.has_varying_axial_force:
        values, extra = solve(beam)
        return Converged(values, extra, 1, 1, 0.0, math.nan, True)
    table: list[list[np.ndarray]] = []
    raw: list[np.ndarray] = []
    change = math.inf
    last: Any = None
    level = 0
    for level in range(MAX_LEVEL + 1):
        try:
            values, last = solve(constant_force_beam(beam, 2**level))
        except UnstableError:
            # this level's midpoint forces buckle it, the beam itself may not be: finer
            # levels decide (the table starts again after it)
            if level == MAX_LEVEL:
                raise
            table.clear()
            raw.clear()
            continue
        raw.append(values)
        row = [values]
        for j in range(1, len(table) + 1):
            factor = 4.0**j
            row.append(row[j - 1] + (row[j - 1] - table[-1][j - 1]) / (factor - 1.0))
        table.append(row)
        if len(table) >= 2:
            best, previous = row[-1], table[-2][-1]
            scale = np.maximum(np.abs(best), np.finfo(float).tiny)
            change = float(np.max(np.abs(best - previous) / scale))
            # two agreeing extrapolations, and the raw sequence's own next correction
            # (about its last difference / 3) already small: the expansion holds
            if change <= tolerance and len(table) >= 3:
                break
    order = math.nan
    if len(raw) >= 3:
        d1, d2 = raw[-2] - raw[-3], raw[-1] - raw[-2]
        with np.errstate(divide="ignore", invalid="ignore"):
            ratios = np.abs(d1 / d2)
        good = np.isfinite(ratios) & (ratios > 0)
        if good.any():
            order = float(np.log2(np.median(ratios[good])))
    return Converged(
        values=table[-1][-1],
        last=last,
        levels=len(raw),
        members=2**level,
        change=change,
        order=order,
        converged=change <= tolerance,
    )


def chain_for(beam: Beam, buckling: bool, last: int) -> tuple[MemberChain, float]:
    """The refined chain of a constant-force ``beam`` for eigenvalues up to ``last``.

    Returns the chain and the trial above those eigenvalues.
    """
    chain = build_chain(beam, buckling)
    top = upper_trial(chain, last)
    return refined_chain(chain, top, last), top


@dataclass
class LoadedSolution:
    """What `solve_loaded` found: shapes, warnings and facts for `SolverInfo`."""

    shapes: list[Any]
    warnings: list[str]
    details: dict[str, Any]
    evaluations: int
    degrees_of_freedom: int
    values: np.ndarray  # the eigenvalues found: omega [rad/s] or load factors [-]


def hinted_roots(
    beam: Beam, n_low: int, n_modes: int, tolerance: float, guess: np.ndarray,
    width: np.ndarray,
) -> tuple[MemberChain, Any] | None:
    """Modes ``n_low + 1 .. n_modes`` of a constant-force ``beam`` from guessed roots.

    The brackets ``guess (1 -+ width)`` [rad/s] (one per mode) are counted in one
    sweep with the stability check's trial, on the chain refined for the top bracket;
    `.roots.find_roots` takes them as its first samples (the count still decides every
    bracket; a wrong guess only costs bisections). Returns None if the top bracket holds
    fewer than ``n_modes`` modes (the caller then solves without the guess).
    """
    from .roots import find_roots

    lo, hi = guess * (1.0 - width), guess * (1.0 + width)
    chain = refined_chain(build_chain(beam), float(np.max(hi)), n_modes)
    probe = stability_probe(chain, n_low)
    trials = np.concatenate([[probe], lo, hi])
    counted = count_trials(chain, trials)
    stable(int(counted.count[0]), n_low, probe)
    if int(np.max(counted.count[1:])) < n_modes:
        return None
    rating = None if counted.rating is None else counted.rating[1:]
    roots = find_roots(chain, n_low, n_low + 1, n_modes, tolerance,
                       seeds=(trials[1:], counted.count[1:], rating))
    roots.evaluations += 1 + len(lo) + len(hi)
    roots.sweeps += 1
    return chain, roots


def solve_loaded(
    stiff: Beam, n_low: int, n_modes: int, normalization: Any, tolerance: float,
    buckling: bool = False, shapes: bool = True, guess: np.ndarray | None = None,
    width: np.ndarray | None = None,
) -> LoadedSolution:
    """Modes ``n_low + 1 .. n_modes`` of a loaded beam, or its lowest buckling loads.

    Refined under gravity (module docstring).

    ``stiff`` is the beam without its soft springs; ``n_low`` its rigid-body and soft
    modes (the count just above 0). Raises `UnstableError` if it is not stable (for a
    modal analysis). Without ``shapes`` only the eigenvalues (no shapes); ``guess`` and
    ``width``: roots [rad/s] of a neighbouring problem and the relative half-widths of
    brackets around them (`hinted_roots`, modal analysis only).
    """
    from .method import _shapes, _warnings
    from .roots import Roots, find_roots

    if n_modes <= n_low:  # nothing to find: only the stability check

        def check(beam: Beam) -> tuple[np.ndarray, MemberChain]:
            chain = build_chain(beam)
            if not buckling:
                check_stable(chain, n_low)
            return np.zeros(1), chain  # (no values: under gravity, the levels `solve` takes)

        chain0 = converge(stiff, tolerance, check).last
        return LoadedSolution([], [], {"members": chain0.n_members}, 0,
                              chain0.degrees_of_freedom, np.zeros(0))

    def one(beam: Beam) -> tuple[np.ndarray, Any]:
        found = None
        if guess is not None and width is not None and not buckling:
            found = hinted_roots(beam, n_low, n_modes, tolerance, guess, width)
        if found is None:
            if not buckling:
                check_stable(build_chain(beam), n_low)
            chain, top = chain_for(beam, buckling, n_modes)
            roots: Roots = find_roots(chain, n_low, n_low + 1, n_modes, tolerance)
        else:
            chain, roots = found
        if not np.all(np.isfinite(roots.omega)):
            raise SolverError("exact: the root search gave a non-finite eigenvalue")
        values = roots.omega if buckling else roots.omega**2
        return values, (chain, roots)

    done = converge(stiff, tolerance, one)
    chain, roots = done.last
    values = done.values
    found = values if buckling else np.sqrt(np.maximum(values, 0.0))
    modes = _shapes(chain, roots, n_low, normalization) if shapes else []
    if done.levels > 1:  # the extrapolated eigenvalue; the shape of the finest level
        modes = [
            dataclasses.replace(s, omega=0.0 if buckling else float(found[k]),
                                trial=float(roots.omega[k]))
            if isinstance(s, ExactModeShape) else s
            for k, s in enumerate(modes)
        ]
        roots = replace(roots, omega=found)
    warnings = _warnings(chain, roots, n_low, tolerance)
    details: dict[str, Any] = {
        "members": chain.n_members,
        "nodes": len(chain.x),
        "count_sweeps": roots.sweeps,
        "determinant_evaluations": roots.determinants,
        "refined_on_determinant": int(roots.refined.sum()),
        "repeated_roots": int(np.count_nonzero(roots.multiplicity > 1)),
    }
    if done.levels > 1:
        details["gravity_refinement"] = {
            "levels": done.levels,
            "members_per_segment": done.members,
            "last_change": done.change,
            "observed_order": done.order,
            "extrapolation": "Richardson (Romberg in h^2)",
        }
        if not done.converged:
            warnings.append(
                f"exact: the refinement of the varying axial force stopped at "
                f"{done.members} members per segment (the cap) with a last change of "
                f"{done.change:.2e} relative, above the tolerance {tolerance:g}"
            )
    return LoadedSolution(
        shapes=modes,
        warnings=warnings,
        details=details,
        evaluations=roots.evaluations,
        degrees_of_freedom=chain.degrees_of_freedom,
        values=np.asarray(found, dtype=float),
    )


def modal(
    beam: Beam, stiff: Beam, soft: list[Any], n_modes: int, normalization: Any,
    tolerance: float,
) -> Any:
    """`.method.solve` for a beam with axial forces or a foundation (a `ModalResult`)."""
    from ...results import ModalResult, SolverInfo
    from .._common import rigid_modes

    rigid = list(rigid_modes(beam, normalization))
    n_low = len(rigid) + len(soft)
    shapes: list[Any] = (rigid + soft)[:n_modes]
    if n_modes > n_low:
        found = solve_loaded(stiff, n_low, n_modes, normalization, tolerance)
    else:  # only the stability check
        found = solve_loaded(stiff, n_low, n_low, normalization, tolerance)
    shapes += found.shapes
    details = {
        "rigid_body_modes": len(rigid),
        "soft_restraint_modes": len(soft),
        "loadings": sorted(beam.loadings),
        **found.details,
    }
    info = SolverInfo(
        method="exact",
        options={"normalization": normalization, "tolerance": tolerance},
        degrees_of_freedom=found.degrees_of_freedom,
        iterations=found.evaluations,
        warnings=tuple(found.warnings),
        details=details,
    )
    return ModalResult(beam=beam, method="exact", shapes=tuple(shapes), info=info)
