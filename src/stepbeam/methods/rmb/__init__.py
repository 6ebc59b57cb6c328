"""The rigid multibody (RMB) method of Salinic & Nikolic (2013), ``method="rmb"``.

Files
-----
``method.py``
    `solve`: the front of the method (options, soft restraints, rigid modes, checks);
    `discrete_chain`: the chain it solves.
``chain.py``
    `ParticleChain`: the discrete model, Routh's equimomental particles on massless rigid
    beams with spring-loaded prismatic and revolute joints (both dispositions).
``paper.py``
    The paper's eqs. (9)-(15), literally: the singular mass matrix, its partition and
    the reduced eigenproblem of B~, with a-priori rounding estimates.
``fast.py``
    The flexibility form of the same model: compliance sweeps along the chain and
    Lanczos, exact at any size; also the a-posteriori check of the literal formulation.
    Under axial force and foundation, the loaded compliance by conjugate gradients
    preconditioned by the exact unloaded one.
``loads.py``
    The axial force (rigid links and joint terms) and the foundation in the chain's
    coordinates.
``buckling.py``
    `buckle`: critical load factors, (K + K_f) q = lambda (-K_g) q, by Lanczos in the
    inner product of K + K_f.
``batch.py``
    Many designs of one topology at once (frequencies only: the fast formulation's
    stacked compliances), for `stepbeam.batch.evaluate_designs`.

See docs/rmb.md for the derivation and the measurements.
"""

from .buckling import buckle
from .chain import Disposition, ParticleChain
from .loads import Geometric
from .method import PAPER_LIMIT, THEORIES, Formulation, discrete_chain, particle_chain, solve

#: The loadings beyond free bending this method models (`stepbeam.model.LOADINGS`).
LOADINGS: frozenset[str] = frozenset({"axial_force", "foundation"})

__all__ = [
    "LOADINGS",
    "PAPER_LIMIT",
    "THEORIES",
    "Disposition",
    "Formulation",
    "Geometric",
    "ParticleChain",
    "buckle",
    "discrete_chain",
    "particle_chain",
    "solve",
]
