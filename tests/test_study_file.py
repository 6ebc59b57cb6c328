"""Study files: what they read, and every refusal naming the field and the value."""

from __future__ import annotations

import math

import pytest

from stepbeam import BeamError
from stepbeam.study import Study
from stepbeam.study.design.spec import DEFAULT_SEED
from study_files import ROD, write_study

GRID = """
[[parameters]]
path = "segments[0].section.diameter"
values = [0.02, 0.03]
"""


def test_reads_a_study_file_relative_to_itself(tmp_path, monkeypatch):
    path = write_study(tmp_path, """
method = "rmb"
modes = 2
options = { divisions = 3 }
[[parameters]]
path = "segments[0].section.diameter"
range = { start = 0.02, stop = 0.03, num = 3 }
[[parameters]]
path = "material.youngs_modulus"
values = [2.0e11, 2.1e11]
[output]
path = "out.parquet"
chunk_size = 2
""")
    monkeypatch.chdir("/")
    study = Study.from_file(path)
    assert study.method == "rmb" and study.modes == 2 and dict(study.options) == {"divisions": 3}
    assert study.names == ("segments[0].section.diameter", "material.youngs_modulus")
    assert study.output == tmp_path / "out.parquet" and study.chunk_size == 2
    assert study.beam_file == tmp_path / "rod.toml"
    assert study.n_designs == 6 and study.sampling.kind == "grid"
    assert study.parameters[0].path.base == 0.02


def test_hashes_follow_what_determines_the_results(tmp_path):
    a = Study.from_file(write_study(tmp_path, GRID + '[output]\npath = "a.csv"\n'))
    b = Study.from_file(write_study(tmp_path, "# a comment\n" + GRID, name="b.toml"))
    assert a.study_hash == b.study_hash and a.beam_hash == b.beam_hash  # output, comments
    c = Study.from_file(write_study(tmp_path, GRID.replace("0.03", "0.031"), name="c.toml"))
    assert c.study_hash != a.study_hash and c.beam_hash == a.beam_hash
    d = Study.from_file(write_study(tmp_path, GRID, beam=ROD.replace("7850.0", "7800.0"),
                                    name="d.toml"))
    assert d.beam_hash != a.beam_hash and d.study_hash != a.study_hash


def test_to_dict_reads_back_to_an_equal_study(tmp_path):
    study = Study.from_file(write_study(tmp_path, """
[[parameters]]
path = "segments[0].length"
range = { start = 0.9, stop = 1.1 }
[[parameters]]
path = "material.density"
distribution = { kind = "truncnormal", mean = 7850.0, std = 50.0, low = 7700.0, high = 8000.0 }
[sampling]
kind = "sobol"
samples = 16
"""))
    again = Study.from_dict(study.to_dict())
    assert again.study_hash == study.study_hash
    assert (again.designs() == study.designs()).all()


def test_default_seed_is_documented_value(tmp_path):
    body = """
[[parameters]]
path = "segments[0].length"
range = { start = 0.9, stop = 1.1 }
[sampling]
kind = "random"
samples = 5
"""
    study = Study.from_file(write_study(tmp_path, body))
    seeded = Study.from_file(write_study(tmp_path, body + f"seed = {DEFAULT_SEED}\n", name="s.toml"))
    assert study.sampling.seed == DEFAULT_SEED == 0
    assert (study.designs() == seeded.designs()).all()


def test_values_are_in_the_beam_files_units(tmp_path):
    """A value replaces the number of the file, in the file's [units] (mm here)."""
    beam = ROD.replace("2.1e11", "210000.0").replace(
        "7850.0", "7.85e-9").replace("length = 1.0", "length = 1000.0").replace(
        "diameter = 0.02", "diameter = 20.0") + '[units]\nsystem = "N-mm-t"\n'
    study = Study.from_file(write_study(tmp_path, """
[[parameters]]
path = "segments[0].section.diameter"
values = [20.0, 30.0]
""", beam=beam))
    from stepbeam.beamfile import beam_from_dict
    from stepbeam.study.design.paths import with_values

    built = beam_from_dict(with_values(study.beam_data, [study.parameters[0].path], [30.0]))
    assert math.isclose(built.segments[0].section.diameter, 0.03, rel_tol=1e-15)


