"""Repros of every item of issue 8, with the exact inputs of the issue.

Each test asserts what must hold now that the item is fixed. References: the exact method (dynamic stiffness + Wittrick-Williams count, to
1e-12), closed forms of the uniform beam (Blevins, Formulas for natural frequency and
mode shape, 1979, table 8-1), and the same discrete RMB model in its structured
formulation (``formulation="fast"``, rounding ~1e-15, README).
"""

from __future__ import annotations

import json
import math
import warnings
from pathlib import Path

import numpy as np
import pytest
from adv_helpers import check_clean, run_main, run_process, solve_frequencies, warnings_of

from stepbeam import (
    Beam,
    BeamError,
    Circle,
    GenericSection,
    Material,
    PointMass,
    Segment,
    Spring,
    Support,
    beam_to_toml,
    load_beam,
    modal_analysis,
    paper_beam,
)

PAPER_TOML = (Path(__file__).resolve().parents[2] / "src/stepbeam/data/salinic2013.toml").read_text()
STEEL_21 = Material(2.1e11, 7850.0)  # the issue's uniform beams: E = 210 GPa, rho = 7850
#: roots of the frequency equations of a uniform beam (Blevins 1979, table 8-1)
CANTILEVER = (1.875104068711961, 4.694091132974175, 7.854757438237613)
FREE_FREE = (4.730040744862704, 7.853204624095838)


def write(tmp_path: Path, text: str, name: str = "b.toml") -> str:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def uniform_toml(lengths, diameter, *, left="clamped", right="free", extra="") -> str:
    segs = "".join(
        f"[[segments]]\nlength = {length!r}\nsection = {{ shape = \"circle\", diameter = {diameter!r} }}\n"
        for length in lengths
    )
    return (
        "[material]\nyoungs_modulus = 2.1e11\ndensity = 7850.0\n"
        f"[supports]\nleft = {left}\nright = {right}\n" + segs + extra
    )


def cantilever_hz(length: float, diameter: float, k: int = 0) -> float:
    """f_k of a uniform circular cantilever [Hz] (closed form)."""
    c = math.sqrt(STEEL_21.youngs_modulus * diameter**2 / 16 / STEEL_21.density)
    return CANTILEVER[k] ** 2 / (2 * math.pi * length**2) * c


def solve_json(capfd, path: str, *options: str) -> tuple[list[float], list[str]]:
    if "--method" not in options:  # these cases are of the rmb method (once the default)
        options = ("--method", "rmb", *options)
    status, out, err = run_main(["solve", path, "--format", "json", *options], capfd)
    lines = check_clean(status, err)
    assert status == 0, err
    return solve_frequencies(out), warnings_of(lines)


def rel(a, b) -> np.ndarray:
    return np.abs(np.asarray(a, float) / np.asarray(b, float) - 1)


# -- item 1: RMB formulation "paper" on short segments ----------------------------------

ITEM1_TOML = PAPER_TOML + "\n[[masses]]\nposition = 0.501\nmass = 0.2\n"


def test_repro_item1_short_segment_default(tmp_path, capfd):
    path = write(tmp_path, ITEM1_TOML)
    exact, _ = solve_json(capfd, path, "--method", "exact")
    fast, _ = solve_json(capfd, path, "--formulation", "fast")
    default, warned = solve_json(capfd, path)
    assert rel(exact[0], 9.6416) < 1e-4  # the issue's exact value
    assert rel(fast, exact).max() < 1e-3  # RMB p = 3: discretization ~1e-4 here
    # same discrete model as `fast` (rounding ~1e-15): equal to 1e-9 or a warning
    assert warned or rel(default, fast).max() < 1e-9, (default, fast)


def test_repro_item1_short_segment_paper(tmp_path, capfd):
    path = write(tmp_path, ITEM1_TOML)
    fast, _ = solve_json(capfd, path, "--formulation", "fast")
    status, out, err = run_main(["solve", path, "--format", "json", "--method", "rmb", "--formulation", "paper"], capfd)
    lines = check_clean(status, err)
    # solved to its accuracy, warned, or refused as a numerical failure that names the way out
    assert status in (0, 1)
    if status == 1:
        assert "formulation='fast'" in err
    elif not warnings_of(lines):
        assert rel(solve_frequencies(out), fast).max() < 1e-6


