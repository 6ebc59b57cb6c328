"""Finite elements for many designs of one topology at once (frequencies only).

Designs that share a topology (`design_row`: the theory, the elements of every piece
after the split at the attachments, what every boundary holds and carries, the
number of rigid-body modes) are stacked as arrays (designs, ...) and every step of
`.method.solve` is taken for all of them together:

- the mesh of `.mesh.build_mesh` as a `.mesh.Mesh` whose arrays have a leading axis of
  designs, and its range checks (`.method.range_quantities`);
- the mass matrix from `.mesh.element_entries` and `.mesh.element_band` (the element
  matrices of every element of every design at once, summed by index arithmetic), made
  dense, (designs, n, n), and its Cholesky factor L (`numpy.linalg.cholesky` on the
  stack; the square roots of the diagonal for a lumped mass);
- the support system of `.flex.support_system` and its checks, the rigid-body modes
  (`.flex.rigid_vectors`, `.._batch.mass_orthonormal_stack`);
- G L, the flexibility G = K^-1 applied to the columns of L by the sweep of
  `.flex.SupportSystem` (as `.eigen.solve_eigen` applies it), never a factorization of
  K, so that the compliance C = L^T G L keeps the digits of the per-design solver (a
  stacked L^-1 K L^-T loses eps cond(K): 1e-9 relative on the paper's beam at the
  default 10 elements per segment, 3e-6 at 100; C from a stacked Cholesky factor of K,
  1e-11 and 5e-8);
- the largest eigenvalues 1 / omega^2 of every C (`.._batch.largest_compliances`), the
  dense branch of `.._eigen.largest_eigenpairs` that `.eigen.solve_eigen` takes up to
  `.eigen.DENSE_LIMIT` unknowns.

A design is reported not solved, for the per-design `.method.solve`, wherever that
solver would take another path or say more than the frequencies: sizes outside the
range of double precision, a support system that leaves other rigid-body modes than the
beam's, a Cholesky factor or a compliance that is not finite, a compliance eigenvalue
that is not positive, and any mode whose per-design estimates could give a warning or
an error. Those estimates are bounded here without the eigenvectors: the rounding of
omega^2 (`.method.ROUNDING`) is a function of the eigenvalues alone; the discretization
error is at least min over the elements of (beta h)^4 / 720 (the weights of its
average are the elements' shares of the kinetic energy, 1 without point masses; with
point masses their share is measured from the eigenvectors); the support rounding
(`.flex.Flexibility.support_rounding`) is at most eps omega^2 times norms
of the sweep's maps (`_support_bound`). A design is solved here only where the bounds
prove that neither a warning nor an error would be given.

`design_row` sends to the per-design path: beams that are not `.._batch.plain` (loads,
new physics), soft springs (`.._common.has_soft_springs`), models the per-design solver
solves by Lanczos (more than `.eigen.DENSE_LIMIT` unknowns with mass, or
``eigensolver="sparse"``) or above `MAX_UNKNOWNS`, and more modes than the mesh has.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, get_args

import numpy as np

from ...errors import BeamError
from ...model import Beam
from ...results import Normalization
from .._batch import (
    Row,
    StackedPieces,
    largest_compliances,
    mass_orthonormal_stack,
    pieces,
    plain,
    solve_in_chunks,
)
from .._common import check_choice, check_count, has_soft_springs
from .eigen import DENSE_LIMIT, Eigensolver
from .flex import SINGULAR, SupportSystem, on_free, support_system
from .mesh import MassKind, Mesh, element_band, element_entries
from .method import EPS, ROUNDING, SUPPORT_LIMIT, outside_range, range_quantities

__all__ = ["MAX_UNKNOWNS", "Settings", "design_row", "settings", "solve_rows"]

#: designs with more unknowns with mass than this are solved one by one; the per-design
#: solver is dense up to `.eigen.DENSE_LIMIT` and the stacked path still faster there
#: (measured on the paper's beam, 3 modes, batch against loop per design: 16x at 40
#: unknowns, 4.5x at 80, 3.3x at 120, 2.3x at 160, 1.6x at 200)
MAX_UNKNOWNS = DENSE_LIMIT
#: the half-bandwidth of M in the unknowns (w, phi): an element couples two nodes
_BAND = 3
#: a bound must clear its limit by this factor (the bounds are computed in floating
#: point too)
_MARGIN = 0.5


@dataclass(frozen=True)
class Settings:
    """The options of `.method.solve` that the batch path takes."""

    elements: int
    mass: MassKind
    eigensolver: Eigensolver


def settings(options: dict[str, Any]) -> Settings | None:
    """The options as `Settings`; None if they are invalid or ask for Lanczos."""
    try:
        elements = check_count("elements", options.get("elements", 10))
        mass = check_choice("mass", options.get("mass", "consistent"), get_args(MassKind))
        eigensolver = check_choice(
            "eigensolver", options.get("eigensolver", "auto"), get_args(Eigensolver)
        )
        check_choice(
            "normalization", options.get("normalization", "max"), get_args(Normalization)
        )
    except BeamError:
        return None
    if eigensolver == "sparse":
        return None
    return Settings(elements, mass, eigensolver)


def design_row(beam: Beam, settings: Settings, n_modes: int) -> Row | None:
    """The topology key and `.._batch.Pieces` of ``beam``, or None (per-design path).

    The key is (theory, mass, elements of every piece, `.._batch.Pieces.pattern`,
    rigid-body modes); see the module doc for the beams that have none.
    """
    if not plain(beam) or has_soft_springs(beam):
        return None
    p = pieces(beam)
    # the pieces' elements as `.mesh.build_mesh` counts them
    counts = tuple(
        max(1, round(settings.elements * float(length) / float(whole)))
        for length, whole in zip(p.props[:, 0], p.whole, strict=True)
    )
    pattern = p.pattern
    n_rigid = len(p.rigid)
    n_nodes = sum(counts) + 1
    held = sum(int(t) + int(r) for t, r, *_ in pattern)
    n_free = 2 * n_nodes - held
    massive = n_free
    if settings.mass == "lumped" and beam.theory == "euler-bernoulli":
        # lumped Hermite elements: the slopes carry mass only where a point inertia sits
        massive = n_nodes - sum(int(row[0]) for row in pattern)
        massive += sum(int(row[5] and not row[1]) for row in pattern)
    wanted = n_modes - n_rigid
    # the per-design solver's choice (`.._eigen.largest_eigenpairs`): dense, or Lanczos
    dense = settings.eigensolver == "dense" or wanted >= massive - 1 or massive <= DENSE_LIMIT
    if wanted > massive - n_rigid or massive > MAX_UNKNOWNS or not dense:
        return None
    return (beam.theory, settings.mass, counts, pattern, n_rigid), p


def solve_rows(
    rows: Sequence[Row], n_modes: int, settings: Settings
) -> tuple[np.ndarray, np.ndarray]:
    """The ``n_modes`` lowest circular frequencies of designs of one key [rad/s].

    As `.._batch.solve_in_chunks` returns them: NaN rows where not solved (those designs
    are for `.method.solve`).
    """
    key = rows[0][0]
    assert isinstance(key, tuple)
    theory, mass, counts, pattern, n_rigid = key
    n = 2 * (sum(counts) + 1)

    def solve(st: StackedPieces) -> tuple[np.ndarray, np.ndarray]:
        return _solve(st, str(theory), mass, np.array(counts), np.array(pattern),
                      int(n_rigid), n_modes)

    return solve_in_chunks(rows, n_modes, n * n, solve)


def _mesh(st: StackedPieces, theory: str, counts: np.ndarray) -> tuple[Mesh, np.ndarray]:
    """`.mesh.build_mesh` of every design, and the nodes of the pieces' boundaries."""
    props = st.props
    piece = np.repeat(np.arange(len(counts)), counts)  # the piece of every element
    h = (props[:, :, 0] / counts)[:, piece]
    n_designs = h.shape[0]
    nodes = np.concatenate([np.zeros((n_designs, 1)), np.cumsum(h, axis=1)], axis=1)
    nodes[:, -1] = st.length
    edges = np.concatenate([[0], np.cumsum(counts)])
    nodes[:, edges] = st.boundaries
    scale = np.empty_like(nodes)
    scale[:, 0], scale[:, -1] = h[:, 0], h[:, -1]
    scale[:, 1:-1] = np.minimum(h[:, :-1], h[:, 1:])
    # C order: the reductions over the elements then add in the per-design order
    by_element = np.ascontiguousarray(np.moveaxis(props[:, piece, 1:], 2, 0))
    mesh = Mesh(
        nodes, h, by_element[0], by_element[1], scale, theory,
        by_element[2] if theory == "timoshenko" else None,
        by_element[3] if theory != "euler-bernoulli" else None,
    )
    return mesh, edges


