"""Uniform Rayleigh and Timoshenko members.

Shear coefficients, exact dynamic stiffness, the clamped-clamped member count J0 and
locking-free finite elements.

Numpy functions used by the FEM and the exact method; docs/timoshenko.md has the
derivations and the measured numbers.

Equations and sign convention
-----------------------------
Deflection w(x) [m] and section rotation psi(x) [rad], both positive like the
Euler-Bernoulli w and theta = w' (psi -> w' as kGA -> inf). Bending moment
``M = EI psi'`` and shear force ``Q = kGA (w' - psi)``; at frequency omega::

    M' = -Q - rho I omega^2 psi,        Q' = -rho A omega^2 w.

End displacements ``d = (w1, psi1, w2, psi2)`` and end forces applied to the member
``p = (-Q(0), -M(0), Q(L), M(L)) = K d`` (the forces conjugate to d in the strain energy
``1/2 int EI psi'^2 + kGA (w' - psi)^2``), the convention of the Euler-Bernoulli member
stiffness ``EI/L^3 [[12, 6L, -12, 6L], ...]`` which K tends to as omega -> 0, kGA -> inf.

Non-dimensional form
--------------------
With xi = x / L, ``w^ = w / L``, ``M^ = M L / EI``, ``Q^ = Q L^2 / EI`` and::

    g = EI / (kGA L^2)  (= Phi / 12),   h = rho I omega^2 L^2 / EI,
    lam = rho A omega^2 L^4 / EI  (= nu^4),

the state ``y = (w^, psi, Q^, M^)`` obeys ``y' = A y`` with
``w^' = psi + g Q^``, ``psi' = M^``, ``Q^' = -lam w^``, ``M^' = -Q^ - h psi``. Solutions
``exp(s xi)`` have ``S = s^2`` a root of::

    S^2 + (h + lam g) S - lam (1 - g h) = 0,

``S2 = -(p + r) / 2 < 0`` and ``S1 = 2 q / (p + r)`` (p = h + lam g, q = lam (1 - g h),
r = sqrt((h - lam g)^2 + 4 lam), no cancellation). ``S1 > 0`` (hyperbolic) below the
cut-off ``omega_c = sqrt(kGA / rho I)`` (where ``g h = 1``), ``S1 = 0`` at it and
``S1 < 0`` (trigonometric) above it. For any f with ``f'' = S f``::

    w^ = f',  psi = (S + lam g) f,  M^ = (S + lam g) f',  Q^ = -lam f

is a solution; it is never degenerate (``S + lam g = 0`` is not a root), also at S = 0.

Dynamic stiffness, two evaluations
----------------------------------
* ``|S2| <= S_SERIES`` (short members, low omega): the transfer matrix
  ``T = exp(A) = F(A^2) + A G(A^2)`` with the entire functions ``F(S) = cosh sqrt(S)``,
  ``G(S) = sinh sqrt(S) / sqrt(S)``; since ``(A^2 - S1)(A^2 - S2) = 0``,
  ``F(A^2) = F(S2) + F[S1, S2] (A^2 - S2)`` with the divided difference ``F[S1, S2]``,
  summed from its power series (finite for S1 = S2 and at omega = 0). K follows from the
  blocks of T as in any transfer-to-stiffness conversion.
* otherwise: the 4 solutions above with, for S1, ``f = exp(-a xi), exp(-a (1 - xi))``
  (``a = sqrt(S1) > 1``; every term <= 1, no overflow at any length or frequency) or
  ``f = F(S1, xi), G(S1, xi)`` (series for ``|S1| <= S_SERIES``, cos/sin beyond), and for
  S2 ``f = cos, sin / beta``. ``K^ = P D^-1`` from the end values of the basis.

Both branches and the transition through the cut-off are the same analytic formulas,
evaluated without 0/0. Rayleigh: ``kGA = inf`` (g = 0); Euler-Bernoulli: also rho I = 0.

Member count
------------
`clamped_count` is J0(omega), the number of natural frequencies below omega of the member
clamped at both ends (both spectra). The Wittrick-Williams theorem applied to the
pinned-pinned member (unknowns psi1, psi2, w1 = w2 = 0; clamping them gives the
clamped-clamped member) gives ``J_pp = J0 + s{K_psipsi}``, so
``J0 = J_pp - s{K_psipsi}`` with s{} the number of negative eigenvalues of the 2 x 2
block, ``a +- b``. ``J_pp`` is exact in closed form: the pinned-pinned modes are
``w = sin(n pi xi)`` with ``(n pi)^2 = -S``, so
``J_pp = floor(sqrt(-S2) / pi) + [omega > omega_c] (1 + floor(sqrt(-S1) / pi))``,
the 1 being the n = 0 mode ``w = 0, psi = const`` at exactly omega_c. This is the count
of Howson & Williams (1973) in another arrangement.

References
----------
G. R. Cowper, The shear coefficient in Timoshenko's beam theory, J. Appl. Mech. 33
(1966) 335-340.
W. P. Howson, F. W. Williams, Natural frequencies of frames with axially loaded
Timoshenko members, J. Sound Vib. 26 (1973) 503-515.
J. N. Reddy, On locking-free shear deformable beam finite elements, Comput. Methods
Appl. Mech. Eng. 149 (1997) 113-132.
Z. Friedman, J. B. Kosmatka, An improved two-node Timoshenko beam finite element,
Comput. Struct. 47 (1993) 473-481.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import BeamError

__all__ = [
    "S_SERIES",
    "clamped_count",
    "cowper_circle",
    "cowper_rectangle",
    "cowper_tube",
    "cutoff_frequency",
    "dynamic_stiffness",
    "element_matrices",
    "long_basis",
    "member_grid",
    "member_values",
    "parameters",
    "pinned_frequencies",
    "transfer_matrix",
    "wave_roots",
]

#: Members with ``|S2| <= S_SERIES`` (sqrt(|S2|) <= 2) are evaluated by the series transfer
#: matrix; the others by the bounded exponential/trigonometric basis.
S_SERIES = 4.0
_TERMS = 40  # series terms at most; 4^40 / 80! ~ 1e-95, converged far below eps for |S| <= 4
#: a series stops once its next terms are below this (absolute; the values are >= 1e-2
#: where they matter and summed with rounding 1e-16): about 15 terms at |S| = 4
_NEGLIGIBLE = 1e-22

Array = NDArray[np.float64]


# --------------------------------------------------------------------------- shear coefficients
def _check_poisson(nu: float) -> float:
    if not (isinstance(nu, int | float) and math.isfinite(nu) and -1.0 < nu <= 0.5):
        raise BeamError(f"poisson_ratio must be a finite number in (-1, 0.5], got {nu!r}")
    return float(nu)


def cowper_circle(poisson_ratio: float) -> float:
    """Cowper's (1966) shear coefficient of a solid circular section.

    Parameters
    ----------
    poisson_ratio : float
        Poisson's ratio nu [-], in (-1, 0.5].

    Returns
    -------
    float
        kappa = 6 (1 + nu) / (7 + 6 nu) [-].

    Examples
    --------
    >>> round(cowper_circle(0.3), 6)
    0.886364
    """
    nu = _check_poisson(poisson_ratio)
    return 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu)


def cowper_rectangle(poisson_ratio: float) -> float:
    """Cowper's (1966) shear coefficient of a solid rectangular section.

    Parameters
    ----------
    poisson_ratio : float
        Poisson's ratio nu [-], in (-1, 0.5].

    Returns
    -------
    float
        kappa = 10 (1 + nu) / (12 + 11 nu) [-].

    Examples
    --------
    >>> round(cowper_rectangle(0.3), 6)
    0.849673
    """
    nu = _check_poisson(poisson_ratio)
    return 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu)


def cowper_tube(poisson_ratio: float, diameter_ratio: float) -> float:
    """Cowper's (1966) shear coefficient of a circular tube.

    Parameters
    ----------
    poisson_ratio : float
        Poisson's ratio nu [-], in (-1, 0.5].
    diameter_ratio : float
        m = d_inner / d_outer [-], in [0, 1); m = 0 is the solid circle.

    Returns
    -------
    float
        kappa = 6 (1 + nu) (1 + m^2)^2 / ((7 + 6 nu) (1 + m^2)^2 + (20 + 12 nu) m^2) [-].
    """
    nu = _check_poisson(poisson_ratio)
    m = diameter_ratio
    if not (isinstance(m, int | float) and math.isfinite(m) and 0.0 <= m < 1.0):
        raise BeamError(f"diameter_ratio (d_inner / d_outer) must be in [0, 1), got {m!r}")
    q = (1.0 + m * m) ** 2
    return 6.0 * (1.0 + nu) * q / ((7.0 + 6.0 * nu) * q + (20.0 + 12.0 * nu) * m * m)


# --------------------------------------------------------------------------- input checks
def _members(
    ei: ArrayLike, kga: ArrayLike, rho_a: ArrayLike, rho_i: ArrayLike, length: ArrayLike
) -> tuple[Array, Array, Array, Array, Array]:
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (ei, kga, rho_a, rho_i,
                                                                            length)))
    ei_, kga_, ra, ri, le = (np.atleast_1d(a).astype(float) for a in arrays)
    for name, v, lo_ok in (("bending_stiffness EI", ei_, False), ("rho_a", ra, False),
                           ("length", le, False), ("rho_i", ri, True)):
        bad = ~np.isfinite(v) | ((v < 0) if lo_ok else (v <= 0))
        if np.any(bad):
            j = int(np.argmax(bad))
            rule = ">= 0" if lo_ok else "> 0"
            raise BeamError(f"member {j + 1}: {name} must be a finite number {rule}, got {v[j]!r}")
    bad = np.isnan(kga_) | (kga_ <= 0)
    if np.any(bad):
        j = int(np.argmax(bad))
        raise BeamError(f"member {j + 1}: shear stiffness kGA must be > 0 (inf for no shear "
                        f"deformation), got {kga_[j]!r}")
    return ei_, kga_, ra, ri, le


def _omega(omega: float) -> float:
    if not (isinstance(omega, int | float | np.floating) and math.isfinite(omega)
            and omega >= 0):
        raise BeamError(f"omega must be a finite number >= 0 [rad/s], got {omega!r}")
    return float(omega)


def _parameters(
    ei: Array, kga: Array, rho_a: Array, rho_i: Array, length: Array, omega: float
) -> tuple[Array, Array, Array]:
    """Non-dimensional g, h, lam of each member (module docstring)."""
    w2 = omega * omega
    g = ei / (kga * length**2)  # 0 for kga = inf
    h = rho_i * w2 * length**2 / ei
    lam = rho_a * w2 * length**4 / ei
    return g, h, lam


def wave_roots(g: ArrayLike, h: ArrayLike, lam: ArrayLike) -> tuple[Array, Array]:
    """The roots S1 >= S2 of ``S^2 + (h + lam g) S - lam (1 - g h) = 0``.

    Parameters
    ----------
    g, h, lam : array_like
        Non-dimensional shear flexibility, rotary inertia and frequency (module docstring).

    Returns
    -------
    S1, S2 : ndarray
        ``S2 <= 0``; ``S1 > 0`` below the cut-off, 0 at it, < 0 above it.
    """
    g, h, lam = (np.asarray(v, dtype=float) for v in (g, h, lam))
    p = h + lam * g
    q = lam * (1.0 - g * h)
    r = np.sqrt((h - lam * g) ** 2 + 4.0 * lam)
    s2 = -0.5 * (p + r)
    den = p + r
    s1 = np.where(den > 0, 2.0 * q / np.where(den > 0, den, 1.0), 0.0)
    return s1, s2


def cutoff_frequency(kga: ArrayLike, rho_i: ArrayLike) -> Array:
    """The cut-off omega_c = sqrt(kGA / rho I) [rad/s] (inf for Rayleigh or rho I = 0)."""
    kga, rho_i = np.asarray(kga, dtype=float), np.asarray(rho_i, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(rho_i > 0, np.sqrt(kga / np.where(rho_i > 0, rho_i, 1.0)), np.inf)


# --------------------------------------------------------------------------- entire functions
_FACT = np.array([float(math.factorial(k)) for k in range(2 * _TERMS + 3)])


def _fg(s: Array) -> tuple[Array, Array]:
    """F(S) = cosh sqrt(S), G(S) = sinh sqrt(S) / sqrt(S) for S <= S_SERIES (any S < 0)."""
    small = np.abs(s) <= S_SERIES
    f = np.zeros_like(s)
    gg = np.zeros_like(s)
    term = np.ones_like(s)
    z = np.where(small, s, 0.0)
    top = float(np.max(np.abs(z))) if z.size else 0.0
    for k in range(_TERMS):
        f += term / _FACT[2 * k]
        gg += term / _FACT[2 * k + 1]
        term = term * z
        if top**k / _FACT[2 * k] < _NEGLIGIBLE:  # the rest cannot change a digit
            break
    b = np.sqrt(np.where(small, 1.0, -s))
    return np.where(small, f, np.cos(b)), np.where(small, gg, np.sin(b) / b)


def _fg_divided(a: Array, b: Array) -> tuple[Array, Array]:
    """Divided differences F[a, b], G[a, b] from the series (|a|, |b| <= S_SERIES)."""
    hk = np.ones_like(a)  # complete homogeneous polynomial h_{k-1}(a, b)
    bk = np.ones_like(a)
    fd = np.zeros_like(a)
    gd = np.zeros_like(a)
    top = float(max(np.max(np.abs(a)), np.max(np.abs(b)))) if a.size else 0.0
    for k in range(1, _TERMS):
        fd += hk / _FACT[2 * k]
        gd += hk / _FACT[2 * k + 1]
        bk = bk * b
        hk = a * hk + bk
        if k * top ** (k - 1) / _FACT[2 * k] < _NEGLIGIBLE:  # |h_{k-1}| <= k top^(k-1)
            break
    return fd, gd


# --------------------------------------------------------------------------- stiffness
def _stiffness_series(g: Array, h: Array, lam: Array, s1: Array, s2: Array) -> Array:
    """Non-dimensional K^ from the transfer matrix exp(A) (short members, low omega)."""
    n = g.shape[0]
    a = np.zeros((n, 4, 4))
    a[:, 0, 1] = 1.0
    a[:, 0, 2] = g
    a[:, 1, 3] = 1.0
    a[:, 2, 0] = -lam
    a[:, 3, 2] = -1.0
    a[:, 3, 1] = -h
    b = a @ a
    eye = np.eye(4)
    f2, g2 = _fg(s2)
    fd, gd = _fg_divided(s1, s2)
    b_shift = b - s2[:, None, None] * eye
    t = (f2[:, None, None] * eye + fd[:, None, None] * b_shift) + a @ (
        g2[:, None, None] * eye + gd[:, None, None] * b_shift
    )
    t11, t12, t21, t22 = t[:, :2, :2], t[:, :2, 2:], t[:, 2:, :2], t[:, 2:, 2:]
    t12inv = np.linalg.inv(t12)
    k = np.empty((n, 4, 4))
    k[:, :2, :2] = t12inv @ t11
    k[:, :2, 2:] = -t12inv
    k[:, 2:, :2] = t21 - t22 @ t12inv @ t11
    k[:, 2:, 2:] = t22 @ t12inv
    # state (w, psi, Q, M) -> forces (Q, M) were ordered like the dofs (w, psi): done
    return k


def _stiffness_basis(g: Array, h: Array, lam: Array, s1: Array, s2: Array) -> Array:
    """Non-dimensional K^ = P D^-1 from bounded basis functions (module docstring)."""
    n = g.shape[0]
    d = np.empty((n, 4, 4))
    p = np.empty((n, 4, 4))

    def column(j: int, s: Array, f0: Array, df0: Array, f1: Array, df1: Array) -> None:
        c = s + lam * g
        d[:, :, j] = np.stack([df0, c * f0, df1, c * f1], axis=-1)
        p[:, :, j] = np.stack([lam * f0, -c * df0, -lam * f1, c * df1], axis=-1)

    hyper = s1 > 1.0
    aa = np.sqrt(np.where(hyper, s1, 1.0))
    e = np.exp(-aa)
    c1, g1 = _fg(np.where(hyper, 0.0, s1))
    one, zero = np.ones(n), np.zeros(n)
    # root 1, first function: exp(-a xi) or F(S1, xi)
    column(0, s1, one, np.where(hyper, -aa, zero), np.where(hyper, e, c1),
           np.where(hyper, -aa * e, s1 * g1))
    # root 1, second function: exp(-a (1 - xi)) or G(S1, xi)
    column(1, s1, np.where(hyper, e, zero), np.where(hyper, aa * e, one),
           np.where(hyper, one, g1), np.where(hyper, aa, c1))
    c2, g2 = _fg(s2)
    column(2, s2, one, zero, c2, s2 * g2)
    column(3, s2, zero, one, g2, c2)
    k = np.swapaxes(np.linalg.solve(np.swapaxes(d, 1, 2), np.swapaxes(p, 1, 2)), 1, 2)
    return k


def _dimensionless(g: Array, h: Array, lam: Array) -> Array:
    s1, s2 = wave_roots(g, h, lam)
    series = np.abs(s2) <= S_SERIES
    k = np.empty((g.shape[0], 4, 4))
    if np.any(series):
        i = np.flatnonzero(series)
        k[i] = _stiffness_series(g[i], h[i], lam[i], s1[i], s2[i])
    if not np.all(series):
        i = np.flatnonzero(~series)
        k[i] = _stiffness_basis(g[i], h[i], lam[i], s1[i], s2[i])
    return 0.5 * (k + np.swapaxes(k, 1, 2))


def dynamic_stiffness(
    ei: ArrayLike,
    kga: ArrayLike,
    rho_a: ArrayLike,
    rho_i: ArrayLike,
    length: ArrayLike,
    omega: float,
) -> Array:
    """Exact dynamic stiffness matrices of uniform Timoshenko or Rayleigh members.

    Parameters
    ----------
    ei : array_like
        Bending stiffness E I [N m^2] of each member.
    kga : array_like
        Shear stiffness kappa G A [N]; ``np.inf`` for a Rayleigh member (no shear
        deformation; with ``rho_i = 0`` an Euler-Bernoulli member).
    rho_a : array_like
        Mass per length rho A [kg/m].
    rho_i : array_like
        Rotary inertia per length rho I [kg m].
    length : array_like
        Member length L [m].
    omega : float
        Circular frequency [rad/s], >= 0 (0 gives the exact static stiffness).

    Returns
    -------
    ndarray, shape (n, 4, 4)
        K of each member (the inputs broadcast to n members), dofs (w1, psi1, w2, psi2),
        forces (-Q(0), -M(0), Q(L), M(L)) [N, N m] (module docstring). Finite at every
        omega except at the clamped-clamped natural frequencies (its poles).

    Raises
    ------
    BeamError
        A member property or omega is not a valid number.
    """
    ei_, kga_, ra, ri, le = _members(ei, kga, rho_a, rho_i, length)
    g, h, lam = _parameters(ei_, kga_, ra, ri, le, _omega(omega))
    k = _dimensionless(g, h, lam)
    s = np.stack([np.ones_like(le), le, np.ones_like(le), le], axis=-1)
    return np.asarray(k * (ei_ / le**3)[:, None, None] * s[:, :, None] * s[:, None, :])


# --------------------------------------------------------------------------- counts
def pinned_frequencies(
    ei: float, kga: float, rho_a: float, rho_i: float, length: float, n: int
) -> tuple[float, float]:
    """Closed-form pinned-pinned frequencies of mode number n (both spectra).

    ``w = sin(k x)``, ``psi = Psi cos(k x)``, ``k = n pi / L`` satisfy the equations if::

        (rho A rho I / kGA) omega^4 - (rho A + rho I k^2 + rho A EI k^2 / kGA) omega^2
            + EI k^4 = 0.

    Parameters
    ----------
    ei, kga, rho_a, rho_i, length : float
        Member properties as in `dynamic_stiffness`.
    n : int
        Mode number >= 0 (n = 0: only the mode w = 0, psi = const at omega_c).

    Returns
    -------
    omega1, omega2 : float
        The two roots [rad/s] (``omega1`` = nan for n = 0; ``omega2`` = inf for a Rayleigh
        member, whose root is ``omega^2 = EI k^4 / (rho A + rho I k^2)``).
    """
    k2 = (n * math.pi / length) ** 2
    a = rho_a * rho_i / kga
    b = rho_a + rho_i * k2 + rho_a * ei * k2 / kga
    c = ei * k2 * k2
    if n == 0:
        return math.nan, (math.sqrt(b / a) if a > 0 else math.inf)
    disc = math.sqrt(b * b - 4.0 * a * c)
    lo = 2.0 * c / (b + disc)
    hi = (b + disc) / (2.0 * a) if a > 0 else math.inf
    return math.sqrt(lo), math.sqrt(hi)


def clamped_count(
    ei: ArrayLike,
    kga: ArrayLike,
    rho_a: ArrayLike,
    rho_i: ArrayLike,
    length: ArrayLike,
    omega: float,
) -> NDArray[np.int64]:
    """J0: natural frequencies below omega of each member clamped at both ends.

    Parameters
    ----------
    ei, kga, rho_a, rho_i, length : array_like
        Member properties as in `dynamic_stiffness`.
    omega : float
        Trial circular frequency [rad/s], >= 0.

    Returns
    -------
    ndarray of int
        ``J0 = J_pp - s{K_psipsi}`` per member (module docstring), both spectra counted.
    """
    ei_, kga_, ra, ri, le = _members(ei, kga, rho_a, rho_i, length)
    g, h, lam = _parameters(ei_, kga_, ra, ri, le, _omega(omega))
    s1, s2 = wave_roots(g, h, lam)
    above = (lam > 0) & (g * h > 1.0)
    j_pp = np.floor(np.sqrt(-s2) / math.pi) + np.where(
        above, 1.0 + np.floor(np.sqrt(np.where(above, -s1, 0.0)) / math.pi), 0.0
    )
    k = _dimensionless(g, h, lam)
    a, b = k[:, 1, 1], k[:, 1, 3]
    neg = (a + b < 0).astype(int) + (a - b < 0).astype(int)
    return np.asarray(j_pp.astype(np.int64) - neg)


# --------------------------------------------------------------------------- solver grids
def member_grid(
    ei: ArrayLike,
    kga: ArrayLike,
    rho_a: ArrayLike,
    rho_i: ArrayLike,
    length: ArrayLike,
    omega: ArrayLike,
) -> tuple[Array, NDArray[np.int64], Array]:
    """`dynamic_stiffness` and `clamped_count` of m members at n frequencies at once.

    Parameters
    ----------
    ei, kga, rho_a, rho_i, length : array_like, shape (m,)
        Member properties as in `dynamic_stiffness`.
    omega : array_like, shape (n,)
        Circular frequencies [rad/s], >= 0.

    Returns
    -------
    K : ndarray, shape (m, n, 4, 4)
        Dynamic stiffness (the same numbers as `dynamic_stiffness` at each omega).
    J0 : ndarray of int, shape (m, n)
        Clamped-clamped counts (as `clamped_count`).
    pole : ndarray, shape (m, n)
        ``max(1, |S2|)^1.5 / max |K^_ij|``: about the relative distance of omega to the
        nearest clamped-clamped frequency of the member where it is small (K has a
        simple pole there), of order 0.1 .. 1 elsewhere.
    """
    ei_, kga_, ra, ri, le = _members(ei, kga, rho_a, rho_i, length)
    om = np.asarray(omega, dtype=float).reshape(-1)
    return member_values(
        ei_[:, None], kga_[:, None], ra[:, None], ri[:, None], le[:, None], om[None, :]
    )


def member_values(
    ei: ArrayLike,
    kga: ArrayLike,
    rho_a: ArrayLike,
    rho_i: ArrayLike,
    length: ArrayLike,
    omega: ArrayLike,
) -> tuple[Array, NDArray[np.int64], Array]:
    """`member_grid` for inputs that broadcast to any shape (e.g. designs x members x trials).

    Returns
    -------
    K : ndarray, shape (*shape, 4, 4)
    J0 : ndarray of int, shape (*shape)
    pole : ndarray, shape (*shape)
        As for `member_grid`, element by element of the broadcast inputs.
    """
    arrays = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (ei, kga, rho_a, rho_i, length, omega))
    )
    shape = arrays[0].shape
    e2, k2, r2, i2, l2 = _members(*(np.ravel(v) for v in arrays[:5]))
    o2 = np.ravel(arrays[5])
    g, h, lam = _parameters(e2, k2, r2, i2, l2, o2)  # type: ignore[arg-type]
    s1, s2 = wave_roots(g, h, lam)
    k = _dimensionless(g, h, lam)
    above = (lam > 0) & (g * h > 1.0)
    j_pp = np.floor(np.sqrt(-s2) / math.pi) + np.where(
        above, 1.0 + np.floor(np.sqrt(np.where(above, -s1, 0.0)) / math.pi), 0.0
    )
    a, b = k[:, 1, 1], k[:, 1, 3]
    neg = (a + b < 0).astype(int) + (a - b < 0).astype(int)
    j0 = (j_pp.astype(np.int64) - neg).reshape(shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        size = np.max(np.abs(k.reshape(-1, 16)), axis=1)
        pole = np.where(np.isfinite(size), np.maximum(1.0, -s2) ** 1.5 / size, 0.0)
    sc = np.stack([np.ones_like(l2), l2, np.ones_like(l2), l2], axis=-1)
    k = k * (e2 / l2**3)[:, None, None] * sc[:, :, None] * sc[:, None, :]
    return k.reshape(*shape, 4, 4), j0, pole.reshape(shape)


def _system(g: Array, h: Array, lam: Array) -> Array:
    """The matrix A of ``y' = A y``, y = (w^, psi, Q^, M^), shape (n, 4, 4)."""
    a = np.zeros((g.shape[0], 4, 4))
    a[:, 0, 1] = 1.0
    a[:, 0, 2] = g
    a[:, 1, 3] = 1.0
    a[:, 2, 0] = -lam
    a[:, 3, 2] = -1.0
    a[:, 3, 1] = -h
    return a


