"""The finite-element method: closed forms, orders of convergence, supports, attachments.

References, all computed here or in tests/reference.py with mpmath (30 digits):

- the frequency equations of uniform beams (Blevins 1979, Table 8-1), and those of a
  cantilever with a tip mass, 1 + cos l cosh l + a l (cos l sinh l - sin l cosh l) = 0
  (a = tip mass / beam mass), or a tip spring, the same with a l -> -K / l^3
  (K = k L^3 / E I) (Blevins 1979, Table 8-8);
- the transfer matrix of a stepped beam (exact field matrices of uniform segments,
  jumps at masses and springs, `reference.transfer_determinant`), solved for its roots: the exact frequencies
  of the paper's beam, 2.51010, 4.44542, 5.81961 to the six digits of Naguleswaran
  (2002) as quoted in Salinic & Nikolic (2013), Table 1;
- the theory of the element: the eigenvalue error of a uniform Hermite mesh is
  (beta h)^4 / 720 from above with the consistent mass, O(h^2) with the lumped mass.
"""

from __future__ import annotations

import math
import warnings

import mpmath as mp
import numpy as np
import pytest

from stepbeam import (
    AccuracyWarning,
    Beam,
    BeamError,
    PointMass,
    Spring,
    Support,
    modal_analysis,
)
from stepbeam.methods.fem.flex import flexibility
from stepbeam.methods.fem.mesh import assemble, build_mesh
from stepbeam.results import RigidModeShape

from conftest import uniform_beam
from reference import EQUATIONS, RIGID, refine_transfer_roots, roots

PAIRS = sorted(EQUATIONS)


# ------------------------------------------------------------------ exact references
def exact_omega2(beam: Beam, guesses: np.ndarray) -> np.ndarray:
    """Roots omega^2 of the transfer-matrix determinant (tests/reference.py, 40 digits)
    next to ``guesses`` [rad^2/s^2]."""
    lam = refine_transfer_roots(beam, beam.frequency_coefficient(np.sqrt(guesses)), dps=40)
    return beam.omega_from_coefficient(lam) ** 2


def _omega2_error(result, reference_lam) -> np.ndarray:
    """Relative error of omega^2 = (lambda / lambda_ref)^4 - 1 of the elastic modes."""
    return (result.lam[~result.rigid] / np.asarray(reference_lam)) ** 4 - 1


# ------------------------------------------------------------------ the paper's beam
def test_table1_exact_digits(beam):
    """Ten elements per segment give the six printed digits of the exact solution."""
    result = modal_analysis(beam, "fem", 3, elements=10)
    assert result.lam == pytest.approx([2.51010, 4.44542, 5.81961], abs=5e-6)


def test_paper_beam_against_transfer_matrix(beam):
    result = modal_analysis(beam, "fem", 4, elements=40)
    reference = exact_omega2(beam, result.omega**2)
    error = result.omega**2 / reference - 1
    # Consistent mass: an upper bound, and the estimate is asymptotically exact.
    assert np.all(error > 0)
    assert error == pytest.approx(result.info.details["discretization_error"], rel=1e-2)


