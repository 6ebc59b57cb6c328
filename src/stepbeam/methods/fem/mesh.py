"""The finite-element model of a beam: mesh, element matrices, sparse assembly.

Cubic Hermite Euler-Bernoulli elements, two degrees of freedom per node: the
deflection w [m] and the *scaled* slope phi = s theta [m], where s [m] is a length
attached to the node (the length of its elements; at a node between elements of
different length, the shorter one). With s = h the element matrices are a single
factor times an integer matrix, so the assembly of a uniform run of elements is
exact up to that one factor (no rounding in the sums), and w and phi have the
same scale.

Rayleigh and Timoshenko beams (``beam.theory``) use the elements of
`stepbeam.methods._timoshenko.element_matrices`: the Rayleigh element (Hermite
stiffness, consistent mass with the rotary inertia rho I) and the locking-free
interdependent-interpolation Timoshenko element (exact static stiffness with shear
flexibility, consistent mass with rotary inertia). Their rotation unknown is the
section rotation psi (= w' without shear), scaled like the slope.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np
import scipy.sparse as sp

from ...model import Beam
from .._common import attachments_on_nodes
from .._timoshenko import element_matrices

__all__ = [
    "ELEMENT_MASS_CONSISTENT",
    "ELEMENT_STIFFNESS",
    "MassKind",
    "Mesh",
    "Model",
    "assemble",
    "assemble_elements",
    "build_mesh",
    "element_band",
    "element_entries",
    "lumped_element_mass",
]

MassKind = Literal["consistent", "lumped"]

#: Element stiffness in (w1, h theta1, w2, h theta2), times E I / h^3.
ELEMENT_STIFFNESS = np.array(
    [
        [12.0, 6.0, -12.0, 6.0],
        [6.0, 4.0, -6.0, 2.0],
        [-12.0, -6.0, 12.0, -6.0],
        [6.0, 2.0, -6.0, 4.0],
    ]
)
#: Consistent element mass in (w1, h theta1, w2, h theta2), times rho A h / 420.
ELEMENT_MASS_CONSISTENT = np.array(
    [
        [156.0, 22.0, 54.0, -13.0],
        [22.0, 4.0, 13.0, -3.0],
        [54.0, 13.0, 156.0, -22.0],
        [-13.0, -3.0, -22.0, 4.0],
    ]
)


@dataclass(frozen=True, eq=False)
class Mesh:
    """Nodes and elements of a beam (no supports yet).

    Attributes
    ----------
    nodes : ndarray, shape (n_nodes,)
        Node positions x [m], ascending from 0 to L.
    length, stiffness, mass_per_length : ndarray, shape (n_elements,)
        Element length h [m], bending stiffness E I [N*m^2] and rho A [kg/m].
    slope_scale : ndarray, shape (n_nodes,)
        The length s [m] of each node: its rotation unknown is phi = s theta.
    theory : str
        The beam theory of the elements.
    shear_stiffness : ndarray, shape (n_elements,)
        kappa G A [N] (inf unless the theory is Timoshenko).
    rotary_inertia : ndarray, shape (n_elements,)
        rho I [kg*m] (0 for Euler-Bernoulli).
    """

    nodes: np.ndarray
    length: np.ndarray
    stiffness: np.ndarray
    mass_per_length: np.ndarray
    slope_scale: np.ndarray
    theory: str = "euler-bernoulli"
    shear_stiffness: np.ndarray | None = None
    rotary_inertia: np.ndarray | None = None

    @property
    def hermite(self) -> bool:
        """Euler-Bernoulli elements (the integer matrices times one factor)."""
        return self.theory == "euler-bernoulli"

    @property
    def shear_parameter(self) -> np.ndarray:
        """Phi = 12 E I / (kappa G A h^2) of each element [-] (0 without shear)."""
        if self.shear_stiffness is None:
            return np.zeros(self.n_elements)
        return np.asarray(12.0 * self.stiffness / (self.shear_stiffness * self.length**2))

    def element_matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """K and consistent M of every element in (w1, h psi1, w2, h psi2), (n_e, 4, 4).

        Computed once per distinct element (a uniform run of elements shares them). A
        mesh of many designs (arrays (designs, n_e), `.batch`) gives (designs, n_e, 4, 4).
        """
        shape = self.length.shape
        kga = self.shear_stiffness if self.shear_stiffness is not None else np.full(
            shape, np.inf)
        rho_i = self.rotary_inertia if self.rotary_inertia is not None else np.zeros(shape)
        props = np.stack(
            [np.ravel(v) for v in (self.length, self.stiffness, kga, self.mass_per_length,
                                   rho_i)], 1)
        unique, inverse = np.unique(props, axis=0, return_inverse=True)
        k, m = element_matrices(unique[:, 1], unique[:, 2], unique[:, 3], unique[:, 4],
                                unique[:, 0])
        scale = np.array([1.0, 0.0, 1.0, 0.0])[None, :] + np.array(
            [0.0, 1.0, 0.0, 1.0])[None, :] / unique[:, 0:1]
        factor = scale[:, :, None] * scale[:, None, :]
        inverse = np.asarray(inverse).reshape(shape)
        return (k * factor)[inverse], (m * factor)[inverse]

    @property
    def n_elements(self) -> int:
        return int(self.length.shape[-1])

    def node_at(self, x: float) -> int:
        """Index of the node at ``x`` [m] (the nearest one)."""
        return int(np.argmin(np.abs(self.nodes - x)))


def build_mesh(beam: Beam, elements: int) -> Mesh:
    """``elements`` equal elements per segment, with a node at every attachment.

    A segment that carries point masses or springs is cut there; its ``elements``
    elements are shared among the pieces in proportion to their length (at least
    one each), so no element crosses a step or an attachment.
    """
    split = beam.split_at_attachments()
    owner = beam.segment_index(
        (split.boundaries[:-1] + split.boundaries[1:]) / 2.0
    )  # original segment of each piece
    pieces_h: list[np.ndarray] = []
    pieces_ei: list[np.ndarray] = []
    pieces_mu: list[np.ndarray] = []
    pieces_kga: list[np.ndarray] = []
    pieces_ri: list[np.ndarray] = []
    theory = beam.theory
    for piece, number in zip(split.segments, owner, strict=True):
        whole = beam.segments[int(number)].length
        count = max(1, round(elements * piece.length / whole))
        pieces_h.append(np.full(count, piece.length / count))
        pieces_ei.append(np.full(count, piece.bending_stiffness))
        pieces_mu.append(np.full(count, piece.mass_per_length))
        if theory == "timoshenko":
            pieces_kga.append(np.full(count, piece.shear_stiffness))
        if theory != "euler-bernoulli":
            pieces_ri.append(np.full(count, piece.rotary_inertia_per_length))
    h = np.concatenate(pieces_h)
    nodes = np.concatenate([[0.0], np.cumsum(h)])
    nodes[-1] = beam.length
    # Node positions at the piece boundaries exactly as the beam has them.
    edges = np.concatenate([[0], np.cumsum([len(p) for p in pieces_h])])
    nodes[edges] = split.boundaries
    scale = np.empty(len(nodes))
    scale[0], scale[-1] = h[0], h[-1]
    scale[1:-1] = np.minimum(h[:-1], h[1:])
    return Mesh(
        nodes, h, np.concatenate(pieces_ei), np.concatenate(pieces_mu), scale, theory,
        np.concatenate(pieces_kga) if pieces_kga else None,
        np.concatenate(pieces_ri) if pieces_ri else None,
    )


@dataclass(frozen=True, eq=False)
class Model:
    """The assembled eigenproblem K x = lambda M x on the free degrees of freedom.

    Attributes
    ----------
    mesh : Mesh
        The mesh it was built on.
    mass : scipy.sparse.csr_array, shape (n_free, n_free)
        M [kg] in the unknowns (w, phi) of the free degrees of freedom.
    free : ndarray of int, shape (n_free,)
        Index of each free unknown among the 2 n_nodes ones (2 i: w_i, 2 i + 1: phi_i).
    springs : ndarray, shape (2 n_nodes,)
        Finite ground-spring stiffness added to the diagonal of K, per unknown.
    spring_ratio : float
        Largest finite ground spring over its node's mass [1/s^2], 0 if none.
    mass_kind : {"consistent", "lumped"}
        The mass matrix.
    """

    mesh: Mesh
    mass: sp.csr_array
    free: np.ndarray
    springs: np.ndarray
    spring_ratio: float
    mass_kind: MassKind

    @property
    def size(self) -> int:
        return len(self.free)

    @cached_property
    def stiffness(self) -> sp.csr_array:
        """K [N/m], shape (n_free, n_free), assembled on first use.

        The eigen-solution does not need it (it applies K^-1 by sweeps); it is
        here for checks and for solvers that factorize K.
        """
        mesh = self.mesh
        if mesh.hermite:
            values = _element_values(mesh, ELEMENT_STIFFNESS, mesh.stiffness / mesh.length**3)
        else:
            values = _element_values_each(mesh, mesh.element_matrices()[0])
        return _band_matrix(values, self.springs, self.free)

    def full_vector(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nodal (w [m], theta [rad]) from a vector (or columns) on the free unknowns."""
        n_nodes = len(self.mesh.nodes)
        shape = (2 * n_nodes,) + x.shape[1:]
        full = np.zeros(shape)
        full[self.free] = x
        w = full[0::2]
        theta = full[1::2] / self.mesh.slope_scale.reshape((-1,) + (1,) * (x.ndim - 1))
        return w, theta


