"""Invariants of the exact method on random stepped beams (hypothesis).

Sources: these are properties of the Euler-Bernoulli eigenproblem itself, so exact
frequencies must obey them to rounding (STYLE.md, Tests):

- cutting a segment into two identical halves changes nothing (the member's dynamic
  stiffness is exact, Wittrick & Williams 1971);
- mirroring the beam (x -> L - x, supports swapped) changes nothing;
- omega scales as sqrt(E / rho) r / L^2 (r = sqrt(I / A), here d / 4 for circles):
  E I w'''' = omega^2 rho A w with x = L xi;
- every frequency is a root of the beam's transfer-matrix determinant, evaluated
  independently in mpmath (`reference.transfer_determinant`);
- modes are orthogonal in the kinetic-energy inner product
  int rho A w_i w_j dx + sum m w_i w_j + sum J w_i' w_j' (and have unit modal mass
  when ``normalization="mass"``).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from stepbeam import (
    Beam,
    Circle,
    Material,
    PointMass,
    Segment,
    Spring,
    Support,
    modal_analysis,
)

from reference import assert_roots_of_transfer_determinant, mass_matrix

SETTINGS = settings(max_examples=15, deadline=None, suppress_health_check=[HealthCheck.too_slow])
N_MODES = 6

classical = st.sampled_from(
    [Support(np.inf, np.inf), Support(np.inf, 0.0), Support(0.0, 0.0), Support(0.0, np.inf)]
)
elastic = st.builds(
    Support,
    st.floats(1e2, 1e7) | st.just(0.0) | st.just(np.inf),
    st.floats(1e1, 1e4) | st.just(0.0) | st.just(np.inf),
)


@st.composite
def segments(draw, n_min: int = 1, n_max: int = 4) -> list[Segment]:
    n = draw(st.integers(n_min, n_max))
    out = []
    for _ in range(n):
        length = draw(st.floats(0.1, 1.0))
        diameter = draw(st.floats(0.005, 0.05))
        e = draw(st.floats(0.5, 2.0)) * 2e11
        rho = draw(st.floats(0.5, 2.0)) * 7800.0
        out.append(Segment(length, Circle(diameter), Material(e, rho)))
    return out


@st.composite
def beams(draw, attachments: bool = True) -> Beam:
    segs = draw(segments())
    length = sum(s.length for s in segs)
    masses, springs = [], []
    if attachments and draw(st.booleans()):
        masses.append(PointMass(draw(st.floats(0.0, 1.0)) * length, draw(st.floats(0.0, 2.0)),
                                draw(st.floats(0.0, 1e-3))))
    if attachments and draw(st.booleans()):
        springs.append(Spring(draw(st.floats(0.05, 0.95)) * length,
                              draw(st.floats(0.0, 1e6)), draw(st.floats(0.0, 1e3))))
    return Beam(segs, left=draw(elastic), right=draw(elastic), masses=masses, springs=springs)


def omega(beam: Beam, **options) -> np.ndarray:
    return modal_analysis(beam, "exact", N_MODES, **options).omega


def same(a: np.ndarray, b: np.ndarray, rel: float = 1e-10) -> None:
    """Equal to ``rel`` relative; zero (rigid-body) frequencies equal to rel times the next."""
    scale = np.maximum(np.abs(a), np.max(np.abs(a)) * 1e-3)
    assert np.all(np.abs(a - b) <= rel * scale), (a, b)


@SETTINGS
@given(beam=beams(), which=st.integers(0, 3))
def test_halving_a_segment_changes_no_frequency(beam, which):
    k = which % beam.n_segments
    x = beam.boundaries[k] + 0.5 * beam.segments[k].length
    same(omega(beam.split_at([x])), omega(beam))


@SETTINGS
@given(beam=beams())
def test_mirroring_the_beam_changes_no_frequency(beam):
    same(omega(beam.reversed()), omega(beam))


@SETTINGS
@given(
    segs=segments(),
    left=classical,
    right=classical,
    e=st.floats(0.25, 4.0),
    rho=st.floats(0.25, 4.0),
    size=st.floats(0.5, 2.0),
    length=st.floats(0.5, 2.0),
)
def test_frequencies_scale_as_sqrt_e_over_rho_times_r_over_l_squared(
    segs, left, right, e, rho, size, length
):
    beam = Beam(segs, left=left, right=right)
    scaled = Beam(
        [
            Segment(
                s.length * length,
                Circle(s.section.diameter * size),
                Material(s.material.youngs_modulus * e, s.material.density * rho),
            )
            for s in segs
        ],
        left=left,
        right=right,
    )
    factor = np.sqrt(e / rho) * size / length**2
    same(omega(scaled), omega(beam) * factor)
    # lambda is a pure number: it does not change at all
    lam = modal_analysis(beam, "exact", N_MODES).lam
    assert modal_analysis(scaled, "exact", N_MODES).lam == pytest.approx(lam, rel=1e-10, abs=1e-8)


@SETTINGS
@given(beam=beams())
def test_modes_are_mass_orthonormal(beam):
    result = modal_analysis(beam, "exact", N_MODES, normalization="mass")
    gram = mass_matrix(result, range(N_MODES))
    assert gram == pytest.approx(np.eye(N_MODES), abs=1e-8)


@SETTINGS
@given(beam=beams(attachments=False), pieces=st.integers(2, 5))
def test_cutting_every_segment_into_equal_pieces_changes_no_frequency(beam, pieces):
    cuts = [
        x0 + seg.length * j / pieces
        for seg, x0 in zip(beam.segments, beam.boundaries[:-1], strict=True)
        for j in range(1, pieces)
    ]
    same(omega(beam.split_at(cuts)), omega(beam))
    # the split beam has the same number of rigid-body modes and the same shapes' nodes
    split = replace(beam.split_at(cuts))
    assert len(split.rigid_body_modes()) == len(beam.rigid_body_modes())


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(beam=beams())
def test_frequencies_are_roots_of_the_transfer_determinant(beam):
    result = modal_analysis(beam, "exact", N_MODES)
    top = result.omega[-1]
    nu = sum(s.length * (s.mass_per_length * top**2 / s.bending_stiffness) ** 0.25
             for s in beam.segments)
    # the modes of springs below SOFT E I / L^3 are the rigid motions they restrain, by a
    # first-order perturbation (tests/test_fem_robust.py, the issue-8 repros): their
    # omega (down to 1e-45 rad/s) is below what the determinant's root scan resolves
    n_low = len(beam.rigid_body_modes()) + result.info.details["soft_restraint_modes"]
    assert_roots_of_transfer_determinant(beam, result.lam[n_low:], 1e-11, dps=40 + int(nu))
