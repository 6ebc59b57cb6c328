"""The beam as one banded system of member-local solutions (multiple shooting).

Every member carries four unknown coefficients of the exact solution of
``E I w'''' = omega^2 rho A w`` in a basis that is well conditioned at its nu:

- ``nu <= NU_TRANSFER``: its left-end state, scaled, ``(w0, theta0 s, M0 s^2/EI,
  V0 s^3/EI)`` with s = min(1 / beta, L) (`reference_length`), carried along by the
  Krylov-Duncan transfer matrix (series);
- ``nu > NU_TRANSFER``: ``a cos(beta x) + b sin(beta x) + c exp(-beta x) +
  e exp(-beta (l - x))``, whose four functions stay of size one at any nu.

Continuity of w and theta, balance of moment and shear (with the node's springs and
masses) and the end conditions make a square system A(omega) c = 0 of size 4 N with
five sub- and super-diagonals. It has no poles and no growing terms; its determinant
(LU with partial pivoting) is the refinement function of the roots, and its null vectors
are the mode shapes, coefficients included (inverse iteration).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.linalg import lapack

from .._timoshenko import S_SERIES, long_basis, transfer_matrix
from .member import NU_TRANSFER, transfer_phi
from .sweep import MemberChain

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
    "reference_length",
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


class Basis:
    """End states of every member's basis functions at a set of omegas.

    ``e0[t, m]`` and ``el[t, m]`` are 4 x 4: rows (w, theta, M, V) in SI units at x = 0
    and x = l of member m, columns its four basis coefficients, for trial t. ``short``
    (kinds, n) says which basis each member kind uses.
    """

    def __init__(self, chain: MemberChain, omega: np.ndarray, short: np.ndarray) -> None:
        kinds = chain.kind_members
        omega = np.asarray(omega, dtype=float)
        if kinds.loaded:
            e0, el = loaded_states(chain, omega)
            self.e0, self.el = e0[:, chain.kinds], el[:, chain.kinds]
            return
        if kinds.timoshenko:
            e0, el = timoshenko_states(chain, omega, short)
            self.e0, self.el = e0[:, chain.kinds], el[:, chain.kinds]
            return
        b4 = kinds.beta4(omega).T  # (n, kinds)
        short = short.T
        ref = reference_length(chain, omega).T if short.any() else None
        e0, el = euler_states(kinds.length[None, :], kinds.stiffness[None, :], b4, short, ref)
        if len(kinds.length) == chain.members.n and np.array_equal(
            chain.kinds, np.arange(chain.members.n)
        ):
            self.e0, self.el = e0, el
        else:
            self.e0, self.el = e0[:, chain.kinds], el[:, chain.kinds]


def euler_states(
    length: np.ndarray,
    ei: np.ndarray,
    b4: np.ndarray,
    short: np.ndarray,
    ref: np.ndarray | None,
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

    Returns
    -------
    e0, el : ndarray, shape (*b4.shape, 4, 4)
        At x = 0 and x = l: rows the state, columns the four coefficients.
    """
    parts = []
    if short.any():
        assert ref is not None
        parts.append(_short_states(np.where(short, b4, 0.0), length, ei, ref))
    if not short.all():
        beta = np.sqrt(np.sqrt(b4))
        beta_l = np.where(short, 1.0 / length, beta)
        parts.append(_long_states(beta_l * length, beta_l, ei))
    if len(parts) == 1:
        return parts[0]
    mask = short[..., None, None]
    return np.where(mask, parts[0][0], parts[1][0]), np.where(mask, parts[0][1], parts[1][1])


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
    b4: np.ndarray, length: np.ndarray, ei: np.ndarray, ref: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Transfer basis: coefficients (w0, theta0 s, M0 s^2/EI, V0 s^3/EI), s = ``ref``."""
    nu4 = b4 * length**4
    t = _transfer(*transfer_phi(nu4), b4, length, ei)
    d = [np.ones_like(nu4), 1.0 / ref, ei / ref**2, ei / ref**3]
    e0 = np.zeros((*nu4.shape, 4, 4))
    el = np.empty((*nu4.shape, 4, 4))
    for j in range(4):
        e0[..., j, j] = d[j]
        for i in range(4):
            el[..., i, j] = t[i][j] * d[j]
    return e0, el


def _long_states(
    nu: np.ndarray, beta: np.ndarray, ei: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Exponential basis: cos, sin, exp(-beta x), exp(-beta (l - x))."""
    e = np.exp(-nu)
    c, s = np.cos(nu), np.sin(nu)
    factor = [np.ones_like(nu), beta, ei * beta**2, ei * beta**3]
    # rows (w, theta, M, V) / factor at x = 0 and x = l
    signs0 = np.array([[1, 0, 1], [0, 1, -1], [-1, 0, 1], [0, -1, -1]], dtype=float)
    e0 = np.empty((*nu.shape, 4, 4))
    el = np.empty((*nu.shape, 4, 4))
    trig = [(c, s), (-s, c), (-c, -s), (s, -c)]
    for i in range(4):
        f = factor[i]
        for j in range(3):
            e0[..., i, j] = signs0[i, j] * f
        e0[..., i, 3] = e * f
        el[..., i, 0] = trig[i][0] * f
        el[..., i, 1] = trig[i][1] * f
        el[..., i, 2] = (e if i % 2 == 0 else -e) * f
        el[..., i, 3] = f
    return e0, el


