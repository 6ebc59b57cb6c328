"""Placeholder for the `stepbeam convergence` command while it is being written."""

from __future__ import annotations

from typing import Any


def register(sub: Any) -> None:
    sub.add_parser("convergence", help="(not written yet)").set_defaults(run=None)