def transfer_matrix(g: ArrayLike, h: ArrayLike, lam: ArrayLike, xi: ArrayLike) -> Array:
    """Non-dimensional transfer matrix ``exp(A xi)`` of y = (w^, psi, Q^, M^).

    For ``|S2| xi^2 <= S_SERIES`` (the series serve there; entries of size <= e^2):
    ``exp(A xi) = F(xi^2 A^2) + xi A G(xi^2 A^2)`` with the divided differences of the
    module docstring, exact at omega = 0 and at S1 = S2.

    Parameters
    ----------
    g, h, lam : array_like, shape (n,)
        Non-dimensional member parameters (module docstring).
    xi : array_like, shape (n,) or scalar
        Position x / L in [0, 1].

    Returns
    -------
    ndarray, shape (n, 4, 4)
    """
    g, h, lam = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (g, h, lam))
    xi = np.broadcast_to(np.asarray(xi, dtype=float), g.shape)
    s1, s2 = wave_roots(g, h, lam)
    z1, z2 = s1 * xi * xi, s2 * xi * xi
    a = _system(g, h, lam) * xi[:, None, None]
    b = a @ a
    eye = np.eye(4)
    f2, g2 = _fg(z2)
    fd, gd = _fg_divided(z1, z2)
    b_shift = b - z2[:, None, None] * eye
    exp_a: Array = (f2[:, None, None] * eye + fd[:, None, None] * b_shift) + a @ (
        g2[:, None, None] * eye + gd[:, None, None] * b_shift
    )
    return exp_a


