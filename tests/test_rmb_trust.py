"""RMB on models that defeat the literal formulation: short segments, stiff supports and
springs, huge masses, near-zero springs, memory, overflow.

References: the exact method (dynamic stiffness, `modal_analysis(beam, "exact")`) on the
same beam; the discretization accuracy of RMB at the divisions used is measured against it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import stepbeam.methods._common as common
import stepbeam.methods.rmb.paper as rmb_paper
from stepbeam import (
    AccuracyWarning,
    Beam,
    BeamError,
    Circle,
    PointMass,
    Segment,
    SolverError,
    Spring,
    Support,
    modal_analysis,
    paper_beam,
)

STEEL = paper_beam().segments[0].material


def _rod(*lengths: float, d: float = 0.03) -> Beam:
    return Beam([Segment(length, Circle(d), STEEL) for length in lengths]).with_supports(
        "clamped", "free"
    )


def _mass_past_step() -> Beam:
    """The paper's beam with a mass 1 mm past its first step (a 1 mm segment)."""
    return dataclasses.replace(paper_beam(), masses=(PointMass(0.501, 0.2),))


SHORT = {
    "mass 1 mm past a step": (_mass_past_step(), 3, "paper", 3e-4),
    "0.5|0.001|0.5 p=3": (_rod(0.5, 0.001, 0.5), 3, "paper", 3e-4),
    "0.5|0.001|0.5 p=4": (_rod(0.5, 0.001, 0.5), 4, "paper", 2e-4),
    "0.5|0.001|0.5 p=5": (_rod(0.5, 0.001, 0.5), 5, "paper", 1e-4),
    "1|1e-6|1 simpson p=1": (_rod(1.0, 1e-6, 1.0), 1, "simpson", 1e-3),
}


@pytest.mark.parametrize("case", list(SHORT))
def test_short_segment_default_matches_exact(case):
    """The default (auto) result equals the exact one to the discretization accuracy
    (before: 14 % off on the first case, duplicated or 'unstable' on the others)."""
    beam, p, disposition, tol = SHORT[case]
    exact = modal_analysis(beam, "exact", 1).omega
    result = modal_analysis(beam, "rmb", 1, divisions=p, disposition=disposition)
    assert result.info.options["formulation"] == "fast"
    assert result.omega == pytest.approx(exact, rel=tol)
    assert result.info.warnings == ()


@pytest.mark.parametrize("case", list(SHORT))
def test_short_segment_explicit_paper_refuses(case):
    beam, p, disposition, _ = SHORT[case]
    with pytest.raises(SolverError, match=r"rounding estimate .* use formulation='fast'"):
        modal_analysis(beam, "rmb", 3, divisions=p, disposition=disposition, formulation="paper")


def test_a_posteriori_check_catches_what_the_a_priori_misses(monkeypatch):
    """With the a-priori gate lifted, the residual check in the flexibility form refuses
    the wrong paper frequencies of the issue's 0.5 | 0.001 | 0.5 m cantilever at p = 3
    (whose B~ keeps positive eigenvalues, so no earlier check fires)."""
    monkeypatch.setattr(rmb_paper, "TRUST_LIMIT", math.inf)
    with pytest.raises(SolverError, match=r"mode \d is off by about .* relative in omega\^2"):
        modal_analysis(_rod(0.5, 0.001, 0.5), "rmb", 3, divisions=3, formulation="paper")


def test_paper_warns_with_its_measured_rounding():
    """p = 30 on the paper's beam: paper is 3.9e-7 off the fast (long-double-exact) value;
    the warning quotes that size; p = 3 (Table 1) is clean."""
    beam = paper_beam()
    fast = modal_analysis(beam, "rmb", 3, divisions=30, formulation="fast").omega ** 2
    with pytest.warns(AccuracyWarning, match="mode 1: formulation 'paper' rounds omega"):
        paper = modal_analysis(beam, "rmb", 3, divisions=30, formulation="paper")
    measured = np.abs(paper.omega**2 / fast - 1)
    estimate = np.array(paper.info.details["rounding_a_posteriori"])
    assert np.all(estimate >= 0.5 * measured)
    assert np.all(estimate <= 10 * measured + 1e-12)
    assert modal_analysis(beam, "rmb", 3, divisions=3, formulation="paper").info.warnings == ()


def test_rigid_support_next_to_the_clamp():
    """A pin 3 mm from the clamp: fast solves it (before: 'singular model') and converges
    to the exact method."""
    beam = dataclasses.replace(_rod(1.0), springs=(Spring(0.003, math.inf),))
    exact = modal_analysis(beam, "exact", 3).omega
    errors = [
        np.abs(modal_analysis(beam, "rmb", 3, divisions=p, formulation="fast").omega / exact - 1)
        for p in (40, 80)
    ]
    assert np.all(errors[1] < 3e-5)
    assert np.log2(errors[0] / errors[1]) == pytest.approx(3.0, abs=0.4)


