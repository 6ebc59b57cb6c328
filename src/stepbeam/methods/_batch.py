"""What the methods' batch paths share: many designs of one topology solved at once.

`stepbeam.batch.evaluate_designs` groups designs by topology and hands each group to
its method's ``batch`` module (``exact/batch.py``, ``fem/batch.py``, ``rmb/batch.py``),
which solves the group with array operations across designs and says which designs it
solved; the others go to the per-design method. Each module has the same three entries:

``settings(options)``
    The method's options as the batch path takes them, or None (options it does not
    take, or invalid ones: every design then goes to the per-design method, which
    reports the error).
``design_row(beam, settings, n_modes)``
    The design's topology key and its values, or None when the batch path does not
    model the beam.
``solve_rows(rows, n_modes, settings)``
    The frequencies of designs of one key, (designs, n_modes) [rad/s], and which of
    them were solved.

This module holds the pieces the modules share:

- `plain`: the beam is made of the model's own classes with no field the batch paths
  do not know (new physics, loads) away from its default;
- `Pieces`: a design's segments after the split at its attachments, and what sits on
  each boundary (the nodes every discrete model puts there); `solve_in_chunks` stacks
  them a chunk of designs at a time;
- `largest_compliances`: the dense eigen-solution of `.._eigen.largest_eigenpairs` for
  a stack of compliance matrices;
- `mass_orthonormal_stack`: `.._common.mass_orthonormal` for a stack of bases.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Hashable, Sequence
from dataclasses import MISSING, dataclass, fields
from functools import cache
from operator import attrgetter
from typing import Any

import numpy as np

from ..model import Beam, PointMass, Segment, Spring, Support
from ..model.beam import THEORIES
from ._common import attachments_on_nodes, split_at_attachments

__all__ = [
    "Pieces",
    "Row",
    "largest_compliances",
    "mass_orthonormal_stack",
    "pieces",
    "plain",
    "rigid_count",
    "solve_in_chunks",
    "stack_pieces",
]

#: a design's topology key and its values
Row = tuple[Hashable, Any]

#: the fields of the model the batch paths know; another field with a value other than
#: its default (new physics, loads) makes a beam not `plain`
_KNOWN = {
    Beam: {"segments", "left", "right", "masses", "springs", "title", "theory", "_boundaries"},
    Segment: {"length", "section", "material"},
    PointMass: {"position", "mass", "rotary_inertia"},
    Spring: {"position", "translational", "rotational"},
    Support: {"translational", "rotational"},
}


@cache
def _unknown_fields(cls: Any) -> tuple[Callable[[Any], Any], tuple[Any, ...]] | None:
    """A getter of the fields of ``cls`` the batch paths do not know, and their defaults.

    None if one of them has no default.
    """
    names, defaults = [], []
    for f in fields(cls):
        if f.name in _KNOWN[cls]:
            continue
        if f.default is not MISSING:
            defaults.append(f.default)
        elif f.default_factory is not MISSING:
            defaults.append(f.default_factory())
        else:
            return None
        names.append(f.name)
    getter = attrgetter(*names) if names else (lambda value: ())
    return (lambda value: (getter(value),)) if len(names) == 1 else getter, tuple(defaults)


def _only_known(value: object) -> bool:
    """Every field of ``value`` that the batch paths do not know holds its default."""
    cls: Any = type(value)
    unknown = _unknown_fields(cls)
    return unknown is not None and bool(unknown[0](value) == unknown[1])


def plain(beam: Beam) -> bool:
    """Whether ``beam`` holds only what the batch paths model.

    False for a model class of another type than the ones they know (subclasses
    included), a field they do not know set to other than its default (loads, new
    physics), and an unknown theory.
    """
    if type(beam) is not Beam or beam.theory not in THEORIES or not _only_known(beam):
        return False
    parts: list[object] = [*beam.segments, *beam.masses, *beam.springs, beam.left, beam.right]
    classes: set[Any] = {type(p) for p in parts}
    if not all(cls in _KNOWN for cls in classes):
        return False
    return all(_only_known(p) for p in parts)


@dataclass(frozen=True, eq=False)
class Pieces:
    """One design's segments after the split at its attachments (`Beam.split_at_attachments`).

    Attributes
    ----------
    boundaries : ndarray, shape (P + 1,)
        x of the pieces' ends [m] (the split beam's `Beam.boundaries`).
    props : ndarray, shape (P, 5)
        Per piece: length [m], E I [N m^2], rho A [kg/m], kappa G A [N] (inf unless the
        theory is Timoshenko) and rho I [kg m] (0 for Euler-Bernoulli).
    whole : ndarray, shape (P,)
        Length of the segment each piece was cut from [m].
    attached : ndarray, shape (P + 1, 4)
        At each boundary: point mass [kg], rotary inertia [kg m^2], finite translational
        [N/m] and rotational [N m/rad] springs to ground, summed as
        `.._common.attachments_on_nodes` sums them.
    held : ndarray of bool, shape (P + 1, 2)
        Deflection and slope held rigidly at each boundary.
    rigid : ndarray, shape (n_rigid, 2)
        The beam's rigid-body modes (a [m], b [rad]) of w = a + b x
        (`Beam.rigid_body_modes`).
    length : float
        The beam's length L [m].
    pattern : tuple of tuple of bool
        What sits on each boundary, for a topology key: held w and theta; finite k_t and
        k_r > 0; mass and inertia > 0.
    """

    boundaries: np.ndarray
    props: np.ndarray
    whole: np.ndarray
    attached: np.ndarray
    held: np.ndarray
    rigid: np.ndarray
    length: float
    pattern: tuple[tuple[bool, ...], ...]


def rigid_count(beam: Beam) -> int:
    """Number of rigid-body modes (`Beam.rigid_body_modes`; by rule for end supports)."""
    if beam.masses or beam.springs:
        return len(beam.rigid_body_modes())
    kt = beam.left.translational > 0, beam.right.translational > 0
    kr = beam.left.rotational > 0 or beam.right.rotational > 0
    if all(kt) or (any(kt) and kr):
        return 0
    return 1 if any(kt) or kr else 2


def pieces(beam: Beam) -> Pieces:
    """`Pieces` of ``beam`` (any theory; its attachments on the pieces' boundaries)."""
    attachments = bool(beam.masses or beam.springs)
    split = split_at_attachments(beam)
    theory = beam.theory
    bounds = split.boundaries
    segments = split.segments
    rows = [
        [s.length, s.bending_stiffness, s.mass_per_length,
         s.shear_stiffness if theory == "timoshenko" else math.inf,
         s.rotary_inertia_per_length if theory != "euler-bernoulli" else 0.0]
        for s in segments
    ]
    n = len(bounds)
    if attachments:
        owner = beam.segment_index((bounds[:-1] + bounds[1:]) / 2.0)
        whole = [beam.segments[int(i)].length for i in owner]
        on = attachments_on_nodes(beam, bounds)
        attached = np.stack([on.mass, on.inertia, on.k_t, on.k_r], axis=1)
        held = np.stack([on.held_t, on.held_r], axis=1)
        flags = np.concatenate([held, attached[:, [2, 3, 0, 1]] > 0], axis=1)
        pattern = tuple(map(tuple, flags.tolist()))
    else:  # the supports alone, as `.._common.attachments_on_nodes` puts them
        whole = [s.length for s in segments]
        attached = np.zeros((n, 4))
        held = np.zeros((n, 2), dtype=bool)
        ends = []
        for node, support in ((0, beam.left), (n - 1, beam.right)):
            kt, kr = support.translational, support.rotational
            ends.append((math.isinf(kt), math.isinf(kr), 0.0 < kt < math.inf,
                         0.0 < kr < math.inf, False, False))
            for dof, k in enumerate((kt, kr)):
                if math.isinf(k):
                    held[node, dof] = True
                else:
                    attached[node, 2 + dof] += k
        inner = ((False,) * 6,) * (n - 2)
        pattern = (ends[0], *inner, ends[1])
    rigid = beam.rigid_body_modes() if rigid_count(beam) else np.zeros((0, 2))
    return Pieces(
        boundaries=np.array(bounds, dtype=float),
        props=np.array(rows, dtype=float),
        whole=np.array(whole, dtype=float),
        attached=attached,
        held=held,
        rigid=np.asarray(rigid, dtype=float).reshape(-1, 2),
        length=beam.length,
        pattern=pattern,
    )


@dataclass(frozen=True, eq=False)
class StackedPieces:
    """`Pieces` of D designs of one topology, each array with a leading axis D."""

    boundaries: np.ndarray
    props: np.ndarray
    attached: np.ndarray
    rigid: np.ndarray
    length: np.ndarray


def stack_pieces(items: Sequence[Pieces]) -> StackedPieces:
    """The `Pieces` of designs of one topology as arrays (designs, ...)."""
    return StackedPieces(
        boundaries=np.array([p.boundaries for p in items]),
        props=np.array([p.props for p in items]),
        attached=np.array([p.attached for p in items]),
        rigid=np.array([p.rigid for p in items]).reshape(len(items), -1, 2),
        length=np.array([p.length for p in items]),
    )


#: doubles of one (designs, n, n) array of the designs solved at once (measured on 2000
#: designs of the paper's beam: the same time per design from 5e5 to 2e6, the peak memory
#: 35 / 60 / 120 MB above the rest)
CHUNK = 1_000_000


def solve_in_chunks(
    rows: Sequence[Row],
    n_modes: int,
    size: int,
    solve: Callable[[StackedPieces], tuple[np.ndarray, np.ndarray]],
) -> tuple[np.ndarray, np.ndarray]:
    """The frequencies of designs of one key, their `Pieces` stacked a chunk at a time.

    Parameters
    ----------
    rows : sequence of Row
        Designs of one key, with `Pieces` as their values.
    n_modes : int
        Modes per design.
    size : int
        Entries of one design's largest square array (chunks hold about `CHUNK`).
    solve : callable
        ``solve(stacked)`` of a chunk: its frequencies (designs, n_modes) [rad/s] and
        which designs it solved. A `numpy.linalg.LinAlgError` leaves the chunk unsolved
        (a stacked LAPACK call fails for all designs when one matrix fails).

    Returns
    -------
    omega : ndarray, shape (D, n_modes)
        Lowest first, rigid-body modes (0) included; NaN where not solved.
    solved : ndarray of bool, shape (D,)
        The frequencies are the per-design solver's, which would give no warning (the
        others are for the per-design method).
    """
    items: list[Pieces] = [r[1] for r in rows]
    chunk = max(1, CHUNK // size)
    omega = np.full((len(items), n_modes), np.nan)
    solved = np.zeros(len(items), dtype=bool)
    for start in range(0, len(items), chunk):
        part = slice(start, start + chunk)
        try:
            omega[part], solved[part] = solve(stack_pieces(items[part]))
        except np.linalg.LinAlgError:  # LAPACK refused a matrix: the chunk, one by one
            solved[part] = False
    omega[~solved] = np.nan
    return omega, solved


def largest_compliances(
    c: np.ndarray, k: int, vectors: bool = False
) -> tuple[np.ndarray, np.ndarray | None, np.ndarray]:
    """The ``k`` largest eigenvalues of every compliance matrix of a stack.

    The dense branch of `.._eigen.largest_eigenpairs` for many designs: C made exactly
    symmetric, then ``numpy.linalg.eigvalsh`` (or ``eigh``) on the stack.

    Parameters
    ----------
    c : ndarray, shape (D, n, n)
        Symmetric positive semi-definite compliances (1 / omega^2 [s^2] eigenvalues).
    k : int
        Eigenvalues wanted per matrix (k <= n).
    vectors : bool
        Also the eigenvectors.

    Returns
    -------
    mu : ndarray, shape (D, k)
        Eigenvalues, descending.
    z : ndarray, shape (D, n, k), or None
        Orthonormal eigenvectors (if ``vectors``).
    ok : ndarray of bool, shape (D,)
        The matrix was finite and its ``k`` eigenvalues are finite and positive (the
        per-design driver raises `SolverError` otherwise).
    """
    c = 0.5 * (c + np.swapaxes(c, -1, -2))
    finite = np.isfinite(c).all(axis=(-2, -1))
    c = np.where(finite[:, None, None], c, 0.0)
    z: np.ndarray | None = None
    if vectors:
        values, z = np.linalg.eigh(c)
        z = z[:, :, ::-1][:, :, :k]
    else:
        values = np.linalg.eigvalsh(c)
    mu = values[:, ::-1][:, :k]
    ok = finite & np.isfinite(mu).all(axis=1) & (mu > 0).all(axis=1)
    return mu, z, ok


def mass_orthonormal_stack(
    vectors: np.ndarray, mass: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """`.._common.mass_orthonormal` of a stack of bases that keep every column.

    Parameters
    ----------
    vectors : ndarray, shape (D, n, r)
        Columns to orthonormalize, in order of priority.
    mass : ndarray, shape (D, n, n), optional
        Symmetric positive (semi-)definite; None: the Euclidean inner product.

    Returns
    -------
    q : ndarray, shape (D, n, r)
        Q with Q^T M Q = I (the same modified Gram-Schmidt with a second pass).
    ok : ndarray of bool, shape (D,)
        No column depended on the ones before it (`.._common.mass_orthonormal` would
        drop it: such a design is for the per-design path).
    """

    def inner(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        mv = v if mass is None else np.einsum("dij,dj->di", mass, v)
        return np.asarray(np.einsum("di,di->d", u, mv))

    out: list[np.ndarray] = []
    ok = np.ones(vectors.shape[0], dtype=bool)
    for j in range(vectors.shape[2]):
        v = vectors[:, :, j].copy()
        size = np.sqrt(np.maximum(inner(v, v), 0.0))
        for _ in range(2):
            for u in out:
                v = v - inner(u, v)[:, None] * u
        norm = np.sqrt(np.maximum(inner(v, v), 0.0))
        good = (norm > 1e-9 * size) & (norm > 0.0)
        ok &= good
        out.append(v / np.where(good, norm, 1.0)[:, None])
    q = np.stack(out, axis=2) if out else np.zeros(vectors.shape[:2] + (0,))
    return q, ok
