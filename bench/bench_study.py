"""Design studies: serial against an embedded Dask cluster of 2 workers, and the check of
a large study's first rows against a loop of modal_analysis.

    python bench/bench_study.py                       # the table (about 5 min here)
    python bench/bench_study.py --samples 200 --runs 1  # a quick look
    python bench/bench_study.py --check RESULTS.parquet --rows 1000

The study: the paper's three-stepped cantilever (Salinic & Nikolic 2013) with its four
diameters (1 % normal scatter) and Young's modulus (2 %) random, the exact method, 3
modes (bench/paper_monte_carlo.toml with fewer samples). Serial and cluster runs are
timed in turn in one run; the table gives the median of the runs and their ratio, and
checks that the cluster's frequencies equal the serial ones bit for bit. The cluster's
time includes starting it (that is what ``stepbeam sweep --workers 2`` costs). The
start-up on its own is the time of a study of 2 designs on the cluster less its serial
time: starting the cluster, importing stepbeam in its workers and closing it.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import numpy as np

from stepbeam import modal_analysis, paper_beam
from stepbeam.study import Study, StudyResult, sweep

STUDY = Path(__file__).with_name("paper_monte_carlo.toml")


def study(samples: int) -> Study:
    data = Study.from_file(STUDY).to_dict()
    data["sampling"]["samples"] = samples
    return Study.from_dict(data)


def timed(s: Study, **kwargs: object) -> tuple[float, StudyResult]:
    start = time.perf_counter()
    result = sweep(s, **kwargs)  # type: ignore[arg-type]
    return time.perf_counter() - start, result


def table(samples: int, runs: int) -> None:
    s = study(samples)
    tiny = study(2)
    sweep(tiny)  # imports, so that the start-up below is the cluster's own
    serial_times, cluster_times, start_times = [], [], []
    same = True
    for _ in range(runs):
        t, serial = timed(s)
        serial_times.append(t)
        t, cluster = timed(s, workers=2)
        cluster_times.append(t)
        same &= bool(np.array_equal(serial.frequency, cluster.frequency, equal_nan=True))
        start_times.append(timed(tiny, workers=2)[0] - timed(tiny)[0])
    ts, tc = statistics.median(serial_times), statistics.median(cluster_times)
    print(f"{samples} random designs of the paper's beam, exact, 3 modes; median of {runs} "
          "runs, timed in turn")
    print(f"{'run':<28} {'time [s]':>9} {'designs/s':>10} {'speed-up':>9}")
    print(f"{'serial':<28} {ts:9.2f} {samples / ts:10.1f} {1.0:9.2f}")
    print(f"{'local cluster, 2 workers':<28} {tc:9.2f} {samples / tc:10.1f} {ts / tc:9.2f}")
    print(f"cluster frequencies equal the serial ones bit for bit: {same}")
    print(f"start-up and close of the local cluster (a study of 2 designs, less its serial "
          f"time): {statistics.median(start_times):.2f} s")


def check(path: Path, rows: int) -> None:
    """The first ``rows`` designs of a finished study against a loop of modal_analysis."""
    result = StudyResult.read(path, partial=True)  # the first rows of a study under way
    if result.index[:rows].tolist() != list(range(rows)):
        raise SystemExit(f"{path}: the first {rows} designs are not all written yet")
    designs = result.values[:rows]
    names = result.parameters
    start = time.perf_counter()
    loop = np.empty((rows, result.n_modes))
    for i, row in enumerate(designs):
        beam = paper_beam()
        for name, value in zip(names, row, strict=True):
            if name == "material.youngs_modulus":  # the default of every segment
                for k in range(beam.n_segments):
                    beam = beam.with_material(k, youngs_modulus=value)
            else:
                k = int(name.split("[")[1].split("]")[0])
                beam = beam.with_section(k, diameter=value)
        loop[i] = modal_analysis(beam, "exact", result.n_modes).frequency
    elapsed = time.perf_counter() - start
    head = result.frequency[:rows]
    print(f"{path}: {result.n_designs} designs written, {int(result.failed.sum())} failed")
    print(f"first {rows} rows against a loop of modal_analysis ({elapsed:.1f} s): "
          f"bit for bit equal: {np.array_equal(head, loop)}")
    print(f"{'mode':<5} {'mean study':>14} {'mean loop':>14} {'std study':>12} "
          f"{'std loop':>12} {'q95 study':>12} {'q95 loop':>12}")
    for k in range(result.n_modes):
        a, b = head[:, k], loop[:, k]
        print(f"f{k + 1:<4} {a.mean():14.9f} {b.mean():14.9f} {a.std(ddof=1):12.8f} "
              f"{b.std(ddof=1):12.8f} {np.quantile(a, 0.95):12.8f} "
              f"{np.quantile(b, 0.95):12.8f}")
    stats = result.summary()["frequencies"]
    print(f"all {result.n_designs} designs written: " + "; ".join(
        f"{name[:-3]} mean {s['mean']:.6g} Hz, std {s['std']:.4g} Hz, 5-95 % "
        f"[{s['q05']:.6g}, {s['q95']:.6g}] Hz" for name, s in stats.items()))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--check", type=Path, default=None, metavar="RESULTS")
    parser.add_argument("--rows", type=int, default=1000)
    args = parser.parse_args()
    if args.check is not None:
        check(args.check, args.rows)
    else:
        table(args.samples, args.runs)


if __name__ == "__main__":
    main()
