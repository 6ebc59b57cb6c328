"""Placeholder for the `stepbeam report` command while it is being written."""

from __future__ import annotations

from typing import Any


def register(sub: Any) -> None:
    sub.add_parser("report", help="(not written yet)").set_defaults(run=None)
