"""FEM on hard but valid inputs: soft springs, a support near a clamp, huge or absurd sizes.

References: the exact method (dynamic stiffness, Wittrick-Williams count) on the same
beam, and for the soft springs the rigid-body modes of the free beam.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from stepbeam import (
    CLAMPED,
    FREE,
    STEEL,
    AccuracyWarning,
    Beam,
    BeamError,
    Circle,
    Segment,
    Spring,
    Support,
    modal_analysis,
    paper_beam,
)
from stepbeam.methods.fem import memory_estimate


def _uniform(length: float = 1.0, diameter: float = 0.03, **kw: object) -> Beam:
    return Beam(segments=(Segment(length, Circle(diameter), STEEL),), **kw)  # type: ignore[arg-type]


def test_soft_springs_at_both_ends_give_the_exact_methods_answer() -> None:
    # was: SolverError "more rigid-body modes than the beam's 0"
    soft = Support(1e-20, 0.0)
    beam = _uniform(left=soft, right=soft)
    exact = modal_analysis(beam, "exact", 4)
    fem = modal_analysis(beam, "fem", 4, elements=40)
    # the two soft modes: the springs' rigid-motion frequencies (same policy, same values)
    assert fem.omega[:2] == pytest.approx(exact.omega[:2], rel=1e-12)
    elastic = fem.omega[2:] ** 2 / exact.omega[2:] ** 2 - 1
    estimate = np.asarray(fem.info.details["discretization_error"])
    assert np.all(elastic > 0)
    assert elastic == pytest.approx(estimate, rel=2e-2)  # the estimate means what it says
    assert fem.info.details["soft_restraint_modes"] == 2
    assert fem.info.warnings == ()


@pytest.mark.parametrize("position", [3e-3, 3e-4, 3e-5])
def test_rigid_support_near_the_clamp_no_false_warning(position: float) -> None:
    # was: "nearly allow a rigid-body motion (singular value 2.1e-12)" at 3e-4 on results
    # good to their discretization error, and a refusal at 3e-5
    beam = _uniform(left=CLAMPED, right=FREE,
                    springs=(Spring(position=position, translational=float("inf")),))
    exact = modal_analysis(beam, "exact", 4, tolerance=1e-13)
    fem = modal_analysis(beam, "fem", 4, elements=10)
    error = fem.omega**2 / exact.omega**2 - 1
    estimate = np.asarray(fem.info.details["discretization_error"])
    assert error == pytest.approx(estimate, rel=0.1)
    assert fem.info.warnings == ()


def test_support_rounding_estimate_is_the_size_of_the_actual_error() -> None:
    # at 1000 elements the discretization error (1e-14) is below what the support system
    # allows (1e-9): the warning is due, and its estimate is the size of the actual error
    beam = _uniform(left=CLAMPED, right=FREE,
                    springs=(Spring(position=3e-6, translational=float("inf")),))
    exact = modal_analysis(beam, "exact", 4, tolerance=1e-13)
    with pytest.warns(AccuracyWarning):
        fem = modal_analysis(beam, "fem", 4, elements=1000)
    error = np.abs(fem.omega**2 / exact.omega**2 - 1)
    estimate = np.asarray(fem.info.details["support_rounding_error"])
    assert np.max(error) < 10 * np.max(estimate)
    assert np.max(error) > np.max(estimate) / 100
    assert any("nearly allow a rigid-body motion" in w for w in fem.info.warnings)


def test_memory_is_refused_before_allocating() -> None:
    start = time.perf_counter()
    with pytest.raises(BeamError, match="elements=1000000000.*GiB of memory"):
        modal_analysis(paper_beam(), "fem", 3, elements=10**9)
    assert time.perf_counter() - start < 1.0


def test_memory_estimate_matches_the_measured_peak() -> None:
    # measured peak (ru_maxrss) of the paper's beam at elements=1000000 (8e6 unknowns),
    # 3 modes: 3.42 GB in all (428 B per unknown; README quotes 3.3 GB)
    estimate = memory_estimate(paper_beam(), 10**6, 3)
    assert estimate == pytest.approx(3.42e9, rel=0.1)


@pytest.mark.parametrize(
    ("length", "diameter"), [(1.0, 1e-200), (1e300, 0.03), (1e-300, 0.03)]
)
def test_absurd_magnitudes_are_refused_with_a_message(length: float, diameter: float) -> None:
    # was: numpy LinAlgError "SVD did not converge"; the model now refuses them first
    with pytest.raises(BeamError, match="physically meaningful range"):
        modal_analysis(_uniform(length, diameter, left=CLAMPED, right=FREE), "fem", 2)
