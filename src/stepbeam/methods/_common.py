"""Pieces every method shares: rigid-body modes, soft restraints, option and memory checks."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, replace
from typing import Any, TypeVar

import numpy as np
import scipy.linalg

from ..errors import BeamError, SolverError
from ..model import Beam, Support
from ..model.beam import NODE_TOLERANCE
from ..results import ModeShape, Normalization, RigidModeShape

S = TypeVar("S", bound=str)

__all__ = [
    "SOFT",
    "NodeAttachments",
    "attachments_on_nodes",
    "node_of",
    "available_memory",
    "mass_orthonormal",
    "check_choice",
    "check_theory",
    "check_count",
    "has_soft_springs",
    "require_memory",
    "rigid_mass_matrix",
    "rigid_modes",
    "soft_restraints",
]

#: a spring softer than this times E I_min / L^3 (or E I_min / L) is "soft": it only
#: turns a rigid-body motion into a mode of tiny frequency, which no count can resolve;
#: that mode is the rigid motion (error ~ this, relative) and the spring is left out of
#: the rest of the analysis (which it changes by ~ this, relative)
SOFT = 1e-12



def rigid_mass_matrix(beam: Beam) -> np.ndarray:
    """Kinetic-energy matrix of w = a + b x in (a [m], b [rad]) [kg, kg*m, kg*m^2].

    Exact for the continuous beam (with the sections' rotary inertia rho I in Rayleigh
    and Timoshenko theory); Routh's equimomental particles and consistent
    finite-element masses reproduce it exactly (same mass, centre and second moment).
    """
    m = np.zeros((2, 2))
    for seg, x0 in zip(beam.segments, beam.boundaries[:-1], strict=True):
        x1 = x0 + seg.length
        mu = seg.mass_per_length
        m += mu * np.array(
            [[x1 - x0, (x1**2 - x0**2) / 2], [(x1**2 - x0**2) / 2, (x1**3 - x0**3) / 3]]
        )
        if getattr(beam, "theory", "euler-bernoulli") != "euler-bernoulli":
            m[1, 1] += seg.rotary_inertia_per_length * (x1 - x0)  # rho I: rotation b
    for pm in beam.masses:
        x = pm.position
        m += pm.mass * np.array([[1.0, x], [x, x * x]]) + pm.rotary_inertia * np.array(
            [[0.0, 0.0], [0.0, 1.0]]
        )
    return m


def rigid_modes(beam: Beam, normalization: Normalization) -> list[RigidModeShape]:
    """The beam's rigid-body modes, mass-orthogonal, translation first where there is one."""
    basis = beam.rigid_body_modes()
    if len(basis) == 0:
        return []
    mass = rigid_mass_matrix(beam)
    # Euclidean projector onto the span, in coordinates (a, b L) of equal weight; the unit
    # vectors projected on it, translation first, then made mass-orthonormal
    scale = np.array([1.0, beam.length])
    q, _ = np.linalg.qr((basis * scale).T)
    candidates = (q @ q.T) / scale[:, None]
    vectors = list(mass_orthonormal(candidates, mass, keep=len(basis)).T)
    frozen = tuple(tuple(float(x) for x in row) for row in mass)
    shapes = [
        RigidModeShape(
            number=k + 1,
            omega=0.0,
            a=float(v[0]),
            b=float(v[1]),
            length=beam.length,
            mass_matrix=frozen,  # type: ignore[arg-type]
        ).normalized(normalization)
        for k, v in enumerate(vectors)
    ]
    return shapes


def mass_orthonormal(
    vectors: np.ndarray, mass: Any = None, *, keep: int | None = None
) -> np.ndarray:
    """The columns of ``vectors`` made orthonormal in the inner product of ``mass``.

    The one Gram-Schmidt of the methods, for their rigid-body modes (modified, with a
    second pass: the columns come out orthonormal to rounding). A column that depends on
    the ones before it (norm below 1e-9 of its own) is dropped; at most ``keep`` are kept.

    Parameters
    ----------
    vectors : ndarray, shape (n, r)
        Columns to orthonormalize, in order of priority.
    mass : matrix or operator, shape (n, n), optional
        Symmetric positive (semi-)definite; anything with ``mass @ v``. None: the
        Euclidean inner product (vectors already weighted by the square root of the mass).

    Returns
    -------
    ndarray, shape (n, r_kept)
        Q with Q^T M Q = I.
    """
    if mass is None:

        class _Identity:
            def __matmul__(self, v: np.ndarray) -> np.ndarray:
                return v

        mass = _Identity()
    out: list[np.ndarray] = []
    for column in np.asarray(vectors, dtype=float).T:
        v = column.copy()
        size = math.sqrt(max(float(v @ (mass @ v)), 0.0))
        for _ in range(2):
            for u in out:
                v = v - float(u @ (mass @ v)) * u
        norm = math.sqrt(max(float(v @ (mass @ v)), 0.0))
        if norm > 1e-9 * size and norm > 0.0:
            out.append(v / norm)
        if keep is not None and len(out) == keep:
            break
    return np.array(out).T if out else np.zeros((np.shape(vectors)[0], 0))


