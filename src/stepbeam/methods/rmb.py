"""The rigid multibody (RMB) method of Salinic & Nikolic (2013).

Each segment of the beam is cut into ``divisions`` parts; each part becomes three of
Routh's equimomental particles on massless rigid beams joined by spring-loaded prismatic
and revolute joints (see `stepbeam.methods._rmb_chain`). Two formulations of the same
discrete model give the same frequencies:

``"paper"``
    the dense eqs. (9)-(15) of the paper, literally (`._rmb_paper`): the reference for
    the paper's cantilever and the clamped-left beams it extends to;
``"fast"``
    compliance sweeps along the chain and a Lanczos eigensolver (`._rmb_fast`): no
    large matrix, no loss of digits with size, every support and attachment;
``"auto"``
    ``"paper"`` up to `PAPER_LIMIT` joint coordinates where it applies, else ``"fast"``.

References
----------
S. Salinic, A. Nikolic, On the free vibration of a multiple-stepped cantilever beam,
4th Serbian Congress on Theoretical and Applied Mechanics, Vrnjacka Banja, 2013, A-15.
E. J. Routh, Treatise on the Dynamics of a System of Rigid Bodies, 1905.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import numpy as np

from ..errors import BeamError
from ..model import Beam
from ..results import ModalResult, ModeShape, Normalization, SolverInfo
from ._common import check_choice, check_count, rigid_modes
from ._rmb_chain import Chain, Disposition, RmbModeShape, build_chain
from ._rmb_fast import solve_fast
from ._rmb_paper import paper_applicable, solve_paper

__all__ = ["PAPER_LIMIT", "Formulation", "solve"]

Formulation = Literal["paper", "fast", "auto"]

#: ``formulation="auto"`` uses the paper's dense formulation up to this many joint
#: coordinates (6 n p for the paper's disposition); above it the fast one is faster.
#: Measured on the paper's beam (3 modes, medians of 7): 1.5 vs 1.6 ms at 72
#: coordinates, 2.0 vs 1.9 ms at 96, 3.0 vs 2.3 ms at 120, 133 vs 9 ms at 240.
PAPER_LIMIT = 96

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
) -> ModalResult:
    """Natural frequencies and mode shapes by the rigid multibody method.

    Parameters
    ----------
    beam : Beam
        Any supports, point masses and springs.
    n_modes : int
        Number of modes (rigid-body modes first).
    divisions : int
        Equal divisions p of every segment (after splitting segments at attachments);
        the model has 3 p particles and 6 p joint coordinates per segment.
    disposition : {"paper", "simpson"}
        Particles of a division: the paper's 5m/9, m/3, m/9 at l/4, 3l/4, l, or the
        earlier m/6, 2m/3, m/6 at 0, l/2, l of its ref. [6].
    formulation : {"auto", "paper", "fast"}
        Dense eqs. (9)-(15), or the structured solver; see the module docstring.
    normalization : {"max", "mass"}
        Unit maximum deflection, or unit modal mass.

    Returns
    -------
    ModalResult
        Shapes are `RmbModeShape`: ``shape.points`` are the particle displacements.

    Examples
    --------
    >>> from stepbeam import paper_beam
    >>> result = solve(paper_beam(), 3, divisions=2, formulation="paper")
    >>> result.lam.round(5).tolist()
    [2.50994, 4.44279, 5.81369]
    """
    n_modes = check_count("n_modes", n_modes)
    divisions = check_count("divisions", divisions)
    check_choice("disposition", disposition, ("paper", "simpson"))
    check_choice("formulation", formulation, ("paper", "fast", "auto"))
    check_choice("normalization", normalization, ("max", "mass"))

    chain = build_chain(beam, divisions, disposition)
    n_coords = 2 * chain.n_joints
    if formulation == "auto":
        small = n_coords <= PAPER_LIMIT
        formulation = "paper" if small and paper_applicable(chain) is None else "fast"
    rigid_shapes: list[ModeShape] = list(rigid_modes(beam, normalization))
    n_rigid = len(rigid_shapes)
    n_elastic = max(n_modes - n_rigid, 0)
    details: dict[str, object] = {
        "formulation": formulation,
        "particles": int(np.count_nonzero(chain.mass[1:] > 0) + (chain.mass[0] > 0)),
        "joint_coordinates": n_coords,
        "rigid_body_modes": n_rigid,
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
        sol = solve_paper(chain, n_elastic)
        omega2, q_t, q_r = sol.omega2, list(sol.q_t), list(sol.q_r)
        w0 = theta0 = np.zeros(len(omega2))
        details.update(
            mass_rank=sol.mass_rank,
            particles_moving=sol.n_particles,
            m11_condition=sol.m11_condition,
            max_relative_imaginary=sol.max_imaginary,
            eigensolver="numpy eig of B~ (eq. 15)",
        )
    else:
        fast = solve_fast(chain, n_elastic, beam.rigid_body_modes())
        omega2, q_t, q_r, w0, theta0 = fast.omega2, fast.q_t, fast.q_r, fast.w0, fast.theta0
        iterations = fast.iterations
        details["eigensolver"] = fast.solver
        for k, err in enumerate(fast.rounding):
            if err > _WARN_ROUNDING:
                warnings.append(
                    f"rmb: mode {n_rigid + k + 1}: omega^2 is {omega2[k] / omega2[0]:.3g} times "
                    f"that of the first elastic mode, so rounding limits it to about {err:.1e} "
                    "relative"
                )
    shapes = rigid_shapes[:n_modes] + [
        RmbModeShape(
            number=n_rigid + k + 1,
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


def model(beam: Beam, divisions: int = 3, disposition: Disposition = "paper") -> Chain:
    """The RMB chain of ``beam`` (nodes, joints, springs), for inspection."""
    if not isinstance(beam, Beam):
        raise BeamError(f"beam must be a Beam, got {type(beam).__name__}")
    return build_chain(beam, check_count("divisions", divisions), disposition)