@pytest.mark.parametrize("divisions", [3, 4, 5])
def test_repro_item1_uniform_cantilever_short_middle(tmp_path, capfd, divisions):
    path = write(tmp_path, uniform_toml([0.5, 0.001, 0.5], 0.03, left='"clamped"', right='"free"'))
    fast, _ = solve_json(capfd, path, "--divisions", str(divisions), "--formulation", "fast")
    default, warned = solve_json(capfd, path, "--divisions", str(divisions))
    closed = [cantilever_hz(1.001, 0.03, k) for k in range(3)]
    assert rel(closed[0], 21.66) < 5e-4  # the issue's exact value
    assert rel(fast[0], closed[0]) < 1e-3  # RMB, p >= 3 divisions of each 0.5 m segment
    assert len(set(np.round(default, 6))) == len(default)  # no duplicated mode
    assert warned or rel(default, fast).max() < 1e-9, (default, fast)


def test_repro_item1_micro_segment_simpson(tmp_path, capfd):
    path = write(tmp_path, uniform_toml([1.0, 1e-6, 1.0], 0.04, left='"clamped"', right='"free"'))
    options = ("--divisions", "1", "--disposition", "simpson")
    fast, _ = solve_json(capfd, path, *options, "--formulation", "fast")
    default, warned = solve_json(capfd, path, *options)
    assert rel(cantilever_hz(2.000001, 0.04), 7.23) < 1e-3  # the issue's exact value
    assert rel(fast[0], cantilever_hz(2.000001, 0.04)) < 2e-2  # p = 1: 2 divisions of the beam
    assert warned or rel(default, fast).max() < 1e-9, (default, fast)


# -- item 2: no Richardson extrapolation from rows that do not converge -----------------


def _richardson_ok(capfd, argv) -> None:
    status, out, err = run_main(argv, capfd)
    lines = check_clean(status, err)
    if status != 0:
        return  # refused, with a one-line reason
    data = json.loads(out)
    rich = data.get("richardson") or {}
    finest = data["rows"][-1]["error_percent"]
    flagged = bool(warnings_of(lines)) or bool(rich.get("flags") or rich.get("reason"))
    for k, err_k in enumerate(rich.get("error_percent") or []):
        if err_k is None or flagged:
            continue
        # an extrapolation is only printed unflagged when it improves on its finest row
        assert abs(float(err_k)) <= abs(float(finest[k])), (k, err_k, finest[k], data["observed_order"])


def test_repro_item2_richardson_diverging_rows(tmp_path, capfd):
    path = write(tmp_path, ITEM1_TOML)
    _richardson_ok(capfd, ["convergence", path, "--format", "json", "--formulation", "paper"])


def test_repro_item2_richardson_default(tmp_path, capfd):
    path = write(tmp_path, ITEM1_TOML)
    _richardson_ok(capfd, ["convergence", path, "--format", "json"])


def test_repro_item2_paper_beam_five_modes(capfd):
    _richardson_ok(capfd, ["convergence", "--format", "json", "--modes", "5"])


# -- item 3: a rigid support 3 mm from the clamp ----------------------------------------

ITEM3_BEAM = Beam(
    [Segment(1.0, Circle(0.03), STEEL_21)],
    springs=[Spring(position=0.003, translational=math.inf)],
)


def richardson_bound(coarse, fine, order: int) -> np.ndarray:
    """Asymptotic error of ``fine`` from a halving of the step: |fine - coarse| / (2^q - 1)."""
    return np.abs(np.asarray(fine) - np.asarray(coarse)) / (2.0**order - 1)


@pytest.mark.parametrize("divisions", [1, 2, 3])
def test_repro_item3_support_near_clamp_fast(divisions):
    exact = modal_analysis(ITEM3_BEAM, "exact", 3).omega
    coarse = modal_analysis(ITEM3_BEAM, "rmb", 3, divisions=divisions, formulation="fast")
    fine = modal_analysis(ITEM3_BEAM, "rmb", 3, divisions=2 * divisions, formulation="fast")
    # order 3 in p (paper's disposition): a safety factor 3 over the asymptotic estimate
    bound = 3 * richardson_bound(coarse.omega, fine.omega, 3) + 1e-8 * exact
    assert fine.info.warnings or np.all(np.abs(fine.omega - exact) <= bound)


