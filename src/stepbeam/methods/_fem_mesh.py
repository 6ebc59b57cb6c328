"""The finite-element model of a beam: mesh, element matrices, sparse assembly.

Cubic Hermite Euler-Bernoulli elements, two degrees of freedom per node: the
deflection w [m] and the *scaled* slope phi = s theta [m], where s [m] is a length
attached to the node (the length of its elements; at a node between elements of
different length, the shorter one). With s = h the element matrices are a single
factor times an integer matrix, so the assembly of a uniform run of elements is
exact up to that one factor (no rounding in the sums), and w and phi have the
same scale.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.sparse as sp

from ..model import Beam

__all__ = [
    "ELEMENT_MASS_CONSISTENT",
    "ELEMENT_STIFFNESS",
    "MassKind",
    "Mesh",
    "Model",
    "assemble",
    "build_mesh",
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
    """

    nodes: np.ndarray
    length: np.ndarray
    stiffness: np.ndarray
    mass_per_length: np.ndarray
    slope_scale: np.ndarray

    @property
    def n_elements(self) -> int:
        return len(self.length)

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
    for piece, number in zip(split.segments, owner, strict=True):
        whole = beam.segments[int(number)].length
        count = max(1, round(elements * piece.length / whole))
        pieces_h.append(np.full(count, piece.length / count))
        pieces_ei.append(np.full(count, piece.bending_stiffness))
        pieces_mu.append(np.full(count, piece.mass_per_length))
    h = np.concatenate(pieces_h)
    nodes = np.concatenate([[0.0], np.cumsum(h)])
    nodes[-1] = beam.length
    # Node positions at the piece boundaries exactly as the beam has them.
    edges = np.concatenate([[0], np.cumsum([len(p) for p in pieces_h])])
    nodes[edges] = split.boundaries
    scale = np.empty(len(nodes))
    scale[0], scale[-1] = h[0], h[-1]
    scale[1:-1] = np.minimum(h[:-1], h[1:])
    return Mesh(nodes, h, np.concatenate(pieces_ei), np.concatenate(pieces_mu), scale)


@dataclass(frozen=True, eq=False)
class Model:
    """The assembled eigenproblem K x = lambda M x on the free degrees of freedom.

    Attributes
    ----------
    mesh : Mesh
        The mesh it was built on.
    stiffness, mass : scipy.sparse.csr_array, shape (n_free, n_free)
        K [N/m] and M [kg] in the unknowns (w, phi) of the free degrees of freedom.
    free : ndarray of int, shape (n_free,)
        Index of each free unknown among the 2 n_nodes ones (2 i: w_i, 2 i + 1: phi_i).
    spring_ratio : float
        Largest finite ground spring over its node's mass [1/s^2], 0 if none.
    mass_kind : {"consistent", "lumped"}
        The mass matrix.
    """

    mesh: Mesh
    stiffness: sp.csr_array
    mass: sp.csr_array
    free: np.ndarray
    spring_ratio: float
    mass_kind: MassKind

    @property
    def size(self) -> int:
        return len(self.free)

    def full_vector(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nodal (w [m], theta [rad]) from a vector (or columns) on the free unknowns."""
        n_nodes = len(self.mesh.nodes)
        shape = (2 * n_nodes,) + x.shape[1:]
        full = np.zeros(shape)
        full[self.free] = x
        w = full[0::2]
        theta = full[1::2] / self.mesh.slope_scale.reshape((-1,) + (1,) * (x.ndim - 1))
        return w, theta


def _element_matrices(mesh: Mesh, mass: MassKind) -> tuple[np.ndarray, np.ndarray]:
    """Element K and M, shape (n_elements, 4, 4), in the nodes' unknowns (w, phi)."""
    h = mesh.length
    # phi = s theta, so h theta = (h / s) phi: a factor on the slope rows and columns.
    t = np.ones((mesh.n_elements, 4))
    t[:, 1] = h / mesh.slope_scale[:-1]
    t[:, 3] = h / mesh.slope_scale[1:]
    factor = mesh.stiffness / h**3
    k_e = factor[:, None, None] * ELEMENT_STIFFNESS[None, :, :]
    uniform = np.all(t == 1.0, axis=1)
    k_e[~uniform] *= t[~uniform, :, None] * t[~uniform, None, :]
    mu_h = mesh.mass_per_length * h
    if mass == "consistent":
        m_e = (mu_h / 420.0)[:, None, None] * ELEMENT_MASS_CONSISTENT[None, :, :]
        m_e[~uniform] *= t[~uniform, :, None] * t[~uniform, None, :]
    else:
        m_e = np.zeros_like(k_e)
        m_e[:, 0, 0] = m_e[:, 2, 2] = mu_h / 2.0
    return k_e, m_e


def assemble(beam: Beam, mesh: Mesh, mass: MassKind) -> Model:
    """Assemble K and M, add the supports, springs and point masses, drop rigid DOFs."""
    n_dof = 2 * len(mesh.nodes)
    k_e, m_e = _element_matrices(mesh, mass)
    first = 2 * np.arange(mesh.n_elements)
    dofs = first[:, None] + np.arange(4)[None, :]
    rows = np.broadcast_to(dofs[:, :, None], k_e.shape).ravel()
    cols = np.broadcast_to(dofs[:, None, :], k_e.shape).ravel()
    extra_k = np.zeros(n_dof)
    extra_m = np.zeros(n_dof)
    fixed = np.zeros(n_dof, dtype=bool)
    node_mass = np.zeros(len(mesh.nodes))  # translational mass per node, for spring_ratio
    np.add.at(node_mass, np.arange(mesh.n_elements), mesh.mass_per_length * mesh.length / 2)
    np.add.at(node_mass, np.arange(1, mesh.n_elements + 1), mesh.mass_per_length * mesh.length / 2)
    for pm in beam.masses:
        i = mesh.node_at(pm.position)
        s = mesh.slope_scale[i]
        extra_m[2 * i] += pm.mass
        extra_m[2 * i + 1] += pm.rotary_inertia / s**2
        node_mass[i] += pm.mass
    ratio = 0.0
    for x, k_t, k_r in beam.ground_springs():
        i = mesh.node_at(x)
        s = mesh.slope_scale[i]
        for dof, k in ((2 * i, k_t), (2 * i + 1, k_r / s**2)):
            if math.isinf(k):
                fixed[dof] = True
            else:
                extra_k[dof] += k
        if math.isfinite(k_t) and k_t > 0:
            ratio = max(ratio, k_t / node_mass[i])
        if math.isfinite(k_r) and k_r > 0:
            ratio = max(ratio, k_r / (node_mass[i] * s**2))
    diag = np.arange(n_dof)
    at = (np.concatenate([rows, diag]), np.concatenate([cols, diag]))
    stiff = sp.coo_array((np.concatenate([k_e.ravel(), extra_k]), at), shape=(n_dof, n_dof)).tocsr()
    shape = (n_dof, n_dof)
    mass_m = sp.coo_array((np.concatenate([m_e.ravel(), extra_m]), at), shape=shape).tocsr()
    free = np.flatnonzero(~fixed)
    stiff = stiff[free][:, free]
    mass_m = mass_m[free][:, free]
    stiff.eliminate_zeros()
    mass_m.eliminate_zeros()
    return Model(mesh, stiff, mass_m, free, ratio, mass)
