"""FEM and RMB designs solved together give the per-design frequencies.

Reference: `modal_analysis(beam, "fem" | "rmb", n)` of every design on its own (the
per-design methods, validated in test_fem*.py and test_rmb*.py). The batch paths
(`stepbeam.methods.fem.batch`, `stepbeam.methods.rmb.batch`) solve the same discrete
models in the same compliance form, so the frequencies agree to 1e-12 relative for the
lowest modes (measured: at most 1.2e-13 over the groups below, five modes) and, for higher
modes, within the per-design solver's own rounding estimate of omega^2 (eps r for the
ratio r = omega_i^2 / omega_1^2: 2e-12 at mode 10 of a pinned-pinned beam). Designs the
batch paths do not take, or whose per-design solution would warn or fail, are solved
one by one and keep the per-design answer and messages.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np
import pytest

from stepbeam import (
    AccuracyWarning,
    Beam,
    BeamError,
    Circle,
    Material,
    PointMass,
    Segment,
    SolverError,
    Spring,
    Support,
    modal_analysis,
    paper_beam,
)
from stepbeam.batch import _TOGETHER, evaluate_designs
from stepbeam.methods.fem import batch as fem_batch
from stepbeam.methods.rmb import batch as rmb_batch

from conftest import variant

RTOL = 1e-12
EPS = float(np.finfo(float).eps)


def _base(theory: str = "euler-bernoulli") -> Beam:
    beam = paper_beam()
    for s in range(beam.n_segments):
        beam = beam.with_material(s, poisson_ratio=0.3)  # a shear modulus for Timoshenko
    return beam.with_theory(theory)  # type: ignore[arg-type]


LAYOUTS: dict[str, Callable[[Beam, np.random.Generator], Beam]] = {
    "clamped-free": lambda b, rng: b,
    "pinned-pinned": lambda b, rng: b.with_supports("pinned", "pinned"),
    "free-free": lambda b, rng: b.with_supports("free", "free"),
    "pinned-free": lambda b, rng: b.with_supports("pinned", "free"),
    "elastic, mass, spring": lambda b, rng: replace(
        b,
        left=Support(1e6 * rng.uniform(0.5, 2.0), 1e4 * rng.uniform(0.5, 2.0)),
        right="free",
        masses=(PointMass(0.7 * b.length, rng.uniform(0.2, 1.0), 1e-4),),
        springs=(Spring(0.3 * b.length, 1e5 * rng.uniform(0.5, 2.0), 10.0),),
    ),
    "intermediate support": lambda b, rng: replace(
        b, left="pinned", springs=(Spring(0.6 * b.length, math.inf, 0.0),)
    ),
}
THEORIES = ("euler-bernoulli", "rayleigh", "timoshenko")
CASES = [("fem", {"mass": "consistent"}), ("fem", {"mass": "lumped"}), ("rmb", {}),
         ("rmb", {"disposition": "simpson", "divisions": 2})]


def _single(beams: list[Beam], method: str, n_modes: int, options: dict[str, Any]) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("error", AccuracyWarning)  # the references give no warning
        return np.array([modal_analysis(b, method, n_modes, **options).omega for b in beams])


def _relative(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.asarray(np.abs(a - b) / np.where(b > 0, b, 1.0))


def _solved_together(
    beams: list[Beam], method: str, n_modes: int, options: dict[str, Any]
) -> tuple[np.ndarray, np.ndarray]:
    """The batch path's frequencies of ``beams`` (grouped by key) and which it solved."""
    together = _TOGETHER[method]
    settings = together.settings(options)
    assert settings is not None
    rows = [together.design_row(b, settings, n_modes) for b in beams]
    assert all(r is not None for r in rows)
    omega = np.full((len(beams), n_modes), np.nan)
    solved = np.zeros(len(beams), dtype=bool)
    for key in {r[0] for r in rows if r is not None}:
        index = [i for i, r in enumerate(rows) if r is not None and r[0] == key]
        found, ok = together.solve_rows([rows[i] for i in index], n_modes, settings)
        omega[index], solved[index] = found, ok
    return omega, solved


@pytest.mark.parametrize(("method", "options"), CASES)
@pytest.mark.parametrize("theory", THEORIES)
def test_random_groups_solved_together_match_single_analyses(
    method: str, options: dict[str, Any], theory: str
) -> None:
    rng = np.random.default_rng(17)
    base = _base(theory)
    n_modes = 5
    for layout, make in LAYOUTS.items():
        beams = [make(variant(base, rng), rng) for _ in range(5)]
        omega, solved = _solved_together(beams, method, n_modes, options)
        assert solved.all(), layout  # the batch path took every design
        single = _single(beams, method, n_modes, options)
        assert np.max(_relative(omega, single)) <= RTOL, layout
        if layout == "free-free":
            assert np.all(omega[:, :2] == 0.0)