@dataclass(frozen=True, eq=False)
class NodeAttachments:
    """The point masses and ground springs of a beam, summed on the nodes of a model.

    Attributes
    ----------
    mass, inertia : ndarray, shape (n_nodes,)
        Point mass [kg] and rotary inertia [kg*m^2] on each node.
    k_t, k_r : ndarray, shape (n_nodes,)
        Finite translational [N/m] and rotational [N*m/rad] springs to ground (supports
        included) on each node, summed.
    held_t, held_r : ndarray of bool, shape (n_nodes,)
        Deflection or slope held rigidly (an infinite spring) at the node.
    """

    mass: np.ndarray
    inertia: np.ndarray
    k_t: np.ndarray
    k_r: np.ndarray
    held_t: np.ndarray
    held_r: np.ndarray


def split_at_attachments(beam: Beam) -> Beam:
    """`Beam.split_at_attachments`, or ``beam`` itself without attachments.

    A beam with no point mass and no spring has nothing to split: no new beam to build
    and check.
    """
    return beam.split_at_attachments() if beam.masses or beam.springs else beam


def node_of(x: np.ndarray, position: float, length: float, what: str) -> int:
    """Index of the node of ``x`` (ascending [m]) at ``position``.

    Within the model's one tolerance, `NODE_TOLERANCE` times the beam's ``length``.
    """
    last = len(x) - 1
    if position == x[0] or position == x[last]:  # an end (every support)
        return 0 if position == x[0] else last
    k = min(max(int(np.searchsorted(x, position)), 1), last) if last else 0
    if k and abs(x[k - 1] - position) <= abs(x[k] - position):
        k -= 1
    if abs(x[k] - position) > NODE_TOLERANCE * length:
        raise SolverError(f"{what}: position {position!r} m is not on a node of the model")
    return k


def attachments_on_nodes(beam: Beam, x: np.ndarray) -> NodeAttachments:
    """Every point mass and ground spring of ``beam`` on its node of ``x``.

    Every method puts a node at each attachment (`Beam.split_at_attachments`); this is
    the one place that finds those nodes and sums what sits on each of them.
    """
    n = len(x)
    out = NodeAttachments(
        mass=np.zeros(n), inertia=np.zeros(n), k_t=np.zeros(n), k_r=np.zeros(n),
        held_t=np.zeros(n, bool), held_r=np.zeros(n, bool),
    )
    length = beam.length
    for number, pm in enumerate(beam.masses, start=1):
        k = node_of(x, pm.position, length, f"mass {number}")
        out.mass[k] += pm.mass
        out.inertia[k] += pm.rotary_inertia
    for position, k_t, k_r in beam.ground_springs():
        k = node_of(x, position, length, "spring")
        for value, store, held in ((k_t, out.k_t, out.held_t), (k_r, out.k_r, out.held_r)):
            if math.isinf(value):
                held[k] = True
            else:
                store[k] += value
    return out