def _element_values(
    mesh: Mesh, matrix: np.ndarray, factor: np.ndarray
) -> Iterator[tuple[int, int, np.ndarray]]:
    """(a, b, entry (a, b) of every element) in the nodes' unknowns (w, phi).

    ``matrix`` is in (w1, h theta1, w2, h theta2) and scaled by ``factor`` per
    element; phi = s theta, so h theta = (h / s) phi puts h / s on the slope rows
    and columns (1 inside a uniform run of elements, where no rounding enters).
    """
    t = _slope_factors(mesh)
    for a in range(4):
        for b in range(4):
            if matrix[a, b] == 0.0:
                continue
            values = factor * matrix[a, b]
            if a in (1, 3) or b in (1, 3):
                values = values * (t[a] * t[b])
            yield a, b, values


def _element_values_each(
    mesh: Mesh, matrices: np.ndarray
) -> Iterator[tuple[int, int, np.ndarray]]:
    """Like `_element_values` for one matrix per element, shape (n_e, 4, 4), in
    (w1, h psi1, w2, h psi2)."""
    t = _slope_factors(mesh)
    for a in range(4):
        for b in range(4):
            yield a, b, matrices[..., a, b] * (t[a] * t[b])


def _slope_factors(mesh: Mesh) -> np.ndarray:
    """(1, h / s_left, 1, h / s_right) of every element, shape (4, ..., n_e).

    The mesh's arrays may carry a leading axis of designs (`.batch`).
    """
    t = np.ones((4,) + mesh.length.shape)
    t[1] = mesh.length / mesh.slope_scale[..., :-1]
    t[3] = mesh.length / mesh.slope_scale[..., 1:]
    return t