def long_basis(g: ArrayLike, h: ArrayLike, lam: ArrayLike, xi: ArrayLike) -> Array:
    """States (w^, psi, Q^, M^) at xi of the four bounded solutions of `dynamic_stiffness`.

    For S1 > 1: f = exp(-a xi), exp(-a (1 - xi)) (a = sqrt(S1)); otherwise F(S1 xi^2),
    xi G(S1 xi^2) (cosh / cos and sinh / sin over the wavenumber, through the cut-off);
    for S2: F(S2 xi^2), xi G(S2 xi^2). Each f gives ``(f', (S + lam g) f, -lam f,
    (S + lam g) f')``; every entry stays bounded at any length and frequency.

    Returns
    -------
    ndarray, shape (n, 4, 4)
        Rows the state, columns the four functions.
    """
    g, h, lam = (np.atleast_1d(np.asarray(v, dtype=float)) for v in (g, h, lam))
    xi = np.broadcast_to(np.asarray(xi, dtype=float), g.shape)
    s1, s2 = wave_roots(g, h, lam)
    n = g.shape[0]
    out = np.empty((n, 4, 4))

    def column(j: int, s: Array, f: Array, df: Array) -> None:
        c = s + lam * g
        out[:, :, j] = np.stack([df, c * f, -lam * f, c * df], axis=-1)

    hyper = s1 > 1.0
    aa = np.sqrt(np.where(hyper, s1, 1.0))
    e0, e1 = np.exp(-aa * xi), np.exp(-aa * (1.0 - xi))
    z1 = np.where(hyper, 0.0, s1) * xi * xi
    c1, g1 = _fg(z1)
    column(0, s1, np.where(hyper, e0, c1), np.where(hyper, -aa * e0, s1 * xi * g1))
    column(1, s1, np.where(hyper, e1, xi * g1), np.where(hyper, aa * e1, c1))
    c2, g2 = _fg(s2 * xi * xi)
    column(2, s2, c2, s2 * xi * g2)
    column(3, s2, xi * g2, c2)
    return out


