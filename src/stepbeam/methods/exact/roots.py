"""Guaranteed roots: bisection on the Wittrick-Williams count, then the determinant.

Every requested mode k gets a bracket [lo, hi] with J(lo) < k <= J(hi) (J the count of
natural frequencies below omega, with multiplicity). All brackets are bisected together,
one vectorised sweep per round, every evaluated omega tightening every bracket it falls
into. A bracket holding exactly one root (J(lo) = k - 1, J(hi) = k) is refined on the
determinant of the multiple-shooting system (`.shoot`), which is continuous, pole-free
and changes sign there; all such modes at once: a few modes in three rounds of
interpolation (`refine`), many by Brent's method (inverse quadratic interpolation
safeguarded by bisection, `brent`). A bracket that shrinks to the
tolerance still holding several roots is a repeated root (or roots closer than the
tolerance): every mode in it gets its midpoint. Finally every root's mode number is
confirmed by the count on both sides of it: by its isolating bracket where that is clear
of the root, else by a count at omega (1 -+ d).

References
----------
W. H. Wittrick, F. W. Williams, A general algorithm for computing natural frequencies of
elastic structures, Q. J. Mech. Appl. Math. 24 (1971) 263-284.
R. P. Brent, Algorithms for Minimization without Derivatives, Prentice-Hall, 1973, ch. 4.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ...errors import SolverError
from .shoot import log_det, refinement_mask
from .sweep import MemberChain, SweepResult, count_trials

__all__ = ["Roots", "bisect", "bracket_values", "brent", "find_roots", "refine"]

_MAX_ROUNDS = 400
_MAX_ITERATIONS = 100
_EPS = float(np.finfo(float).eps)
_JITTER = 0.3819660112501051  # keeps grid points off "round" frequencies of uniform beams
#: the count is checked at omega (1 -+ d) for every root (or the ends of its final
#: bracket, if wider), d from this (1e-10 on lambda) up to 1e-6 or a quarter of the gap
#: to the next root
VERIFY = 2e-10
#: where the count does not confirm a root at d, it is taken again at these d (relative,
#: at most a quarter of the gap to the neighbouring roots), where exactly the root's group
#: must lie between
RECHECK = (1e-5, 1e-4, 1e-3)
#: a count whose best twisted path amplifies rounding by more than this over eps (no
#: path keeps a digit of the pivots' inertia) does not confirm the mode number
UNRESOLVED = 0.1


@dataclass
class Roots:
    """Roots k = first..last of the count, and how they were found."""

    omega: np.ndarray  # rad/s
    lower: np.ndarray  # final brackets [rad/s]
    upper: np.ndarray
    multiplicity: np.ndarray  # roots in the final bracket of each mode (1 unless repeated)
    refined: np.ndarray  # bool: finished on the determinant (else by bisection alone)
    evaluations: int = 0  # count evaluations (trial frequencies)
    determinants: int = 0  # determinant evaluations of the refinement
    sweeps: int = 0
    unverified: list[int] = field(default_factory=list)  # modes failing the final check
    #: A(omega) of each mode as a full matrix, where the last round left it at hand
    #: (`_systems_at_roots`), in the basis ``bases[:, mode]``; else None
    systems: list[np.ndarray | None] | None = None
    #: the refinement's basis of each mode (`.shoot.refinement_mask`, (kinds, n)), if known
    bases: np.ndarray | None = None


class _Samples:
    """Evaluated trial frequencies, kept sorted, with their counts."""

    def __init__(self, chain: MemberChain, n_zero: int) -> None:
        self.chain = chain
        self.x = np.zeros(1)
        self.count = np.array([n_zero], dtype=np.int64)
        self.rating = np.ones(1)  # the count's rating (`.sweep.SweepResult.rating`)
        self.evaluations = 0
        self.sweeps = 0
        # the last `_ends` (its k, and its result) until the samples change
        self._last: tuple[np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]] | None = None

    def add(self, x: np.ndarray) -> np.ndarray:
        """Count at the trials ``x`` (one sweep) and keep them as samples; returns the
        counts."""
        result = self.count_at(x)
        self.insert(x, result.count, result.rating)
        return result.count

    def count_at(self, x: np.ndarray) -> SweepResult:
        """The count at the trials ``x`` (one sweep), not kept as samples."""
        self.evaluations += len(x)
        self.sweeps += 1
        return count_trials(self.chain, x)

    def insert(self, x: np.ndarray, counts: np.ndarray, rating: np.ndarray | None = None) -> None:
        """Keep trials ``x`` already counted (``counts``, ``rating``) as samples."""
        xs = np.concatenate((self.x, x))
        order = np.argsort(xs, kind="stable")
        self.x = xs[order]
        self.count = np.concatenate((self.count, counts))[order]
        rated = np.ones(len(x)) if rating is None else rating
        self.rating = np.concatenate((self.rating, rated))[order]
        self._last = None

    def _ends(self, k: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Sample indices of the tightest bracket of each k, and the running max count."""
        last = self._last
        if last is not None and last[0] is k:  # the same modes, the same samples
            return last[1]
        mono = np.maximum.accumulate(self.count)
        hi = np.searchsorted(mono, k, side="left")
        ends = (hi - 1, hi, mono)
        self._last = (k, ends)
        return ends

    def brackets(self, k: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The tightest bracket [x_lo, x_hi] of each k and the counts at its ends."""
        lo, hi, mono = self._ends(k)
        return self.x[lo], self.x[hi], mono[lo], mono[hi]

    def end_rating(self, k: np.ndarray) -> np.ndarray:
        """The worse rating of the counts at the ends of each k's tightest bracket."""
        lo, hi, _ = self._ends(k)
        return np.asarray(np.maximum(self.rating[lo], self.rating[hi]))

    def bisect(self, k: np.ndarray, tolerance: float, isolate: bool) -> np.ndarray:
        """Bisect until every bracket is narrow (or, with ``isolate``, holds one root).

        A bracket that stops shrinking (rounding) also ends.
        Returns a bool array: True where the bracket isolates its root.
        """
        isolated = bisect(
            lambda: self.brackets(k),
            lambda todo, mid: self.add(np.unique(mid[todo])),
            k, tolerance, isolate,
        )
        if isolated is None:
            raise SolverError("exact: bisection on the Wittrick-Williams count did not converge")
        return isolated


Brackets = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def bisect(
    brackets: Callable[[], Brackets],
    add: Callable[[np.ndarray, np.ndarray], object],
    k: np.ndarray,
    tolerance: float,
    isolate: bool,
    active: Callable[[], np.ndarray | bool] = lambda: True,
) -> np.ndarray | None:
    """Bisection rounds on the count, for the brackets of any array of modes ``k``.

    ``brackets()`` gives the current brackets' ends and counts (`_Samples.brackets`),
    ``add(todo, mid)`` counts the midpoints (in sqrt(omega)) ``mid[todo]`` of the
    brackets still open; ``active()`` masks the brackets to work on. Returns where the
    brackets isolate their root, or None after `_MAX_ROUNDS` rounds.
    """
    stuck = np.zeros(k.shape, dtype=bool)
    width: np.ndarray | float = np.inf
    below = k - 1
    for _ in range(_MAX_ROUNDS):
        x_lo, x_hi, c_lo, c_hi = brackets()
        isolated = (c_lo == below) & (c_hi == k) & (x_lo > 0)
        span = x_hi - x_lo
        stuck |= span >= width
        width = span
        todo = ~((span <= tolerance * x_hi) | stuck)  # neither narrow nor stuck
        if isolate:
            todo &= ~isolated
        todo &= active()
        if not np.count_nonzero(todo):
            return np.asarray(isolated)
        add(todo, (0.5 * (np.sqrt(x_lo) + np.sqrt(x_hi))) ** 2)
    return None


def _groups(omega: np.ndarray, k: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """For each root: first and last k of its group of equal roots (each within 1e-9
    relative of the one below it), and the relative gap to the nearest root outside the
    group (inf if none).

    In Python floats (the same IEEE operations as numpy's, without its per-call cost on
    a few roots), a division by zero giving numpy's inf or NaN.
    """
    w = omega.tolist()
    n = len(w)
    starts = [0] + [i for i in range(1, n) if not w[i] <= w[i - 1] * (1.0 + 1e-9)]
    ends = [s - 1 for s in starts[1:]] + [n - 1]
    ks = k.tolist()
    first: list[int] = []
    last: list[int] = []
    gap: list[float] = []
    for s, e in zip(starts, ends, strict=True):
        below = 1.0 - _quotient(w[s - 1], w[s]) if s > 0 else np.inf
        above = _quotient(w[e + 1], w[s]) - 1.0 if e < n - 1 else np.inf
        size = e - s + 1
        first += [ks[s]] * size
        last += [ks[e]] * size
        gap += [below if below != below or below <= above else above] * size  # np.minimum
    return np.array(first, dtype=k.dtype), np.array(last, dtype=k.dtype), np.array(gap)


def _quotient(a: float, b: float) -> float:
    """a / b, with numpy's inf or NaN where b is zero."""
    try:
        return a / b
    except ZeroDivisionError:
        return np.nan if a == 0.0 or a != a else np.copysign(np.inf, a) * np.copysign(1.0, b)


def _weyl_upper(chain: MemberChain, n: int) -> float:
    """omega with about n + a few natural frequencies below it (Weyl: sum nu / pi ~ n);
    for a buckling chain the load factor with about n + 2 buckling loads below it."""
    if chain.members.buckling:
        from .buckling import weyl_load

        return weyl_load(chain, n)
    m = chain.members
    per_sqrt_omega = float(np.sum(m.length * (m.mass / m.stiffness) ** 0.25))
    target = np.pi * (n + 2 + int(np.count_nonzero(~chain.free)))
    return float((target / per_sqrt_omega) ** 2)


def _grid(upper: float, last: int) -> np.ndarray:
    """2 last + 7 trials below ``upper``, uniform in sqrt(omega), off round values."""
    points = 2 * last + 8
    grid: np.ndarray = (np.sqrt(upper) * (np.arange(points - 1) + _JITTER) / points) ** 2
    return grid


LogDet = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]


def bracket_values(
    la: np.ndarray, sa: np.ndarray, lb: np.ndarray, sb: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The determinant at both ends of each bracket, scaled to a common reference.

    ``la, sa`` (``lb, sb``) are log |det| and its sign at the lower (upper) ends. Returns
    the reference log ``ref`` and the scaled values ``fa``, ``fb`` (``sign exp(log -
    ref)``), and whether they change sign (finite, of opposite signs).
    """
    ref = np.maximum(la, lb)
    fa = sa * np.exp(la - ref)
    fb = sb * np.exp(lb - ref)
    changes = (fa * fb < 0) & np.isfinite(fa) & np.isfinite(fb)
    return ref, fa, fb, changes


def brent(
    a: np.ndarray,
    b: np.ndarray,
    fa: np.ndarray,
    fb: np.ndarray,
    ref: np.ndarray,
    changes: np.ndarray,
    tolerance: float,
    evaluate: LogDet,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """Brent's method (Numerical Recipes' zbrent) on many brackets at once.

    Parameters
    ----------
    a, b : ndarray
        Bracket ends [rad/s] with scaled determinant values ``fa``, ``fb`` (see
        `bracket_values`; ``ref`` their reference log).
    changes : ndarray of bool
        The brackets to refine (the others are left as they are).
    tolerance : float
        Relative accuracy asked on omega.
    evaluate : callable
        ``evaluate(x, index)``: log |det| and its sign at trials ``x`` of brackets
        ``index``.

    Returns
    -------
    root : ndarray
        The secant of the final bracket [b, c] (the determinant is linear there to
        rounding; it is as good as the best iterate b, or better), or b where the
        determinant is zero; ``b`` as given where ``changes`` is False.
    lower, upper : ndarray
        The final bracket (a zero determinant brackets its root by itself).
    evaluations : int
        Determinant evaluations (trials).
    """
    a, b, fa, fb = a.copy(), b.copy(), fa.copy(), fb.copy()
    c, fc = a.copy(), fa.copy()
    evaluations = 0
    d = b - a
    e = d.copy()
    active = changes.copy()
    scale = 2.0 * _EPS
    quarter = 0.25 * tolerance
    for _ in range(_MAX_ITERATIONS):
        flip = fb * fc > 0
        if flip.any():
            c, fc = np.where(flip, a, c), np.where(flip, fa, fc)
            d = np.where(flip, b - a, d)
            e = np.where(flip, d, e)
        swap = np.abs(fc) < np.abs(fb)
        if swap.any():
            a, fa = np.where(swap, b, a), np.where(swap, fb, fa)
            b, c = np.where(swap, c, b), np.where(swap, a, c)
            fb, fc = np.where(swap, fc, fb), np.where(swap, fa, fc)
        size = np.abs(b)
        tol1 = scale * size + quarter * size
        xm = 0.5 * (c - b)
        active &= (np.abs(xm) > tol1) & (fb != 0.0)
        if not active.any():
            break
        with np.errstate(invalid="ignore", divide="ignore"):
            s_ = fb / fa
            q_ = fa / fc
            r_ = fb / fc
            secant = a == c
            p = s_ * (2.0 * xm * q_ * (q_ - r_) - (b - a) * (r_ - 1.0))
            if secant.any():
                p = np.where(secant, 2.0 * xm * s_, p)
                q = np.where(secant, 1.0 - s_, (q_ - 1.0) * (r_ - 1.0) * (s_ - 1.0))
            else:
                q = (q_ - 1.0) * (r_ - 1.0) * (s_ - 1.0)
            q = np.where(p > 0, -q, q)
            p = np.abs(p)
            bound = np.minimum(3.0 * xm * q - np.abs(tol1 * q), np.abs(e * q))
            accept = (np.abs(e) >= tol1) & (np.abs(fa) > np.abs(fb)) & (2.0 * p < bound)
            step = np.where(accept, p / q, xm)
        e = np.where(accept, d, xm)
        d = np.where(np.isfinite(step), step, xm)
        a, fa = b, fb
        moved = np.where(np.abs(d) > tol1, b + d, b + np.sign(xm) * tol1)
        b = np.where(active, moved, b)
        act = np.flatnonzero(active)
        lx, sx = evaluate(b[act], act)
        evaluations += len(act)
        fb = fb.copy()
        fb[act] = sx * np.exp(np.clip(lx - ref[act], -700.0, 700.0))
    flip = fb * fc > 0  # the last step's bracket, as at the top of the loop
    c, fc = np.where(flip, a, c), np.where(flip, fa, fc)
    with np.errstate(invalid="ignore", divide="ignore"):
        secant = b - fb * (c - b) / (fc - fb)
    inside = np.isfinite(secant) & (secant >= np.minimum(b, c)) & (secant <= np.maximum(b, c))
    root = np.where(changes & inside & (fb != 0.0), secant, b)
    c = np.where(fb == 0.0, b, c)
    return root, np.minimum(b, c), np.maximum(b, c), evaluations


#: the degree of the first interpolant of every bracket's determinant (Chebyshev, on
#: the bracket's Chebyshev-Lobatto points: its ends and DEGREE - 1 points inside)
DEGREE = 8
#: the second round's points: the first estimate times 1 -+ this, and the estimate
SPREAD = 1e-6
#: `find_roots` refines up to this many brackets by `refine` (fewest calls: one design's
#: few modes), more by `brent` (fewest trials: many modes; the batch of many designs)
ROUNDS_BRACKETS = 16


def _lobatto(n: int) -> tuple[np.ndarray, np.ndarray]:
    """The Lobatto points s_j = -cos(pi j / n) of [-1, 1] and the matrix taking values
    there to Chebyshev coefficients."""
    s = -np.cos(np.pi * np.arange(n + 1) / n)
    t = np.cos(np.outer(np.arange(n + 1), np.arccos(s)))  # T_k(s_j)
    weight = np.ones(n + 1)
    weight[[0, -1]] = 0.5
    to_coefficients = 2.0 / n * t * weight
    to_coefficients[[0, -1]] *= 0.5
    return s, to_coefficients


_NODES, _TO_COEFFICIENTS = _lobatto(DEGREE)
_ORDERS = np.arange(DEGREE + 1.0)
#: Newton steps on the interpolant, from the secant of the samples' sub-bracket
_NEWTON = 4


#: the Lobatto points' places in [0, 1]
_FRACTIONS = (_NODES + 1.0) * 0.5


def lobatto_points(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The `DEGREE` + 1 Chebyshev-Lobatto points of every bracket [a, b], (m, DEGREE + 1),
    ends exactly a and b."""
    x: np.ndarray = a[:, None] + (b - a)[:, None] * _FRACTIONS
    x[:, 0], x[:, -1] = a, b
    return x


def _interpolant_root(
    values: np.ndarray, lo: np.ndarray, hi: np.ndarray,
    ends: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """The root in [lo, hi] (of s) of every row's Chebyshev interpolant of ``values``
    (at `_NODES`; [lo, hi] two neighbouring nodes where the values change sign): Newton's
    method on the interpolant from the secant of the two nodes' values, kept in [lo, hi];
    NaN where it does not settle there. ``ends``: the values at lo and hi, if known to
    be finite and of opposite signs."""
    c = np.add.reduce(values[:, None, :] * _TO_COEFFICIENTS, axis=2)  # (k, DEGREE + 1)
    if ends is None:
        rows = np.arange(len(c))
        first = np.searchsorted(_NODES, lo)
        f_lo, f_hi = values[rows, first], values[rows, np.minimum(first + 1, DEGREE)]
        s = _secant(lo, hi, f_lo, f_hi)
    else:
        s = _secant(lo, hi, *ends, changes=True)
    oc = _ORDERS * c
    with np.errstate(invalid="ignore", divide="ignore"):
        for _ in range(_NEWTON):
            theta = np.arccos(s)
            k_theta = theta[:, None] * _ORDERS
            p = np.add.reduce(np.cos(k_theta) * c, axis=1)
            sines = np.sin(k_theta)  # (column 1: sin theta itself, order 1)
            dp = np.add.reduce(sines * oc, axis=1) / sines[:, 1]
            step = p / dp
            s = np.minimum(np.maximum(s - step, lo), hi)
    # the last step's size bounds the error before it; after it, about its square
    settled = np.isfinite(s) & (np.abs(step) <= 1e-3 * (hi - lo))
    return np.where(settled, s, np.nan)


def _secant(
    lo: np.ndarray, hi: np.ndarray, flo: np.ndarray, fhi: np.ndarray, changes: bool = False
) -> np.ndarray:
    """The secant root of brackets [lo, hi] (their midpoints where it is not inside);
    ``changes``: the values are known finite and of opposite signs (nothing to divide by
    zero)."""
    if changes:
        x = lo - flo * (hi - lo) / (fhi - flo)
    else:
        with np.errstate(invalid="ignore", divide="ignore"):
            x = lo - flo * (hi - lo) / (fhi - flo)
    inside = np.isfinite(x) & (x >= lo) & (x <= hi)
    return np.asarray(x if _every(inside) else np.where(inside, x, 0.5 * (lo + hi)))


def _every(mask: np.ndarray) -> bool:
    """``mask.all()``, without its Python wrapper."""
    return bool(np.count_nonzero(mask) == mask.size)


#: the range of scaled log |det| taken to exp (0-d arrays: no Python float to convert)
_EXP_LOW, _EXP_HIGH = np.array(-700.0), np.array(700.0)


def _clamp(x: np.ndarray, lo: np.ndarray | float, hi: np.ndarray | float) -> np.ndarray:
    """``np.clip(x, lo, hi)`` (the same values), without its Python wrapper."""
    return np.asarray(np.minimum(np.maximum(x, lo), hi))


def refine(
    a: np.ndarray,
    b: np.ndarray,
    fa: np.ndarray,
    fb: np.ndarray,
    ref: np.ndarray,
    changes: np.ndarray,
    tolerance: float,
    evaluate: LogDet,
    known: tuple[np.ndarray, np.ndarray] | None = None,
    points: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """The root of the determinant in every bracket, in three rounds of evaluations.

    1. The determinant at the bracket's `DEGREE` - 1 inner Chebyshev-Lobatto points
       (`lobatto_points`): the root of their Chebyshev interpolant (ends included) in
       the sub-bracket where the samples change sign (typically 1e-6 .. 1e-4 relative).
    2. The determinant at that estimate and at it times 1 -+ `SPREAD`: their inverse
       quadratic interpolation (its error is about the cube of the first's).
    3. The determinant at the second estimate -+ Brent's ``tol1`` (2 eps + tolerance / 4
       of it): where it changes sign, the root is the secant of this final bracket, as
       `brent` ends.

    A bracket where a round fails (values not finite or zero, no sign change where one
    is expected) is finished by `brent` from its first round's sub-bracket, so every
    root is still found. Parameters and returns as `brent`, and ``known``: log |det| and
    signs at the first round's inner points, (m, DEGREE - 1), NaN logs where not known
    (e.g. taken with the ends). The rounds take DEGREE - 1 + 3 + 2 trials per bracket
    where Brent takes about 8, in three calls of ``evaluate`` (two with ``known``)
    instead of about eight. ``points``: the brackets' `lobatto_points`, if taken.
    """
    root, lower, upper = b.copy(), a.copy(), b.copy()
    act = changes.nonzero()[0]
    if not len(act):
        return root, lower, upper, 0
    evaluations = 0
    if len(act) == len(changes):  # every bracket (the usual case): no gathers
        ra, lo_a, hi_b, f_a, f_b = ref, a, b, fa, fb
    else:
        ra, lo_a, hi_b, f_a, f_b = ref[act], a[act], b[act], fa[act], fb[act]
        if known is not None:
            known = (known[0][act], known[1][act])
        if points is not None:
            points = points[act]
    ra_rows = ra[:, None]

    def values(x: np.ndarray, index: np.ndarray | None = None) -> np.ndarray:
        """Scaled determinant values at trials ``x`` (k, j) of brackets ``act[index]``
        (every bracket by default)."""
        nonlocal evaluations
        brackets, ref_rows = (act, ra_rows) if index is None else (act[index], ra[index][:, None])
        lx, sx = evaluate(x.ravel(), brackets.repeat(x.shape[1]))
        evaluations += x.size
        scaled = np.exp(_clamp(lx.reshape(x.shape) - ref_rows, _EXP_LOW, _EXP_HIGH))
        return np.asarray(sx.reshape(x.shape) * scaled)

    # round 1: the Chebyshev interpolant of every bracket
    x = lobatto_points(lo_a, hi_b) if points is None else points
    if known is None:
        inner = values(x[:, 1:-1])
    else:
        lx, sx = known
        inner = sx * np.exp(_clamp(lx - ra_rows, _EXP_LOW, _EXP_HIGH))
        unknown = np.isnan(lx)
        if np.count_nonzero(unknown):
            missing = np.logical_or.reduce(unknown, axis=1).nonzero()[0]
            inner[missing] = values(x[missing, 1:-1], missing)
    f = np.concatenate((f_a[:, None], inner, f_b[:, None]), axis=1)
    change = f[:, :-1] * f[:, 1:] < 0.0
    j = change.argmax(axis=1)
    # (change[row, j] is its first True, if any)
    ok = np.logical_or.reduce(change, axis=1) & np.logical_and.reduce(np.isfinite(f), axis=1)
    at = np.arange(len(act)) * (DEGREE + 1) + j  # (flat index of every row's j)
    lo, hi, flo, fhi = x.take(at), x.take(at + 1), f.take(at), f.take(at + 1)
    if _every(ok):
        s_root = _interpolant_root(f, _NODES.take(j), _NODES.take(j + 1), (flo, fhi))
    else:
        s_root = _interpolant_root(np.where(ok[:, None], f, 0.0), _NODES[j], _NODES[j + 1])
    x1 = lo_a + (hi_b - lo_a) * (s_root + 1.0) * 0.5
    inside = np.isfinite(x1) & (x1 >= lo) & (x1 <= hi)
    if not _every(inside):
        x1 = np.where(inside, x1, _secant(lo, hi, flo, fhi))
    # round 2: inverse quadratic interpolation at x1 (1 -+ SPREAD)
    size = np.abs(x1)
    d = np.maximum(SPREAD * size, 4.0 * _EPS * size + 0.5 * tolerance * size)
    p = _clamp(x1[:, None] + d[:, None] * _AROUND, lo[:, None], hi[:, None])
    g = values(p)
    f0, f1, f2 = g[:, 0], g[:, 1], g[:, 2]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        x2 = (
            p[:, 0] * f1 * f2 / ((f0 - f1) * (f0 - f2))
            + p[:, 1] * f0 * f2 / ((f1 - f0) * (f1 - f2))
            + p[:, 2] * f0 * f1 / ((f2 - f0) * (f2 - f1))
        )
    inside = np.isfinite(x2) & (x2 >= lo) & (x2 <= hi)
    if not _every(inside):
        x2 = np.where(inside, x2, x1)
    # round 3: the final bracket x2 -+ tol1
    size = np.abs(x2)
    h = 2.0 * _EPS * size + 0.25 * tolerance * size
    q = _clamp(x2[:, None] + h[:, None] * _EITHER_SIDE, lo_a[:, None], hi_b[:, None])
    e = values(q)
    final = ok & (e[:, 0] * e[:, 1] < 0.0) & np.logical_and.reduce(np.isfinite(e), axis=1)
    if _every(final):  # (the usual case)
        root[act] = _secant(q[:, 0], q[:, 1], e[:, 0], e[:, 1], changes=True)
        lower[act], upper[act] = q[:, 0], q[:, 1]
        return root, lower, upper, evaluations
    done = act[final]
    root[done] = _secant(q[final, 0], q[final, 1], e[final, 0], e[final, 1], changes=True)
    lower[done], upper[done] = q[final, 0], q[final, 1]
    rest = ~final
    # Brent from the first round's sub-bracket (or the whole one)
    use = rest & ok
    start_lo, start_hi = np.where(use, lo, lo_a), np.where(use, hi, hi_b)
    start_flo, start_fhi = np.where(use, flo, f_a), np.where(use, fhi, f_b)
    r, low, high, used = brent(start_lo, start_hi, start_flo, start_fhi, ra, rest,
                               tolerance, lambda t, i: evaluate(t, act[i]))
    evaluations += used
    root[act[rest]], lower[act[rest]], upper[act[rest]] = r[rest], low[rest], high[rest]
    return root, lower, upper, evaluations


#: the second and third rounds' points around their estimates (times the spread)
_AROUND = np.array([-1.0, 0.0, 1.0])
_EITHER_SIDE = np.array([-1.0, 1.0])


Seeds = tuple[np.ndarray, np.ndarray, np.ndarray | None]


def find_roots(
    chain: MemberChain, n_zero: int, first: int, last: int, tolerance: float,
    seeds: Seeds | None = None,
) -> Roots:
    """Natural frequencies number ``first..last`` of the count (1-based, rigid modes count).

    ``n_zero`` is the number of zero-frequency (rigid-body) modes, the count just above 0;
    ``tolerance`` is relative on omega. ``seeds`` are trials already counted on ``chain``
    (trials, counts, ratings or None), e.g. brackets around a neighbouring problem's
    roots: if one of them counts ``last`` modes they replace the first grid (Weyl's
    bound and the trials below it).

    A root refined in a bracket that the counted trials (grid, bisection or seeds)
    isolate, with both ends at least `VERIFY` from the root and counted with a digit to
    spare (`UNRESOLVED`), needs no final check: that bracket is the check, further from
    the root. The others are counted at omega (1 -+ d) around the root.
    """
    k = np.arange(first, last + 1)
    samples = _Samples(chain, n_zero)
    seeded = seeds is not None and len(seeds[0]) > 0 and int(np.max(seeds[1])) >= last
    if seeds is not None and len(seeds[0]):
        samples.insert(*seeds)
    if not seeded:
        _first_grid(samples, chain, last)
    return _refine(samples, chain, k, tolerance)


def _first_grid(samples: _Samples, chain: MemberChain, last: int) -> None:
    """Weyl's first upper bound (grown until it holds mode ``last``) and a grid below it."""
    upper = _weyl_upper(chain, last) * (1.0 + 0.1 * _JITTER)
    # the first upper bound and the first grid below it, uniform in sqrt(omega) (where
    # frequencies are about evenly spaced), in one sweep; the grid is kept if the bound
    # holds every requested mode (Weyl's estimate nearly always does)
    first_trials = np.concatenate([[upper], _grid(upper, last)])
    result = samples.count_at(first_trials)
    counts, rating = result.count, result.rating
    if counts[0] < last:
        samples.insert(first_trials[:1], counts[:1], None if rating is None else rating[:1])
        found = int(counts[0])
        for _ in range(200):
            upper *= (1.2 * (last + 2) / found) ** 2 if found > 0 else 4.0
            found = int(samples.add(np.array([upper]))[0])
            if found >= last:
                break
        else:  # pragma: no cover - a count that never grows means a broken model
            raise SolverError(
                f"exact: could not find an omega above mode {last} (reached {upper:g})"
            )
        samples.add(_grid(upper, last))
    else:  # the bound and the grid (its ratings taken as 1), in one insert
        if rating is not None:
            rating = np.concatenate((rating[:1], np.ones(len(first_trials) - 1)))
        samples.insert(first_trials, counts, rating)


def _systems_at_roots(
    last: list[np.ndarray],
    root: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    changes: np.ndarray,
    idx: np.ndarray,
    n: int,
) -> list[np.ndarray | None] | None:
    """A(root) of every mode that `refine` finished on its last call's final bracket,
    interpolated linearly between that call's full matrices at the bracket's ends (A is
    entire in omega and the bracket 2 tol1 wide: the interpolation's error is of order
    tol1^2, below rounding), for the mode shapes without another assembly. ``last`` holds
    that call's trials and matrices (in the refinement's basis ``short``); a mode
    whose bracket is not among those trials gets None."""
    if len(last) != 2:
        return None
    x, a = last
    if a.shape[0] != len(x) or len(x) % 2:
        return None
    out: list[np.ndarray | None] = [None] * n
    done = np.flatnonzero(changes)
    if len(x) == 2 * len(done):  # (the usual case: the final brackets, in order)
        lo, hi = lower[done], upper[done]
        if (not np.count_nonzero(x[0::2] != lo) and not np.count_nonzero(x[1::2] != hi)
                and np.count_nonzero(hi > lo) == len(done)):
            t = (root[done] - lo) / (hi - lo)
            at_lo = a[0::2]
            found = at_lo + t[:, None, None] * (a[1::2] - at_lo)
            for i, system in zip(idx[done].tolist(), found, strict=True):
                out[i] = system
            return out
    pairs = {(float(p), float(q)): j for j, (p, q) in enumerate(x.reshape(-1, 2))}
    for i in np.flatnonzero(changes):
        j = pairs.get((float(lower[i]), float(upper[i])))
        if j is None or upper[i] <= lower[i]:
            continue
        t = (root[i] - lower[i]) / (upper[i] - lower[i])
        out[idx[i]] = a[2 * j] + t * (a[2 * j + 1] - a[2 * j])
    return out


def _refine(
    samples: _Samples, chain: MemberChain, k: np.ndarray, tolerance: float
) -> Roots:
    """`find_roots` from its first samples: isolation, refinement, the final check."""
    n = len(k)
    isolated = samples.bisect(k, tolerance, isolate=True)
    x_lo, x_hi, c_lo, c_hi = samples.brackets(k)
    omega = 0.5 * (x_lo + x_hi)
    lower, upper_b = x_lo.copy(), x_hi.copy()
    multiplicity = np.where(isolated, 1, c_hi - c_lo)
    refined = np.zeros(n, dtype=bool)
    determinants = 0

    idx = isolated.nonzero()[0]
    systems: list[np.ndarray | None] | None = None
    bases: np.ndarray | None = None
    m = len(idx)
    if m:
        # (x_lo, x_hi are fresh arrays, not used below: every bracket isolated, they
        # serve as a, b themselves)
        a, b = (x_lo, x_hi) if m == n else (x_lo[idx], x_hi[idx])
        # one basis per mode for the whole refinement, so the determinant is continuous
        short = refinement_mask(chain, a, b)
        rounds = m <= ROUNDS_BRACKETS
        inner: tuple[np.ndarray, np.ndarray] | None = None
        if rounds:  # the ends with the first round's points, in one call
            x = lobatto_points(a, b)
            lx, sx = log_det(chain, x.ravel(), np.repeat(short, DEGREE + 1, axis=1))
            lx, sx = lx.reshape(x.shape), sx.reshape(x.shape)
            la, sa, lb, sb = lx[:, 0], sx[:, 0], lx[:, -1], sx[:, -1]
            inner = (lx[:, 1:-1], sx[:, 1:-1])
            determinants += x.size
        else:
            lab, sab = log_det(chain, np.concatenate((a, b)),
                               np.concatenate((short, short), axis=1))
            la, sa, lb, sb = lab[:m], sab[:m], lab[m:], sab[m:]
            determinants += 2 * m
        ref, fa, fb, changes = bracket_values(la, sa, lb, sb)
        widened: np.ndarray | None = None
        # rounding can shift the count's step by a hair: widen such brackets a little
        for widen in (1e-9, 1e-8, 1e-7, 1e-6):
            miss = (~changes).nonzero()[0]
            if not len(miss):
                break
            wa, wb = a[miss] * (1.0 - widen), b[miss] * (1.0 + widen)
            counts = samples.add(np.concatenate([wa, wb]))
            ok = (counts[: len(miss)] == k[idx[miss]] - 1) & (counts[len(miss) :] == k[idx[miss]])
            both = np.concatenate([miss, miss])
            lw, sw = log_det(chain, np.concatenate([wa, wb]), short[:, both])
            lwa, swa, lwb, swb = lw[: len(miss)], sw[: len(miss)], lw[len(miss) :], sw[len(miss) :]
            determinants += 2 * len(miss)
            good = ok & (swa * swb < 0) & np.isfinite(lwa) & np.isfinite(lwb)
            sel = miss[good]
            if widened is None:
                widened = np.zeros(m, dtype=bool)
            widened[sel] = True
            a[sel], b[sel] = wa[good], wb[good]
            ref[sel] = np.maximum(lwa, lwb)[good]
            fa[sel] = swa[good] * np.exp(lwa[good] - ref[sel])
            fb[sel] = swb[good] * np.exp(lwb[good] - ref[sel])
            changes[sel] = True
        last: list[np.ndarray] = []  # the latest call's trials and full matrices

        def evaluate(x: np.ndarray, act: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            last[:] = [x]
            return log_det(chain, x, short.take(act, axis=1), keep=last)

        if rounds:
            assert inner is not None
            known = inner if widened is None else (
                np.where(widened[:, None], np.nan, inner[0]), inner[1])
            root, low, high, used = refine(a, b, fa, fb, ref, changes, tolerance, evaluate,
                                           known, x if widened is None else None)
        else:
            root, low, high, used = brent(a, b, fa, fb, ref, changes, tolerance, evaluate)
        determinants += used
        if rounds:
            systems = _systems_at_roots(last, root, low, high, changes, idx, n)
            bases = np.zeros((short.shape[0], n), dtype=bool)
            bases[:, idx] = short
        if m == n and _every(changes):  # (the returns are fresh arrays)
            omega, lower, upper_b = root, low, high
            refined[:] = True
        else:
            done = idx[changes]
            omega[done] = root[changes]
            lower[done] = low[changes]
            upper_b[done] = high[changes]
            refined[done] = True
            # no sign change of the determinant (should not happen): bisect on the count
            rest = idx[~changes]
            if len(rest):
                samples.bisect(k[rest], tolerance, isolate=False)
                x_lo, x_hi, c_lo, c_hi = samples.brackets(k[rest])
                omega[rest] = 0.5 * (x_lo + x_hi)
                lower[rest], upper_b[rest] = x_lo, x_hi

    # the numbering: J(lo) < first and J(hi) >= last of each group of equal roots, where
    # [lo, hi] holds the final bracket [lower, upper] (which holds the root, and the
    # result to the tolerance) and omega (1 -+ d), d a quarter of the gap to the next
    # distinct root, from VERIFY (clear of the count's rounding) up to 1e-6
    k_first, k_last, gap = _groups(omega, k)
    delta = np.minimum(np.maximum(0.25 * gap, VERIFY), 1e-6)
    ill: np.ndarray | None = None
    # a refined root whose counted bracket isolates it, with both ends clear of it and
    # counted with a digit to spare, is already numbered: that bracket is the check,
    # further from the root
    s_lo, s_hi, c_lo, c_hi = samples.brackets(k)
    ok = (
        refined & (c_lo == k - 1) & (c_hi == k)
        & (s_lo <= omega * (1 - VERIFY)) & (s_hi >= omega * (1 + VERIFY))
        & (samples.end_rating(k) * _EPS <= UNRESOLVED)
    )
    todo = (~ok).nonzero()[0]
    checks = 0
    if len(todo):
        m = len(todo)
        lo = np.minimum(omega[todo] * (1 - delta[todo]), lower[todo])
        hi = np.maximum(omega[todo] * (1 + delta[todo]), upper_b[todo])
        checked = count_trials(chain, np.concatenate([lo, hi]))
        check = checked.count
        if checked.rating is not None:
            worst = np.maximum(checked.rating[:m], checked.rating[m:])
            ill = np.zeros(n, dtype=bool)
            ill[todo] = worst * _EPS > UNRESOLVED
        ok[todo] = (check[:m] <= k_first[todo] - 1) & (check[m:] >= k_last[todo])
        checks = 1
    rechecks = [2 * len(todo), checks]  # trial frequencies, sweeps
    # the count's own rounding can move its step off the root by more than d (a member
    # whose condensed stiffness is a near-mechanism: 2 x 2 entries of size E I / l^3
    # whose small eigenvalue, 1e-12 of them, the trial frequency's restoring stiffness,
    # keeps only a few digits): further out, the count is clear of that rounding, and it
    # confirms the number if exactly the group's roots lie between (J(lo) = first - 1,
    # J(hi) = last), at most a quarter of the gap to the neighbouring roots found
    for wider in RECHECK if len(todo) else ():  # (every root confirmed: none to recheck)
        bad = (~ok & (np.minimum(wider, 0.25 * gap) > delta)).nonzero()[0]
        if not len(bad):
            break
        d = np.minimum(wider, 0.25 * gap[bad])
        lo_b = np.minimum(omega[bad] * (1 - d), lower[bad])
        hi_b = np.maximum(omega[bad] * (1 + d), upper_b[bad])
        again = count_trials(chain, np.concatenate([lo_b, hi_b])).count
        m = len(bad)
        rechecks[0] += 2 * m
        rechecks[1] += 1
        ok[bad] = (again[:m] == k_first[bad] - 1) & (again[m:] == k_last[bad])
        delta[bad] = d
    failed = ~ok if ill is None else ~ok | ill
    return Roots(
        omega=omega,
        lower=lower,
        upper=upper_b,
        multiplicity=multiplicity,
        refined=refined,
        evaluations=samples.evaluations + rechecks[0],
        determinants=determinants,
        sweeps=samples.sweeps + rechecks[1],
        unverified=k[failed].tolist(),
        systems=systems,
        bases=bases,
    )
