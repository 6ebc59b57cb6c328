"""The README stays true: its beam file, its Python blocks and its commands run as shown."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from stepbeam import load_beam
from stepbeam.beamfile import beam_from_dict

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()

PYTHON_BLOCKS = re.findall(r"```python\n(.*?)```", README, re.S)
#: blocks that show a command and what it prints: "$ stepbeam ..." then the output
COMMAND_BLOCKS = re.findall(r"```\n\$ (stepbeam [^\n]*)\n(.*?)```", README, re.S)
#: a command shown in the README that takes longer than the default run should (p = 10^5)
SLOW_COMMANDS = ("--divisions 100000",)


def test_readme_beam_file_is_the_example_file():
    import tomllib

    block = re.search(r"```toml\n(.*?)```", README, re.S).group(1)
    beam = beam_from_dict(tomllib.loads(block))
    assert beam == load_beam(ROOT / "examples" / "two_span.toml")
    assert beam.n_segments == 2 and len(beam.masses) == 1 and len(beam.springs) == 1


def test_ci_runs_the_readme_test_command():
    command = subprocess.run(
        ["awk", "/<!-- test-command -->/{getline; getline; print; exit}", "README.md"],
        cwd=ROOT, capture_output=True, text=True, check=True,
    ).stdout.strip()
    assert "pip install -e '.[test]'" in command and "pytest" in command
    assert "awk '/<!-- test-command -->/" in (ROOT / ".ci" / "run").read_text()


def test_readme_first_command_prints_table1():
    assert "pip install . && stepbeam convergence" in README


@pytest.mark.parametrize("index", range(len(PYTHON_BLOCKS)))
def test_readme_python_block_runs(index, monkeypatch):
    """Every Python block of the README runs as written, from the project's folder."""
    monkeypatch.chdir(ROOT)
    namespace: dict = {"__name__": "readme"}
    exec(compile(PYTHON_BLOCKS[index], f"README.md python block {index + 1}", "exec"), namespace)


def test_readme_python_comments_state_computed_values(monkeypatch):
    """The values written in the first block's comments are what it computes."""
    monkeypatch.chdir(ROOT)
    namespace: dict = {}
    exec(PYTHON_BLOCKS[0], namespace)
    shown = re.search(r"rmb\.lam\s+#\s*\[([^\]]*)\]", PYTHON_BLOCKS[0]).group(1)
    assert [round(float(v), 5) for v in namespace["rmb"].lam] == [float(v) for v in shown.split(",")]
    dofs = re.search(r"degrees_of_freedom\s+#\s*(\d+)", PYTHON_BLOCKS[0]).group(1)
    assert namespace["rmb"].info.degrees_of_freedom == int(dofs)


def _normalized(text: str) -> list[str]:
    """Output lines with the measured times masked and runs of spaces folded."""
    lines = []
    for line in text.strip("\n").splitlines():
        line = re.sub(r", [0-9.e+-]+ s$", ", <time> s", line)
        if re.match(r"^(exact|rmb|fem)\s{2,}\S", line):  # a compare row: time is last
            line = line.rsplit(None, 1)[0] + " <time>"
        if set(line.strip()) <= {"-", " "}:  # table rules follow the column widths
            line = "<rule>"
        lines.append(" ".join(line.split()))
    return lines


@pytest.mark.parametrize(
    "command, shown",
    [
        pytest.param(
            c, o, id=c,
            marks=[pytest.mark.slow] if any(s in c for s in SLOW_COMMANDS) else [],
        )
        for c, o in COMMAND_BLOCKS
    ],
)
def test_readme_command_prints_what_is_shown(command, shown):
    """Each command of the README prints what the README shows (times masked)."""
    args = shlex.split(command, comments=True)[1:]
    proc = subprocess.run(
        [sys.executable, "-m", "stepbeam", *args], cwd=ROOT, capture_output=True, text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert _normalized(proc.stdout) == _normalized(shown)
