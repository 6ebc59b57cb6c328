"""Finite elements: cubic Hermite Euler-Bernoulli elements, ``method="fem"``.

Each segment is cut into ``elements`` equal elements (a segment that carries a
point mass or a spring is cut there first, so every attachment sits on a node
and no element crosses a step). Element matrices, in (w1, theta1, w2, theta2)::

    K_e = E I / h^3 [[ 12,   6h,  -12,   6h ],     M_e = rho A h / 420 [[156,  22h,  54, -13h],
                     [ 6h,  4h^2, -6h,  2h^2],                          [22h, 4h^2, 13h, -3h^2],
                     [-12,  -6h,   12,  -6h ],                          [54,  13h, 156, -22h],
                     [ 6h,  2h^2, -6h,  4h^2]]                          [-13h, -3h^2, -22h, 4h^2]]

(consistent mass) or rho A h / 2 on each deflection and nothing on the slopes
(lumped mass). K and M are assembled sparse; a support or spring adds k_t and
k_r to the diagonal, or removes the unknown when it is rigid; a point mass adds
its mass and rotary inertia to its node.

The eigenproblem K x = omega^2 M x is solved in shift-invert form about 0,
G M x = x / omega^2, with G = K^-1 applied by a static sweep (exact for Hermite
elements and free of the N^4 growth of cond(K) that a factorization of K
suffers); rigid-body modes are deflated. Under axial force or on a foundation K gains
K_g + K_f and G is a banded factorization of K refined against the sweep
(``loaded.py``); a K that is not positive definite raises `UnstableError`. See
``docs/fem.md``.
"""

from __future__ import annotations

import math
from typing import get_args

import numpy as np

from ...errors import BeamError, SolverError
from ...model import THEORIES as MODEL_THEORIES
from ...model import Beam
from ...results import ModalResult, ModeShape, Normalization, SolverInfo
from .._common import check_choice, check_count, require_memory, rigid_modes, soft_restraints
from .eigen import DENSE_LIMIT, Eigensolver, solve_eigen
from .loaded import (
    LoadedFlexibility,
    load_stiffness,
    loaded_interpolation_error,
    stiffness_inverse,
)
from .mesh import (
    ELEMENT_MASS_CONSISTENT,
    MassKind,
    Mesh,
    Model,
    assemble,
    build_mesh,
    lumped_element_mass,
)
from .shape import FEMModeShape

__all__ = ["THEORIES", "FEMModeShape", "discrete_model", "memory_estimate", "solve"]

#: The beam theories the method models.
THEORIES = frozenset(MODEL_THEORIES)  # every theory of the model

EPS = float(np.finfo(float).eps)
#: Largest eigenvalue of (K, M) times rho A h^4 / (E I): the element bound for the
#: consistent mass (8400), the alternating mode of a uniform mesh for the lumped mass (48).
_ELEMENT_MAX = {"consistent": 8400.0, "lumped": 48.0}
#: Measured rounding: the relative error of omega_i^2 stays below
#: eps * (ROUNDING * elements * sqrt(r) + r), r = omega_i^2 / omega_1^2 (docs/fem.md).
ROUNDING = 1.0
#: Peak memory per free unknown [bytes] besides the Lanczos basis and the mode shapes,
#: calibrated on the measured 428 B per unknown in all for 3 modes at 8e6 unknowns (the
#: paper's beam, elements=1000000, ru_maxrss): 220 + 8 * 20 Lanczos vectors + 16 * 3 modes.
BYTES_PER_UNKNOWN = 220.0
#: Order of convergence of omega^2 in the element length h, per theory and mass
#: (measured, docs/fem.md): the interdependent Timoshenko element has a constant shear
#: strain in each element, so the shear energy converges like h^2.
ORDER = {
    ("euler-bernoulli", "consistent"): 4, ("rayleigh", "consistent"): 4,
    ("timoshenko", "consistent"): 2, ("euler-bernoulli", "lumped"): 2,
    ("rayleigh", "lumped"): 2, ("timoshenko", "lumped"): 2,
}
#: Largest relative uncertainty of omega^2 from the support system that is returned
#: (with a warning); beyond it the solve is refused.
SUPPORT_LIMIT = 1e-2


