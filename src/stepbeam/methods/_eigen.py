"""The eigen driver every discrete method shares: the largest eigenpairs of a compliance.

RMB and FEM both reduce their model to a symmetric positive semi-definite operator
C = L^T G L (G the compliance, M = L L^T), applied by sweeps, whose largest eigenvalues
mu = 1 / omega^2 are the lowest modes. `largest_eigenpairs` finds them: dense
``scipy.linalg.eigh`` on the assembled C up to a size each method measures for itself,
ARPACK's Lanczos above it with a fixed start vector (identical calls give identical
results) and a Rayleigh-Ritz step on the converged vectors (ARPACK's eigenvalues carry
the rounding of the whole recurrence, the Rayleigh quotients that of one product). One
error policy for both: a solver failure, a non-finite or a non-positive eigenvalue is a
`SolverError` naming the method.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.linalg as sla
from scipy.sparse.linalg import ArpackError, ArpackNoConvergence, LinearOperator, eigsh

from ..errors import SolverError

__all__ = ["Eigenpairs", "Eigensolver", "largest_eigenpairs"]

Eigensolver = Literal["auto", "dense", "sparse"]


@dataclass(frozen=True, eq=False)
class Eigenpairs:
    """The largest eigenpairs of a symmetric operator.

    Attributes
    ----------
    mu : ndarray, shape (k,)
        Eigenvalues, descending (1 / omega^2 [s^2] for a compliance).
    vectors : ndarray, shape (n, k)
        Orthonormal eigenvectors.
    applications : int
        Columns the operator was applied to (the cost, in products).
    solver : str
        What solved it, for the result's details.
    dense : bool
        True if the dense solver was used.
    """

    mu: np.ndarray
    vectors: np.ndarray
    applications: int
    solver: str
    dense: bool


def largest_eigenpairs(
    apply: Callable[[np.ndarray], np.ndarray],
    n: int,
    k: int,
    *,
    method: str,
    dense_limit: int,
    eigensolver: Eigensolver = "auto",
    project: Callable[[np.ndarray], np.ndarray] | None = None,
    ncv: int | None = None,
    vectors: bool = False,
    ritz: bool = True,
) -> Eigenpairs:
    """The ``k`` largest eigenpairs of the symmetric operator ``apply`` of size ``n``.

    Parameters
    ----------
    apply : callable
        ``apply(V)`` for a block V of shape (n, m) returns the operator times V.
    n, k : int
        Size of the operator; number of eigenpairs (k < n).
    method : str
        The method's name, for messages (``"rmb"``, ``"fem"``).
    dense_limit : int
        ``"auto"`` solves densely up to this size (each method's measured crossover).
    eigensolver : {"auto", "dense", "sparse"}
        Forced choice, or ``"auto"``; Lanczos needs k < n - 1, else dense is used.
    project : callable, optional
        Removes the part of a vector the operator annihilates (rigid-body modes): the
        Lanczos start vector is projected with it.
    ncv : int, optional
        Lanczos basis size (ARPACK's default if not given).
    vectors : bool
        ``apply`` also takes a single vector, shape (n,), and may then return a buffer it
        reuses (the driver consumes it at once): the fast path of a sweep.
    ritz : bool
        Lanczos: refine the eigenvalues by a Rayleigh-Ritz step on the converged vectors
        (k more products). Worth it where the recurrence loses digits (FEM at a stiffness
        contrast: 4e-11); RMB's operator keeps ARPACK's values at rounding level without it.

    Raises
    ------
    SolverError
        If Lanczos fails, or an eigenvalue is not finite or not positive (the model
        does not have ``k`` positive-compliance modes: it is unstable or singular).
    """
    dense = eigensolver == "dense" or k >= n - 1 or (eigensolver == "auto" and n <= dense_limit)
    if dense:
        c = apply(np.eye(n))
        c = 0.5 * (c + c.T)
        if not np.all(np.isfinite(c)):
            raise SolverError(f"{method}: the compliance is not finite (values out of range)")
        mu, z = sla.eigh(c, subset_by_index=[n - k, n - 1])
        mu, z = mu[::-1], z[:, ::-1]
        applications, solver = n, "dense eigh of the compliance operator"
    else:
        count = [0]

        def block(v: np.ndarray) -> np.ndarray:
            v2 = v.reshape(n, -1)
            count[0] += v2.shape[1]
            if vectors and v2.shape[1] == 1:
                return np.asarray(apply(v2[:, 0])).reshape(v.shape)
            return np.asarray(apply(v2)).reshape(v.shape)

        operator = LinearOperator((n, n), matvec=block, matmat=block, dtype=float)
        start = np.random.default_rng(0).standard_normal(n)
        if project is not None:
            start = project(start)
        try:
            mu, z = eigsh(operator, k=k, which="LA", v0=start, ncv=ncv, tol=0.0, maxiter=20 * n)
        except (ArpackNoConvergence, ArpackError) as err:
            raise SolverError(f"{method}: Lanczos did not converge ({err})") from None
        if ritz:  # one more product: eigenvalues to the rounding of that product
            z, _ = np.linalg.qr(z)
            h = z.T @ block(z)
            mu, rot = np.linalg.eigh(0.5 * (h + h.T))
            z = z @ rot
        order = np.argsort(mu)[::-1]
        mu, z = mu[order], z[:, order]
        applications = count[0]
        solver = f"Lanczos (ARPACK eigsh{'' if ncv is None else f', ncv={ncv}'}) on the compliance"
    if not np.all(np.isfinite(mu)):
        raise SolverError(f"{method}: non-finite compliance eigenvalue (values out of range)")
    if np.any(mu <= 0):
        raise SolverError(
            f"{method}: the compliance has fewer positive eigenvalues than modes asked "
            "(the supports and springs leave the model unstable)"
        )
    return Eigenpairs(mu, z, applications, solver, dense)
