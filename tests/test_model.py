"""The beam model: validation messages, immutability, derived beams.

Section properties against their textbook formulas (A = pi d^2/4, I = pi d^4/64;
A = b h, I = b h^3/12; Gere & Timoshenko, Mechanics of Materials, App. D).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from stepbeam import (
    Beam,
    BeamError,
    Circle,
    GenericSection,
    Material,
    PointMass,
    Rectangle,
    Segment,
    Spring,
    Support,
    Tube,
)

STEEL = Material(2.0e11, 7800.0)


def test_sections():
    assert Circle(0.03).area == pytest.approx(math.pi * 0.03**2 / 4, rel=1e-15)
    assert Circle(0.03).second_moment == pytest.approx(math.pi * 0.03**4 / 64, rel=1e-15)
    tube = Tube(0.05, 0.04)
    assert tube.second_moment == pytest.approx(math.pi * (0.05**4 - 0.04**4) / 64, rel=1e-15)
    assert Rectangle(0.02, 0.05).second_moment == pytest.approx(0.02 * 0.05**3 / 12, rel=1e-15)
    assert GenericSection(1e-4, 1e-8).depth == pytest.approx(math.sqrt(12e-8 / 1e-4))


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Material(-1.0, 7800.0), "youngs_modulus must be a finite number > 0 [Pa], got -1.0"),
        (lambda: Material(2e11, float("nan")), "density must be a finite number > 0 [kg/m^3], got nan"),
        (lambda: Circle(0.0), "diameter must be a finite number > 0 [m], got 0.0"),
        (lambda: Tube(0.02, 0.03), "inner_diameter must be a finite number >= 0 and < outer"),
        (lambda: Rectangle("1", 2.0), "width must be a finite number > 0 [m], got '1'"),
        (lambda: Segment(-0.2, Circle(0.01), STEEL), "segment: length must be a finite number > 0 [m], got -0.2"),
        (lambda: Support(-5.0, 0.0), "translational must be a number >= 0 (or inf) [N/m], got -5.0"),
        (lambda: Support.from_name("hinged"), "support must be one of clamped, pinned, free, sliding"),
        (lambda: PointMass(0.5, -1.0), "mass: mass must be a finite number >= 0 [kg], got -1.0"),
        (lambda: Spring(0.5, float("nan")), "translational must be a number >= 0 (or inf)"),
        (lambda: Beam([]), "a beam needs at least one segment"),
        (lambda: Beam([Segment(1.0, Circle(0.01), STEEL)], masses=[PointMass(1.5, 1.0)]),
         r"mass 1: position must lie on the beam, 0 <= x <= 1 m, got 1.5"),
    ],
)
def test_validation_names_field_and_value(make, message):
    with pytest.raises(BeamError) as info:
        make()
    assert message in str(info.value)


def test_support_kinds():
    assert [Support.from_name(k).kind for k in ("clamped", "pinned", "free", "sliding")] == [
        "clamped", "pinned", "free", "sliding"]
    assert Support(math.inf, math.inf).kind == "clamped"
    assert Support(1e5, 0.0).kind == "elastic"
    assert str(Support(1e5, 2.0)) == "elastic(k_t=100000 N/m, k_r=2 N*m/rad)"


def test_model_objects_are_immutable(beam):
    with pytest.raises(dataclasses.FrozenInstanceError):
        beam.title = "x"  # type: ignore[misc]
    with pytest.raises(ValueError):
        beam.boundaries[0] = 1.0


def test_split_and_reverse_keep_the_beam(beam):
    split = beam.split_at([0.2, 1.3, 0.5])
    assert split.n_segments == beam.n_segments + 2
    assert split.length == pytest.approx(beam.length)
    assert split.segments[0].section == beam.segments[0].section
    rev = beam.reversed()
    assert rev.left.kind == "free" and rev.right.kind == "clamped"
    assert rev.segments[0] == beam.segments[-1]
    attached = dataclasses.replace(beam, masses=(PointMass(0.3, 1.0),), springs=(Spring(1.7, 10.0),))
    assert attached.reversed().masses[0].position == pytest.approx(1.7)
    assert attached.split_at_attachments().n_segments == beam.n_segments + 2


@pytest.mark.parametrize(
    ("left", "right", "count"),
    [("clamped", "free", 0), ("free", "free", 2), ("pinned", "free", 1), ("sliding", "free", 1),
     ("sliding", "sliding", 1), ("pinned", "pinned", 0), ("free", "sliding", 1)],
)
def test_rigid_body_modes(beam, left, right, count):
    assert len(beam.with_supports(left, right).rigid_body_modes()) == count


def test_frequency_coefficient_round_trip(beam):
    omega = np.array([10.0, 250.0])
    assert beam.omega_from_coefficient(beam.frequency_coefficient(omega)) == pytest.approx(omega)
    first = beam.segments[0]
    expected = (omega**2 * first.mass_per_length * beam.length**4 / first.bending_stiffness) ** 0.25
    assert beam.frequency_coefficient(omega) == pytest.approx(expected, rel=1e-14)


# ---------------------------------------------------------------- numpy numbers, ranges, types
def test_numpy_real_scalars_are_numbers():
    seg = Segment(np.float32(0.5), Circle(np.int64(1) / 100), Material(np.int64(200_000_000_000),
                                                                       np.float64(7800.0)))
    assert type(seg.length) is float and seg.length == 0.5
    assert seg.section.diameter == 0.01
    assert PointMass(np.float32(0.25), np.int32(2)).mass == 2.0
    assert Spring(np.float64(0.5), np.float64(np.inf)).translational == math.inf
    with pytest.raises(BeamError, match=r"length must be a finite number > 0 \[m\], got -0.5$"):
        Segment(np.float64(-0.5), Circle(0.01), STEEL)
    with pytest.raises(BeamError, match="got True"):
        Segment(np.bool_(True), Circle(0.01), STEEL)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Segment(1e300, Circle(0.01), STEEL),
         "segment: length must lie in the physically meaningful range 1e-21 .. 1e6 [m], got 1e+300"),
        (lambda: Segment(1e-300, Circle(0.01), STEEL), "range 1e-21 .. 1e6 [m], got 1e-300"),
        (lambda: Beam([Segment(1e-10, Circle(0.01), STEEL)]),
         "beam: length (the sum of the segments) must lie in the physically meaningful range "
         "1e-9 .. 1e6 [m], got 1e-10"),
        (lambda: Beam([Segment(6e5, Circle(0.01), STEEL)] * 2), "range 1e-9 .. 1e6 [m], got 1200000.0"),
        (lambda: Beam([Segment(1.0, Circle(0.01), STEEL), Segment(1e-13, Circle(0.01), STEEL)]),
         "segment 2: length must be at least 1e-12 of the beam's length 1 m [m], got 1e-13"),
        (lambda: Circle(1e200), "section: diameter must lie in the physically meaningful range"),
        (lambda: Circle(1e-200), "section: diameter must lie in"),
        (lambda: Rectangle(0.01, 1e7), "section: height must lie in"),
        (lambda: Tube(1e-3, 1e-3 - 1e-18), "section: area of the tube must lie in the physically "
         "meaningful range 1e-20 .. 1e14 [m^2]"),
        (lambda: GenericSection(1e-30, 1e-8), "section: area must lie in"),
        (lambda: Material(1e300, 7800.0), "youngs_modulus must lie in the physically meaningful "
         "range 1 .. 1e14 [Pa], got 1e+300"),
        (lambda: Material(2e11, 1e-300), "density must lie in the physically meaningful range "
         "0.001 .. 1e6 [kg/m^3], got 1e-300"),
        (lambda: PointMass(0.5, 1e31), "mass: mass must lie in the physically meaningful range "
         "0 .. 1e30 [kg], got 1e+31"),
        (lambda: PointMass(0.5, 1.0, 1e40), "rotary_inertia must lie in"),
        (lambda: Spring(0.5, 1e31), "translational must lie in the physically meaningful range "
         "0 .. 1e30 [N/m] (or inf for rigid)"),
        (lambda: Support(0.0, 1e300), "rotational must lie in"),
        (lambda: Beam(title=5, segments=[Segment(1.0, Circle(0.01), STEEL)]),
         "title: must be a string, got 5"),
        (lambda: Beam([Segment(1.0, Circle(0.01), STEEL)], title="a\x1b[2Jb"),
         r"title: must not contain control characters, got U+001B at character 2 of 'a\x1b[2Jb'"),
        (lambda: Beam([Segment(1.0, Circle(0.01), STEEL)], masses=PointMass(0.5, 1.0)),
         "masses: must be a sequence of PointMass (e.g. a list), got PointMass("),
        (lambda: Beam([Segment(1.0, Circle(0.01), STEEL)], springs=3),
         "springs: must be a sequence of Spring (e.g. a list), got 3"),
        (lambda: Beam(Segment(1.0, Circle(0.01), STEEL)), "segments: must be a sequence"),
    ],
)
def test_absurd_values_and_wrong_types_are_refused(make, message):
    with pytest.raises(BeamError) as info:
        make()
    assert message in str(info.value)


def test_extreme_but_valid_values_are_accepted():
    # the range ends themselves, and the ratios within one beam the methods must handle
    Beam([Segment(1e-9, Circle(1e-9), Material(1.0, 1e-3))])
    Beam([Segment(1e6 - 1.0, Circle(1e6), Material(1e14, 1e6)), Segment(1.0, Circle(1.0), STEEL)])
    Beam([Segment(1.0, Circle(0.03), STEEL), Segment(1e-6, Circle(3e-5), STEEL)])
    # splitting at a mass 1e-10 of the length from an end makes a segment that short
    tiny = Beam([Segment(1e-9, Circle(1e-9), STEEL)], masses=[PointMass(1e-19, 1.0)])
    assert tiny.split_at_attachments().segments[0].length == pytest.approx(1e-19)
    assert PointMass(0.0, 1e30, 1e30).mass == 1e30
    assert Spring(0.0, 1e-300).translational == 1e-300


def test_derived_areas_do_not_overflow_or_cancel():
    # A = pi/4 (D - d)(D + d): a thin wall keeps its digits (pi D t for t << D)
    tube = Tube(1.0, 1.0 - 2e-9)
    assert tube.area == pytest.approx(math.pi * 1.0 * 1e-9, rel=1e-6)
    assert tube.second_moment == pytest.approx(math.pi / 8 * 1.0**3 * 1e-9, rel=1e-6)
    assert math.isfinite(Circle(1e6).second_moment)


class _DuckSection:
    def __init__(self, area, second_moment=1e-8, depth=0.03):
        self.area, self.second_moment, self.depth = area, second_moment, depth

    def to_dict(self):
        return {"area": self.area, "second_moment": self.second_moment}


@pytest.mark.parametrize(
    ("section", "message"),
    [
        (_DuckSection(float("nan")), "segment: section area must be a finite number > 0 [m^2], got nan"),
        (_DuckSection(1e-4, -1.0), "section second_moment must be a finite number > 0 [m^4], got -1.0"),
        (_DuckSection(1e-4, 1e-8, "deep"), "section depth must be a finite number > 0 [m], got 'deep'"),
        (_DuckSection(1e200), "section area must lie in the physically meaningful range"),
    ],
)
def test_duck_typed_sections_are_validated(section, message):
    with pytest.raises(BeamError) as info:
        Segment(1.0, section, STEEL)
    assert message in str(info.value)


def test_positions_within_the_node_tolerance_snap_to_the_ends():
    beam = Beam([Segment(1.0, Circle(0.01), STEEL), Segment(1.0, Circle(0.008), STEEL)],
                masses=[PointMass(2.0 + 1e-13, 1.0)], springs=[Spring(-1e-13, 5.0)])
    assert beam.masses[0].position == 2.0 and beam.springs[0].position == 0.0
    mirrored = beam.reversed()
    assert mirrored.masses[0].position == 0.0 and mirrored.springs[0].position == 2.0
    assert mirrored.reversed() == beam
    # lengths whose sum rounds differently backwards (0.1 + 0.2 + 0.3 != 0.3 + 0.2 + 0.1)
    odd = Beam([Segment(x, Circle(0.01), STEEL) for x in (0.1, 0.2, 0.3)],
               masses=[PointMass(0.0, 1.0)])
    assert odd.reversed().masses[0].position == odd.reversed().length
    with pytest.raises(BeamError, match="mass 1: position must lie on the beam"):
        Beam([Segment(1.0, Circle(0.01), STEEL)], masses=[PointMass(1.0 + 1e-9, 1.0)])