def solve(
    beam: Beam,
    n_modes: int,
    *,
    normalization: Normalization = "max",
    elements: int = 10,
    mass: MassKind = "consistent",
    eigensolver: Eigensolver = "auto",
) -> ModalResult:
    """Natural frequencies and mode shapes by cubic Hermite finite elements.

    Parameters
    ----------
    beam : Beam
        The beam; any supports, point masses and springs.
    n_modes : int
        Number of modes, rigid-body modes (omega = 0) first.
    normalization : {"max", "mass"}
        Scaling of the shapes: unit largest deflection, or unit modal mass.
    elements : int
        Elements per segment (default 10); a segment cut by attachments shares
        them among its pieces in proportion to their length.
    mass : {"consistent", "lumped"}
        Consistent mass (eigenvalue error ~ h^4, from above) or lumped mass
        (rho A h / 2 on the deflections, no rotary inertia; error ~ h^2, from below).
    eigensolver : {"auto", "dense", "sparse"}
        Dense ``eigh`` or Lanczos ``eigsh``; ``"auto"`` takes dense up to 200
        mass-carrying unknowns (`.eigen.DENSE_LIMIT`, the measured crossover).

    Returns
    -------
    ModalResult
        ``info.degrees_of_freedom`` is the number of free nodal unknowns;
        ``info.details`` holds the mesh size, the eigensolver, the condition
        estimate of the pencil (K, M) and per-mode estimates of the
        discretization and rounding errors of omega^2.

    Raises
    ------
    BeamError
        For an invalid option, or more modes than the mesh has.
    SolverError
        If the eigensolver fails.

    Notes
    -----
    A warning (``info.warnings``, issued as `AccuracyWarning`) says when the
    estimated rounding error of a mode exceeds its estimated discretization
    error: more elements then cost time and no longer gain accuracy.

    Examples
    --------
    >>> from stepbeam import modal_analysis, paper_beam
    >>> result = modal_analysis(paper_beam(), "fem", n_modes=3, elements=10)
    >>> [round(float(v), 5) for v in result.lam]
    [2.5101, 4.44542, 5.81961]
    """
    elements = check_count("elements", elements)
    mass = check_choice("mass", mass, get_args(MassKind))
    eigensolver = check_choice("eigensolver", eigensolver, get_args(Eigensolver))
    normalization = check_choice("normalization", normalization, get_args(Normalization))
    n_modes = check_count("n_modes", n_modes)
    require_memory(
        memory_estimate(beam, elements, n_modes, eigensolver),
        f"fem with elements={elements} ({_element_count(beam, elements)} elements)",
    )
    original = beam
    model = discrete_model(beam, elements, mass)
    mesh = model.mesh
    beam, soft = soft_restraints(beam, normalization)
    try:
        flex = stiffness_inverse(beam, model, load_stiffness(beam, model))
    except np.linalg.LinAlgError as err:  # pragma: no cover - _check_range comes first
        raise SolverError(f"fem: the support system could not be solved ({err})") from None
    # the rigid-body modes of the beam, then the modes only its soft springs restrain
    # (the rigid motions of the stiffened beam, `soft_restraints`), then the elastic ones
    low: list[ModeShape] = [*rigid_modes(original, normalization), *soft]
    n_rigid = len(low)
    if n_rigid != flex.rigid.shape[1]:  # pragma: no cover - both come from the beam
        raise AssertionError("rigid-body mode count differs")
    n_massive = model.size if mass == "consistent" else int(np.count_nonzero(model.mass.diagonal()))
    available = n_massive - n_rigid
    wanted = max(n_modes - n_rigid, 0)
    if wanted > available:
        raise BeamError(
            f"n_modes must be <= {available + n_rigid} for elements={elements} with {mass} mass "
            f"(the mesh has {available} elastic modes), got {n_modes}; raise elements"
        )

    shapes: list[ModeShape] = low[:n_modes]
    details: dict[str, object] = {
        "elements": mesh.n_elements,
        "elements_per_segment": elements,
        "mass": mass,
        "theory": beam.theory,
        "order": ORDER[(beam.theory, mass)],
        "rigid_body_modes": n_rigid - len(soft),
        "soft_restraint_modes": len(soft),
    }
    warnings: list[str] = []
    applications = None
    if wanted:
        eig = solve_eigen(flex, wanted, eigensolver)
        applications = eig.applications
        bending = (  # under loads, from the loaded equation (right near buckling too)
            loaded_interpolation_error(beam, model, eig.vectors, eig.omega2)
            if beam.loadings else None
        )
        disc = _discretization_error(model, eig.vectors, eig.omega2, bending)
        condition = _pencil_max(model) / float(eig.omega2[0])
        ratio = eig.omega2 / eig.omega2[0]
        rounding = EPS * (ROUNDING * mesh.n_elements * np.sqrt(ratio) + ratio)
        supports = flex.support_rounding(eig.vectors, eig.omega2)
        details.update(
            eigensolver=eig.solver,
            operator_applications=applications,
            condition_estimate=condition,
            discretization_error=disc,
            rounding_error=rounding + supports,
            support_rounding_error=supports,
            support_singular_value=flex.smallest_singular_value,
        )
        if isinstance(flex, LoadedFlexibility):
            details.update(
                loaded_stiffness="banded Cholesky of K_e + K_g + K_f, refined with the sweep",
                refinement_steps=int(flex.refinement["steps"]),
                refinement_correction=float(flex.refinement["correction"]),
            )
        if np.any(supports > SUPPORT_LIMIT):
            i = int(np.argmax(supports))
            raise SolverError(
                "fem: the supports and springs nearly allow a rigid-body motion (support "
                f"system singular value {flex.smallest_singular_value:.1e}): omega^2 of mode "
                f"{n_rigid + i + 1} would be uncertain to ~{supports[i]:.0e} relative"
            )
        loose = np.flatnonzero((supports > disc) & (supports > rounding))
        if len(loose):
            i = int(loose[0])
            warnings.append(
                "fem: the supports and springs nearly allow a rigid-body motion (support "
                f"system singular value {flex.smallest_singular_value:.1e}): omega^2 of mode "
                f"{n_rigid + i + 1} is uncertain to ~{supports[i]:.0e} relative, more than "
                f"its discretization error (~{disc[i]:.0e})"
            )
        # a mode the mesh holds exactly (a rigid motion on a Winkler foundation: disc ~ 0)
        # gains nothing from any mesh, so it does not ask for another
        worse = np.flatnonzero((rounding > disc) & (disc > EPS))
        if len(worse):
            i = int(worse[0])
            best = _balance(elements, float(disc[i]), float(rounding[i]),
                            ORDER[(beam.theory, mass)])
            warnings.append(
                f"fem: with elements={elements} the estimated rounding error of mode "
                f"{n_rigid + i + 1} (omega^2 to ~{rounding[i]:.0e}) exceeds its discretization "
                f"error (~{disc[i]:.0e}); about elements={best} is as accurate and faster"
            )
        w_nodes, theta_nodes = model.full_vector(eig.vectors)
        modal_mass = np.einsum("ik,ik->k", eig.vectors, model.mass @ eig.vectors)
        nodes, stiffness = _frozen(mesh.nodes), _frozen(mesh.stiffness)
        shear_parameter = (
            _frozen(mesh.shear_parameter) if mesh.shear_stiffness is not None else None
        )
        for k in range(wanted):
            shape = FEMModeShape(
                number=n_rigid + k + 1,
                omega=math.sqrt(float(eig.omega2[k])),
                nodes=nodes,
                nodal_deflection=_frozen(w_nodes[:, k]),
                nodal_slope=_frozen(theta_nodes[:, k]),
                bending_stiffness=stiffness,
                raw_modal_mass=float(modal_mass[k]),
                shear_parameter=shear_parameter,
            )
            shapes.append(shape.normalized(normalization))
    else:
        details.update(eigensolver="none (rigid-body modes only)")
    info = SolverInfo(
        method="fem",
        options={
            "normalization": normalization,
            "elements": elements,
            "mass": mass,
            "eigensolver": eigensolver,
        },
        degrees_of_freedom=model.size,
        iterations=applications,
        warnings=tuple(warnings),
        details=details,
    )
    return ModalResult(
        beam=original,
        method="fem",
        shapes=tuple(shapes),
        info=info,
    )


