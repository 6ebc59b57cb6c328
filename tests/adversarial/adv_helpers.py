"""Running the command line in-process or in a subprocess, and checking what it says."""

from __future__ import annotations

import json
import math
import os
import re
import resource
import subprocess
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from stepbeam.cli import main

SRC = str(Path(__file__).resolve().parents[2] / "src")

#: every line the command writes on stderr is one of these messages
MESSAGE = re.compile(r"^stepbeam(?: [a-z]+)*: (error|numerical failure|warning|interrupted)(: .+)?$")


def run_main(argv: Sequence[str], capfd) -> tuple[int, str, str]:
    """``stepbeam argv`` in-process: (exit status, stdout, stderr), fd-level capture."""
    capfd.readouterr()
    try:
        status = main(list(argv))
    except SystemExit as exit_:
        code = exit_.code
        status = code if isinstance(code, int) else (0 if code is None else 2)
    out, err = capfd.readouterr()
    return status, out, err


def run_process(
    args: Sequence[str],
    *,
    timeout: float = 30.0,
    memory: int | None = 2 << 30,
    stdin: str | None = None,
    shell_redirect: str = "",
    module: bool = True,
) -> tuple[int | None, str, str, float]:
    """``python -m stepbeam args`` in a subprocess with an address-space limit [bytes].

    Returns (exit status or None on timeout, stdout, stderr, wall time [s]).
    """

    def limit() -> None:  # pragma: no cover - runs in the child
        if memory is not None:
            resource.setrlimit(resource.RLIMIT_AS, (memory, memory))

    env = dict(os.environ, PYTHONPATH=SRC, PYTHONWARNINGS="ignore", MPLBACKEND="Agg")
    command = [sys.executable, *(("-m", "stepbeam") if module else ()), *args]
    if shell_redirect:
        command = ["sh", "-c", " ".join(map(_quote, command)) + " " + shell_redirect]
    start = time.perf_counter()
    proc = subprocess.Popen(
        command,
        stdin=subprocess.PIPE if stdin is not None else subprocess.DEVNULL,
        stdout=subprocess.PIPE if not shell_redirect else None,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
        preexec_fn=limit,
        start_new_session=True,
    )
    try:
        out, err = proc.communicate(stdin, timeout=timeout)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, 9)
        out, err = proc.communicate()
        return None, out or "", err or "", time.perf_counter() - start
    return proc.returncode, out or "", err or "", time.perf_counter() - start


def _quote(text: str) -> str:
    return "'" + text.replace("'", "'\\''") + "'"


def check_clean(status: int | None, err: str) -> list[str]:
    """Assert the promise of the command line; returns the stderr messages.

    Exit 0, 1 or 2; nothing on stderr but one-line messages (no traceback, no LAPACK
    noise); exit 2 says ``error``, exit 1 ``numerical failure`` or ``error``, exit 0 no error.
    """
    assert status in (0, 1, 2), f"exit status {status}, stderr:\n{err[-3000:]}"
    lines = [line for line in err.splitlines() if line.strip()]
    assert "Traceback" not in err, err[-3000:]
    bad = [line for line in lines if not MESSAGE.match(line)]
    assert not bad, f"stderr lines that are not one-line messages: {bad[:5]}"
    kinds = [MESSAGE.match(line).group(1) for line in lines]  # type: ignore[union-attr]
    if status == 2:
        assert "error" in kinds, err
    elif status == 1:
        assert "numerical failure" in kinds or "error" in kinds, err
    else:
        assert "error" not in kinds and "numerical failure" not in kinds, err
    return lines


def warnings_of(lines: Sequence[str]) -> list[str]:
    return [line for line in lines if MESSAGE.match(line).group(1) == "warning"]  # type: ignore[union-attr]


def check_output(out: str, form: str) -> None:
    """A successful ``solve`` printed frequencies that are finite, >= 0 and ascending."""
    if form == "json":
        data = json.loads(out)
        omega = [float(m["omega"]) for m in data["modes"]]
    elif form == "csv":
        rows = [line.split(",") for line in out.strip().splitlines()]
        assert rows[0][:2] == ["number", "omega_rad_s"], rows[0]
        omega = [float(r[1]) for r in rows[1:]]
    else:
        body = out.split("\n----", 1)[1].splitlines()[1:]
        omega = [float(line.split()[2]) for line in body if line.strip()]
    assert omega, out
    assert all(math.isfinite(w) and w >= 0 for w in omega), omega
    assert all(b >= a * (1 - 1e-12) for a, b in zip(omega, omega[1:], strict=False)), omega


def solve_frequencies(out: str) -> list[float]:
    """f [Hz] of a ``solve --format json`` output."""
    return [float(m["frequency"]) for m in json.loads(out)["modes"]]