def parameters(
    ei: ArrayLike, kga: ArrayLike, rho_a: ArrayLike, rho_i: ArrayLike, length: ArrayLike,
    omega: ArrayLike,
) -> tuple[Array, Array, Array]:
    """Non-dimensional g, h, lam (module docstring), broadcast over members and omega."""
    arrays = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in
                                   (ei, kga, rho_a, rho_i, length, omega)))
    e, k, r, i, le, om = (np.atleast_1d(v).astype(float) for v in arrays)
    return _parameters(e, k, r, i, le, om)  # type: ignore[arg-type]


# --------------------------------------------------------------------------- finite elements
_GAUSS_X, _GAUSS_W = np.polynomial.legendre.leggauss(5)


def _shapes(
    phi: Array, length: Array, xi: float | Array
) -> tuple[Array, Array, Array, Array]:
    """Interdependent shape functions N_w, N_psi and their x-derivatives at xi, (n, 4).

    xi is a scalar or one value per element, shape (n,); the FEM mode shapes use them.
    """
    mu = 1.0 / (1.0 + phi)
    ll = length
    nw = np.stack([
        mu * (1 - 3 * xi**2 + 2 * xi**3 + phi * (1 - xi)),
        mu * ll * (xi - 2 * xi**2 + xi**3 + phi * (xi - xi**2) / 2),
        mu * (3 * xi**2 - 2 * xi**3 + phi * xi),
        mu * ll * (-(xi**2) + xi**3 + phi * (xi**2 - xi) / 2),
    ], axis=-1)
    dnw = np.stack([
        mu * (-6 * xi + 6 * xi**2 - phi) / ll,
        mu * (1 - 4 * xi + 3 * xi**2 + phi * (1 - 2 * xi) / 2),
        mu * (6 * xi - 6 * xi**2 + phi) / ll,
        mu * (-2 * xi + 3 * xi**2 + phi * (2 * xi - 1) / 2),
    ], axis=-1)
    npsi = np.stack([
        mu * 6 * (xi**2 - xi) / ll,
        mu * (1 - 4 * xi + 3 * xi**2 + phi * (1 - xi)),
        -mu * 6 * (xi**2 - xi) / ll,
        mu * (-2 * xi + 3 * xi**2 + phi * xi),
    ], axis=-1)
    dnpsi = np.stack([
        mu * 6 * (2 * xi - 1) / ll**2,
        mu * (-4 + 6 * xi - phi) / ll,
        -mu * 6 * (2 * xi - 1) / ll**2,
        mu * (-2 + 6 * xi + phi) / ll,
    ], axis=-1)
    return nw, dnw, npsi, dnpsi


