"""The command line when its output cannot be written, and strict number arguments.

The promise (README, "Command line"): bad input, an output path that cannot be
written included, is one line and exit status 2, found before any work; a write
that fails while writing (a full disk) is one line and exit status 1; never a
traceback.
"""

from __future__ import annotations

import errno
import os
import subprocess
import sys
from pathlib import Path

import pytest

from stepbeam import BeamError
from stepbeam.cli import main

FULL = Path("/dev/full")
needs_dev_full = pytest.mark.skipif(not FULL.exists(), reason="needs /dev/full")


def console(*args: str, stdout=subprocess.PIPE, shell_suffix: str = "") -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    if shell_suffix:  # a redirection the shell does: >&- closes standard output
        command = " ".join([sys.executable, "-m", "stepbeam", *args]) + " " + shell_suffix
        return subprocess.run(command, shell=True, stdout=stdout, stderr=subprocess.PIPE,
                              text=True, check=False, env=env)
    return subprocess.run([sys.executable, "-m", "stepbeam", *args], stdout=stdout,
                          stderr=subprocess.PIPE, text=True, check=False, env=env)


def one_line(text: str) -> bool:
    return text.count("\n") == 1 and "Traceback" not in text


@needs_dev_full
@pytest.mark.parametrize("unbuffered", ["1", ""])
def test_standard_output_on_a_full_disk(unbuffered):
    env = {**os.environ, "PYTHONUNBUFFERED": unbuffered}
    if not unbuffered:
        env.pop("PYTHONUNBUFFERED")
    with FULL.open("w") as full:
        proc = subprocess.run([sys.executable, "-m", "stepbeam", "solve", "--method", "exact"],
                              stdout=full, stderr=subprocess.PIPE, text=True, check=False,
                              env=env)
    assert proc.returncode == 1
    assert proc.stderr == "stepbeam: error: cannot write the output (No space left on device)\n"


def test_standard_output_closed():
    proc = console("solve", stdout=None, shell_suffix=">&-")
    assert proc.returncode == 2
    assert proc.stderr.startswith("stepbeam: error: standard output is closed")
    assert one_line(proc.stderr)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["report", "-o", "/nonexistent/r.html"],
         "/nonexistent/r.html: cannot write the report: no directory '/nonexistent'"),
        (["plot", "modes", "-o", "/nonexistent/m.png"],
         "/nonexistent/m.png: cannot write the figure: no directory '/nonexistent'"),
    ],
)
def test_unwritable_output_path_is_refused_first(args, message):
    proc = console(*args)
    assert proc.returncode == 2
    assert proc.stderr == f"stepbeam: error: {message}\n"


@pytest.mark.parametrize("command", [["report"], ["plot", "modes"], ["plot", "convergence"]])
def test_output_path_is_checked_before_any_work(tmp_path, monkeypatch, capsys, command):
    import importlib

    import stepbeam.analysis
    import stepbeam.study.convergence

    # the command modules, imported before the patch: one first imported under it (the
    # command line loads them as it builds its parser) would keep `no_work` for good
    for name in ("convergence", "modes", "plot", "report", "solve"):
        importlib.import_module(f"stepbeam.cli.{name}")

    def no_work(*args, **kwargs):
        raise AssertionError("computed before checking the output path")

    monkeypatch.setattr(stepbeam.analysis, "modal_analysis", no_work)
    monkeypatch.setattr(stepbeam.study.convergence, "convergence_study", no_work)
    monkeypatch.setattr("stepbeam.cli.plot.modal_analysis", no_work)
    (tmp_path / "folder.html").mkdir()
    (tmp_path / "folder.png").mkdir()
    suffix = ".html" if command == ["report"] else ".png"
    for target, text in [
        (tmp_path / "missing" / f"out{suffix}", "no directory"),
        (tmp_path / f"folder{suffix}", "it is a directory"),
    ]:
        assert main([*command, "-o", str(target)]) == 2
        err = capsys.readouterr().err
        assert text in err and one_line(err)


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes anywhere")
def test_read_only_directory_is_refused(tmp_path, capsys):
    locked = tmp_path / "locked"
    locked.mkdir()
    locked.chmod(0o500)
    try:
        assert main(["plot", "beam", "-o", str(locked / "b.png")]) == 2
        assert "is not writable" in capsys.readouterr().err
    finally:
        locked.chmod(0o700)


@needs_dev_full
@pytest.mark.parametrize("args", [["plot", "beam", "-o", "{}.png"],
                                  ["report", "--no-figures", "--modes", "1",
                                   "--study-divisions", "1", "--study-elements", "1",
                                   "-o", "{}.html"]])