def discrete_model(beam: Beam, elements: int = 10, mass: MassKind = "consistent") -> Model:
    """The assembled model `solve` builds for ``beam``: K (``.stiffness``) and M (``.mass``).

    The mesh of `build_mesh` (``elements`` per segment, a node at every attachment), the
    springs softer than ``_common.SOFT`` left out of K as `solve` leaves them (their modes
    are the rigid motions they restrain), then `assemble`; the stiffness of axial forces
    and foundations is `loaded.load_stiffness` of the same model. For the same options
    and the same geometry (segment lengths, attachment positions) two beams give
    matrices on the same unknowns, so that their difference is a derivative of K and M.

    Raises
    ------
    BeamError
        If the mesh's sizes do not fit in double precision.
    """
    mesh = build_mesh(beam, elements)  # soft springs stay attachments: the same mesh
    _check_range(mesh)
    stiff, _ = soft_restraints(beam, "max")
    return assemble(stiff, mesh, mass)


def _element_count(beam: Beam, elements: int) -> int:
    """Number of elements `build_mesh` makes, without making them."""
    split = beam.split_at_attachments()
    owner = beam.segment_index((split.boundaries[:-1] + split.boundaries[1:]) / 2.0)
    return sum(
        max(1, round(elements * piece.length / beam.segments[int(i)].length))
        for piece, i in zip(split.segments, owner, strict=True)
    )


