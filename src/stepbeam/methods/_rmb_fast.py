"""Structured RMB solver: the chain's compliance by sweeps, and Lanczos for the lowest modes.

In the paper's joint coordinates the stiffness is diagonal and every particle's motion is a
sum over the joints nearer the left end. The equations of motion K q = omega^2 M q, with
M = J^T m J, are solved in flexibility form: for particle displacements y,

    y = omega^2 G m y,     G = J K^{-1} J^T   (compliance at the particles),

so 1/omega^2 are the largest eigenvalues of the symmetric operator m^{1/2} G m^{1/2}.
G is never formed: `Chain.cantilever` applies the compliance of the chain clamped at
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

from ..errors import BeamError, SolverError
from ._rmb_chain import Chain, Workspace

__all__ = ["DENSE_LIMIT", "FastSolution", "solve_fast"]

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

    def __init__(self, chain: Chain, rigid: np.ndarray) -> None:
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
        system = np.zeros((2 + n_att, 2 + n_att))
        system[:2, 2:] = self.e_matrix
        system[2:, :2] = self.e_matrix.T
        system[2:, 2:] = -(flex + np.diag(comp))
        self.row_scale, self.col_scale = _equilibrate(system)
        scaled = system * self.row_scale[:, None] * self.col_scale[None, :]
        try:
            self.lu = scipy.linalg.lu_factor(scaled, check_finite=True)
        except (ValueError, np.linalg.LinAlgError) as err:  # pragma: no cover
            raise SolverError(f"rmb: the supports leave a singular system ({err})") from None
        if np.linalg.cond(scaled) > 1e12:
            raise SolverError("rmb: the supports and springs leave a singular (unstable) model")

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
        rhs[1] = chain.x @ force + (0.0 if moment is None else moment.sum(axis=0))
        rhs[2 : 2 + len(self.real)] = -self._field_at((w, theta), slice(None))
        shape = (-1,) + (1,) * (rhs.ndim - 1)
        sol = scipy.linalg.lu_solve(self.lu, rhs * self.row_scale.reshape(shape))
        sol *= self.col_scale.reshape(shape)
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


def _equilibrate(matrix: np.ndarray, sweeps: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """Row and column scalings that bring every row and column to unit max (Ruiz)."""
    rows = np.ones(matrix.shape[0])
    cols = np.ones(matrix.shape[1])
    a = np.abs(matrix)
    for _ in range(sweeps):
        scaled = a * rows[:, None] * cols[None, :]
        r = scaled.max(axis=1)
        c = scaled.max(axis=0)
        rows /= np.sqrt(np.where(r > 0, r, 1.0))
        cols /= np.sqrt(np.where(c > 0, c, 1.0))
    return rows, cols


def solve_fast(chain: Chain, n_elastic: int, rigid: np.ndarray) -> FastSolution:
    """Lowest ``n_elastic`` elastic modes of the chain.

    Parameters
    ----------
    chain : Chain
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
        try:
            mu, vec = eigsh(op, k=n_elastic, which="LA", ncv=ncv, tol=0.0, maxiter=20 * n_dof)
        except ArpackNoConvergence as err:  # pragma: no cover
            raise SolverError(f"rmb: Lanczos did not converge ({err})") from None
        order = np.argsort(mu)[::-1]
        mu, vec = mu[order], vec[:, order]
        solver = f"Lanczos (ARPACK eigsh, ncv={ncv}) on the compliance operator"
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
    eps = np.finfo(float).eps
    rounding = 50 * eps * (mu[0] / mu)
    return FastSolution(
        omega2=1.0 / mu,
        q_t=q_t,
        q_r=q_r,
        w0=np.asarray(w0),
        theta0=np.asarray(theta0),
        iterations=count[0],
        solver=solver,
        rounding=np.asarray(rounding),
    )
