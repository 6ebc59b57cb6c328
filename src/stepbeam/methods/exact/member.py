"""The uniform Euler-Bernoulli member at frequency omega: dynamic stiffness and transfer.

A member of length l, bending stiffness E I and mass per length rho A vibrating at omega
has ``beta^4 = omega^2 rho A / (E I)`` and the non-dimensional frequency ``nu = beta l``.
Every quantity here is a function of nu (or of ``u = nu^4``) evaluated for arrays of
members and trial frequencies at once.

Dynamic stiffness
-----------------
End displacements ``d = (w1, theta1, w2, theta2)``, end forces ``p = K d`` (forces and
moments applied to the member, positive with w and theta)::

    K = E I / l^3 * [[ k1,     k2 l,    -k4,     k5 l  ],
                     [ k2 l,   k3 l^2,  -k5 l,   k6 l^2],
                     [-k4,    -k5 l,     k1,    -k2 l  ],
                     [ k5 l,   k6 l^2,  -k2 l,   k3 l^2]]

with ``D = 1 - cos nu cosh nu`` and (Williams & Kennedy; Banerjee)::

    k1 = nu^3 (cos sinh + sin cosh) / D     k4 = nu^3 (sinh + sin) / D
    k2 = nu^2  sin sinh             / D     k5 = nu^2 (cosh - cos) / D
    k3 = nu   (sin cosh - cos sinh) / D     k6 = nu   (sinh - sin) / D

For ``nu > NU_SERIES`` they are written with every term divided by cosh nu (no overflow at
any nu); below it each k_j is a power series in u = nu^4 whose coefficients are derived
once, exactly, with `fractions.Fraction` (the closed forms cancel there: D ~ nu^4 / 6).

Transfer matrix
---------------
The state ``z = (w, theta, M, V)`` with M = E I w'', V = E I w''' is carried over a length
x by the Krylov-Duncan functions, written here as ``phi_k(u) = k! sum_j u^j / (4 j + k)!``
(`transfer`). For short members (nu <= `NU_TRANSFER`) the sweep condenses the beam with
them instead of K, which avoids the loss of digits of stiffness methods with many short
members.

References
----------
W. H. Wittrick, F. W. Williams, A general algorithm for computing natural frequencies of
elastic structures, Q. J. Mech. Appl. Math. 24 (1971) 263-284.
F. W. Williams, D. Kennedy, Reliable use of determinants to solve non-linear structural
eigenvalue problems efficiently, Int. J. Numer. Meth. Eng. 26 (1988) 1825-1841.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from fractions import Fraction
from functools import cached_property, lru_cache
from typing import NamedTuple

import numpy as np

__all__ = [
    "NU_SERIES",
    "NU_TRANSFER",
    "Member",
    "MemberRows",
    "StiffnessBlocks",
    "TransferTerms",
    "clamped_count",
    "member_rows",
    "stiffness_blocks",
    "stiffness_coefficients",
    "transfer_factors",
    "transfer_phi",
    "transfer_rows",
    "transfer_terms",
]

#: Below this nu the k_j, D and det T12 come from their series in u = nu^4 (the closed
#: forms lose about 3 eps / nu^4 relative there; docs/exact.md has the measurement).
NU_SERIES = 1.5
#: Members with nu at or below this are condensed with their transfer matrix.
NU_TRANSFER = 1.0
_TERMS = 12  # series terms in u; converged to < 1e-17 for u <= 1 (radius 4.73^4 ~ 500)
#: numbers as 0-d arrays: operations on short arrays with them skip converting a Python
#: float (the same results, in about two thirds of the time)
_ZERO, _HALF, _ONE, _TWO, _FOUR, _SIX, _MINUS_ONE, _PI = (
    np.array(x) for x in (0.0, 0.5, 1.0, 2.0, 4.0, 6.0, -1.0, np.pi)
)
_SERIES_BELOW, _TRANSFER_BELOW, _FINITE = (
    np.array(x) for x in (NU_SERIES, NU_TRANSFER, 1e3)
)


# --------------------------------------------------------------------------- exact series
def _taylor(kind: str, order: int) -> list[Fraction]:
    """Taylor coefficients of cos, sin, cosh, sinh up to nu^order."""
    out = [Fraction(0)] * (order + 1)
    for n in range(order + 1):
        fact = Fraction(1, math.factorial(n))
        if kind == "cosh" and n % 2 == 0:
            out[n] = fact
        elif kind == "sinh" and n % 2 == 1:
            out[n] = fact
        elif kind == "cos" and n % 2 == 0:
            out[n] = fact * (-1) ** (n // 2)
        elif kind == "sin" and n % 2 == 1:
            out[n] = fact * (-1) ** (n // 2)
    return out


def _mul(a: list[Fraction], b: list[Fraction]) -> list[Fraction]:
    order = len(a) - 1
    out = [Fraction(0)] * (order + 1)
    for i, ai in enumerate(a):
        if ai:
            for j in range(order + 1 - i):
                out[i + j] += ai * b[j]
    return out


def _in_u(poly: list[Fraction], shift: int, terms: int) -> list[Fraction]:
    """Coefficients a_j of poly(nu) = nu^shift * sum_j a_j u^j (checks the other powers)."""
    for n, c in enumerate(poly[: 4 * terms + shift]):
        if c and (n < shift or (n - shift) % 4):
            raise AssertionError(f"unexpected power nu^{n} in a series")
    return [poly[shift + 4 * j] for j in range(terms)]


def _divide(p: list[Fraction], q: list[Fraction]) -> list[Fraction]:
    """Series coefficients of p(u) / q(u)."""
    out: list[Fraction] = []
    for n in range(len(p)):
        acc = p[n] - sum((out[k] * q[n - k] for k in range(n)), Fraction(0))
        out.append(acc / q[0])
    return out


def _derive_series(terms: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Exact series (as floats) of k1..k6, of D / u, of det T12 and of phi_0..phi_3."""
    order = 4 * terms + 8
    c, s = _taylor("cos", order), _taylor("sin", order)
    ch, sh = _taylor("cosh", order), _taylor("sinh", order)
    one = [Fraction(1)] + [Fraction(0)] * order
    minus_cch = [-x for x in _mul(c, ch)]
    d = [a + b for a, b in zip(one, minus_cch, strict=True)]
    q = _in_u(d, 4, terms)  # D = u Q(u)
    numerators = [
        (_in_u([a + b for a, b in zip(_mul(c, sh), _mul(s, ch), strict=True)], 1, terms)),
        (_in_u(_mul(s, sh), 2, terms)),
        (_in_u([a - b for a, b in zip(_mul(s, ch), _mul(c, sh), strict=True)], 3, terms)),
        (_in_u([a + b for a, b in zip(sh, s, strict=True)], 1, terms)),
        (_in_u([a - b for a, b in zip(ch, c, strict=True)], 2, terms)),
        (_in_u([a - b for a, b in zip(sh, s, strict=True)], 3, terms)),
    ]
    # k1 = nu^3 nu P / (u Q) etc.: every k_j is P_j(u) / Q(u)
    k_series = np.array([[float(x) for x in _divide(p, q)] for p in numerators])
    phi = [
        [Fraction(math.factorial(k), math.factorial(4 * j + k)) for j in range(terms)]
        for k in range(4)
    ]
    # det T12 = l^4 / (E I)^2 * (phi2^2 / 4 - phi1 phi3 / 6)
    g = [a / 4 - b / 6 for a, b in zip(_mul(phi[2], phi[2]), _mul(phi[1], phi[3]), strict=True)]
    return (
        k_series,
        np.array([float(x) for x in q]),
        np.array([float(x) for x in g]),
        np.array([[float(x) for x in row] for row in phi]),
    )