def test_fine_mesh_keeps_its_digits(beam):
    """The flexibility sweep does not suffer the N^4 condition number of K: 1e4 elements per
    segment still give omega^2 to ~1e-11 (a factorization of K loses order one there)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        result = modal_analysis(beam, "fem", 3, elements=10_000)
    reference = exact_omega2(beam, result.omega**2)
    error = np.abs(result.omega**2 / reference - 1)
    assert np.all(error < 3e-11)
    assert np.all(error < result.info.details["rounding_error"])
    assert result.info.details["condition_estimate"] > 1e18


# ------------------------------------------------------------------ classical supports
@pytest.mark.parametrize(("left", "right"), PAIRS)
def test_classical_supports_consistent(left, right):
    """Every classical pair: omega^2 from above, within 2x the (beta h)^4 / 720 theory."""
    n = 20
    result = modal_analysis(uniform_beam(left, right), "fem", 4, elements=n)
    n_rigid = RIGID.get((left, right), 0)
    assert int(result.rigid.sum()) == n_rigid
    assert np.all(result.omega[:n_rigid] == 0) and np.all(result.rigid[:n_rigid])
    reference = np.array(roots(left, right, 4 - n_rigid))
    error = _omega2_error(result, reference)
    theory = (reference / n) ** 4 / 720
    assert np.all(error > 0)
    assert np.all(error < 2 * theory)
    assert np.all(error > theory / 2)
    assert error == pytest.approx(result.info.details["discretization_error"], rel=2e-2)


@pytest.mark.parametrize(("left", "right"), PAIRS)
def test_classical_supports_lumped(left, right):
    n = 40
    result = modal_analysis(uniform_beam(left, right), "fem", 4, elements=n, mass="lumped")
    n_rigid = RIGID.get((left, right), 0)
    reference = np.array(roots(left, right, 4 - n_rigid))
    error = np.abs(_omega2_error(result, reference))
    estimate = np.asarray(result.info.details["discretization_error"])
    assert np.all(error <= 1.1 * estimate)
    assert np.all(error < 2e-2)


# ------------------------------------------------------------------ orders of convergence
def _slopes(beam, reference_lam, mass, elements) -> np.ndarray:
    errors = []
    for n in elements:
        result = modal_analysis(beam, "fem", len(reference_lam), elements=int(n), mass=mass)
        errors.append(np.abs(_omega2_error(result, reference_lam)))
    h = 1.0 / np.asarray(elements, dtype=float)
    return np.array([np.polyfit(np.log(h), np.log(e), 1)[0] for e in np.array(errors).T])


def test_order_four_consistent_uniform():
    slopes = _slopes(uniform_beam(), roots("clamped", "free", 3), "consistent", [8, 16, 32, 64])
    assert slopes == pytest.approx([4.0] * 3, abs=0.1)


def test_order_two_lumped_uniform():
    slopes = _slopes(uniform_beam(), roots("clamped", "free", 3), "lumped", [8, 16, 32, 64])
    assert slopes == pytest.approx([2.0] * 3, abs=0.1)


def test_lumped_pinned_pinned_is_order_four():
    """The h^2 term of lumping is (h^2 / 12) [rho A w w'] at the ends: zero when pinned."""
    slopes = _slopes(uniform_beam("pinned", "pinned"), roots("pinned", "pinned", 3), "lumped",
                     [16, 32, 64, 128])
    assert slopes == pytest.approx([4.0] * 3, abs=0.1)


@pytest.mark.parametrize(("mass", "order"), [("consistent", 4.0), ("lumped", 2.0)])
def test_order_paper_beam(beam, mass, order):
    reference = exact_omega2(beam, modal_analysis(beam, "fem", 3, elements=40).omega ** 2)
    lam = beam.frequency_coefficient(np.sqrt(reference))
    slopes = _slopes(beam, lam, mass, [2, 4, 8, 16])
    assert slopes == pytest.approx([order] * 3, abs=0.15)


# ------------------------------------------------------------------ rigid-body modes
@pytest.mark.parametrize(("left", "right", "count"), [("free", "free", 2), ("free", "pinned", 1)])
def test_rigid_body_modes(left, right, count):
    beam = uniform_beam(left, right)
    result = modal_analysis(beam, "fem", count + 3, elements=30, normalization="mass")
    assert len(beam.rigid_body_modes()) == count
    assert list(result.rigid) == [True] * count + [False] * 3
    assert np.all(result.omega[:count] == 0)
    assert all(isinstance(s, RigidModeShape) for s in result.shapes[:count])
    reference = np.array(roots(left, right, 3))
    assert result.lam[count:] == pytest.approx(reference, rel=1e-5)
    # Elastic shapes are mass-orthogonal to the rigid ones (rho A = 1: integral of w_r w_e).
    x = np.linspace(0, 1, 20001)
    for rigid in result.shapes[:count]:
        for elastic in result.shapes[count:]:
            product = rigid.deflection(x) * elastic.deflection(x)
            assert abs(np.trapezoid(product, x)) < 1e-6


def test_rigid_modes_on_a_stepped_free_free_beam(beam):
    free = beam.with_supports("free", "free")
    for mass in ("consistent", "lumped"):
        result = modal_analysis(free, "fem", 4, elements=20, mass=mass)
        assert list(result.rigid) == [True, True, False, False]
        assert result.info.details["rigid_body_modes"] == 2


# ------------------------------------------------------------------ attachments
def test_tip_mass():
    a = 0.5

    def equation(x):
        return 1 + mp.cos(x) * mp.cosh(x) + a * x * (mp.cos(x) * mp.sinh(x) - mp.sin(x) * mp.cosh(x))

    beam = Beam(uniform_beam().segments, masses=[PointMass(1.0, a)])
    result = modal_analysis(beam, "fem", 3, elements=40)
    reference = [float(mp.findroot(equation, g)) for g in (1.42, 4.11, 7.19)]
    error = _omega2_error(result, reference)
    assert np.all(error > 0) and np.all(error < 1e-5)


def test_tip_spring():
    k = 30.0

    def equation(x):
        return 1 + mp.cos(x) * mp.cosh(x) - k / x**3 * (
            mp.cos(x) * mp.sinh(x) - mp.sin(x) * mp.cosh(x)
        )

    beam = Beam(uniform_beam().segments, springs=[Spring(1.0, translational=k)])
    result = modal_analysis(beam, "fem", 3, elements=40)
    reference = [float(mp.findroot(equation, g)) for g in (3.17, 5.0, 7.92)]
    error = _omega2_error(result, reference)
    assert np.all(error > 0) and np.all(error < 1e-5)


def test_rigid_intermediate_support():
    """A pinned-pinned beam held at mid-span: half-beams pinned-pinned and pinned-clamped."""
    beam = Beam(uniform_beam("pinned", "pinned").segments, Support.from_name("pinned"),
                Support.from_name("pinned"), springs=[Spring(0.5, math.inf)])
    result = modal_analysis(beam, "fem", 2, elements=40)
    assert result.info.details["elements"] == 40
    reference = [2 * math.pi, 2 * roots("clamped", "pinned", 1)[0]]
    assert result.lam == pytest.approx(reference, rel=1e-6)


@pytest.mark.parametrize("mass", ["consistent", "lumped"])
def test_masses_and_springs_against_transfer_matrix(beam, mass):
    """The paper's beam with a rotary-inertia mass, an intermediate and an end spring."""
    attached = Beam(
        beam.segments,
        masses=[PointMass(1.1, 0.4, 2e-3), PointMass(2.0, 0.05)],
        springs=[Spring(0.7, translational=2e4, rotational=50.0), Spring(2.0, translational=300.0)],
    )
    n = 40 if mass == "consistent" else 400
    result = modal_analysis(attached, "fem", 4, elements=n, mass=mass)
    reference = exact_omega2(attached, result.omega**2)
    error = np.abs(result.omega**2 / reference - 1)
    assert error == pytest.approx(result.info.details["discretization_error"], rel=1e-2)
    assert np.all(error < (1e-6 if mass == "consistent" else 1e-4))


def test_elastic_ends_between_the_classical_ones():
    """k -> 0 and k -> inf at the supports reach the free and clamped frequencies."""
    stiff = uniform_beam().with_supports(Support(1e12, 1e12), Support(0.0, 0.0))
    soft = uniform_beam().with_supports(Support(math.inf, math.inf), Support(1e-9, 1e-9))
    for beam in (stiff, soft):
        result = modal_analysis(beam, "fem", 3, elements=40)
        assert result.lam == pytest.approx(roots("clamped", "free", 3), rel=1e-6)


# ------------------------------------------------------------------ shapes
def test_cantilever_shapes():
    """Mode 1 of a uniform cantilever against w = cosh - cos - s (sinh - sin), max 1 at the tip."""
    lam = roots("clamped", "free", 1)[0]
    s = (math.cosh(lam) + math.cos(lam)) / (math.sinh(lam) + math.sin(lam))
    x = np.linspace(0, 1, 101)
    bx = lam * x
    ch, c, sh, sn = np.cosh(bx), np.cos(bx), np.sinh(bx), np.sin(bx)
    tip = math.cosh(lam) - math.cos(lam) - s * (math.sinh(lam) - math.sin(lam))
    w = (ch - c - s * (sh - sn)) / tip
    slope = lam * (sh + sn - s * (ch - c)) / tip
    moment = lam**2 * (ch + c - s * (sh + sn)) / tip  # E I = 1
    shear = lam**3 * (sh - sn - s * (ch + c)) / tip
    n = 40
    shape = modal_analysis(uniform_beam(), "fem", 1, elements=n).shapes[0]
    # Error bounds of cubic Hermite interpolation, times max |w''''| = lam^4 (|w| <= 1):
    # h^4 / 384, sqrt(3) h^3 / 216, h^2 / 12, h / 2 for w, w', w'', w''' (doubled).
    d4, h = lam**4, 1.0 / n
    assert shape.deflection(1.0) == pytest.approx(1.0)
    assert shape.deflection(x) == pytest.approx(w, abs=2 * d4 * h**4 / 384)
    assert shape.slope(x) == pytest.approx(slope, abs=2 * d4 * math.sqrt(3) / 216 * h**3)
    assert shape.bending_moment(x) == pytest.approx(moment, abs=2 * d4 * h**2 / 12)
    assert shape.shear_force(x) == pytest.approx(shear, abs=2 * d4 * h / 2)
    nodes, values = shape.points
    assert len(nodes) == 41 and values[-1] == pytest.approx(1.0)


def test_mass_normalization(beam):
    result = modal_analysis(beam, "fem", 3, elements=20, normalization="mass")
    for shape in result.shapes:
        assert shape.modal_mass == pytest.approx(1.0, rel=1e-12)
    # The FEM mass of a shape is the kinetic-energy integral of its interpolation
    # (4-point Gauss per element: exact for the degree-6 integrand).
    shape = result.shapes[0]
    nodes = shape.points[0]
    g, wg = np.polynomial.legendre.leggauss(4)
    a, b = nodes[:-1, None], nodes[1:, None]
    x = (a + b) / 2 + (b - a) / 2 * g[None, :]
    mu = np.array([s.mass_per_length for s in beam.segments])[beam.segment_index(x)]
    integral = np.sum((b - a) / 2 * wg[None, :] * mu * shape.deflection(x) ** 2)
    assert integral == pytest.approx(1.0, rel=1e-12)


def test_shape_outside_the_beam_is_an_error(beam):
    shape = modal_analysis(beam, "fem", 1, elements=4).shapes[0]
    with pytest.raises(BeamError, match="x must lie on the beam"):
        shape.deflection(2.5)


# ------------------------------------------------------------------ the operator
@pytest.mark.parametrize(
    "make",
    [
        lambda b: b,
        lambda b: b.with_supports("pinned", "pinned"),
        lambda b: b.with_supports(Support(1e4, 30.0), Support(math.inf, 0.0)),
        lambda b: Beam(b.segments, b.left, b.right, springs=[Spring(1.2, math.inf, 10.0)]),
        lambda b: b.with_supports("free", "free"),
        lambda b: b.with_supports("sliding", "free"),
    ],
)
def test_sweep_inverts_the_stiffness(beam, make):
    """K G = I - M R R^T (R: M-orthonormal rigid modes), on a small mesh (cond K ~ 1e6)."""
    b = make(beam)
    model = assemble(b, build_mesh(b, 3), "consistent")
    flex = flexibility(b, model)
    k = model.stiffness.toarray()
    g = flex.apply(np.eye(model.size))
    expected = np.eye(model.size) - model.mass @ flex.rigid @ flex.rigid.T
    assert np.abs(k @ g - expected).max() < 1e-9
    assert np.abs(g - g.T).max() < 1e-12 * np.abs(g).max()


def test_dense_and_lanczos_agree(beam):
    for mass in ("consistent", "lumped"):
        dense = modal_analysis(beam, "fem", 5, elements=30, mass=mass, eigensolver="dense")
        sparse = modal_analysis(beam, "fem", 5, elements=30, mass=mass, eigensolver="sparse")
        assert "eigh" in dense.info.details["eigensolver"]
        assert "eigsh" in sparse.info.details["eigensolver"]
        assert sparse.omega == pytest.approx(dense.omega, rel=1e-12)
        x = np.linspace(0, beam.length, 51)
        for a, b in zip(dense.shapes, sparse.shapes, strict=True):
            assert b.deflection(x) == pytest.approx(a.deflection(x), abs=1e-9)


# ------------------------------------------------------------------ solver facts, warnings
def test_degrees_of_freedom_and_details(beam):
    result = modal_analysis(beam, "fem", 3, elements=10)
    assert result.info.degrees_of_freedom == 2 * 40  # 41 nodes, clamp removes 2
    details = result.info.details
    assert details["elements"] == 40 and details["mass"] == "consistent"
    assert details["condition_estimate"] > 1e6
    free = modal_analysis(beam.with_supports("free", "free"), "fem", 3, elements=10)
    assert free.info.degrees_of_freedom == 82


def test_attachments_sit_on_nodes(beam):
    b = Beam(beam.segments, masses=[PointMass(0.123, 0.1)])
    mesh = build_mesh(b, 10)
    assert np.min(np.abs(mesh.nodes - 0.123)) < 1e-15
    assert mesh.n_elements == 40  # the cut segment shares its 10 elements: 2 + 8
    assert np.all(np.isin(beam.boundaries, mesh.nodes))


def test_rounding_warning():
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)
        quiet = modal_analysis(uniform_beam(), "fem", 3, elements=20)
    assert quiet.info.warnings == ()
    with pytest.warns(AccuracyWarning, match="rounding error .* exceeds its discretization"):
        loud = modal_analysis(uniform_beam(), "fem", 3, elements=3000)
    assert "elements=" in loud.info.warnings[0]


