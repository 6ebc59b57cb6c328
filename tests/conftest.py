"""Shared fixtures."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest
from hypothesis import settings

sys.path.insert(0, str(Path(__file__).parent))

from dataclasses import replace  # noqa: E402

import numpy as np  # noqa: E402

from stepbeam import Beam, GenericSection, Material, Segment, paper_beam  # noqa: E402

# CI runs the property tests on a fixed sequence of examples, so that a run can be
# repeated; locally every run explores new ones.
settings.register_profile("ci", derandomize=True, database=None)
if os.environ.get("CI"):
    settings.load_profile("ci")


@pytest.fixture(scope="session")
def beam():
    """The paper's three-stepped cantilever."""
    return paper_beam()


def uniform_beam(left: str = "clamped", right: str = "free", pieces: int = 1) -> Beam:
    """A uniform beam with E I = rho A = L = 1, cut into ``pieces`` identical segments."""
    segment = Segment(1.0 / pieces, GenericSection(area=1.0, second_moment=1.0), Material(1.0, 1.0))
    return Beam([segment] * pieces).with_supports(left, right)


def variant(beam: Beam, rng: np.random.Generator) -> Beam:
    """``beam`` with every segment's length and diameter within +-10 % (a design study)."""
    segments = [
        replace(
            s,
            length=s.length * rng.uniform(0.9, 1.1),
            section=replace(s.section, diameter=s.section.diameter * rng.uniform(0.9, 1.1)),
        )
        for s in beam.segments
    ]
    return replace(beam, segments=tuple(segments))
