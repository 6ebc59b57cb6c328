"""The chain of members and the Wittrick-Williams sweep, for many trial frequencies at once.

The assembled dynamic stiffness K of a beam is block tridiagonal with 2 x 2 blocks (w,
theta at every node; rigidly held DOFs removed). Gaussian elimination from the left end
gives the block pivots ``D_i = S_i + K11^(i+1)``, where ``S_i`` is the dynamic stiffness
of everything left of node i (its attachments included) condensed on node i::

    S_{i+1} = N_{i+1} + K22 - K21 D_i^{-1} K12                      (stiffness form)
            = N_{i+1} + H (T21 U + T22 V) (T11 U + T12 V)^{-1}       (transfer form)

with ``N = diag(k_t - omega^2 m, k_r - omega^2 J)``, T the member's transfer matrix of
(w, theta, M, V), and (w, theta) = U q, (M, V) = V q the states at the member's left end
that everything left of it allows (U = I, V = G S_i if node i is free, G = [[0, 1],
[-1, 0]], H = G^-1; a held DOF swaps its displacement for its reaction). Both forms are
exact. The stiffness form subtracts numbers of size E I / l^3 to get S, which for
members much shorter than a wavelength (S of size E I / x^3 with x >> l) loses about
3 log10(x / l) digits; the transfer form does not, so members with nu <= `NU_TRANSFER`
use it.

The same elimination from the right end (the mirrored chain) gives ``S^R_i``; the
*twisted* factorisation at node k uses the left pivots of nodes < k, the right pivots of
nodes > k and ``gamma_k = S^L_k + S^R_k - N_k``. By Sylvester's law of inertia every k
gives the same number of negative eigenvalues, but a pivot that passes near zero (a
sub-structure frequency close to the trial frequency) spoils the rounding of everything
after it; each trial uses the k whose path avoids the worst pivots. Trials close to a
member's own clamped-clamped frequency (a pole of K) are counted on a chain with that
member cut in half (`halved`).

The Wittrick-Williams count of natural frequencies below omega is the members'
clamped-clamped counts J0 plus the negative eigenvalues of the pivots. Roots are refined
on the determinant of `.shoot` instead, which has no poles and no cancellation.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ...model import Beam
from .._common import attachments_on_nodes, split_at_attachments
from .._timoshenko import member_grid, member_values
from .member import (
    _HALF,
    _ONE,
    _PI,
    _TWO,
    _ZERO,
    L4_ROW,
    NU_TRANSFER,
    Member,
    member_rows,
    transfer_factors,
    transfer_rows,
)

__all__ = [
    "MemberChain",
    "SweepResult",
    "build_chain",
    "chain_arrays",
    "count_trials",
    "eliminate",
    "halved",
    "left_count",
    "nu_pole_distance",
    "pole_distance",
    "sweep",
]

#: a 2 x 2 matrix as its entries (00, 01, 10, 11), each an array over trials or a number
Entries = tuple[np.ndarray | float, np.ndarray | float, np.ndarray | float, np.ndarray | float]

_TINY = 1e-300
_EPS = float(np.finfo(float).eps)
#: trial frequencies are processed in chunks of about this many (node, trial) and
#: (member kind, trial) pairs (`_chunk`)
_CHUNK = 2_000_000
#: nodes whose step terms are gathered at once
_BLOCK = 2048


@dataclass(frozen=True)
class MemberChain:
    """Members between nodes 0..N, with what every node holds.

    Attributes
    ----------
    x : ndarray, shape (N + 1,)
        Node positions [m].
    members : Member
        Lengths, E I, rho A of the N members (member m joins nodes m and m + 1).
    free : ndarray of bool, shape (N + 1, 2)
        Whether w and theta of each node are unknowns (not rigidly held).
    k_t, k_r : ndarray, shape (N + 1,)
        Finite spring stiffness at each node [N/m], [N m/rad] (supports included).
    mass, inertia : ndarray, shape (N + 1,)
        Point mass [kg] and rotary inertia [kg m^2] at each node.
    kinds : ndarray of int, shape (N,)
        Index of each member's (l, E I, rho A) in ``kind_members`` (repeated members
        are evaluated once).
    theory : str
        The beam theory; for Rayleigh and Timoshenko the rotation unknown is the section
        rotation psi and the members carry kappa G A and rho I.
    """

    x: np.ndarray
    members: Member
    free: np.ndarray
    k_t: np.ndarray
    k_r: np.ndarray
    mass: np.ndarray
    inertia: np.ndarray
    kinds: np.ndarray = field(repr=False)
    kind_members: Member = field(repr=False)
    theory: str = "euler-bernoulli"

    @property
    def n_members(self) -> int:
        return self.members.n

    @cached_property
    def _columns(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The members' (l, E I, rho A), (3, N, 1), and the nodes' (k_t, k_r) and (mass,
        inertia), (N + 1, 2, 1), for operations over trials (`count_trials`)."""
        m = self.members
        members = np.stack([m.length, m.stiffness, m.mass])[:, :, None]
        springs = np.stack([self.k_t, self.k_r], axis=1)[:, :, None]
        inertia = np.stack([self.mass, self.inertia], axis=1)[:, :, None]
        return members, springs, inertia

    @cached_property
    def _kinds_in_order(self) -> bool:
        """Whether member m is kind m (members all distinct)."""
        n = len(self.kinds)
        return n == self.kind_members.n and self.kinds.tolist() == list(range(n))

    def by_member(self, values: np.ndarray, axis: int = 0) -> np.ndarray:
        """Per-kind ``values`` (kinds along ``axis``) as per-member values (kinds along
        that axis taken by ``kinds``; the array itself when member m is kind m)."""
        return values if self._kinds_in_order else values.take(self.kinds, axis=axis)

    @cached_property
    def attached(self) -> bool:
        """Whether a node has a spring, a mass or a rotary inertia (supports' springs
        included)."""
        return bool(
            np.count_nonzero(self.k_t) or np.count_nonzero(self.k_r)
            or np.count_nonzero(self.mass) or np.count_nonzero(self.inertia)
        )

    @cached_property
    def node_stiffness(self) -> np.ndarray:
        """Each node's E I [N m^2], the geometric mean of its two members' (`node_means`),
        (N + 1,)."""
        return node_means(self.members.stiffness)

    @property
    def degrees_of_freedom(self) -> int:
        """Unknowns of the assembled dynamic stiffness."""
        return int(self.free.sum())

    def mirrored(self) -> MemberChain:
        """The chain seen from its right end (x -> L - x; theta changes sign)."""
        return MemberChain(
            x=self.x[-1] - self.x[::-1],
            members=self.members.take(slice(None, None, -1)),
            free=self.free[::-1],
            k_t=self.k_t[::-1],
            k_r=self.k_r[::-1],
            mass=self.mass[::-1],
            inertia=self.inertia[::-1],
            kinds=self.kinds[::-1],
            kind_members=self.kind_members,
            theory=self.theory,
        )


def node_means(v: np.ndarray) -> np.ndarray:
    """Per node, the geometric mean of the values ``v`` (..., N) of its two members (an end
    node: its one member's), (..., N + 1)."""
    return np.concatenate([v[..., :1], np.sqrt(v[..., :-1] * v[..., 1:]), v[..., -1:]], axis=-1)


