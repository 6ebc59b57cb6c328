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
])[..., None]
_K = np.arange(4.0)[:, None, None]  # k (also q), as (4, 1, 1)
#: entry _SOURCE[q, j] of (d, c) times beta^q, as entry q * 8 + _SOURCE[q, j] of those
#: products (`_EulerRows`)
_PRODUCT = _DERIVATIVE * 8 + _SOURCE
#: the peaks (`_search`: index of the sample - 1) of a shape's last sample, the next
#: shape's first, from the shape's last sample
_SHAPE_ENDS = np.array([[1], [0]])
#: by where a sample is in its member (`_evenly`: 0 inside, 1 first, 2 last), for a sampled
#: peak (`_search`): the offsets of the samples whose midpoints with it start Newton, at
#: other x (inside a member: itself), the starts kept (inside: the first), their number
_NEIGHBOURS = np.array([[0, -2, -1], [1, 1, 2]])
_KEPT = np.array([[True, True, True], [False, True, True]])
_STARTS = np.array([1, 2, 2])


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
    x, w = found.x[found.order], found.w[found.order]
    out = []
    for j in range(len(shapes)):
        a, b = (0 if j == 0 else samples[j - 1]), samples[j]
        c, d = (0 if j == 0 else extrema[j - 1]), extrema[j]
        out.append((np.concatenate([found.sample_x[a:b], x[c:d]]),
                    np.concatenate([found.sample_w[a:b], w[c:d]])))
    return out


#: samples of one peak search at most (`prime_peaks` splits the shapes into searches of
#: this size: the search keeps some 30 numbers a sample, 50 MB at this size), for more
#: than `PEAK_SHAPES` shapes (fewer are searched at once, as one design's few modes)
PEAK_BATCH = 200_000
PEAK_SHAPES = 64


def _peak_batches(shapes: list[ExactModeShape]) -> list[list[ExactModeShape]]:
    """Consecutive groups of ``shapes`` whose samples (`_search`) add up to at most
    `PEAK_BATCH` (a shape with more is a group of its own)."""
    members = shapes[0].chain.members
    waves = members.waves(np.array([s._trial for s in shapes]))  # (members, shapes)
    counts = np.maximum(3, np.ceil(waves * _SAMPLES_PER_RADIAN) + 2).sum(axis=0).tolist()
    batches: list[list[ExactModeShape]] = [[]]
    total = 0.0
    for shape, count in zip(shapes, counts, strict=True):
        if batches[-1] and total + count > PEAK_BATCH:
            batches.append([])
            total = 0.0
        batches[-1].append(shape)
        total += count
    return batches


def prime_peaks(shapes: list[ExactModeShape]) -> None:
    """Prime the ``"max"`` normalization of shapes of one chain from one search: every
    shape's `ModeShape._peak` (Euler-Bernoulli), or its ``_peaks`` (Rayleigh and
    Timoshenko, whose `ExactModeShape._samples` looks at psi too).

    More than `PEAK_SHAPES` shapes are searched in batches of `PEAK_BATCH` samples (what
    a shape finds does not depend on the others searched with it).
    """
    if len(shapes) > PEAK_SHAPES:
        batches = _peak_batches(shapes)
        if len(batches) > 1:
            for batch in batches:
                prime_peaks(batch)
            return
    if shapes[0].chain.kind_members.timoshenko:
        for shape, peaks in zip(shapes, find_peaks(shapes), strict=True):
            shape.__dict__["_peaks"] = peaks  # where the cached_property keeps its value
        return
    found = _search(shapes)
    # the values of `find_peaks`, grouped otherwise but each shape's in the same order
    largest = largest_excursions(np.concatenate([found.sample_w, found.w[found.order]]),
                                 np.concatenate([found.sample_shape, found.shape]), len(shapes))
    for shape, peak in zip(shapes, largest.tolist(), strict=True):
        shape.__dict__["_largest"] = peak