def assemble_elements(mesh: Mesh, matrices: np.ndarray, free: np.ndarray) -> sp.csr_array:
    """Assemble one 4 x 4 matrix per element, in (w1, h psi1, w2, h psi2), on ``free``.

    Parameters
    ----------
    mesh : Mesh
        The mesh the matrices belong to.
    matrices : ndarray, shape (n_elements, 4, 4)
        Element matrices (geometric stiffness, foundation ...).
    free : ndarray of int
        The free unknowns (`Model.free`).

    Returns
    -------
    scipy.sparse.csr_array, shape (n_free, n_free)
        The assembled matrix in the unknowns (w, phi) of `Model`.
    """
    return _band_matrix(
        _element_values_each(mesh, matrices), np.zeros(2 * len(mesh.nodes)), free
    )


def lumped_element_mass(mesh: Mesh) -> np.ndarray:
    """Lumped element masses in (w1, h psi1, w2, h psi2), shape (n_e, 4, 4): rho A h / 2
    on each deflection and rho I h / 2 on each rotation (Rayleigh, Timoshenko)."""
    out = np.zeros(mesh.length.shape + (4, 4))
    half = mesh.mass_per_length * mesh.length / 2.0
    out[..., 0, 0] = out[..., 2, 2] = half
    if mesh.rotary_inertia is not None:
        out[..., 1, 1] = out[..., 3, 3] = mesh.rotary_inertia / (2.0 * mesh.length)
    return out


