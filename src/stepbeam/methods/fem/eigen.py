"""Eigen-solution of G M x = mu x (mu = 1 / omega^2) for the lowest elastic modes.

With the mass factored as M = L L^T (banded Cholesky for the consistent mass;
L = sqrt of the diagonal on the unknowns that carry mass for the lumped mass)
the problem becomes the standard symmetric one

    C z = mu z,   C = L^T G L,   x = G L z / mu,

whose largest eigenvalues are the lowest frequencies (shift-invert about 0:
G = K^-1). Unknowns without mass (the slopes under a lumped mass) drop out of
C: that is the static condensation of the rotations, done by G itself, and
the massless unknowns of x are recovered by the last product with G.

Small models use dense ``scipy.linalg.eigh`` on C; large ones ARPACK's Lanczos
(``scipy.sparse.linalg.eigsh``) with C applied by sweeps, O(n) per product.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, LinearOperator, eigsh

from ...errors import SolverError
from .flex import Flexibility
from .mesh import Model

__all__ = ["DENSE_LIMIT", "Eigen", "Eigensolver", "mass_factor", "solve_eigen"]

Eigensolver = Literal["auto", "dense", "sparse"]

#: Largest number of mass-carrying unknowns solved densely by ``"auto"``
#: (measured crossover of dense eigh and Lanczos, bench/bench_fem.py).
DENSE_LIMIT = 200


@dataclass(frozen=True, eq=False)
class Eigen:
    """Lowest elastic eigenpairs.

    Attributes
    ----------
    omega2 : ndarray, shape (k,)
        omega^2 [1/s^2], ascending.
    vectors : ndarray, shape (n_free, k)
        Eigenvectors on the free unknowns (w [m], phi [m]), unit modal mass.
    solver : str
        What solved it.
    applications : int or None
        Products with G (Lanczos only).
    """

    omega2: np.ndarray
    vectors: np.ndarray
    solver: str
    applications: int | None


def mass_factor(model: Model) -> sp.csr_array:
    """L with M = L L^T, shape (n_free, n_massive); columns only for unknowns with mass."""
    mass = model.mass
    n = mass.shape[0]
    if model.mass_kind == "lumped":
        d = mass.diagonal()
        massive = np.flatnonzero(d > 0)
        return sp.csr_array(
            (np.sqrt(d[massive]), (massive, np.arange(len(massive)))), shape=(n, len(massive))
        )
    coo = mass.tocoo()
    band = int(np.max(np.abs(coo.row - coo.col))) if coo.nnz else 0
    ab = np.zeros((band + 1, n))
    for i in range(band + 1):
        ab[i, : n - i] = mass.diagonal(-i)
    try:
        c = sla.cholesky_banded(ab, lower=True)
    except np.linalg.LinAlgError as err:  # pragma: no cover - M is positive definite
        raise SolverError(f"fem: the mass matrix is not positive definite ({err})") from None
    diagonals = [c[i, : n - i] for i in range(band + 1)]
    return sp.csr_array(sp.diags_array(diagonals, offsets=[-i for i in range(band + 1)]))


def solve_eigen(flex: Flexibility, k: int, eigensolver: Eigensolver) -> Eigen:
    """The ``k`` lowest elastic modes of the model behind ``flex``."""
    factor = mass_factor(flex.model)
    n_massive = factor.shape[1]
    dense = eigensolver == "dense" or (
        eigensolver == "auto" and (n_massive <= DENSE_LIMIT or k >= n_massive - 1)
    )
    if eigensolver == "sparse" and k >= n_massive - 1:
        dense = True  # ARPACK needs k < n - 1
    if dense:
        omega2, vectors = _dense(flex, factor, k)
        solver, applications = "scipy.linalg.eigh (dense, L^T K^-1 L)", None
    else:
        omega2, vectors, applications = _lanczos(flex, factor, k)
        solver = "scipy.sparse.linalg.eigsh (Lanczos, shift-invert about 0 by sweeps)"
    if np.any(~np.isfinite(omega2)) or np.any(omega2 <= 0):
        raise SolverError("fem: the eigensolver returned a non-positive elastic eigenvalue")
    # Unit modal mass, sign: largest deflection positive (the shapes renormalize anyway).
    vectors = vectors / np.sqrt(np.einsum("ik,ik->k", vectors, flex.model.mass @ vectors))
    return Eigen(omega2, vectors, solver, applications)


def _dense(flex: Flexibility, factor: sp.csr_array, k: int) -> tuple[np.ndarray, np.ndarray]:
    n_massive = factor.shape[1]
    gl = flex.apply(factor.toarray())
    c = factor.T @ gl
    c = (c + c.T) / 2.0
    mu, z = sla.eigh(c, subset_by_index=[n_massive - k, n_massive - 1])
    mu, z = mu[::-1], z[:, ::-1]
    if np.any(mu <= 0):
        raise SolverError("fem: the flexibility has fewer positive eigenvalues than modes asked")
    return 1.0 / mu, (gl @ z) / mu


def _lanczos(
    flex: Flexibility, factor: sp.csr_array, k: int
) -> tuple[np.ndarray, np.ndarray, int]:
    n_massive = factor.shape[1]
    count = [0]

    def matmat(v: np.ndarray) -> np.ndarray:
        v = v.reshape(n_massive, -1)
        count[0] += v.shape[1]
        return np.asarray(factor.T @ flex.apply(factor @ v))

    operator = LinearOperator(
        (n_massive, n_massive), matvec=matmat, matmat=matmat, dtype=float
    )
    start = np.random.default_rng(0).standard_normal(n_massive)
    try:
        mu, z = eigsh(operator, k=k, which="LA", v0=start)
    except (ArpackNoConvergence, ArpackError) as err:
        raise SolverError(f"fem: Lanczos did not converge ({err})") from None
    order = np.argsort(mu)[::-1]
    mu, z = mu[order], z[:, order]
    if np.any(mu <= 0):
        raise SolverError("fem: the flexibility has fewer positive eigenvalues than modes asked")
    # Rayleigh-Ritz on the Lanczos vectors with the product they need anyway: ARPACK's
    # eigenvalues carry the rounding of the whole recurrence (4e-11 relative on a beam
    # with a 1e-8 stiffness contrast), the Rayleigh quotients only that of one product
    gl = flex.apply(factor @ z)
    count[0] += k
    h = z.T @ (factor.T @ gl)
    mu_r, rot = np.linalg.eigh((h + h.T) / 2.0)
    order = np.argsort(mu_r)[::-1]
    mu, rot = mu_r[order], rot[:, order]
    if np.any(mu <= 0):
        raise SolverError("fem: the flexibility has fewer positive eigenvalues than modes asked")
    x = (gl @ rot) / mu
    return 1.0 / mu, x, count[0]
