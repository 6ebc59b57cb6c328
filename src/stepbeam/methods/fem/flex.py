"""The flexibility operator G = K^-1 of the finite-element model, by a static sweep.

Cubic Hermite elements reproduce the exact static deflection of a beam under
nodal forces and moments (the exact solution is cubic between the nodes), so
K^-1 f is the deflection of the continuous beam under the nodal loads f. That
deflection is computed here by integrating the equilibrium equations from the
left end with cumulative sums,

    V' = 0 and [V] = F at a node,    M' = V and [M] = -C at a node,
    theta' = M / (E I),              w' = theta,

with the left end's deflection and slope and the reaction of every spring or
rigid support as unknowns, fixed by the support conditions (w + R / k = 0 at a
spring, w = 0 at a rigid support, M = V = 0 beyond the right end): a dense
system of 2 + (number of ground springs) unknowns.

Why not factorize K? The condition number of K grows as N^4 and the eigenvalues
that a factorization delivers lose about eps * cond(K) relative accuracy (a 1e-2
error in the first eigenvalue of the paper's beam at 3000 elements per segment).
The sweep's rounding grows only with the number of additions, so it keeps
~1e-13 at a million elements per segment (see docs/fem.md).

Timoshenko elements (interdependent interpolation) have the exact static
stiffness of a Timoshenko beam: between the nodes the static field is the cubic
above plus the shear deflection, w' = psi + Q / (kappa G A) with Q = -V constant
in an element (psi takes theta's place, M = E I psi'). The sweep adds that term and
stays exact. Rayleigh elements have the Hermite stiffness: the same sweep.

Rigid-body modes (beam.rigid_body_modes()) make the support system singular;
the operator is then the flexibility on the M-orthogonal complement of the
rigid motions (loads made self-equilibrated, results made M-orthogonal to the
rigid modes), which leaves every elastic eigenpair unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ...errors import SolverError
from ...model import Beam
from .._common import mass_orthonormal
from .mesh import Mesh, Model

__all__ = [
    "Flexibility", "SupportSystem", "flexibility", "on_free", "rigid_vectors", "support_system",
]

EPS = float(np.finfo(float).eps)
#: A support-system singular value below this is zero: the supports then allow a
#: rigid-body motion the beam's own count does not have. Above it the system is solved
#: and the effect of its conditioning on each mode measured
#: (`Flexibility.support_rounding`): a rigid support 3e-5 L from a clamp has 2e-15 and
#: costs omega^2 ~1e-9 relative.
SINGULAR = EPS**2


def _sweep(
    mesh: Mesh, force: np.ndarray, moment: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Deflection of the beam from w(0) = w'(0) = 0 under nodal loads.

    Parameters
    ----------
    force, moment : ndarray, shape (..., n_nodes, m)
        Nodal forces [N] (along w) and moments [N*m] (conjugate to the slope); a leading
        axis of designs goes with a mesh of many designs (`.batch`).

    Returns
    -------
    w, theta : ndarray, shape (..., n_nodes, m)
        Deflection [m] and slope [rad] at the nodes.
    m_end, v_end : ndarray, shape (..., m)
        Bending moment [N*m] and shear force [N] beyond the right end.
    """
    h = mesh.length[..., :, None]
    ei = mesh.stiffness[..., :, None]
    shear = np.cumsum(force, axis=-2)  # V just right of each node
    bending = -np.cumsum(moment, axis=-2)
    bending[..., 1:, :] += np.cumsum(shear[..., :-1, :] * h, axis=-2)  # M right of each node
    m_e, v_e = bending[..., :-1, :], shear[..., :-1, :]
    theta = np.zeros_like(force)
    theta[..., 1:, :] = np.cumsum((m_e * h + v_e * (h * h / 2.0)) / ei, axis=-2)
    w = np.zeros_like(force)
    increment = theta[..., :-1, :] * h + (m_e * (h * h / 2.0) + v_e * (h**3 / 6.0)) / ei
    if mesh.shear_stiffness is not None:  # Timoshenko: w' = psi + Q / kGA, Q = -V
        increment = increment - v_e * (h / mesh.shear_stiffness[..., :, None])
    w[..., 1:, :] = np.cumsum(increment, axis=-2)
    return w, theta, bending[..., -1, :], shear[..., -1, :]