def test_paper_refuses_stiff_spring_and_huge_mass_cleanly():
    beam = paper_beam()
    stiff = dataclasses.replace(beam, springs=(Spring(beam.length / 2, 1e18),))
    heavy = dataclasses.replace(beam, masses=(PointMass(beam.length, 1e30),))
    for b in (stiff, heavy):
        with pytest.raises(SolverError, match="use formulation='fast'") as info:
            modal_analysis(b, "rmb", 3, divisions=3, formulation="paper")
        assert "unstable" not in str(info.value)
    # the fast formulation solves the stiff spring: exact 137.87, 277.94, 612.75 rad/s
    exact = modal_analysis(stiff, "exact", 3).omega
    fast = modal_analysis(stiff, "rmb", 3, divisions=40, formulation="fast").omega
    assert fast == pytest.approx(exact, rel=1e-4)


def test_near_zero_springs_follow_the_shared_policy():
    """translational = 1e-20 at both ends of a free-free beam: the soft modes are the
    rigid motions (omega from the springs), the elastic ones those of the free beam
    (before: 0.0032 and 0.0087 rad/s with a meaningless warning)."""
    beam = _rod(1.0).with_supports(Support(1e-20, 0.0), Support(1e-20, 0.0))
    exact = modal_analysis(beam, "exact", 4)
    result = modal_analysis(beam, "rmb", 4, divisions=100)
    assert result.info.details["soft_restraint_modes"] == 2
    assert result.omega[:2] == pytest.approx(exact.omega[:2], rel=1e-9)
    assert result.omega[2:] == pytest.approx(exact.omega[2:], rel=1e-5)
    assert result.info.warnings == ()


def test_lanczos_is_deterministic():
    beam = paper_beam()
    runs = [modal_analysis(beam, "rmb", 4, divisions=200) for _ in range(2)]
    assert "Lanczos" in runs[0].info.details["eigensolver"]
    assert np.array_equal(runs[0].omega, runs[1].omega)
    x = np.linspace(0, beam.length, 7)
    assert np.array_equal(runs[0].shapes[3].deflection(x), runs[1].shapes[3].deflection(x))


def test_memory_is_checked_before_allocating(monkeypatch):
    monkeypatch.setattr(common, "available_memory", lambda: 2**30)
    beam = paper_beam()
    with pytest.raises(BeamError, match=r"rmb with 120000001 particles .* needs about .* GiB"):
        modal_analysis(beam, "rmb", 3, divisions=10_000_000)
    with pytest.raises(BeamError, match=r"formulation='paper' with 24002 joint coordinates"):
        modal_analysis(beam, "rmb", 3, divisions=1000, formulation="paper")
    assert modal_analysis(beam, "rmb", 3, divisions=1000).lam[0] == pytest.approx(2.5101, abs=1e-4)


def test_overflow_is_a_clean_error():
    """density = 1e-300: omega^2 would overflow; a clean error (the model refuses the
    density before RMB sees it), not LAPACK noise or inf."""
    beam = paper_beam()
    for formulation in ("fast", "paper"):
        with pytest.raises((SolverError, BeamError), match="density"):
            material = dataclasses.replace(STEEL, density=1e-300)
            absurd = dataclasses.replace(
                beam, segments=tuple(dataclasses.replace(s, material=material) for s in beam.segments)
            )
            modal_analysis(absurd, "rmb", 3, divisions=3, formulation=formulation)


def test_a_mode_rounding_leaves_no_digit_of_is_refused() -> None:
    """A 1e30 kg mass (and 1e30 kg m^2) inside the two-span example: omega^2 of mode 3 is
    2e16 times mode 1's, and the flexibility form's rounding bound for it is 2e2 relative.
    That is no frequency (it printed 3.9e-6 Hz with a warning, where the exact method
    gives 26 Hz): a `SolverError`."""
    from pathlib import Path

    from stepbeam import PointMass, SolverError, load_beam

    two_span = load_beam(Path(__file__).resolve().parent.parent / "examples" / "two_span.toml")
    heavy = dataclasses.replace(two_span, masses=(PointMass(0.9, 1e30, 1e30),))
    with pytest.raises(SolverError, match=r"mode 3: .* no digit is left"):
        modal_analysis(heavy, "rmb", 3)


def test_an_address_space_limit_is_memory_not_available(monkeypatch):
    """Under ``ulimit -v`` (RLIMIT_AS) the memory available is the limit less what the
    process maps, whatever the machine has free (the guard passed, then numpy raised)."""
    import resource

    mapped = int(open("/proc/self/statm", encoding="ascii").read().split()[0]) * 4096
    monkeypatch.setattr(resource, "getrlimit", lambda which: (mapped + 2**30, -1))
    assert common.available_memory() is not None
    assert common.available_memory() <= 2**30 + 2**20  # (a page size of 4096 or more)
    with pytest.raises(BeamError, match=r"GiB is available to this process"):
        modal_analysis(paper_beam(), "rmb", 3, divisions=10_000_000)
    monkeypatch.setattr(resource, "getrlimit", lambda which: (resource.RLIM_INFINITY, -1))
    assert common._address_space_left() is None
