"""The rigid multibody (RMB) method of Salinic & Nikolic (2013).

Each segment of the beam is cut into ``divisions`` parts; each part becomes three of
Routh's equimomental particles on massless rigid beams joined by spring-loaded prismatic
and revolute joints (see `stepbeam.methods.rmb.chain`). Two formulations of the same
discrete model give the same frequencies:

``"paper"``
    the dense eqs. (9)-(15) of the paper, literally (`.paper`): the reference for
    the paper's cantilever and the clamped-left beams it extends to;
``"fast"``
    compliance sweeps along the chain and a Lanczos eigensolver (`.fast`): no
    large matrix, no loss of digits with size, every support and attachment;
``"auto"``
    ``"fast"``: it is as fast as the literal one at every size (measured, `PAPER_LIMIT`)
    and its rounding does not depend on the model.

The literal formulation is checked: before solving, its rounding is estimated from the
condition of M11 and the spread of the joint stiffnesses (`paper.stiffness_spread`);
after, every eigenpair is checked in the flexibility form of the same discrete model
(`fast.compliance_check`). An estimate above 1 % refuses (`SolverError`), above
1e-9 warns; so does the fast formulation's bound on the rounding of its support
system. Springs softer than `SOFT` E I / L^3 are left out, and their modes are the
rigid motions they restrain (`_common.soft_restraints`, the policy of every method).

References
----------
S. Salinic, A. Nikolic, On the free vibration of a multiple-stepped cantilever beam,
4th Serbian Congress on Theoretical and Applied Mechanics, Vrnjacka Banja, 2013, A-15.
E. J. Routh, Treatise on the Dynamics of a System of Rigid Bodies, 1905.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from typing import Literal, get_args

import numpy as np

from ...errors import BeamError, SolverError, UnstableError, check_instance
from ...model import THEORIES as MODEL_THEORIES
from ...model import Beam
from ...results import ModalResult, ModeShape, Normalization, SolverInfo
from .._common import (
    check_choice,
    check_count,
    check_theory,
    require_memory,
    rigid_modes,
    soft_restraints,
)
from .chain import Disposition, ParticleChain, RmbModeShape, build_chain
from .fast import DENSE_LIMIT, compliance_check, solve_fast
from .loads import AddedStiffness, Geometric, frequency_stiffness
from .paper import TRUST_LIMIT, solve_paper

__all__ = [
    "PAPER_LIMIT", "THEORIES", "Formulation", "discrete_chain", "particle_chain", "solve",
]

#: The beam theories the method models (Rayleigh and Timoshenko: formulation "fast" only).
THEORIES = frozenset(MODEL_THEORIES)  # every theory of the model

Formulation = Literal["paper", "fast", "auto"]
FORMULATIONS: tuple[str, ...] = get_args(Formulation)

#: The paper's dense formulation was once used by ``"auto"`` up to this many joint
#: coordinates, where it was within noise of the fast one (3 modes of the paper's beam,
#: medians of 7: 1.5 vs 1.6 ms at 72 coordinates, 2.0 vs 1.9 ms at 96, 3.0 vs 2.3 ms at
#: 120, 133 vs 9 ms at 240). With its accuracy checks it is slower at every size, so
#: ``"auto"`` is now always ``"fast"``; the constant is kept for reference.
PAPER_LIMIT = 96

#: Peak memory of the fast formulation per particle [bytes]: 8 * (_FAST_BASE + ncv + 2 k)
#: for k modes and ncv Lanczos vectors (measured, bench/bench_rmb.py: 3 modes 300, 10
#: modes 490 bytes per particle at p = 10^5 and 10^6 on the paper's beam).
_FAST_BASE = 24

#: Peak memory of the paper's formulation per squared joint coordinate [bytes]
#: (dense M, K, the partitions and the products of eqs. 12-14; measured: 72 at 960
#: coordinates on the paper's beam, from the growth of the peak resident memory).
_PAPER_BYTES = 80.0

#: Relative rounding error of omega^2 above which a warning is given.
_WARN_ROUNDING = 1e-9


def solve(
    beam: Beam,
    n_modes: int,
    *,
    divisions: int = 3,
    disposition: Disposition = "paper",
    formulation: Formulation = "auto",
    normalization: Normalization = "max",
    geometric: Geometric = "consistent",
) -> ModalResult:
    """Natural frequencies and mode shapes by the rigid multibody method.

    Parameters
    ----------
    beam : Beam
        Any supports, point masses and springs; any theory (Rayleigh and Timoshenko
        with the fast formulation only).
    n_modes : int
        Number of modes (rigid-body modes first).
    divisions : int
        Equal divisions p of every segment (after splitting segments at attachments);
        the model has 3 p particles and 6 p joint coordinates per segment.
    disposition : {"paper", "simpson"}
        Particles of a division: the paper's 5m/9, m/3, m/9 at l/4, 3l/4, l, or the
        earlier m/6, 2m/3, m/6 at 0, l/2, l of its ref. [6].
    formulation : {"auto", "paper", "fast"}
        "paper": the dense eqs. (9)-(15), checked for rounding (it warns or refuses
        where it loses digits; the paper's chain: Euler-Bernoulli, clamped at the left
        end, point masses without rotary inertia); "fast": compliance sweeps and
        Lanczos, exact at any size, every beam; "auto": "fast".
    normalization : {"max", "mass"}
        Unit maximum deflection, or unit modal mass.
    geometric : {"consistent", "link"}
        The stiffness of an axial force (`rmb.loads`): the rigid links' plus the joint
        terms that make it exact for the pieces' static shape (it keeps the method's
        order of convergence), or the rigid links' alone (order 2).

    Returns
    -------
    ModalResult
        Shapes are `RmbModeShape`: ``shape.points`` are the particle displacements.

    Raises
    ------
    UnstableError
        If the compression exceeds the model's first critical load (omega^2 < 0).

    Examples
    --------
    >>> from stepbeam import paper_beam
    >>> result = solve(paper_beam(), 3, divisions=2, formulation="paper")
    >>> result.lam.round(5).tolist()
    [2.50994, 4.44279, 5.81369]
    """
    check_theory(beam, "rmb", THEORIES)
    n_modes = check_count("n_modes", n_modes)
    divisions = check_count("divisions", divisions)
    check_choice("disposition", disposition, ("paper", "simpson"))
    check_choice("formulation", formulation, FORMULATIONS)
    check_choice("normalization", normalization, ("max", "mass"))
    check_choice("geometric", geometric, ("consistent", "link"))
    if formulation == "paper" and beam.theory != "euler-bernoulli":
        raise BeamError(
            "formulation 'paper' models Euler-Bernoulli beams only; use formulation='fast'"
        )

    if formulation == "auto":
        formulation = "fast"
    _require_memory(beam, n_modes, divisions, disposition, formulation)
    stiff, soft_shapes = soft_restraints(beam, normalization)
    chain = discrete_chain(beam, divisions, disposition)
    _check_finite(chain)
    n_coords = 2 * chain.n_joints
    rigid_shapes: list[ModeShape] = list(rigid_modes(beam, normalization))
    n_rigid = len(rigid_shapes)
    n_low = n_rigid + len(soft_shapes)  # rigid, then the modes of the soft springs
    n_elastic = max(n_modes - n_low, 0)
    details: dict[str, object] = {
        "formulation": formulation,
        "particles": int(np.count_nonzero(chain.mass[1:] > 0) + (chain.mass[0] > 0)),
        "joint_coordinates": n_coords,
        "rigid_body_modes": n_rigid,
        "soft_restraint_modes": len(soft_shapes),
    }
    warnings: list[str] = []
    iterations: int | None = None
    q_t: Sequence[np.ndarray]
    q_r: Sequence[np.ndarray]
    if n_elastic == 0:
        omega2 = np.zeros(0)
        q_t = q_r = []
        w0 = theta0 = np.zeros(0)
    elif formulation == "paper":
        paper_chain, paper_added = chain, None
        if chain.loads is not None:
            paper_chain, paper_added = loaded_chain(chain, geometric)
        try:
            with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
                sol = solve_paper(paper_chain, n_elastic, paper_added)
        except BeamError:
            raise
        except (ValueError, np.linalg.LinAlgError) as failure:  # non-finite intermediate values
            raise SolverError(
                f"rmb (paper): the dense reduction overflowed on this beam ({failure}); "
                "use formulation='fast' (or 'auto'), or express the beam in other units"
            ) from None
        omega2, q_t, q_r = sol.omega2, list(sol.q_t), list(sol.q_r)
        w0 = theta0 = np.zeros(len(omega2))
        a_posteriori = _paper_check(
            paper_chain, sol.omega2, sol.q_t, sol.q_r, sol.all_omega2, paper_added
        )
        details.update(
            mass_rank=sol.mass_rank,
            particles_moving=sol.n_particles,
            m11_condition=sol.m11_condition,
            max_relative_imaginary=sol.max_imaginary,
            rounding_a_priori=sol.a_priori,
            rounding_a_posteriori=[float(e) for e in a_posteriori],
            eigensolver="numpy eig of B~ (eq. 15)",
        )
        worst = int(np.argmax(a_posteriori))
        if not a_posteriori[worst] <= TRUST_LIMIT:
            raise SolverError(
                f"rmb (paper): mode {n_low + worst + 1} is off by about "
                f"{a_posteriori[worst]:.1e} relative in omega^2 (residual in the flexibility "
                f"form; a-priori estimate {sol.a_priori:.1e}): the dense reduction lost its "
                "digits on this model; use formulation='fast' (or 'auto')"
            )
        for k, err in enumerate(a_posteriori):
            if err > _WARN_ROUNDING:
                warnings.append(
                    f"rmb: mode {n_low + k + 1}: formulation 'paper' rounds omega^2 to about "
                    f"{err:.1e} relative (checked in the flexibility form; a-priori estimate "
                    f"{sol.a_priori:.1e}); formulation 'fast' does not"
                )
    else:
        solver_chain, added = chain, None
        if chain.loads is not None:
            solver_chain, added = loaded_chain(chain, geometric)
            if stiff.min_axial_force < 0.0:
                _check_stable(stiff, chain, geometric)
        fast = solve_fast(solver_chain, n_elastic, stiff.rigid_body_modes(), added)
        omega2, q_t, q_r, w0, theta0 = fast.omega2, fast.q_t, fast.q_r, fast.w0, fast.theta0
        iterations = fast.iterations
        details["eigensolver"] = fast.solver
        support = fast.support_rounding
        if len(support) and not support.max() <= TRUST_LIMIT:
            worst = int(np.argmax(support))
            raise SolverError(
                f"rmb: mode {n_low + worst + 1}: the supports and springs are solved with a "
                f"rounding of omega^2 of up to {support[worst]:.1e} relative (a first-order "
                "bound): the stiffness contrast between parts of the beam held by several "
                "supports is beyond the force method in double precision; the exact method "
                "solves such beams"
            )
        hopeless = np.flatnonzero(np.asarray(fast.rounding) > TRUST_LIMIT)
        if len(hopeless):  # (a frequency off by more than the limit is no result)
            k = int(hopeless[0])
            raise SolverError(
                f"rmb: mode {n_low + k + 1}: omega^2 is {omega2[k] / omega2[0]:.3g} times that "
                f"of the first elastic mode, so rounding limits it to about "
                f"{fast.rounding[k]:.1e} relative, beyond {TRUST_LIMIT:g}: no digit is left; "
                "the model's masses or stiffnesses span too many decades for double precision "
                "(the exact method solves such beams)"
            )
        for k, err in enumerate(fast.rounding):
            if err > _WARN_ROUNDING and fast.support_rounding[k] > 0.5 * err:
                warnings.append(
                    f"rmb: mode {n_low + k + 1}: the supports and springs are solved with "
                    f"a rounding of omega^2 of at most about {err:.1e} relative (a "
                    "first-order bound from the magnitudes of the support system)"
                )
            elif err > _WARN_ROUNDING:
                warnings.append(
                    f"rmb: mode {n_low + k + 1}: omega^2 is {omega2[k] / omega2[0]:.3g} times "
                    f"that of the first elastic mode, so rounding limits it to about {err:.1e} "
                    "relative"
                )
    shapes = (rigid_shapes + soft_shapes)[:n_modes] + [
        RmbModeShape(
            number=n_low + k + 1,
            omega=float(math.sqrt(omega2[k])),
            chain=chain,
            q_t=q_t[k],
            q_r=q_r[k],
            w0=float(w0[k]),
            theta0=float(theta0[k]),
        ).normalized(normalization)
        for k in range(len(omega2))
    ]
    free_rigid = 2 - sum(1 for a in chain.attachments if a.node == 0 and math.isinf(a.stiffness))
    info = SolverInfo(
        method="rmb",
        options={
            "divisions": divisions,
            "disposition": disposition,
            "formulation": formulation,
            "normalization": normalization,
            "geometric": geometric,
        },
        degrees_of_freedom=n_coords + free_rigid,
        iterations=iterations,
        warnings=tuple(warnings),
        details=details,
    )
    return ModalResult(
        beam=beam,
        method="rmb",
        shapes=tuple(shapes),
        info=info,
    )


def loaded_chain(
    chain: ParticleChain, geometric: Geometric
) -> tuple[ParticleChain, AddedStiffness]:
    """The chain for a modal analysis under its loads, and the stiffness left over.

    The joint springs gain the joint terms of the tension (`loads.frequency_stiffness`);
    the rest (rigid links, foundation) acts through functionals.
    """
    assert chain.loads is not None
    added, joints = frequency_stiffness(chain.loads, chain.half, geometric)
    if joints is None:
        return chain, added
    c_t, c_r = chain.c_t + joints[0], chain.c_r + joints[1]
    if not (np.all(c_t > 0) and np.all(c_r > 0)):
        raise UnstableError(
            "a joint spring loses its stiffness under the compression (the pieces are too "
            "long for the axial force): omega^2 < 0"
        )
    return dataclasses.replace(chain, c_t=c_t, c_r=c_r), added


def _check_stable(beam: Beam, chain: ParticleChain, geometric: Geometric) -> None:
    """`UnstableError` if the model's first critical load factor is at most 1."""
    from .buckling import critical_factors

    first = critical_factors(beam, chain, 1, geometric).factors[0]
    if first <= 1.0:
        raise UnstableError(
            f"the model buckles at load factor {first:.6g} <= 1 of its axial forces "
            "(omega^2 < 0 for mode 1)"
        )


