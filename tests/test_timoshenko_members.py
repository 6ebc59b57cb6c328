"""Uniform Timoshenko and Rayleigh members: shear coefficients, exact dynamic stiffness,
the clamped-clamped count J0 and the locking-free element.

Independent sources used here:

* G. R. Cowper, J. Appl. Mech. 33 (1966) 335-340: kappa of the solid circle, the
  rectangle and the tube; its thin-walled round tube limit kappa = 2 (1 + nu) / (4 + 3 nu).
* The pinned-pinned closed forms (w = sin k x, psi = Psi cos k x, k = n pi / L), written
  out below from the differential equations (Timoshenko 1921; e.g. Han, Benaroya & Wei,
  J. Sound Vib. 225 (1999) 935-988, eq. for the hinged-hinged beam), both spectra, plus
  the n = 0 mode w = 0, psi = const at omega_c; the Rayleigh closed form
  omega^2 = EI k^4 / (rho A + rho I k^2).
* The classic Euler-Bernoulli member dynamic stiffness (written out below from
  cos/sin/cosh/sinh) for the limit kGA -> inf, rho I -> 0.
* The transfer matrix exp(A L) of the first-order equations computed by mpmath at 60-200
  digits (no use of the module's wave roots or basis).
* Brute force counts for J0: sign changes of det T12(omega) (clamped-clamped determinant,
  mpmath) on a fine grid, and the number of eigenvalues below omega of a refined FEM of
  the clamped-clamped member (Sylvester inertia of K - omega^2 M).

No published table of Timoshenko frequencies is cited: we could not check printed digits
of Huang (1961) or Kapur (1966) here, so the checks are the closed forms and the
cross-method comparisons above.
"""

from __future__ import annotations

import math

import mpmath as mp
import numpy as np
import pytest
from scipy.linalg import eigh
from scipy.optimize import brentq

from stepbeam.errors import BeamError
from stepbeam.methods import _timoshenko as tm


# --------------------------------------------------------------------------- helpers
def steel_circle(slenderness: float, length: float = 1.0) -> dict[str, float]:
    """A solid circular steel member with L / r_g = slenderness (r_g = d / 4)."""
    e, nu, rho = 210e9, 0.3, 7850.0
    g = e / (2 * (1 + nu))
    r_g = length / slenderness
    d = 4 * r_g
    a = math.pi * d * d / 4
    i = a * r_g**2
    kappa = 6 * (1 + nu) / (7 + 6 * nu)
    return dict(ei=e * i, kga=kappa * g * a, rho_a=rho * a, rho_i=rho * i, length=length)


def pp_closed_form(p: dict[str, float], n: int) -> tuple[float, float]:
    """Roots omega of (rhoA rhoI/kGA) w^4 - (rhoA + rhoI k^2 + rhoA EI k^2/kGA) w^2 + EI k^4."""
    k2 = (n * math.pi / p["length"]) ** 2
    a = p["rho_a"] * p["rho_i"] / p["kga"]
    b = p["rho_a"] + p["rho_i"] * k2 + p["rho_a"] * p["ei"] * k2 / p["kga"]
    c = p["ei"] * k2 * k2
    disc = math.sqrt(b * b - 4 * a * c)
    return math.sqrt(2 * c / (b + disc)), math.sqrt((b + disc) / (2 * a))


def k_of(p: dict[str, float], omega: float) -> np.ndarray:
    return tm.dynamic_stiffness(p["ei"], p["kga"], p["rho_a"], p["rho_i"], p["length"], omega)[0]


def transfer_mp(p: dict[str, float], omega: float, dps: int) -> mp.matrix:
    """exp(A L) for the state (w, psi, Q, M), by mpmath."""
    mp.mp.dps = dps
    ei, kga = mp.mpf(p["ei"]), mp.mpf(p["kga"])
    ra, ri, ln = mp.mpf(p["rho_a"]), mp.mpf(p["rho_i"]), mp.mpf(p["length"])
    w2 = mp.mpf(omega) ** 2
    a = mp.matrix([[0, 1, 1 / kga, 0], [0, 0, 0, 1 / ei], [-ra * w2, 0, 0, 0],
                   [0, -ri * w2, -1, 0]])
    return mp.expm(a * ln)