_K_SERIES, _Q_SERIES, _G_SERIES, _PHI_SERIES = _derive_series(_TERMS)
#: k1..k6 and Q as one table, evaluated together (one Horner loop for all seven)
_KQ_SERIES = np.vstack([_K_SERIES, _Q_SERIES])
#: the order of k1..k6 in `_coefficient_rows` (rows that take the same power of nu side
#: by side): k1, k4, k3, k6, k5, k2 ...
_ORDER = np.array([0, 3, 2, 5, 4, 1])
#: ... and where k1..k6 are in it
_K_AT = np.argsort(_ORDER)
#: k1..k6 (in that order) and Q, and these and phi_0..phi_3, the tables of `_series_rows`
#: (and "phi": those of `transfer_phi`)
_TABLES = {
    "k": np.vstack([_K_SERIES[_ORDER], _Q_SERIES]),
    "k+phi": np.vstack([_K_SERIES[_ORDER], _Q_SERIES, _PHI_SERIES]),
}
#: entries (members x trials) up to which `_series_rows` works on a copy of its table
#: per entry (every operation on contiguous operands of one shape: the least overhead;
#: at most 12 x 11 x 512 numbers per cached size)
_EXPAND = 512


def _horner(coefficients: np.ndarray, u: np.ndarray) -> np.ndarray:
    """sum_j c_j u^j by Horner's rule; ``coefficients`` (terms,) or (series, terms), the
    latter giving all series at once, shape (series, *u.shape) (the same operations, so
    the same rounding, as one series at a time)."""
    u = np.asarray(u, dtype=float)
    if coefficients.ndim == 1:
        return _horner_rows(coefficients, u)
    table = coefficients.T.reshape(coefficients.shape[::-1] + (1,) * u.ndim)
    return _horner_rows(table, u)