class _Found(NamedTuple):
    """What `_search` finds: the samples of all shapes (grouped by shape, ascending x),
    then the extrema (grouped by shape; ``order`` puts them in ascending x as well):
    points [m], raw w, shape."""

    sample_x: np.ndarray
    sample_w: np.ndarray
    sample_shape: np.ndarray
    x: np.ndarray
    w: np.ndarray
    shape: np.ndarray
    order: np.ndarray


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
    nodes = chain.x[1:-1]  # member m of x: nodes.searchsorted(x)
    points: _EulerRows | _OneByOne
    if chain.kind_members.timoshenko:
        points = _OneByOne(shapes)
    else:
        points = shapes[0]._rows if n_shapes == 1 else _EulerRows.of(shapes, 3)
    counts = np.maximum(3, np.ceil(points.waves * _SAMPLES_PER_RADIAN).astype(int) + 2)
    xs, index, last, pieces, place = _evenly(points.left, points.length, counts.ravel())
    shape_of = last[n - 1 :: n].searchsorted(index)
    w = points.deflection(shape_of * n + nodes.searchsorted(xs), xs)
    size = np.abs(w)
    # sampled extrema: samples at least as large as both neighbours, not the first or
    # last of a shape (peak i is sample i + 1)
    peak = size[1:-1] >= np.maximum(size[:-2], size[2:])
    peak[last[n - 1 : -1 : n] - _SHAPE_ENDS] = False
    top = peak.nonzero()[0] + 1  # grouped by shape
    owner = shape_of[top]
    # those within `_CANDIDATE` of the shape's largest (a sample is within a sixteenth
    # of a wave of its extremum, so at least cos(pi / 16) = 0.98 of it)
    largest = np.zeros(n_shapes)
    at_top = size[top]
    np.maximum.at(largest, owner, at_top)
    keep = at_top >= _CANDIDATE * largest[owner]
    if np.count_nonzero(keep) < len(keep):
        top, owner = top[keep], owner[keep]
    # Newton from a sampled peak inside its member (the extremum lies between its
    # neighbours), else from both sides of it (a peak sampled at a node may lie in either
    # member next to it), still grouped by shape
    where = place[top]
    if not np.count_nonzero(where):
        starts = xs[top]
    else:  # the midpoints to the neighbouring samples at other x (a node's two samples
        # are one point: the members on either side of it); inside a member, the
        # sample, as the midpoint of it and itself
        near = xs[top + _NEIGHBOURS[:, where]]
        sides = (near + xs[top]) / 2
        starts, owner = sides.T[_KEPT[:, where].T], owner.repeat(_STARTS[where])
    x, w_x = _newton(points, nodes, n, n_shapes, owner, starts, pieces)
    order = np.lexsort((x, owner))  # (owner stays sorted)
    return _Found(xs, w, shape_of, x, w_x, owner, order)


