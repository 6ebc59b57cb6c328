"""Beam files written by `beam_to_toml` read back to the same beam (hypothesis round trip)."""

from __future__ import annotations

import math
import tomllib

from hypothesis import given, settings
from hypothesis import strategies as st

from stepbeam import (
    Beam,
    Circle,
    GenericSection,
    Material,
    PointMass,
    Rectangle,
    Segment,
    Spring,
    Support,
    Tube,
    beam_to_toml,
)
from stepbeam.beamfile import beam_from_dict

positive = st.floats(1e-3, 1e3, allow_nan=False, allow_infinity=False)
spring = st.one_of(st.just(0.0), st.just(math.inf), st.floats(1e-3, 1e12))
# any printable text, quotes, backslashes and the words TOML gives meaning to
title = st.one_of(
    st.sampled_from(["", "inf", "nan", "true", '"', "\\", "a\\nb", "'''", "[x]", "Ø30 – €"]),
    st.text(st.characters(blacklist_categories=("Cc", "Cs")), max_size=40),
)
section = st.one_of(
    st.builds(Circle, positive),
    st.builds(lambda d, r: Tube(d, d * r), positive, st.floats(0.1, 0.9)),
    st.builds(Rectangle, positive, positive),
    st.builds(GenericSection, positive, positive),
)
material = st.builds(Material, st.floats(1.0, 1e12), st.floats(1.0, 1e4))
segment = st.builds(Segment, positive, section, material)


@st.composite
def beams(draw: st.DrawFn) -> Beam:
    segments = draw(st.lists(segment, min_size=1, max_size=4))
    length = sum(s.length for s in segments)
    position = st.floats(0.0, 1.0).map(lambda f: f * length)
    masses = draw(st.lists(st.builds(PointMass, position, positive, st.floats(0, 10)), max_size=2))
    springs = draw(st.lists(st.builds(Spring, position, spring, spring), max_size=2))
    return Beam(
        segments, left=Support(draw(spring), draw(spring)), right=Support(draw(spring), draw(spring)),
        masses=masses, springs=springs, title=draw(title),
    )


@settings(max_examples=60, deadline=None)
@given(beams())
def test_written_beam_files_read_back_equal(beam):
    assert beam_from_dict(tomllib.loads(beam_to_toml(beam))) == beam