def memory_estimate(beam: Beam, elements: int, n_modes: int, eigensolver: str = "auto") -> float:
    """Peak memory of `solve` [bytes], from the sizes alone (nothing is allocated).

    ``BYTES_PER_UNKNOWN`` per unknown for the mesh, the matrices and the sweeps, 8 bytes
    per unknown for each Lanczos vector (``max(2 k + 1, 20)`` of them) and 16 for each
    mode (eigenvector, nodal deflection and slope); the dense eigensolver adds
    three n-by-n matrices of the mass-carrying unknowns.
    """
    n = 2.0 * (_element_count(beam, elements) + 1)
    k = float(n_modes)
    total = n * (BYTES_PER_UNKNOWN + 8.0 * max(2.0 * k + 1.0, 20.0) + 16.0 * k)
    if eigensolver == "dense" or (eigensolver == "auto" and n <= DENSE_LIMIT + 2):
        total += 3.0 * 8.0 * n * n
    return total


def range_quantities(mesh: Mesh) -> dict[str, np.ndarray]:
    """The sizes of the mesh that must fit in double precision, by name, per element.

    The last axis is the elements' (a mesh of many designs, `.batch`, has a leading axis
    of designs); `outside_range` says which values do not fit.
    """
    h, ei, mu = mesh.length, mesh.stiffness, mesh.mass_per_length
    with np.errstate(all="ignore"):
        return {
            "element length h [m]": h,
            "bending stiffness E I [N*m^2]": ei,
            "mass per length rho A [kg/m]": mu,
            "element stiffness E I / h^3 [N/m]": ei / h**3,
            "element mass rho A h [kg]": mu * h,
            "flexibility h^3 / (E I) [m/N]": h**3 / ei,
            "element eigenvalue E I / (rho A h^4) [1/s^2]": ei / (mu * h**4),
            "beam flexibility L^3 / (E I) [m/N]": (
                np.sum(h, axis=-1, keepdims=True) ** 3 / np.min(ei, axis=-1, keepdims=True)
            ),
        }


def outside_range(values: np.ndarray) -> np.ndarray:
    """Not finite, not positive, or beyond 1e+-280: outside what the solver can take."""
    return np.asarray(~np.isfinite(values) | (values <= 0) | (values < 1e-280) | (values > 1e280))


def _check_range(mesh: Mesh) -> None:
    """Refuse a mesh whose sizes do not fit in double precision (before any solve)."""
    for name, values in range_quantities(mesh).items():
        bad = outside_range(values)
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            raise BeamError(
                f"fem: the {name} of element {i + 1} is {float(values[i]):.3g}, outside the "
                "range double precision can solve with; rescale the beam's sizes or units"
            )


def _frozen(values: np.ndarray) -> np.ndarray:
    array = np.array(values, dtype=float)
    array.flags.writeable = False
    return array


def _element_vectors(model: Model, vectors: np.ndarray) -> np.ndarray:
    """Element end values (w1, h theta1, w2, h theta2), shape (n_elements, 4, k)."""
    mesh = model.mesh
    w, theta = model.full_vector(vectors)
    h = mesh.length[:, None]
    return np.stack([w[:-1], h * theta[:-1], w[1:], h * theta[1:]], axis=1)