def _newton(
    points: _EulerRows | _OneByOne,
    nodes: np.ndarray,
    n: int,
    n_shapes: int,
    owner: np.ndarray,
    x: np.ndarray,
    pieces: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Newton's method on w' = 0 from ``x`` [m] (points of shapes ``owner``, on a chain
    of ``n`` members with inner ``nodes`` [m]), each point held in the member it starts
    in; every row's sample spacing is its length over ``pieces``.

    A start lies within a spacing of the extremum it looks for (a first Newton step of
    at most 1.05 spacings at 8 samples per half wave); a point whose step is longer than
    1.5 spacings (or infinite: w'' = 0) has none near it and stays where it is (its
    deflection, a value of the shape, still counts).

    A shape's points end at the first step at which none of them moves by more than
    `_CONVERGED` of its member: the points before that step, w there equal to w at the
    extremum to (_CONVERGED nu)^2, relative; else after `_NEWTON_STEPS` steps. Returns
    the points [m] and the raw deflection there.
    """
    count = len(x)
    if count == 0:
        return x, x
    if count == 1:  # as two points: einsum adds up a single one in another order
        found_x, found_w = _newton(points, nodes, n, n_shapes, owner.repeat(2), x.repeat(2),
                                   pieces)
        return found_x[:1], found_w[:1]
    k = owner * n + nodes.searchsorted(x, side="right")
    at, left, length = points.at(k, 3)
    tolerance = _CONVERGED * length
    reach = 1.5 * (length / pieces[k])
    zero = np.zeros(count)
    xis = np.empty((_NEWTON_STEPS + 1, count))  # iterates, from the member's left end
    seen = np.empty((_NEWTON_STEPS + 1, 3, count))  # w, w', w'' there
    xi = np.subtract(x, left, out=xis[0])
    with np.errstate(divide="ignore", invalid="ignore"):
        for t in range(_NEWTON_STEPS):
            state, moved = seen[t], xis[t + 1]
            at(xi, state)
            step = state[1] / state[2]
            moved[...] = xi  # (stays there after a step beyond reach, or infinite)
            np.subtract(xi, step, out=moved, where=np.abs(step) <= reach)
            np.minimum(np.maximum(moved, zero, out=moved), length, out=moved)
            if t > 2 or t == _NEWTON_STEPS - 1:  # which points moved, at every step yet
                moving = np.abs(xis[1 : t + 2] - xis[: t + 1]) > tolerance
                if not np.count_nonzero(moving[t]):
                    break
            xi = moved
        else:  # (w at the last iterate)
            at(xi, seen[_NEWTON_STEPS])
    # the first step at which none of a shape's points moves (else the last iterate)
    steps = len(moving)
    still = np.zeros((steps + 1, n_shapes), dtype=bool)  # any of the shape's points
    np.matmul(moving, owner[:, None] == np.arange(n_shapes), out=still[:steps])
    last, index = still.argmin(axis=0)[owner], np.arange(count)
    return left + xis[last, index], seen[last, 0, index]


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
        squared: np.ndarray,
        coefficients: np.ndarray,
        short: np.ndarray,
        reference: np.ndarray,
        derivatives: int = 4,
    ) -> None:
        """Rows of shapes of squared frequencies omega^2 [rad^2/s^2] (shapes,), their
        members' ``coefficients`` (shapes, N, 4), basis (``short``: 1.0 where the transfer
        basis, else 0.0) and scales s [m] (``reference``), each (shapes, N); the table of
        the first ``derivatives`` derivatives of w."""
        members = chain.members
        n_shapes, n = short.shape
        size = n_shapes * n
        b4 = (members.mass / members.stiffness) * squared[:, None]  # (shapes, N)
        beta = np.sqrt(np.sqrt(b4))
        self.chain = chain
        #: nu of every (shape, member)
        self.waves = members.length * beta
        n_short = int(np.count_nonzero(short))  # (a Python int: fast to compare)
        self.series, self.exponential = n_short > 0, n_short < short.size
        columns = slice(0 if self.series else _POWERS, None if self.exponential else _POWERS)
        #: per row: left end [m], length [m], -nu, beta [1/m] on members of the transfer
        #: basis (else 0), -beta [1/m], and with 4 derivatives E I [N m^2]
        rows = np.empty((5 + (derivatives == 4), n_shapes, n))
        rows[0] = chain.x[:-1]
        rows[1] = members.length
        np.negative(self.waves, out=rows[2])
        np.multiply(beta, short, out=rows[3])
        np.negative(beta, out=rows[4])
        if derivatives == 4:
            rows[5] = members.stiffness
        self.rows = rows.reshape(-1, size)
        self.left, self.length = self.rows[0], self.rows[1]
        # d where short, c where not (and 0 for the other basis), (basis, shape, member)
        source = np.empty((2, 4, n_shapes, n))
        np.power(1.0 / (beta * reference), _K, out=source[0])
        np.multiply(source[0], short, out=source[0])
        np.subtract(1.0, short, out=source[1])
        np.multiply(source, coefficients.transpose(2, 0, 1), out=source)
        #: (derivative q, basis function, row) coefficients: times beta^q, the factor
        product = source.reshape(1, 8, size) * beta.reshape(size) ** _K[:derivatives]
        table = product.reshape(-1, size).take(_PRODUCT[:derivatives, columns], axis=0)
        np.multiply(table, _FACTOR[:derivatives, columns], out=table)
        self.table = table

    @classmethod
    def of(cls, shapes: list[ExactModeShape], derivatives: int = 4) -> _EulerRows:
        """The rows of Euler-Bernoulli ``shapes`` of one chain, with the first
        ``derivatives`` derivatives of w."""
        # the scales s, then 1.0 where the transfer basis, 0.0 where not
        scales = np.array([*(s.reference for s in shapes), *(s.short for s in shapes)])
        n_shapes = len(shapes)
        return cls(shapes[0].chain, np.array([s.omega * s.omega for s in shapes]),
                   np.array([s.coefficients for s in shapes]), scales[n_shapes:],
                   scales[:n_shapes], derivatives)

    def at(self, k: np.ndarray, derivatives: int) -> tuple[_Values, np.ndarray, np.ndarray]:
        """The first ``derivatives`` derivatives of w on rows ``k`` (one point per row) as
        a function of x' [m], and the rows' left ends [m] and lengths [m] (``derivatives``
        at most those of the `table`)."""
        rows = self.rows.take(k, axis=1)
        left, length, minus_nu = rows[0], rows[1], rows[2]
        series_beta, minus_beta = rows[3], rows[4]
        coefficients = self.table[:derivatives].take(k, axis=2)
        basis = np.empty(coefficients.shape[1:])
        basis[0] = 1.0  # (beta x')^0; without powers, the slot of cos
        powers = basis[1:_POWERS]
        scaled = np.empty(len(k))  # beta x', then `spread`: it as every row, for the powers
        spread = np.ndarray((_POWERS - 1, len(k)), buffer=scaled, strides=(0, scaled.itemsize))
        cos, minus_sin, decay, growth = basis[-4], basis[-3], basis[-2], basis[-1]
        exponentials = basis[-2:]
        series, exponential = self.series, self.exponential

        def values(xi: np.ndarray, out: np.ndarray) -> object:
            if series:  # (beta x')^j
                np.multiply(xi, series_beta, out=scaled)
                np.multiply.accumulate(spread, axis=0, out=powers)
            if exponential:  # cos, -sin, exp(-beta x'), exp(-beta (l - x')) from -beta x'
                np.multiply(xi, minus_beta, out=decay)
                np.cos(decay, out=cos)
                np.sin(decay, out=minus_sin)
                np.subtract(minus_nu, decay, out=growth)
                np.exp(exponentials, out=exponentials)
            # (with two points or more, each point's sum in the order of the basis)
            return np.einsum("qjp,jp->qp", coefficients, basis, out=out)

        return values, left, length

    def states(self, x: np.ndarray) -> tuple[np.ndarray, ...]:
        """(w, theta, M, V) of the first shape at ``x`` [m], each shaped like ``x``."""
        flat = x.ravel()
        if flat.size == 1:  # as two points: einsum adds up a single one in another order
            flat = np.repeat(flat, 2)
        k = self.chain.x[1:-1].searchsorted(flat)
        values, left, length = self.at(k, 4)
        xi = np.minimum(np.maximum(flat - left, 0.0), length)
        out = np.empty((4, len(flat)))
        values(xi, out)
        w, theta, curvature, third = out
        ei = self.rows[5, k]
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


def _evenly(
    start: np.ndarray, length: np.ndarray, counts: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``counts[m]`` (at least 2) evenly spaced points on member m, both ends included.

    Returns the points, their index, the index of every member's last point, every
    member's ``counts - 1``, and where each point is in its member: 0 inside, 1 first,
    2 last.
    """
    last = np.add.accumulate(counts) - 1
    pieces = counts - 1
    first = last - pieces
    rows = np.array([start, length, pieces, first]).repeat(counts, axis=1)
    index = np.arange(rows.shape[1])
    out = rows[0] + rows[1] * (index - rows[3]) / rows[2]
    place = np.zeros(len(index), dtype=int)
    place[first] = 1
    place[last] = 2
    return out, index, last, pieces, place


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
