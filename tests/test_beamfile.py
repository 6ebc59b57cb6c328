"""Beam files: the documented layout is read; bad files give one clear line."""

from __future__ import annotations

import math

import pytest

from stepbeam import BeamError, beam_to_toml, load_beam, paper_beam
from stepbeam.beamfile import beam_from_dict

LAYOUT = """
title = "Three-stepped cantilever (Salinic & Nikolic 2013)"
[material]                     # default for every segment
youngs_modulus = 2.068e11      # Pa
density = 7850.0               # kg/m^3
[supports]
left = "clamped"
right = "free"
[[segments]]
length = 0.5
section = { shape = "circle", diameter = 0.03 }
[[segments]]
length = 0.6
section = { shape = "tube", outer_diameter = 0.03, inner_diameter = 0.01 }
youngs_modulus = 7.0e10
density = 2700.0
[[segments]]
length = 0.5
section = { shape = "rectangle", width = 0.02, height = 0.01 }
[[segments]]
length = 0.4
section = { area = 1e-5, second_moment = 1e-10 }
[[masses]]
position = 2.0
mass = 0.5
rotary_inertia = 0.0
[[springs]]
position = 1.1
translational = inf
rotational = 0.0
"""


def write(tmp_path, text, name="beam.toml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_documented_layout(tmp_path):
    beam = load_beam(write(tmp_path, LAYOUT))
    assert beam.n_segments == 4 and beam.length == pytest.approx(2.0)
    assert beam.segments[1].material.youngs_modulus == 7.0e10
    assert beam.segments[2].section.second_moment == pytest.approx(0.02 * 0.01**3 / 12)
    assert beam.masses[0].mass == 0.5
    assert math.isinf(beam.springs[0].translational)
    assert load_beam(write(tmp_path, beam_to_toml(beam), "again.toml")) == beam


def test_paper_beam_is_built_in():
    beam = paper_beam()
    d = [s.section.diameter for s in beam.segments]
    assert d == pytest.approx([0.03, 0.024, 0.0195, 0.0075])
    assert [s.length for s in beam.segments] == pytest.approx([0.5, 0.6, 0.5, 0.4])
    assert (beam.left.kind, beam.right.kind) == ("clamped", "free")


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("length = 0.5", "length = -0.5"), "segment 1: length must be a finite number > 0 [m], got -0.5"),
        (("length = 0.6", "length = nan"), "segment 2: length must be a finite number > 0 [m], got nan"),
        (('left = "clamped"', 'left = "hinged"'), "supports.left: must be clamped | pinned | free"),
        (('right = "free"\n', ""), "supports: missing key 'right'"),
        (("length = 0.4\n", "lenght = 0.4\n"), "segment 4: unknown key 'lenght'"),
        (('shape = "circle"', 'shape = "hexagon"'), "segment 1: section.shape: must be one of circle"),
        (("diameter = 0.03 }", "diameter = -0.03 }"), "segment 1: section: diameter must be a finite number > 0"),
        (("density = 7850.0 ", "density = 'heavy' "), "material: density must be a finite number > 0 [kg/m^3], got 'heavy'"),
        (("position = 2.0", "position = 2.5"), "mass 1: position must lie on the beam"),
        (("translational = inf", "translational = -1.0"), "spring 1: translational must be a number >= 0"),
        (("[material]", "[materials]"), "beam file: unknown key 'materials'"),
    ],
)
def test_bad_files_name_field_and_value(tmp_path, edit, message):
    old, new = edit
    assert old in LAYOUT
    path = write(tmp_path, LAYOUT.replace(old, new, 1))
    with pytest.raises(BeamError) as info:
        load_beam(path)
    text = str(info.value)
    assert text.startswith(str(path) + ": ")
    assert message in text
    assert "\n" not in text