@pytest.mark.parametrize("method", ["fem", "rmb"])
def test_higher_modes_agree_within_the_per_design_rounding(method: str) -> None:
    """Ten modes (RMB: eight, where the rounding stays below its warning level): mode i
    within the per-design solver's rounding estimate of omega^2 (FEM: ``rounding_error``;
    RMB fast: 50 eps r), halved for omega, or 1e-12."""
    rng = np.random.default_rng(3)
    beams = [make(variant(_base(), rng), rng) for make in LAYOUTS.values() for _ in range(2)]
    n_modes = 10 if method == "fem" else 8
    omega, solved = _solved_together(beams, method, n_modes, {})
    assert solved.all()
    for row, beam in zip(omega, beams, strict=True):
        result = modal_analysis(beam, method, n_modes)
        n_rigid = int(np.sum(result.omega == 0.0))
        elastic = result.omega[n_rigid:]
        if method == "fem":
            rounding = np.asarray(result.info.details["rounding_error"])
        else:
            rounding = 50 * EPS * (elastic / elastic[0]) ** 2
        tolerance = np.maximum(RTOL, rounding / 2)
        assert np.all(_relative(row[n_rigid:], elastic) <= tolerance)
        assert np.all(row[:n_rigid] == 0.0)


@pytest.mark.parametrize("method", ["fem", "rmb"])
def test_evaluate_designs_mixes_topologies_and_failures_in_order(method: str) -> None:
    rng = np.random.default_rng(5)
    beams: list[Beam] = []
    for _ in range(3):
        base = variant(_base(), rng)
        beams += [LAYOUTS["clamped-free"](base, rng), LAYOUTS["elastic, mass, spring"](base, rng),
                  LAYOUTS["free-free"](base, rng).with_theory("rayleigh")]
    n_modes = 4
    # a design with fewer modes than asked: a NaN row with the per-design message
    tiny = Beam([Segment(1.0, Circle(0.02), Material(2e11, 7800.0))])
    designs = [*beams[:4], tiny, *beams[4:]]
    options: dict[str, Any] = {"elements": 1} if method == "fem" else {"divisions": 1}
    result = evaluate_designs(designs, method, n_modes, **options)
    assert result.failed.tolist() == [i == 4 for i in range(len(designs))]
    assert np.isnan(result.omega[4]).all()
    with pytest.raises(BeamError) as err:
        modal_analysis(tiny, method, n_modes, **options)
    assert result.messages[4] == str(err.value)
    single = _single(beams, method, n_modes, options)
    assert np.max(_relative(np.delete(result.omega, 4, axis=0), single)) <= RTOL
    assert all(m == "" for i, m in enumerate(result.messages) if i != 4)


def _one_by_one(
    designs: list[Beam], together: list[bool], method: str, n_modes: int, **options: Any
) -> None:
    """evaluate_designs gives the per-design rows and messages: exactly for the designs
    solved one by one, to `RTOL` for those solved ``together``."""
    result = evaluate_designs(designs, method, n_modes, **options)
    for i, beam in enumerate(designs):
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", AccuracyWarning)
                single = modal_analysis(beam, method, n_modes, **options)
        except (BeamError, SolverError) as err:
            assert result.failed[i] and result.messages[i] == str(err)
            continue
        if together[i]:
            assert np.max(_relative(result.omega[i], single.omega)) <= RTOL
        else:
            np.testing.assert_array_equal(result.omega[i], single.omega)
        assert result.messages[i] == "; ".join(single.info.warnings)


def test_what_the_fem_batch_path_does_not_take_falls_back() -> None:
    beam = paper_beam()
    settings = fem_batch.settings({})
    assert settings is not None
    soft = beam.with_supports(Support(1e-13, 0.0), "free")  # a soft spring: its own mode
    loaded = beam.with_segment(1, axial_force=2e3)
    for design in (soft, loaded):
        assert fem_batch.design_row(design, settings, 3) is None
    # Lanczos in the per-design solver: more unknowns than the dense limit, or asked for
    big = fem_batch.settings({"elements": 60})
    assert big is not None and fem_batch.design_row(beam, big, 3) is None
    assert fem_batch.settings({"eigensolver": "sparse"}) is None
    # a support 1e-4 L from the clamp: the bounds cannot exclude a warning, per design
    near = replace(beam, springs=(Spring(1e-4 * beam.length, math.inf, 0.0),))
    row = fem_batch.design_row(near, settings, 3)
    assert row is not None
    assert not fem_batch.solve_rows([row], 3, settings)[1].any()
    _one_by_one([beam, soft, loaded, near, beam], [True, False, False, False, True], "fem", 3)
    _one_by_one([beam, beam], [False, False], "fem", 3, elements=60)
    _one_by_one([beam, beam], [False, False], "fem", 3, eigensolver="sparse")


def _wire_clamped() -> Beam:
    """Wire (1 m, 30 um) clamped at x = 0, then 2 m of 30 mm, pinned at 1.5 m, clamped
    (test_rmb_contrast.py: the force method roots this chain at its right end)."""
    steel = Material(2.1e11, 7850.0)
    return Beam(
        [Segment(1.0, Circle(3e-5), steel)] + [Segment(1.0, Circle(0.03), steel)] * 2,
        left="clamped", right="clamped", springs=(Spring(1.5, translational=math.inf),),
    )