def _discretization_error(
    model: Model, vectors: np.ndarray, omega2: np.ndarray, bending: np.ndarray | None = None
) -> np.ndarray:
    """Estimated relative error of omega^2 per mode (magnitude).

    Consistent mass: the Ritz projection of a Hermite mesh is the interpolant
    (its nodal values are exact for a beam), whose energy error in an element is
    E I h^4 / 720 times the integral of (w'''')^2 = (beta^4 w)^2, with
    beta^4 = rho A omega^2 / (E I). Over the Rayleigh quotient that is
    (beta h)^4 / 720 weighted by the elements' shares of the kinetic energy
    (point masses count in the whole, not in the error).
    Lumped mass: add the first-order effect of the lumping itself,
    x^T (M_consistent - M_lumped) x / x^T M x, which carries the h^2 error (it
    vanishes to that order where w w' = 0 at the ends, as for a pinned-pinned
    beam, and the error is then h^4).
    ``bending``, if given, replaces the (beta h)^4 / 720 term (a loaded beam:
    `loaded.loaded_interpolation_error`).
    """
    mesh = model.mesh
    u = _element_vectors(model, vectors)
    h = mesh.length[:, None]
    modal = np.einsum("ik,ik->k", vectors, model.mass @ vectors)  # point masses included
    beta_h4 = (mesh.mass_per_length[:, None] / mesh.stiffness[:, None]) * omega2[None, :] * h**4
    if mesh.hermite:
        weight = (mesh.mass_per_length[:, None] * h)[:, None, :]  # rho A h of each element
        kinetic = np.einsum("eik,ij,ejk->ek", u, ELEMENT_MASS_CONSISTENT / 420.0, u * weight)
        consistent = None
    else:
        consistent = mesh.element_matrices()[1]
        kinetic = np.einsum("eik,eij,ejk->ek", u, consistent, u)
    estimate = np.sum(kinetic * beta_h4, axis=0) / modal / 720.0 if bending is None else bending
    if mesh.shear_stiffness is not None:
        # the element's shear force is constant where the true one varies with
        # Q' = -rho A omega^2 w: the energy of the difference, int (dQ)^2 / kGA =
        # (rho A omega^2 w)^2 h^3 / (12 kGA), over omega^2 times the modal mass
        w2 = (u[:, 0] ** 2 + u[:, 0] * u[:, 2] + u[:, 2] ** 2) / 3.0  # mean w^2 (linear w)
        shear = (mesh.mass_per_length**2 * mesh.length**3 / (12.0 * mesh.shear_stiffness))
        estimate = estimate + omega2 * np.sum(shear[:, None] * w2, axis=0) / modal
    if model.mass_kind == "lumped":
        if consistent is None:
            weight = (mesh.mass_per_length[:, None] * h)[:, None, :]
            lumped = np.zeros((4, 4))
            lumped[0, 0] = lumped[2, 2] = 0.5
            diff = ELEMENT_MASS_CONSISTENT / 420.0 - lumped
            change = np.einsum("eik,ij,ejk->k", u, diff, u * weight)
        else:
            diff_e = consistent - lumped_element_mass(mesh)
            change = np.einsum("eik,eij,ejk->k", u, diff_e, u)
        estimate = estimate + np.abs(change) / modal
    return np.asarray(estimate)


def _pencil_max(model: Model) -> float:
    """Upper estimate of the largest eigenvalue of (K, M) [1/s^2] (element bound)."""
    mesh: Mesh = model.mesh
    if not mesh.hermite:  # the largest element eigenvalue, once per distinct element
        k, m = mesh.element_matrices()
        if model.mass_kind == "lumped":
            m = lumped_element_mass(mesh)
        n_e = mesh.n_elements
        rows = np.concatenate([k.reshape(n_e, 16), m.reshape(n_e, 16)], axis=1)
        _, first = np.unique(rows, axis=0, return_index=True)
        top = 0.0
        for e in first:
            massive = np.flatnonzero(np.diag(m[e]) > 0)
            sub_k = k[e][np.ix_(massive, massive)]
            sub_m = m[e][np.ix_(massive, massive)]
            top = max(top, float(np.max(np.abs(np.linalg.eigvals(np.linalg.solve(sub_m, sub_k))))))
        return float(max(top, model.spring_ratio))
    element = mesh.stiffness / (mesh.mass_per_length * mesh.length**4)
    element = _ELEMENT_MAX[model.mass_kind] * element
    return float(max(np.max(element), model.spring_ratio))


def _balance(elements: int, disc: float, rounding: float, order: int) -> int:
    """Elements per segment where the two error estimates meet (disc ~ N^-p, rounding ~ N)."""
    if disc <= 0:
        return 1
    return max(1, int(round(elements * (disc / rounding) ** (1.0 / (order + 1)))))