def _dense(band: np.ndarray) -> np.ndarray:
    """The (..., n, n) matrices of (..., 7, n) bands (``band[..., 3 + d, r]`` = A[r, r + d])."""
    n = band.shape[-1]
    out = np.zeros(band.shape[:-2] + (n, n))
    rows = np.arange(n)
    for d in range(-_BAND, _BAND + 1):
        r = rows[max(0, -d) : n - max(0, d)]
        out[..., r, r + d] = band[..., _BAND + d, r]
    return out


def _lower_transpose_times(l_bands: list[np.ndarray], x: np.ndarray) -> np.ndarray:
    """L^T X for a lower-banded L given by its diagonals ``l_bands[d]`` = L[i + d, i]."""
    out = l_bands[0][:, :, None] * x
    for d in range(1, len(l_bands)):
        out[:, :-d] += l_bands[d][:, :, None] * x[:, d:]
    return np.asarray(out)


def _solve(
    st: StackedPieces,
    theory: str,
    mass: MassKind,
    counts: np.ndarray,
    pattern: np.ndarray,
    n_rigid: int,
    n_modes: int,
) -> tuple[np.ndarray, np.ndarray]:
    """`solve_rows` for one chunk of designs."""
    n_designs = st.props.shape[0]
    omega = np.full((n_designs, n_modes), np.nan)
    mesh, edges = _mesh(st, theory, counts)
    ok = np.ones(n_designs, dtype=bool)
    for values in range_quantities(mesh).values():
        ok &= ~outside_range(values).any(axis=-1)
    if not ok.any():
        return omega, ok
    n_nodes = mesh.nodes.shape[1]

    # the attachments on their nodes, as `.mesh.assemble` and `.flex.flexibility` put them
    attached = np.zeros((n_designs, n_nodes, 4))
    attached[:, edges] = st.attached
    held = np.zeros((n_nodes, 2), dtype=bool)
    held[edges] = pattern[:, :2]
    free = np.flatnonzero(~held.reshape(-1))
    s2 = mesh.slope_scale**2
    extra_m = np.zeros((n_designs, 2 * n_nodes))
    extra_m[:, 0::2], extra_m[:, 1::2] = attached[..., 0], attached[..., 1] / s2
    m = _dense(element_band(element_entries(mesh, mass), extra_m))[:, free][:, :, free]

    # the ground springs of `.flex.flexibility`: (node, w | theta), sorted
    spring = pattern[:, [0, 1]] | pattern[:, [2, 3]]  # held or a finite spring
    where_b, dofs = np.nonzero(spring)
    nodes = edges[where_b]
    k = attached[:, edges[where_b], 2 + dofs]
    rigid_s = pattern[where_b, dofs]
    with np.errstate(divide="ignore"):
        compliance = np.where(rigid_s, 0.0, 1.0 / np.where(rigid_s, 1.0, k))
    start = np.flatnonzero((nodes == 0) & rigid_s)

    # rigid-body modes on the free unknowns, M-orthonormal (`.flex.rigid_vectors`)
    full = np.zeros((n_designs, 2 * n_nodes, n_rigid))
    a, b = st.rigid[:, None, :, 0], st.rigid[:, None, :, 1]
    full[:, 0::2] = a + b * mesh.nodes[:, :, None]
    full[:, 1::2] = b * mesh.slope_scale[:, :, None]
    rigid, independent = mass_orthonormal_stack(full[:, free], m)
    ok &= independent
    mass_rigid = m @ rigid

    with np.errstate(all="ignore"):  # designs outside the range are masked out
        system = support_system(mesh, nodes, dofs, compliance, start, n_rigid)
    ok &= np.all(system.dropped <= 1e-8, axis=-1) & (system.smallest >= SINGULAR)
    wanted = n_modes - n_rigid
    omega[:, : min(n_rigid, n_modes)] = 0.0
    if wanted <= 0:
        return omega, ok

    # G L: the sweep of the columns of the mass factor (`.eigen.solve_eigen`), the loads
    # self-equilibrated with rigid-body modes (`.flex.SupportSystem.apply`)
    with np.errstate(all="ignore"):
        n_free = len(free)
        safe = m if ok.all() else np.where(ok[:, None, None], m, np.eye(n_free))
        factor = _mass_factor(safe, mass)
        if factor is None:  # pragma: no cover - M is positive definite
            return omega, np.zeros(n_designs, dtype=bool)
        loads = factor - mass_rigid @ (np.swapaxes(rigid, 1, 2) @ factor) if n_rigid else factor
        swept = system.sweep(mesh, free, loads)
        support = _support_bound(mesh, system, free, factor, *swept)
        gl = system.combine(mesh, free, *swept)
        if n_rigid:
            gl = gl - rigid @ (np.swapaxes(mass_rigid, 1, 2) @ gl)
        if mass == "consistent":  # L is banded like M: L^T (G L) in a few products
            bands = [np.diagonal(factor, -d, axis1=1, axis2=2) for d in range(_BAND + 1)]
            c = _lower_transpose_times(bands, gl)
        else:  # a diagonal L
            c = np.diagonal(factor, axis1=1, axis2=2)[:, :, None] * gl
        ok &= np.isfinite(c).all(axis=(1, 2))
        c[~ok] = 0.0
        mu, z, good = largest_compliances(c, wanted, vectors=bool(pattern[:, 4:].any()))
        ok &= good
        omega2 = 1.0 / mu
        ok &= np.isfinite(omega2).all(axis=1)
        omega[:, n_rigid:] = np.sqrt(omega2)
        share = np.zeros_like(mu)
        if z is not None:  # the point masses' share of the kinetic energy of each mode
            x = (gl @ z) / mu[:, None, :]  # x = G L z / mu, unit modal mass
            point = np.einsum("dik,di,dik->dk", x, extra_m[:, free], x)
            share = point / np.einsum("dik,dij,djk->dk", x, m, x)
        ok &= _no_warning(mesh, omega2, share, support[:, None] * omega2)
    omega[~ok] = np.nan
    return omega, ok


