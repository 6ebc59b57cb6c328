"""``stepbeam sweep``: run a design study file, print a summary of its frequencies."""

from __future__ import annotations

import argparse
import os
import sys
import time
from typing import Any

import numpy as np

from ..study.design import Study, StudyResult, sweep
from ._common import fail, fmt, positive_int, to_json, to_table, write


def register(sub: Any) -> None:
    parser = sub.add_parser(
        "sweep",
        help="run a design study: a grid or Monte Carlo over the numbers of a beam file",
        description="Run the design study of STUDY.toml (base beam, method, parameters, "
        "sampling; see docs/studies.md): the frequencies of every design, written chunk "
        "by chunk to a .parquet or .csv folder. Rerunning the same study resumes it. "
        "Prints the designs solved and failed and statistics of each frequency [Hz].",
    )
    parser.add_argument("study", metavar="STUDY.toml", help="study file (TOML)")
    parser.add_argument("-o", "--output", metavar="FILE", default=None,
                        help="results folder, .parquet or .csv (default: the study's "
                        "[output] path; without either, nothing is written)")
    parser.add_argument("--workers", type=positive_int, default=None, metavar="N",
                        help="run on a local Dask cluster of N processes (needs "
                        "pip install 'stepbeam[dask]')")
    parser.add_argument("--scheduler", default=None, metavar="ADDRESS",
                        help="run on an existing Dask cluster, e.g. tcp://host:8786")
    parser.add_argument("--chunk-size", type=positive_int, default=None, metavar="N",
                        help="designs per chunk (part file); default: the study's, else "
                        "the output's, else n/32 within 10..1000")
    parser.add_argument("--overwrite", action="store_true",
                        help="replace an output that holds another study (or start afresh)")
    parser.add_argument("--progress", action="store_true",
                        help="show progress on stderr even when it is not a terminal")
    parser.add_argument("--json", action="store_true", help="print the summary as JSON")
    parser.set_defaults(run=run)


#: local Dask workers per core of this machine at most (more only share the cores)
WORKERS_PER_CORE = 4


def run(args: argparse.Namespace) -> int:
    if args.workers is not None and args.scheduler is not None:
        raise fail("give --workers or --scheduler, not both")
    most = WORKERS_PER_CORE * (os.cpu_count() or 1)
    if args.workers is not None and args.workers > most:
        raise fail(f"--workers: at most {most} ({WORKERS_PER_CORE} per core of this "
                   f"machine), got {args.workers}")
    study = Study.from_file(args.study)
    if args.output is not None:
        study = study.with_output(args.output)
    progress = args.progress or bool(getattr(sys.stderr, "isatty", lambda: False)())
    start = time.monotonic()
    try:
        result = sweep(study, workers=args.workers, scheduler=args.scheduler,
                       progress=progress, overwrite=args.overwrite, chunk_size=args.chunk_size)
    except ImportError as err:
        raise fail(str(err)) from None
    except KeyboardInterrupt:
        where = f"; the chunks written to {study.output} are kept: run the same command " \
            "again to resume" if study.output is not None else ""
        print(f"stepbeam: interrupted{where}", file=sys.stderr, flush=True)
        return 130
    elapsed = time.monotonic() - start
    write(_json(result, args.study, elapsed) if args.json else _table(result, args.study,
                                                                        study, elapsed))
    if result.n_designs and bool(np.all(result.failed)):  # nothing solved: not a success
        print(f"stepbeam: error: no design was solved ({_first_failure(result)})",
              file=sys.stderr, flush=True)
        return 1
    return 0


def _first_failure(result: StudyResult) -> str:
    index = result.index if result.index is not None else range(result.n_designs)
    for i, failed in enumerate(result.failed):
        if failed:
            return f"first failure: design {int(index[i])}: {result.messages[i]}"
    return ""


def _json(result: StudyResult, name: str, elapsed: float) -> str:
    data = {
        "study": name,
        "output": None if result.path is None else str(result.path),
        "sampling": result.sampling,
        "parameters": list(result.parameters),
        "chunks_computed": len(result.computed_chunks),
        "chunks_skipped": len(result.skipped_chunks),
        "time": elapsed,
        **result.summary(),
        "units": {"frequency": "Hz", "time": "s"},
    }
    if result.sensitivity is not None:
        data["units"].update({"sensitivity": "Hz per unit of the parameter in the beam "
                              "file's units", "elasticity": "1", "variance_share": "1"})
    return to_json(data)


def _table(result: StudyResult, name: str, study: Study, elapsed: float) -> str:
    summary = result.summary()
    lines = [
        f"{name}: {summary['designs']} designs ({result.sampling}) of "
        f"{result.title or 'the base beam'}, method {study.method}",
        f"parameters: {', '.join(result.parameters)}",
    ]
    if result.path is not None:
        lines.append(f"written to {result.path}: {len(result.computed_chunks)} chunks "
                     f"computed, {len(result.skipped_chunks)} already done, {elapsed:.3g} s")
    else:
        lines.append(f"not written (no output), {elapsed:.3g} s")
    lines.append(f"{summary['ok']} solved, {summary['failed']} failed")
    failure = _first_failure(result)
    if failure:
        lines.append(failure)
    header = ["frequency", "mean [Hz]", "std [Hz]", "min [Hz]", "5 % [Hz]", "50 % [Hz]",
              "95 % [Hz]", "max [Hz]"]
    rows = [
        [column.removesuffix("_hz"),
         *(fmt(stats[k], 6) for k in ("mean", "std", "min", "q05", "q50", "q95", "max"))]
        for column, stats in summary["frequencies"].items()
    ]
    text = "\n".join(lines) + "\n\n" + to_table(header, rows, align="<")
    if "sensitivities" in summary:
        text += "\n\n" + _sensitivity_table(summary["sensitivities"], summary["ok"],
                                             result.sampling == "grid")
    return text


def _sensitivity_table(stats: dict[str, dict[str, Any]], solved: int, grid: bool) -> str:
    """df/dp per mode and parameter: a grid's range, else the mean, spread and shares."""
    if grid:
        header = ["derivative", "parameter", "min [Hz/unit]", "max [Hz/unit]",
                  "elasticity min", "elasticity max"]
        keys = ("min", "max", "elasticity_min", "elasticity_max")
    else:
        header = ["derivative", "parameter", "mean [Hz/unit]", "std [Hz/unit]",
                  "elasticity mean", "elasticity std", "variance share [%]"]
        keys = ("mean", "std", "elasticity_mean", "elasticity_std")
    rows = []
    for entry in stats.values():
        row = [f"df{entry['mode']}/dp", entry["parameter"],
               *(fmt(entry[k], 5 if k in ("mean", "std", "min", "max") else 4) for k in keys)]
        if not grid:
            row.append(fmt(100 * entry["variance_share"], 3))
        rows.append(row)
    lines = [to_table(header, rows, align="<<"),
             "df/dp per unit of p in the beam file's units; elasticity (p/f) df/dp: % of f "
             "per % of p"]
    if not grid:
        lines.append("variance share: first-order part of the variance of f from p, "
                     "(mean df/dp * std p)^2 over its sum over the parameters")
    missing = sorted({solved - e["designs"] for e in stats.values()} - {0})
    if missing:
        lines.append(f"df/dp missing for up to {missing[-1]} solved designs (their "
                     "messages say why); the statistics are over the others")
    return "\n".join(lines)