# -- item 4: paper formulation on a stiff spring or a huge mass -------------------------


@pytest.mark.parametrize(
    "extra",
    ["[[springs]]\nposition = 1.0\ntranslational = 1e18\n", "[[masses]]\nposition = 2.0\nmass = 1e30\n"],
    ids=["spring_1e18_midspan", "tip_mass_1e30"],
)
def test_repro_item4_paper_where_fast_works(tmp_path, capfd, extra):
    path = write(tmp_path, PAPER_TOML + "\n" + extra)
    fast, _ = solve_json(capfd, path, "--formulation", "fast")
    status, out, err = run_main(["solve", path, "--format", "json", "--method", "rmb", "--formulation", "paper"], capfd)
    lines = check_clean(status, err)
    # a valid beam: solved to its accuracy, warned, or the formulation refused (a numerical
    # failure, exit 1) naming the way out
    assert status in (0, 1), "valid beam: solved, or the formulation refused with a reason"
    if status == 1:
        assert "formulation='fast'" in err
    elif not warnings_of(lines):
        assert rel(solve_frequencies(out), fast).max() < 1e-6


# -- item 5: very soft springs -----------------------------------------------------------

SOFT_END = Support(translational=1e-20, rotational=0.0)
FREE_BEAM = Beam([Segment(1.0, Circle(0.03), STEEL_21)]).with_supports("free", "free")
SOFT_BEAM = FREE_BEAM.with_supports(SOFT_END, SOFT_END)


def _free_free_rad_s(k: int) -> float:
    c = math.sqrt(STEEL_21.youngs_modulus * 0.03**2 / 16 / STEEL_21.density)
    return FREE_FREE[k] ** 2 * c


def test_repro_item5_soft_springs_fem():
    result = modal_analysis(SOFT_BEAM, "fem", 4, elements=40)
    reference = modal_analysis(FREE_BEAM, "fem", 4, elements=40)  # springs: ~1e-20 in omega^2
    assert np.allclose(result.omega[:2], 0, atol=1e-6 * _free_free_rad_s(0))
    assert rel(result.omega[2:], reference.omega[2:]).max() < 1e-9
    assert rel(reference.omega[2:], [_free_free_rad_s(0), _free_free_rad_s(1)]).max() < 1e-4


@pytest.mark.parametrize("divisions", [3, 100])
def test_repro_item5_soft_springs_rmb(divisions):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        result = modal_analysis(SOFT_BEAM, "rmb", 4, divisions=divisions)
        reference = modal_analysis(FREE_BEAM, "rmb", 4, divisions=divisions)
    assert not reference.info.warnings
    assert rel(result.omega[2:], reference.omega[2:]).max() < 1e-9
    # the answer is right: a warning would claim it is worse than it is
    assert not result.info.warnings, result.info.warnings


def test_repro_item5_soft_springs_exact():
    result = modal_analysis(SOFT_BEAM, "exact", 4)
    expected = [_free_free_rad_s(0), _free_free_rad_s(1)]
    assert rel(result.omega[2:], expected).max() < 1e-10


# -- item 6: a section shape that is not a string -----------------------------------------


@pytest.mark.parametrize("shape", ['["circle"]', "{a = 1}"], ids=["list", "table"])
def test_repro_item6_shape_not_a_string(tmp_path, capfd, shape):
    text = PAPER_TOML.replace('{ shape = "circle", diameter = 0.03 }', f"{{ shape = {shape}, diameter = 0.03 }}")
    status, _, err = run_main(["solve", write(tmp_path, text)], capfd)
    check_clean(status, err)
    assert status == 2 and "shape" in err


# -- item 7: finite but absurd magnitudes ----------------------------------------------------

ITEM7 = {
    "length_1e300": ("length = 0.5 ", "length = 1e300 "),
    "length_1e-300": ("length = 0.5 ", "length = 1e-300 "),
    "diameter_1e200": ("diameter = 0.03 ", "diameter = 1e200 "),
    "diameter_1e-200": ("diameter = 0.03 ", "diameter = 1e-200 "),
    "density_1e-300": ("density = 7850.0 ", "density = 1e-300 "),
}
#: traceback, LAPACK noise, or exit 1 ("numerical failure") on a value that is valid
#: by type but should be refused by range or computed in scaled form


