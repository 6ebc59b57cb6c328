"""Structured RMB solver: the chain's compliance by sweeps, and Lanczos for the lowest modes.

In the paper's joint coordinates the stiffness is diagonal and every particle's motion is a
sum over the joints nearer the left end. The equations of motion K q = omega^2 M q, with
M = J^T m J, are solved in flexibility form: for particle displacements y,

    y = omega^2 G m y,     G = J K^{-1} J^T   (compliance at the particles),

so 1/omega^2 are the largest eigenvalues of the symmetric operator m^{1/2} G m^{1/2}.
G is never formed: `ParticleChain.cantilever` applies the compliance of the chain clamped at
x = 0 by two running sums, and the real supports and springs enter through a small
bordered system in the rigid motion (w0, theta0) of the first body and the reactions of
the attachments (force method). Beams that no support holds get inertia relief: loads and
displacements are projected mass-orthogonally to the rigid-body modes, which are reported
separately.

Nothing is subtracted that is large compared with the result, so the rounding error stays
at the level of double precision however many bodies the chain has (see docs/rmb.md).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from scipy.sparse.linalg import ArpackNoConvergence, LinearOperator, eigsh

from ...errors import BeamError, SolverError
from .chain import ParticleChain, Workspace

__all__ = ["DENSE_LIMIT", "FastSolution", "compliance_check", "solve_fast"]

#: Largest number of mass degrees of freedom for which the operator is formed densely.
DENSE_LIMIT = 400


@dataclass(frozen=True)
class FastSolution:
    """Eigenpairs of the chain: omega^2 [rad^2/s^2] and the joint coordinates of each mode."""

    omega2: np.ndarray
    q_t: list[np.ndarray]  # per mode, shape (n_joints,)
    q_r: list[np.ndarray]
    w0: np.ndarray  # (n_modes,)
    theta0: np.ndarray
    iterations: int
    solver: str
    rounding: np.ndarray  # estimated relative rounding error of each omega^2


class _Supported:
    """Static compliance of the chain on its supports (force method with a bordered system)."""

    def __init__(self, chain: ParticleChain, rigid: np.ndarray) -> None:
        self.chain = chain
        x = chain.x
        real = list(chain.attachments)
        # r-coefficients of every attachment functional, and of the fictitious constraints
        # that hold the rigid-body modes (their reactions vanish under equilibrated loads)
        cols = [[1.0, x[a.node]] if a.kind == "w" else [0.0, 1.0] for a in real]
        cols += [list(v) for v in rigid]
        self.e_matrix = np.array(cols, dtype=float).T.reshape(2, -1)
        n_att = len(cols)
        # cantilever response to a unit reaction of each attachment away from node 0
        self.loaded = [i for i, a in enumerate(real) if a.node > 0]
        n_nodes = len(x)
        force = np.zeros((n_nodes, len(self.loaded)))
        moment = np.zeros_like(force)
        for col, i in enumerate(self.loaded):
            a = real[i]
            (force if a.kind == "w" else moment)[a.node, col] = 1.0
        if self.loaded:  # columns contiguous: they are added to the fields one at a time
            self.phi = tuple(np.asfortranarray(a) for a in chain.cantilever(force, moment))
        else:
            self.phi = ()
        flex = np.zeros((n_att, n_att))
        self.real = real
        for col, j in enumerate(self.loaded):
            flex[: len(real), j] = self._field_at(self.phi, col)
        comp = np.array([1.0 / a.stiffness for a in real] + [0.0] * len(rigid))
        self.solution_map = _saddle_inverse(self.e_matrix, flex + np.diag(comp), chain.length)

    def _field_at(self, fields: tuple[np.ndarray, ...], col: int | slice) -> np.ndarray:
        """Value of every real attachment's functional in ``fields`` = (w, theta, ...)."""
        w, theta = fields[0], fields[1]
        if w.ndim == 1:
            return np.array([(w if a.kind == "w" else theta)[a.node] for a in self.real])
        out = np.zeros((len(self.real),) + w[0, col].shape)
        for i, a in enumerate(self.real):
            out[i] = (w if a.kind == "w" else theta)[a.node, col]
        return out

    def solve(
        self, force: np.ndarray, moment: np.ndarray | None, work: Workspace | None = None
    ) -> tuple[np.ndarray, ...]:
        """Response (w, theta, q_t, q_r, w0, theta0) to node loads.

        ``force`` and ``moment`` (or None) have shape (n + 1,) or (n + 1, batch). With a
        ``work`` space (1-D loads) the arrays returned are its own, overwritten next time.
        """
        chain = self.chain
        w, theta, q_t, q_r = chain.cantilever(force, moment, work)
        n_att = self.e_matrix.shape[1]
        rhs = np.zeros((2 + n_att,) + force.shape[1:])
        rhs[0] = force.sum(axis=0)
        # not BLAS: a threaded dot product costs more than the whole sweep here
        rhs[1] = np.einsum("i,i...->...", chain.x, force)
        if moment is not None:
            rhs[1] += moment.sum(axis=0)
        rhs[2 : 2 + len(self.real)] = -self._field_at((w, theta), slice(None))
        sol = self.solution_map @ rhs
        w0, theta0 = sol[0], sol[1]
        reactions = sol[2 + np.array(self.loaded, dtype=int)]
        if w.ndim > 1:
            if self.loaded:
                pw, pth, pqt, pqr = self.phi
                w, theta = w - pw @ reactions, theta - pth @ reactions
                q_t, q_r = q_t - pqt @ reactions, q_r - pqr @ reactions
            return w + w0 + np.outer(chain.x, theta0), theta + theta0, q_t, q_r, w0, theta0
        # in place: these may be workspace arrays
        for field, phi in zip((w, theta, q_t, q_r), self.phi, strict=False):
            for col, reaction in enumerate(reactions):
                if reaction != 0.0:
                    field -= reaction * phi[:, col]
        if theta0 != 0.0:
            w += theta0 * chain.x
            theta += theta0
        if w0 != 0.0:
            w += w0
        return w, theta, q_t, q_r, w0, theta0