def _horner_rows(table: np.ndarray | Sequence[np.ndarray], u: np.ndarray) -> np.ndarray:
    """sum_j table[j] u^j by Horner's rule, ``table`` (terms, ...) broadcast against ``u``
    (one multiplication and one addition per term and entry, in place)."""
    out = np.asarray(table[-1] * u)
    out += table[-2]
    for c in table[-3::-1]:
        out *= u
        out += c
    return out


def _series_rows(name: str, u: np.ndarray) -> np.ndarray:
    """`_horner` of every row of the table ``name`` of `_TABLES` (series, terms), each at
    its own row of ``u`` (series, size); shape (series, size)."""
    size = u.shape[1]
    if size <= _EXPAND:
        return _horner_rows(_expanded(name, size), u)
    return _horner_rows(_TABLES[name].T[:, :, None], u)


@lru_cache(maxsize=32)
def _expanded(name: str, size: int) -> tuple[np.ndarray, ...]:
    """The table ``name`` of `_TABLES` as its terms, each (series, size), read-only."""
    table = _TABLES[name].T
    out = np.ascontiguousarray(np.broadcast_to(table[:, :, None], (*table.shape, size)))
    out.flags.writeable = False
    return tuple(out)


# --------------------------------------------------------------------------- member values
#: terms of `transfer_phi`: for u = nu^4 <= 61 (nu <= 2.8) the terms left out are below
#: 1e-17 of the sum; at the transfer basis's u <= NU_TRANSFER^4 = 1 below 1/28! ~ 3e-30,
#: and the doubles are those of all `_TERMS` (checked at 2e5 points of [0, 1])
TRANSFER_TERMS = 7
_PHI_TRANSFER = np.ascontiguousarray(_PHI_SERIES[:, :TRANSFER_TERMS])
_TABLES["phi"] = _PHI_TRANSFER
assert NU_TRANSFER <= 2.8