def _item7_params():
    params = []
    for case in ITEM7:
        for method in ("rmb", "exact", "fem"):
            params.append(pytest.param(case, method, id=f"{case}-{method}"))
    return params


@pytest.mark.parametrize(("case", "method"), _item7_params())
def test_repro_item7_absurd_magnitudes(tmp_path, capfd, case, method):
    old, new = ITEM7[case]
    assert old in PAPER_TOML
    text = PAPER_TOML.replace(old, new, 1)
    status, out, err = run_main(["solve", write(tmp_path, text), "--method", method, "--format", "json"], capfd)
    check_clean(status, err)
    assert status in (0, 2)
    if status == 2:
        assert case.split("_")[0] in err  # the field is named
    else:
        freq = solve_frequencies(out)
        assert all(math.isfinite(f) and f > 0 for f in freq)


# -- item 8: output failures ---------------------------------------------------------------


def test_repro_item8_stdout_full():
    status, _, err, _ = run_process(["solve"], shell_redirect="> /dev/full", timeout=60)
    check_clean(status, err)
    assert status in (1, 2)


def test_repro_item8_stdout_closed():
    status, _, err, _ = run_process(["solve"], shell_redirect=">&-", timeout=60)
    check_clean(status, err)
    assert status in (1, 2)


def test_repro_item8_report_unwritable_path(capfd):
    import time

    start = time.perf_counter()
    status, _, err = run_main(["report", "-o", "/nonexistent/r.html", "--no-figures"], capfd)
    check_clean(status, err)
    assert status == 2 and "/nonexistent/r.html" in err
    assert time.perf_counter() - start < 10


# -- items 9, 10, 11: unbounded requests are refused fast (subprocess, memory-limited) -------

BOUND = 10.0  # s: a refusal is a size check, it does not compute


def _refused_fast(args, *, what: str = "") -> None:
    status, _, err, elapsed = run_process(args, timeout=BOUND + 20)
    assert status is not None, f"still running after {BOUND + 20} s"
    check_clean(status, err)
    assert status == 2, err
    assert elapsed < BOUND, f"refused after {elapsed:.1f} s"
    if what:
        assert what in err.lower(), err


@pytest.mark.slow
@pytest.mark.parametrize(
    "args",
    [
        ["solve", "--method", "rmb", "--divisions", "10000000"],
        ["solve", "--method", "fem", "--elements", "100000000"],
        ["solve", "--method", "rmb", "--formulation", "paper", "--divisions", "1000"],
        ["solve", "--method", "rmb", "--formulation", "paper", "--divisions", "5000"],
    ],
    ids=["rmb_divisions_1e7", "fem_elements_1e8", "paper_divisions_1000", "paper_divisions_5000"],
)
def test_repro_item9_memory_refused(args):
    _refused_fast(args, what="memory")


@pytest.mark.slow
def test_repro_item9_memory_api_beamerror():
    code = (
        "import stepbeam\n"
        "try:\n"
        "    stepbeam.modal_analysis(stepbeam.paper_beam(), 'rmb', 3, divisions=10**7)\n"
        "except stepbeam.BeamError as e:\n"
        "    print('BeamError', e)\n"
    )
    status, out, err, elapsed = run_process(["-c", code], timeout=BOUND + 20, module=False)
    assert status == 0 and out.startswith("BeamError") and "memory" in out.lower(), err[-2000:]
    assert elapsed < BOUND


@pytest.mark.slow
def test_repro_item10_exact_million_modes():
    _refused_fast(["solve", "--method", "exact", "--modes", "1000000"])


@pytest.mark.slow
def test_repro_item10_convergence_huge_list():
    _refused_fast(["convergence", "--divisions", "1-100000"])


def _many_segments_toml(n: int) -> str:
    seg = "[[segments]]\nlength = {l}\nsection = {{ shape = \"circle\", diameter = {d} }}\n"
    body = "".join(seg.format(l=1.0 / n, d=0.03 if k % 2 else 0.025) for k in range(n))
    return ('[material]\nyoungs_modulus = 2.1e11\ndensity = 7850.0\n'
            '[supports]\nleft = "clamped"\nright = "free"\n' + body)


