"""The exact method for many designs of one topology at once (frequencies only).

Designs that share a topology (`topology`: the theory, the number of members after the
split at the attachments, which DOFs every node holds rigidly, the number of rigid-body
modes) are stacked as arrays, (designs, members) and (designs, nodes) (`Designs`), and
every step of `.roots.find_roots` is taken for all of them together:

- the Wittrick-Williams count at (design, trial) pairs: the members' dynamic stiffness
  (`.member.stiffness_blocks`, `.._timoshenko.member_values`) and J0 for arrays of
  shape (members, pairs), and one elimination from the left end (`.sweep.left_count`,
  the same recurrence and transfer form as `.sweep`) over all pairs at once;
- the first grid of trials from Weyl's estimate, and the bisection of every design's
  brackets, each round one count of every bracket still open in any design;
- Brent's refinement (`.roots.brent`, the same iteration) on the multiple-shooting
  determinant of `.shoot` (`.shoot.euler_states` / `.shoot.timoshenko_end_states`,
  `.shoot.dense`, `.shoot.dense_log_det`) of every (design, mode) pair at once;
- the final check of the count on both sides of every root.

The trials, brackets and determinants are those of `.roots.find_roots` design by design,
so the frequencies are the per-design ones (equal up to the rounding of the
Rayleigh and Timoshenko series, whose length follows the largest argument of a call).

A design whose solution takes a path that this module does not follow is reported
not ``solved`` and left to the per-design `.method.solve`: a first bound below the
requested modes, a bracket that does not isolate its root (repeated or very close
roots), a determinant without a sign change at its bracket's ends, a count that
`.sweep.count_trials` would not take from its one path (a member within
`.sweep.POLE_ZONE` of its clamped-clamped frequency, or pivots that keep less than
the rating `.sweep.LEAN_RATING` asks: the per-design count takes the twisted paths of
`.sweep.sweep` there), a count check that fails on either side of a root, a bracket
wider than the warning limit of `.method.solve`, and magnitudes outside the method's
range. `batchable` says which beams can be stacked at all.
"""

from __future__ import annotations

import math
from collections.abc import Hashable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ...errors import BeamError
from ...model import Beam
from .._batch import plain, rigid_count
from .._common import has_soft_springs
from .._timoshenko import S_SERIES, parameters, wave_roots
from .member import NU_TRANSFER
from .method import _CLUSTER, _LOG_RANGE, MAX_SECONDS, check_options, estimate_seconds
from .roots import _JITTER, VERIFY, bisect, bracket_values, brent
from .shoot import dense, dense_log_det, euler_states, node_scales, timoshenko_end_states
from .sweep import LEAN_RATING, _Values, chain_arrays, left_count

__all__ = [
    "MAX_MEMBERS", "Designs", "batchable", "design_row", "design_rows", "frequencies",
    "settings", "solve_rows", "stack",
]

#: designs with more members than this (after the split at attachments) are solved one
#: by one (their count is cheaper in the per-design sweep, their memory per pair large)
MAX_MEMBERS = 16
#: (design, trial) pairs counted at once, and determinants factored at once
_PAIRS = 16_384
_DETERMINANTS = 4096
_EPS = float(np.finfo(float).eps)
Row = tuple[Hashable, tuple[Any, ...]]


def batchable(beam: Beam) -> bool:
    """Whether ``beam`` can be solved with others of its topology (see the module doc).

    False for anything this module does not model (`.._batch.plain`: other model
    classes, loads, new physics), more than `MAX_MEMBERS` members, and soft springs
    (`.._common.has_soft_springs`, which the per-design method takes out as their own
    modes).
    """
    if not plain(beam):
        return False
    if beam.n_segments + len(beam.masses) + len(beam.springs) > MAX_MEMBERS:
        return False
    return not has_soft_springs(beam)


