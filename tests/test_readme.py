"""The README's beam file and commands stay true."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

from stepbeam import load_beam
from stepbeam.beamfile import beam_from_dict

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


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
