"""Finite elements: cubic Hermite Euler-Bernoulli elements, ``method="fem"``.

Files
-----
``method.py``
    `solve`: the front of the method (options, memory, error estimates, warnings);
    `discrete_model`: the assembled K and M it solves.
``mesh.py``
    The mesh (segments cut at attachments and into elements), element matrices, the
    assembled K and M as diagonals.
``flex.py``
    K^-1 applied by an exact static sweep (no factorization of K), supports and springs
    by a small bordered system.
``eigen.py``
    The lowest modes of G M: dense below a measured size, Lanczos above.
``shape.py``
    Mode shapes between the nodes (Hermite interpolation).
``loaded.py``
    Axial force and foundations: geometric and foundation element matrices, K^-1 of the
    loaded stiffness (banded factorization refined with the sweep).
``buckle.py``
    `buckle`: critical load factors, (K_e + K_f) phi = lambda (-K_g) phi.
``batch.py``
    Many designs of one topology at once (frequencies only: the stacked compliances),
    for `stepbeam.batch.evaluate_designs`.

See docs/fem.md for the element matrices, the solver and the measured errors.
"""

from .buckle import buckle
from .method import THEORIES, FEMModeShape, discrete_model, memory_estimate, solve

#: The loadings beyond free bending this method models (`stepbeam.model.LOADINGS`).
LOADINGS: frozenset[str] = frozenset({"axial_force", "foundation"})

__all__ = [
    "LOADINGS", "THEORIES", "FEMModeShape", "buckle", "discrete_model", "memory_estimate",
    "solve",
]