def test_what_the_rmb_batch_path_does_not_take_falls_back() -> None:
    beam = paper_beam()
    settings = rmb_batch.settings({})
    assert settings is not None
    assert rmb_batch.settings({"formulation": "paper"}) is None
    soft = beam.with_supports(Support(1e-13, 0.0), "free")
    loaded = beam.with_segment(0, foundation=1e5)
    for design in (soft, loaded):
        assert rmb_batch.design_row(design, settings, 3) is None
    # deflated per design: a 1e30 kg tip mass; rooted at the other end: the wire
    heavy = replace(beam, masses=(PointMass(beam.length, 1e30),))
    for design in (heavy, _wire_clamped()):
        row = rmb_batch.design_row(design, settings, 3)
        assert row is not None
        assert not rmb_batch.solve_rows([row], 3, settings)[1].any()
    # twenty modes: the per-design rounding estimate warns from mode 17 on
    row = rmb_batch.design_row(beam, settings, 20)
    assert row is not None and not rmb_batch.solve_rows([row], 20, settings)[1].any()
    designs = [beam, soft, loaded, heavy, _wire_clamped(), beam]
    _one_by_one(designs, [True, False, False, False, False, True], "rmb", 3)
    _one_by_one([beam, beam], [False, False], "rmb", 20)
    _one_by_one([beam, beam], [False, False], "rmb", 3, formulation="paper")


@pytest.mark.parametrize("layout", list(LAYOUTS))
def test_fem_bounds_hold_the_per_design_estimates(layout: str) -> None:
    """The batch path's bounds against the per-design estimates they stand for: the
    support rounding bound above ``support_rounding_error``, the discretization bound
    below ``discretization_error`` (random designs of every theory)."""
    rng = np.random.default_rng(11)
    captured: list[tuple[np.ndarray, ...]] = []
    original = fem_batch._no_warning

    def spy(mesh: Any, omega2: np.ndarray, share: np.ndarray, support: np.ndarray) -> Any:
        per_element = mesh.mass_per_length * mesh.length**4 / mesh.stiffness
        low = np.min(per_element, axis=1)[:, None] * omega2 / 720.0 * (1.0 - share)
        captured.append((support, low))
        return original(mesh, omega2, share, support)

    fem_batch._no_warning = spy  # type: ignore[assignment]
    try:
        for theory in THEORIES:
            beams = [LAYOUTS[layout](variant(_base(theory), rng), rng) for _ in range(3)]
            captured.clear()
            _solved_together(beams[:1], "fem", 4, {})
            support, low = captured[0]
            details = modal_analysis(beams[0], "fem", 4).info.details
            n = len(details["discretization_error"])
            assert np.all(support[0, -n:] >= details["support_rounding_error"])
            assert np.all(low[0, -n:] <= details["discretization_error"])
    finally:
        fem_batch._no_warning = original  # type: ignore[assignment]


@pytest.mark.parametrize("method", ["fem", "rmb"])
def test_a_failing_stacked_solve_leaves_its_designs_to_the_per_design_path(
    method: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A LAPACK error in a stacked call (which fails for every design when one matrix
    does) sends the chunk one by one, with the per-design answers."""
    module = fem_batch if method == "fem" else rmb_batch

    def refuse(*args: Any, **kwargs: Any) -> Any:
        raise np.linalg.LinAlgError("refused")

    monkeypatch.setattr(module, "largest_compliances", refuse)
    rng = np.random.default_rng(8)
    beams = [variant(paper_beam(), rng) for _ in range(3)]
    _, solved = _solved_together(beams, method, 3, {})
    assert not solved.any()
    _one_by_one(beams, [False] * 3, method, 3)


@pytest.mark.parametrize("method", ["fem", "rmb"])
def test_a_beam_built_around_its_checks_is_a_failed_row_not_an_error(method: str) -> None:
    # A NaN length or mass position set past the model's checks (as an unpickled or
    # hand-patched object may carry) crashed the batch paths' grouping (FEM: "cannot
    # convert float NaN to integer"; RMB: the BeamError escaped evaluate_designs); the
    # design is now the per-design path's failed row, its neighbours unchanged.
    base = paper_beam()
    nan_length = replace(base.segments[0])
    object.__setattr__(nan_length, "length", math.nan)
    forged_length = replace(base)
    object.__setattr__(forged_length, "segments", (nan_length, *base.segments[1:]))
    forged_mass = replace(base, masses=(PointMass(1.0, 1.0),))
    nan_position = replace(forged_mass.masses[0])
    object.__setattr__(nan_position, "position", math.nan)
    object.__setattr__(forged_mass, "masses", (nan_position,))
    designs = [base, forged_length, forged_mass, base.with_segment(0, length=0.45)]
    result = evaluate_designs(designs, method, 3)
    assert result.failed.tolist() == [False, True, True, False]
    for i in (1, 2):
        with pytest.raises(BeamError) as err:
            modal_analysis(designs[i], method, 3)
        assert result.messages[i] == str(err.value)
        assert np.isnan(result.omega[i]).all()
    for i in (0, 3):
        expected = modal_analysis(designs[i], method, 3).omega
        np.testing.assert_allclose(result.omega[i], expected, rtol=RTOL)
