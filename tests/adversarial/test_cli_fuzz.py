"""Hypothesis-generated beam files and option sets through the command line.

Whatever the file and the options, ``stepbeam`` ends in exit status 0, 1 or 2, writes
nothing on stderr but one-line messages (never a traceback, never LAPACK noise), within
a time bound; on success the frequencies it prints are finite, >= 0 and ascending.
Sizes are capped in the generators (divisions <= 6, elements <= 12, modes <= 6) so that
every case is quick; huge requests are the repros of items 9-11.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import pytest
from adv_helpers import check_clean, check_output, run_main, run_process
from adv_strategies import beam_files, solve_options
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

#: wall-clock bound of one case [s]: a capped model solves in well under 1 s
BOUND = 10.0
QUICK = settings(
    max_examples=15,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
BIG = settings(QUICK, max_examples=400)


def _form(options: list[str]) -> str:
    return options[options.index("--format") + 1] if "--format" in options else "table"


def _run_case(capfd, data: bytes, command: list[str], options: list[str]) -> tuple[int, str]:
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "beam.toml"
        path.write_bytes(data)
        start = time.perf_counter()
        status, out, err = run_main([*command, str(path), *options], capfd)
        elapsed = time.perf_counter() - start
    check_clean(status, err)
    assert elapsed < BOUND, f"{elapsed:.1f} s"
    if status == 0 and command == ["solve"] and _form(options) in ("json", "csv", "table"):
        check_output(out, _form(options))
    return status, err


def _solve_case(capfd, data, options):
    _run_case(capfd, data, ["solve"], options)


@QUICK
@given(data=beam_files(), options=solve_options())
def test_solve_any_file_any_options_quick(capfd, data, options):
    _solve_case(capfd, data, options)


@QUICK
@given(data=beam_files(valid=True), options=solve_options(bad=False))
def test_solve_valid_file_valid_options_quick(capfd, data, options):
    _solve_case(capfd, data, options)


@pytest.mark.slow
@BIG
@given(data=beam_files(), options=solve_options())
def test_solve_any_file_any_options(capfd, data, options):
    _solve_case(capfd, data, options)


@pytest.mark.slow
@BIG
@given(data=beam_files(valid=True), options=solve_options(bad=False))
def test_solve_valid_file_valid_options(capfd, data, options):
    _solve_case(capfd, data, options)


other_commands = st.sampled_from(
    [
        ["modes", "--points", "5"],
        ["modes", "--method", "exact", "--points", "3", "--format", "json"],
        ["convergence", "--divisions", "1,2"],
        ["convergence", "--method", "fem", "--elements", "1,2", "--format", "csv"],
        ["compare", "--divisions", "2", "--elements", "4"],
    ]
)


@pytest.mark.slow
@settings(BIG, max_examples=200)
@given(data=beam_files(), command=other_commands, modes=st.integers(1, 4))
def test_other_commands_any_file(capfd, data, command, modes):
    _run_case(capfd, data, command[:1], [*command[1:], "--modes", str(modes)])


@pytest.mark.slow
@settings(QUICK, max_examples=25)
@given(data=beam_files(), options=solve_options())
def test_solve_in_a_subprocess(data, options):
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "beam.toml"
        path.write_bytes(data)
        status, out, err, elapsed = run_process(["solve", str(path), *options], timeout=BOUND + 20)
    assert status is not None, "no answer within the bound"
    check_clean(status, err)
    assert elapsed < BOUND + 5  # interpreter start-up on a loaded machine
    if status == 0:
        check_output(out, _form(options))


@settings(QUICK, max_examples=2)
@given(data=beam_files(), options=solve_options())
def test_solve_in_a_subprocess_quick(data, options):
    test_solve_in_a_subprocess.hypothesis.inner_test(data, options)