def rigid_vectors(beam: Beam, model: Model) -> np.ndarray:
    """The rigid-body modes on the free unknowns, M-orthonormal, shape (n_free, n_rigid)."""
    basis = beam.rigid_body_modes()
    x = model.mesh.nodes
    vectors = []
    for a, b in basis:
        full = np.empty(2 * len(x))
        full[0::2] = a + b * x
        full[1::2] = b * model.mesh.slope_scale
        vectors.append(full[model.free])
    if not vectors:
        return np.zeros((model.size, 0))
    return mass_orthonormal(np.array(vectors).T, model.mass)


@dataclass(frozen=True, eq=False)
class Flexibility:
    """G = K^-1 (or its restriction to the elastic motions), applied by sweeps.

    Attributes
    ----------
    model : Model
        The finite-element model.
    rigid : ndarray, shape (n_free, n_rigid)
        M-orthonormal rigid-body modes, deflated from the operator.
    smallest_singular_value : float
        Of the equilibrated support system, relative to its largest (after the
        rigid-body modes are set aside); near eps the supports almost allow
        another rigid motion.
    """

    model: Model
    rigid: np.ndarray
    smallest_singular_value: float
    _system: SupportSystem
    _mass_rigid: np.ndarray

    def support_rounding(self, vectors: np.ndarray, omega2: np.ndarray) -> np.ndarray:
        """Estimated relative error of omega^2 that the support system's rounding causes.

        For each mode x (unit modal mass) the load M x gives the support conditions b;
        a rounding of b (eps relative, in the scaled system) moves the solution along
        each right singular vector v_j by eps |b| / s_j, which changes the deflection
        by the field of v_j and mu = 1 / omega^2 by (M x)^T (that field). This measures
        the effect on the result, not the singular value alone: a rigid support near a
        clamp makes s_j small (the couple of two nearly coincident reactions) but its
        field small too.

        Parameters
        ----------
        vectors : ndarray, shape (n_free, k)
            Eigenvectors, unit modal mass.
        omega2 : ndarray, shape (k,)
            Their omega^2 [1/s^2].
        """
        system = self._system
        if system.sensitive.shape[1] == 0:
            return np.zeros(len(omega2))
        model = self.model
        mesh = model.mesh
        load = model.mass @ vectors
        full = np.zeros((2 * len(mesh.nodes), load.shape[1]))
        full[model.free] = load
        scale = mesh.slope_scale[:, None]
        w, theta, m_end, v_end = _sweep(mesh, full[0::2], full[1::2] * scale)
        b = system.conditions(w, theta, m_end, v_end) / system.row[:, None]
        size = np.linalg.norm(b, axis=0)  # [1] in the scaled system
        # (M x)^T times the field of each sensitive direction, divided by its singular value
        fields = np.zeros((2 * len(mesh.nodes), system.sensitive.shape[1]))
        fields[0::2] = system.fields_w @ system.sensitive
        fields[1::2] = (system.fields_t @ system.sensitive) * scale
        effect = np.abs(load.T @ fields[model.free])  # (k, n_directions)
        solve_error = EPS * omega2 * size * np.max(effect, axis=1)
        # the rounding of y = (particular solution) + (fields of the unknowns), which
        # cancel where a support's reactions form a near couple: eps times the sizes of
        # the summands, weighted by |M x|
        unknowns = -system.solve @ (b * system.row[:, None])
        terms = np.zeros_like(full)
        terms[0::2] = np.abs(w) + np.abs(system.fields_w) @ np.abs(unknowns)
        terms[1::2] = (np.abs(theta) + np.abs(system.fields_t) @ np.abs(unknowns)) * scale
        sum_error = EPS * omega2 * np.einsum("ik,ik->k", np.abs(load), terms[model.free])
        return np.asarray(np.maximum(solve_error, sum_error))

    def apply(self, load: np.ndarray) -> np.ndarray:
        """Displacements (w, phi) of the free unknowns under loads ``load``.

        Parameters
        ----------
        load : ndarray, shape (n_free,) or (n_free, m)
            Generalized forces conjugate to the free unknowns (w, phi).
        """
        single = load.ndim == 1
        y = self._system.apply(
            self.model.mesh, self.model.free, load[:, None] if single else load,
            self.rigid, self._mass_rigid,
        )
        return np.asarray(y[:, 0] if single else y)


