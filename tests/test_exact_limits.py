"""The exact method's guards: consistent warnings, refused unbounded or absurd requests,
and a count sweep whose cost grows linearly with the number of members."""

from __future__ import annotations

import re
import time

import numpy as np
import pytest

from stepbeam import STEEL, Beam, BeamError, Circle, Segment, modal_analysis, paper_beam
from stepbeam.methods.exact import method as exact
from stepbeam.methods.exact.sweep import build_chain, sweep


@pytest.mark.parametrize("tolerance", [1e-3, 1e-4, 1e-5])
def test_a_loose_tolerance_gives_no_warning_and_is_met(tolerance):
    # the reference: the same method at its default 1e-12 (itself checked against the
    # transfer-matrix determinant in test_exact.py)
    reference = modal_analysis(paper_beam(), "exact", 10).omega
    result = modal_analysis(paper_beam(), "exact", 10, tolerance=tolerance)
    assert result.info.warnings == ()
    assert np.all(np.abs(result.omega / reference - 1.0) <= tolerance)


def test_a_million_modes_is_refused_up_front():
    start = time.perf_counter()
    with pytest.raises(BeamError, match=r"n_modes = 1000000 .* about .* s .*cap of 60 s"):
        modal_analysis(paper_beam(), "exact", 1_000_000)
    assert time.perf_counter() - start < 1.0


def test_memory_of_a_huge_request_is_refused(monkeypatch):
    monkeypatch.setattr("stepbeam.methods._common.available_memory", lambda: 2**30)
    monkeypatch.setattr(exact, "MAX_SECONDS", 1e12)
    with pytest.raises(BeamError, match="needs about .* GiB of memory"):
        modal_analysis(paper_beam(), "exact", 10_000_000)


@pytest.mark.parametrize("length", [1e300, 1e-300, 1e150, 1e-150])
def test_absurd_lengths_are_refused_with_the_value(length):
    # the model refuses them first; the exact method's own check stays behind it
    with pytest.raises(BeamError, match="length .*got " + re.escape(f"{length:g}")):
        modal_analysis(Beam([Segment(length, Circle(0.02), STEEL)]), "exact", 2)


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (1e-40, "segment length = 1e-40 m (its 4th power)"),
        (1e-60, "segment length = 1e-60 m (its 4th power)"),
    ],
)
def test_the_methods_own_range_check_names_the_quantity(value, text):
    # behind the model's limits: a beam forged past them meets the exact method's check,
    # which names the largest power out of its range (l^4 = 1e-160, 1e-240 < 1e-150)
    beam = paper_beam()
    short = Segment(1.0, Circle(0.02), STEEL)
    object.__setattr__(short, "length", value)
    object.__setattr__(beam, "segments", (short, *beam.segments[1:]))
    with pytest.raises(BeamError, match=re.escape(text) + " is outside the range"):
        exact._check_scales(beam, 3)


def test_large_but_representable_lengths_still_scale_exactly():
    # omega L^2 sqrt(rho A / E I) is scale-free: lambda_1 = 1.8751040687... (clamped-free)
    for length in (1e-6, 1e6):
        beam = Beam([Segment(length, Circle(0.02), STEEL)])
        assert modal_analysis(beam, "exact", 1).lam[0] == pytest.approx(1.8751040687119611,
                                                                          rel=1e-12)


def alternating(n: int) -> Beam:
    return Beam([Segment(1.0 / n, Circle(0.02 if i % 2 == 0 else 0.025), STEEL)
                 for i in range(n)])


def test_the_count_sweep_is_linear_in_the_members():
    omega = np.linspace(50.0, 2000.0, 8)
    times = []
    for n in (1000, 8000):
        chain = build_chain(alternating(n))
        best = np.inf
        for _ in range(3):
            start = time.process_time()
            count = sweep(chain, omega).count
            best = min(best, time.process_time() - start)
        times.append(best)
    # below the first three frequencies of the alternating cantilever (95, 595, 1665 rad/s
    # within 0.1 % of the uniform beam of the mean EI and rho A)
    assert list(count) == [0, 1, 2, 2, 2, 2, 3, 3]
    assert times[1] / times[0] < 8.0 * 2.0  # linear, with room for timing noise