def _band_matrix(
    entries: Iterator[tuple[int, int, np.ndarray]], diagonal: np.ndarray, free: np.ndarray
) -> sp.csr_array:
    """Sum element entries on the interleaved unknowns as 7 diagonals, keep ``free``."""
    band = element_band(entries, diagonal)
    n = len(diagonal)
    diagonals = [band[3 + d, : n - d] if d >= 0 else band[3 + d, -d:] for d in range(-3, 4)]
    matrix = sp.csr_array(sp.diags_array(diagonals, offsets=list(range(-3, 4))))
    matrix = matrix[free][:, free]
    matrix.eliminate_zeros()
    return matrix


def element_band(
    entries: Iterator[tuple[int, int, np.ndarray]], diagonal: np.ndarray
) -> np.ndarray:
    """Element entries summed on the interleaved unknowns (w, phi) as 7 diagonals.

    Parameters
    ----------
    entries : iterator of (a, b, values)
        Entry (a, b) of every element matrix (`_element_values`), ``values`` of shape
        (..., n_elements).
    diagonal : ndarray, shape (..., 2 n_nodes)
        Added to the main diagonal first (springs, point masses).

    Returns
    -------
    ndarray, shape (..., 7, 2 n_nodes)
        ``band[..., 3 + d, r]`` = A[r, r + d].
    """
    n = diagonal.shape[-1]
    band = np.zeros(diagonal.shape[:-1] + (7, n))
    band[..., 3, :] += diagonal
    for a, b, values in entries:
        band[..., 3 + b - a, a : a + 2 * values.shape[-1] : 2] += values
    return band


def element_entries(mesh: Mesh, mass: MassKind) -> Iterator[tuple[int, int, np.ndarray]]:
    """The entries of every element mass matrix, in the unknowns (w, phi) (`_element_values`)."""
    if not mesh.hermite:
        element_mass = (
            mesh.element_matrices()[1] if mass == "consistent" else lumped_element_mass(mesh)
        )
        return _element_values_each(mesh, element_mass)
    if mass == "consistent":
        per_element = mesh.mass_per_length * mesh.length / 420.0
        return _element_values(mesh, ELEMENT_MASS_CONSISTENT, per_element)
    lumped = np.zeros((4, 4))
    lumped[0, 0] = lumped[2, 2] = 0.5
    return _element_values(mesh, lumped, mesh.mass_per_length * mesh.length)


def assemble(beam: Beam, mesh: Mesh, mass: MassKind) -> Model:
    """Assemble M (and K on demand), add the supports, springs and point masses."""
    n_dof = 2 * len(mesh.nodes)
    extra_k = np.zeros(n_dof)
    extra_m = np.zeros(n_dof)
    fixed = np.zeros(n_dof, dtype=bool)
    half = mesh.mass_per_length * mesh.length / 2
    node_mass = np.zeros(len(mesh.nodes))  # translational mass per node, for spring_ratio
    node_mass[:-1] += half
    node_mass[1:] += half
    on = attachments_on_nodes(beam, mesh.nodes)
    s2 = mesh.slope_scale**2
    extra_m[0::2], extra_m[1::2] = on.mass, on.inertia / s2
    extra_k[0::2], extra_k[1::2] = on.k_t, on.k_r / s2
    fixed[0::2], fixed[1::2] = on.held_t, on.held_r
    node_mass += on.mass
    ratio = float(max(np.max(on.k_t / node_mass), np.max(on.k_r / (node_mass * s2)), 0.0))
    free = np.flatnonzero(~fixed)
    mass_matrix = _band_matrix(element_entries(mesh, mass), extra_m, free)
    return Model(mesh, mass_matrix, free, extra_k, ratio, mass)