def transfer_phi(u: np.ndarray) -> np.ndarray:
    """Krylov-Duncan series phi_k(u) = k! sum_j u^j / (4j + k)!, k = 0..3, for u <= 61
    (`TRANSFER_TERMS` terms), shape (4, *u.shape)."""
    u = np.asarray(u, dtype=float)
    size = u.size
    if size > _EXPAND:
        return _horner(_PHI_TRANSFER, u)
    # (the same operations on operands of one shape: `_series_rows`)
    at = np.empty((4, size))
    at[...] = u.reshape(size)
    return _horner_rows(_expanded("phi", size), at).reshape(4, *u.shape)


def stiffness_coefficients(nu: np.ndarray) -> tuple[np.ndarray, ...]:
    """k1..k6 (see the module docstring) and the scaled determinant D / cosh(nu).

    Returns
    -------
    tuple of ndarray
        ``(k1, k2, k3, k4, k5, k6, d_scaled)``; ``d_scaled`` has the sign of D, which
        together with ``floor(nu / pi)`` gives the clamped-clamped count (`clamped_count`).
    """
    k, _ = _coefficient_rows(np.asarray(nu, dtype=float))
    return (*(k[j] for j in _K_AT), k[6])


def _coefficient_rows(
    nu: np.ndarray, transfer: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray | None]:
    """k1, k4, k3, k6, k5, k2 (`_ORDER`) and D / cosh(nu) as one array (7, *nu.shape)
    and, where ``transfer`` (a mask), phi_0..phi_3 of nu^4 (of 0 elsewhere), (4, ...).

    The closed forms with every term divided by cosh nu above `NU_SERIES`, the series
    in u = nu^4 at or below it (all series in one Horner loop); every entry by the
    operations of the formulas one at a time, a few entries per array operation.
    """
    small = nu <= _SERIES_BELOW
    many = np.count_nonzero(small)
    all_small, any_small = many == small.size, many > 0
    phi = None
    if any_small:
        u = nu**_FOUR if all_small else np.where(small, nu, _ZERO) ** _FOUR
        size = u.size
        at = np.empty((7 if transfer is None else 11, size))  # u of each series
        at[:7] = u.reshape(size)
        if transfer is not None:  # where(transfer, nu, 0)^4 (transfer implies small)
            np.multiply(u.reshape(size), transfer.reshape(size), out=at[7])
            at[8:] = at[7]
        series = _series_rows("k" if transfer is None else "k+phi", at).reshape(-1, *u.shape)
        if transfer is not None:
            phi = series[7:]
        d_series = series[6]  # u Q / cosh(nu)
        d_series *= u
        d_series /= np.cosh(nu if all_small else np.minimum(nu, _FINITE))
        if all_small:
            return series[:7], phi
        nu = np.where(small, _TWO, nu)  # the series serve there; keep the closed forms finite
    elif transfer is not None:
        phi = _horner(_PHI_SERIES, np.where(transfer, nu, _ZERO) ** _FOUR)
    trig = np.empty((4, *nu.shape))  # cos, sin, tanh, sech
    e = np.exp(-nu)
    e2 = e * e
    one_e2 = _ONE + e2
    np.divide(_TWO * e, one_e2, out=trig[3])
    np.divide(_ONE - e2, one_e2, out=trig[2])
    c, s = np.cos(nu, out=trig[0]), np.sin(nu, out=trig[1])
    tanh, sech = trig[2], trig[3]
    nu2 = nu * nu
    k = np.empty((7, *nu.shape))
    d_scaled = np.subtract(sech, c, out=k[6])
    # k1 = nu^3 (c tanh + s), k4 = nu^3 (tanh + s sech), k3 = nu (s - c tanh),
    # k6 = nu (tanh - s sech), k5 = nu^2 (1 - c sech), k2 = nu^2 s tanh; all / d_scaled
    products = trig[0:2] * trig[2:4]  # c tanh, s sech
    np.add(trig[1:3], products, out=k[0:2])
    np.subtract(trig[1:3], products, out=k[2:4])
    np.subtract(_ONE, c * sech, out=k[4])
    np.multiply(nu2 * s, tanh, out=k[5])
    k[0:2] *= nu2 * nu
    k[2:4] *= nu
    k[4] *= nu2
    k[:6] /= d_scaled
    if any_small:
        return np.where(small, series[:7], k), phi
    return k, phi


