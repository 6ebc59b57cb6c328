"""The exact method: dynamic stiffness, the Wittrick-Williams count, exact mode shapes.

Every uniform segment (after splitting the beam at its point masses and springs) is one
member whose exact dynamic stiffness is known in closed form (`.member`). The
Wittrick-Williams algorithm counts the natural frequencies below any trial frequency
from the members' clamped-clamped counts and the negative pivots of the assembled,
block-tridiagonal dynamic stiffness (`.sweep`), which brackets every requested
mode, repeated ones included, with certainty. Each bracket holding one root is then
refined on the determinant of the beam's banded multiple-shooting system
(`.shoot`), which has no poles, overflow or cancellation at any frequency, and
whose null vector gives the mode shape as exact member-local solutions
(`.shape`). Rayleigh and Timoshenko beams use the members of `.._timoshenko` in the
same machinery (rotation unknown psi). docs/exact.md explains the formulas and their
numerics.

References
----------
W. H. Wittrick, F. W. Williams, A general algorithm for computing natural frequencies of
elastic structures, Q. J. Mech. Appl. Math. 24 (1971) 263-284.
F. W. Williams, D. Kennedy, Reliable use of determinants to solve non-linear structural
eigenvalue problems efficiently, Int. J. Numer. Meth. Eng. 26 (1988) 1825-1841.
S. Naguleswaran, Vibration of an Euler-Bernoulli beam on elastic end supports and with
up to three step changes in cross-section, Int. J. Mech. Sci. 44 (2002) 2541-2555.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...errors import BeamError, SolverError, check_instance
from ...model import THEORIES as MODEL_THEORIES
from ...model import Beam, Segment
from ...results import ModalResult, ModeShape, Normalization, SolverInfo
from .._common import (
    check_choice,
    check_count,
    check_theory,
    require_memory,
    rigid_modes,
    soft_restraints,
    split_at_attachments,
)
from .member import NU_SERIES, NU_TRANSFER
from .roots import Roots, find_roots
from .shape import ExactModeShape, mass_gram, prime_peaks
from .shoot import null_vectors, reference_length, short_mask
from .sweep import MemberChain, build_chain, count_trials

__all__ = [
    "MAX_SECONDS",
    "THEORIES",
    "Frequencies",
    "check_options",
    "estimate_bytes",
    "estimate_seconds",
    "frequencies",
    "solve",
]

#: the beam theories the method models (`stepbeam.model.Beam.theory`)
THEORIES = frozenset(MODEL_THEORIES)  # every theory of the model

#: the largest run accepted, in seconds of the measured cost model of `estimate_seconds`
MAX_SECONDS = 60.0
#: cost model [s], measured: 2000 / 10000 modes of the paper's beam in 3 / 66 s (a part
#: quadratic in the number of modes) and 1000 modes of 100 members or 3 modes of 10^5
#: members in 4 / 9 s (the count sweeps, modes x members)
_SECONDS_PER_MODE2 = 7e-7
_SECONDS_PER_MODE_MEMBER = 3e-5
#: magnitudes (log10 of SI values) that every intermediate quantity of the method must
#: stay within: the lengths' 4th powers, E I / l^3, omega^2 and their products
_LOG_RANGE = 150.0

#: roots closer than this (relative) share their shapes' computation and are made
#: mass-orthogonal to each other
_CLUSTER = 1e-9


def solve(
    beam: Beam,
    n_modes: int,
    *,
    normalization: Normalization = "max",
    tolerance: float = 1e-12,
) -> ModalResult:
    """Natural frequencies and mode shapes by the exact dynamic stiffness method.

    Parameters
    ----------
    beam : Beam
        Any number of segments, any end supports (springs 0, finite or inf), point masses
        and intermediate springs or rigid supports; any `THEORIES` (Rayleigh and
        Timoshenko: exact member solutions with rho I and kappa G A, rotations psi).
    n_modes : int
        Number of modes, lowest first; rigid-body modes (omega = 0) come first.
    normalization : {"max", "mass"}
        Unit maximum deflection, or unit modal mass
        (int rho A w^2 dx + sum m w^2 + sum J w'^2 = 1 kg; Rayleigh and Timoshenko:
        int rho A w^2 + rho I psi^2 dx + sum m w^2 + sum J psi^2).
    tolerance : float
        Relative accuracy of omega asked of the root refinement, 1e-15 .. 1e-3.

    Returns
    -------
    ModalResult
        Shapes are `ExactModeShape`: exact at every x; ``shape.points`` are the nodes.
        ``info.degrees_of_freedom`` is the number of unknowns of the assembled dynamic
        stiffness, ``info.iterations`` the number of Wittrick-Williams count evaluations.

    Examples
    --------
    >>> from stepbeam import paper_beam
    >>> result = solve(paper_beam(), 3)
    >>> [round(float(v), 5) for v in result.lam]
    [2.5101, 4.44542, 5.81961]
    """
    n_modes, tolerance = _checked(beam, n_modes, normalization, tolerance)
    stiff, soft = soft_restraints(beam, normalization)
    if beam.loadings:  # axial forces, foundations: `.loads`
        from .loads import modal

        result: ModalResult = modal(beam, stiff, soft, n_modes, normalization, tolerance)
        return result
    chain = build_chain(stiff)
    rigid_shapes: list[ModeShape] = list(rigid_modes(beam, normalization))
    n_rigid = len(rigid_shapes)
    n_low = n_rigid + len(soft)  # modes below every trial frequency of the count
    details: dict[str, Any] = {
        "members": chain.n_members,
        "nodes": len(chain.x),
        "rigid_body_modes": n_rigid,
        "soft_restraint_modes": len(soft),
        "series_below_nu": NU_SERIES,
        "transfer_form_below_nu": NU_TRANSFER,
    }
    warnings: list[str] = []
    shapes: list[ModeShape] = (rigid_shapes + soft)[:n_modes]
    evaluations = 0
    if n_modes > n_low:
        try:
            roots = find_roots(chain, n_low, n_low + 1, n_modes, tolerance)
        except (OverflowError, ZeroDivisionError, FloatingPointError) as exc:
            raise SolverError(f"exact: non-finite intermediate value ({exc})") from exc
        if not np.all(np.isfinite(roots.omega)):
            raise SolverError("exact: the root search gave a non-finite frequency")
        evaluations = roots.evaluations
        shapes += _shapes(chain, roots, n_low, normalization)
        warnings += _warnings(chain, roots, n_low, tolerance)
        width = (roots.upper - roots.lower) / roots.omega
        details.update(
            count_sweeps=roots.sweeps,
            determinant_evaluations=roots.determinants,
            refined_on_determinant=int(roots.refined.sum()),
            repeated_roots=int(np.count_nonzero(roots.multiplicity > 1)),
            max_bracket_width=float(width.max()),
        )
    info = SolverInfo(
        method="exact",
        options={"normalization": normalization, "tolerance": tolerance},
        degrees_of_freedom=chain.degrees_of_freedom,
        iterations=evaluations,
        warnings=tuple(warnings),
        details=details,
    )
    return ModalResult(
        beam=beam,
        method="exact",
        shapes=tuple(shapes),
        info=info,
    )


@dataclass(frozen=True)
class Frequencies:
    """What `frequencies` found.

    Attributes
    ----------
    omega : ndarray, shape (n_modes,)
        Angular frequencies [rad/s], lowest first (rigid-body modes: 0), those of
        `solve` (to its tolerance).
    warnings : tuple of str
        As ``info.warnings`` of `solve`.
    sweeps : int
        Wittrick-Williams count sweeps taken.
    determinants : int
        Determinant evaluations of the refinement.
    """

    omega: np.ndarray
    warnings: tuple[str, ...]
    sweeps: int
    determinants: int


def frequencies(
    beam: Beam,
    n_modes: int,
    tolerance: float = 1e-12,
    hint: tuple[np.ndarray, np.ndarray] | None = None,
) -> Frequencies:
    """The natural frequencies of `solve` without the mode shapes, from optional guesses.

    Parameters
    ----------
    beam : Beam
        As for `solve` (any loading, theory and attachment).
    n_modes : int
        Number of modes, lowest first; rigid-body modes (omega = 0) come first.
    tolerance : float
        Relative accuracy of omega asked of the root refinement, 1e-15 .. 1e-3.
    hint : (ndarray, ndarray), optional
        Guessed frequencies [rad/s] of modes 1 .. n_modes (say, extrapolated from
        neighbouring load levels) and relative half-widths of brackets around them:
        the brackets are counted first, and where the count isolates a mode there its
        root is refined. The count still decides every bracket, so a wrong guess only
        costs time (bisection, or the unguided search), never a wrong mode.

    Returns
    -------
    Frequencies
        omega [rad/s] and the warnings `solve` would give.

    Raises
    ------
    BeamError
        As `solve`; `UnstableError` for a compression beyond the first critical load.

    Examples
    --------
    >>> from stepbeam import paper_beam
    >>> beam = paper_beam().with_segment(0, axial_force=-10.0)
    >>> first = frequencies(beam, 3)
    >>> near = frequencies(beam.with_load_factor(1.1), 3, hint=(first.omega, [0.01] * 3))
    >>> bool(abs(near.omega[0] / first.omega[0] - 1.0) < 1e-3)
    True
    """
    n_modes, tolerance = _checked(beam, n_modes, "max", tolerance)
    stiff, soft = soft_restraints(beam, "max")
    n_rigid = len(beam.rigid_body_modes())
    n_low = n_rigid + len(soft)
    low = [0.0] * n_rigid + [s.omega for s in soft]
    guess = width = None
    if hint is not None:
        guess = np.asarray(hint[0], dtype=float).reshape(-1)
        width = np.broadcast_to(np.asarray(hint[1], dtype=float), guess.shape)
        if len(guess) != n_modes or not (
            np.all(np.isfinite(guess)) and np.all((width > 0.0) & (width < 1.0))
        ):
            raise BeamError(
                f"hint: {n_modes} finite frequencies and relative widths in (0, 1) "
                f"expected, got {hint!r}"
            )
        guess, width = guess[n_low:n_modes], width[n_low:n_modes]  # the elastic modes
        if not np.all(guess > 0.0):  # nothing to bracket: the search without guesses
            guess = width = None
    if beam.loadings:
        from .loads import solve_loaded

        found = solve_loaded(stiff, n_low, max(n_modes, n_low), "max", tolerance,
                             shapes=False, guess=guess, width=width)
        omega = np.concatenate([low, found.values])[:n_modes]
        return Frequencies(omega, tuple(found.warnings), found.details.get("count_sweeps", 0),
                           found.details.get("determinant_evaluations", 0))
    if n_modes <= n_low:
        return Frequencies(np.array(low[:n_modes]), (), 0, 0)
    chain = build_chain(stiff)
    try:
        seeds = None
        sweeps = 0
        if guess is not None and width is not None:
            trials = np.concatenate([guess * (1.0 - width), guess * (1.0 + width)])
            counted = count_trials(chain, trials)
            seeds = (trials, counted.count, counted.rating)
            sweeps = 1
        roots = find_roots(chain, n_low, n_low + 1, n_modes, tolerance, seeds=seeds)
    except (OverflowError, ZeroDivisionError, FloatingPointError) as exc:
        raise SolverError(f"exact: non-finite intermediate value ({exc})") from exc
    if not np.all(np.isfinite(roots.omega)):
        raise SolverError("exact: the root search gave a non-finite frequency")
    return Frequencies(
        np.concatenate([low, roots.omega]),
        tuple(_warnings(chain, roots, n_low, tolerance)),
        roots.sweeps + sweeps,
        roots.determinants,
    )


def _checked(
    beam: Beam, n_modes: int, normalization: object, tolerance: object
) -> tuple[int, float]:
    """The checks of `solve`: ``n_modes`` and ``tolerance`` checked, the cost capped."""
    check_theory(beam, "exact", THEORIES)
    n_modes = check_count("n_modes", n_modes)
    tol = check_options(normalization, tolerance)
    check_instance("beam", beam, Beam)

    _check_scales(beam, n_modes)
    members = len(split_at_attachments(beam).segments)
    seconds = estimate_seconds(n_modes, members)
    if seconds > MAX_SECONDS:
        raise BeamError(
            f"n_modes = {n_modes} with {members} members would take the exact method about "
            f"{seconds:.3g} s (more than its cap of {MAX_SECONDS:g} s); ask for fewer modes"
        )
    require_memory(
        estimate_bytes(n_modes, members),
        f"the exact method with n_modes = {n_modes} and {members} members",
    )
    return n_modes, tol


def check_options(normalization: object, tolerance: object) -> float:
    """The options of `solve` checked; returns ``tolerance`` as a float.

    Raises
    ------
    BeamError
        A normalization other than ``"max"`` or ``"mass"``, or a tolerance that is not a
        number from 1e-15 to 1e-3.
    """
    check_choice("normalization", normalization, ("max", "mass"))
    if (
        isinstance(tolerance, bool)
        or not isinstance(tolerance, int | float)
        or not 1e-15 <= tolerance <= 1e-3
    ):
        raise BeamError(f"tolerance must be a number from 1e-15 to 1e-3, got {tolerance!r}")
    return float(tolerance)


def estimate_seconds(n_modes: int, members: int) -> float:
    """Estimated run time [s] of `solve` for ``n_modes`` modes of a chain of ``members``.

    Measured on the development machine (see `MAX_SECONDS`); used to refuse
    requests above `MAX_SECONDS` before any work is done.
    """
    return _SECONDS_PER_MODE2 * n_modes**2 + _SECONDS_PER_MODE_MEMBER * n_modes * members


def estimate_bytes(n_modes: int, members: int) -> float:
    """Estimated peak memory [bytes] of `solve`.

    The count sweeps' (node, trial) arrays, the banded shooting system and the shapes'
    coefficients (4 per member and mode).
    """
    nodes = members + 1
    # (node, trial) pairs of a sweep: the nodes times the first grid's trials, at most
    # a chunk of the sweep
    sweep_arrays = 24 * max(min(_sweep_chunk(), nodes * (2 * n_modes + 9)), nodes) * 8
    banded = 3 * 16 * 4 * members * 8
    shapes = 32 * members * n_modes + 16 * nodes * n_modes
    return float(sweep_arrays + banded + shapes)


def _sweep_chunk() -> int:
    from .sweep import _CHUNK

    return _CHUNK


def _check_scales(beam: Beam, n_modes: int) -> None:
    """Refuse magnitudes whose powers the method forms would overflow or underflow."""
    worst: tuple[float, int, int] | None = None  # |log10|, segment, which (`_scale_text`)
    length = beam.length
    log_length = math.log10(length) if math.isfinite(length) and length > 0.0 else math.nan
    log_modes = 4.0 * math.log10(math.pi * (n_modes + 2))
    for i, seg in enumerate(beam.segments):
        ei, mu, ell = seg.bending_stiffness, seg.mass_per_length, seg.length
        for name, v in (("segment length", ell), ("beam length", length), ("E I", ei),
                        ("rho A", mu)):
            if not (math.isfinite(v) and v > 0.0):
                unit = {"E I": "N m^2", "rho A": "kg/m"}.get(name, "m")
                raise BeamError(f"exact: {name} = {v:g} {unit} is not a positive finite number")
        lei, lmu, lell = math.log10(ei), math.log10(mu), math.log10(ell)
        logs = [
            4.0 * lell,
            3.0 * log_length,
            lei - 3.0 * lell,
            lmu + lell,
            # omega^2 of mode n_modes ~ (n pi)^4 E I / (rho A L^4)
            lei - lmu - 4.0 * log_length + log_modes,
        ]
        # loads relative to the bending stiffness (0 is none): a foundation or an axial
        # force 1e-200 of it puts a would-be rigid-body mode at omega ~ 1e-100 rad/s
        if seg.foundation or seg.foundation_shear or seg.axial_force:
            for value, _, _, power in _loads_of(seg):
                logs.append(math.log10(value) + power * lell - lei if value > 0.0 else 0.0)
        if max(logs) <= _LOG_RANGE and min(logs) >= -_LOG_RANGE:  # (the usual case)
            continue
        for j, v in enumerate(logs):
            if abs(v) > _LOG_RANGE and (worst is None or abs(v) > worst[0]):
                worst = (abs(v), i, j)
    if worst is not None:
        raise BeamError(
            f"exact: {_scale_text(beam, worst[1], worst[2])} is outside the range the method "
            f"computes in (10^-{_LOG_RANGE:g} .. 10^{_LOG_RANGE:g} in SI units); rescale the "
            "model"
        )


def _loads_of(seg: Segment) -> tuple[tuple[float, str, str, float], ...]:
    """A segment's loads as (value, name, unit, power of l in value l^power / E I)."""
    return (
        (seg.foundation, "foundation", "N/m^2", 4.0),
        (seg.foundation_shear, "foundation_shear", "N", 2.0),
        (abs(seg.axial_force), "axial_force", "N", 2.0),
    )