def k_mp(p: dict[str, float], omega: float, dps: int = 60) -> np.ndarray:
    """K = [[T12^-1 T11, -T12^-1], [T21 - T22 T12^-1 T11, T22 T12^-1]] in mpmath."""
    t = transfer_mp(p, omega, dps)
    t11, t12 = t[0:2, 0:2], t[0:2, 2:4]
    t21, t22 = t[2:4, 0:2], t[2:4, 2:4]
    inv = t12**-1
    k = mp.matrix(4, 4)
    blocks = [(0, 0, inv * t11), (0, 2, -inv), (2, 0, t21 - t22 * inv * t11), (2, 2, t22 * inv)]
    for r0, c0, b in blocks:
        for i in range(2):
            for j in range(2):
                k[r0 + i, c0 + j] = b[i, j]
    return np.array([[float(k[i, j]) for j in range(4)] for i in range(4)])


def eb_member(ei: float, rho_a: float, length: float, omega: float) -> np.ndarray:
    """Classic Euler-Bernoulli dynamic stiffness (dofs w1, theta1, w2, theta2)."""
    nu = (rho_a * omega**2 * length**4 / ei) ** 0.25
    c, s, ch, sh = math.cos(nu), math.sin(nu), math.cosh(nu), math.sinh(nu)
    d = 1 - c * ch
    k1 = nu**3 * (c * sh + s * ch) / d
    k2 = nu**2 * s * sh / d
    k3 = nu * (s * ch - c * sh) / d
    k4 = nu**3 * (sh + s) / d
    k5 = nu**2 * (ch - c) / d
    k6 = nu * (sh - s) / d
    el = length
    return ei / el**3 * np.array([
        [k1, k2 * el, -k4, k5 * el],
        [k2 * el, k3 * el**2, -k5 * el, k6 * el**2],
        [-k4, -k5 * el, k1, -k2 * el],
        [k5 * el, k6 * el**2, -k2 * el, k3 * el**2],
    ])


def assemble(p: dict[str, float], n_el: int) -> tuple[np.ndarray, np.ndarray]:
    kel, mel = tm.element_matrices(p["ei"], p["kga"], p["rho_a"], p["rho_i"],
                                   p["length"] / n_el)
    n = 2 * (n_el + 1)
    k, m = np.zeros((n, n)), np.zeros((n, n))
    for e in range(n_el):
        sl = slice(2 * e, 2 * e + 4)
        k[sl, sl] += kel[0]
        m[sl, sl] += mel[0]
    return k, m


def fem_count_below(p: dict[str, float], n_el: int, omegas: np.ndarray) -> np.ndarray:
    """Eigenvalues below each omega of the clamped-clamped FEM (block LDL^T inertia)."""
    kel, mel = tm.element_matrices(p["ei"], p["kga"], p["rho_a"], p["rho_i"],
                                   p["length"] / n_el)
    w2 = (omegas**2)[:, None, None]
    a = kel[0] - w2 * mel[0]  # (n_omega, 4, 4)
    diag = a[:, :2, :2] + a[:, 2:, 2:]
    off = a[:, 2:, :2]  # block (node i+1, node i)
    count = np.zeros(len(omegas), dtype=int)
    dprev = None
    for _ in range(n_el - 1):  # interior nodes only (both ends clamped)
        if dprev is None:
            d = diag.copy()
        else:
            lmat = off @ np.linalg.inv(dprev)
            d = diag - lmat @ np.swapaxes(off, 1, 2)
        det = d[:, 0, 0] * d[:, 1, 1] - d[:, 0, 1] * d[:, 1, 0]
        tr = d[:, 0, 0] + d[:, 1, 1]
        count += np.where(det < 0, 1, np.where(tr < 0, 2, 0))
        dprev = d
    return count