def clamped_count(nu: np.ndarray, d_scaled: np.ndarray) -> np.ndarray:
    """J0: clamped-clamped natural frequencies of the member below nu (Wittrick-Williams).

    ``J0 = j - (1 - (-1)^j sgn D) / 2`` with ``j = floor(nu / pi)``; the roots of
    ``cos nu cosh nu = 1`` are 4.730, 7.853, 10.996, ...
    """
    j = np.floor(nu / _PI)
    # j - 1 where (-1)^j sgn D = -1 (D >= 0 counting as positive, NaN as negative)
    odd = np.fmod(j, _TWO) != _ZERO
    return np.asarray(j - (odd == (d_scaled >= _ZERO))).astype(np.int64)


class StiffnessBlocks(NamedTuple):
    """The member's dynamic stiffness as SI entries, with its nu and J0.

    ``K11 = [[a, b], [b, c]]``, ``K22 = [[a, -b], [-b, c]]``, ``K12 = [[pww, pwt],
    [ptw, ptt]]`` with ``ptw = -pwt`` (dofs w [m], theta [rad]); every field has the
    broadcast shape of the inputs of `stiffness_blocks`.
    """

    a: np.ndarray
    b: np.ndarray
    c: np.ndarray
    pww: np.ndarray
    pwt: np.ndarray
    ptt: np.ndarray
    nu: np.ndarray
    j0: np.ndarray


def stiffness_blocks(length: np.ndarray, ei: np.ndarray, b4: np.ndarray) -> StiffnessBlocks:
    """K of Euler-Bernoulli members as SI entries (module docstring), and their J0.

    Parameters
    ----------
    length, ei : ndarray
        Member length l [m] and bending stiffness E I [N m^2].
    b4 : ndarray
        beta^4 = omega^2 rho A / (E I) [1/m^4]; all three broadcast together (e.g.
        members x trials, or pairs x members).

    Returns
    -------
    StiffnessBlocks
        a, b, c, pww, pwt, ptt [N/m, N, N m], nu and the clamped-clamped count J0.
    """
    rows = member_rows(length, ei, b4, transfer=False)
    a, pww, c, ptt, pwt, b = rows.k
    return StiffnessBlocks(a=a, b=b, c=c, pww=pww, pwt=pwt, ptt=ptt, nu=rows.nu, j0=rows.j0)


class MemberRows(NamedTuple):
    """`StiffnessBlocks` as one array, with what the transfer form needs.

    ``k`` (6, ...) holds a, pww, c, ptt, pwt, b [N/m, N, N m] (the order of
    `_coefficient_rows`); ``short`` is nu <= `NU_TRANSFER` and ``phi`` (4, ...), where
    a member is short at some trial, phi_0..phi_3 of nu^4 where short and of 0
    elsewhere (`transfer_phi`), else None.
    """

    k: np.ndarray
    nu: np.ndarray
    j0: np.ndarray
    short: np.ndarray
    phi: np.ndarray | None


def member_rows(
    length: np.ndarray, ei: np.ndarray, b4: np.ndarray, transfer: bool = True
) -> MemberRows:
    """`stiffness_blocks` as one array (`MemberRows`) and, with ``transfer``, the transfer
    series of the members short at some trial (both series in one Horner loop).

    Parameters as for `stiffness_blocks`; every entry is computed as it would be one
    quantity at a time (the same operations in the same order).
    """
    nu = length * np.sqrt(np.sqrt(b4))
    short = np.asarray(nu <= _TRANSFER_BELOW)
    series = transfer and np.count_nonzero(short) > 0
    coefficients, phi = _coefficient_rows(nu, short if series else None)
    k = coefficients[:6]  # k1, k4, k3, k6, k5, k2 (`_ORDER`)
    k *= ei / length**3  # a = scale k1, pww = -scale k4, c = scale k3 l^2, ...
    k[1] *= _MINUS_ONE
    k[2:4] *= length**2
    k[4:6] *= length
    return MemberRows(
        k=k, nu=nu, j0=clamped_count(nu, coefficients[6]), short=short, phi=phi
    )