def test_not_toml(tmp_path):
    with pytest.raises(BeamError, match="not valid TOML"):
        load_beam(write(tmp_path, "this is [not toml"))
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\x89PNG\r\n\x1a\n\xff\xfe")
    with pytest.raises(BeamError, match="not a TOML beam file"):
        load_beam(binary)
    with pytest.raises(BeamError, match="cannot read beam file"):
        load_beam(tmp_path / "missing.toml")


def test_only_a_regular_toml_file_of_a_sane_size_is_read(tmp_path, monkeypatch):
    """A directory, a pipe (reading it would block), a device (it never ends), a file
    above the size cap and TOML nested past Python's recursion limit: one line each."""
    import os

    import stepbeam.beamfile as beamfile

    with pytest.raises(BeamError, match="it is a directory"):
        load_beam(tmp_path)
    fifo = tmp_path / "pipe.toml"
    os.mkfifo(fifo)
    with pytest.raises(BeamError, match="pipe.toml: cannot read beam file .not a regular file"):
        load_beam(fifo)
    with pytest.raises(BeamError, match="not a regular file"):
        load_beam("/dev/zero")
    deep = write(tmp_path, "a = " + "[" * 2000 + "]" * 2000 + "\n")
    with pytest.raises(BeamError, match="nested too deeply"):
        load_beam(deep)
    monkeypatch.setattr(beamfile, "MAX_FILE_BYTES", 10)
    with pytest.raises(BeamError, match=r"bytes, more than 0 MiB"):
        load_beam(write(tmp_path, "title = 'more than ten bytes'\n"))
    for wrong in (None, 5, b"beam.toml", ["beam.toml"]):
        with pytest.raises(BeamError, match="beam file must be a file path"):
            load_beam(wrong)  # type: ignore[arg-type]


def test_missing_material(tmp_path):
    text = LAYOUT.replace("youngs_modulus = 2.068e11      # Pa\n", "")
    with pytest.raises(BeamError, match="segment 1: missing key 'youngs_modulus'"):
        load_beam(write(tmp_path, text))


def test_no_segments():
    with pytest.raises(BeamError, match="at least one"):
        beam_from_dict({"supports": {"left": "clamped", "right": "free"}, "segments": []})


# ---------------------------------------------------------------- every wrong type, anywhere
def _leaves(data, path=()):
    """Every (path, value) of a parsed beam file, tables and arrays included."""
    yield path, data
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _leaves(value, (*path, key))
    elif isinstance(data, list):
        for index, value in enumerate(data):
            yield from _leaves(value, (*path, index))


def _replaced(data, path, value):
    if not path:
        return value
    head, rest = path[0], path[1:]
    copy = dict(data) if isinstance(data, dict) else list(data)
    copy[head] = _replaced(data[head], rest, value)
    return copy


_WHERE = {"title": "title", "material": ("material", "segment 1"), "supports": "supports",
          "segments": "segment", "masses": "mass", "springs": "spring"}
_WRONG = [["circle"], {"a": 1}, True, "x", -1, 10**400, [], {}, __import__("datetime").date(2000, 1, 1)]


def test_every_wrong_type_anywhere_is_a_beam_error():
    """Each value of the documented layout replaced by each wrong type: a BeamError or a beam.

    Never another exception (the defect: ``shape = ["circle"]`` gave TypeError: unhashable).
    """
    import tomllib

    data = tomllib.loads(LAYOUT)
    tried = refused = 0
    for path, _ in list(_leaves(data)):
        if not path:
            continue
        for wrong in _WRONG:
            tried += 1
            try:
                beam_from_dict(_replaced(data, path, wrong))
            except BeamError as err:
                refused += 1
                text = str(err)
                assert "\n" not in text
                # the message starts with where: the segment, mass, spring, support ...
                assert text.startswith(_WHERE[path[0]]), (path, wrong, text)
    assert tried > 200 and refused > 0.9 * tried


@pytest.mark.parametrize("shape", ['["circle"]', "{a = 1}", "1", "true"])
def test_section_shape_of_the_wrong_type(tmp_path, shape):
    path = write(tmp_path, LAYOUT.replace('shape = "circle"', f"shape = {shape}", 1))
    with pytest.raises(BeamError, match=r"segment 1: section\.shape: must be one of circle, tube"):
        load_beam(path)