def _saddle_inverse(e_matrix: np.ndarray, flex: np.ndarray, length: float) -> np.ndarray:
    """Inverse of the force-method system [[0, E], [E^T, -H]] by the null-space method.

    The unknowns are the rigid motion z = (w0 [m], theta0 [rad]) of the first body and
    the attachment reactions R (the balance E R = b, the compatibility E^T z - H R = -d).
    A stiff constraint next to another (a support millimetres from a clamp) makes the
    bordered matrix nearly singular although the model is not: its reactions are large
    and opposite. Here R = A b + N y with E N = 0, so only N^T H N, the flexibility of
    the statically redundant reactions, is inverted; it is singular only when the model
    is (a mechanism, or redundant rigid constraints on the same motion). Reactions are
    scaled to forces (moments / L) and z to lengths (theta0 L) first.

    Returns
    -------
    ndarray, shape (2 + n, 2 + n)
        X with [z; R] = X [b; -d].
    """
    n = e_matrix.shape[1]
    s_z = np.array([1.0, 1.0 / length])
    e_z = s_z[:, None] * e_matrix
    norms = np.linalg.norm(e_z, axis=0)
    if np.any(norms == 0) or not np.all(np.isfinite(flex)):
        raise SolverError("rmb: the supports and springs leave a singular (unstable) model")
    s_r = 1.0 / norms
    e_s = e_z * s_r[None, :]  # columns of unit length
    h_s = s_r[:, None] * flex * s_r[None, :]
    u, sing, vt = np.linalg.svd(e_s)
    if len(sing) < 2 or sing[-1] < 1e-9 * sing[0]:
        raise SolverError("rmb: the supports and springs leave a singular (unstable) model")
    particular = vt[:2].T @ (u.T / sing[:, None])  # pseudo-inverse of E, (n, 2)
    null = vt[2:].T  # (n, n - 2), orthonormal, E N = 0
    reduced = null.T @ h_s @ null
    reduced = 0.5 * (reduced + reduced.T)
    if null.shape[1]:
        d = np.sqrt(np.abs(np.diag(reduced)))
        if np.any(d == 0):
            raise SolverError("rmb: the supports and springs leave a singular (unstable) model")
        values = np.linalg.eigvalsh(reduced / d[:, None] / d[None, :])
        if values[0] <= 1e3 * n * np.finfo(float).eps * values[-1]:
            raise SolverError("rmb: the supports and springs leave a singular (unstable) model")
        k_map = null @ scipy.linalg.solve(reduced, null.T, assume_a="pos")
    else:
        k_map = np.zeros((n, n))
    # R_s = (I - K H) A b_s + K d_s, z_s = A^T (H R_s - d_s)
    r_b = particular - k_map @ (h_s @ particular)
    r_d = k_map
    z_b = particular.T @ (h_s @ r_b)
    z_d = particular.T @ (h_s @ r_d) - particular.T
    out = np.zeros((2 + n, 2 + n))
    # back to physical units; the right-hand side is [b; -d], so d-columns change sign
    out[:2, :2] = s_z[:, None] * z_b * s_z[None, :]
    out[:2, 2:] = -(s_z[:, None] * z_d * s_r[None, :])
    out[2:, :2] = s_r[:, None] * r_b * s_z[None, :]
    out[2:, 2:] = -(s_r[:, None] * r_d * s_r[None, :])
    return out