def _mass_factor(m: np.ndarray, mass: MassKind) -> np.ndarray | None:
    """L with M = L L^T (`.eigen.mass_factor`), (D, n_free, n_massive); None if it fails.

    The Cholesky factor for a consistent mass; for a lumped one the square roots of the
    diagonal, on the unknowns that carry mass in every design (the others are zero
    columns, which only add zero eigenvalues to C).
    """
    if mass == "consistent":
        try:
            return np.asarray(np.linalg.cholesky(m))
        except np.linalg.LinAlgError:
            return None
    d = np.diagonal(m, axis1=1, axis2=2)
    out = np.zeros(m.shape)
    rows = np.arange(m.shape[1])
    out[:, rows, rows] = np.sqrt(np.maximum(d, 0.0))
    return out


def _no_warning(
    mesh: Mesh, omega2: np.ndarray, share: np.ndarray, support: np.ndarray
) -> np.ndarray:
    """Designs whose per-design estimates are proven to give no warning and no error.

    The conditions of `.method.solve`: a warning when a mode's rounding exceeds its
    discretization error (above eps), or its support rounding both; an error when the
    support rounding exceeds `.method.SUPPORT_LIMIT`. With a lower bound on the
    discretization error (``share``: the point masses' share of each mode's kinetic
    energy) and an upper one on the support rounding (``support``, `_support_bound`),
    both are excluded where rounding <= disc_low and support <= max(disc_low, rounding)
    (and <= 1e-2), with the margin `_MARGIN`.
    """
    ratio = omega2 / omega2[:, :1]
    rounding = EPS * (ROUNDING * mesh.n_elements * np.sqrt(ratio) + ratio)
    per_element = mesh.mass_per_length * mesh.length**4 / mesh.stiffness
    smallest = np.min(per_element, axis=1)[:, None] * omega2 / 720.0
    disc_low = np.minimum(smallest, 1.0) * np.clip(1.0 - share, 0.0, 1.0)
    limit = _MARGIN * disc_low
    fine = (rounding <= limit) & (support <= np.maximum(limit, _MARGIN * rounding))
    return np.asarray(np.all(fine & (support <= _MARGIN * SUPPORT_LIMIT), axis=1))