class TransferTerms(NamedTuple):
    """The distinct entries of a short member's transfer matrix of (w, theta, M, V).

    ``T11 = T22 = [[tp, tq], [tr, tp]]``, ``T12 = [[te, tf], [tg, te]]``,
    ``T21 = th T12 = [[th_te, th_tf], [th_tg, th_te]]`` (each of these computed in the
    factor form of `transfer_rows`: th times the T12 entry to rounding).
    """

    tp: np.ndarray
    tq: np.ndarray
    tr: np.ndarray
    te: np.ndarray
    tf: np.ndarray
    tg: np.ndarray
    th: np.ndarray
    th_te: np.ndarray
    th_tf: np.ndarray
    th_tg: np.ndarray


def transfer_terms(
    length: np.ndarray, ei: np.ndarray, b4: np.ndarray, u: np.ndarray
) -> TransferTerms:
    """The transfer matrix entries of Euler-Bernoulli members (Krylov-Duncan series).

    Parameters
    ----------
    length, ei, b4 : ndarray
        As for `stiffness_blocks`.
    u : ndarray
        nu^4 where the series is wanted (small), 0 elsewhere.
    """
    factors = transfer_factors(length, ei)
    rows = transfer_rows(factors, b4 * factors[L4_ROW], _horner(_PHI_SERIES, u))
    return TransferTerms(*rows)


#: the rows of `transfer_factors`: the 10 of `transfer_rows`, then l^4
L4_ROW = 10
#: `transfer_rows`' rows 0..5 and 7..9: phi_k times its factor, and which phi_k
_PHI_ROWS = np.array([0, 1, 3, 2, 3, 1])
_PHI_PRODUCTS = np.array([2, 3, 1])


def _broadcast(*shapes: tuple[int, ...]) -> tuple[int, ...]:
    """`numpy.broadcast_shapes` of a few short shapes, in Python (numpy's raises where
    they do not broadcast)."""
    ndim = max(len(s) for s in shapes)
    out = [1] * ndim
    for shape in shapes:
        for i, d in enumerate(shape, start=ndim - len(shape)):
            if d != 1 and out[i] != d:
                if out[i] != 1:
                    return tuple(np.broadcast_shapes(*shapes))
                out[i] = d
    return tuple(out)


def transfer_factors(length: np.ndarray, ei: np.ndarray) -> np.ndarray:
    """The member factors of `transfer_rows`, (11, *broadcast shape): 1, l, 1 / (6 l),
    l^2 / (2 EI), l^3 / (6 EI), l / EI, EI^2 / l^4, EI / (2 l^2), EI / (6 l), EI / l^3,
    and l^4 (to form u = beta^4 l^4)."""
    length, ei = np.asarray(length, dtype=float), np.asarray(ei, dtype=float)
    out = np.empty((11, *_broadcast(length.shape, ei.shape)))
    l2 = length * length
    out[0] = 1.0
    out[1] = length
    np.divide(_ONE, _SIX * length, out=out[2])
    np.divide(l2, _TWO * ei, out=out[3])
    np.divide(l2 * length, _SIX * ei, out=out[4])
    np.divide(length, ei, out=out[5])
    np.divide(ei, l2, out=out[7])
    np.multiply(out[7], out[7], out=out[6])
    out[7] /= _TWO
    np.divide(ei, _SIX * length, out=out[8])
    np.divide(ei, l2 * length, out=out[9])
    np.multiply(l2, l2, out=out[10])
    return out


