"""The beam as one banded system of member-local solutions (multiple shooting).

Every member carries four unknown coefficients of the exact solution of
``E I w'''' = omega^2 rho A w`` in a basis that is well conditioned at its nu:

- ``nu <= NU_TRANSFER``: its left-end state, scaled, ``(w0, theta0 s, M0 s^2/EI,
  V0 s^3/EI)`` with s = min(1 / beta, L) (`reference_length`), carried along by the
  Krylov-Duncan transfer matrix (series);
- ``nu > NU_TRANSFER``: ``a cos(beta x) + b sin(beta x) + c exp(-beta x) +
  e exp(-beta (l - x))``, whose four functions stay of size one at any nu.

A refinement keeps each bracket's basis throughout (`refinement_mask`), and where its
brackets would mix the two for a member kind it takes the exponential one for all of
them, as long as that kind's nu is at least `NU_ONE_BASIS`.

Continuity of w and theta, balance of moment and shear (with the node's springs and
masses) and the end conditions make a square system A(omega) c = 0 of size 4 N with
five sub- and super-diagonals. It has no poles and no growing terms; its determinant
(LU with partial pivoting) is the refinement function of the roots, and its null vectors
are the mode shapes, coefficients included (inverse iteration).
"""

from __future__ import annotations

from functools import lru_cache
from typing import NamedTuple

import numpy as np
from scipy.linalg import lapack

from .._timoshenko import S_SERIES, long_basis, transfer_matrix
from .member import L4_ROW, NU_TRANSFER, transfer_factors, transfer_phi, transfer_rows
from .sweep import MemberChain, node_means

__all__ = [
    "KL",
    "KU",
    "Basis",
    "band",
    "DENSE_MEMBERS",
    "band_log_det",
    "dense",
    "dense_log_det",
    "euler_states",
    "log_det",
    "node_scales",
    "null_vectors",
    "NU_ONE_BASIS",
    "reference_length",
    "refinement_mask",
    "short_mask",
    "timoshenko_end_states",
]

KL = KU = 5
_ROWS = 2 * KL + KU + 1
_CHUNK = 2_000_000  # banded entries built at once
#: chains of at most this many members have their determinant from full matrices
DENSE_MEMBERS = 12
_EPS = float(np.finfo(float).eps)


def short_mask(chain: MemberChain, omega: np.ndarray) -> np.ndarray:
    """Which member kinds use the transfer (short) basis at ``omega``, shape (kinds, n)."""
    if chain.kind_members.timoshenko:  # |S2| <= S_SERIES: exp(A) has entries <= e^2
        return np.asarray(chain.kind_members.waves(np.asarray(omega, dtype=float)) ** 2 <= S_SERIES)
    return chain.kind_members.nu(np.asarray(omega, dtype=float)) <= NU_TRANSFER


#: a member kind whose brackets would take both bases in one refinement takes the
#: exponential one in all of them where its nu is at least this at every bracket's lower
#: end (Euler-Bernoulli members): a determinant call then builds one basis, not two. The
#: exponential basis keeps the frequencies within 2 ulps of a 40-digit determinant's
#: down to nu = 0.15 (docs/exact.md, section 4).
NU_ONE_BASIS = 0.25