def _support_bound(
    mesh: Mesh,
    system: SupportSystem,
    free: np.ndarray,
    factor: np.ndarray,
    w: np.ndarray,
    theta: np.ndarray,
    conditions: np.ndarray,
) -> np.ndarray:
    """A bound on `.flex.Flexibility.support_rounding` of every mode over omega^2, (D,).

    ``w``, ``theta`` and ``conditions`` are the sweep of the columns of the mass factor L
    (`.flex.SupportSystem.sweep`; self-equilibrated loads with rigid-body modes, which
    leave the loads of the elastic modes unchanged). A mode x of unit modal mass has the
    load v = M x = L y with |y| = 1. The estimate's two terms are eps omega^2 |B v| max_j
    |v^T F_j| (B: the scaled conditions of the sweep, F_j: the field of the j-th
    sensitive direction) and eps omega^2 |v|^T T(v) (T: the absolute particular sweep plus
    the absolute fields times the absolute unknowns); over omega^2 they are at most eps
    |B L|_F max_j |L^T F_j| and eps (|Q|_1 |Q|_inf)^(1/2), Q = |L|^T T(L) (the sweep's
    terms of every column of L, in absolute values).
    """
    if system.sensitive.shape[-1] == 0:
        return np.zeros(factor.shape[0])
    b_norm = np.linalg.norm(conditions / system.row[:, :, None], axis=(1, 2))
    fields = on_free(
        mesh, free, system.fields_w @ system.sensitive, system.fields_t @ system.sensitive
    )
    f_norm = np.max(np.linalg.norm(np.swapaxes(factor, 1, 2) @ fields, axis=1), axis=1)
    unknowns = np.abs(system.solve @ conditions)
    terms = on_free(
        mesh, free,
        np.abs(w) + np.abs(system.fields_w) @ unknowns,
        np.abs(theta) + np.abs(system.fields_t) @ unknowns,
    )
    size = np.abs(factor)
    rows = np.swapaxes(size, 1, 2) @ terms.sum(axis=2, keepdims=True)  # Q 1
    columns = np.swapaxes(size.sum(axis=2, keepdims=True), 1, 2) @ terms  # 1^T Q
    q_norm = np.sqrt(rows.max(axis=(1, 2)) * columns.max(axis=(1, 2)))
    return np.asarray(EPS * np.maximum(b_norm * f_norm, q_norm) * (1.0 + 1e-6))
