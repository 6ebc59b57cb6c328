"""Benchmark of the RMB method on the paper's beam: time, peak memory and error.

Run from the repository root::

    python bench/bench_rmb.py            # the whole table (p up to 10^6; a few minutes)
    python bench/bench_rmb.py --quick    # p up to 10^4

Every case runs in a fresh subprocess, so its peak resident memory is its own. Times are
wall-clock medians over ``--repeat`` runs (three for p >= 10^5). Errors are
max_i |lambda_i / lambda_i,exact - 1| over the modes solved, against the exact method.
A second table measures the rounding error of each formulation against an
extended-precision (long double) evaluation of the same discrete model.
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time

import numpy as np


def _case(formulation: str, divisions: int, n_modes: int, repeat: int) -> dict[str, float]:
    from stepbeam import modal_analysis, paper_beam

    beam = paper_beam()
    times = []
    result = None
    for _ in range(repeat):
        result = None  # one result alive at a time: the peak memory is that of one run
        start = time.perf_counter()
        result = modal_analysis(beam, "rmb", n_modes, divisions=divisions, formulation=formulation)
        times.append(time.perf_counter() - start)
    exact = modal_analysis(beam, "exact", n_modes).lam
    return {
        "time": float(np.median(times)),
        "memory": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,  # MiB
        "error": float(np.max(np.abs(result.lam / exact - 1))),
        "matvecs": float(result.info.iterations or 0),
        "dofs": float(result.info.degrees_of_freedom),
    }


def _run(formulation: str, divisions: int, n_modes: int, repeat: int) -> dict[str, float]:
    code = (
        "import json, sys; sys.path.insert(0, 'bench'); from bench_rmb import _case; "
        f"print(json.dumps(_case({formulation!r}, {divisions}, {n_modes}, {repeat})))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _rounding_table() -> list[str]:
    from stepbeam import modal_analysis, paper_beam
    from stepbeam.methods.rmb import particle_chain as model
    from stepbeam.methods.rmb.paper import extended_precision_omega2

    beam = paper_beam()
    lines = [
        "",
        "Rounding error on lambda_1..3 against a long-double evaluation of the same model",
        f"{'p':>5} {'unknowns 6np':>13} {'paper':>10} {'fast':>10}",
    ]
    for p in (3, 10, 30, 60):
        ref = extended_precision_omega2(model(beam, p), 3).astype(float) ** 0.25
        row = [f"{p:>5}", f"{6 * 4 * p:>13}"]
        for formulation in ("paper", "fast"):
            omega = modal_analysis(beam, "rmb", 3, divisions=p, formulation=formulation).omega
            row.append(f"{np.max(np.abs(np.sqrt(omega) / ref - 1)):>10.1e}")
        lines.append(" ".join(row))
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="stop at p = 10^4")
    parser.add_argument("--repeat", type=int, default=5, help="runs per small case (median)")
    args = parser.parse_args()

    cases = [("paper", p, 3) for p in (1, 3, 10, 100)] + [("paper", 100, 10)]
    cases += [("fast", p, k) for p in (1, 3, 10, 100) for k in (3,)]
    big = (1000, 10**4) if args.quick else (1000, 10**4, 10**5, 10**6)
    cases += [("fast", p, k) for p in big for k in (3, 10)]

    header = (
        f"{'formulation':<11} {'p':>8} {'modes':>5} {'unknowns':>10} {'time [s]':>10} "
        f"{'peak [MiB]':>10} {'matvecs':>8} {'max error':>10}"
    )
    print("RMB on the paper's beam (4 segments); error against the exact solution")
    print(header)
    print("-" * len(header))
    for formulation, p, k in cases:
        repeat = args.repeat if p < 10**5 else 3
        r = _run(formulation, p, k, repeat)
        print(
            f"{formulation:<11} {p:>8} {k:>5} {int(r['dofs']):>10} {r['time']:>10.3g} "
            f"{r['memory']:>10.0f} {int(r['matvecs']):>8} {r['error']:>10.1e}",
            flush=True,
        )
    print("\n".join(_rounding_table()))


if __name__ == "__main__":
    main()
