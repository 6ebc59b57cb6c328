"""Mode shapes of the exact method: member-local exact solutions, evaluable at any x.

Each member keeps the four coefficients of its solution in the basis of
`.shoot`: for nu <= `NU_TRANSFER` its scaled left-end state (w0, theta0 s,
M0 s^2/EI, V0 s^3/EI) with s = min(1 / beta, L), carried to any x by the Krylov-Duncan
series; above it the coefficients of cos(beta x), sin(beta x), exp(-beta x),
exp(-beta (l - x)). Both are free of overflow and cancellation at any nu. The modal
mass is integrated by composite Gauss-Legendre quadrature (10 points per panel of at most
beta h = 2, exact to rounding) plus the point masses and rotary inertias.

Euler-Bernoulli shapes (omega > 0) are evaluated from one table of coefficients of every
(shape, member) pair (`_EulerRows`): the Krylov-Duncan series term by term in powers of
beta x, the four functions of the other basis, and every derivative of w as its own
coefficients of the same functions; the points of several shapes are evaluated in a few
array operations. The peak search of the ``"max"`` normalization (`prime_peaks`) runs
on all shapes of a solve at once.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property
from typing import NamedTuple

import numpy as np

from ...results import ModeShape, largest_excursions
from .shoot import member_states
from .sweep import MemberChain

__all__ = ["ExactModeShape", "find_peaks", "mass_gram", "prime_peaks"]

_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(10)
_SAMPLES_PER_RADIAN = 4.0 / np.pi  # 8 samples per half wave when looking for the peak
#: Newton steps on w' = 0 at most, and the step (relative to the member) that ends them
_NEWTON_STEPS = 5
#: sampled extrema searched: those at least this fraction of the largest sample
_CANDIDATE = 0.9
_CONVERGED = 1e-9

#: Euler-Bernoulli evaluation (`_EulerRows`): powers of beta x kept of the transfer
#: basis's series (beta x <= nu <= 1 on its members: the first term left out is below
#: 1 / 20! ~ 4e-19 of the coefficients), then the four functions of the exponential basis
_POWERS = 20
_DERIVATIVE = np.arange(4)[:, None]
#: derivative q of a cos(beta x) + b sin(beta x) + c exp(-beta x) + e exp(-beta (l - x)):
#: beta^q times these signs of these coefficients at cos(beta x), -sin(beta x),
#: exp(-beta x), exp(-beta (l - x))
_WAVE_COEFFICIENT = np.array([[0, 1, 2, 3], [1, 0, 2, 3], [0, 1, 2, 3], [1, 0, 2, 3]])
_WAVE_SIGN = np.array([[1.0, -1.0, 1.0, 1.0], [1.0, 1.0, -1.0, 1.0], [-1.0, 1.0, 1.0, 1.0],
                       [-1.0, -1.0, -1.0, 1.0]])
#: derivative q of w = sum_n d[n % 4] (beta x)^n / n!: beta^q d[(j + q) % 4] / j! at
#: (beta x)^j; the table's column j of derivative q is _FACTOR[q, j] times entry
#: _SOURCE[q, j] of (d, c) times beta^q
_SOURCE = np.hstack([(np.arange(_POWERS) + _DERIVATIVE) % 4, 4 + _WAVE_COEFFICIENT])
_FACTOR = np.hstack([
    np.broadcast_to([1.0 / math.factorial(j) for j in range(_POWERS)], (4, _POWERS)),
    _WAVE_SIGN,
])[..., None, None]
_ORDER = _DERIVATIVE[..., None, None]  # q, as (4, 1, 1, 1)
_K = np.arange(4.0)[:, None, None]  # k, as (4, 1, 1)


@dataclass(frozen=True, kw_only=True)
class ExactModeShape(ModeShape):
    """A mode of the exact method.

    Held as four coefficients per member of the exact solution of E I w'''' =
    omega^2 rho A w (see the module docstring); deflection, slope, bending moment and
    shear force are exact at every x. ``points`` are the nodes (segment ends and
    attachment points) and their deflections.

    Rayleigh and Timoshenko beams: the members' exact solutions of
    `stepbeam.methods._timoshenko` (`.shoot.member_states`); `rotation` is the section
    rotation psi, ``slope`` w' = psi + Q / kappa G A, ``bending_moment`` E I psi',
    ``shear_force`` V = -Q = -kappa G A (w' - psi).
    """

    chain: MemberChain = field(repr=False, compare=False)
    coefficients: np.ndarray = field(repr=False, compare=False)  # (N, 4)
    short: np.ndarray = field(repr=False, compare=False)  # (N,) bool: transfer basis
    reference: np.ndarray = field(repr=False, compare=False)  # (N,) its scale s [m]
    #: the chain's trial value the coefficients solve at, if not omega: the load factor
    #: of a buckled shape (chain in buckling form, omega = 0)
    trial: float | None = field(default=None, repr=False, compare=False)

    @property
    def _trial(self) -> float:
        return self.omega if self.trial is None else self.trial

    # ------------------------------------------------------------------ evaluation
    @cached_property
    def _rows(self) -> _EulerRows:
        """The Euler-Bernoulli shape's members as evaluation rows."""
        return _EulerRows.of([self])

    def _states(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        """(w, theta, M, V) of the raw shape at x [m] (Rayleigh, Timoshenko: theta is
        the section rotation psi and V = -Q = -kappa G A (w' - psi))."""
        x = np.asarray(x, dtype=float)
        if self.chain.kind_members.timoshenko:
            return self._timoshenko_states(x)
        return self._rows.states(x)

    def _timoshenko_states(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        chain = self.chain
        members = chain.members
        shape = x.shape
        x = x.ravel()
        m = np.clip(np.searchsorted(chain.x, x, side="left") - 1, 0, members.n - 1)
        le = members.length[m]
        xi = np.clip((x - chain.x[m]) / le, 0.0, 1.0)
        if chain.kind_members.loaded:
            return self._loaded_states(m, le, xi, shape)
        g, h, lam = (v[m] for v in self._parameters)
        z = member_states(g, h, lam, le, members.stiffness[m], self.reference[m], self.short[m],
                          xi)
        values = np.einsum("pij,pj->pi", z, self.coefficients[m])
        return tuple(values[:, i].reshape(shape) for i in range(4))

    @cached_property
    def _loaded(self) -> tuple[tuple[np.ndarray, ...], np.ndarray]:
        """`.loaded` g, h, lam, p, kap of every member at the trial, and P = N + k_G [N]."""
        members = self.chain.members
        par = tuple(v[:, 0] for v in members.loaded_parameters(np.array([self._trial])))
        return par, par[3] * members.stiffness / members.length**2

    def _loaded_states(
        self, m: np.ndarray, le: np.ndarray, xi: np.ndarray, shape: tuple[int, ...]
    ) -> tuple[np.ndarray, ...]:
        """(w, psi, M, V = -Q) of a loaded chain: the basis carries V_t = -(Q + P w'); the
        section's shear force is V = V_t + P w', w' = (kGA psi - V_t) / (kGA + P)."""
        from .loaded import member_states as loaded_member_states

        members = self.chain.members
        par, tension = self._loaded
        here = tuple(v[m] for v in par)
        z = loaded_member_states((here[0], here[1], here[2], here[3], here[4]), le,
                                 members.stiffness[m], self.reference[m], xi)
        w, psi, mo, vt = np.einsum("pij,pj->pi", z, self.coefficients[m]).T
        assert members.shear is not None
        kga, p = members.shear[m], tension[m]
        sheared = np.isfinite(kga)
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = np.where(sheared, (np.where(sheared, kga, 0.0) * psi - vt) / (kga + p), psi)
        v = vt + p * slope
        return tuple(q.reshape(shape) for q in (w, psi, mo, v))

    @cached_property
    def _parameters(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Timoshenko g, h, lam of every member at this omega, each (N,)."""
        g, h, lam = self.chain.members.parameters(np.array([self._trial]))
        return g[:, 0], h[:, 0], lam[:, 0]

    def _deflection(self, x: np.ndarray) -> np.ndarray:
        return self._states(x)[0]

    def _slope(self, x: np.ndarray) -> np.ndarray:
        states = self._states(x)
        if self.chain.kind_members.timoshenko:  # w' = psi + Q / (kappa G A)
            return self._shear_slope(x, states)
        return states[1]

    def _shear_slope(self, x: np.ndarray, states: tuple[np.ndarray, ...]) -> np.ndarray:
        shear = self.chain.members.shear
        assert shear is not None
        m = self._member_of(x)
        return np.asarray(states[1] - states[3] / shear[m])

    def _member_of(self, x: np.ndarray) -> np.ndarray:
        chain = self.chain
        return np.clip(np.searchsorted(chain.x, x, side="left") - 1, 0, chain.members.n - 1)

    def rotation(self, x: float | np.ndarray) -> np.ndarray:
        """Section rotation psi(x) [rad per unit of w] at ``x`` [m], scaled like
        `deflection` (the slope w' for Euler-Bernoulli beams)."""
        at = self._at(x)
        return np.asarray(self.scale * self._states(at)[1])

    def _bending_moment(self, x: np.ndarray) -> np.ndarray:
        return self._states(x)[2]

    def _shear_force(self, x: np.ndarray) -> np.ndarray:
        return self._states(x)[3]

    # ------------------------------------------------------------------ mass, peak
    def _modal_mass(self) -> float:
        return float(mass_gram([self])[0, 0])

    @cached_property
    def _peaks(self) -> tuple[np.ndarray, np.ndarray]:
        """Sample points plus the extrema of w found from them (Newton on w' = 0), and
        the raw deflection at all of them (`find_peaks`)."""
        return find_peaks([self])[0]

    @cached_property
    def _largest(self) -> float:
        """`ModeShape._peak` (`prime_peaks` sets it for several shapes at once)."""
        return super()._peak()

    def _peak(self) -> float:
        return self._largest

    def _loaded_curvature(
        self, m: np.ndarray, w: np.ndarray, bending: np.ndarray
    ) -> np.ndarray:
        """w'' of a loaded member from w and M / E I (``bending``)."""
        members = self.chain.members
        assert members.shear is not None and members.winkler is not None
        kga, p = members.shear[m], self._loaded[1][m]
        load = (members.winkler[m] - members.mass[m] * self.omega**2) * w
        with np.errstate(divide="ignore", invalid="ignore"):
            out = np.where(np.isfinite(kga), (kga * bending + load) / (kga + p), bending)
        return np.asarray(out)

    def _sample_points(self) -> np.ndarray:
        return self._peaks[0]

    def _samples(self) -> np.ndarray:
        """What ``"max"`` normalizes: the deflection at the sample points, or, for a mode
        without deflection (|w| below 1e-8 of L max |psi|: the w = 0, psi = const mode of
        a pinned-pinned Timoshenko member at its cut-off frequency), the rotation psi."""
        if not self.chain.kind_members.timoshenko:
            return self._peaks[1]
        states = self._states(self._sample_points())
        span = self.chain.x[-1] - self.chain.x[0]
        if np.abs(states[0]).max() <= 1e-8 * span * np.abs(states[1]).max():
            return np.asarray(states[1])
        return np.asarray(states[0])

    @property
    def points(self) -> tuple[np.ndarray, np.ndarray]:
        """Node positions [m] (segment ends and attachments) and their deflections."""
        x = self.chain.x
        return x, self.scale * self._deflection(x)


def find_peaks(shapes: list[ExactModeShape]) -> list[tuple[np.ndarray, np.ndarray]]:
    """`ExactModeShape._peaks` of shapes of one chain, found together (`_search`).

    Returns
    -------
    list of (ndarray, ndarray)
        Per shape: its sample points, then the extrema found from them in ascending x
        [m], and the raw deflection there.
    """
    found = _search(shapes)
    samples = np.cumsum(np.bincount(found.sample_shape, minlength=len(shapes)))
    extrema = np.cumsum(np.bincount(found.shape, minlength=len(shapes)))
    out = []
    for j in range(len(shapes)):
        a, b = (0 if j == 0 else samples[j - 1]), samples[j]
        c, d = (0 if j == 0 else extrema[j - 1]), extrema[j]
        out.append((np.concatenate([found.sample_x[a:b], found.x[c:d]]),
                    np.concatenate([found.sample_w[a:b], found.w[c:d]])))
    return out


def prime_peaks(shapes: list[ExactModeShape]) -> None:
    """Prime the ``"max"`` normalization of shapes of one chain from one search: every
    shape's `ModeShape._peak` (Euler-Bernoulli), or its ``_peaks`` (Rayleigh and
    Timoshenko, whose `ExactModeShape._samples` looks at psi too)."""
    if shapes[0].chain.kind_members.timoshenko:
        for shape, peaks in zip(shapes, find_peaks(shapes), strict=True):
            shape.__dict__["_peaks"] = peaks  # where the cached_property keeps its value
        return
    found = _search(shapes)
    # the values of `find_peaks`, grouped otherwise but each shape's in the same order
    largest = largest_excursions(np.concatenate([found.sample_w, found.w]),
                                 np.concatenate([found.sample_shape, found.shape]), len(shapes))
    for shape, peak in zip(shapes, largest.tolist(), strict=True):
        shape.__dict__["_largest"] = peak


class _Found(NamedTuple):
    """What `_search` finds: the samples of all shapes (grouped by shape, ascending x),
    then the extrema (grouped by shape, ascending x): points [m], raw w, shape."""

    sample_x: np.ndarray
    sample_w: np.ndarray
    sample_shape: np.ndarray
    x: np.ndarray
    w: np.ndarray
    shape: np.ndarray


def _search(shapes: list[ExactModeShape]) -> _Found:
    """The peak search of shapes of one chain, all shapes together.

    Per shape: the deflection at 8 samples per half wave (at least 3 per member), then
    Newton's method on w' = 0 from its sampled extrema within `_CANDIDATE` of the largest
    (from both sides of one sampled at a member's end), each
    shape stopping when its own steps are below `_CONVERGED` of the member (or after
    `_NEWTON_STEPS`). Every step evaluates the points of all shapes at once; what a
    shape finds does not depend on the others.
    """
    chain = shapes[0].chain
    n_shapes, n = len(shapes), chain.members.n
    points: _EulerRows | _OneByOne
    if chain.kind_members.timoshenko:
        points = _OneByOne(shapes)
    else:
        points = shapes[0]._rows if n_shapes == 1 else _EulerRows.of(shapes)
    counts = np.maximum(3, np.ceil(points.waves * _SAMPLES_PER_RADIAN).astype(int) + 2)
    per_shape = counts.sum(axis=1)
    xs = _evenly(points.left, points.length, counts.ravel())
    shape_of = np.repeat(np.arange(n_shapes), per_shape)
    w = points.deflection(shape_of * n + chain.x[1:-1].searchsorted(xs), xs)
    size = np.abs(w)
    # sampled extrema: samples at least as large as both neighbours, not the first or
    # last of a shape
    middle = size[1:-1]
    peak = (middle >= size[:-2]) & (middle >= size[2:])
    ends = np.cumsum(per_shape)[:-1]
    peak[ends - 2] = False
    peak[ends - 1] = False
    top = np.flatnonzero(peak) + 1  # grouped by shape
    owner = shape_of[top]
    # those within `_CANDIDATE` of the shape's largest (a sample is within a sixteenth
    # of a wave of its extremum, so at least cos(pi / 16) = 0.98 of it)
    largest = np.zeros(n_shapes)
    np.maximum.at(largest, owner, size[top])
    keep = size[top] >= _CANDIDATE * largest[owner]
    if np.count_nonzero(keep) < len(keep):
        top, owner = top[keep], owner[keep]
    # Newton from a sampled peak whose neighbours are samples of its member (the extremum
    # lies between them), else from both sides of it (a peak sampled at a node may lie in
    # either member next to it), still grouped by shape
    member = np.repeat(np.arange(counts.size), counts.ravel())  # of every sample
    inner = (member[top - 1] == member[top]) & (member[top + 1] == member[top])
    if np.count_nonzero(inner) == len(inner):
        starts = xs[top]
    else:  # the midpoints to the neighbouring samples at other x (a node's two samples
        # are one point: the members on either side of it)
        before = np.where(member[top - 1] == member[top], top - 1, top - 2)
        after = np.where(member[top + 1] == member[top], top + 1, top + 2)
        left, right = (xs[before] + xs[top]) / 2, (xs[top] + xs[after]) / 2
        sides = np.stack([np.where(inner, xs[top], left), right], axis=1)
        keep = np.stack([np.ones(len(top), dtype=bool), ~inner], axis=1).ravel()
        starts, owner = sides.ravel()[keep], np.repeat(owner, 2)[keep]
    x, w_x = _newton(points, chain, n_shapes, owner, starts,
                     (points.length / (counts.ravel() - 1)))
    order = np.lexsort((x, owner))
    return _Found(xs, w, shape_of, x[order], w_x[order], owner[order])


def _newton(
    points: _EulerRows | _OneByOne,
    chain: MemberChain,
    n_shapes: int,
    owner: np.ndarray,
    x: np.ndarray,
    spacing: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Newton's method on w' = 0 from ``x`` [m] (points of shapes ``owner``), each point
    held in the member it starts in; ``spacing`` [m] is every row's sample spacing.

    A start lies within a spacing of the extremum it looks for (a first Newton step of
    at most 1.05 spacings at 8 samples per half wave); a point whose step is longer than
    1.5 spacings has none near it and stays where it is (its deflection, a value of the
    shape, still counts).

    A shape's points end at the first step at which none of them moves by more than
    `_CONVERGED` of its member: the points before that step, w there equal to w at the
    extremum to (_CONVERGED nu)^2, relative; else after `_NEWTON_STEPS` steps. Returns
    the points [m] and the raw deflection there.
    """
    count = len(x)
    if count == 0:
        return x, x
    if count == 1:  # as two points: einsum adds up a single one in another order
        found_x, found_w = _newton(points, chain, n_shapes, np.repeat(owner, 2),
                                   np.repeat(x, 2), spacing)
        return found_x[:1], found_w[:1]
    k = owner * chain.members.n + chain.x[1:-1].searchsorted(x, side="right")
    at, left, length = points.at(k, 3)
    tolerance = _CONVERGED * length
    reach = 1.5 * spacing[k]
    seen_xi = np.empty((_NEWTON_STEPS + 1, count))  # iterates, from the member's left end
    seen = np.empty((_NEWTON_STEPS + 1, 3, count))  # w, w', w'' there
    np.subtract(x, left, out=seen_xi[0])
    steps = _NEWTON_STEPS
    for t in range(_NEWTON_STEPS + 1):
        xi = seen_xi[t]
        at(xi, seen[t])
        if t == _NEWTON_STEPS:  # (w at the last iterate)
            break
        slope, curvature = seen[t, 1], seen[t, 2]
        if np.count_nonzero(curvature) < count:  # no step where w'' = 0
            curvature = np.where(curvature != 0.0, curvature, np.inf)
        moved = seen_xi[t + 1]
        step = slope / curvature
        if np.count_nonzero(np.abs(step) > reach):
            step = np.where(np.abs(step) <= reach, step, 0.0)
        np.subtract(xi, step, out=moved)
        np.minimum(np.maximum(moved, 0.0, out=moved), length, out=moved)
        if t > 2 and not np.count_nonzero(np.abs(moved - xi) > tolerance):
            steps = t + 1
            break
    # the first step at which none of a shape's points moves (else the last iterate)
    moving = np.abs(seen_xi[1 : steps + 1] - seen_xi[:steps]) > tolerance
    settled = np.ones((steps + 1, n_shapes), dtype=bool)
    np.logical_not(moving @ (owner[:, None] == np.arange(n_shapes)), out=settled[:steps])
    last = settled.argmax(axis=0)[owner]
    index = np.arange(count)
    return left + seen_xi[last, index], seen[last, 0, index]


#: the derivatives of w at points x' [m] from their members' left ends, written into
#: an array (derivatives, points)
_Values = Callable[[np.ndarray, np.ndarray], object]


class _EulerRows:
    """Euler-Bernoulli shapes of one chain, evaluated together: every (shape, member)
    pair is a row ``k = shape * N + member``.

    On a member of the transfer basis (scaled left-end state c), w = sum_n d[n % 4]
    (beta x')^n / n! with d_k = c_k (beta s)^-k and x' from the member's left end: the
    Krylov-Duncan series, term by term. Derivative q of w on row k at x' is then
    ``sum_j table[q, j, k] basis_j``, the basis the powers (beta x')^j, j < `_POWERS`,
    then cos(beta x'), -sin(beta x'), exp(-beta x'), exp(-beta (l - x')); a row's
    coefficients of the other basis are 0, and beta x' is taken as 0 in the powers on a
    row of the exponential basis (they stay finite at any nu). Only the bases some row
    uses are kept.
    """

    def __init__(
        self,
        chain: MemberChain,
        omega: np.ndarray,
        coefficients: np.ndarray,
        short: np.ndarray,
        reference: np.ndarray,
    ) -> None:
        members = chain.members
        n_shapes, n = short.shape
        b4 = (members.mass / members.stiffness) * (omega * omega)[:, None]  # (shapes, N)
        beta = np.sqrt(np.sqrt(b4))
        self.nodes = chain.x[1:-1]  # member m of x: nodes.searchsorted(x)
        #: nu of every (shape, member)
        self.waves = members.length * beta
        n_short = np.count_nonzero(short)
        self.series, self.exponential = n_short > 0, n_short < short.size
        columns = slice(0 if self.series else _POWERS, None if self.exponential else _POWERS)
        c = coefficients.transpose(2, 0, 1)  # (4, shapes, N)
        # d where short, c where not (and 0 for the other basis), times beta^q
        d = c * ((1.0 / (beta * reference)) ** _K * short)
        source = np.concatenate([d, c * ~short]) * beta**_ORDER  # (q, 8, shapes, N)
        table = source[_DERIVATIVE, _SOURCE[:, columns]] * _FACTOR[:, columns]
        #: (derivative q, basis function, row) coefficients
        self.table = table.reshape(4, -1, n_shapes * n)
        #: per row: left end [m], length [m], E I [N m^2], beta [1/m] on members of the
        #: transfer basis (else 0), -beta [1/m], -nu
        rows = np.empty((6, n_shapes, n))
        rows[:3] = np.array([chain.x[:-1], members.length, members.stiffness])[:, None]
        np.multiply(beta, short, out=rows[3])
        np.negative(beta, out=rows[4])
        np.negative(self.waves, out=rows[5])
        self.rows = rows.reshape(6, n_shapes * n)
        self.left, self.length = self.rows[0], self.rows[1]

    @classmethod
    def of(cls, shapes: list[ExactModeShape]) -> _EulerRows:
        """The rows of Euler-Bernoulli ``shapes`` of one chain."""
        return cls(shapes[0].chain, np.array([s.omega for s in shapes]),
                   np.array([s.coefficients for s in shapes]),
                   np.array([s.short for s in shapes]), np.array([s.reference for s in shapes]))

    def at(self, k: np.ndarray, derivatives: int) -> tuple[_Values, np.ndarray, np.ndarray]:
        """The first ``derivatives`` derivatives of w on rows ``k`` (one point per row) as
        a function of x' [m], and the rows' left ends [m] and lengths [m]."""
        left, length, _, series_beta, minus_beta, minus_nu = self.rows.take(k, axis=1)
        coefficients = self.table[:derivatives].take(k, axis=2)
        basis = np.empty(coefficients.shape[1:])
        series, exponential = self.series, self.exponential
        powers = basis[:_POWERS]
        powers[0] = 1.0
        waves = basis[-4:]

        def values(xi: np.ndarray, out: np.ndarray) -> object:
            if series:  # beta x' in every row, then its powers
                np.multiply(xi, series_beta, out=powers[1])
                powers[2:] = powers[1]
                np.multiply.accumulate(powers[1:], axis=0, out=powers[1:])
            if exponential:  # -beta x', then cos, -sin, exp(-beta x'), exp(-beta (l - x'))
                np.multiply(xi, minus_beta, out=waves[2])
                np.cos(waves[2], out=waves[0])
                np.sin(waves[2], out=waves[1])
                np.subtract(minus_nu, waves[2], out=waves[3])
                np.exp(waves[2:], out=waves[2:])
            # (with two points or more, each point's sum in the order of the basis)
            return np.einsum("qjp,jp->qp", coefficients, basis, out=out)

        return values, left, length

    def states(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        """(w, theta, M, V) of the first shape at ``x`` [m], each shaped like ``x``."""
        flat = x.ravel()
        if flat.size == 1:  # as two points: einsum adds up a single one in another order
            flat = np.repeat(flat, 2)
        k = self.nodes.searchsorted(flat)
        values, left, length = self.at(k, 4)
        xi = np.minimum(np.maximum(flat - left, 0.0), length)
        out = np.empty((4, len(flat)))
        values(xi, out)
        w, theta, curvature, third = out
        ei = self.rows[2, k]
        return tuple(v[: x.size].reshape(x.shape) for v in (w, theta, ei * curvature, ei * third))

    def deflection(self, k: np.ndarray, x: np.ndarray) -> np.ndarray:
        """w at ``x`` [m] on rows ``k`` (one point per row)."""
        values, left, _ = self.at(k, 1)
        out = np.empty((1, len(x)))
        values(x - left, out)
        w: np.ndarray = out[0]
        return w


class _OneByOne:
    """Rayleigh / Timoshenko shapes of one chain, evaluated shape by shape (rows as in
    `_EulerRows`)."""

    def __init__(self, shapes: list[ExactModeShape]) -> None:
        self.shapes = shapes
        chain = shapes[0].chain
        members = chain.members
        self.n = members.n
        #: the members' largest wavenumbers times length, (shapes, N)
        self.waves = np.array([members.waves(np.array([s._trial]))[:, 0] for s in shapes])
        self.left = np.tile(chain.x[:-1], len(shapes))
        self.length = np.tile(members.length, len(shapes))

    def deflection(self, k: np.ndarray, x: np.ndarray) -> np.ndarray:
        """w at ``x`` [m] of the shapes of rows ``k``."""
        owner = k // self.n
        out = np.empty_like(x)
        for i in np.unique(owner):
            mine = owner == i
            out[mine] = self.shapes[i]._states(x[mine])[0]
        return out

    def at(self, k: np.ndarray, derivatives: int) -> tuple[_Values, np.ndarray, np.ndarray]:
        """(w, w', w'') (``derivatives`` = 3) on rows ``k`` as a function of x' [m] from
        the members' left ends, w' = psi + Q / kGA, w'' = M / EI - rho A omega^2 w / kGA
        (loaded: `ExactModeShape._loaded_curvature`); and the left ends and lengths."""
        assert derivatives == 3
        members = self.shapes[0].chain.members
        shear = members.shear
        assert shear is not None
        owner, m = np.divmod(k, self.n)
        left = self.left[k]
        mine = [(self.shapes[i], owner == i) for i in np.unique(owner)]

        def values(xi: np.ndarray, out: np.ndarray) -> object:
            x = left + xi
            for shape, here in mine:
                mh = m[here]
                w, theta, moment, v = shape._states(x[here])
                bending = moment / members.stiffness[mh]
                if shape.chain.kind_members.loaded:
                    curvature = shape._loaded_curvature(mh, w, bending)
                else:
                    curvature = bending - members.mass[mh] * shape.omega**2 * w / shear[mh]
                out[:, here] = w, theta - v / shear[mh], curvature
            return out

        return values, left, self.length[k]


def _evenly(start: np.ndarray, length: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """``counts[m]`` evenly spaced points on member m, both ends included."""
    first = np.cumsum(counts) - counts
    left, size, pieces, offset = np.array([start, length, counts - 1, first]).repeat(counts, axis=1)
    out: np.ndarray = left + size * (np.arange(len(left)) - offset) / pieces
    return out


def _spread(
    start: np.ndarray, length: np.ndarray, counts: np.ndarray, unit: np.ndarray
) -> np.ndarray:
    """``counts[m]`` equal pieces of member m, each holding the points ``unit`` (in [0, 1])
    scaled to it."""
    member = np.repeat(np.arange(len(start)), counts)
    piece = np.arange(member.size) - np.repeat(np.cumsum(counts) - counts, counts)
    left = start[member] + length[member] * piece / counts[member]
    h = (length / counts)[member]
    return np.asarray((left[:, None] + h[:, None] * unit[None, :]).ravel())


def _quadrature(chain: MemberChain, omega: float) -> tuple[np.ndarray, np.ndarray]:
    """Composite Gauss-Legendre points [m] and weights [kg] for int rho A f dx."""
    members = chain.members
    if members.timoshenko:
        nu = members.waves(np.array([omega]))[:, 0]
    else:
        nu = members.length * (members.mass / members.stiffness * omega**2) ** 0.25
    panels = np.maximum(1, np.ceil(nu / 2.0).astype(int))
    x = _spread(chain.x[:-1], members.length, panels, 0.5 * (_GAUSS_X + 1.0))
    h = np.repeat(members.length / panels * members.mass, panels)
    w = (0.5 * h[:, None] * _GAUSS_W[None, :]).ravel()
    return x, w


def mass_gram(shapes: list[ExactModeShape]) -> np.ndarray:
    """Kinetic-energy inner products of raw shapes (same chain, close omegas) [kg]."""
    chain = shapes[0].chain
    omega = max(s._trial for s in shapes)
    x, weight = _quadrature(chain, omega)
    nodes = chain.x
    along = [s._states(x) for s in shapes]
    w = np.array([st[0] for st in along])
    states = [s._states(nodes) for s in shapes]
    wn = np.array([st[0] for st in states])
    tn = np.array([st[1] for st in states])
    gram = (w * weight) @ w.T
    gram += (wn * chain.mass) @ wn.T + (tn * chain.inertia) @ tn.T
    if chain.members.rotary is not None:  # rho I psi^2 (Rayleigh, Timoshenko)
        rotary = chain.members.rotary / chain.members.mass
        member = np.clip(np.searchsorted(chain.x, x, side="left") - 1, 0, chain.members.n - 1)
        psi = np.array([st[1] for st in along])
        gram += (psi * weight * rotary[member]) @ psi.T
    return np.asarray(gram)