# ---- refusals: (study file body, beam file or None, words the message must hold) ---------
REFUSALS = [
    ("sensitivities = 'yes'\n" + GRID, None, ["sensitivities: must be true or false, got 'yes'"]),
    ("sensitivity = true\n" + GRID, None, ["unknown key 'sensitivity'"]),
    (GRID + "[output]\npath = 'out.txt'\n", None, ["output.path", "out.txt"]),
    (GRID + "[output]\nchunk = 3\n", None, ["output", "unknown key 'chunk'"]),
    (GRID + "[output]\nchunk_size = 0\n", None, ["output.chunk_size", "got 0"]),
    ("", None, ["parameters", "at least one"]),
    ("method = 'magic'\n" + GRID, None, ["method", "'magic'"]),
    ("modes = 0\n" + GRID, None, ["modes", "got 0"]),
    ("modes = 2.5\n" + GRID, None, ["modes", "2.5"]),
    ("options = { divisions = 3 }\n" + GRID, None, ["options", "'divisions'", "'exact'"]),
    ("method = 'rmb'\noptions = { divisions = 'many' }\n" + GRID, None,
     ["options.divisions", "'many'"]),
    ("method = 'rmb'\noptions = { disposition = 'odd' }\n" + GRID, None,
     ["options.disposition", "'odd'"]),
    # a value of the right type out of the method's range: refused here, in one line,
    # not a study of failed rows (each with the method's message)
    ("method = 'fem'\noptions = { elements = 0 }\n" + GRID, None,
     ["options.elements", ">= 1", "got 0"]),
    ("method = 'rmb'\noptions = { divisions = -1 }\n" + GRID, None,
     ["options.divisions", ">= 1", "got -1"]),
    ("options = { tolerance = 0.5 }\n" + GRID, None, ["options.tolerance", "got 0.5"]),
    ("options = { tolerance = nan }\n" + GRID, None, ["options.tolerance", "got nan"]),
    ("[[parameters]]\nvalues = [1.0]\n", None, ["parameters[0]", "missing key 'path'"]),
    ("[[parameters]]\npath = 'segments[0].section.width'\nvalues = [1.0]\n", None,
     ["parameters[0]", "segments[0].section.width", "no key 'width'", "diameter"]),
    ("[[parameters]]\npath = 'segments[1].length'\nvalues = [1.0]\n", None,
     ["segments[1].length", "1 segments", "indices 0 to 0", "index 1"]),
    ("[[parameters]]\npath = 'masses[0].mass'\nvalues = [1.0]\n", None,
     ["masses[0].mass", "no key 'masses'"]),
    ("[[parameters]]\npath = 'segments.1.length'\nvalues = [1.0]\n", None,
     ["path must be", "'segments.1.length'"]),
    ("[[parameters]]\npath = 'segments[0]'\nvalues = [1.0]\n", None,
     ["segments[0]", "not a number"]),
    ("[[parameters]]\npath = 'supports.left'\nvalues = [1.0]\n", None,
     ["supports.left", "'pinned'", "not a number", "translational = .."]),
    ("[[parameters]]\npath = 'supports.left.translational'\nvalues = [1.0]\n", None,
     ["supports.left is 'pinned'", "not a table", "translational = .."]),
    ("[[parameters]]\npath = 'title'\nvalues = [1.0]\n", None, ["'title'", "not a number"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = [1.0]\n",
     ROD.replace("length = 1.0", 'length = "1000 mm"'),
     ["'1000 mm'", "not a number", "plain number"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = [1.0]\n[[parameters]]\n"
     "path = 'segments[0].length'\nvalues = [2.0]\n", None, ["'segments[0].length'", "twice"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = [1.0]\nrange = { start = 1.0, "
     "stop = 2.0, num = 2 }\n", None, ["exactly one", "values, range"]),
    ("[[parameters]]\npath = 'segments[0].length'\n", None, ["exactly one", "got none"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = []\n", None,
     ["parameters[0].values", "non-empty"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = [1.0, 'x']\n", None,
     ["parameters[0].values[1]", "'x'"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = [1.0, nan]\n", None,
     ["parameters[0].values[1]", "nan"]),
    ("[[parameters]]\npath = 'segments[0].length'\nrange = { start = 1.0, stop = 1.0, num = 3 }\n",
     None, ["parameters[0].range", "start and stop must differ"]),
    ("[[parameters]]\npath = 'segments[0].length'\nrange = { start = 1.0, stop = 2.0, num = 1 }\n",
     None, ["parameters[0].range.num", "got 1"]),
    ("[[parameters]]\npath = 'segments[0].length'\nrange = { start = 1.0, stop = 2.0 }\n",
     None, ["parameters[0].range", "missing key 'num'"]),
    ("[[parameters]]\npath = 'segments[0].length'\nrange = { start = 1.0, stop = 'b', num = 2 }\n",
     None, ["parameters[0].range.stop", "'b'"]),
    ("[[parameters]]\npath = 'segments[0].length'\nrange = { start = 1.0, stop = 2.0, num = 2, "
     "step = 1 }\n", None, ["parameters[0].range", "unknown key 'step'"]),
    ("[[parameters]]\npath = 'segments[0].length'\ndistribution = { kind = 'normal', mean = 1.0, "
     "std = 0.1 }\n", None, ["parameters[0]", "distribution", "not a grid"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = [1.0]\n[sampling]\nkind = 'grid'\n"
     "samples = 10\n", None, ["sampling.samples", "grid", "10"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = [1.0]\n[sampling]\nkind = 'mesh'\n",
     None, ["sampling.kind", "'mesh'"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = [1.0]\n[sampling]\nkind = 'random'\n",
     None, ["sampling.samples", "needs samples"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = [1.0]\n[sampling]\nkind = 'random'\n"
     "samples = 0\n", None, ["sampling.samples", "got 0"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = [1.0]\n[sampling]\nkind = 'random'\n"
     "samples = 10\nseed = -1\n", None, ["sampling.seed", "got -1"]),
    ("[[parameters]]\npath = 'segments[0].length'\nvalues = [1.0]\n[sampling]\nkind = 'sobol'\n"
     "samples = 1000\n", None, ["sampling.samples", "power of 2", "1000", "1024"]),
    ("[[parameters]]\npath = 'segments[0].length'\nrange = { start = 1.0, stop = 2.0, num = 5 }\n"
     "[sampling]\nkind = 'random'\nsamples = 10\n", None, ["parameters[0].range.num", "grids"]),
]
LAWS = [
    ("{ kind = 'gamma', mean = 1.0 }", ["distribution.kind", "'gamma'"]),
    ("{ kind = 'normal', mean = 1.0 }", ["normal", "missing 'std'"]),
    ("{ kind = 'normal', mean = 1.0, std = 0.0 }", ["distribution.std", "> 0", "0.0"]),
    ("{ kind = 'normal', mean = 1.0, std = 0.1, sd = 1.0 }", ["unknown key 'sd'"]),
    ("{ kind = 'lognormal', median = -1.0, sigma = 0.1 }", ["distribution.median", "-1.0"]),
    ("{ kind = 'lognormal', median = 1.0, sigma = -0.1 }", ["distribution.sigma", "-0.1"]),
    ("{ kind = 'uniform', low = 2.0, high = 1.0 }", ["low must be < high", "2.0", "1.0"]),
    ("{ kind = 'truncnormal', mean = 1.0, std = 0.1, low = 9.0, high = 10.0 }",
     ["[low, high]", "30 std"]),
    ("{ kind = 'uniform', low = 1.0, high = inf }", ["distribution.high", "inf"]),
]
for law, words in LAWS:
    REFUSALS.append((
        f"[[parameters]]\npath = 'segments[0].length'\ndistribution = {law}\n"
        "[sampling]\nkind = 'random'\nsamples = 4\n", None, ["parameters[0]", *words]))


@pytest.mark.parametrize("body, beam, words", REFUSALS, ids=[r[2][0] for r in REFUSALS])
def test_refusal_names_field_and_value(tmp_path, body, beam, words):
    path = write_study(tmp_path, body, beam=beam or ROD)
    with pytest.raises(BeamError) as info:
        Study.from_file(path)
    text = str(info.value)
    assert text.startswith(str(path)) and "\n" not in text
    for word in words:
        assert word in text, (word, text)


@pytest.mark.parametrize("beam, words", [
    (ROD.replace("length = 1.0", "length = -1.0"), ["beam: rod.toml", "length", "-1"]),
    ("this is not toml", ["rod.toml", "not valid TOML"]),
])
def test_an_invalid_base_beam_is_refused(tmp_path, beam, words):
    with pytest.raises(BeamError) as info:
        Study.from_file(write_study(tmp_path, GRID, beam=beam))
    for word in words:
        assert word in str(info.value)


def test_missing_files_are_refused(tmp_path):
    with pytest.raises(BeamError, match="cannot read study file"):
        Study.from_file(tmp_path / "none.toml")
    (tmp_path / "s.toml").write_text('beam = "nowhere.toml"\n' + GRID)
    with pytest.raises(BeamError, match="nowhere.toml: cannot read beam file"):
        Study.from_file(tmp_path / "s.toml")
    (tmp_path / "s.toml").write_text(GRID)
    with pytest.raises(BeamError, match="missing key 'beam'"):
        Study.from_file(tmp_path / "s.toml")
    (tmp_path / "s.toml").write_text("beam = [")
    with pytest.raises(BeamError, match="not valid TOML"):
        Study.from_file(tmp_path / "s.toml")


def test_a_grid_too_large_is_refused_before_any_work(tmp_path):
    body = "".join(
        f"[[parameters]]\npath = '{p}'\nrange = {{ start = 1.0, stop = 2.0, num = 1000 }}\n"
        for p in ("segments[0].length", "material.density", "material.youngs_modulus")
    )
    with pytest.raises(BeamError, match="the grid has 1000000000 designs, at most 10000000"):
        Study.from_file(write_study(tmp_path, body))