def element_matrices(
    ei: ArrayLike,
    kga: ArrayLike,
    rho_a: ArrayLike,
    rho_i: ArrayLike,
    length: ArrayLike,
) -> tuple[Array, Array]:
    """Stiffness and consistent mass of the locking-free Timoshenko (or Rayleigh) element.

    The interdependent-interpolation element (IIE; Reddy 1997, Friedman & Kosmatka 1993):
    w cubic and psi quadratic, the exact solutions of the static homogeneous equations, so
    that K is the exact static stiffness::

        K = EI / ((1 + Phi) L^3) [[ 12,   6L,           -12,  6L         ],
                                  [ 6L,  (4 + Phi) L^2, -6L, (2 - Phi) L^2],
                                  [-12,  -6L,            12, -6L         ],
                                  [ 6L,  (2 - Phi) L^2, -6L, (4 + Phi) L^2]]

    with ``Phi = 12 EI / (kGA L^2)``; the mass is consistent with the same shapes,
    ``M = int rho A N_w^T N_w + rho I N_psi^T N_psi dx`` (5-point Gauss, exact). With
    ``kga = inf`` (Phi = 0) the shapes are Hermite's with psi = w': the Rayleigh element
    (Euler-Bernoulli stiffness, translational plus rotary consistent mass).

    Parameters
    ----------
    ei, kga, rho_a, rho_i, length : array_like
        Element properties as in `dynamic_stiffness` (broadcast to n elements).

    Returns
    -------
    K, M : ndarray, shape (n, 4, 4)
        Dofs (w1, psi1, w2, psi2) [m, rad]; K [N/m, N, N m], M [kg, kg m, kg m^2].
    """
    ei_, kga_, ra, ri, le = _members(ei, kga, rho_a, rho_i, length)
    phi = 12.0 * ei_ / (kga_ * le**2)
    c = ei_ / ((1.0 + phi) * le**3)
    l2 = le * le
    k = np.empty((ei_.shape[0], 4, 4))
    k[:, 0] = np.stack([12 + 0 * le, 6 * le, -12 + 0 * le, 6 * le], axis=-1)
    k[:, 1] = np.stack([6 * le, (4 + phi) * l2, -6 * le, (2 - phi) * l2], axis=-1)
    k[:, 2] = -k[:, 0]
    k[:, 3] = np.stack([6 * le, (2 - phi) * l2, -6 * le, (4 + phi) * l2], axis=-1)
    k = k * c[:, None, None]
    m = np.zeros_like(k)
    for x, wt in zip(_GAUSS_X, _GAUSS_W, strict=True):
        nw, _, npsi, _ = _shapes(phi, le, 0.5 * (x + 1.0))
        m += 0.5 * wt * le[:, None, None] * (
            ra[:, None, None] * nw[:, :, None] * nw[:, None, :]
            + ri[:, None, None] * npsi[:, :, None] * npsi[:, None, :]
        )
    return k, m
