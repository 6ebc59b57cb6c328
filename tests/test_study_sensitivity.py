"""Design studies with ``sensitivities = true``: df/dp per design, mode and parameter.

References
----------
- Central differences of the study's own frequency columns: a grid study of 9 equally
  spaced values of one parameter (spacing h / 2, binary-exact values so that the spacing
  is exact) gives the fourth-order central difference
  [8 (f(p+h) - f(p-h)) - (f(p+2h) - f(p-2h))] / (12 h) at steps h and h / 2. Their
  truncation is ~(h/p)^4, and the difference of the two estimates bounds the error of the
  finer one; the test allows 4 times that plus a rounding floor, 3 times the finer
  estimate's rounding 1.5 e_f p / (h / 2) in (p/f) df/dp, e_f the frequencies' noise
  (2.6e-16 exact, 2.4e-15 RMB, 1.1e-13 FEM, measured in tests/test_sensitivity.py), as
  tests/test_sensitivity.py does.
- Closed forms: a uniform pinned-pinned Euler-Bernoulli beam has
  omega_n = (n pi / L)^2 sqrt(E I / (rho A)) (Blevins 1979, Table 8-1), so that
  (E/f) df/dE = 1/2, (rho/f) df/drho = -1/2, (L/f) df/dL = -2 and, for a circle of
  diameter d (I / A = d^2 / 16), (d/f) df/dd = 1, for every mode.
- Units: a beam file in N, mm, t describes the same beam as one in SI with every length
  1000 times larger and E 10^6 times smaller (MPa), so df/dd per mm is df/dd per m over
  1000 and df/dE per MPa is df/dE per Pa times 10^6.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from stepbeam import BeamError
from stepbeam.cli import main
from stepbeam.study import Study, StudyResult, sweep
from stepbeam.study.design import run as run_module
from study_files import ROD, write_study

#: The frequencies' noise e_f per method (measured in tests/test_sensitivity.py)
NOISE = {"exact": 2.6e-16, "rmb": 2.4e-15, "fem": 1.1e-13}


def floor(method: str, relative_step: float) -> float:
    """3 times the rounding 1.5 e_f / (h / 2 / p) of the finer difference, in (p/f) df/dp."""
    return 3 * 1.5 * NOISE[method] / (relative_step / 2)


#: The shaft of examples/shaft.toml with binary-exact base values (so that every grid
#: value p0 + n h / 2 is exact)
SHAFT = """
title = "Stepped shaft with a disc on elastic bearings"
[material]
youngs_modulus = 2.1e11
density = 7850.0
[supports]
left = { translational = 2.0e7, rotational = 0.0 }
right = { translational = 2.0e7, rotational = 0.0 }
[[segments]]
length = 0.3125
section = { shape = "circle", diameter = 0.03125 }
[[segments]]
length = 0.5
section = { shape = "circle", diameter = 0.046875 }
[[segments]]
length = 0.3125
section = { shape = "circle", diameter = 0.03125 }
[[masses]]
position = 0.5625
disc = { outer_diameter = 0.1875, thickness = 0.015625 }
"""
#: path -> (base value p0, step h: a power of 2 near 2e-3 p0, as tests/test_sensitivity.py)
PARAMETERS = {
    "segments[1].section.diameter": (0.046875, 2.0**-13),
    "segments[0].length": (0.3125, 2.0**-11),         # a length: the difference route
    "supports.left.translational": (2.0e7, 2.0**15),
    "material.youngs_modulus": (2.1e11, 2.0**29),
    "masses[0].disc.thickness": (0.015625, 2.0**-15),
}


def study_dict(beam: str, parameters: dict, **extra) -> dict:
    import tomllib

    return {"beam": tomllib.loads(beam), "parameters": [
        {"path": path, "values": list(values)} for path, values in parameters.items()],
        **extra}


def central(f: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """The fourth-order central differences at h / 2 (fine) and h (coarse) of f on the
    points p0 + (n - 4) h / 2, n = 0 .. 8; the fine one and |coarse - fine|."""
    fine = (8 * (f[5] - f[3]) - (f[6] - f[2])) / (12 * (h / 2))
    coarse = (8 * (f[6] - f[2]) - (f[8] - f[0])) / (12 * h)
    return fine, np.abs(coarse - fine)


@pytest.mark.parametrize("method", ["exact", "rmb", "fem"])
def test_columns_match_differences_of_the_studys_own_frequencies(method):
    """Every parameter of the shaft at its base design: the sensitivity columns against
    differences of a grid study's f columns over that parameter alone."""
    options = {"fem": {"elements": 60}, "rmb": {"divisions": 40}}.get(method, {})
    common = {"method": method, "modes": 3, "options": options}
    base = {path: [p0] for path, (p0, _) in PARAMETERS.items()}
    found = sweep(Study.from_dict(study_dict(SHAFT, base, sensitivities=True, **common)))
    assert found.status == ("ok",) and found.messages == ("",)
    assert found.sensitivity is not None and found.sensitivity.shape == (1, 3, 5)
    for path, (p0, h) in PARAMETERS.items():
        points = [p0 + (n - 4) * h / 2 for n in range(9)]
        grid = sweep(Study.from_dict(study_dict(SHAFT, {path: points}, **common)))
        assert np.array_equal(np.diff(grid.column(path)), np.full(8, h / 2))  # exact
        fine, error = central(grid.frequency, h)
        row = np.array([found.column(f"df{k}_hz__{path}")[0] for k in (1, 2, 3)])
        scale = found.frequency[0] / p0
        assert np.all(np.abs(row - fine) <= 4 * error + floor(method, h / p0) * scale), (
            path, (row - fine) / scale, error / scale)