def flexibility(beam: Beam, model: Model) -> Flexibility:
    """Build the sweep operator for ``model`` (one sweep per ground spring).

    Raises
    ------
    SolverError
        If the supports leave a different number of rigid-body modes than
        ``beam.rigid_body_modes()`` finds.
    """
    mesh = model.mesh
    # Ground springs, summed per node and unknown: (node, 0 = w | 1 = theta, k).
    springs: dict[tuple[int, int], float] = {}
    for x, k_t, k_r in beam.ground_springs():
        node = mesh.node_at(x)
        for dof, k in ((0, k_t), (1, k_r)):
            if k > 0:
                springs[(node, dof)] = springs.get((node, dof), 0.0) + k
    keys = sorted(springs)
    nodes = np.array([n for n, _ in keys], dtype=int)
    dofs = np.array([d for _, d in keys], dtype=int)
    compliance = np.array([0.0 if math.isinf(springs[k]) else 1.0 / springs[k] for k in keys])
    start = np.array(
        [i for i, key in enumerate(keys) if key[0] == 0 and math.isinf(springs[key])], dtype=int
    )
    rigid = rigid_vectors(beam, model)
    n_rigid = rigid.shape[1]
    system = support_system(mesh, nodes, dofs, compliance, start, n_rigid)
    if np.any(system.dropped > 1e-8):
        raise SolverError(
            f"fem: the supports and springs leave fewer rigid-body modes than the beam's "
            f"{n_rigid} (singular values {', '.join(f'{v:.2g}' for v in system.dropped)})"
        )
    smallest = float(system.smallest)
    if not smallest >= SINGULAR:
        raise SolverError(
            f"fem: the supports and springs leave more rigid-body modes than the beam's "
            f"{n_rigid} (support system singular value {smallest:.1e}, numerically zero)"
        )
    return Flexibility(
        model=model,
        rigid=rigid,
        smallest_singular_value=smallest,
        _system=system,
        _mass_rigid=np.asarray(model.mass @ rigid),
    )