def transfer_rows(
    factors: np.ndarray, u: np.ndarray, phi: np.ndarray, out: np.ndarray | None = None
) -> np.ndarray:
    """`TransferTerms` (tp, tq, tr, te, tf, tg, th) and th te, th tf, th tg (the entries
    of T21 = th T12) as one array (10, ...) (or into ``out``).

    Parameters
    ----------
    factors : ndarray
        `transfer_factors` of the members, (11, ...).
    u : ndarray
        nu^4 = beta^4 l^4.
    phi : ndarray
        phi_0..phi_3 (`transfer_phi`), (4, ...).

    Every row is a member factor times phi_k, times u in tr and in the T21 entries:
    tp = phi_0, tq = l phi_1, tr = u phi_3 / (6 l), te = l^2 phi_2 / (2 EI),
    tf = l^3 phi_3 / (6 EI), tg = l phi_1 / EI, th = EI^2 beta^4 = u EI^2 / l^4,
    th te = u EI phi_2 / (2 l^2), th tf = u EI phi_3 / (6 l), th tg = u EI phi_1 / l^3.
    """
    if out is None:
        out = np.empty((10, *_broadcast(factors.shape[1:], u.shape, phi.shape[1:])))
    np.multiply(phi.take(_PHI_ROWS, axis=0), factors[:6], out=out[:6])
    np.multiply(phi.take(_PHI_PRODUCTS, axis=0), factors[7:10], out=out[7:])
    np.multiply(factors[6], u, out=out[6])
    out[2] *= u
    out[7:] *= u
    return out