@pytest.mark.parametrize("method", ["exact", "rmb", "fem"])
def test_uniform_pinned_pinned_closed_forms(method):
    """(d/f) df/dd = 1, (E/f) df/dE = 1/2, (rho/f) df/drho = -1/2, (L/f) df/dL = -2."""
    paths = {"segments[0].section.diameter": 0.02, "material.youngs_modulus": 2.1e11,
             "material.density": 7850.0, "segments[0].length": 1.0}
    result = sweep(Study.from_dict(study_dict(
        ROD, {p: [v] for p, v in paths.items()}, method=method, modes=3, sensitivities=True)))
    assert result.sensitivity is not None
    relative = result.sensitivity[0] * np.array(list(paths.values())) / result.frequency[0][:, None]
    expected = np.array([1.0, 0.5, -0.5, -2.0])
    # shape route: to rounding (1.5 eps / STEP ~ 3e-13); the length: a difference of
    # frequencies, to its truncation ~(1e-3)^4 and rounding (tests/test_sensitivity.py)
    assert relative[:, :3] == pytest.approx(np.tile(expected[:3], (3, 1)), abs=1e-12)
    assert relative[:, 3] == pytest.approx(np.full(3, -2.0), abs=1e-10)
    if method == "exact":  # the first column itself: f1 / (2 E), f1 = (pi/L)^2 sqrt(EI/rhoA)/2pi
        area, second = math.pi * 0.02**2 / 4, math.pi * 0.02**4 / 64
        f1 = math.pi / 2 * math.sqrt(2.1e11 * second / (7850.0 * area))
        assert result.column("f1")[0] == pytest.approx(f1, rel=1e-12)
        assert result.column("df1_hz__material.youngs_modulus")[0] == pytest.approx(
            f1 / (2 * 2.1e11), rel=1e-12)


def test_derivatives_are_per_unit_of_the_beam_file():
    """The same rod in N-mm-t: df/dd per mm is 1/1000 of per m, df/dE per MPa 10^6 of per
    Pa (to the rounding of the unit conversions and of the derivatives, ~1e-12)."""
    mm = ROD.replace("[material]", '[units]\nsystem = "N-mm-t"\n[material]').replace(
        "2.1e11", "2.1e5").replace("7850.0", "7.85e-9").replace(
        "length = 1.0", "length = 1000.0").replace("diameter = 0.02", "diameter = 20.0")
    si = sweep(Study.from_dict(study_dict(ROD, {
        "segments[0].section.diameter": [0.02], "material.youngs_modulus": [2.1e11]},
        modes=2, sensitivities=True)))
    in_mm = sweep(Study.from_dict(study_dict(mm, {
        "segments[0].section.diameter": [20.0], "material.youngs_modulus": [2.1e5]},
        modes=2, sensitivities=True)))
    assert in_mm.frequency == pytest.approx(si.frequency, rel=1e-13)
    assert si.sensitivity is not None and in_mm.sensitivity is not None
    assert in_mm.sensitivity[0, :, 0] == pytest.approx(si.sensitivity[0, :, 0] / 1000, rel=1e-11)
    assert in_mm.sensitivity[0, :, 1] == pytest.approx(si.sensitivity[0, :, 1] * 1e6, rel=1e-11)