def design_rows(beam: Beam) -> Row:
    """The topology key of a `batchable` beam and its rows of `Designs` (`stack`).

    The key is (theory, members, free DOFs of every node, rigid-body modes); the rows
    are the node positions, member rows, springs, masses and inertias of
    `.sweep.chain_arrays`.
    """
    theory = beam.theory
    if beam.masses or beam.springs:
        x, props, held, *attached = chain_arrays(beam)
        key = (theory, len(props), tuple(map(tuple, held.tolist())), rigid_count(beam))
        return key, (x, props, *attached)
    # the chain of `.sweep.chain_arrays` without its general machinery
    segments = beam.segments
    if theory == "euler-bernoulli":
        rows = [[s.length, s.bending_stiffness, s.mass_per_length] for s in segments]
    else:
        rows = [
            [s.length, s.bending_stiffness, s.mass_per_length,
             s.shear_stiffness if theory == "timoshenko" else math.inf,
             s.rotary_inertia_per_length]
            for s in segments
        ]
    n = len(segments) + 1
    ends = []
    for support in (beam.left, beam.right):
        kt, kr = support.translational, support.rotational
        ends.append((not math.isinf(kt), not math.isinf(kr),
                     0.0 if math.isinf(kt) else kt, 0.0 if math.isinf(kr) else kr))
    free = (ends[0][:2], *((True, True),) * (n - 2), ends[1][:2])
    inner = [0.0] * (n - 2)
    k_t = [ends[0][2], *inner, ends[1][2]]
    k_r = [ends[0][3], *inner, ends[1][3]]
    zeros = [0.0] * n
    return (theory, n - 1, free, rigid_count(beam)), (beam.boundaries, rows, k_t, k_r,
                                                         zeros, zeros)


@dataclass(frozen=True)
class Designs:
    """D designs of one topology, N members each, as arrays.

    Attributes
    ----------
    theory : str
        The beam theory of every design.
    free : ndarray of bool, shape (N + 1, 2)
        Unknown (not rigidly held) w and theta at every node.
    n_rigid : int
        Rigid-body modes of every design.
    x : ndarray, shape (D, N + 1)
        Node positions [m].
    props : ndarray, shape (D, N, 3) or (D, N, 5)
        Per member l [m], E I [N m^2], rho A [kg/m] (and kappa G A [N], inf for
        Rayleigh, and rho I [kg m]).
    k_t, k_r, mass, inertia : ndarray, shape (D, N + 1)
        The nodes' springs [N/m, N m/rad], point masses [kg] and rotary inertias
        [kg m^2].
    """

    theory: str
    free: np.ndarray
    n_rigid: int
    x: np.ndarray
    props: np.ndarray
    k_t: np.ndarray
    k_r: np.ndarray
    mass: np.ndarray
    inertia: np.ndarray

    @property
    def n_designs(self) -> int:
        """Number of designs D."""
        return int(self.x.shape[0])

    @property
    def n_members(self) -> int:
        """Number of members N of every design."""
        return int(self.props.shape[1])


def stack(rows: Sequence[Row]) -> Designs:
    """`Designs` from `design_rows` of one key."""
    key = rows[0][0]
    assert isinstance(key, tuple)
    columns = list(zip(*(r[1] for r in rows), strict=True))
    return Designs(
        theory=str(key[0]),
        free=np.array(key[2], dtype=bool),
        n_rigid=int(key[3]),
        x=np.array(columns[0], dtype=float),
        props=np.array(columns[1], dtype=float),
        k_t=np.array(columns[2], dtype=float),
        k_r=np.array(columns[3], dtype=float),
        mass=np.array(columns[4], dtype=float),
        inertia=np.array(columns[5], dtype=float),
    )


# --------------------------------------------------------------------------- counts
def _members(d: Designs, idx: np.ndarray) -> tuple[np.ndarray, ...]:
    """l, E I, rho A (and kappa G A, rho I or None) of the designs ``idx``, each (P, N)."""
    p = d.props[idx]
    if p.shape[2] == 5:
        return p[..., 0], p[..., 1], p[..., 2], p[..., 3], p[..., 4]
    return p[..., 0], p[..., 1], p[..., 2], None, None  # type: ignore[return-value]