@pytest.mark.slow
def test_repro_item11_exact_ten_thousand_segments(tmp_path):
    path = write(tmp_path, _many_segments_toml(10_000))
    status, out, err, elapsed = run_process(
        ["solve", path, "--method", "exact", "--format", "json"], timeout=BOUND + 20
    )
    assert status is not None, "exact on 1e4 segments still running"
    check_clean(status, err)
    assert status == 0
    assert elapsed < BOUND, f"{elapsed:.1f} s"


@pytest.mark.slow
def test_repro_item11_exact_hundred_thousand_segments(tmp_path):
    path = write(tmp_path, _many_segments_toml(100_000))
    status, _, err, elapsed = run_process(
        ["solve", path, "--method", "exact", "--format", "json"], timeout=60
    )
    assert status is not None, "exact on 1e5 segments still running after 60 s"
    check_clean(status, err)
    assert status == 0


# -- item 12: a long title -------------------------------------------------------------------


@pytest.mark.slow
@pytest.mark.parametrize("command", [["plot", "modes"], ["report"]], ids=["plot_modes", "report"])
def test_repro_item12_long_title(tmp_path, command):
    path = write(tmp_path, f'title = "{"long title " * 10000}"\n' + PAPER_TOML.split("\n", 5)[-1])
    out = str(tmp_path / ("f.png" if command[0] == "plot" else "r.html"))
    status, _, err, elapsed = run_process([*command, path, "-o", out], timeout=60)
    assert status is not None, "still running after 60 s"
    check_clean(status, err)
    assert status == 0 and Path(out).stat().st_size > 0
    assert elapsed < 20


# -- item 13: warnings that do not mean a worse result ------------------------------------------




@pytest.mark.parametrize(
    "tolerance",
    ["1e-3", "1e-4", "1e-5"],
)
def test_repro_item13_exact_loose_tolerance(capfd, tolerance):
    status, out, err = run_main(["solve", "--method", "exact", "--modes", "5", "--format", "json"], capfd)
    check_clean(status, err)
    reference = solve_frequencies(out)
    status, out, err = run_main(
        ["solve", "--method", "exact", "--modes", "5", "--tolerance", tolerance, "--format", "json"], capfd
    )
    lines = check_clean(status, err)
    assert rel(solve_frequencies(out), reference).max() <= float(tolerance)
    assert not warnings_of(lines), lines


def _support_near_clamp(distance: float) -> Beam:
    return Beam(
        [Segment(1.0, Circle(0.03), STEEL_21)],
        springs=[Spring(position=distance, translational=math.inf)],
    )


@pytest.mark.parametrize("elements", [10, 100])
@pytest.mark.parametrize("distance", [1e-3, 3e-4])
def test_repro_item13_fem_support_near_clamp(distance, elements):
    beam = _support_near_clamp(distance)
    exact = modal_analysis(beam, "exact", 3)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fem = modal_analysis(beam, "fem", 3, elements=elements)
    assert np.all(fem.omega >= exact.omega * (1 - 1e-10))  # Rayleigh-Ritz: from above
    assert not [w for w in fem.info.warnings if "rigid-body motion" in w], fem.info.warnings


# -- item 14: API ------------------------------------------------------------------------------


def test_repro_item14_numpy_int_n_modes():
    assert len(modal_analysis(paper_beam(), "exact", np.int64(5)).omega) == 5


def test_repro_item14_numpy_int_divisions():
    result = modal_analysis(paper_beam(), "rmb", 3, divisions=np.int32(3))
    assert result.lam.round(5).tolist() == [2.51005, 4.44468, 5.81793]  # the paper's Table 1


@pytest.mark.parametrize("length", [np.float32(0.5), np.int64(1)], ids=["float32", "int64"])
def test_repro_item14_numpy_segment_length(length):
    assert Segment(length, Circle(0.03), STEEL_21).length == float(length)


def test_repro_item14_title_not_a_string(tmp_path):
    try:
        beam = Beam([Segment(1.0, Circle(0.03), STEEL_21)], title=5)  # type: ignore[arg-type]
    except BeamError:
        return
    path = write(tmp_path, beam_to_toml(beam))
    assert load_beam(path).title == beam.title


def test_repro_item14_mass_just_past_the_end():
    try:
        beam = Beam([Segment(1.0, Circle(0.03), STEEL_21)], masses=[PointMass(position=1.0 + 1e-13, mass=1.0)])
    except BeamError:
        return
    assert beam.reversed().reversed().masses[0].mass == 1.0




