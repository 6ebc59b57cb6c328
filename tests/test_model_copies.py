"""Model constructors take what users type; copies change one field without nested replace."""

from __future__ import annotations

import pytest

from stepbeam import PINNED, STEEL, Beam, BeamError, Circle, Segment, Support, paper_beam


def test_support_names_are_accepted_where_supports_are():
    seg = Segment(1.0, Circle(0.02), STEEL)
    assert Beam([seg], left="pinned", right="sliding") == Beam(
        [seg], left=PINNED, right=Support(0.0, float("inf"))
    )
    assert Beam([seg], left="pinned") == Beam([seg]).with_supports("pinned", "free")


@pytest.mark.parametrize("value", ["elastic", "Pinned", 3, None])
def test_a_support_that_is_neither_a_name_nor_springs_is_refused(value):
    with pytest.raises(BeamError, match="supports: left"):
        Beam([Segment(1.0, Circle(0.02), STEEL)], left=value)


def test_with_segment_section_material_change_one_segment():
    beam = paper_beam()
    longer = beam.with_segment(0, length=0.7)
    assert longer.segments[0].length == 0.7 and longer.segments[1:] == beam.segments[1:]
    thicker = beam.with_section(-1, diameter=0.02)
    assert thicker.segments[-1].section == Circle(0.02)
    assert thicker.segments[:-1] == beam.segments[:-1]
    soft = beam.with_material(2, youngs_modulus=7e10)
    assert soft.segments[2].material.youngs_modulus == 7e10
    assert soft.segments[2].material.density == beam.segments[2].material.density
    assert beam == paper_beam()  # the original is unchanged


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda b: b.with_segment(4, length=1.0), "segment index must be in 0 .. 3"),
        (lambda b: b.with_segment(True, length=1.0), "segment index must be an integer"),
        (lambda b: b.with_section(0, width=1.0), "Circle has the fields diameter, shear_coefficient, shear_area, got width"),
        (lambda b: b.with_segment(0, length=-1.0), "length"),
    ],
)
def test_copies_refuse_bad_changes_with_the_field(call, message):
    with pytest.raises(BeamError, match=message):
        call(paper_beam())
