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
from stepbeam.errors import BeamError

positive = st.floats(1e-3, 1e3, allow_nan=False, allow_infinity=False)
spring = st.one_of(st.just(0.0), st.just(math.inf), st.floats(1e-3, 1e12))
# any printable text, quotes, backslashes and the words TOML gives meaning to
title = st.one_of(
    st.sampled_from(["", "inf", "nan", "true", '"', "\\", "a\\nb", "'''", "[x]", "Ø30 – €"]),
    st.text(st.characters(blacklist_categories=("Cc", "Cs")), max_size=40),
)
# a section may carry a shear coefficient or a shear area (Timoshenko theory)
shear = st.one_of(
    st.just({}),
    st.builds(lambda k: {"shear_coefficient": k}, st.floats(0.1, 2.0)),
    st.builds(lambda a: {"shear_area": a}, positive),
)
section = st.one_of(
    st.builds(lambda d, s: Circle(d, **s), positive, shear),
    st.builds(lambda d, r, s: Tube(d, d * r, **s), positive, st.floats(0.1, 0.9), shear),
    st.builds(lambda w, h, s: Rectangle(w, h, **s), positive, positive, shear),
    st.builds(lambda a, i: GenericSection(a, i, shear_coefficient=0.8), positive, positive),
    st.builds(GenericSection, positive, positive),
)
nu = st.floats(-0.99, 0.5)


@st.composite
def materials(draw: st.DrawFn) -> Material:
    e, rho = draw(st.floats(1.0, 1e12)), draw(st.floats(1.0, 1e4))
    kind = draw(st.sampled_from(["none", "nu", "g", "both"]))
    if kind == "none":
        return Material(e, rho)
    if kind == "nu":
        return Material(e, rho, poisson_ratio=draw(nu))
    if kind == "g":
        return Material(e, rho, shear_modulus=draw(st.floats(1.0, 1e12)))
    v = draw(nu)
    e = max(e, 10.0)  # a given G must itself lie in 1 .. 1e14 Pa
    return Material(e, rho, v, e / (2 * (1 + v)))


material = materials()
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
        theory=draw(st.sampled_from(["euler-bernoulli", "rayleigh"])),
    )


@settings(max_examples=60, deadline=None)
@given(beams())
def test_written_beam_files_read_back_equal(beam):
    assert beam_from_dict(tomllib.loads(beam_to_toml(beam))) == beam
    # in Timoshenko theory too, where every segment has kappa G A
    try:
        timo = beam.with_theory("timoshenko")
    except BeamError:  # a segment without G or kappa: refused, with its number
        return
    assert beam_from_dict(tomllib.loads(beam_to_toml(timo))) == timo