@dataclass(frozen=True, eq=False)
class SupportSystem:
    """The support system of the sweep, solved: its unknowns' fields and inverse.

    The unknowns are w(0), theta(0) and one reaction per ground spring; every array may
    carry a leading axis of designs (`.batch`).

    Attributes
    ----------
    nodes, dofs : ndarray of int, shape (n_springs,)
        Node and unknown (0 = w, 1 = theta) of every ground spring.
    fields_w, fields_t : ndarray, shape (..., n_nodes, 2 + n_springs)
        Deflection [m] and slope [rad] of a unit value of each unknown.
    solve : ndarray, shape (..., 2 + n_springs, n_springs + 2)
        The unknowns from the conditions (`conditions`) of a sweep.
    row : ndarray, shape (..., n_springs + 2)
        The conditions' scales (with their equilibration).
    sensitive : ndarray, shape (..., 2 + n_springs, rank)
        Directions of the unknowns over their singular value.
    dropped : ndarray, shape (..., n_rigid)
        The singular values set aside for the rigid-body modes, relative to the largest
        (all ~0 if the supports leave exactly those modes).
    smallest : ndarray, shape (...)
        The smallest singular value kept, relative to the largest.
    """

    nodes: np.ndarray
    dofs: np.ndarray
    fields_w: np.ndarray
    fields_t: np.ndarray
    solve: np.ndarray
    row: np.ndarray
    sensitive: np.ndarray
    dropped: np.ndarray
    smallest: np.ndarray

    def conditions(
        self, w: np.ndarray, theta: np.ndarray, m_end: np.ndarray, v_end: np.ndarray
    ) -> np.ndarray:
        """The conditions of a sweep: w or theta at each spring, M and V beyond the end.

        Shapes (..., n_nodes, m) and (..., m) in, (..., n_springs + 2, m) out.
        """
        nodes, dofs = self.nodes, self.dofs
        at = np.where(dofs[:, None] == 0, w[..., nodes, :], theta[..., nodes, :])
        return np.concatenate([at, m_end[..., None, :], v_end[..., None, :]], axis=-2)

    def apply(
        self, mesh: Mesh, free: np.ndarray, f: np.ndarray, rigid: np.ndarray,
        mass_rigid: np.ndarray,
    ) -> np.ndarray:
        """G f for columns ``f`` (..., n_free, m): the sweep, the supports, the rigid modes.

        Parameters
        ----------
        mesh : Mesh
            The mesh (arrays (..., n) for many designs, as this system's).
        free : ndarray of int
            The free unknowns (`Model.free`).
        f : ndarray, shape (..., n_free, m)
            Generalized forces conjugate to the free unknowns (w, phi).
        rigid, mass_rigid : ndarray, shape (..., n_free, n_rigid)
            M-orthonormal rigid-body modes R and M R, deflated (inertia relief).
        """
        if rigid.shape[-1]:
            f = f - mass_rigid @ (np.swapaxes(rigid, -1, -2) @ f)  # self-equilibrated part
        y = self.combine(mesh, free, *self.sweep(mesh, free, f))
        if rigid.shape[-1]:
            y = y - rigid @ (np.swapaxes(mass_rigid, -1, -2) @ y)
        return y

    def combine(
        self, mesh: Mesh, free: np.ndarray, w: np.ndarray, theta: np.ndarray,
        conditions: np.ndarray,
    ) -> np.ndarray:
        """The free unknowns of a `sweep` (its w, theta and conditions) on the supports."""
        unknowns = -self.solve @ conditions
        w += self.fields_w @ unknowns
        theta += self.fields_t @ unknowns
        return on_free(mesh, free, w, theta)

    def sweep(
        self, mesh: Mesh, free: np.ndarray, f: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The sweep from w(0) = theta(0) = 0 under loads ``f`` on the free unknowns.

        ``f`` has shape (..., n_free, m); returns w [m] and theta [rad] at the nodes,
        (..., n_nodes, m), and the sweep's `conditions`.
        """
        full = np.zeros(f.shape[:-2] + (2 * mesh.nodes.shape[-1], f.shape[-1]))
        full[..., free, :] = f
        scale = mesh.slope_scale[..., :, None]
        w, theta, m_end, v_end = _sweep(mesh, full[..., 0::2, :], full[..., 1::2, :] * scale)
        return w, theta, self.conditions(w, theta, m_end, v_end)


def on_free(mesh: Mesh, free: np.ndarray, w: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Nodal w [m] and theta [rad] (..., n_nodes, m) as the free unknowns (w, phi = s theta)."""
    full = np.zeros(w.shape[:-2] + (2 * w.shape[-2], w.shape[-1]))
    full[..., 0::2, :] = w
    full[..., 1::2, :] = theta * mesh.slope_scale[..., :, None]
    return full[..., free, :]


def support_system(
    mesh: Mesh,
    nodes: np.ndarray,
    dofs: np.ndarray,
    compliance: np.ndarray,
    start: np.ndarray,
    n_rigid: int,
) -> SupportSystem:
    """The support system of the springs (``nodes``, ``dofs``: 0 = w, 1 = theta), solved.

    Parameters
    ----------
    mesh : Mesh
        The mesh (arrays (..., n) for many designs).
    nodes, dofs : ndarray of int, shape (n_springs,)
        Node and unknown of every ground spring, sorted.
    compliance : ndarray, shape (..., n_springs)
        1 / k of each spring [m/N, rad/(N m)], 0 where rigid.
    start : ndarray of int
        The springs that hold node 0 rigidly (their unknown is eliminated).
    n_rigid : int
        Rigid-body modes the supports leave (their singular values are set aside).
    """
    n_nodes = mesh.nodes.shape[-1]
    lead = mesh.nodes.shape[:-1]
    n_s = len(nodes)
    # Unknowns: w(0), theta(0), then one reaction per spring. Their fields:
    fields_w = np.zeros(lead + (n_nodes, 2 + n_s))
    fields_t = np.zeros(lead + (n_nodes, 2 + n_s))
    fields_w[..., 0] = 1.0
    fields_w[..., 1] = mesh.nodes
    fields_t[..., 1] = 1.0
    force = np.zeros(lead + (n_nodes, n_s))
    moment = np.zeros(lead + (n_nodes, n_s))
    force[..., nodes[dofs == 0], np.flatnonzero(dofs == 0)] = 1.0
    moment[..., nodes[dofs == 1], np.flatnonzero(dofs == 1)] = 1.0
    w, theta, m_end, v_end = _sweep(mesh, force, moment)
    fields_w[..., 2:] = w
    fields_t[..., 2:] = theta
    ends = np.zeros(lead + (2, 2 + n_s))
    ends[..., 0, 2:], ends[..., 1, 2:] = m_end, v_end
    at = np.where(dofs[:, None] == 0, fields_w[..., nodes, :], fields_t[..., nodes, :])
    system = np.concatenate([at, ends], axis=-2)
    system[..., np.arange(n_s), 2 + np.arange(n_s)] += compliance

    # Scale to metres: each unknown by its size, and each condition by its value, for a
    # deflection of 1 m (flexibility ~ integral of dx / (E I)), then equilibrate the rows.
    # The solution then has absolute errors ~ eps times the deflection, for every unknown.
    length = mesh.nodes[..., -1:]
    flex_ref = np.sum(mesh.length / mesh.stiffness, axis=-1, keepdims=True)  # [1/(N m)]
    force_size, moment_size = 1.0 / (flex_ref * length**2), 1.0 / (flex_ref * length)
    col = np.concatenate(
        [np.ones(lead + (1,)), 1.0 / length, np.where(dofs == 0, force_size, moment_size)],
        axis=-1,
    )
    row = np.concatenate(
        [np.where(dofs == 0, 1.0, 1.0 / length), moment_size, force_size], axis=-1
    )
    # A rigid support at the start node fixes w(0) or theta(0) to exactly 0 (its row is
    # the unit row of that unknown): eliminate both, so that the sweep starts from the
    # exact value instead of one solved with an absolute error of eps times the particular
    # solution's size (which, behind a compliant region, can exceed the true deflection
    # by 10^5 and more; a 1e-8 stiffness contrast then cost omega^2 1e-7 relative). The
    # rows are equilibrated after the elimination (a support near the clamp keeps only
    # its small reaction terms).
    fixed = dofs[start]  # column: 0 = w(0), 1 = theta(0)
    keep_rows = np.setdiff1d(np.arange(n_s + 2), start)
    keep_cols = np.setdiff1d(np.arange(n_s + 2), fixed)
    scaled = system * col[..., None, :] / row[..., :, None]
    reduced = scaled[..., keep_rows, :][..., keep_cols]
    peak = np.ones(lead + (n_s + 2,))
    peak[..., keep_rows] = np.max(np.abs(reduced), axis=-1, initial=0.0)
    peak[peak == 0] = 1.0
    row = row * peak
    u, sing, vt = np.linalg.svd(reduced / peak[..., keep_rows, None])
    rank = sing.shape[-1] - n_rigid
    top = sing[..., :1] if sing.shape[-1] else np.ones(lead + (1,))
    top = np.where(top > 0, top, 1.0)
    dropped = sing[..., rank:] / top
    kept = sing[..., :rank]
    smallest = kept[..., -1] / top[..., 0] if rank else np.ones(lead)
    with np.errstate(divide="ignore", invalid="ignore"):  # zeros: refused by the caller
        inverse = np.zeros(lead + (n_s + 2, n_s + 2))
        part = (np.swapaxes(vt[..., :rank, :], -1, -2) / kept[..., None, :]) @ np.swapaxes(
            u[..., :, :rank], -1, -2
        )
        inverse[..., keep_cols[:, None], keep_rows] = part
        solve = inverse * col[..., :, None] / row[..., None, :]
        # directions of the unknowns, in their units, divided by their singular value
        directions = np.zeros(lead + (n_s + 2, rank))
        directions[..., keep_cols, :] = np.swapaxes(vt[..., :rank, :], -1, -2)
        sensitive = (directions * col[..., :, None]) / kept[..., None, :]
    return SupportSystem(
        nodes, dofs, fields_w, fields_t, solve, row, sensitive, dropped, np.asarray(smallest)
    )