def solve_fast(chain: ParticleChain, n_elastic: int, rigid: np.ndarray) -> FastSolution:
    """Lowest ``n_elastic`` elastic modes of the chain.

    Parameters
    ----------
    chain : ParticleChain
        The RMB model.
    n_elastic : int
        Number of elastic modes wanted.
    rigid : ndarray, shape (n_rigid, 2)
        Rigid-body motions (a, b) of w = a + b x that the supports leave free.
    """
    supported = _Supported(chain, rigid)
    i_w = np.flatnonzero(chain.mass > 0)
    i_t = np.flatnonzero(chain.inertia > 0)
    s_w = np.sqrt(chain.mass[i_w])
    s_t = np.sqrt(chain.inertia[i_t])
    n_w = len(i_w)
    n_dof = n_w + len(i_t)
    n_nodes = len(chain.x)

    # rigid modes in the mass-weighted space, orthonormal
    if len(rigid):
        psi = np.vstack(
            [
                s_w[:, None] * (rigid[:, 0][None, :] + np.outer(chain.x[i_w], rigid[:, 1])),
                s_t[:, None] * rigid[:, 1][None, :],
            ]
        )
        psi, _ = np.linalg.qr(psi)
    else:
        psi = np.zeros((n_dof, 0))

    available = n_dof - psi.shape[1]
    if n_elastic > available:
        raise BeamError(
            f"n_modes: this RMB model has {available} elastic modes; ask for fewer modes "
            "or more divisions"
        )

    # the particles are usually nodes 1..n: then slices replace fancy indexing
    w_index: slice | np.ndarray = i_w
    if n_w and i_w[-1] - i_w[0] == n_w - 1:
        w_index = slice(int(i_w[0]), int(i_w[-1]) + 1)
    s_ww = s_w

    # one set of arrays for every product: fresh arrays of 10^7 entries cost page faults
    work = chain.workspace()
    force_1d = np.zeros(n_nodes)
    out_1d = np.empty(n_dof)

    def loads(u: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        if psi.shape[1]:
            u = u - psi @ (psi.T @ u)
        if u.ndim == 1:
            force = force_1d
            np.multiply(s_ww, u[:n_w], out=force[w_index])
        else:
            force = np.zeros((n_nodes, u.shape[1]))
            force[w_index] = s_ww[:, None] * u[:n_w]
        if not len(i_t):
            return force, None
        moment = np.zeros_like(force)
        moment[i_t] = (s_t if u.ndim == 1 else s_t[:, None]) * u[n_w:]
        return force, moment

    def response(u: np.ndarray, shared: bool = False) -> tuple[np.ndarray, ...]:
        return supported.solve(*loads(u), work if shared and u.ndim == 1 else None)

    def operator(u: np.ndarray) -> np.ndarray:
        w, theta = response(u, shared=True)[:2]
        if u.ndim == 1:
            out = out_1d
            np.multiply(s_ww, w[w_index], out=out[:n_w])
            np.multiply(s_t, theta[i_t], out=out[n_w:])
        else:
            out = np.vstack([s_ww[:, None] * w[w_index], s_t[:, None] * theta[i_t]])
        if psi.shape[1]:
            out = out - psi @ (psi.T @ out)
        return out

    probe = operator(np.ones(n_dof) / np.sqrt(n_dof)).copy()
    if not np.all(np.isfinite(probe)):
        raise SolverError(
            "rmb: the compliance of this model overflows double precision (non-finite "
            "values); rescale the beam's units"
        )
    count = [0]
    if n_dof <= DENSE_LIMIT or n_elastic >= n_dof - 1:
        a = operator(np.eye(n_dof))
        a = 0.5 * (a + a.T)
        values, vectors = scipy.linalg.eigh(a)
        order = np.argsort(values)[::-1][:n_elastic]
        mu, vec = values[order], vectors[:, order]
        solver = "dense eigh of the compliance operator"
        count[0] = n_dof
    else:

        def matvec(v: np.ndarray) -> np.ndarray:
            count[0] += 1 if v.ndim == 1 or v.shape[1] == 1 else v.shape[1]
            return operator(v.reshape(-1) if v.ndim == 2 and v.shape[1] == 1 else v).reshape(
                v.shape
            )

        op = LinearOperator((n_dof, n_dof), matvec=matvec, matmat=matvec, dtype=float)
        ncv = min(n_dof, max(2 * n_elastic + 1, 10))  # measured: fewest products and least work
        # a fixed start vector: identical calls give identical results
        start = np.random.default_rng(0).standard_normal(n_dof)
        if psi.shape[1]:
            start -= psi @ (psi.T @ start)
        try:
            mu, vec = eigsh(
                op, k=n_elastic, which="LA", ncv=ncv, tol=0.0, maxiter=20 * n_dof, v0=start
            )
        except ArpackNoConvergence as err:  # pragma: no cover
            raise SolverError(f"rmb: Lanczos did not converge ({err})") from None
        order = np.argsort(mu)[::-1]
        mu, vec = mu[order], vec[:, order]
        solver = f"Lanczos (ARPACK eigsh, ncv={ncv}) on the compliance operator"
    if not np.all(np.isfinite(mu)):  # pragma: no cover - the probe above catches it
        raise SolverError("rmb: non-finite compliance eigenvalue (values out of range)")
    if np.any(mu <= 0):
        raise SolverError("rmb: non-positive compliance eigenvalue; the model is unstable")
    if psi.shape[1]:
        # (a, b) of each orthonormal rigid mode: psi = M^(1/2) [1 x; 0 1] (a, b)
        rows = np.vstack(
            [
                s_w[:, None] * np.column_stack([np.ones(n_w), chain.x[i_w]]),
                s_t[:, None] * np.column_stack([np.zeros(len(i_t)), np.ones(len(i_t))]),
            ]
        )
        rigid_ab = np.linalg.lstsq(rows, psi, rcond=None)[0]
    q_t, q_r, w0, theta0 = [], [], [], []
    for k in range(vec.shape[1]):  # one mode at a time: 1-D sweeps are the fast ones
        w, theta, qt_k, qr_k, w0_k, theta0_k = response(np.ascontiguousarray(vec[:, k]))
        if psi.shape[1]:  # remove the rigid part, as the operator does (inertia relief)
            out = np.concatenate([s_ww * w[w_index], s_t * theta[i_t]])
            ab = rigid_ab @ (psi.T @ out)
            w0_k, theta0_k = w0_k - ab[0], theta0_k - ab[1]
        q_t.append(qt_k)
        q_r.append(qr_k)
        w0.append(float(w0_k))
        theta0.append(float(theta0_k))
    with np.errstate(over="ignore"):
        omega2 = 1.0 / mu
    if not np.all(np.isfinite(omega2)):
        raise SolverError(
            "rmb: omega^2 overflows double precision for this beam; express it in other units"
        )
    eps = np.finfo(float).eps
    rounding = 50 * eps * (mu[0] / mu)
    return FastSolution(
        omega2=omega2,
        q_t=q_t,
        q_r=q_r,
        w0=np.asarray(w0),
        theta0=np.asarray(theta0),
        iterations=count[0],
        solver=solver,
        rounding=np.asarray(rounding),
    )


def compliance_check(
    chain: ParticleChain, rigid: np.ndarray, deflections: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rayleigh quotients and residuals of trial modes in the chain's flexibility form.

    For a chain without rotary inertia, ``deflections`` (node deflections of k trial
    modes, shape (n + 1, k)) are weighted u = m^(1/2) y / |m^(1/2) y| and checked against
    A = m^(1/2) G m^(1/2), applied by the sweeps (no loss of digits with size).

    Returns
    -------
    rho : ndarray, shape (k,)
        u^T A u, the compliance 1/omega^2 the trial vector implies [s^2/rad^2].
    residual : ndarray, shape (k,)
        |A u - rho u| [s^2/rad^2]: rho is within residual^2 / gap of an eigenvalue.
    gram : ndarray, shape (k, k)
        u^T u (the identity for exact modes).
    """
    supported = _Supported(chain, rigid)
    i_w = np.flatnonzero(chain.mass > 0)
    s_w = np.sqrt(chain.mass[i_w])
    u = s_w[:, None] * deflections[i_w]
    u = u / np.linalg.norm(u, axis=0)
    force = np.zeros((len(chain.x), u.shape[1]))
    force[i_w] = s_w[:, None] * u
    w = supported.solve(force, None)[0]
    au = s_w[:, None] * w[i_w]
    rho = np.einsum("ik,ik->k", u, au)
    residual = np.linalg.norm(au - rho[None, :] * u, axis=0)
    return rho, residual, u.T @ u
