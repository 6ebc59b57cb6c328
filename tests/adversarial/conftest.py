"""Adversarial suite: hypothesis profiles and shared helpers on the path.

Every test here is marked ``adversarial``; the big hypothesis runs are also ``slow``.
With the environment variable CI set, hypothesis runs a fixed sequence of examples.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

sys.path.insert(0, str(Path(__file__).parent))

settings.register_profile(
    "adversarial-ci",
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)
if os.environ.get("CI"):
    settings.load_profile("adversarial-ci")


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    here = Path(__file__).parent
    for item in items:
        if Path(str(item.fspath)).is_relative_to(here):
            item.add_marker(pytest.mark.adversarial)