def build_chain(beam: Beam, buckling: bool = False) -> MemberChain:
    """The chain of ``beam`` split at its attachments (every attachment on a node).

    A beam with axial forces or a foundation (or ``buckling``: the trial variable is the
    load factor) has `.loaded` members of every theory, each with the axial force at its
    midpoint (its own, constant force; under gravity the mean of the linear N(x)).
    """
    return _chain(*chain_arrays(beam, buckling), beam.theory, buckling)


def chain_arrays(
    beam: Beam, buckling: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """What a chain is made of: node positions x (N + 1,) [m], member rows (N, 3) (l, E I,
    rho A), (N, 5) (also kappa G A, inf for Rayleigh, and rho I) or, loaded, (N, 8) (also
    the axial force, the foundation's shear layer and modulus), free (N + 1, 2), and the
    nodes' k_t, k_r, mass and inertia (N + 1,)."""
    split = split_at_attachments(beam)
    x = np.array(split.boundaries, dtype=float)
    on = attachments_on_nodes(split, x)
    k_t, k_r, mass, inertia = on.k_t, on.k_r, on.mass, on.inertia
    free = np.empty((len(x), 2), dtype=bool)
    np.logical_not(on.held_t, out=free[:, 0])
    np.logical_not(on.held_r, out=free[:, 1])
    # a held DOF's springs and inertia do no work
    k_t[~free[:, 0]] = 0.0
    mass[~free[:, 0]] = 0.0
    k_r[~free[:, 1]] = 0.0
    inertia[~free[:, 1]] = 0.0
    theory = beam.theory
    if beam.loadings or buckling:
        mid = np.array(split.boundaries[:-1]) + 0.5 * np.array(
            [seg.length for seg in split.segments]
        )
        force = beam.axial_force(mid) if len(mid) else np.zeros(0)
        props = np.array(
            [
                [s.length, s.bending_stiffness, s.mass_per_length,
                 s.shear_stiffness if theory == "timoshenko" else np.inf,
                 0.0 if theory == "euler-bernoulli" else s.rotary_inertia_per_length,
                 n, s.foundation_shear, s.foundation]
                for s, n in zip(split.segments, force, strict=True)
            ],
            dtype=float,
        )
        return x, props, free, k_t, k_r, mass, inertia
    if theory == "euler-bernoulli":
        props = np.array(
            [[s.length, s.bending_stiffness, s.mass_per_length] for s in split.segments],
            dtype=float,
        )
    else:
        props = np.array(
            [
                [s.length, s.bending_stiffness, s.mass_per_length,
                 s.shear_stiffness if theory == "timoshenko" else np.inf,
                 s.rotary_inertia_per_length]
                for s in split.segments
            ],
            dtype=float,
        )
    return x, props, free, k_t, k_r, mass, inertia


def _chain(
    x: np.ndarray,
    props: np.ndarray,
    free: np.ndarray,
    k_t: np.ndarray,
    k_r: np.ndarray,
    mass: np.ndarray,
    inertia: np.ndarray,
    theory: str = "euler-bernoulli",
    buckling: bool = False,
) -> MemberChain:
    unique, kinds = _unique_rows(props)
    members = Member.from_rows(props, buckling)
    return MemberChain(
        x=x,
        members=members,
        free=free,
        k_t=k_t,
        k_r=k_r,
        mass=mass,
        inertia=inertia,
        kinds=kinds,
        # members all distinct: the kinds are the members (what they compute once, once)
        kind_members=members if len(unique) == len(props) else Member.from_rows(unique, buckling),
        theory=theory,
    )


def _unique_rows(props: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct rows of ``props`` in the order they first appear, and each row's
    index among them (members all distinct: the rows themselves, indices 0, 1, ...)."""
    if len(props) > 64:
        unique, first, kinds = np.unique(props, axis=0, return_index=True,
                                         return_inverse=True)
        order = np.argsort(first)
        rank = np.empty(len(order), dtype=np.intp)
        rank[order] = np.arange(len(order))
        return unique[order], rank[np.asarray(kinds).reshape(-1)]
    rows = [tuple(r) for r in props.tolist()]
    index: dict[tuple[float, ...], int] = {}
    for r in rows:
        index.setdefault(r, len(index))
    kinds = np.array([index[r] for r in rows], dtype=np.intp)
    distinct = list(index)
    return np.array(distinct, dtype=float).reshape(len(distinct), props.shape[1]), kinds


def halved(chain: MemberChain, kinds: frozenset[int]) -> MemberChain:
    """The same beam with every member of the given kinds cut in two equal halves.

    The halves' clamped-clamped frequencies (nu = 9.46, 15.7, ... of the whole member)
    lie at least pi / 4 in nu from the member's own (4.73, 7.85, ...), so a trial
    frequency close to a pole of K for ``chain`` is far from every pole for the result.
    """
    return subdivided(chain, np.where(np.isin(chain.kinds, list(kinds)), 2, 1))


def subdivided(chain: MemberChain, pieces: np.ndarray) -> MemberChain:
    """The same beam with member m cut in ``pieces[m]`` equal pieces (new free nodes)."""
    pieces = np.asarray(pieces, dtype=np.int64)
    m = chain.members
    member_rows = m.rows()
    props, xs, free, k_t, k_r, mass, inertia = [], [chain.x[0]], [chain.free[0]], [], [], [], []
    k_t.append(chain.k_t[0])
    k_r.append(chain.k_r[0])
    mass.append(chain.mass[0])
    inertia.append(chain.inertia[0])
    for i in range(m.n):
        row = list(member_rows[i])
        count = int(pieces[i])
        piece = [row[0] / count, *row[1:]]
        props += [piece] * count
        for j in range(1, count):
            xs.append(chain.x[i] + j * piece[0])
            free.append(np.array([True, True]))
            k_t.append(0.0)
            k_r.append(0.0)
            mass.append(0.0)
            inertia.append(0.0)
        xs.append(chain.x[i + 1])
        free.append(chain.free[i + 1])
        k_t.append(chain.k_t[i + 1])
        k_r.append(chain.k_r[i + 1])
        mass.append(chain.mass[i + 1])
        inertia.append(chain.inertia[i + 1])
    return _chain(
        np.array(xs),
        np.array(props),
        np.array(free),
        np.array(k_t),
        np.array(k_r),
        np.array(mass),
        np.array(inertia),
        chain.theory,
        chain.members.buckling,
    )


@dataclass
class SweepResult:
    """The count at every trial frequency."""

    count: np.ndarray  # int: natural frequencies below omega, with multiplicity
    j0: np.ndarray  # int: the members' clamped-clamped counts (part of ``count``)
    twist: np.ndarray  # int: the node k of the twisted factorisation used
    rating: np.ndarray | None = None  # rounding amplification of the path used (>= 1)


# --------------------------------------------------------------------------- member values
#: the rows of `_Values.k` (one member at a trial): K11 (a, c, b), -b, then K12's entries
#: in the orders and signs the elimination step multiplies them (`_stiffness_step`):
#: (pww, pwt, -pww, -pwt, -ptw, -ptt, ptw, ptt), (pwt, pww, ptt, ptw), (pww, pwt, ptw, ptt)
_A, _C, _B, _NEG_B, _PWW, _PWT, _PTW, _PTT = 0, 1, 2, 3, 16, 17, 18, 19
#: `_Values.k` from (a, pww, c, ptt, pwt, b) (`.member.MemberRows`; ptw = -pwt) ...
_EULER_ROWS = np.array([0, 2, 5, 5, 1, 4, 1, 4, 4, 3, 4, 3, 4, 1, 3, 4, 1, 4, 4, 3])
_EULER_SIGNS = np.array(
    [1.0, 1, 1, -1, 1, 1, -1, -1, 1, -1, -1, 1, 1, 1, 1, -1, 1, 1, -1, 1]
)[:, None, None]
#: ... and from a 4 x 4 K of the dofs (w, psi) at both ends, flattened (4 row + column)
_GRID_ROWS = np.array([0, 5, 1, 1, 2, 3, 2, 3, 6, 7, 6, 7, 3, 2, 7, 6, 2, 3, 6, 7])
_GRID_SIGNS = np.array(
    [1.0, 1, 1, -1, 1, 1, -1, -1, -1, -1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]
)[:, None]
#: the transfer form's C (rows Z0, Z1, W0, W1 of the coefficients of S, 4 x 2) and C0
#: (`_transfer_step`) as entries of (tp, tq, tr, te, tf, tg, th, th te, th tf, th tg) ...
_EULER_C = np.array([4, 3, 3, 5, 1, 0, 0, 2])
_EULER_C_SIGNS = np.array([-1.0, 1, -1, 1, -1, 1, -1, 1])[:, None, None]
_EULER_C0 = np.array([0, 1, 2, 0, 7, 8, 9, 7])
#: ... and of a general 4 x 4 transfer matrix T, flattened: C = (-T[:, 3], T[:, 2]),
#: C0 = T[:, :2]
_MATRIX_C = np.array([3, 2, 7, 6, 11, 10, 15, 14])
_MATRIX_C_SIGNS = np.array([-1.0, 1] * 4)
_MATRIX_C0 = np.array([0, 1, 4, 5, 8, 9, 12, 13])


class _Values:
    """Per member kind and trial: stiffness blocks, transfer entries and J0.

    Every array is over (members, trials): the chain's member kinds x its trial
    frequencies, or (`of_members`) the members of many designs x one trial each. ``k``
    (members, 20, trials) holds the stiffness form's terms (rows `_A` ..), ``c``
    (members, trials, 4, 2) and ``c0`` (members, trials, 8) the transfer form's (of
    `_transfer_step`) where a member is short at some trial.
    """

    def __init__(self, chain: MemberChain, omega: np.ndarray) -> None:
        kinds = chain.kind_members
        self.pole: np.ndarray | None = None
        #: (members, trials, 4, 4) transfer matrices of short loaded members (None:
        #: Euler-Bernoulli's entries ``t``, or no transfer form)
        self.tm: np.ndarray | None = None
        #: (10, members, trials): tp, tq, tr, te, tf, tg, th (`.member.TransferTerms`) and
        #: th te, th tf, th tg of Euler-Bernoulli members short at some trial
        self.t: np.ndarray | None = None
        self.c: np.ndarray | None = None
        self.c0: np.ndarray | None = None
        if kinds.loaded:
            self._loaded(kinds, omega)
            return
        if kinds.timoshenko:
            assert kinds.shear is not None and kinds.rotary is not None
            self._timoshenko(*member_grid(
                kinds.stiffness, kinds.shear, kinds.mass, kinds.rotary, kinds.length, omega
            ))
            return
        self._euler(kinds.length[:, None], kinds.stiffness[:, None], kinds.beta4(omega),
                    kinds.euler_factors[:, :, None])

    @classmethod
    def of_members(
        cls,
        length: np.ndarray,
        ei: np.ndarray,
        rho_a: np.ndarray,
        omega: np.ndarray,
        kga: np.ndarray | None = None,
        rho_i: np.ndarray | None = None,
        factors: np.ndarray | None = None,
    ) -> _Values:
        """The values of members (N, n) [m, N m^2, kg/m, N, kg m], each column at its own
        ``omega`` (n,) [rad/s]; Euler-Bernoulli members without ``kga`` and ``rho_i``
        (``factors``: their `.member.transfer_factors`, if at hand)."""
        out = object.__new__(cls)
        out.pole = None
        out.tm = None
        out.t = None
        out.c = None
        out.c0 = None
        if kga is not None and rho_i is not None:
            out._timoshenko(*member_values(ei, kga, rho_a, rho_i, length, omega[None, :]))
        else:
            out._euler(length, ei, rho_a / ei * (omega * omega)[None, :], factors)
        return out

    def _euler(
        self, length: np.ndarray, ei: np.ndarray, b4: np.ndarray,
        factors: np.ndarray | None = None,
    ) -> None:
        """Euler-Bernoulli members (`.member`), transfer terms where nu <= NU_TRANSFER
        (``factors``: the members' `.member.transfer_factors`, if at hand)."""
        rows = member_rows(length, ei, b4)
        self.nu = rows.nu
        self.j0 = rows.j0
        self.short = rows.short
        self.k = _terms(rows.k, _EULER_ROWS, _EULER_SIGNS, (1, 0, 2))
        self._flags()
        if rows.phi is not None:
            # T11 = T22 = [[tp, tq], [tr, tp]], T12 = [[te, tf], [tg, te]], T21 = th T12
            if factors is None:
                factors = transfer_factors(length, ei)
            t = transfer_rows(factors, b4 * factors[L4_ROW], rows.phi)
            self.t = t
            shape = (*rows.nu.shape, 4, 2)
            self.c = _terms(t, _EULER_C, _EULER_C_SIGNS, (1, 2, 0)).reshape(shape)
            self.c0 = _terms(t, _EULER_C0, None, (1, 2, 0))

    def _timoshenko(self, k: np.ndarray, j0: np.ndarray, pole: np.ndarray) -> None:
        """Rayleigh or Timoshenko members: the exact K, J0 and pole distance of
        `.._timoshenko.member_grid` (dofs w, psi), always in the stiffness form."""
        self.j0 = j0
        self.pole = pole
        self.k = _grid_terms(k)
        self.short = np.zeros(j0.shape, dtype=bool)
        self._flags()

    def _flags(self) -> None:
        #: per member: whether the stiffness form and the transfer form serve somewhere
        count = self.short.sum(axis=1)
        self.stiff: list[bool] = (count < self.short.shape[1]).tolist()
        self.transfer: list[bool] = (count > 0).tolist()

    def _loaded(self, kinds: Member, trial: np.ndarray) -> None:
        """Members under axial force or on a foundation: the exact K and J0 of `.loaded`
        (dofs w, psi; the trial is omega, or the load factor of a buckling count)."""
        from .loaded import largest_root, transfer
        from .loaded import member_grid as loaded_grid

        par = kinds.loaded_parameters(trial)
        k, j0, pole = loaded_grid(par)
        length = kinds.length[:, None, None, None]
        scale = np.stack([np.ones_like(kinds.length), kinds.length] * 2, axis=-1)
        k = k * (kinds.stiffness[:, None, None, None] / length**3) * (
            scale[:, None, :, None] * scale[:, None, None, :]
        )
        self.j0 = j0
        self.pole = pole
        self.k = _grid_terms(k)
        # members short at the trial (largest wavenumber times l <= NU_TRANSFER, as nu
        # for Euler-Bernoulli members) take the transfer form, as in `_euler`
        self.short = np.asarray(largest_root(par) <= NU_TRANSFER**2)
        self._flags()
        if any(self.transfer):
            where = np.nonzero(self.short)
            t = transfer(tuple(v[where] for v in par), 1.0)  # type: ignore[arg-type]
            # of y = (w / l, psi, Qt l^2 / EI, M l / EI) to z = (w, psi, M, V = -Qt) in SI
            ell, ei = kinds.length[where[0]], kinds.stiffness[where[0]]
            to_z = np.zeros((len(ell), 4, 4))
            to_z[:, 0, 0], to_z[:, 1, 1] = ell, 1.0
            to_z[:, 2, 3], to_z[:, 3, 2] = ei / ell, -ei / ell**2
            to_y = np.zeros((len(ell), 4, 4))
            to_y[:, 0, 0], to_y[:, 1, 1] = 1.0 / ell, 1.0
            to_y[:, 3, 2], to_y[:, 2, 3] = ell / ei, -(ell**2) / ei
            self.tm = np.zeros((*self.short.shape, 4, 4))
            self.tm[where] = to_z @ t @ to_y
            flat = self.tm.reshape(*self.short.shape, 16)
            c = flat.take(_MATRIX_C, axis=-1)
            c *= _MATRIX_C_SIGNS
            self.c = c.reshape(*self.short.shape, 4, 2)
            self.c0 = flat.take(_MATRIX_C0, axis=-1)


def _terms(
    rows: np.ndarray, take: np.ndarray, signs: np.ndarray | None, axes: tuple[int, ...]
) -> np.ndarray:
    """``rows[take] * signs`` (rows (R, members, trials)) with its axes in the order
    ``axes``, C-contiguous."""
    picked = rows.take(take, axis=0)
    if signs is None:
        return np.ascontiguousarray(picked.transpose(axes))
    picked = picked.transpose(axes)
    out = np.empty(picked.shape)
    np.multiply(picked, signs.transpose(axes), out=out)
    return out


def _grid_terms(k: np.ndarray) -> np.ndarray:
    """`_Values.k` from K (members, trials, 4, 4) of the dofs (w, psi) at both ends."""
    out = k.reshape(*k.shape[:2], 16).transpose(0, 2, 1).take(_GRID_ROWS, axis=1)
    out *= _GRID_SIGNS
    return out


@dataclass
class _Side:
    """One elimination (left to right): S at every node and every pivot's facts."""

    s: np.ndarray  # (3, n_nodes, n): S_i (ww, wt, tt), attachments of node i included
    neg: np.ndarray  # (n_nodes, n) negative eigenvalues of the pivot at node i (i < N)
    bad: np.ndarray  # (n_nodes, n) 1 / (how far the pivot is from singular), >= 1


def _eliminate(chain: MemberChain, values: _Values, om2: np.ndarray) -> _Side:
    """The left-to-right elimination of ``chain`` at trials omega^2 = ``om2``."""
    attach_t = chain.k_t[:, None] - chain.mass[:, None] * om2[None, :]  # (n_nodes, n)
    attach_r = chain.k_r[:, None] - chain.inertia[:, None] * om2[None, :]
    return eliminate(chain.free, chain.kinds, chain.members.length, attach_t, attach_r, values)


def eliminate(
    free: np.ndarray,
    kinds: np.ndarray,
    lengths: np.ndarray,
    attach_t: np.ndarray,
    attach_r: np.ndarray,
    values: _Values,
) -> _Side:
    """The left-to-right elimination: O(N) per trial, one short step per node.

    ``free`` (N + 1, 2) are the unknown DOFs, ``kinds`` (N,) each member's row of
    ``values``, ``lengths`` the members' lengths, (N,) or (N, n) [m], ``attach_t`` and
    ``attach_r`` (N + 1, n) the nodes' k - omega^2 m and k_r - omega^2 J.

    Floating-point errors are the caller's to silence (huge pivots are part of the
    method). `_left_side` has the elimination with S in the order (ww, tt, wt).
    """
    history, neg, bad = _left_side(free, kinds, lengths, _attach(attach_t, attach_r), values)
    return _Side(s=history.take(_WT_LAST, axis=1).transpose(1, 0, 2), neg=neg, bad=bad)


def _attach(attach_t: np.ndarray, attach_r: np.ndarray) -> np.ndarray:
    """``attach_t`` and ``attach_r`` (n_nodes, n) as one array (n_nodes, 2, n)."""
    attach = np.empty((attach_t.shape[0], 2, attach_t.shape[1]))
    attach[:, 0], attach[:, 1] = attach_t, attach_r
    return attach


#: (ww, wt, tt) from (ww, tt, wt) and back
_WT_LAST = np.array([0, 2, 1])


def _left_side(
    free: np.ndarray,
    kinds: np.ndarray,
    lengths: np.ndarray,
    attach: np.ndarray,
    values: _Values,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """`eliminate` (``attach`` (n_nodes, 2, n): `_attach`): S_i as (n_nodes, 3, n), entries
    (ww, tt, wt), and `_Side.neg`, `.bad`.

    The loop over nodes does only the recurrence S_i -> S_{i+1}, on the entries of S as
    rows over the trials; the pivots' inertia and rounding factors of fully free nodes
    are evaluated afterwards for all nodes together.
    """
    n_nodes, _, n = attach.shape
    history = np.empty((n_nodes, 3, n))  # S_i: (ww, tt, wt) x trials
    neg = np.zeros((n_nodes, n), dtype=np.int64)
    bad = np.empty((n_nodes, n))
    bad.fill(1.0)
    history[0, 0:2] = attach[0]
    history[0, 2] = 0.0
    kind_of = kinds.tolist()
    stiff, transfer, k, c, c0 = values.stiff, values.transfer, values.k, values.c, values.c0
    attached = np.count_nonzero(attach[1:]) > 0  # (none: nothing to add at the nodes)
    full = []
    for i, (fw, ft) in enumerate(free[:-1].tolist()):
        s, new, kd = history[i], history[i + 1], kind_of[i]
        if not (fw and ft):
            _held_step(values, kd, s, new, fw, ft, lengths[i], neg[i], bad[i])
        elif not stiff[kd]:
            full.append(i)
            assert c is not None and c0 is not None
            _transfer_step(c[kd], c0[kd], s, new)
        else:
            full.append(i)
            _stiffness_step(k[kd], s, new)
            if transfer[kd]:
                assert c is not None and c0 is not None
                _transfer_step(c[kd], c0[kd], s, new, values.short[kd])
        if attached:
            new[0:2] += attach[i + 1]
    _full_pivots(kinds, lengths, values, history, neg, bad, np.array(full, dtype=np.intp))
    return history, neg, bad


#: the entries of (da, dc, db) giving (da, db), (dc, db) for det D = da dc - db db, then
#: (ia, ia, -ib, -ib, -ib, -ib, ic, ic) of D^-1 times det
_INVERSE = np.array([0, 2, 1, 2, 1, 1, 2, 2, 2, 2, 0, 0])


def _stiffness_step(k: np.ndarray, s: np.ndarray, out: np.ndarray) -> None:
    """``S' = K22 - K21 (S + K11)^-1 K12`` into ``out`` (3, n) from S = ``s`` (3, n),
    both (ww, tt, wt), with ``k`` (20, n) the member's terms (`_Values.k`).

    The operations and their order of the scalar formulas ``D = S + K11``, ``X = D^-1
    K12`` (entries xww, xwt, xtw, xtt), ``S'_ww = a - (pww xww + ptw xtw)``, ``S'_tt = c -
    (pwt xwt + ptt xtt)``, ``S'_wt = -b - (pww xwt + ptw xtt + pwt xww + ptt xtw) / 2``
    (the same rounding; a product's sign moved between its factors), a few entries per
    array operation.
    """
    entries = (s + k[0:3]).take(_INVERSE, axis=0)
    pair = entries[0:2] * entries[2:4]
    det = pair[0] - pair[1]
    det[det == _ZERO] = _TINY
    inverse = entries[4:12]
    inverse /= det
    inverse *= k[4:12]
    x = inverse[0:4] + inverse[4:8]
    diagonal = k[16:20] * x
    np.subtract(k[0:2], diagonal[0:2] + diagonal[2:4], out=out[0:2])
    r = k[12:16] * x
    off = r[1] + r[3]
    off += r[0]
    off += r[2]
    off *= _HALF
    np.subtract(k[3], off, out=out[2])


#: the entries of Z, W (rows of ``C0 + C S``, flattened) in the products of `_transfer_step`
_ZW = np.array([7, 5, 6, 4, 0, 6, 4, 7, 5, 1, 2, 0, 1, 3, 3, 3, 1, 0, 2, 2])
#: the entries (ww, wt, wt, tt) of S (full 2 x 2, row by row) from (ww, tt, wt)
_FULL = np.array([0, 2, 2, 1])


def _transfer_step(
    c: np.ndarray,
    c0: np.ndarray,
    s: np.ndarray,
    out: np.ndarray,
    short: np.ndarray | None = None,
) -> None:
    """``S' = [[-W10, -W11], [W00, W01]] Z^-1`` into ``out`` (3, n) from S = ``s`` (3, n),
    both (ww, tt, wt), ``[Z; W] = C0 + C S`` (``c`` (n, 4, 2), ``c0`` (n, 8) of
    `_Values`); only the trials where ``short`` if given.

    ``C S`` by `numpy.matmul` on S as full 2 x 2 matrices, then the scalar formulas'
    operations, a few entries per array operation.
    """
    n = s.shape[1]
    zw = np.matmul(c, s.take(_FULL, axis=0).T.reshape(n, 2, 2)).reshape(n, 8)
    zw += c0
    g = zw.T.take(_ZW, axis=0)
    p = g[0:10] * g[10:20]
    # w11 z10 - w10 z11, w01 z00 - w00 z01, w10 z01 - w11 z00, w00 z11 - w01 z10, det Z
    q = p[0:5] - p[5:10]
    det = q[4]
    det[det == _ZERO] = _TINY
    new = q[0:4] / det  # S'_ww, S'_tt and the two halves of S'_wt
    new[2] += new[3]
    new[2] *= _HALF
    np.copyto(out, new[0:3], where=True if short is None else short)


def _held_step(
    values: _Values,
    kd: int,
    s: np.ndarray,
    out: np.ndarray,
    fw: bool,
    ft: bool,
    length: np.ndarray,
    neg: np.ndarray,
    bad: np.ndarray,
) -> None:
    """The step from a node with a held DOF (``fw``, ``ft``: w, theta free): ``out``
    (3, n) from S = ``s`` (3, n), both (ww, tt, wt), and the pivot's ``neg`` and ``bad``
    (n,) (rows of `_Side`) where one DOF is free."""
    k = values.k[kd]
    sa, sc = s[0], s[1]
    if not (fw or ft):  # K22 (+ 0 S: the same numbers as the general formulas)
        zero = _ZERO * sa
        np.add(k[0:2], zero, out=out[0:2])
        np.add(k[_NEG_B], zero, out=out[2])
        return
    a, b, c = k[_A], k[_B], k[_C]
    pww, pwt, ptw, ptt = k[_PWW], k[_PWT], k[_PTW], k[_PTT]
    state: tuple[Entries, Entries]
    d = sa + a if fw else sc + c
    d = np.where(d == 0.0, _TINY, d)
    neg[:] = d < 0.0
    rw, rt = (pww, pwt) if fw else (ptw, ptt)  # the row K12[f, :]
    if fw:
        summands = np.abs(sa) + np.abs(a)
        coupling = (np.abs(rw) + np.abs(rt) / length) ** 2 / (
            np.abs(a) + 2.0 * np.abs(b) / length + np.abs(c) / length**2
        )
    else:
        summands = np.abs(sc) + np.abs(c)
        coupling = (np.abs(rw) * length + np.abs(rt)) ** 2 / (
            np.abs(a) * length**2 + 2.0 * np.abs(b) * length + np.abs(c)
        )
    bad[:] = np.maximum(summands, coupling) / np.abs(d)
    if values.stiff[kd]:
        na = a - rw * rw / d
        nb = -b - rw * rt / d
        nc = c - rt * rt / d
    one, zero = 1.0, 0.0
    if ft:  # w held: left state (0, theta, sc theta, V), parameters (theta, V)
        state = ((zero, zero, one, zero), (sc, zero, zero, one))
    else:  # theta held: (w, 0, M, -sa w), parameters (w, M)
        state = ((one, zero, zero, zero), (zero, one, -sa, zero))
    if values.transfer[kd]:
        ta, tb, tc = _transfer(values, kd, *state)
        if not values.stiff[kd]:
            na, nb, nc = ta, tb, tc
        else:
            short = values.short[kd]
            na, nb, nc = (
                np.where(short, t, q) for t, q in ((ta, na), (tb, nb), (tc, nc))
            )
    out[0], out[1], out[2] = na, nc, nb


def _full_pivots(
    kinds: np.ndarray,
    lengths: np.ndarray,
    values: _Values,
    history: np.ndarray,
    neg: np.ndarray,
    bad: np.ndarray,
    nodes: np.ndarray,
) -> None:
    """Inertia (into ``neg``) and rounding factor (into ``bad``) of the 2 x 2 pivots
    ``D = S + K11`` of the fully free ``nodes`` (S in ``history`` (n_nodes, 3, n), entries
    (ww, tt, wt))."""
    for start in range(0, len(nodes), _BLOCK):
        idx = nodes[start : start + _BLOCK]
        s = history.transpose(1, 0, 2).take(idx, axis=1)  # (3, B, n): sa, sc, sb
        k = values.k.transpose(1, 0, 2).take(kinds[idx], axis=1)  # rows _A .. _PTT
        length = lengths[idx][:, None] if lengths.ndim == 1 else lengths[idx]
        if length.shape == s.shape[1:]:
            inv_l, inv_l2 = _ONE / length, _ONE / length**2
        else:  # of the shape of the rest (operations on operands of one shape)
            inv_l, inv_l2 = np.empty(s.shape[1:]), np.empty(s.shape[1:])
            np.divide(1.0, length, out=inv_l)
            np.divide(1.0, length**2, out=inv_l2)
        d = s + k[0:3]  # da, dc, db
        det = d[0] * d[1]
        det -= d[2] * d[2]
        det[det == _ZERO] = _TINY
        neg[idx] = np.where(det < _ZERO, 1, np.where(d[0] < _ZERO, 2, 0))
        # how much the pivot amplifies rounding: ||D^-1|| times the larger of the
        # summands' size and the size of K12 D^-1 K12 it feeds (theta scaled by l)
        ak = np.abs(k[0:3])
        size = np.abs(s)
        size += ak
        summands = size[1] * inv_l2
        summands += size[0]
        size[2] *= _TWO
        size[2] *= inv_l
        summands += size[2]
        kk = np.abs(k[_PWW:])
        coupling = kk[1] + kk[2]  # pwt, ptw
        coupling *= inv_l
        coupling += kk[0]  # pww
        coupling += kk[3] * inv_l2  # ptt
        coupling *= coupling
        coupling /= _scaled_norm(ak, inv_l, inv_l2)
        coupling = np.maximum(summands, coupling, out=coupling)
        coupling *= _scaled_norm(np.abs(d), inv_l, inv_l2)  # the pivot's
        coupling /= np.abs(det) * inv_l2
        bad[idx] = coupling


def _scaled_norm(x: np.ndarray, inv_l: np.ndarray, inv_l2: np.ndarray) -> np.ndarray:
    """``x_a + 2 x_b / l + x_c / l^2`` of ``x`` (rows a, c, b, ...: sizes of a 2 x 2
    block with theta scaled by l), in that order."""
    out: np.ndarray = _TWO * x[2]
    out *= inv_l
    out += x[0]
    out += x[1] * inv_l2
    return out


def _transfer(
    v: _Values, kd: int, u: Entries, vf: Entries
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """S' = H W Z^-1 with Z = T11 U + T12 Vf, W = T21 U + T22 Vf (a short member).

    The states at the member's left end allowed by everything left of it are
    (w, theta) = U q, (M, V) = Vf q for two parameters q; 2 x 2 matrices are given as
    their entries (00, 01, 10, 11).
    """
    u00, u01, u10, u11 = u
    v00, v01, v10, v11 = vf
    if v.tm is not None:  # a general transfer matrix (rows z = (w, theta, M, V))
        t = v.tm[kd].transpose(1, 2, 0)  # (4, 4, n)
        rows = [t[i, 0] * u00 + t[i, 1] * u10 + t[i, 2] * v00 + t[i, 3] * v10
                for i in range(4)]
        cols = [t[i, 0] * u01 + t[i, 1] * u11 + t[i, 2] * v01 + t[i, 3] * v11
                for i in range(4)]
        z00, z10, w00, w10 = rows
        z01, z11, w01, w11 = cols
    else:
        assert v.t is not None
        p, q, r, e, f, g, h = v.t[:7, kd]
        z00 = p * u00 + q * u10 + e * v00 + f * v10
        z01 = p * u01 + q * u11 + e * v01 + f * v11
        z10 = r * u00 + p * u10 + g * v00 + e * v10
        z11 = r * u01 + p * u11 + g * v01 + e * v11
        w00 = h * (e * u00 + f * u10) + p * v00 + q * v10
        w01 = h * (e * u01 + f * u11) + p * v01 + q * v11
        w10 = h * (g * u00 + e * u10) + r * v00 + p * v10
        w11 = h * (g * u01 + e * u11) + r * v01 + p * v11
    det = z00 * z11 - z01 * z10
    det = np.where(det == 0.0, _TINY, det)
    # S' = [[-w10, -w11], [w00, w01]] Z^-1
    s00 = (-w10 * z11 + w11 * z10) / det
    s01 = (w10 * z01 - w11 * z00) / det
    s10 = (w00 * z11 - w01 * z10) / det
    s11 = (-w00 * z01 + w01 * z00) / det
    return s00, 0.5 * (s01 + s10), s11


def _pivot_count(
    fw: bool, ft: bool, a: np.ndarray, b: np.ndarray, c: np.ndarray
) -> np.ndarray:
    """Negative eigenvalues of [[a, b], [b, c]] restricted to the free DOFs."""
    if fw and ft:
        det = a * c - b * b
        return np.where(det < _ZERO, 1, np.where((det > _ZERO) & (a < _ZERO), 2, 0))
    if fw or ft:
        return ((a if fw else c) < 0.0).astype(np.int64)
    return np.zeros(a.shape, dtype=np.int64)


@dataclass
class Twisted:
    """Both eliminations at a set of trial frequencies, and gamma_k at every node."""

    left: _Side
    right: _Side  # indexed by the original nodes; S in the original theta sign
    gamma_neg: np.ndarray  # (n_nodes, n) negative eigenvalues of gamma_k
    path_bad: np.ndarray  # (n_nodes, n) worst pivot on the path of each twist k


def twisted(chain: MemberChain, omega: np.ndarray, values: _Values | None = None) -> Twisted:
    """Left and right eliminations and the twisted pivots gamma_k at ``omega``."""
    om2 = np.zeros_like(omega) if chain.members.buckling else omega * omega
    if values is None:
        values = _Values(chain, omega)
    nt = chain.k_t[:, None] - chain.mass[:, None] * om2[None, :]
    nr = chain.k_r[:, None] - chain.inertia[:, None] * om2[None, :]
    length = chain.members.length
    left = eliminate(chain.free, chain.kinds, length, nt, nr, values)
    # the mirrored chain (`MemberChain.mirrored`): the same members, nodes reversed
    mirror = eliminate(chain.free[::-1], chain.kinds[::-1], length[::-1], nt[::-1], nr[::-1],
                       values)
    right = _Side(
        s=mirror.s[:, ::-1] * np.array([1.0, -1.0, 1.0])[:, None, None],
        neg=mirror.neg[::-1],
        bad=mirror.bad[::-1],
    )
    attach = np.stack([nt, np.zeros_like(nt), nr])
    gamma = left.s + right.s - attach
    n_nodes = len(chain.x)
    gamma_neg = np.zeros((n_nodes, len(omega)), dtype=np.int64)
    for fw, ft in ((True, True), (True, False), (False, True)):
        at = np.flatnonzero((chain.free[:, 0] == fw) & (chain.free[:, 1] == ft))
        if len(at):
            gamma_neg[at] = _pivot_count(fw, ft, gamma[0, at], gamma[1, at], gamma[2, at])
    # the worst pivot on the path of twist k: left pivots < k, right pivots > k, and
    # gamma_k itself (a NaN factor, from an overflowed pivot, counts as the worst)
    worst_left = np.maximum.accumulate(_finite_bad(left.bad), axis=0)
    worst_right = np.maximum.accumulate(_finite_bad(right.bad)[::-1], axis=0)[::-1]
    path_bad = _finite_bad(_gamma_bad(chain.free, left.s, right.s, attach))
    path_bad[1:] = np.maximum(path_bad[1:], worst_left[:-1])
    path_bad[:-1] = np.maximum(path_bad[:-1], worst_right[1:])
    return Twisted(left, right, gamma_neg, path_bad)


def left_count(
    free: np.ndarray,
    lengths: np.ndarray,
    attach_t: np.ndarray,
    attach_r: np.ndarray,
    values: _Values,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The count of one elimination from the left end (the twist at the last node).

    Members and trials as for `eliminate` with member i in row i of ``values`` (N, n),
    e.g. `_Values.of_members` of many designs, one trial each.

    Returns
    -------
    count : ndarray of int, shape (n,)
        Natural frequencies below each trial (J0 included).
    rating : ndarray, shape (n,)
        The path's rounding amplification (`SweepResult.rating`; inf where a pivot
        overflowed).
    near_pole : ndarray of bool, shape (n,)
        A member is within `POLE_ZONE` of a clamped-clamped frequency (where `sweep`
        counts on a halved chain instead).
    """
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        count, _, rating, near = _left_count(free, lengths, _attach(attach_t, attach_r), values)
    return count, rating, near


def _left_count(
    free: np.ndarray, lengths: np.ndarray, attach: np.ndarray, values: _Values
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """`left_count` (``attach``: `_attach`) and the J0 part of the count (floating-point
    errors silenced by the caller)."""
    history, neg, bad = _left_side(free, np.arange(len(lengths)), lengths, attach, values)
    sl = history[-1].take(_WT_LAST, axis=0)  # (3, n): ww, wt, tt
    sr = np.zeros(sl.shape)
    sr[0::2] = attach[-1]
    fw, ft = bool(free[-1, 0]), bool(free[-1, 1])
    gamma_neg = _pivot_count(fw, ft, sl[0], sl[1], sl[2])
    gamma_bad = _gamma_bad(free[-1:], sl, sr, sr).reshape(-1)
    j0 = values.j0.sum(axis=0)
    count = j0 + neg[:-1].sum(axis=0) + gamma_neg
    # the largest factor on the path (maximum propagates NaN, then taken as inf)
    rating = _finite_bad(np.maximum(bad[:-1].max(axis=0, initial=1.0), gamma_bad))
    if values.pole is not None:
        near = _any_close(values.pole)
    elif np.count_nonzero(values.nu >= _FIRST_ZONE):
        near = _any_close(nu_pole_distance(values.nu))
    else:  # every nu below the first clamped-clamped frequency's zone
        near = np.zeros(values.nu.shape[1], dtype=bool)
    return np.asarray(count), np.asarray(j0), np.asarray(rating), np.asarray(near)


def _any_close(distance: np.ndarray) -> np.ndarray:
    """Whether a member (row) of ``distance`` is within `POLE_ZONE`, per trial (column)."""
    close = distance < _POLE_ZONE
    if np.count_nonzero(close):
        return np.asarray(close.any(axis=0))
    return np.zeros(close.shape[1], dtype=bool)


def _finite_bad(bad: np.ndarray) -> np.ndarray:
    """Rounding factors with NaN (an overflowed pivot) as +inf, so it is never chosen."""
    return np.where(np.isnan(bad), np.inf, bad)


def _gamma_bad(
    free: np.ndarray, sl: np.ndarray, sr: np.ndarray, attach: np.ndarray
) -> np.ndarray:
    """How much rounding of its summands can change the inertia of gamma_k, (n_nodes, n).

    ``gamma = S^L + S^R - N``: an entry's rounding is about eps times the sum of its
    summands' sizes (``A``), so the determinant's is about ``A_a |c| + |a| A_c + 2 |b|
    A_b`` and the factor is that over ``|det|`` (and ``A_a / |a|`` for the sign of ``a``
    that decides the count when det > 0). It is invariant under a diagonal scaling of
    (w, theta), and large exactly where a huge, nearly singular S^R or S^L (a very stiff
    member held beyond this node: a near-mechanism of size E I / l^3) meets the small
    stiffness of a flexible neighbour, whose digits the sum loses.

    ``sl``, ``sr`` and ``attach`` are (ww, wt, tt) x (n_nodes, n) (``attach``'s wt zero:
    the same numbers as without it). Floating-point errors are the caller's to silence.
    """
    gamma = sl + sr
    gamma -= attach
    size = np.abs(sl)
    size += np.abs(sr)
    size += np.abs(attach)
    magnitude = np.abs(gamma)
    of_a = size[0] / magnitude[0]
    det = gamma[0] * gamma[2]
    det -= gamma[1] * gamma[1]
    error = size[0] * magnitude[2]
    error += magnitude[0] * size[2]
    error += _TWO * magnitude[1] * size[1]
    error /= np.abs(det)
    both = np.maximum(error, np.where(det > _ZERO, of_a, _ONE), out=error)
    if np.count_nonzero(free) < free.size:
        fw, ft = free[:, 0:1], free[:, 1:2]
        of_c = size[2] / magnitude[2]
        both = np.where(fw & ft, both, np.where(fw, of_a, np.where(ft, of_c, 1.0)))
    return np.asarray(np.maximum(both, _ONE, out=both))


#: trials with nu within this relative distance of a member's clamped-clamped frequency
#: are counted on a chain with that member halved (`halved`)
POLE_ZONE = 1e-5
_POLE_ZONE = np.array(POLE_ZONE)  # (0-d arrays: see `.member._ZERO`)
#: nu below which no member is within `POLE_ZONE` of a clamped-clamped frequency (the
#: first is 4.7300; |4.7 / 4.7300 - 1| = 6e-3)
_FIRST_ZONE = np.array(4.7)


def pole_distance(chain: MemberChain, omega: np.ndarray) -> np.ndarray:
    """|nu / nu_p - 1| to the nearest clamped-clamped frequency, per member kind and omega
    (`nu_pole_distance`)."""
    return nu_pole_distance(chain.kind_members.nu(omega))


def nu_pole_distance(nu: np.ndarray) -> np.ndarray:
    """|nu / nu_p - 1| to the nearest clamped-clamped frequency nu_p of a member.

    nu_p are the roots of cos(nu) cosh(nu) = 1 (4.730, 7.853, ...), by Newton's method
    from (j + 1/2) pi (`_poles`; the first `_POLES` of them evaluated once).
    """
    j = np.maximum(np.rint(nu / _PI - _HALF), _ONE)
    if np.count_nonzero(j < len(_POLES)) == j.size:
        pole = _POLES[j.astype(np.intp)]
    else:
        pole = _poles(j)
    return np.asarray(np.abs(nu / pole - _ONE))


def _poles(j: np.ndarray) -> np.ndarray:
    """The root of cos(nu) cosh(nu) = 1 near (j + 1/2) pi (4 Newton steps from there)."""
    pole = (j + 0.5) * np.pi
    for _ in range(4):
        e = np.exp(-pole)
        sech = 2.0 * e / (1.0 + e * e)
        tanh = (1.0 - e * e) / (1.0 + e * e)
        pole = pole - (np.cos(pole) - sech) / (-np.sin(pole) + sech * tanh)
    return np.asarray(pole)


#: `_poles` of j = 0, 1, ... (the same numbers, looked up)
_POLES = _poles(np.arange(4096, dtype=float))


def sweep(chain: MemberChain, omega: np.ndarray) -> SweepResult:
    """The Wittrick-Williams count at every trial ``omega`` [rad/s] (with multiplicity).

    Near a member's pole the stiffness entries are huge and rounding spoils the count;
    there the count is taken on a chain with the offending members halved (exact too).
    """
    omega = np.asarray(omega, dtype=float)
    if chain.kind_members.timoshenko:
        return _sweep_timoshenko(chain, omega)
    near = pole_distance(chain, omega) < POLE_ZONE  # (kinds, n)
    if not near.any():
        return _count(chain, omega)
    result = _count(chain, omega)
    trials = np.flatnonzero(near.any(axis=0))
    # one chain for all of them, with every kind that is near a pole somewhere halved ...
    union = frozenset(np.flatnonzero(near.any(axis=1)).tolist())
    cut = halved(chain, union)
    clear = ~(pole_distance(cut, omega[trials]) < POLE_ZONE).any(axis=0)
    groups: dict[frozenset[int], list[int]] = {union: trials[clear].tolist()}
    # ... except where that puts a half member near its own pole: halve less there
    for t in trials[~clear]:
        groups.setdefault(frozenset(np.flatnonzero(near[:, t]).tolist()), []).append(int(t))
    for kinds, members in groups.items():
        if not members:
            continue
        idx = np.array(members)
        part = _count(cut if kinds == union else halved(chain, kinds), omega[idx])
        result.count[idx] = part.count
        result.j0[idx] = part.j0
        result.twist[idx] = -1
    return result


#: chains of at most this many members are counted first on one path (`left_count`);
#: `sweep` takes the trials that path leaves doubtful
LEAN_MEMBERS = 12
#: the one-path count is taken where its rating times eps is at most this, and away from
#: every member's pole. The rating underestimates what the one path loses: a pinned beam
#: with a near-free spring end and segments of E I from 6e-7 to 8e3 N m^2 has its left
#: path rated 3e12 (7e-4 / eps) at omega = 5e-6 rad/s with a count wrong by one, where
#: the twisted paths of `sweep` are rated 65 and right (tests/test_exact_regressions.py),
#: while ordinary beams' left paths are rated up to ~1e-7 / eps (the random designs of
#: tests/test_batch_exact.py): an empirical limit between the two
LEAN_RATING = 1e-5
_LEAN_RATING, _EPS_0D = np.array(LEAN_RATING), np.array(_EPS)  # (see `.member._ZERO`)


def count_trials(chain: MemberChain, omega: np.ndarray) -> SweepResult:
    """The count at every trial ``omega`` [rad/s]: `sweep`, for small chains first on one
    path.

    A chain of at most `LEAN_MEMBERS` members (not loaded, not a buckling count) is
    eliminated once from the left end over
    all trials (`left_count`), which is a twisted path of `sweep`; where that path's
    rating keeps three digits (`LEAN_RATING`) and no member is near its pole, its count
    is the count (and its rating at least the best path's); the other trials go to
    `sweep`.
    """
    omega = np.asarray(omega, dtype=float)
    m = chain.members
    if m.n > LEAN_MEMBERS or m.loaded or m.buckling or not len(omega):
        return sweep(chain, omega)
    om2 = omega * omega
    columns, springs, inertia = chain._columns
    # the members' l, E I, rho A at every trial (operations on operands of one shape)
    members = np.empty((3, m.n, len(omega)))
    members[...] = columns
    length = members[0]
    kga, rho_i = (None if v is None else v[:, None] for v in (m.shear, m.rotary))
    factors = None if m.timoshenko else m.euler_factors[:, :, None]
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        values = _Values.of_members(length, members[1], members[2], omega, kga, rho_i,
                                    factors)
        # (N + 1, 2, n): k - omega^2 m of every node (0 - 0 omega^2 = 0 without any)
        attach = springs - inertia * om2 if chain.attached else np.zeros((len(chain.x), 2,
                                                                           len(omega)))
        count, j0, rating, near = _left_count(chain.free, length, attach, values)
    twist = np.empty(len(omega), dtype=np.int64)
    twist.fill(len(chain.x) - 1)
    result = SweepResult(count=count, j0=j0, twist=twist, rating=rating)
    kept = rating * _EPS_0D <= _LEAN_RATING
    doubtful = (near | ~kept).nonzero()[0]
    if len(doubtful):
        part = sweep(chain, omega[doubtful])
        result.count[doubtful] = part.count
        result.j0[doubtful] = part.j0
        result.twist[doubtful] = part.twist
        assert result.rating is not None
        result.rating[doubtful] = _rating(part)
    return result


def _sweep_timoshenko(chain: MemberChain, omega: np.ndarray, depth: int = 0) -> SweepResult:
    """`sweep` for Rayleigh and Timoshenko members: the members near a pole are found
    from the size of their K (`.._timoshenko.member_grid`) and halved (two levels)."""
    n = len(omega)
    chunk = _chunk(chain)
    parts = []
    for i in range(0, n, chunk):
        om = omega[i : i + chunk]
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            values = _Values(chain, om)
        assert values.pole is not None
        result = _count(chain, om, values)
        near = values.pole < POLE_ZONE
        if near.any() and depth < 2:
            groups: dict[frozenset[int], list[int]] = {}
            for t in np.flatnonzero(near.any(axis=0)):
                groups.setdefault(frozenset(np.flatnonzero(near[:, t]).tolist()), []).append(
                    int(t)
                )
            for kinds, members in groups.items():
                idx = np.array(members)
                part = _sweep_timoshenko(halved(chain, kinds), om[idx], depth + 1)
                result.count[idx] = part.count
                result.j0[idx] = part.j0
                result.twist[idx] = -1
                if result.rating is not None and part.rating is not None:
                    result.rating[idx] = part.rating
        parts.append(result)
    if len(parts) == 1:
        return parts[0]
    return SweepResult(
        count=np.concatenate([p.count for p in parts]),
        j0=np.concatenate([p.j0 for p in parts]),
        twist=np.concatenate([p.twist for p in parts]),
        rating=np.concatenate([_rating(p) for p in parts]),
    )


def _count(chain: MemberChain, omega: np.ndarray, values: _Values | None = None) -> SweepResult:
    n = len(omega)
    chunk = _chunk(chain)
    if n > chunk and values is None:
        parts = [_count(chain, omega[i : i + chunk]) for i in range(0, n, chunk)]
        return SweepResult(
            count=np.concatenate([p.count for p in parts]),
            j0=np.concatenate([p.j0 for p in parts]),
            twist=np.concatenate([p.twist for p in parts]),
            rating=np.concatenate([_rating(p) for p in parts]),
        )
    # near-singular pivots give huge (even infinite) intermediate values by design; the
    # inertia they carry is still right, and the path choice avoids relying on them
    with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
        if values is None:
            values = _Values(chain, omega)
        tw = twisted(chain, omega, values)
    j0 = values.j0[chain.kinds].sum(axis=0)
    # left pivots of nodes < k, right pivots of nodes > k, and gamma_k
    before = np.zeros_like(tw.left.neg)
    before[1:] = np.cumsum(tw.left.neg[:-1], axis=0)
    after = np.zeros_like(tw.right.neg)
    after[:-1] = np.cumsum(tw.right.neg[::-1], axis=0)[::-1][1:]
    k = np.argmin(tw.path_bad, axis=0)
    cols = np.arange(n)
    neg = before[k, cols] + after[k, cols] + tw.gamma_neg[k, cols]
    return SweepResult(count=j0 + neg, j0=j0, twist=k, rating=tw.path_bad[k, cols])


def _chunk(chain: MemberChain) -> int:
    """Trials per chunk of `sweep`: the elimination keeps some 10 numbers per (node,
    trial) and `_Values` some 40 per (member kind, trial), so that a chunk takes about
    `_CHUNK` x 24 numbers when every member is a kind of its own."""
    return max(1, _CHUNK // (len(chain.x) + chain.kind_members.n))


def _rating(result: SweepResult) -> np.ndarray:
    return np.ones(len(result.count)) if result.rating is None else result.rating