# --------------------------------------------------------------------------- Cowper
def test_cowper_coefficients() -> None:
    assert tm.cowper_circle(0.3) == pytest.approx(7.8 / 8.8, rel=1e-15)
    assert tm.cowper_rectangle(0.3) == pytest.approx(13.0 / 15.3, rel=1e-15)
    assert tm.cowper_tube(0.3, 0.0) == pytest.approx(tm.cowper_circle(0.3), rel=1e-15)
    # Cowper's thin-walled round tube: 2 (1 + nu) / (4 + 3 nu)
    assert tm.cowper_tube(0.3, 1 - 1e-9) == pytest.approx(2.6 / 4.9, rel=1e-8)
    assert tm.cowper_circle(0.0) == pytest.approx(6 / 7, rel=1e-15)
    assert tm.cowper_rectangle(0.0) == pytest.approx(10 / 12, rel=1e-15)


@pytest.mark.parametrize("call, word", [
    (lambda: tm.cowper_circle(0.7), "poisson_ratio"),
    (lambda: tm.cowper_tube(0.3, 1.0), "diameter_ratio"),
    (lambda: tm.dynamic_stiffness(-1.0, 1.0, 1.0, 1.0, 1.0, 1.0), "EI"),
    (lambda: tm.dynamic_stiffness(1.0, 0.0, 1.0, 1.0, 1.0, 1.0), "kGA"),
    (lambda: tm.dynamic_stiffness(1.0, 1.0, 1.0, -1.0, 1.0, 1.0), "rho_i"),
    (lambda: tm.dynamic_stiffness(1.0, 1.0, 1.0, 1.0, 1.0, math.nan), "omega"),
])
def test_bad_input_names_the_field(call, word: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(BeamError, match=word):
        call()


# --------------------------------------------------------------------------- pinned-pinned
def _pp_root(p: dict[str, float], omega: float, n: int) -> float:
    """The root near omega of det K_psipsi = (a + b)(a - b) (w1 = w2 = 0, free psi).

    Mode n has psi = cos(n pi x / L), psi(L) = (-1)^n psi(0): a + b = 0 for even n,
    a - b = 0 for odd n (the two roots can be 1e-8 apart: n = 0 and the second spectrum
    n = 1 at slenderness 1000).
    """
    sign = 1 if n % 2 == 0 else -1

    def f(w: float) -> float:
        k = k_of(p, w)
        return float(k[1, 1] + sign * k[1, 3]) / float(abs(k[1, 1]) + abs(k[1, 3]))

    lo, hi = omega * (1 - 1e-9), omega * (1 + 1e-9)
    assert f(lo) * f(hi) < 0, f"no root of det K_psipsi near {omega}"
    return brentq(f, lo, hi, xtol=1e-300, rtol=1e-15, maxiter=200)


@pytest.mark.parametrize("slenderness", [5.0, 20.0, 100.0, 1000.0])
def test_pinned_pinned_both_spectra(slenderness: float) -> None:
    p = steel_circle(slenderness)
    wc = math.sqrt(p["kga"] / p["rho_i"])
    for n in (1, 2, 3, 7):
        w1, w2 = pp_closed_form(p, n)
        assert _pp_root(p, w1, n) == pytest.approx(w1, rel=1e-12)
        assert _pp_root(p, w2, n) == pytest.approx(w2, rel=1e-12)
        assert tm.pinned_frequencies(**p, n=n) == pytest.approx((w1, w2), rel=1e-14)
    # the n = 0 mode w = 0, psi = const at exactly the cut-off
    assert _pp_root(p, wc, 0) == pytest.approx(wc, rel=1e-12)


@pytest.mark.parametrize("slenderness", [5.0, 100.0, 1000.0])
def test_pinned_pinned_rayleigh(slenderness: float) -> None:
    p = steel_circle(slenderness)
    p["kga"] = math.inf
    for n in (1, 2, 5, 40):
        k = n * math.pi / p["length"]
        w = math.sqrt(p["ei"] * k**4 / (p["rho_a"] + p["rho_i"] * k * k))
        assert _pp_root(p, w, n) == pytest.approx(w, rel=1e-12)


# --------------------------------------------------------------------------- stiffness
@pytest.mark.parametrize("nu", [0.5, 1.2, 1.9, 2.1, 4.7, 9.0, 17.0])
def test_euler_bernoulli_limit(nu: float) -> None:
    ei, rho_a, length = 3.0, 2.0, 1.7
    omega = nu**2 / length**2 * math.sqrt(ei / rho_a)
    ref = eb_member(ei, rho_a, length, omega)
    scale = np.abs(ref).max()
    k = tm.dynamic_stiffness(ei, math.inf, rho_a, 0.0, length, omega)[0]
    assert np.abs(k - ref).max() / scale < 1e-12
    # kGA -> inf, rho I -> 0 together (g = EI / (kGA L^2) = rho I / (rho A L^2) = eps):
    # the difference vanishes linearly in eps
    def err(eps: float) -> float:
        k = tm.dynamic_stiffness(ei, ei / (eps * length**2), rho_a, eps * rho_a * length**2,
                                 length, omega)[0]
        return float(np.abs(k - ref).max() / scale)

    assert err(1e-6) / err(1e-8) == pytest.approx(100.0, rel=0.05)


@pytest.mark.parametrize("slenderness", [5.0, 30.0, 300.0])
@pytest.mark.parametrize("ratio", [1e-3, 0.3, 0.999, 1.0, 1.001, 2.5, 6.0])
def test_stiffness_matches_high_precision_transfer(slenderness: float, ratio: float) -> None:
    p = steel_circle(slenderness)
    omega = ratio * math.sqrt(p["kga"] / p["rho_i"])
    ref = k_mp(p, omega, dps=60 + int(slenderness))
    k = k_of(p, omega)
    # relative to the largest entry of each 2 x 2 block (the blocks have different units)
    for r in (slice(0, 1), slice(1, 2)):
        for c in (slice(0, 1), slice(1, 2)):
            rr = slice(r.start, 4, 2)
            cc = slice(c.start, 4, 2)
            scale = np.abs(ref[rr, cc]).max()
            assert np.abs(k[rr, cc] - ref[rr, cc]).max() / scale < 1e-10


def test_continuous_through_cutoff_and_finite_far_beyond() -> None:
    p = steel_circle(10.0)
    wc = math.sqrt(p["kga"] / p["rho_i"])
    at = k_of(p, wc)
    for eps in (1e-12, 1e-9, 1e-7):
        for side in (-1, 1):
            near = k_of(p, wc * (1 + side * eps))
            assert np.abs(near - at).max() / np.abs(at).max() < 50 * eps + 1e-13
    # long member, very high frequency: no overflow, symmetric
    q = steel_circle(1000.0, length=50.0)
    for omega in (1e2, 1e5, 1e7, 1e9):
        k = k_of(q, omega)
        assert np.all(np.isfinite(k))


def test_vectorised_over_members() -> None:
    ps = [steel_circle(s) for s in (5.0, 50.0, 500.0)]
    omega = 2.0e4
    many = tm.dynamic_stiffness([p["ei"] for p in ps], [p["kga"] for p in ps],
                                [p["rho_a"] for p in ps], [p["rho_i"] for p in ps], 1.0, omega)
    for j, p in enumerate(ps):
        assert np.array_equal(many[j], k_of(p, omega))


def test_series_and_basis_agree_at_the_switch() -> None:
    for g_, h_, lam_ in ((1e-3, 0.1, 15.0), (0.05, 3.9, 1.0), (0.2, 3.0, 2.0), (0.0, 0.0, 16.0)):
        g, h, lam = (np.array([v]) for v in (g_, h_, lam_))
        s1, s2 = tm.wave_roots(g, h, lam)
        a = tm._stiffness_series(g, h, lam, s1, s2)
        b = tm._stiffness_basis(g, h, lam, s1, s2)
        assert np.abs(a - b).max() / np.abs(b).max() < 1e-12


# --------------------------------------------------------------------------- J0
def _det_t12_signs(p: dict[str, float], omegas: np.ndarray, dps: int) -> np.ndarray:
    out = []
    for w in omegas:
        t = transfer_mp(p, float(w), dps)
        out.append(mp.sign(t[0, 2] * t[1, 3] - t[0, 3] * t[1, 2]))
    return np.array(out, dtype=float)


@pytest.mark.parametrize("slenderness, points", [
    (5.0, 250),
    pytest.param(12.0, 800, marks=pytest.mark.slow),
    pytest.param(40.0, 1500, marks=pytest.mark.slow),
])
def test_j0_equals_sign_changes_of_clamped_determinant(slenderness: float, points: int) -> None:
    p = steel_circle(slenderness)
    wc = math.sqrt(p["kga"] / p["rho_i"])
    omegas = np.linspace(1e-3, 5.0, points) * wc
    signs = _det_t12_signs(p, omegas, dps=30 + int(slenderness))
    changes = np.concatenate([[0], np.cumsum(signs[1:] * signs[:-1] < 0)])
    counts = np.array([tm.clamped_count(**p, omega=float(w))[0] for w in omegas])
    assert changes[-1] >= 8
    np.testing.assert_array_equal(counts, changes)


def test_j0_rayleigh_and_euler_bernoulli() -> None:
    p = steel_circle(8.0)
    p["kga"] = math.inf
    omegas = np.linspace(1.0, 4.0e5, 150)
    signs = _det_t12_signs(p, omegas, dps=30)
    changes = np.concatenate([[0], np.cumsum(signs[1:] * signs[:-1] < 0)])
    counts = np.array([tm.clamped_count(**p, omega=float(w))[0] for w in omegas])
    np.testing.assert_array_equal(counts, changes)
    # Euler-Bernoulli: the classic count floor(nu / pi) - [sign terms] gives nu in (4.73, 7.85)
    ei, rho_a = 1.0, 1.0
    for nu, expected in ((4.0, 0), (5.0, 1), (7.8, 1), (7.9, 2), (30.0, 9)):
        assert tm.clamped_count(ei, math.inf, rho_a, 0.0, 1.0, nu**2)[0] == expected


@pytest.mark.parametrize("slenderness, n_el", [(5.0, 200), (30.0, 400), (100.0, 1200)])
def test_j0_equals_refined_fem_count(slenderness: float, n_el: int) -> None:
    """FEM counts are lower bounds (Rayleigh-Ritz); where a 4x refinement does not change
    them and no FEM eigenvalue lies within 0.1 % above omega (FEM errors are positive) they are
    the exact count."""
    p = steel_circle(slenderness)
    wc = math.sqrt(p["kga"] / p["rho_i"])
    omegas = np.linspace(0.01, 3.0, 211) * wc
    fem = fem_count_below(p, n_el, omegas)
    fem4 = fem_count_below(p, 4 * n_el, omegas)
    counts = np.array([tm.clamped_count(**p, omega=float(w))[0] for w in omegas])
    assert np.all(fem4 <= counts)
    converged = (fem == fem4) & (fem_count_below(p, 4 * n_el, omegas * (1 + 1e-3)) == fem4)
    assert converged.mean() > 0.7
    np.testing.assert_array_equal(counts[converged], fem4[converged])


@pytest.mark.slow
def test_j0_equals_refined_fem_count_slender() -> None:
    p = steel_circle(1000.0)
    wc = math.sqrt(p["kga"] / p["rho_i"])
    omegas = np.linspace(0.05, 2.0, 23) * wc
    fem = fem_count_below(p, 20000, omegas)
    fem4 = fem_count_below(p, 80000, omegas)
    counts = np.array([tm.clamped_count(**p, omega=float(w))[0] for w in omegas])
    assert np.all(fem4 <= counts)
    converged = (fem == fem4) & (fem_count_below(p, 80000, omegas * (1 + 1e-4)) == fem4)
    assert converged.mean() > 0.5
    np.testing.assert_array_equal(counts[converged], fem[converged])


# --------------------------------------------------------------------------- FEM
def test_element_is_exact_static_stiffness() -> None:
    p = steel_circle(4.0)
    k, _ = tm.element_matrices(**p)
    assert np.abs(k[0] - k_of(p, 0.0)).max() / np.abs(k[0]).max() < 1e-13


def test_rayleigh_element_mass() -> None:
    """Phi = 0: Hermite consistent mass + rotary inertia rho I / (30 L) [[36, 3L, ...]]."""
    ra, ri, el = 2.0, 0.3, 1.5
    _, m = tm.element_matrices(1.0, math.inf, ra, ri, el)
    l2 = el * el
    trans = ra * el / 420 * np.array([[156, 22 * el, 54, -13 * el],
                                      [22 * el, 4 * l2, 13 * el, -3 * l2],
                                      [54, 13 * el, 156, -22 * el],
                                      [-13 * el, -3 * l2, -22 * el, 4 * l2]])
    rot = ri / (30 * el) * np.array([[36, 3 * el, -36, 3 * el],
                                     [3 * el, 4 * l2, -3 * el, -l2],
                                     [-36, -3 * el, 36, -3 * el],
                                     [3 * el, -l2, -3 * el, 4 * l2]])
    np.testing.assert_allclose(m[0], trans + rot, rtol=1e-14, atol=1e-15)


def _pp_fem(p: dict[str, float], n_el: int, modes: int) -> np.ndarray:
    k, m = assemble(p, n_el)
    keep = [i for i in range(k.shape[0]) if i not in (0, 2 * n_el)]  # w = 0 at both ends
    lam = eigh(k[np.ix_(keep, keep)], m[np.ix_(keep, keep)], eigvals_only=True,
               subset_by_index=(0, modes - 1))
    return np.sqrt(lam)


@pytest.mark.parametrize("theory, order", [("timoshenko", 2.0), ("rayleigh", 4.0)])
def test_fem_convergence_order(theory: str, order: float) -> None:
    """Rayleigh element (Hermite): h^4. IIE: h^2, its shear strain w' - psi is constant
    in each element (the static solution), so the energy of a varying shear force
    converges only like h^2."""
    p = steel_circle(10.0)
    if theory == "rayleigh":
        p["kga"] = math.inf
        k = 2 * math.pi
        exact = math.sqrt(p["ei"] * k**4 / (p["rho_a"] + p["rho_i"] * k * k))
    else:
        exact = pp_closed_form(p, 2)[0]
    ns = np.array([8, 16, 32, 64])
    err = np.array([_pp_fem(p, int(n), 2)[1] / exact - 1 for n in ns])
    assert np.all(err > 0)  # Rayleigh-Ritz: upper bounds
    slope = np.polyfit(np.log(ns), np.log(err), 1)[0]
    assert slope == pytest.approx(-order, abs=0.1)


def test_fem_no_locking_at_slenderness_1000() -> None:
    """At L / r = 1000 the Timoshenko frequencies are below Euler-Bernoulli's by 2e-5
    (n = 1) to 2e-4 (n = 3): 40 IIE elements reproduce them, and that shift, to 1e-6."""
    p = steel_circle(1000.0)
    q = dict(p, kga=math.inf, rho_i=0.0)
    timo = _pp_fem(p, 40, 3)
    eb = _pp_fem(q, 40, 3)
    exact = np.array([pp_closed_form(p, n)[0] for n in (1, 2, 3)])
    exact_eb = np.array([(n * math.pi) ** 2 * math.sqrt(p["ei"] / p["rho_a"]) for n in (1, 2, 3)])
    np.testing.assert_allclose(timo[:2], exact[:2], rtol=1e-6)
    # mode 3 carries the Hermite discretisation error 2.7e-6 of both elements; the shear
    # shift itself is exact to 1e-6 on every mode
    np.testing.assert_allclose(timo / eb, exact / exact_eb, rtol=1e-6)