def _transfer(
    p0: np.ndarray,
    p1: np.ndarray,
    p2: np.ndarray,
    p3: np.ndarray,
    b4: np.ndarray,
    x: np.ndarray,
    ei: np.ndarray,
) -> list[list[np.ndarray]]:
    """Transfer matrix of (w, theta, M, V) over a length x (Krylov-Duncan series)."""
    t11 = [[p0, x * p1], [b4 * x**3 * p3 / 6.0, p0]]
    t12 = [[x**2 * p2 / (2.0 * ei), x**3 * p3 / (6.0 * ei)], [x * p1 / ei, x**2 * p2 / (2.0 * ei)]]
    h = ei * ei * b4
    t21 = [[h * v for v in row] for row in t12]
    return [
        t11[0] + t12[0],
        t11[1] + t12[1],
        t21[0] + t11[0],
        t21[1] + t11[1],
    ]


def _node_scales(chain: MemberChain, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Reference length [m], (n, N + 1), and bending stiffness [N m^2], (N + 1,), of each
    node's equations (`node_scales` of the members' `reference_length` and E I)."""
    return node_scales(reference_length(chain, omega)[chain.kinds].T, chain.members.stiffness)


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
    ls = np.concatenate([s[:, :1], np.sqrt(s[:, :-1] * s[:, 1:]), s[:, -1:]], axis=1)
    es = np.concatenate(
        [ei[..., :1], np.sqrt(ei[..., :-1] * ei[..., 1:]), ei[..., -1:]], axis=-1
    )
    return ls, es


def _assemble(chain: MemberChain, omega: np.ndarray, short: np.ndarray) -> np.ndarray:
    """A(omega) in LAPACK band storage, shape (n, 2 KL + KU + 1, 4 N)."""
    return band(*_parts(chain, omega, short))


def _parts(
    chain: MemberChain, omega: np.ndarray, short: np.ndarray
) -> tuple[np.ndarray, ...]:
    """The arguments of `band` and `dense` for ``chain`` at ``omega``."""
    omega = np.asarray(omega, dtype=float)
    basis = Basis(chain, omega, short)
    om2 = np.zeros_like(omega) if chain.members.buckling else omega * omega
    ls, es = _node_scales(chain, omega)
    nt = chain.k_t[None, :] - chain.mass[None, :] * om2[:, None]  # (n, N + 1)
    nr = chain.k_r[None, :] - chain.inertia[None, :] * om2[:, None]
    return basis.e0, basis.el, ls, es, nt, nr, chain.free


def band(
    e0: np.ndarray,
    el: np.ndarray,
    ls: np.ndarray,
    es: np.ndarray,
    nt: np.ndarray,
    nr: np.ndarray,
    free: np.ndarray,
) -> np.ndarray:
    """The banded system A from the members' basis end states, n systems at once.

    Parameters
    ----------
    e0, el : ndarray, shape (n, N, 4, 4)
        Basis end states of every member (`Basis`).
    ls, es : ndarray
        The nodes' `node_scales`, (n, N + 1) and (N + 1,) or (n, N + 1).
    nt, nr : ndarray, shape (n, N + 1)
        k_t - omega^2 m and k_r - omega^2 J at every node.
    free : ndarray of bool, shape (N + 1, 2)
        Unknown (not held) w and theta of every node.

    Returns
    -------
    ndarray, shape (n, 2 KL + KU + 1, 4 N)
        LAPACK band storage.
    """
    n, n_members = e0.shape[:2]
    block, left, right = _equations(e0, el, ls, es, nt, nr, free)
    ab = np.zeros((n, _ROWS, n_members, 4))  # band storage, columns as (member, q)
    if block is not None:
        rows, cols, qs = _interior_band(n_members)
        ab[:, rows, cols, qs] = block
    r_, q_ = _END_ROWS
    ab[:, KL + KU + r_ - q_, 0, q_] = left
    ab[:, KL + KU + 2 + r_ - q_, n_members - 1, q_] = right
    return ab.reshape(n, _ROWS, 4 * n_members)


def dense(
    e0: np.ndarray,
    el: np.ndarray,
    ls: np.ndarray,
    es: np.ndarray,
    nt: np.ndarray,
    nr: np.ndarray,
    free: np.ndarray,
) -> np.ndarray:
    """The system A of `band` as full matrices, shape (n, 4 N, 4 N)."""
    n, n_members = e0.shape[:2]
    size = 4 * n_members
    block, left, right = _equations(e0, el, ls, es, nt, nr, free)
    a = np.zeros((n, size, size))
    if block is not None:  # node j: rows 4 j - 2 .. 4 j + 1, columns 4 (j - 1) .. 4 j + 3
        for j in range(1, n_members):
            a[:, 4 * j - 2 : 4 * j + 2, 4 * j - 4 : 4 * j + 4] = block[:, j - 1]
    a[:, :2, :4] = left
    a[:, size - 2 :, size - 4 :] = right
    return a


def _equations(
    e0: np.ndarray,
    el: np.ndarray,
    ls: np.ndarray,
    es: np.ndarray,
    nt: np.ndarray,
    nr: np.ndarray,
    free: np.ndarray,
) -> tuple[np.ndarray | None, np.ndarray, np.ndarray]:
    """The rows of A: every interior node's 4 x 8 block (n, N - 1, 4, 8) (None for one
    member) and the 2 x 4 end blocks (n, 2, 4) (arguments as for `band`)."""
    n, n_members = e0.shape[:2]
    st, sm, sv = ls, ls**2 / es, ls**3 / es  # (n, N + 1)
    # rows that a stiff spring or a heavy mass dominates are scaled down to size one
    sv = sv / (1.0 + np.abs(nt) * sv)
    sm = sm / (1.0 + np.abs(nr) * sm / st)
    W, TH, M, V = 0, 1, 2, 3
    block = None
    # interior nodes j = 1..N-1: rows 4j-2..4j+1, columns of members j-1 and j
    if n_members > 1:
        zl, zr = el[:, :-1], e0[:, 1:]  # (n, N-1, 4, 4)
        j = slice(1, n_members)
        stj, smj, svj = st[:, j, None], sm[:, j, None], sv[:, j, None]
        block = np.empty((n, n_members - 1, 4, 8))
        block[..., 0, :4] = zl[..., W, :]
        block[..., 0, 4:] = -zr[..., W, :]
        block[..., 1, :4] = -zl[..., V, :] * svj
        block[..., 1, 4:] = (zr[..., V, :] + nt[:, j, None] * zr[..., W, :]) * svj
        block[..., 2, :4] = zl[..., TH, :] * stj
        block[..., 2, 4:] = -zr[..., TH, :] * stj
        block[..., 3, :4] = zl[..., M, :] * smj
        block[..., 3, 4:] = (-zr[..., M, :] + nr[:, j, None] * zr[..., TH, :]) * smj
        held_w = np.flatnonzero(~free[j, 0])
        if len(held_w):  # w = 0 on both sides instead of continuity and shear balance
            block[:, held_w, 0, 4:] = 0.0
            block[:, held_w, 1, :4] = 0.0
            block[:, held_w, 1, 4:] = zr[:, held_w, W, :]
        held_t = np.flatnonzero(~free[j, 1])
        if len(held_t):
            block[:, held_t, 2, 4:] = 0.0
            block[:, held_t, 3, :4] = 0.0
            block[:, held_t, 3, 4:] = zr[:, held_t, TH, :] * st[:, j][:, held_t, None]
    # the left end: rows 0, 1 on member 0 at x = 0
    z = e0[:, 0]
    left = [
        (z[:, V] + nt[:, :1] * z[:, W]) * sv[:, :1] if free[0, 0] else z[:, W],
        (-z[:, M] + nr[:, :1] * z[:, TH]) * sm[:, :1] if free[0, 1] else z[:, TH] * st[:, :1],
    ]
    # the right end: rows 4N-2, 4N-1 on member N-1 at x = l
    z = el[:, -1]
    right = [
        (-z[:, V] + nt[:, -1:] * z[:, W]) * sv[:, -1:] if free[-1, 0] else z[:, W],
        (z[:, M] + nr[:, -1:] * z[:, TH]) * sm[:, -1:] if free[-1, 1] else z[:, TH] * st[:, -1:],
    ]
    return block, np.stack(left, axis=1), np.stack(right, axis=1)


#: (r, q) of the 2 x 4 end blocks
_END_ROWS = np.meshgrid(np.arange(2), np.arange(4), indexing="ij")


@lru_cache(maxsize=64)
def _interior_band(n_members: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Band row, member and q of entry (r, q) of every interior node's 4 x 8 block, each
    (N - 1, 4, 8): the block of node j couples members j - 1 (q < 4) and j (q >= 4)."""
    r = np.arange(4)[None, :, None]
    q = np.arange(8)[None, None, :]
    node = np.arange(n_members - 1)[:, None, None]
    shape = (n_members - 1, 4, 8)
    rows = np.broadcast_to(KL + KU + 2 + r - q, shape)
    cols = np.broadcast_to(q // 4 + node, shape)
    return rows, cols, np.broadcast_to(q % 4, shape)


def log_det(
    chain: MemberChain, omega: np.ndarray, short: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """log |det A(omega)| and its sign for every trial (``short``: the basis, (N, n)).

    Up to `DENSE_MEMBERS` members A is factored as a full matrix (`dense_log_det`: the
    same pivots, fewer calls), beyond as a band.
    """
    omega = np.asarray(omega, dtype=float)
    n = len(omega)
    chunk = max(1, _CHUNK // (_ROWS * 4 * chain.members.n))
    logs, signs = np.empty(n), np.empty(n)
    small = chain.members.n <= DENSE_MEMBERS
    for start in range(0, n, chunk):
        stop = min(n, start + chunk)
        parts = _parts(chain, omega[start:stop], short[:, start:stop])
        if small:
            logs[start:stop], signs[start:stop] = dense_log_det(dense(*parts))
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


def null_vectors(
    chain: MemberChain, omega: np.ndarray, short: np.ndarray, counts: list[int], seed: int = 0
) -> list[np.ndarray]:
    """``counts[t]`` orthonormal (near-)null vectors of A(omega[t]), each (count, N, 4)."""
    omega = np.asarray(omega, dtype=float)
    size = 4 * chain.members.n
    chunk = max(1, _CHUNK // (_ROWS * size))
    rng = np.random.default_rng(seed)
    out: list[np.ndarray] = []
    for start in range(0, len(omega), chunk):
        stop = min(len(omega), start + chunk)
        bands = _assemble(chain, omega[start:stop], short[:, start:stop])
        for t in range(stop - start):
            lu, ipiv, info = lapack.dgbtrf(bands[t], KL, KU)
            if info > 0:  # an exactly zero pivot: move off the root by a rounding error
                moved = np.array([omega[start + t] * (1 + 4e-16)])
                ab = _assemble(chain, moved, short[:, start + t : start + t + 1])[0]
                lu, ipiv, info = lapack.dgbtrf(ab, KL, KU)
                if info > 0:  # a pivot of rounding size: make it that size (a tinier
                    # one overflows the inverse iteration's second solve)
                    diag = lu[KL + KU]
                    diag[diag == 0.0] = _EPS * max(1.0, float(np.abs(diag).max()))
            # inverse subspace iteration on A^T A: its smallest eigenvectors are the right
            # singular vectors of the smallest singular values (a well-conditioned basis
            # of the null space even when it has several dimensions)
            x = rng.standard_normal((size, counts[start + t]))
            for _ in range(3):
                x, _info = lapack.dgbtrs(lu, KL, KU, x, ipiv, trans=1)
                x, _info = lapack.dgbtrs(lu, KL, KU, x, ipiv)
                x, _ = np.linalg.qr(x)
            out.append(x.T.reshape(-1, chain.members.n, 4))
    return out
