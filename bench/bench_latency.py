"""Latency of one design: wall-clock time of one small ``modal_analysis`` call, per method.

Run from the repository root::

    python bench/bench_latency.py              # every case (about half a minute)
    python bench/bench_latency.py --only exact # the exact method's cases alone
    python bench/bench_latency.py --runs 200   # more runs per case

Every case calls ``modal_analysis(beam, method, n_modes, **options)`` (mode shapes
included, ``normalization="max"``) many times in one process, after one warm-up call,
each time on a new copy of the beam (what a beam caches about itself is not reused), and
prints the median and the minimum of the wall-clock times [ms] and the number of runs:

- exact: 3 and 10 modes of the paper's beam (4 segments), 3 modes of a 20-segment
  cantilever of alternating diameters (20 / 25 mm, steel, L = 1 m). Target: 3 modes of the
  paper's beam in at most 3 ms.
- rmb, ``formulation="fast"``: 3 modes of the paper's beam at p = 8 .. 256 divisions per
  segment (3 p particles per segment), across the dense / Lanczos switch of its
  eigensolver.
- fem: 3 modes of the paper's beam with the default options.

To compare two versions of the code, run the script once with each on ``PYTHONPATH``
(``PYTHONPATH=<checkout>/src python bench/bench_latency.py``), one after the other on
an otherwise idle machine.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable
from dataclasses import replace
from typing import Any

import numpy as np

from stepbeam import STEEL, Beam, Circle, Segment, modal_analysis, paper_beam

#: the exact method's target for 3 modes of the paper's beam [ms] (issue: latency)
TARGET_MS = 3.0


def alternating(n: int) -> Beam:
    """A 1 m steel cantilever of n segments, diameters 20 and 25 mm in turn."""
    return Beam(
        [Segment(1.0 / n, Circle(0.02 if i % 2 == 0 else 0.025), STEEL) for i in range(n)]
    )


def cases() -> list[tuple[str, str, Beam, int, dict[str, Any]]]:
    """(method, case, beam, n_modes, options) of every timed call."""
    paper = paper_beam()
    out: list[tuple[str, str, Beam, int, dict[str, Any]]] = [
        ("exact", "paper's beam, 3 modes", paper, 3, {}),
        ("exact", "paper's beam, 10 modes", paper, 10, {}),
        ("exact", "20 segments, 3 modes", alternating(20), 3, {}),
    ]
    for p in (8, 16, 32, 64, 128, 256):
        out.append(
            ("rmb", f"fast, p = {p}, 3 modes", paper, 3, {"formulation": "fast", "divisions": p})
        )
    out.append(("fem", "default, 3 modes", paper, 3, {}))
    return out


def timings(
    call: Callable[[Beam], object], beam: Beam, runs: int, budget: float
) -> list[float]:
    """Wall-clock times [s] of ``runs`` calls (fewer if they exceed ``budget`` seconds),
    each on a new copy of ``beam`` made before its clock starts (so nothing a beam
    caches about itself carries over from one call to the next)."""
    call(replace(beam))  # warm-up: imports, module caches
    times: list[float] = []
    spent = 0.0
    while len(times) < runs and (spent < budget or len(times) < 5):
        fresh = replace(beam)
        start = time.perf_counter()
        call(fresh)
        times.append(time.perf_counter() - start)
        spent += times[-1]
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=100, help="runs per case (at most)")
    parser.add_argument(
        "--budget", type=float, default=3.0, help="seconds per case before stopping early"
    )
    parser.add_argument("--only", choices=("exact", "rmb", "fem"), help="one method's cases")
    args = parser.parse_args()
    print(f"{'method':>6}  {'case':<26} {'median [ms]':>11} {'min [ms]':>9} {'runs':>5}")
    for method, name, beam, n_modes, options in cases():
        if args.only and method != args.only:
            continue
        times = timings(
            lambda b: modal_analysis(b, method, n_modes, **options),  # noqa: B023
            beam,
            args.runs,
            args.budget,
        )
        ms = 1e3 * np.array(times)
        print(
            f"{method:>6}  {name:<26} {np.median(ms):>11.2f} {ms.min():>9.2f} {len(ms):>5}"
        )
    print(f"(target: exact, paper's beam, 3 modes <= {TARGET_MS:g} ms)")


if __name__ == "__main__":
    main()