def check_count(name: str, value: Any, *, minimum: int = 1) -> int:
    """An integer option >= ``minimum``, or a `BeamError` naming it."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise BeamError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def check_theory(beam: Beam, method: str, supported: frozenset[str] | set[str]) -> None:
    """Refuse, in one line, a beam whose theory ``method`` does not model.

    Parameters
    ----------
    beam : Beam
        The beam; its ``theory`` is checked.
    method : str
        The method's name, for the message.
    supported : set of str
        The theories the method models (its ``THEORIES``).

    Raises
    ------
    BeamError
        ``method 'rmb' does not model theory 'timoshenko' yet; use method='exact' or
        method='fem'`` (the methods that do, from `stepbeam.methods.METHOD_THEORIES`).
    """
    theory = beam.theory
    if theory not in supported:
        from . import METHOD_THEORIES  # the registry, complete once the methods are loaded

        others = [m for m, theories in METHOD_THEORIES.items() if theory in theories]
        raise BeamError(
            f"method {method!r} does not model theory {theory!r} yet; use "
            + " or ".join(f"method={m!r}" for m in others)
        )


def check_choice(name: str, value: object, choices: tuple[S, ...]) -> S:
    """``value`` as one of ``choices``, typed as they are, or a `BeamError` naming them.

    ``choices`` is typically ``typing.get_args`` of the option's ``Literal`` type.
    """
    for choice in choices:
        if isinstance(value, str) and value == choice:
            return choice
    raise BeamError(f"{name} must be one of {', '.join(map(repr, choices))}, got {value!r}")


def _soft_limits(beam: Beam) -> tuple[float, float]:
    """`SOFT` times E I_min / L^3 [N/m] and E I_min / L [N m/rad]."""
    ei = min(s.bending_stiffness for s in beam.segments)
    length = beam.length
    return SOFT * ei / length**3, SOFT * ei / length


def has_soft_springs(beam: Beam) -> bool:
    """Whether a spring of ``beam`` (supports included) is `SOFT` (`soft_restraints`)."""
    springs = beam.ground_springs()
    if not any(0.0 < k < math.inf for _, kt, kr in springs for k in (kt, kr)):
        return False  # nothing that could be soft
    limit_t, limit_r = _soft_limits(beam)
    return any(0.0 < kt < limit_t or 0.0 < kr < limit_r for _, kt, kr in springs)


def soft_restraints(beam: Beam, normalization: Normalization) -> tuple[Beam, list[ModeShape]]:
    """The beam without its `SOFT` springs, and the modes those springs alone restrain.

    The soft modes are the rigid motions of the stiffened beam that the soft springs
    restrain, with omega^2 from the springs' stiffness and the rigid-body mass in that
    subspace (first-order perturbation: exact to ~`SOFT` relative).
    """
    if not has_soft_springs(beam):
        return beam, []
    length = beam.length
    limit_t, limit_r = _soft_limits(beam)

    def soft(k: float, limit: float) -> bool:
        return 0.0 < k < limit

    def keep(k: float, limit: float) -> float:
        return 0.0 if soft(k, limit) else k

    stiff = replace(
        beam,
        left=Support(keep(beam.left.translational, limit_t), keep(beam.left.rotational, limit_r)),
        right=Support(
            keep(beam.right.translational, limit_t), keep(beam.right.rotational, limit_r)
        ),
        springs=tuple(
            replace(s, translational=keep(s.translational, limit_t),
                    rotational=keep(s.rotational, limit_r))
            for s in beam.springs
        ),
    )
    basis = stiff.rigid_body_modes()  # rows (a, b) of w = a + b x
    n_soft = len(basis) - len(beam.rigid_body_modes())
    if n_soft <= 0:
        return stiff, []
    k = np.zeros((2, 2))
    for x, kt, kr in beam.ground_springs():
        if soft(kt, limit_t):
            k += kt * np.array([[1.0, x], [x, x * x]])
        if soft(kr, limit_r):
            k += kr * np.array([[0.0, 0.0], [0.0, 1.0]])
    mass = rigid_mass_matrix(beam)
    values, vectors = scipy.linalg.eigh(basis @ k @ basis.T, basis @ mass @ basis.T)
    frozen = tuple(tuple(float(v) for v in row) for row in mass)
    n_rigid = len(basis) - n_soft
    out: list[ModeShape] = []
    for j in range(n_rigid, len(basis)):
        a, b = vectors[:, j] @ basis
        shape = RigidModeShape(
            number=n_rigid + len(out) + 1,
            omega=math.sqrt(max(float(values[j]), 0.0)),
            rigid=False,
            a=float(a),
            b=float(b),
            length=length,
            mass_matrix=frozen,  # type: ignore[arg-type]
        )
        out.append(shape.normalized(normalization))
    return stiff, out


def available_memory() -> int | None:
    """Memory the system can give this process now [bytes], if known.

    The system's ``MemAvailable``, or less where this process's address space is limited
    (``ulimit -v``, ``RLIMIT_AS``): the limit less what the process already maps.
    """
    system = _system_memory()
    limited = _address_space_left()
    if system is None or limited is None:
        return system if limited is None else limited
    return min(system, limited)


def _system_memory() -> int | None:
    try:
        with open("/proc/meminfo", encoding="ascii") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES")) * int(os.sysconf("SC_PAGE_SIZE"))
    except (AttributeError, OSError, ValueError):
        return None


def _address_space_left() -> int | None:
    """``RLIMIT_AS`` less this process's mapped size [bytes]; None without a limit."""
    try:
        import resource

        soft, _ = resource.getrlimit(resource.RLIMIT_AS)
        if soft == resource.RLIM_INFINITY or soft < 0:
            return None
        with open("/proc/self/statm", encoding="ascii") as f:
            mapped = int(f.read().split()[0]) * int(os.sysconf("SC_PAGE_SIZE"))
    except (ImportError, OSError, ValueError, IndexError):
        return None
    return max(0, int(soft) - mapped)


#: a computation below this peak memory [bytes] is never refused (nor the system asked)
ALWAYS_FITS = 64 * 2**20


def require_memory(estimate: float, what: str) -> None:
    """Refuse, before allocating, a computation whose peak memory will not fit.

    Parameters
    ----------
    estimate : float
        Peak memory the computation needs [bytes], estimated from its sizes.
    what : str
        The computation in the user's words, e.g. ``"rmb formulation='paper' with
        6000 joint coordinates"``.

    Raises
    ------
    BeamError
        When ``estimate`` exceeds the memory available now; the message gives both.
    """
    if estimate < ALWAYS_FITS:
        return
    available = available_memory()
    if available is not None and estimate > available:
        raise BeamError(
            f"{what} needs about {_gib(estimate)} of memory; "
            f"{_gib(available)} is available to this process"
        )


def _gib(nbytes: float) -> str:
    return f"{nbytes / 2**30:.3g} GiB" if nbytes >= 2**30 else f"{nbytes / 2**20:.3g} MiB"