def test_write_failure_while_writing_is_exit_1(tmp_path, args):
    # a file name that passes every check but whose writes fail: a link to /dev/full
    link = tmp_path / "full"
    target = [a.replace("{}", str(link)) for a in args]
    Path(target[-1]).symlink_to(FULL)
    proc = console(*target)
    assert proc.returncode == 1
    assert "cannot write the" in proc.stderr and "No space left on device" in proc.stderr
    assert one_line(proc.stderr)


def test_report_write_failure_in_process(tmp_path, monkeypatch, capsys):
    def full_disk(*args, **kwargs):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(tmp_path / "r.html"))

    monkeypatch.setattr("stepbeam.post.report.write_report", full_disk)
    assert main(["report", "-o", str(tmp_path / "r.html")]) == 1
    err = capsys.readouterr().err
    assert err == f"stepbeam: error: {tmp_path / 'r.html'}: cannot write the report " \
                  "(No space left on device)\n"


def test_memory_refusal_from_a_method_is_one_line_exit_2(monkeypatch, capsys):
    # the methods refuse what will not fit with a BeamError naming the estimate
    def too_big(*args, **kwargs):
        raise BeamError("rmb: divisions=10000000 needs about 14 GB; 2 GB are available")

    monkeypatch.setattr("stepbeam.cli.solve.modal_analysis", too_big)
    assert main(["solve", "--method", "rmb", "--divisions", "10000000"]) == 2
    assert capsys.readouterr().err == (
        "stepbeam: error: rmb: divisions=10000000 needs about 14 GB; 2 GB are available\n")


# ---------------------------------------------------------------- number arguments
@pytest.mark.parametrize(
    ("args", "text"),
    [
        (["solve", "--modes", "\u0663"], "argument --modes: expected an integer >= 1, got '\u0663'"),
        (["solve", "--modes", "1_0"], "argument --modes: expected an integer >= 1"),
        (["solve", "--divisions", "\uff13"], "argument --divisions: expected an integer >= 1"),
        (["convergence", "--divisions", "1,\u0662"], "argument --divisions: expected "
         "comma-separated integers"),
        (["convergence", "--divisions", "1-100000"], "argument --divisions: expected at most 1000"),
        (["convergence", "--divisions", "1-99999999999999"], "expected at most 1000 values"),
        (["solve", "--method", "exact", "--tolerance", "\u0661e-5"], "argument --tolerance: "
         "expected a number > 0"),
        (["solve", "--method", "exact", "--tolerance", "infinity"], "expected a number > 0"),
        (["plot", "beam", "-o", "b.png", "--dpi", "nan"], "argument --dpi: expected a number > 0"),
        (["plot", "beam", "-o", "b.png", "--dpi", "1e9"], "argument --dpi: expected a number "
         "from 10 to 1200"),
        # below these, matplotlib or its fonts fail (an empty image, an invalid ppem)
        (["plot", "beam", "-o", "b.png", "--dpi", "1.5"], "argument --dpi: expected a number "
         "from 10 to 1200, got '1.5'"),
        (["plot", "beam", "-o", "b.png", "--size", "1e-3x1e-3"], "argument --size: expected "
         "sizes in [1, 100] inches"),
        (["modes", "--points", "1000000000"], "argument --points: expected an integer from 2 "
         "to 100001"),
        (["modes", "--points", "1"], "argument --points: expected an integer from 2"),
        (["convergence", "--digits", "30"], "argument --digits: expected an integer from 1 "
         "to 15, got '30'"),
        (["plot", "beam", "-o", "b.png", "--size", "\u0668x4"], "argument --size: expected WxH"),
    ],
)
def test_only_ascii_numbers(capsys, args, text):
    with pytest.raises(SystemExit) as info:
        main(args)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert text in err and one_line(err)


def test_ascii_numbers_still_parse(capsys):
    from stepbeam.cli._common import int_list, positive_float, positive_int

    assert positive_int(" 3 ") == 3 and positive_int("+3") == 3
    assert int_list("1-3,5") == [1, 2, 3, 5]
    assert positive_float("1e-5") == 1e-5 and positive_float(".5") == 0.5


def test_title_control_characters_never_reach_the_terminal(tmp_path):
    path = tmp_path / "b.toml"
    path.write_text('title = "red \\u001b[31m alert"\n[supports]\nleft = "clamped"\n'
                    'right = "free"\n[[segments]]\nlength = 1.0\nsection = { area = 1e-4, '
                    "second_moment = 1e-8 }\nyoungs_modulus = 2e11\ndensity = 7800.0\n")
    proc = console("solve", str(path))
    assert proc.returncode == 2
    assert "\x1b" not in proc.stderr and "title: must not contain control characters" in proc.stderr
    assert one_line(proc.stderr)
