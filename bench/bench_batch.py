"""Batch throughput: `evaluate_designs` against the per-design loop, every method.

Run from the repository root::

    python bench/bench_batch.py                 # exact, 10^4 designs, loop on 1000 of them
    python bench/bench_batch.py --loop 10000    # the loop on every design (minutes)
    python bench/bench_batch.py --theories      # also Rayleigh and Timoshenko designs
    python bench/bench_batch.py --method fem rmb --designs 2000 --loop 200

The designs are random variants of the paper's beam (`paper_beam`): every segment's
length and diameter times an independent uniform factor in [0.9, 1.1] (seeded), 3
modes each, every method at its default options. In one run the script times, per
method and theory,

- the per-design loop: ``modal_analysis(design, method, 3)`` for ``--loop`` designs
  (what `evaluate_designs` did before designs were solved together), the median time
  per design;
- ``evaluate_designs(designs, method, 3)`` on all of them, ``--repeat`` times, the
  median time per design,

and prints both throughputs, their ratio (target for the exact method: at least 20),
the share of designs the vectorised path solved (the others fall back to the loop
inside `evaluate_designs`) and the largest relative difference of the frequencies
between the two over the looped designs (target: at most 1e-12).

FEM's default mesh (10 elements per segment) gives the stacked problems 80 unknowns,
RMB's (3 divisions) 36 mass degrees of freedom (72 for Rayleigh and Timoshenko).
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

import numpy as np

from stepbeam import Beam, modal_analysis, paper_beam
from stepbeam.batch import _TOGETHER, evaluate_designs

#: targets of the batch path (issue: design studies at scale)
TARGET_RATIO = 20.0
TARGET_DIFFERENCE = 1e-12


def variants(n: int, seed: int, theory: str = "euler-bernoulli") -> list[Beam]:
    """``n`` variants of the paper's beam, lengths and diameters within +-10 %."""
    rng = np.random.default_rng(seed)
    base = paper_beam()
    if theory != "euler-bernoulli":
        for s in range(base.n_segments):
            base = base.with_material(s, poisson_ratio=0.3)
        base = base.with_theory(theory)  # type: ignore[arg-type]
    out = []
    for _ in range(n):
        segments = tuple(
            replace(
                s,
                length=s.length * rng.uniform(0.9, 1.1),
                section=replace(s.section, diameter=s.section.diameter * rng.uniform(0.9, 1.1)),
            )
            for s in base.segments
        )
        out.append(replace(base, segments=segments))
    return out


def together(designs: list[Beam], method: str, n_modes: int) -> int:
    """How many of ``designs`` the method's vectorised path solves (default options)."""
    path = _TOGETHER[method]
    settings = path.settings({})
    if settings is None:
        return 0
    groups: dict[object, list[object]] = {}
    for beam in designs:
        row = path.design_row(beam, settings, n_modes)
        if row is not None:
            groups.setdefault(row[0], []).append(row)
    return sum(int(path.solve_rows(g, n_modes, settings)[1].sum()) for g in groups.values())


def compare(
    designs: list[Beam], method: str, n_modes: int, loop: int, repeat: int
) -> dict[str, float]:
    """Time both ways on ``designs`` (the loop on the first ``loop``); their facts."""
    looped = designs[:loop]
    modal_analysis(looped[0], method, n_modes)  # warm-up
    single, times = [], []
    for beam in looped:
        start = time.perf_counter()
        single.append(modal_analysis(beam, method, n_modes).omega)
        times.append(time.perf_counter() - start)
    per_design_loop = float(np.median(times))
    evaluate_designs(designs[:50], method, n_modes)  # warm-up
    batch_times = []
    for _ in range(repeat):
        start = time.perf_counter()
        result = evaluate_designs(designs, method, n_modes)
        batch_times.append(time.perf_counter() - start)
    per_design_batch = float(np.median(batch_times)) / len(designs)
    reference = np.array(single)
    difference = float(np.max(np.abs(result.omega[:loop] - reference) / reference))
    return {
        "designs": len(designs),
        "looped": len(looped),
        "loop_ms": 1e3 * per_design_loop,
        "batch_ms": 1e3 * per_design_batch,
        "ratio": per_design_loop / per_design_batch,
        "solved": together(designs, method, n_modes) / len(designs),
        "difference": difference,
        "failed": int(result.failed.sum()),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=10_000, help="designs in the batch")
    parser.add_argument("--loop", type=int, default=1000, help="designs timed one by one")
    parser.add_argument("--repeat", type=int, default=3, help="timed batch runs")
    parser.add_argument("--modes", type=int, default=3, help="modes per design")
    parser.add_argument("--seed", type=int, default=2013)
    parser.add_argument(
        "--method", nargs="+", default=["exact"], choices=["exact", "fem", "rmb"],
        help="the methods, a row each (default: exact)",
    )
    parser.add_argument(
        "--theories", action="store_true",
        help="also Rayleigh and Timoshenko (at most 2000 designs)",
    )
    args = parser.parse_args()
    cases = [("euler-bernoulli", args.designs)]
    if args.theories:
        cases += [("rayleigh", min(2000, args.designs)), ("timoshenko", min(2000, args.designs))]
    print(
        f"{'method':>6} {'theory':>15} {'designs':>7} {'looped':>6} {'loop [ms]':>9} "
        f"{'batch [ms]':>10} {'loop [1/s]':>10} {'batch [1/s]':>11} {'ratio':>6} "
        f"{'together':>8} {'max rel diff':>12}"
    )
    for method in args.method:
        for theory, n in cases:
            facts = compare(
                variants(n, args.seed, theory), method, args.modes, min(args.loop, n),
                args.repeat,
            )
            print(
                f"{method:>6} {theory:>15} {facts['designs']:>7.0f} {facts['looped']:>6.0f} "
                f"{facts['loop_ms']:>9.3f} {facts['batch_ms']:>10.4f} "
                f"{1e3 / facts['loop_ms']:>10.0f} {1e3 / facts['batch_ms']:>11.0f} "
                f"{facts['ratio']:>6.1f} {facts['solved']:>8.1%} {facts['difference']:>12.1e}"
                + (f"  ({facts['failed']:.0f} failed)" if facts["failed"] else "")
            )
    print(
        f"(per design: medians; targets: exact ratio >= {TARGET_RATIO:g}, "
        f"max rel diff <= {TARGET_DIFFERENCE:g}; 'together': share solved by the vectorised "
        "path)"
    )


if __name__ == "__main__":
    main()