# ------------------------------------------------------------------ bad input
@pytest.mark.parametrize(
    ("options", "match"),
    [
        ({"elements": 0}, "elements must be an integer >= 1, got 0"),
        ({"elements": 2.5}, "elements must be an integer"),
        ({"elements": True}, "elements must be an integer"),
        ({"mass": "diagonal"}, "mass must be one of 'consistent', 'lumped', got 'diagonal'"),
        ({"eigensolver": "lu"}, "eigensolver must be one of"),
        ({"normalization": "unit"}, "normalization must be one of"),
        ({"element": 10}, "unknown option 'element' for method 'fem'"),
    ],
)
def test_bad_options(beam, options, match):
    with pytest.raises(BeamError, match=match):
        modal_analysis(beam, "fem", 3, **options)


def test_too_many_modes(beam):
    with pytest.raises(BeamError, match="n_modes must be <= 8 for elements=1"):
        modal_analysis(beam, "fem", 9, elements=1)
    with pytest.raises(BeamError, match="lumped"):
        modal_analysis(beam, "fem", 5, elements=1, mass="lumped")
    assert modal_analysis(beam, "fem", 8, elements=1).n_modes == 8


@pytest.mark.slow
def test_million_elements_per_segment(beam):
    """4e6 elements: the error stays below the rounding estimate eps * elements * ..."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", AccuracyWarning)
        result = modal_analysis(beam, "fem", 3, elements=1_000_000)
    reference = exact_omega2(beam, result.omega**2)
    error = np.abs(result.omega**2 / reference - 1)
    assert np.all(error < result.info.details["rounding_error"])


def test_the_eigensolver_option_states_the_dense_limit() -> None:
    """The option's help (from the docstring) gives the limit the code uses."""
    from stepbeam.methods.fem import eigen, method

    assert f"dense up to {eigen.DENSE_LIMIT}\n" in (method.solve.__doc__ or "")