def _scale_text(beam: Beam, i: int, which: int) -> str:
    """What check ``which`` of `_check_scales` on segment ``i`` looked at, in words."""
    seg, length = beam.segments[i], beam.length
    ei, mu, ell = seg.bending_stiffness, seg.mass_per_length, seg.length
    texts = [
        f"segment length = {ell:g} m (its 4th power)",
        f"beam length = {length:g} m (its cube)",
        f"E I / l^3 = {ei:g} / {ell:g}^3",
        f"rho A l = {mu:g} * {ell:g}",
        f"omega^2 ~ E I / (rho A L^4) = {ei:g} / ({mu:g} * {length:g}^4)",
    ]
    for value, name, unit, power in _loads_of(seg):
        texts.append(f"{name} l^{power:g} / E I = {value:g} {unit} * {ell:g}^{power:g} / "
                     f"{ei:g} (a load meant to be none is 0)")
    return texts[which]


def _groups(roots: Roots) -> list[list[int]]:
    """Consecutive modes with (numerically) equal frequencies."""
    groups: list[list[int]] = []
    for k, w in enumerate(roots.omega):
        if groups:
            prev = groups[-1][-1]
            same = roots.multiplicity[k] > 1 and roots.lower[k] == roots.lower[prev]
            if same or w <= roots.omega[prev] * (1.0 + _CLUSTER):
                groups[-1].append(k)
                continue
        groups.append([k])
    return groups