def test_empty_support_table_is_refused(tmp_path):
    path = write(tmp_path, LAYOUT.replace('left = "clamped"', "left = {}", 1))
    with pytest.raises(BeamError, match="supports.left: give 'translational' and/or 'rotational'"):
        load_beam(path)


def test_utf8_bom_is_accepted(tmp_path):
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + LAYOUT.encode("utf-8"))
    assert load_beam(path) == load_beam(write(tmp_path, LAYOUT))


@pytest.mark.parametrize("title", ["a\x1b[31mred", "tab\there", "line\nbreak", "nul\x00", "c1\x85"])
def test_control_characters_in_titles_are_refused(tmp_path, title):
    import json

    # JSON string escapes are TOML basic-string escapes for these characters
    text = LAYOUT.replace('title = "Three-stepped cantilever (Salinic & Nikolic 2013)"',
                          f"title = {json.dumps(title)}")
    with pytest.raises(BeamError, match=r"title: must not contain control characters, got U\+00"):
        load_beam(write(tmp_path, text))


@pytest.mark.parametrize("title", ["inf", 'say "hi" \\ back', "λ = 2.51, ω in rad/s"])
def test_titles_round_trip(tmp_path, title):
    import dataclasses

    beam = dataclasses.replace(paper_beam(), title=title)
    assert load_beam(write(tmp_path, beam_to_toml(beam))).title == title


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("length = 0.5", "length = 1e300"), "segment 1: length must lie in the physically "
         "meaningful range 1e-21 .. 1e6 [m], got 1e+300"),
        (("length = 0.5", "length = 1e-300"), "segment 1: length must lie in the physically "
         "meaningful range 1e-21 .. 1e6 [m], got 1e-300"),
        (("length = 0.5", "length = 1e-15"), "segment 1: length must be at least 1e-12 of the "
         "beam's length 1.5 m [m], got 1e-15"),
        (("diameter = 0.03 }", "diameter = 1e200 }"), "segment 1: section: diameter must lie in "
         "the physically meaningful range 1e-9 .. 1e6 [m], got 1e+200"),
        (("diameter = 0.03 }", "diameter = 1e-200 }"), "segment 1: section: diameter must lie in"),
        (("density = 7850.0 ", "density = 1e-300 "), "material: density must lie in the "
         "physically meaningful range 0.001 .. 1e6 [kg/m^3], got 1e-300"),
        (("youngs_modulus = 2.068e11", "youngs_modulus = 1e300"), "material: youngs_modulus "
         "must lie in the physically meaningful range 1 .. 1e14 [Pa]"),
        (("mass = 0.5", "mass = 1e40"), "mass 1: mass must lie in the physically meaningful "
         "range 0 .. 1e30 [kg]"),
        (("translational = inf", "translational = 1e300"), "spring 1: translational must lie in "
         "the physically meaningful range 0 .. 1e30 [N/m] (or inf for rigid), got 1e+300"),
    ],
)
def test_absurd_magnitudes_are_refused(tmp_path, edit, message):
    old, new = edit
    path = write(tmp_path, LAYOUT.replace(old, new, 1))
    with pytest.raises(BeamError) as info:
        load_beam(path)
    assert message in str(info.value)


def test_a_material_value_is_named_where_it_was_written(tmp_path):
    """A bad value of the [material] table is "material: ...", one of a segment's own
    material keys "segment N: ..." (both were "segment 1: ...")."""
    with pytest.raises(BeamError, match=r"beam.toml: material: density must be a finite"):
        load_beam(write(tmp_path, LAYOUT.replace("density = 7850.0 ", "density = -1.0 ")))
    own = LAYOUT.replace("density = 2700.0", "density = -2.0")  # the second segment's own
    with pytest.raises(BeamError, match=r"beam.toml: segment 2: density must be a finite"):
        load_beam(write(tmp_path, own))