def refinement_mask(chain: MemberChain, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The basis of each bracket [lower, upper] for its whole refinement, (kinds, n):
    `short_mask` at the midpoints, then one basis per member kind where `NU_ONE_BASIS`
    allows it."""
    short = short_mask(chain, 0.5 * (lower + upper))
    kinds = chain.kind_members
    if kinds.timoshenko or kinds.loaded or chain.members.buckling or short.shape[1] < 2:
        return short
    mixed = np.logical_or.reduce(short, axis=1) & ~np.logical_and.reduce(short, axis=1)
    if not np.count_nonzero(mixed):
        return short
    low = np.min(kinds.nu(np.asarray(lower, dtype=float)), axis=1)
    return np.asarray(short & ~(mixed & (low >= NU_ONE_BASIS))[:, None])


class Basis:
    """End states of every member's basis functions at a set of omegas.

    ``e0[t, m]`` and ``el[t, m]`` are 4 x 4: rows (w, theta, M, V) in SI units at x = 0
    and x = l of member m, columns its four basis coefficients, for trial t. ``short``
    (kinds, n) says which basis each member kind uses.
    """

    def __init__(
        self,
        chain: MemberChain,
        omega: np.ndarray,
        short: np.ndarray,
        ref: np.ndarray | None = None,
        waves: tuple[np.ndarray, np.ndarray] | None = None,
    ) -> None:
        kinds = chain.kind_members
        omega = np.asarray(omega, dtype=float)
        if kinds.loaded:
            e0, el = loaded_states(chain, omega)
        elif kinds.timoshenko:
            e0, el = timoshenko_states(chain, omega, short)
        else:  # waves: beta^4 and beta of every kind, (kinds, n), if at hand
            b4, beta = (kinds.beta4(omega), None) if waves is None else waves
            short = short.T
            if ref is None and short.any():
                ref = reference_length(chain, omega)
            e0, el = euler_states(kinds.length[None, :], kinds.stiffness[None, :], b4.T, short,
                                  None if ref is None else ref.T,
                                  None if beta is None else beta.T,
                                  kinds.euler_factors[:, None, :])
        self.e0, self.el = chain.by_member(e0, 1), chain.by_member(el, 1)


def euler_states(
    length: np.ndarray,
    ei: np.ndarray,
    b4: np.ndarray,
    short: np.ndarray,
    ref: np.ndarray | None,
    beta: np.ndarray | None = None,
    factors: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """SI end states (w, theta, M, V) of Euler-Bernoulli members' basis functions.

    Parameters
    ----------
    length, ei : ndarray
        l [m] and E I [N m^2], broadcasting with ``b4``.
    b4 : ndarray
        beta^4 [1/m^4], any shape (e.g. trials x members).
    short : ndarray of bool
        Which entries use the transfer basis (shape of ``b4``).
    ref : ndarray or None
        Its scale s [m] (`reference_length`), needed where ``short``.
    beta : ndarray, optional
        beta [1/m], the 4th root of ``b4``, if at hand.
    factors : ndarray, optional
        `.member.transfer_factors` of ``length`` and ``ei``, (11, ...), if at hand.

    Returns
    -------
    e0, el : ndarray, shape (*b4.shape, 4, 4)
        At x = 0 and x = l: rows the state, columns the four coefficients (views of
        arrays whose state axes lead).
    """
    n_short = np.count_nonzero(short)
    if n_short and factors is None:
        factors = transfer_factors(length, ei)
    if n_short == short.size:
        assert ref is not None and factors is not None
        e0, el = _short_states(b4, factors, ei, ref)
    elif not n_short:
        beta = np.sqrt(np.sqrt(b4)) if beta is None else beta
        e0, el = _long_states(beta * length, beta, ei)
    else:
        assert ref is not None and factors is not None
        s0, sl = _short_states(np.where(short, b4, 0.0), factors, ei, ref)
        beta = np.sqrt(np.sqrt(b4)) if beta is None else beta
        beta_l = np.where(short, 1.0 / length, beta)
        l0, ll = _long_states(beta_l * length, beta_l, ei)
        e0, el = np.where(short, s0, l0), np.where(short, sl, ll)
    axes = (*range(2, e0.ndim), 0, 1)
    return e0.transpose(axes), el.transpose(axes)


def reference_length(chain: MemberChain, omega: np.ndarray) -> np.ndarray:
    """s = min(1 / beta, L) per member kind and omega, (kinds, n) [m].

    The scale of the short basis ``(w0, theta0 s, M0 s^2/EI, V0 s^3/EI)`` and of the
    equations: a mode's w, theta s, M s^2/EI and V s^3/EI are then all of one size, even
    for members far shorter than a wavelength.
    """
    with np.errstate(divide="ignore"):
        if chain.kind_members.timoshenko:  # 1 / the largest wavenumber
            inverse_beta = chain.kind_members.length[:, None] / chain.kind_members.waves(
                np.asarray(omega, dtype=float)
            )
        else:
            inverse_beta = 1.0 / np.sqrt(np.sqrt(chain.kind_members.beta4(omega)))
    return np.asarray(np.minimum(inverse_beta, chain.x[-1] - chain.x[0]))


def loaded_states(chain: MemberChain, trial: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Bases of `.loaded` members (every theory): SI states (w, psi, M, V = -Qt) of every
    member kind's four basis functions at x = 0 and x = l, each (n, kinds, 4, 4); the
    coefficients are the scaled left-end state, carried by `.loaded.transfer`."""
    from .loaded import member_states as loaded_member_states

    kinds = chain.kind_members
    par = kinds.loaded_parameters(trial)  # (kinds, n)
    ref = reference_length(chain, trial)
    shape = par[0].shape
    flat = tuple(np.asarray(v).ravel() for v in par)
    le, ef, rf = (np.broadcast_to(v, shape).ravel()
                  for v in (kinds.length[:, None], kinds.stiffness[:, None], ref))
    e0 = loaded_member_states(flat, le, ef, rf, 0.0)  # type: ignore[arg-type]
    el = loaded_member_states(flat, le, ef, rf, 1.0)  # type: ignore[arg-type]
    return (e0.reshape(*shape, 4, 4).swapaxes(0, 1), el.reshape(*shape, 4, 4).swapaxes(0, 1))


def timoshenko_states(
    chain: MemberChain, omega: np.ndarray, short: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Rayleigh and Timoshenko bases: SI states (w, psi, M, V = -Q) of every member
    kind's four basis functions at x = 0 and x = l, each (n, kinds, 4, 4).

    Short kinds (|S2| <= S_SERIES): the coefficients are the scaled left-end state
    (w0, psi0 s, M0 s^2/EI, V0 s^3/EI), carried by ``exp(A)`` (`.._timoshenko.
    transfer_matrix`); the others: the four bounded solutions of `.._timoshenko.
    long_basis`.
    """
    kinds = chain.kind_members
    g, h, lam = kinds.parameters(omega)  # (kinds, n)
    ref = reference_length(chain, omega)
    e0, el = timoshenko_end_states(
        g, h, lam, kinds.length[:, None], kinds.stiffness[:, None], ref, short
    )
    return e0.swapaxes(0, 1), el.swapaxes(0, 1)


def timoshenko_end_states(
    g: np.ndarray,
    h: np.ndarray,
    lam: np.ndarray,
    length: np.ndarray,
    ei: np.ndarray,
    ref: np.ndarray,
    short: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """`member_states` at x = 0 and x = l for inputs broadcasting to the shape of ``g``.

    Returns
    -------
    e0, el : ndarray, shape (*g.shape, 4, 4)
    """
    shape = g.shape
    gf, hf, lf, le, ef, rf = (np.broadcast_to(v, shape).ravel()
                              for v in (g, h, lam, length, ei, ref))
    sf = np.broadcast_to(short, shape).ravel()
    e0 = member_states(gf, hf, lf, le, ef, rf, sf, 0.0)
    el = member_states(gf, hf, lf, le, ef, rf, sf, 1.0)
    return e0.reshape(*shape, 4, 4), el.reshape(*shape, 4, 4)


def member_states(
    g: np.ndarray,
    h: np.ndarray,
    lam: np.ndarray,
    length: np.ndarray,
    ei: np.ndarray,
    ref: np.ndarray,
    short: np.ndarray,
    xi: float | np.ndarray,
) -> np.ndarray:
    """SI states (w, psi, M, V) at ``xi`` = x / l of the four basis functions of
    Rayleigh / Timoshenko members (one entry per row of the inputs), shape (n, 4, 4)."""
    n = g.shape[0]
    xi_ = np.broadcast_to(np.asarray(xi, dtype=float), (n,))
    # y = (w/l, psi, Q l^2/EI, M l/EI) -> z = (w, psi, M, V = -Q): z = P y
    p = np.zeros((n, 4, 4))
    p[:, 0, 0] = length
    p[:, 1, 1] = 1.0
    p[:, 2, 3] = ei / length
    p[:, 3, 2] = -ei / length**2
    out = np.empty((n, 4, 4))
    if short.any():
        i = np.flatnonzero(short)
        t = transfer_matrix(g[i], h[i], lam[i], xi_[i])
        # coefficients c: z(0) = diag(1, 1/s, EI/s^2, EI/s^3) c; y(0) = P^-1 z(0)
        s_, l_ = ref[i], length[i]
        pinv_d = np.zeros((len(i), 4, 4))
        pinv_d[:, 0, 0] = 1.0 / l_
        pinv_d[:, 1, 1] = 1.0 / s_
        pinv_d[:, 3, 2] = l_ / s_**2
        pinv_d[:, 2, 3] = -(l_**2) / s_**3
        out[i] = p[i] @ t @ pinv_d
    if not short.all():
        i = np.flatnonzero(~short)
        out[i] = p[i] @ long_basis(g[i], h[i], lam[i], xi_[i])
    return out


def _short_states(
    b4: np.ndarray, factors: np.ndarray, ei: np.ndarray, ref: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Transfer basis: coefficients (w0, theta0 s, M0 s^2/EI, V0 s^3/EI), s = ``ref``
    (``factors``: the members' `.member.transfer_factors`).

    Returns the states at x = 0 and x = l, each (4, 4, *b4.shape) (state axes first).
    """
    nu4 = b4 * factors[L4_ROW]
    shape = nu4.shape
    d = np.empty((4, *shape))  # 1, 1 / s, EI / s^2, EI / s^3
    d[0] = 1.0
    np.divide(1.0, ref, out=d[1])
    np.multiply(d[1], d[1], out=d[2])
    d[2] *= ei
    np.multiply(d[2], d[1], out=d[3])
    # the distinct entries (`.member.transfer_rows`)
    terms = transfer_rows(factors, nu4, transfer_phi(nu4))
    eye = _EYE4.reshape(4, 4, *(1,) * len(shape))
    return eye * d, terms.take(_TRANSFER_INDEX, axis=0) * d


_EYE4 = np.eye(4)
#: the exponential basis at x = 0 and x = l: entry (i, j) is sign * (1, 1, 1, e)[j]
#: (x = 0) or sign * (c, s, e, 1)[index] (x = l), times the row's factor
_LONG_SIGN0 = np.array([[1, 0, 1, 1], [0, 1, -1, 1], [-1, 0, 1, 1], [0, -1, -1, 1]], float)
_LONG_INDEX = np.array([[0, 1, 2, 3], [1, 0, 2, 3], [0, 1, 2, 3], [1, 0, 2, 3]])
_LONG_SIGNL = np.array([[1, 1, 1, 1], [-1, 1, -1, 1], [-1, -1, 1, 1], [1, -1, -1, 1]], float)


def _long_states(
    nu: np.ndarray, beta: np.ndarray, ei: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Exponential basis: cos, sin, exp(-beta x), exp(-beta (l - x)).

    Returns the states at x = 0 and x = l, each (4, 4, *nu.shape) (state axes first).
    """
    shape = nu.shape
    expand = (slice(None), slice(None), *(None,) * len(shape))
    values = np.empty((4, *shape))  # cos nu, sin nu, exp(-nu), 1
    np.cos(nu, out=values[0])
    np.sin(nu, out=values[1])
    np.exp(np.negative(nu, out=values[2]), out=values[2])
    values[3] = 1.0
    # rows (w, theta, M, V) / factor at x = 0 and x = l
    factor = np.empty((4, *shape))  # 1, beta, EI beta^2, EI beta^3
    factor[0] = 1.0
    factor[1] = beta
    np.multiply(beta, beta, out=factor[2])
    factor[2] *= ei
    np.multiply(factor[2], beta, out=factor[3])
    at0 = _LONG_SIGN0[expand] * factor[:, None]
    at0[:, 3] *= values[2]
    at_l = values.take(_LONG_INDEX, axis=0) * _LONG_SIGNL[expand]
    at_l *= factor[:, None]
    return at0, at_l


#: entry (i, j) of the transfer matrix as an index into the distinct entries of
#: `_short_states` (`.member.transfer_rows`): T11 = T22 = [[t0, t1], [t2, t0]],
#: T12 = [[t3, t4], [t5, t3]], T21 = ei^2 beta^4 T12 = [[t7, t8], [t9, t7]]
_TRANSFER_INDEX = np.array([[0, 1, 3, 4], [2, 0, 5, 3], [7, 8, 0, 1], [9, 7, 2, 0]])


def node_scales(s: np.ndarray, ei: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each node's reference length and E I: the geometric means of its two members'.

    Parameters
    ----------
    s : ndarray, shape (n, N)
        The members' `reference_length` [m].
    ei : ndarray, shape (N,) or (n, N)
        The members' E I [N m^2].

    Returns
    -------
    ls : ndarray, shape (n, N + 1)
    es : ndarray, shape (N + 1,) or (n, N + 1)
    """
    ls, es = node_means(s), node_means(ei)
    return ls, es


def _assemble(chain: MemberChain, omega: np.ndarray, short: np.ndarray) -> np.ndarray:
    """A(omega) in LAPACK band storage, shape (n, 2 KL + KU + 1, 4 N)."""
    return band(*_parts(chain, omega, short))


def _parts(
    chain: MemberChain, omega: np.ndarray, short: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray | None,
           np.ndarray | None, np.ndarray]:
    """The arguments of `band` and `dense` for ``chain`` at ``omega``."""
    omega = np.asarray(omega, dtype=float)
    kinds = chain.kind_members
    waves = None
    if kinds.loaded or kinds.timoshenko:
        ref = reference_length(chain, omega)
    else:  # `reference_length` from the waves the basis needs too
        b4 = kinds.beta4(omega)
        beta = np.sqrt(np.sqrt(b4))
        with np.errstate(divide="ignore"):
            ref = np.minimum(1.0 / beta, chain.x[-1] - chain.x[0])
        waves = (b4, beta)
    basis = Basis(chain, omega, short, ref, waves)
    ls, es = node_means(chain.by_member(ref).T), chain.node_stiffness
    if not chain.attached:  # no spring, mass or inertia: nothing to add (`_entries`)
        return basis.e0, basis.el, ls, es, None, None, chain.free
    om2 = np.zeros_like(omega) if chain.members.buckling else omega * omega
    nt = chain.k_t - chain.mass * om2[:, None]  # (n, N + 1)
    nr = chain.k_r - chain.inertia * om2[:, None]
    return basis.e0, basis.el, ls, es, nt, nr, chain.free


def band(
    e0: np.ndarray,
    el: np.ndarray,
    ls: np.ndarray,
    es: np.ndarray,
    nt: np.ndarray | None,
    nr: np.ndarray | None,
    free: np.ndarray,
) -> np.ndarray:
    """The banded system A from the members' basis end states, n systems at once.

    Parameters
    ----------
    e0, el : ndarray, shape (n, N, 4, 4)
        Basis end states of every member (`Basis`).
    ls, es : ndarray
        The nodes' `node_scales`, (n, N + 1) and (N + 1,) or (n, N + 1).
    nt, nr : ndarray, shape (n, N + 1), or None
        k_t - omega^2 m and k_r - omega^2 J at every node (None: no node has a spring,
        a mass or an inertia).
    free : ndarray of bool, shape (N + 1, 2)
        Unknown (not held) w and theta of every node.

    Returns
    -------
    ndarray, shape (n, 2 KL + KU + 1, 4 N)
        LAPACK band storage.
    """
    n, n_members = e0.shape[:2]
    layout = _layout(n_members, free.tobytes())
    ab = np.zeros((n, _ROWS * 4 * n_members))
    _fill(ab, layout.band, layout, e0, el, ls, es, nt, nr)
    return ab.reshape(n, _ROWS, 4 * n_members)


def dense(
    e0: np.ndarray,
    el: np.ndarray,
    ls: np.ndarray,
    es: np.ndarray,
    nt: np.ndarray | None,
    nr: np.ndarray | None,
    free: np.ndarray,
) -> np.ndarray:
    """The system A of `band` as full matrices, shape (n, 4 N, 4 N)."""
    n, n_members = e0.shape[:2]
    size = 4 * n_members
    layout = _layout(n_members, free.tobytes())
    a = np.zeros((n, size * size))
    _fill(a, layout.dense, layout, e0, el, ls, es, nt, nr)
    return a.reshape(n, size, size)


class _Layout(NamedTuple):
    """Where every nonzero entry of A comes from and where it goes.

    Entry k is ``(y[signed[k]] + c[coef[k]] z[second[k]]) s[scale[k]]``, with z the
    members' end states (e0 then el, flattened, and a zero), y = (z, -z) (the entry's
    sign: +-1, exact), c = (0, nt, nr) and s = (1, ls, ls^2/es, ls^3/es) of the nodes
    (the last two scaled down by the node's springs and masses, see `_entries`); it goes
    to ``dense[k]`` of the flattened full matrix and ``band[k]`` of the flattened band
    storage.
    """

    signed: np.ndarray
    second: np.ndarray
    coef: np.ndarray
    scale: np.ndarray
    dense: np.ndarray
    band: np.ndarray


@lru_cache(maxsize=64)
def _layout(n_members: int, free_bytes: bytes) -> _Layout:
    """The `_Layout` of a chain of ``n_members`` members whose nodes hold ``free``."""
    free = np.frombuffer(free_bytes, dtype=bool).reshape(n_members + 1, 2)
    nodes = n_members + 1
    zero = 32 * n_members  # the index of z's trailing zero
    size = 4 * n_members
    W, TH, M, V = 0, 1, 2, 3
    # c: 0 | nt (1 + j) | nr (1 + nodes + j);  s: 1 | st | sm | sv
    ONE, ST, SM, SV = 0, 1, 1 + nodes, 1 + 2 * nodes
    NT, NR = 1, 1 + nodes
    rows: list[tuple[int, int, float, int, int, int, int]] = []

    def state(member: int, end: int, what: int, q: int) -> int:
        return 16 * (n_members * end + member) + 4 * what + q

    def put(row: int, col0: int, member: int, end: int, sign: float, what: int,
            coef: int = -1, other: int = W, scale: int = ONE) -> None:
        for q in range(4):
            second = zero if coef < 0 else state(member, end, other, q)
            rows.append((row, col0 + q, sign, state(member, end, what, q), second,
                         0 if coef < 0 else coef, scale))

    for j in range(1, n_members):  # node j: rows 4 j - 2 .. 4 j + 1
        r, cl, cr = 4 * j - 2, 4 * (j - 1), 4 * j
        left, right = j - 1, j  # member j - 1 at its x = l, member j at x = 0
        put(r, cl, left, 1, 1.0, W)
        if free[j, 0]:
            put(r, cr, right, 0, -1.0, W)
            put(r + 1, cl, left, 1, -1.0, V, scale=SV + j)
            put(r + 1, cr, right, 0, 1.0, V, NT + j, W, SV + j)
        else:  # w = 0 on both sides instead of continuity and shear balance
            put(r + 1, cr, right, 0, 1.0, W)
        put(r + 2, cl, left, 1, 1.0, TH, scale=ST + j)
        if free[j, 1]:
            put(r + 2, cr, right, 0, -1.0, TH, scale=ST + j)
            put(r + 3, cl, left, 1, 1.0, M, scale=SM + j)
            put(r + 3, cr, right, 0, -1.0, M, NR + j, TH, SM + j)
        else:
            put(r + 3, cr, right, 0, 1.0, TH, scale=ST + j)
    # the ends: rows 0, 1 on member 0 at x = 0, rows 4N - 2, 4N - 1 on member N - 1 at l
    last = n_members - 1
    if free[0, 0]:
        put(0, 0, 0, 0, 1.0, V, NT, W, SV)
    else:
        put(0, 0, 0, 0, 1.0, W)
    if free[0, 1]:
        put(1, 0, 0, 0, -1.0, M, NR, TH, SM)
    else:
        put(1, 0, 0, 0, 1.0, TH, scale=ST)
    end = nodes - 1
    if free[-1, 0]:
        put(size - 2, size - 4, last, 1, -1.0, V, NT + end, W, SV + end)
    else:
        put(size - 2, size - 4, last, 1, 1.0, W)
    if free[-1, 1]:
        put(size - 1, size - 4, last, 1, 1.0, M, NR + end, TH, SM + end)
    else:
        put(size - 1, size - 4, last, 1, 1.0, TH, scale=ST + end)
    row, col, sign, first, second, coef, scale = (np.array(v) for v in zip(*rows, strict=True))
    return _Layout(
        signed=np.where(sign < 0.0, first + zero + 1, first),
        second=second,
        coef=coef,
        scale=scale,
        dense=row * size + col,
        band=(KL + KU + row - col) * size + col,
    )


#: entries of A computed at once (a few chunks of this size stay in the allocator's
#: heap: larger temporaries are fresh pages every time, several times slower)
_ENTRIES_AT_ONCE = 32768


def _fill(
    out: np.ndarray,
    where: np.ndarray,
    layout: _Layout,
    e0: np.ndarray,
    el: np.ndarray,
    ls: np.ndarray,
    es: np.ndarray,
    nt: np.ndarray | None,
    nr: np.ndarray | None,
) -> None:
    """Put the `_entries` of every system at ``out[t, where]``, a few rows at a time."""
    n = e0.shape[0]
    rows = max(1, _ENTRIES_AT_ONCE // len(layout.signed))
    if n <= rows:
        out[:, where] = _entries(layout, e0, el, ls, es, nt, nr)
        return
    for start in range(0, n, rows):
        sl = slice(start, start + rows)
        out[sl, where] = _entries(
            layout, e0[sl], el[sl], ls[sl], es if es.ndim == 1 else es[sl],
            None if nt is None else nt[sl], None if nr is None else nr[sl],
        )


def _entries(
    layout: _Layout,
    e0: np.ndarray,
    el: np.ndarray,
    ls: np.ndarray,
    es: np.ndarray,
    nt: np.ndarray | None,
    nr: np.ndarray | None,
) -> np.ndarray:
    """The nonzero entries of A (n, entries) in the order of ``layout`` (arguments as
    for `band`)."""
    n, nodes = ls.shape
    # s = (1, st, sm, sv) with st, sm, sv = ls, ls^2 / es, ls^3 / es, (n, N + 1) each
    s = np.empty((n, 1 + 3 * nodes))
    s[:, 0] = 1.0
    st, sm, sv = s[:, 1 : 1 + nodes], s[:, 1 + nodes : 1 + 2 * nodes], s[:, 1 + 2 * nodes :]
    st[...] = ls
    np.multiply(ls, ls, out=sm)
    sm /= es
    np.power(ls, 3.0, out=sv)
    sv /= es
    # rows that a stiff spring or a heavy mass dominates are scaled down to size one (no
    # spring or mass anywhere: nothing to scale, nor to add)
    if nt is not None and nr is not None and (np.count_nonzero(nt) or np.count_nonzero(nr)):
        sv[...] = sv / (1.0 + np.abs(nt) * sv)
        sm[...] = sm / (1.0 + np.abs(nr) * sm / st)
    else:
        nt = nr = None
    # y = (z, -z) of `_Layout`
    half = e0[0].size + el[0].size + 1
    z = np.empty((n, 2 * half))
    z[:, : e0[0].size] = e0.reshape(n, -1)
    z[:, e0[0].size : half - 1] = el.reshape(n, -1)
    z[:, half - 1] = 0.0
    np.negative(z[:, :half], out=z[:, half:])
    entries = z.take(layout.signed, axis=1)  # (the entries' signs)
    if nt is not None and nr is not None:
        c = np.concatenate([np.zeros((n, 1)), nt, nr], axis=1)
        entries = entries + c.take(layout.coef, axis=1) * z.take(layout.second, axis=1)
    entries *= s.take(layout.scale, axis=1)
    return entries


def log_det(
    chain: MemberChain,
    omega: np.ndarray,
    short: np.ndarray,
    keep: list[np.ndarray] | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """log |det A(omega)| and its sign for every trial (``short``: the basis, (N, n)).

    Up to `DENSE_MEMBERS` members A is factored as a full matrix (`dense_log_det`: the
    same pivots, fewer calls), beyond as a band. With ``keep`` (a list), the full
    matrices are appended to it (one array per chunk of trials; none for a band).
    """
    omega = np.asarray(omega, dtype=float)
    n = len(omega)
    chunk = max(1, _CHUNK // (_ROWS * 4 * chain.members.n))
    small = chain.members.n <= DENSE_MEMBERS
    if small and n <= chunk:  # (the usual case: one chunk)
        a = dense(*_parts(chain, omega, short))
        if keep is not None:
            keep.append(a)
        return dense_log_det(a)
    logs, signs = np.empty(n), np.empty(n)
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        parts = _parts(chain, omega[start:stop], short[:, start:stop])
        if small:
            a = dense(*parts)
            logs[start:stop], signs[start:stop] = dense_log_det(a)
            if keep is not None:
                keep.append(a)
        else:
            logs[start:stop], signs[start:stop] = band_log_det(band(*parts))
    return logs, signs


def dense_log_det(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """log |det A| and its sign of full systems ``a`` (n, size, size) (LU with partial
    pivoting, LAPACK's dgetrf: the pivots of `band_log_det`, all systems in one call)."""
    signs, logs = np.linalg.slogdet(a)
    return logs, signs


def band_log_det(ab: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """log |det A| and its sign of banded systems ``ab`` (n, 2 KL + KU + 1, size) (LU
    with partial pivoting, LAPACK's dgbtrf)."""
    n, size = ab.shape[0], ab.shape[2]
    diags = np.empty((n, size))
    swaps = np.zeros(n)
    order = np.arange(size)
    for t in range(n):
        lu, ipiv, info = lapack.dgbtrf(ab[t], KL, KU)
        diags[t] = lu[KL + KU]
        swaps[t] = np.count_nonzero(ipiv != order)
    with np.errstate(divide="ignore"):
        logs = np.sum(np.log(np.abs(diags)), axis=1)
    signs = np.prod(np.sign(diags), axis=1) * (-1.0) ** swaps
    return logs, signs


#: inverse-iteration steps of `null_vectors`: at a root found to the tolerance the
#: smallest singular value is about the tolerance times the next one (1e-12 by default),
#: and each step shrinks the other directions by that ratio squared
INVERSE_STEPS = 2


@lru_cache(maxsize=64)
def _starts(seed: int, size: int, counts: tuple[int, ...]) -> tuple[np.ndarray, ...]:
    """The random starts of `null_vectors` (read-only; the same draws every call)."""
    rng = np.random.default_rng(seed)
    out = tuple(rng.standard_normal((size, c)) for c in counts)
    for x in out:
        x.flags.writeable = False
    return out


def null_vectors(
    chain: MemberChain,
    omega: np.ndarray,
    short: np.ndarray,
    counts: list[int],
    seed: int = 0,
    systems: list[np.ndarray | None] | None = None,
) -> list[np.ndarray]:
    """``counts[t]`` orthonormal (near-)null vectors of A(omega[t]), each (count, N, 4).

    Inverse subspace iteration on A^T A from random starts: its smallest eigenvectors
    are the right singular vectors of the smallest singular values (a well-conditioned
    basis of the null space even when it has several dimensions), orthonormalized after
    every step (a single vector: normalized). ``systems[t]``, where given, is A(omega[t])
    as a full matrix already at hand (`.roots.Roots.systems`): the single vectors of those
    trials are iterated on them, all in each solve; the others on the band, one by one.
    """
    omega = np.asarray(omega, dtype=float)
    size = 4 * chain.members.n
    starts = _starts(seed, size, tuple(counts))
    out: list[np.ndarray | None] = [None] * len(omega)
    given = [] if systems is None else [
        t for t, a in enumerate(systems) if a is not None and counts[t] == 1
    ]
    if given:
        assert systems is not None
        matrices = np.stack([a for a in (systems[t] for t in given) if a is not None])
        start = np.stack([starts[t] for t in given])
        found = _dense_null_vectors(matrices, start)
        singular = np.flatnonzero(np.linalg.slogdet(matrices)[0] == 0.0 if found is None
                                  else np.zeros(0, dtype=bool))
        if len(singular):  # singular to LU at the root: move its diagonal by a rounding
            # error of its largest entry (as the band path moves omega by one), the null
            # vector by that over the second smallest singular value
            diagonal = np.arange(size)
            largest = np.abs(matrices[singular]).max(axis=(1, 2))
            matrices[singular[:, None], diagonal, diagonal] += 4.0 * _EPS * largest[:, None]
            found = _dense_null_vectors(matrices, start)
        if found is not None:
            for t, x in zip(given, found, strict=True):
                out[t] = x.reshape(1, chain.members.n, 4)
    rest = np.array([t for t, x in enumerate(out) if x is None], dtype=np.int64)
    chunk = max(1, _CHUNK // (_ROWS * size))
    for first in range(0, len(rest), chunk):
        part = rest[first : first + chunk]
        bands = _assemble(chain, omega[part], short[:, part])
        for t, ab in zip(part, bands, strict=True):
            lu, ipiv, info = lapack.dgbtrf(ab, KL, KU)
            if info > 0:  # an exactly zero pivot: move off the root by a rounding error
                moved = np.array([omega[t] * (1 + 4e-16)])
                ab = _assemble(chain, moved, short[:, t : t + 1])[0]
                lu, ipiv, info = lapack.dgbtrf(ab, KL, KU)
                if info > 0:  # a pivot of rounding size: make it that size (a tinier
                    # one overflows the inverse iteration's second solve)
                    diag = lu[KL + KU]
                    diag[diag == 0.0] = _EPS * max(1.0, float(np.abs(diag).max()))
            x = starts[t]
            for _ in range(INVERSE_STEPS):
                x, _info = lapack.dgbtrs(lu, KL, KU, x, ipiv, trans=1)
                x, _info = lapack.dgbtrs(lu, KL, KU, x, ipiv)
                if x.shape[1] == 1:
                    x = x / np.abs(x).max()  # no overflow in the norm
                    x = x / np.sqrt(x[:, 0] @ x[:, 0])
                else:
                    x = np.linalg.qr(x)[0]
            out[t] = x.T.reshape(-1, chain.members.n, 4)
    return [x for x in out if x is not None]


def _dense_null_vectors(a: np.ndarray, x: np.ndarray) -> np.ndarray | None:
    """The inverse iteration of `null_vectors` for single vectors of full systems ``a``
    (n, size, size) from starts ``x`` (n, size, 1), all in each solve: (n, size); None
    where a system is singular to LU (the band path then moves off it)."""
    try:
        inverse = np.linalg.inv(a)
    except np.linalg.LinAlgError:
        return None
    inverse_t = inverse.transpose(0, 2, 1)
    for _ in range(INVERSE_STEPS):
        x = inverse @ (inverse_t @ x)
        x /= np.abs(x).max(axis=1, keepdims=True)  # no overflow in the next step
    x = x[:, :, 0] / np.sqrt((x[:, :, 0] ** 2).sum(axis=1, keepdims=True))
    return x if np.all(np.isfinite(x)) else None