@pytest.mark.parametrize("value", ["yes", 1, 0, [True], {"on": True}])
def test_a_flag_that_is_not_a_bool_is_refused(tmp_path, value):
    with pytest.raises(BeamError, match=rf"^sensitivities: must be true or false, got {value!r}"
                       .replace("[", r"\[").replace("{", r"\{")):
        Study.from_dict(study_dict(ROD, {"segments[0].length": [1.0]}, sensitivities=value))
    base = Study.from_dict(study_dict(ROD, {"segments[0].length": [1.0]}))
    with pytest.raises(BeamError, match="sensitivities: must be true or false"):
        Study(base.beam_data, base.parameters, sensitivities=value)


def test_a_bad_flag_in_a_file_is_one_line_from_the_cli(tmp_path, capsys):
    path = write_study(tmp_path, 'sensitivities = "yes"\n[[parameters]]\n'
                                 'path = "segments[0].length"\nvalues = [1.0]\n')
    assert main(["sweep", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"stepbeam: error: {path}: sensitivities: must be true or false, got 'yes'"


def test_the_flag_is_in_the_hash_only_when_true():
    data = study_dict(ROD, {"segments[0].length": [1.0, 1.1]})
    plain, off, on = (Study.from_dict({**data, **extra}) for extra in
                      ({}, {"sensitivities": False}, {"sensitivities": True}))
    assert plain.study_hash == off.study_hash != on.study_hash
    assert Study.from_dict(on.to_dict()) == on and "sensitivities" not in off.to_dict()
    assert sweep(off).sensitivity is None and "df1_hz__segments[0].length" not in (
        sweep(off).columns)


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_written_read_back_and_resumed(tmp_path, monkeypatch, suffix):
    if suffix == ".parquet":
        pytest.importorskip("pyarrow")
    pd = pytest.importorskip("pandas")
    data = study_dict(ROD, {"segments[0].section.diameter": [0.018, 0.02, -0.01, 0.022, 0.024],
                            "material.youngs_modulus": [2.1e11]},
                      modes=2, sensitivities=True)
    study = Study.from_dict(data)
    memory = sweep(study, chunk_size=2)
    out = tmp_path / f"out{suffix}"
    calls = []
    inner = run_module.evaluate_chunk

    def interrupted(*args):
        calls.append(args)
        if len(calls) == 2:
            raise KeyboardInterrupt
        return inner(*args)

    monkeypatch.setattr(run_module, "evaluate_chunk", interrupted)
    with pytest.raises(KeyboardInterrupt):
        sweep(study.with_output(out), chunk_size=2)
    monkeypatch.setattr(run_module, "evaluate_chunk", inner)
    resumed = sweep(study.with_output(out))
    assert resumed.skipped_chunks == (0,) and resumed.computed_chunks == (1, 2)
    for result in (resumed, StudyResult.read(out)):
        assert result.columns == memory.columns
        assert np.array_equal(result.sensitivity, memory.sensitivity, equal_nan=True)
        assert np.array_equal(result.frequency, memory.frequency, equal_nan=True)
        assert result.messages == memory.messages
    assert memory.status == ("ok", "ok", "failed", "ok", "ok")
    assert np.all(np.isnan(memory.sensitivity[2])) and np.all(np.isfinite(
        memory.sensitivity[[0, 1, 3, 4]]))
    frame = memory.to_dataframe()
    assert list(frame.columns) == [
        "index", "segments[0].section.diameter", "material.youngs_modulus", "f1_hz", "f2_hz",
        "df1_hz__segments[0].section.diameter", "df1_hz__material.youngs_modulus",
        "df2_hz__segments[0].section.diameter", "df2_hz__material.youngs_modulus",
        "status", "message"]
    assert frame["df2_hz__material.youngs_modulus"].tolist() == pytest.approx(
        memory.sensitivity[:, 1, 1].tolist(), nan_ok=True)
    on_disk = (pd.read_parquet(out) if suffix == ".parquet" else pd.concat(
        pd.read_csv(part) for part in sorted(out.glob("part-*.csv")))).sort_values("index")
    assert list(on_disk.columns) == list(frame.columns)
    assert np.array_equal(on_disk["df1_hz__segments[0].section.diameter"].to_numpy(),
                          memory.sensitivity[:, 0, 0], equal_nan=True)
    # the same study without sensitivities is another study: refused, unless overwritten
    without = Study.from_dict({**data, "sensitivities": False}).with_output(out)
    with pytest.raises(BeamError, match="holds the results of another study"):
        sweep(without)
    again = sweep(without, overwrite=True)
    assert again.sensitivity is None and StudyResult.read(out).sensitivity is None
    assert np.array_equal(again.frequency, memory.frequency, equal_nan=True)


def test_a_sensitivity_that_fails_keeps_the_frequencies():
    """A repeated root (two equal clamped spans) has no derivative: NaN, said in the
    message; a mass at the beam's end cannot move past it: the error, said in the message.
    Both designs are "ok" with their frequencies."""
    spans = """
    [material]
    youngs_modulus = 2.1e11
    density = 7850.0
    [supports]
    left = "clamped"
    right = "clamped"
    [[segments]]
    length = 0.5
    section = { shape = "circle", diameter = 0.02 }
    [[segments]]
    length = 0.5
    section = { shape = "circle", diameter = 0.02 }
    [[springs]]
    position = 0.5
    translational = inf
    rotational = inf
    """
    import textwrap

    repeated = sweep(Study.from_dict(study_dict(textwrap.dedent(spans), {
        "material.youngs_modulus": [2.1e11]}, modes=2, sensitivities=True)))
    plain = sweep(Study.from_dict(study_dict(textwrap.dedent(spans), {
        "material.youngs_modulus": [2.1e11]}, modes=2)))
    assert repeated.status == ("ok",)
    assert np.array_equal(repeated.frequency, plain.frequency)
    assert repeated.sensitivity is not None and np.all(np.isnan(repeated.sensitivity))
    assert repeated.messages == (
        "sensitivities: modes 1, 2 are a repeated root (df/dp undefined: NaN)",)
    end = ROD + "[[masses]]\nposition = 1.0\nmass = 0.5\n"
    moved = sweep(Study.from_dict(study_dict(end, {
        "masses[0].position": [1.0, 0.5]}, modes=2, sensitivities=True)))
    assert moved.status == ("ok", "ok") and np.all(np.isfinite(moved.frequency))
    assert moved.messages[0].startswith(
        "sensitivities: parameter 'masses[0].position': the beam at p = ")
    assert "position must lie on the beam" in moved.messages[0] and moved.messages[1] == ""
    assert moved.sensitivity is not None
    assert np.all(np.isnan(moved.sensitivity[0])) and np.all(np.isfinite(moved.sensitivity[1]))


@pytest.mark.slow  # about 3 s: starting two worker processes
def test_dask_local_cluster_equals_serial_with_sensitivities():
    """(A real scheduler and workers: tests/test_study_dask.py.)"""
    pytest.importorskip("dask.distributed")
    study = Study.from_dict(study_dict(ROD, {
        "segments[0].section.diameter": [0.018, -0.02, 0.022],
        "segments[0].length": [0.9, 1.0]}, modes=2, sensitivities=True))
    serial = sweep(study, chunk_size=2)
    local = sweep(study, workers=2, chunk_size=2)
    assert np.array_equal(local.frequency, serial.frequency, equal_nan=True)
    assert local.sensitivity is not None and serial.sensitivity is not None
    assert np.array_equal(local.sensitivity, serial.sensitivity, equal_nan=True)
    assert local.messages == serial.messages


def test_plots_take_frequencies_only():
    pytest.importorskip("matplotlib")
    result = sweep(Study.from_dict(study_dict(ROD, {
        "segments[0].section.diameter": [0.018, 0.02]}, modes=2, sensitivities=True)))
    for y in ("df1_hz__segments[0].section.diameter", "segments[0].section.diameter"):
        with pytest.raises(BeamError, match=r"^y: must be a frequency \(f1 to f2\), got "):
            result.plot(y)
    result.plot("f2")


def test_rigid_body_modes_and_a_mismatch_of_the_solves(monkeypatch):
    """A free-free rod: two rigid-body modes (df/dp = 0) and its first elastic mode,
    (d/f) df/dd = 1 (omega^2 ~ E I / (rho A) ~ d^2 there too). If the sensitivities'
    solve found other frequencies than the study's, its derivatives would belong to other
    modes: they are not recorded (NaN) and the message says so."""
    free = ROD.replace('"pinned"', '"free"')
    data = study_dict(free, {"segments[0].section.diameter": [0.02]}, modes=3,
                      sensitivities=True)
    result = sweep(Study.from_dict(data))
    assert result.messages == ("",) and result.sensitivity is not None
    assert result.sensitivity[0, :2, 0].tolist() == [0.0, 0.0]
    assert result.sensitivity[0, 2, 0] * 0.02 / result.frequency[0, 2] == pytest.approx(
        1.0, abs=1e-12)
    from dataclasses import replace

    inner = run_module.frequency_sensitivities
    monkeypatch.setattr(run_module, "frequency_sensitivities", lambda *a, **k: replace(
        inner(*a, **k), frequency=inner(*a, **k).frequency * (1 + 1e-6)))
    shifted = sweep(Study.from_dict(data))
    assert shifted.status == ("ok",)
    assert np.array_equal(shifted.frequency, result.frequency)
    assert np.all(np.isnan(shifted.sensitivity))
    assert shifted.messages[0].startswith(
        "sensitivities: not recorded, their solve's frequencies differ from the study's")


#: A uniform steel cantilever, 1 m long, 20 mm across (SI)
CANTILEVER = ROD.replace('left = "pinned"', 'left = "clamped"').replace(
    'right = "pinned"', 'right = "free"')


def cantilever_df1_dd(length: float, modulus: float, density: float) -> float:
    """df1/dd of a uniform circular cantilever, Euler-Bernoulli: f1 = (b L)^2 / (2 pi L^2)
    sqrt(E I / (rho A)) with cos(b L) cosh(b L) = -1 (Blevins 1979, Table 8-1) and
    sqrt(I / A) = d / 4, so f1 = c d and df1/dd = c whatever d."""
    from scipy.optimize import brentq

    root = brentq(lambda x: 1 + math.cos(x) * math.cosh(x), 1.5, 2.5, xtol=1e-15)
    return root**2 / (2 * math.pi * length**2) * math.sqrt(modulus / density) / 4


def test_grid_summary_gives_the_range_and_the_exact_elasticities():
    """A grid over the cantilever's diameter, length, modulus and density: (p/f) df/dp is
    1, -2, 1/2, -1/2 at every design and mode (the scaling f ~ d sqrt(E/rho) / L^2), so
    the summary's elasticity min and max are those numbers; df1/dd does not depend on d
    and spans c(L, E, rho) over the other parameters' values."""
    grid = {"segments[0].section.diameter": [0.01, 0.02, 0.03], "segments[0].length": [0.8, 1.0],
            "material.youngs_modulus": [2.0e11, 2.1e11], "material.density": [7800.0, 7850.0]}
    result = sweep(Study.from_dict(study_dict(CANTILEVER, grid, modes=2, sensitivities=True)))
    summary = result.summary()
    assert set(summary) == {"designs", "ok", "failed", "frequencies", "sensitivities"}
    stats = summary["sensitivities"]
    assert list(stats) == result.sensitivity_columns
    expected = {"segments[0].section.diameter": 1.0, "segments[0].length": -2.0,
                "material.youngs_modulus": 0.5, "material.density": -0.5}
    for entry in stats.values():
        assert entry["designs"] == 24 and math.isnan(entry["variance_share"])  # no law
        # shape route: to the rounding ~3e-13; the length: a difference of frequencies,
        # to its truncation and rounding (as in test_uniform_pinned_pinned_closed_forms)
        tol = 1e-10 if entry["parameter"] == "segments[0].length" else 1e-12
        for key in ("elasticity_min", "elasticity_max", "elasticity_mean"):
            assert entry[key] == pytest.approx(expected[entry["parameter"]], abs=tol)
        assert entry["elasticity_std"] == pytest.approx(0.0, abs=tol)
    d = stats["df1_hz__segments[0].section.diameter"]
    assert d["min"] == pytest.approx(cantilever_df1_dd(1.0, 2.0e11, 7850.0), rel=1e-11)
    assert d["max"] == pytest.approx(cantilever_df1_dd(0.8, 2.1e11, 7800.0), rel=1e-11)
    # the derivatives' own range against the columns
    column = result.column("df2_hz__material.density")
    assert stats["df2_hz__material.density"]["min"] == column.min()
    assert stats["df2_hz__material.density"]["max"] == column.max()
    assert stats["df2_hz__material.density"]["mode"] == 2


def test_random_summary_gives_mean_spread_and_variance_shares():
    """Monte Carlo over the cantilever's diameter, modulus and density: the elasticities
    are exactly 1, 1/2, -1/2 at every design (mean; std at rounding level), and each
    first-order variance share is (mean df/dp * std p)^2 normalised, here computed from
    the closed-form derivatives f/d, f/(2E), -f/(2 rho) of the study's own rows."""
    laws = {"segments[0].section.diameter": {"kind": "normal", "mean": 0.02, "std": 2e-4},
            "material.youngs_modulus": {"kind": "normal", "mean": 2.1e11, "std": 4.2e9},
            "material.density": {"kind": "uniform", "low": 7800.0, "high": 7900.0}}
    data = {"beam": __import__("tomllib").loads(CANTILEVER), "modes": 2, "sensitivities": True,
            "parameters": [{"path": p, "distribution": law} for p, law in laws.items()],
            "sampling": {"kind": "random", "samples": 40, "seed": 3}}
    result = sweep(Study.from_dict(data))
    stats = result.summary()["sensitivities"]
    d, e, rho = result.values.T
    for k in range(2):
        f = result.frequency[:, k]
        closed = {"segments[0].section.diameter": (f / d, 1.0, d),
                  "material.youngs_modulus": (f / (2 * e), 0.5, e),
                  "material.density": (-f / (2 * rho), -0.5, rho)}
        part = {p: (np.mean(df) * np.std(v, ddof=1)) ** 2 for p, (df, _, v) in closed.items()}
        for path, (df, elasticity, _) in closed.items():
            entry = stats[f"df{k + 1}_hz__{path}"]
            assert entry["designs"] == 40
            assert entry["elasticity_mean"] == pytest.approx(elasticity, abs=1e-12)
            assert entry["elasticity_std"] == pytest.approx(0.0, abs=1e-12)
            assert entry["mean"] == pytest.approx(np.mean(df), rel=1e-12)
            # the spread is ~1 % of the mean: the columns' rounding ~3e-13 of the mean is
            # ~3e-11 of it
            assert entry["std"] == pytest.approx(np.std(df, ddof=1), rel=1e-9)
            assert entry["variance_share"] == pytest.approx(
                part[path] / sum(part.values()), rel=1e-11)
    # f1 = c d: linear in d alone, so with d the only random parameter the first-order
    # std mean(df1/dd) std(d) is the frequencies' own sample std
    data["parameters"] = data["parameters"][:1]
    alone = sweep(Study.from_dict(data))
    entry = alone.summary()["sensitivities"]["df1_hz__segments[0].section.diameter"]
    assert entry["variance_share"] == 1.0
    assert entry["mean"] * np.std(alone.values[:, 0], ddof=1) == pytest.approx(
        alone.summary()["frequencies"]["f1_hz"]["std"], rel=1e-12)


def test_summary_skips_failed_designs_and_missing_derivatives():
    """A failed design and a design without df/dp (a mass that cannot move past the end)
    are left out of the statistics, and the count says how many designs each has."""
    end = ROD + "[[masses]]\nposition = 1.0\nmass = 0.5\n"
    result = sweep(Study.from_dict(study_dict(end, {
        "masses[0].position": [1.0, 0.5, 0.25], "segments[0].section.diameter": [0.02, -0.02]},
        modes=1, sensitivities=True)))
    assert result.status.count("failed") == 3
    stats = result.summary()["sensitivities"]
    assert [stats[c]["designs"] for c in result.sensitivity_columns] == [2, 2]
    column = result.column("df1_hz__masses[0].position")
    assert stats["df1_hz__masses[0].position"]["mean"] == pytest.approx(
        np.nanmean(column[~result.failed]), rel=1e-15)
    without = sweep(Study.from_dict(study_dict(ROD, {"segments[0].length": [1.0]})))
    assert "sensitivities" not in without.summary() and without.sensitivity_summary() == {}
    with pytest.raises(BeamError, match="no sensitivities"):
        without.elasticity()


def test_the_cli_prints_the_sensitivities(tmp_path, capsys):
    """A grid prints each derivative's range, a random study its mean, spread and share;
    --json has the summary's numbers; the frequency table is as before."""
    import json

    grid = write_study(tmp_path, """
modes = 1
sensitivities = true
[[parameters]]
path = "segments[0].section.diameter"
values = [0.01, 0.02]
[[parameters]]
path = "segments[0].length"
values = [1.0]
""", beam=CANTILEVER)
    assert main(["sweep", str(grid)]) == 0
    out = capsys.readouterr().out
    assert "frequency  mean [Hz]  std [Hz]  min [Hz]" in out
    header = next(line for line in out.splitlines() if line.startswith("derivative"))
    assert header.split("  ")[:2] == ["derivative", "parameter"] and "elasticity max" in header
    rows = {tuple(line.split()[:2]): line.split()[2:] for line in out.splitlines()
            if line.startswith("df1/dp")}
    assert [float(v) for v in rows["df1/dp", "segments[0].length"][2:]] == [-2.0, -2.0]
    c = cantilever_df1_dd(1.0, 2.1e11, 7850.0)  # 5 digits printed
    assert [float(v) for v in rows["df1/dp", "segments[0].section.diameter"][:2]] == (
        pytest.approx([c, c], rel=1e-4))
    random = write_study(tmp_path, """
modes = 1
sensitivities = true
[[parameters]]
path = "segments[0].section.diameter"
distribution = { kind = "normal", mean = 0.02, std = 2e-4 }
[sampling]
kind = "random"
samples = 5
""", beam=CANTILEVER, name="mc.toml")
    assert main(["sweep", str(random)]) == 0
    out = capsys.readouterr().out
    assert "elasticity mean" in out and "variance share [%]" in out
    row = next(line for line in out.splitlines() if line.startswith("df1/dp")).split()
    assert row[:2] == ["df1/dp", "segments[0].section.diameter"]
    assert float(row[2]) == pytest.approx(c, rel=1e-4) and row[4] == "1" and row[6] == "100"
    assert main(["sweep", str(random), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    entry = data["sensitivities"]["df1_hz__segments[0].section.diameter"]
    assert entry["variance_share"] == 1.0 and entry["elasticity_mean"] == pytest.approx(1.0)
    assert set(data["frequencies"]["f1_hz"]) == {"mean", "std", "min", "q05", "q50", "q95",
                                                 "max"}
    assert data["units"]["elasticity"] == "1"


WEIGHED = """
[loads]
gravity = 9.81
gravity_direction = "{direction}"
[material]
youngs_modulus = 2.1e11
density = 7850.0
[supports]
left = "clamped"
right = "free"
[[segments]]
length = 8.0
section = {{ shape = "tube", outer_diameter = 0.80, inner_diameter = 0.76 }}
[[segments]]
length = 8.0
section = {{ shape = "tube", outer_diameter = 0.60, inner_diameter = 0.57 }}
[[masses]]
position = {position}
mass = 2000.0
"""


@pytest.mark.parametrize("method", ["exact", "rmb", "fem"])
@pytest.mark.parametrize(("direction", "position"), [("to_left", 16.0), ("to_left", 12.0),
                                                      ("to_right", 12.0)])
@pytest.mark.parametrize(("path", "p0"), [("masses[0].mass", 2000.0),
                                          ("material.density", 7850.0)])
def test_a_weight_that_loads_the_beam_enters_its_mass_derivatives(
        method, direction, position, path, p0):
    # Under gravity a point mass's m and a segment's rho A are also weight: they change
    # N(x). The exact route (the shapes' energies) left that out, so df/dm of a tower's
    # head mass was 10 % off at modes 2 and 3; the discrete routes difference the model
    # and had it. Reference: fourth-order differences of the study's own frequencies.
    h = p0 * 1e-4
    beam = WEIGHED.format(direction=direction, position=position)
    options = {"rmb": {"divisions": 4}, "fem": {"elements": 12}}.get(method, {})
    study = Study.from_dict(study_dict(beam, {path: p0 + h * np.arange(-4, 5) / 2},
                                       method=method, modes=3, options=options,
                                       sensitivities=True))
    result = sweep(study)
    assert not result.failed.any(), result.messages[0]
    fine, spread = central(result.frequency, h)
    np.testing.assert_allclose(result.sensitivity[4, :, 0], fine, rtol=1e-6)
    assert np.all(spread < 1e-7 * np.abs(fine))  # the differences have converged