def _shapes(
    chain: MemberChain, roots: Roots, n_rigid: int, normalization: Normalization
) -> list[ModeShape]:
    """The shapes of the roots.

    For a buckling chain (roots: load factors) the buckled shapes: omega = 0, the load
    factor kept as the shape's ``trial``.
    """
    buckling = chain.members.buckling
    elastic: list[ExactModeShape] = []
    groups = _groups(roots)
    if len(groups) == len(roots.omega):  # no repeated roots
        omega = np.array(roots.omega, dtype=float)
    else:
        omega = np.array([np.mean(roots.omega[g]) for g in groups])
    references = reference_length(chain, omega)
    at_hand = roots.systems
    systems = None if at_hand is None else [at_hand[g[0]] if len(g) == 1 else None
                                            for g in groups]
    bases = roots.bases if systems is not None else None  # (their refinement's basis)
    if bases is not None and all(a is not None for a in systems or ()):
        short_kinds = bases.take([g[0] for g in groups], axis=1)  # (no basis to choose)
    else:
        short_kinds = short_mask(chain, omega)
        if bases is not None and systems is not None:
            for t, group in enumerate(groups):
                if systems[t] is not None:
                    short_kinds[:, t] = bases[:, group[0]]
    null = null_vectors(chain, omega, short_kinds, [len(g) for g in groups], systems=systems)
    for t, group in enumerate(groups):
        vectors = null[t]
        if not np.isfinite(vectors).all():
            raise SolverError(
                f"exact: no mode shape at omega = {omega[t]:.12g} rad/s (non-finite null vector)"
            )
        short = chain.by_member(short_kinds[:, t])
        reference = chain.by_member(references[:, t])
        raw = [
            ExactModeShape(
                number=n_rigid + k + 1,
                omega=0.0 if buckling else float(roots.omega[k]),
                chain=chain,
                coefficients=vectors[j],
                short=short,
                reference=reference,
                trial=float(roots.omega[k]) if buckling else None,
            )
            for j, k in enumerate(group)
        ]
        if len(raw) > 1:
            # repeated roots: any basis of the null space, made mass-orthonormal
            gram = mass_gram(raw)
            chol = np.linalg.cholesky(gram)
            combo = np.linalg.inv(chol).T  # columns: new shapes in terms of the old
            raw = [
                ExactModeShape(
                    number=s.number,
                    omega=s.omega,
                    chain=chain,
                    coefficients=np.einsum("j,jmq->mq", combo[:, i], vectors),
                    short=short,
                    reference=reference,
                    trial=s.trial,
                )
                for i, s in enumerate(raw)
            ]
        elastic += raw
    if normalization == "max" and len(elastic) > 1:  # every shape's peak in one search
        prime_peaks(elastic)
    return [s.normalized(normalization) for s in elastic]


def _warnings(chain: MemberChain, roots: Roots, n_rigid: int, tolerance: float) -> list[str]:
    out = []
    for mode in roots.unverified:
        out.append(
            f"exact: mode {mode}: the Wittrick-Williams count does not confirm the mode "
            f"number of omega = {roots.omega[mode - n_rigid - 1]:.12g} rad/s (rounding)"
        )
    width = (roots.upper - roots.lower) / roots.omega
    for index in np.flatnonzero(width > max(4 * tolerance, 1e-10)):
        out.append(
            f"exact: mode {n_rigid + index + 1}: bracketed only to {width[index]:.1e} "
            f"relative ({roots.multiplicity[index]} roots in the bracket)"
        )
    return out