def _particles(beam: Beam, divisions: int, disposition: Disposition) -> int:
    """Number of nodes of the chain, from the sizes alone (nothing allocated)."""
    n_seg = beam.split_at_attachments().n_segments
    return n_seg * (3 * divisions if disposition == "paper" else 2 * divisions) + 1


def _require_memory(
    beam: Beam, n_modes: int, divisions: int, disposition: Disposition, formulation: str
) -> None:
    """Refuse, before building anything, a model whose solve will not fit in memory."""
    n = _particles(beam, divisions, disposition)
    if formulation == "paper":
        estimate = _PAPER_BYTES * float(2 * n) ** 2
        what = f"rmb formulation='paper' with {2 * n} joint coordinates"
    else:
        ncv = max(2 * n_modes + 1, 10)
        estimate = 8.0 * (_FAST_BASE + ncv + 2 * n_modes) * n
        if n <= DENSE_LIMIT:
            estimate += 8.0 * 4 * n**2
        what = f"rmb with {n} particles and {n_modes} modes"
    require_memory(estimate, what)


def _check_finite(chain: ParticleChain) -> None:
    """A `SolverError` rather than LAPACK noise when the sizes overflow double precision."""
    arrays = (chain.x, chain.mass, chain.inertia, chain.c_t, chain.c_r, chain.half)
    with np.errstate(all="ignore"):
        finite = all(bool(np.all(np.isfinite(a))) for a in arrays)
        positive = bool(np.all(chain.c_t > 0) and np.all(chain.c_r > 0) and np.all(chain.half > 0))
    if not finite or not positive:
        raise SolverError(
            "rmb: the joint springs or particle masses of this beam overflow or underflow "
            "double precision; express it in other units"
        )


