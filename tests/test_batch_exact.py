"""The exact method's vectorised batch path gives the per-design frequencies.

Reference: `modal_analysis(beam, "exact", n)` of every design on its own (the per-design
method, itself validated against closed forms and the paper in test_exact*.py). The
batch path follows the same trials, brackets and refinement across designs, so the
frequencies agree to 1e-12 relative (the accuracy asked of the method), on random
groups of every theory with elastic supports, point masses and intermediate springs.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import pytest

from stepbeam import Beam, PointMass, Segment, Spring, Support, modal_analysis, paper_beam
from stepbeam.batch import evaluate_designs
from stepbeam.methods.exact import batch as exact_batch

from conftest import variant
from reference import assert_same_roots

RTOL = 1e-12


def _base() -> Beam:
    beam = paper_beam()
    for s in range(beam.n_segments):
        beam = beam.with_material(s, poisson_ratio=0.3)  # a shear modulus for Timoshenko
    return beam


def _layouts(beam: Beam, rng: np.random.Generator) -> dict[str, Beam]:
    length = beam.length
    return {
        "clamped-free": beam,
        "pinned-pinned": beam.with_supports("pinned", "pinned"),
        "free-free": beam.with_supports("free", "free"),
        "elastic, mass, spring": replace(
            beam,
            left=Support(1e6 * rng.uniform(0.5, 2.0), 1e4 * rng.uniform(0.5, 2.0)),
            right="free",
            masses=(PointMass(0.7 * length, rng.uniform(0.2, 1.0), 1e-4),),
            springs=(Spring(0.3 * length, 1e5 * rng.uniform(0.5, 2.0), 10.0),),
        ),
        "intermediate support": replace(
            beam, left="pinned", springs=(Spring(0.6 * length, np.inf, 0.0),)
        ),
    }


def _relative(a: np.ndarray, b: np.ndarray) -> float:
    scale = np.where(b > 0, b, 1.0)
    return float(np.max(np.abs(a - b) / scale))


@pytest.mark.parametrize("theory", ["euler-bernoulli", "rayleigh", "timoshenko"])
def test_random_groups_solved_together_match_single_analyses(theory: str) -> None:
    rng = np.random.default_rng(13)
    base = _base().with_theory(theory)
    n_modes = 4
    for layout in _layouts(base, rng):
        beams = [_layouts(variant(base, rng), rng)[layout] for _ in range(6)]
        rows = [exact_batch.design_rows(b) for b in beams]
        assert all(exact_batch.batchable(b) for b in beams)
        assert len({key for key, _ in rows}) == 1, layout
        omega, solved = exact_batch.frequencies(exact_batch.stack(rows), n_modes, 1e-12)
        assert solved.all(), layout  # the vectorised path took every design
        single = np.array([modal_analysis(b, "exact", n_modes).omega for b in beams])
        assert _relative(omega, single) <= RTOL, layout


def test_evaluate_designs_mixes_topologies_in_order() -> None:
    rng = np.random.default_rng(5)
    base = _base()
    beams = []
    for _ in range(4):
        layouts = _layouts(variant(base, rng), rng)
        beams += [layouts["clamped-free"], layouts["elastic, mass, spring"],
                  layouts["free-free"].with_theory("rayleigh")]
    result = evaluate_designs(beams, "exact", 3)
    single = np.array([modal_analysis(b, "exact", 3).omega for b in beams])
    assert _relative(result.omega, single) <= RTOL
    assert result.ok.all() and result.messages == ("",) * len(beams)
    assert np.all(result.omega[2::3, :2] == 0.0)  # the free-free beams' rigid-body modes


def test_designs_the_vectorised_path_declines_are_solved_one_by_one(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A first bound below the modes (the per-design method grows it) sends every design
    to the per-design path, with the same frequencies."""
    rng = np.random.default_rng(2)
    beams = [variant(paper_beam(), rng) for _ in range(3)]
    monkeypatch.setattr(exact_batch, "_weyl_upper", lambda d, n: np.full(d.n_designs, 1.0))
    omega, solved = exact_batch.frequencies(
        exact_batch.stack([exact_batch.design_rows(b) for b in beams]), 3, 1e-12
    )
    assert not solved.any() and np.isnan(omega).all()
    result = evaluate_designs(beams, "exact", 3)
    single = np.array([modal_analysis(b, "exact", 3).omega for b in beams])
    assert_same_roots(result.omega, single)


@dataclass(frozen=True)
class _AxialSegment(Segment):
    """A segment carrying physics the batch path does not model."""

    axial_force: float = 0.0


def test_what_the_batch_path_does_not_model_falls_back() -> None:
    beam = paper_beam()
    soft = beam.with_supports(Support(1e-13, 0.0), "free")  # a soft spring: its own mode
    other = replace(beam, segments=(_AxialSegment(**vars(beam.segments[0])),
                                    *beam.segments[1:]))
    assert exact_batch.batchable(beam)
    assert not exact_batch.batchable(soft)
    assert not exact_batch.batchable(other)
    result = evaluate_designs([beam, soft, other], "exact", 3)
    for row, design in zip(result.omega, [beam, soft, other], strict=True):
        assert_same_roots(row, modal_analysis(design, "exact", 3).omega)


def test_axial_force_and_foundations_are_solved_one_by_one() -> None:
    """The batch path does not model loaded members: such designs take the per-design
    path (the model's new fields away from their defaults)."""
    beam = paper_beam()
    tension = beam.with_segment(1, axial_force=2e3)
    foundation = beam.with_segment(0, foundation=1e5)
    assert not exact_batch.batchable(tension) and not exact_batch.batchable(foundation)
    designs = [beam, tension, foundation]
    result = evaluate_designs(designs, "exact", 3)
    for row, design in zip(result.omega, designs, strict=True):
        assert_same_roots(row, modal_analysis(design, "exact", 3).omega)
    assert result.omega[1, 0] > result.omega[0, 0]  # tension stiffens


def test_invalid_options_fail_every_row_with_the_message() -> None:
    result = evaluate_designs([paper_beam(), paper_beam()], "exact", 2, tolerance=1.0)
    assert result.failed.all() and np.isnan(result.omega).all()
    assert all("tolerance must be" in m for m in result.messages)


def test_only_rigid_modes_asked() -> None:
    beam = paper_beam().with_supports("free", "free")
    omega, solved = exact_batch.frequencies(
        exact_batch.stack([exact_batch.design_rows(beam)]), 2, 1e-12
    )
    assert solved.all()
    np.testing.assert_array_equal(omega, [[0.0, 0.0]])