@pytest.mark.parametrize("x", [100.0, -1.0])
@pytest.mark.parametrize(
    "method", ["exact", "fem", "rmb"]
)
def test_repro_item14_deflection_outside_beam(method, x):
    shape = modal_analysis(paper_beam(), method, 1).shapes[0]
    with pytest.raises(ValueError):
        shape.deflection(x)


class _NanSection:
    area = float("nan")
    second_moment = 1e-8
    depth = 0.03

    def to_dict(self):
        return {"area": self.area, "second_moment": self.second_moment}


def test_repro_item14_duck_section_nan_area():
    with pytest.raises(BeamError, match="area"):
        Beam([Segment(1.0, _NanSection(), STEEL_21)])  # type: ignore[arg-type]


def test_repro_item14_masses_not_a_list():
    with pytest.raises(BeamError, match="masses"):
        Beam([Segment(1.0, Circle(0.03), STEEL_21)], masses=PointMass(position=0.5, mass=1.0))  # type: ignore[arg-type]


def test_repro_item14_fast_lanczos_reproducible():
    runs = [modal_analysis(paper_beam(), "rmb", 10, divisions=200, formulation="fast") for _ in range(3)]
    for run in runs[1:]:
        assert np.array_equal(run.omega, runs[0].omega)


def test_repro_item14_no_linalg_warning_reaches_users():
    from scipy.linalg import LinAlgWarning

    beams = [ITEM3_BEAM, SOFT_BEAM, Beam([Segment(1.0, GenericSection(1e-6, 1e-14), STEEL_21)])]
    with warnings.catch_warnings():
        warnings.simplefilter("error", LinAlgWarning)
        for beam in beams:
            for method in ("exact", "fem", "rmb"):
                try:
                    modal_analysis(beam, method, 3)
                except (BeamError, Exception) as err:
                    assert not isinstance(err, LinAlgWarning), (beam, method)


# -- item 15: input ----------------------------------------------------------------------------------


def test_repro_item15_empty_support_table(tmp_path, capfd):
    empty_support = PAPER_TOML.replace('left = "clamped"', "left = {}")
    empty_spring = PAPER_TOML + "\n[[springs]]\n"
    s1, _, e1 = run_main(["solve", write(tmp_path, empty_support, "a.toml")], capfd)
    s2, _, e2 = run_main(["solve", write(tmp_path, empty_spring, "b.toml")], capfd)
    check_clean(s1, e1)
    check_clean(s2, e2)
    assert s1 == s2 == 2, (e1, e2)  # an empty table is an incomplete one, wherever it is
    assert "left" in e1


def test_repro_item15_bom_accepted(tmp_path, capfd):
    plain, _ = solve_json(capfd, write(tmp_path, PAPER_TOML, "a.toml"))
    path = tmp_path / "bom.toml"
    path.write_bytes(b"\xef\xbb\xbf" + PAPER_TOML.encode())
    assert solve_json(capfd, str(path))[0] == plain


def test_repro_item15_control_characters_in_title(tmp_path, capfd):
    text = 'title = "red\\u001b[31m bell\\u0007 back\\u0008"\n' + PAPER_TOML.split("\n", 5)[-1]
    status, out, err = run_main(["solve", write(tmp_path, text)], capfd)
    check_clean(status, err)
    assert status in (0, 2)
    if status == 2:
        assert "title" in err and "\x1b" not in err
        return
    assert not any(ord(c) < 32 and c not in "\n\t" or 0x7F <= ord(c) < 0xA0 for c in out), out[:200]


def test_repro_item15_non_ascii_digits(capfd):
    status, _, err = run_main(["solve", "--modes", "\u0663"], capfd)
    check_clean(status, err)
    assert status == 2 and "modes" in err


# -- found by the adversarial suite, beyond the issue's list ------------------------------------


@pytest.mark.parametrize("distance", [1e-4, 1e-5])
def test_found_fem_support_very_near_clamp(distance):
    beam = _support_near_clamp(distance)
    exact = modal_analysis(beam, "exact", 3)
    fem = modal_analysis(beam, "fem", 3, elements=100)
    # consistent-mass Hermite elements: from above, error ~ (beta h)^4 (~3e-8 here at 1 mm)
    assert np.all(fem.omega >= exact.omega * (1 - 1e-10))
    assert rel(fem.omega, exact.omega).max() < 1e-6