def count(d: Designs, idx: np.ndarray, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The Wittrick-Williams count of design ``idx[p]`` at ``omega[p]`` [rad/s].

    Returns
    -------
    count : ndarray of int, shape (P,)
    doubtful : ndarray of bool, shape (P,)
        Near a member's pole or with no digit of the pivots' inertia left (the
        per-design sweep takes another path there).
    """
    n = len(omega)
    out = np.empty(n, dtype=np.int64)
    doubtful = np.empty(n, dtype=bool)
    for start in range(0, n, _PAIRS):
        sl = slice(start, min(n, start + _PAIRS))
        i, om = idx[sl], omega[sl]
        length, ei, mu, kga, rho_i = (None if v is None else v.T for v in _members(d, i))
        assert length is not None and ei is not None and mu is not None
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            values = _Values.of_members(length, ei, mu, om, kga, rho_i)
        om2 = om * om
        attach_t = (d.k_t[i] - d.mass[i] * om2[:, None]).T
        attach_r = (d.k_r[i] - d.inertia[i] * om2[:, None]).T
        c, rating, near = left_count(d.free, length, attach_t, attach_r, values)
        out[sl] = c
        doubtful[sl] = near | ~(rating * _EPS <= LEAN_RATING)
    return out, doubtful


# --------------------------------------------------------------------------- determinants
def _short(d: Designs, idx: np.ndarray, omega: np.ndarray) -> np.ndarray:
    """`.shoot.short_mask` of design ``idx[p]`` at ``omega[p]``, shape (P, N)."""
    length, ei, mu, kga, rho_i = _members(d, idx)
    om = omega[:, None]
    if kga is None:
        nu = length * np.sqrt(np.sqrt(mu / ei * (om * om)))
        return np.asarray(nu <= NU_TRANSFER)
    _, s2 = wave_roots(*parameters(ei, kga, mu, rho_i, length, om))
    return np.asarray(np.sqrt(-s2) ** 2 <= S_SERIES)


def log_det(
    d: Designs, idx: np.ndarray, omega: np.ndarray, short: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """`.shoot.log_det` of design ``idx[p]`` at ``omega[p]`` (``short``: (P, N))."""
    n = len(omega)
    logs, signs = np.empty(n), np.empty(n)
    for start in range(0, n, _DETERMINANTS):
        sl = slice(start, min(n, start + _DETERMINANTS))
        i, om, sh = idx[sl], omega[sl], short[sl]
        length, ei, mu, kga, rho_i = _members(d, i)
        om2 = om * om
        span = (d.x[i, -1] - d.x[i, 0])[:, None]
        with np.errstate(divide="ignore"):
            if kga is None:
                b4 = mu / ei * om2[:, None]
                ref = np.minimum(1.0 / np.sqrt(np.sqrt(b4)), span)
                e0, el = euler_states(length, ei, b4, sh, ref)
            else:
                g, h, lam = parameters(ei, kga, mu, rho_i, length, om[:, None])
                _, s2 = wave_roots(g, h, lam)
                ref = np.minimum(length / np.sqrt(-s2), span)
                e0, el = timoshenko_end_states(g, h, lam, length, ei, ref, sh)
        ls, es = node_scales(ref, ei)
        nt = d.k_t[i] - d.mass[i] * om2[:, None]
        nr = d.k_r[i] - d.inertia[i] * om2[:, None]
        logs[sl], signs[sl] = dense_log_det(dense(e0, el, ls, es, nt, nr, d.free))
    return logs, signs


# --------------------------------------------------------------------------- roots
class _Samples:
    """Every design's evaluated trials, sorted, with their counts, (D, S)."""

    def __init__(self, n: int, n_zero: int) -> None:
        self.x = np.zeros((n, 1))
        self.count = np.full((n, 1), n_zero, dtype=np.int64)

    def insert(self, x: np.ndarray, counts: np.ndarray) -> None:
        """Add (D, s) trials (+inf where a design adds none) and their counts."""
        xs = np.concatenate([self.x, x], axis=1)
        order = np.argsort(xs, axis=1, kind="stable")
        self.x = np.take_along_axis(xs, order, axis=1)
        self.count = np.take_along_axis(np.concatenate([self.count, counts], axis=1), order, 1)

    def brackets(self, k: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """`.roots._Samples.brackets` of every design, each (D, n)."""
        mono = np.maximum.accumulate(self.count, axis=1)
        hi = np.minimum((mono[:, :, None] < k[None, None, :]).sum(axis=1), mono.shape[1] - 1)
        lo = hi - 1
        take = np.take_along_axis
        return take(self.x, lo, 1), take(self.x, hi, 1), take(mono, lo, 1), take(mono, hi, 1)


class _Run:
    """One group's root search: the designs still on the vectorised path."""

    def __init__(self, d: Designs) -> None:
        self.d = d
        self.ok = np.ones(d.n_designs, dtype=bool)

    def count(self, idx: np.ndarray, omega: np.ndarray) -> np.ndarray:
        c, doubtful = count(self.d, idx, omega)
        self.ok[idx[doubtful]] = False
        return c

    def grid_count(self, trials: np.ndarray) -> np.ndarray:
        """Counts at (D, s) trials of the designs still ok (-1 elsewhere and at inf)."""
        todo = self.ok[:, None] & np.isfinite(trials)
        rows, cols = np.nonzero(todo)
        out = np.full(trials.shape, -1, dtype=np.int64)
        out[rows, cols] = self.count(rows, trials[rows, cols])
        return out


def _weyl_upper(d: Designs, n: int) -> np.ndarray:
    """`.roots._weyl_upper` of every design, (D,) [rad/s]."""
    p = d.props
    per_sqrt_omega = np.sum(p[..., 0] * (p[..., 2] / p[..., 1]) ** 0.25, axis=1)
    target = np.pi * (n + 2 + int((~d.free).sum()))
    return np.asarray((target / per_sqrt_omega) ** 2)


def _scales_ok(d: Designs, n_modes: int) -> np.ndarray:
    """Designs within the magnitudes of `.method._check_scales`.

    The others fall back to the per-design method, which raises its error.
    """
    p = d.props
    ell, ei, mu = p[..., 0], p[..., 1], p[..., 2]
    length = d.x[:, -1:] - d.x[:, :1]
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        positive = (np.isfinite(p[..., :3]) & (p[..., :3] > 0)).all(axis=(1, 2))
        positive &= np.isfinite(length[:, 0]) & (length[:, 0] > 0)
        # the logs of `.method._check_scales`, per member
        logs = np.broadcast_arrays(
            4.0 * np.log10(ell),
            3.0 * np.log10(length),
            np.log10(ei) - 3.0 * np.log10(ell),
            np.log10(mu) + np.log10(ell),
            np.log10(ei) - np.log10(mu) - 4.0 * np.log10(length)
            + 4.0 * math.log10(math.pi * (n_modes + 2)),
        )
        inside = (np.abs(np.stack(logs)) <= _LOG_RANGE).all(axis=(0, 2))
    return np.asarray(positive & inside)


def frequencies(d: Designs, n_modes: int, tolerance: float) -> tuple[np.ndarray, np.ndarray]:
    """The ``n_modes`` lowest circular frequencies of every design [rad/s].

    Returns
    -------
    omega : ndarray, shape (D, n_modes)
        Lowest first, rigid-body modes (0) included; NaN where not solved.
    solved : ndarray of bool, shape (D,)
        The design took the path of the per-design method throughout (module
        docstring); the others are for `.method.solve`.
    """
    n_designs = d.n_designs
    omega = np.full((n_designs, n_modes), np.nan)
    run = _Run(d)
    run.ok &= _scales_ok(d, n_modes)
    n_low = d.n_rigid
    omega[:, : min(n_low, n_modes)] = 0.0
    if n_modes <= n_low:
        return omega, run.ok
    first, last = n_low + 1, n_modes
    k = np.arange(first, last + 1)
    n = len(k)
    samples = _Samples(n_designs, n_low)
    upper = _weyl_upper(d, last) * (1.0 + 0.1 * _JITTER)
    points = 2 * last + 8
    grid = (np.sqrt(upper)[:, None] * (np.arange(points - 1) + _JITTER) / points) ** 2
    trials = np.concatenate([upper[:, None], grid], axis=1)
    counts = run.grid_count(trials)
    run.ok &= counts[:, 0] >= last  # else the bound grows, design by design
    samples.insert(np.where(run.ok[:, None], trials, np.inf), counts)

    # bisection until every bracket isolates its root (`.roots._Samples.bisect`)
    kk = np.broadcast_to(k, (n_designs, n))

    def add(todo: np.ndarray, mid: np.ndarray) -> None:
        mid = np.where(todo, mid, np.inf)
        samples.insert(mid, run.grid_count(mid))

    with np.errstate(invalid="ignore"):  # inf - inf: designs no longer on this path
        if bisect(lambda: samples.brackets(k), add, kk, tolerance, True,
                  lambda: run.ok[:, None]) is None:
            run.ok[:] = False
    x_lo, x_hi, c_lo, c_hi = samples.brackets(k)
    isolated = (c_lo == k - 1) & (c_hi == k) & (x_lo > 0)
    run.ok &= isolated.all(axis=1)

    # Brent's method on the determinant, every (design, mode) at once
    design = np.repeat(np.flatnonzero(run.ok), n)
    if not len(design):
        return omega, run.ok
    a = x_lo[run.ok].ravel()
    b = x_hi[run.ok].ravel()
    short = _short(d, design, 0.5 * (a + b))
    m = len(a)
    lab, sab = log_det(d, np.concatenate([design, design]), np.concatenate([a, b]),
                       np.concatenate([short, short]))
    ref, fa, fb, changes = bracket_values(lab[:m], sab[:m], lab[m:], sab[m:])
    b, lower, upper_b, _ = brent(
        a, b, fa, fb, ref, changes, tolerance,
        lambda x, act: log_det(d, design[act], x, short[act]),
    )
    bad = ~changes | ~np.isfinite(b)
    # the count on both sides of every root (`.roots.find_roots`, its first check)
    rows = np.flatnonzero(run.ok)
    root = b.reshape(-1, n)
    gap = np.full(root.shape, np.inf)
    if n > 1:
        with np.errstate(divide="ignore", invalid="ignore"):
            gap[:, 1:] = np.minimum(gap[:, 1:], 1.0 - root[:, :-1] / root[:, 1:])
            gap[:, :-1] = np.minimum(gap[:, :-1], root[:, 1:] / root[:, :-1] - 1.0)
        close = root[:, 1:] <= root[:, :-1] * (1.0 + _CLUSTER)
        bad |= np.repeat(close.any(axis=1), n)
    delta = np.clip(0.25 * gap.ravel(), VERIFY, 1e-6)
    lo = np.minimum(b * (1 - delta), lower)
    hi = np.maximum(b * (1 + delta), upper_b)
    check = run.count(np.concatenate([design, design]), np.concatenate([lo, hi]))
    numbers = np.tile(k, len(rows))
    bad |= ~((check[:m] <= numbers - 1) & (check[m:] >= numbers))
    width_ok = (upper_b - lower) / b <= max(4 * tolerance, 1e-10)
    bad |= ~width_ok
    run.ok[rows[bad.reshape(-1, n).any(axis=1)]] = False
    solved = run.ok[rows]
    omega[rows[solved], n_low:] = root[solved]
    omega[~run.ok] = np.nan
    return omega, run.ok


# --------------------------------------------------------------------------- batch entries
def settings(options: dict[str, Any]) -> float | None:
    """The tolerance of ``options`` (`.method.check_options`); None if they are invalid."""
    try:
        return check_options(
            options.get("normalization", "max"), options.get("tolerance", 1e-12)
        )
    except BeamError:
        return None


def design_row(beam: Beam, tolerance: float, n_modes: int) -> Row | None:
    """`design_rows` of a `batchable` beam whose solve fits the method's time limit."""
    if not batchable(beam):
        return None
    row = design_rows(beam)
    if estimate_seconds(n_modes, len(row[1][1])) > MAX_SECONDS:
        return None
    return row


def solve_rows(
    rows: Sequence[Row], n_modes: int, tolerance: float
) -> tuple[np.ndarray, np.ndarray]:
    """`frequencies` of the designs of one key (rows of `design_row`)."""
    return frequencies(stack(rows), n_modes, tolerance)