def _paper_check(
    chain: ParticleChain,
    omega2: np.ndarray,
    q_t: np.ndarray,
    q_r: np.ndarray,
    all_omega2: np.ndarray,
    added: AddedStiffness | None = None,
) -> np.ndarray:
    """Relative error of each omega^2 of the paper's formulation, measured a posteriori.

    The mode's particle displacements are checked in the flexibility form of the same
    discrete model (compliance by sweeps, accurate to the unit roundoff): the Rayleigh
    quotient rho is within residual^2 / gap of an eigenvalue, so the error of 1/omega^2 is
    |1/omega^2 - rho| + residual^2 / gap; two modes that are the same vector (overlap
    above 1/2) count as wrong.
    """
    w = np.stack([chain.node_motion(q_t[k], q_r[k])[0] for k in range(len(omega2))], 1)
    rho, residual, gram = compliance_check(chain, np.zeros((0, 2)), w, added)
    mu = 1.0 / omega2
    positive = all_omega2[all_omega2 > 0]
    others = 1.0 / positive
    eps = np.finfo(float).eps
    out = np.empty(len(mu))
    for k in range(len(mu)):
        distance = np.abs(others - mu[k])
        distance = distance[distance > 1e-12 * mu[k]]  # the mode itself
        gap = max(float(distance.min()) if len(distance) else mu[k], eps * mu[k])
        out[k] = (abs(mu[k] - rho[k]) + residual[k] ** 2 / gap) / max(rho[k], eps * mu[k])
    # Two trial vectors of distinct modes overlap by delta only if one is off by ~delta,
    # which its residual already shows (r^2 / gap); but two copies of the same mode
    # (overlap near 1) both have small residuals while a mode is missed: count them wrong.
    overlap = np.abs(gram - np.eye(len(mu)))
    if len(mu) > 1:
        out = np.where(overlap.max(axis=1) > 0.5, np.maximum(out, 1.0), out)
    return out


def discrete_chain(
    beam: Beam, divisions: int = 3, disposition: Disposition = "paper"
) -> ParticleChain:
    """The chain `solve` solves for ``beam``: its stiffness and mass, for the same options.

    `build_chain` of the beam without its springs softer than ``_common.SOFT`` (their
    modes are the rigid motions they restrain). In joint coordinates the stiffness is
    diagonal (``c_t``, ``c_r``) plus the ``attachments``, and the mass is J^T m J with
    m the particles' ``mass`` and ``inertia`` and a kinematic map J that depends on the
    geometry alone: two beams of the same geometry give chains on the same coordinates.
    """
    return build_chain(soft_restraints(beam, "max")[0], divisions, disposition)


def particle_chain(
    beam: Beam, divisions: int = 3, disposition: Disposition = "paper"
) -> ParticleChain:
    """The discrete RMB model of ``beam`` (particles, joints, springs), for inspection."""
    check_instance("beam", beam, Beam)
    return build_chain(beam, check_count("divisions", divisions), disposition)