class Member:
    """Geometry of the members of a chain: arrays of l [m], E I [N m^2], rho A [kg/m].

    Rayleigh and Timoshenko members also have ``shear`` (kappa G A [N], inf for Rayleigh)
    and ``rotary`` (rho I [kg m]); both are None for Euler-Bernoulli members.

    Members under axial force or on a foundation (`.loaded`, every theory) have all of
    ``shear``, ``rotary`` (inf and 0 for Euler-Bernoulli), ``axial`` (N [N]),
    ``pasternak`` (k_G [N]) and ``winkler`` (k [N/m^2]). With ``buckling`` the trial
    variable of the chain is the load factor lambda (omega = 0, P = lambda N + k_G)
    instead of omega.
    """

    def __init__(
        self,
        length: np.ndarray,
        stiffness: np.ndarray,
        mass: np.ndarray,
        shear: np.ndarray | None = None,
        rotary: np.ndarray | None = None,
        axial: np.ndarray | None = None,
        pasternak: np.ndarray | None = None,
        winkler: np.ndarray | None = None,
        buckling: bool = False,
    ) -> None:
        self.length = np.asarray(length, dtype=float)
        self.stiffness = np.asarray(stiffness, dtype=float)
        self.mass = np.asarray(mass, dtype=float)
        self.shear = None if shear is None else np.asarray(shear, dtype=float)
        self.rotary = None if rotary is None else np.asarray(rotary, dtype=float)
        self.axial = None if axial is None else np.asarray(axial, dtype=float)
        self.pasternak = None if pasternak is None else np.asarray(pasternak, dtype=float)
        self.winkler = None if winkler is None else np.asarray(winkler, dtype=float)
        self.buckling = buckling
        self.n = len(self.length)

    @property
    def timoshenko(self) -> bool:
        """True for Rayleigh or Timoshenko members (shear and rotary inertia given), and
        for loaded members (of any theory: they use the same state (w, psi, Q, M))."""
        return self.shear is not None

    @property
    def loaded(self) -> bool:
        """True for members with axial force and foundation terms (`.loaded`)."""
        return self.axial is not None

    @cached_property
    def euler_factors(self) -> np.ndarray:
        """`transfer_factors` of the members, (11, n) (computed once)."""
        return transfer_factors(self.length, self.stiffness)

    def rows(self) -> np.ndarray:
        """(l, E I, rho A[, kappa G A, rho I[, N, k_G, k]]) of every member, (n, 3, 5 or 8)."""
        cols = [self.length, self.stiffness, self.mass]
        if self.shear is not None and self.rotary is not None:
            cols += [self.shear, self.rotary]
        if self.axial is not None and self.pasternak is not None and self.winkler is not None:
            cols += [self.axial, self.pasternak, self.winkler]
        return np.column_stack(cols)

    @staticmethod
    def from_rows(rows: np.ndarray, buckling: bool = False) -> Member:
        """The members of `rows` (3, 5 or 8 columns)."""
        cols: list[np.ndarray | None] = [rows[:, j] for j in range(rows.shape[1])]
        cols += [None] * (8 - len(cols))
        length, stiffness, mass = rows[:, 0], rows[:, 1], rows[:, 2]
        return Member(length, stiffness, mass, cols[3], cols[4], cols[5], cols[6], cols[7],
                      buckling=buckling)

    def take(self, index: np.ndarray | slice) -> Member:
        """The members at ``index`` (e.g. ``slice(None, None, -1)``: reversed)."""
        return Member.from_rows(self.rows()[index], self.buckling)

    def beta4(self, omega: np.ndarray) -> np.ndarray:
        """beta^4 = omega^2 rho A / (E I), shape (n_members, n_omega) [1/m^4]."""
        omega = np.asarray(omega, dtype=float)
        return np.asarray(self._b4_per_omega2 * (omega * omega)[None, :])

    @cached_property
    def _b4_per_omega2(self) -> np.ndarray:
        """rho A / (E I) of every member, (n_members, 1) [s^2/m^4] (computed once)."""
        return np.asarray(self.mass / self.stiffness)[:, None]

    def nu(self, omega: np.ndarray) -> np.ndarray:
        """nu = beta l, shape (n_members, n_omega)."""
        return np.asarray(self.length[:, None] * np.sqrt(np.sqrt(self.beta4(omega))))

    def parameters(self, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Timoshenko g, h, lam (`stepbeam.methods._timoshenko`), each (n_members, n_omega)."""
        assert self.shear is not None and self.rotary is not None
        from .._timoshenko import parameters

        om = np.asarray(omega, dtype=float)[None, :]
        return parameters(self.stiffness[:, None], self.shear[:, None], self.mass[:, None],
                          self.rotary[:, None], self.length[:, None], om)

    def loaded_parameters(
        self, trial: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """g, h, lam, p, kap of `.loaded` at the trials (omega, or lambda if ``buckling``),
        each (n_members, n_trials)."""
        assert self.shear is not None and self.rotary is not None
        assert self.axial is not None and self.pasternak is not None
        assert self.winkler is not None
        from .loaded import parameters

        x = np.asarray(trial, dtype=float)[None, :]

        def col(v: np.ndarray) -> np.ndarray:
            return v[:, None]

        if self.buckling:
            omega, tension = 0.0 * x, col(self.axial) * x + col(self.pasternak)
        else:
            omega, tension = x, col(self.axial + self.pasternak)
        return parameters(col(self.stiffness), col(self.shear), col(self.mass),
                          col(self.rotary), col(self.length), tension, col(self.winkler),
                          omega)

    def waves(self, omega: np.ndarray) -> np.ndarray:
        """The member's largest wavenumber times its length, (n_members, n_omega):
        nu for Euler-Bernoulli members, sqrt(|S2|) for Rayleigh and Timoshenko ones,
        sqrt(max |S_i|) for loaded ones."""
        if self.shear is None:
            return self.nu(omega)
        if self.loaded:
            from .loaded import largest_root

            return np.sqrt(largest_root(self.loaded_parameters(omega)))
        from .._timoshenko import wave_roots

        _, s2 = wave_roots(*self.parameters(omega))
        return np.sqrt(-s2)
