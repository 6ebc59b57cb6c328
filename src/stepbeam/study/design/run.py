"""Running a study: designs in chunks, serially or as tasks of a Dask cluster.

Each chunk is one call of `evaluate_chunk`: it builds each design's beam from the
base beam file's data with the design's values (`stepbeam.beamfile`; a value that
makes the beam invalid is a failed row with the reader's message) and solves the
valid ones with `stepbeam.batch.evaluate_designs`; with ``sensitivities`` each solved
design's df/dp comes from `stepbeam.study.sensitivity.frequency_sensitivities`, its
beams at nearby values built the same way. The chunk is a pure function of
its designs, so a chunk gives the same bits wherever it runs; the process that
called `sweep` writes every part file (Dask workers need no shared folder).
"""

from __future__ import annotations

import importlib
import logging
import math
import signal
import sys
import threading
import time
import warnings
from collections.abc import Callable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from typing import Any

import numpy as np

from ...batch import evaluate_designs
from ...beamfile import beam_and_units_from_dict
from ...errors import AccuracyWarning, BeamError, SolverError
from ...model import Beam
from ..sensitivity import frequency_sensitivities
from .paths import ParameterPath, with_values
from .result import StudyResult
from .spec import Study
from .store import Chunk, Store, manifest_for

__all__ = [
    "LOCAL_CLUSTER_CONFIG",
    "MISSING_DASK",
    "SAME_FREQUENCY",
    "default_chunk_size",
    "design_sensitivities",
    "evaluate_chunk",
    "sweep",
]

#: What ``workers`` and ``scheduler`` say when dask.distributed is not installed.
MISSING_DASK = (
    "running on a Dask cluster needs dask.distributed: pip install 'stepbeam[dask]'"
)


def default_chunk_size(n_designs: int) -> int:
    """Designs per chunk when none is given: n/32, within [10, 1000].

    About 32 chunks (work for a few workers, a part file every few percent), none of
    more than 1000 designs (seconds of work: an interruption loses little).

    >>> default_chunk_size(100_000), default_chunk_size(2000), default_chunk_size(50)
    (1000, 63, 10)
    """
    return max(10, min(1000, math.ceil(n_designs / 32)))


#: Relative agreement asked of the sensitivities' own solve and the study's
#: frequencies of a design (the same `modal_analysis`; a mismatch would mean the
#: derivatives belong to other modes, so they are not recorded).
SAME_FREQUENCY = 1e-9


def _builder(beam_data: Mapping[str, Any], paths: Sequence[ParameterPath],
             row: Sequence[float], j: int) -> Callable[[float], Beam]:
    """p -> the design ``row`` with parameter ``j`` at p, built as the study builds it."""
    def build(p: float) -> Beam:
        values = list(row)
        values[j] = p
        beam, _ = beam_and_units_from_dict(with_values(beam_data, paths, values))
        return beam

    return build


def design_sensitivities(
    beam: Beam,
    beam_data: Mapping[str, Any],
    paths: Sequence[ParameterPath],
    row: Sequence[float],
    frequency: np.ndarray,
    method: str,
    modes: int,
    options: Mapping[str, Any],
) -> tuple[np.ndarray, str]:
    """df/dp of one solved design, for every mode and parameter.

    Parameters
    ----------
    beam : Beam
        The design (built from ``beam_data`` with ``row`` at ``paths``).
    beam_data, paths, row
        The base beam file's contents, the parameters and the design's values (in
        the beam file's units).
    frequency : numpy.ndarray
        (modes,) the design's frequencies as the study found them [Hz].
    method, modes, options
        As for `stepbeam.study.sensitivity.frequency_sensitivities`.

    Returns
    -------
    derivative : numpy.ndarray
        (modes, n_parameters) df/dp [Hz per unit of p in the beam file's units];
        NaN for a repeated root, and everywhere when the computation failed.
    note : str
        What went wrong (``"sensitivities: ..."``), or ``""``.
    """
    params = {path.text: (float(row[j]), _builder(beam_data, paths, row, j))
              for j, path in enumerate(paths)}
    nan = np.full((modes, len(paths)), np.nan)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", AccuracyWarning)
        try:
            found = frequency_sensitivities(beam, params, method, modes, **options)
        except (BeamError, SolverError) as err:
            return nan, f"sensitivities: {err}"
    notes: list[str] = []
    for w in caught:  # the method's own warnings at this design are in its message
        if not issubclass(w.category, AccuracyWarning):
            warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        elif str(w.message).startswith("sensitivity") and str(w.message) not in notes:
            notes.append(str(w.message))
    gap = np.abs(found.frequency - frequency)
    if not np.all(gap <= SAME_FREQUENCY * np.max(np.abs(frequency))):  # NaN too
        return nan, (f"sensitivities: not recorded, their solve's frequencies differ from "
                     f"the study's by up to {np.max(gap):.3g} Hz")
    if found.repeated.any():
        listed = ", ".join(str(k + 1) for k in np.flatnonzero(found.repeated))
        notes.append(f"sensitivities: modes {listed} are a repeated root (df/dp undefined: NaN)")
    return found.derivative.T.copy(), "; ".join(notes)


def evaluate_chunk(
    beam_data: Mapping[str, Any],
    paths: Sequence[ParameterPath],
    values: np.ndarray,
    method: str,
    modes: int,
    options: Mapping[str, Any],
    sensitivities: bool = False,
) -> tuple[np.ndarray, np.ndarray, tuple[str, ...], np.ndarray | None]:
    """The frequencies of a chunk of designs (and their sensitivities).

    Parameters
    ----------
    beam_data : Mapping
        The base beam file's contents.
    paths : sequence of ParameterPath
        The parameters.
    values : numpy.ndarray
        (m, n_parameters) the designs' values, in the beam file's units.
    method, modes, options
        As for `stepbeam.batch.evaluate_designs`.
    sensitivities : bool
        Also df/dp of each solved design (`design_sensitivities`).

    Returns
    -------
    frequency : numpy.ndarray
        (m, modes) natural frequencies [Hz], NaN for a failed design.
    failed : numpy.ndarray
        (m,) bool.
    messages : tuple of str
        The failure's text (a beam the values make invalid: the beam-file reader's
        message), the method's accuracy warnings, what went wrong with the
        sensitivities, or ``""``.
    sensitivity : numpy.ndarray or None
        (m, modes, n_parameters) df/dp [Hz per unit of p], NaN where not computed
        (a failed design, a repeated root, a sensitivity that failed); None without
        ``sensitivities``.
    """
    m = len(values)
    frequency = np.full((m, modes), np.nan)
    failed = np.zeros(m, dtype=bool)
    messages = [""] * m
    beams: list[Beam] = []
    where: list[int] = []
    for i, row in enumerate(values):
        try:
            beam, _ = beam_and_units_from_dict(with_values(beam_data, paths, row.tolist()))
        except BeamError as err:
            failed[i] = True
            messages[i] = str(err)
            continue
        beams.append(beam)
        where.append(i)
    solved = evaluate_designs(beams, method, modes, **options)
    frequency[where] = solved.frequency
    failed[where] = solved.failed
    for i, text in zip(where, solved.messages, strict=True):
        messages[i] = text
    sensitivity = None
    if sensitivities:
        sensitivity = np.full((m, modes, len(paths)), np.nan)
        for i, beam in zip(where, beams, strict=True):
            if failed[i]:
                continue
            sensitivity[i], note = design_sensitivities(
                beam, beam_data, paths, values[i].tolist(), frequency[i], method, modes,
                options)
            messages[i] = "; ".join(filter(None, (messages[i], note)))
    return frequency, failed, tuple(messages), sensitivity


class _Progress:
    """Designs done, rate and time left on stderr: a tqdm bar, else a line per chunk."""

    def __init__(self, total: int, done: int, enabled: bool) -> None:
        self.total, self.done, self.enabled = total, done, enabled
        self.start_done, self.start = done, time.monotonic()
        self.bar: Any = None
        if enabled:
            try:
                from tqdm import tqdm
            except ImportError:
                self._line()
            else:
                self.bar = tqdm(total=total, initial=done, unit="design", file=sys.stderr,
                                desc="sweep", smoothing=0.1, dynamic_ncols=True)

    def update(self, count: int) -> None:
        self.done += count
        if self.bar is not None:
            self.bar.update(count)
        elif self.enabled:
            self._line()

    def _line(self) -> None:
        elapsed = time.monotonic() - self.start
        new = self.done - self.start_done
        rate = new / elapsed if elapsed > 0 and new else 0.0
        left = (self.total - self.done) / rate if rate else math.nan
        left_text = f"{left:.0f} s left" if math.isfinite(left) else "time left unknown"
        print(f"sweep: {self.done}/{self.total} designs, {rate:.1f} designs/s, {left_text}",
              file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _chunks(n: int, size: int) -> list[tuple[int, int, int]]:
    return [(c, c * size, min(n, (c + 1) * size)) for c in range(math.ceil(n / size))]


def _serial(study: Study, designs: np.ndarray,
            todo: Sequence[tuple[int, int, int]]) -> Iterator[tuple[int, Any]]:
    paths = [p.path for p in study.parameters]
    for number, lo, hi in todo:
        yield number, evaluate_chunk(study.beam_data, paths, designs[lo:hi], study.method,
                                     study.modes, study.options, study.sensitivities)


#: Dask settings of the embedded ``LocalCluster``, whose worker processes share the
#: machine's cores with nothing but the calling process: one BLAS/OpenMP thread per
#: worker (an environment variable of the user's shell still wins, as in Dask);
#: glibc's own malloc thresholds (Dask's default ``MALLOC_TRIM_THRESHOLD_=65536`` also
#: pins the mmap threshold at 128 KiB, so each large array of a chunk is a fresh mmap
#: and its page faults: chunks took 1.3-1.5 times as long as in the calling process);
#: no statistical profiler sampling each worker every 10 ms; and the event-loop,
#: system and memory monitors polled every 0.5-2 s instead of every 20-500 ms (an idle
#: 2-worker cluster took a tenth of a core, now a fiftieth).
LOCAL_CLUSTER_CONFIG: dict[str, Any] = {
    "distributed.nanny.pre-spawn-environ.OMP_NUM_THREADS": 1,
    "distributed.nanny.pre-spawn-environ.OPENBLAS_NUM_THREADS": 1,
    "distributed.nanny.pre-spawn-environ.MKL_NUM_THREADS": 1,
    "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None,
    "distributed.worker.profile.enabled": False,
    "distributed.admin.tick.interval": "500ms",
    "distributed.admin.system-monitor.interval": "2s",
    "distributed.worker.memory.monitor-interval": "1s",
}


def _client(workers: int | None, scheduler: str | None) -> tuple[Any, Any]:
    """A Dask client (and the local cluster it owns, or None)."""
    distributed = _dask()
    if scheduler is not None:
        try:
            return distributed.Client(scheduler, timeout="20s"), None
        except (OSError, TimeoutError, ValueError) as err:
            raise BeamError(f"scheduler: cannot connect to {scheduler!r} ({err})") from None
    import dask.config

    with dask.config.set(LOCAL_CLUSTER_CONFIG), _interrupts_to_this_process():
        cluster = distributed.LocalCluster(n_workers=workers, threads_per_worker=1,
                                           processes=True, dashboard_address=None,
                                           silence_logs=logging.ERROR)
    return distributed.Client(cluster), cluster


@contextmanager
def _interrupts_to_this_process() -> Iterator[None]:
    """Worker processes started inside ignore SIGINT.

    A Ctrl-C reaches the terminal's whole process group: without this every worker
    printed its KeyboardInterrupt traceback while this process closed the cluster. An
    ignored signal stays ignored in the processes started meanwhile (and Python installs
    no KeyboardInterrupt handler where SIGINT is ignored at start), so the calling
    process alone handles the interrupt. Off the main thread (where signal handlers
    cannot be set) nothing changes.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _dask() -> Any:
    """dask.distributed, or ImportError with `MISSING_DASK`."""
    try:
        return importlib.import_module("dask.distributed")
    except ImportError:
        raise ImportError(MISSING_DASK) from None


def _distributed(study: Study, designs: np.ndarray, todo: Sequence[tuple[int, int, int]],
                 workers: int | None, scheduler: str | None) -> Iterator[tuple[int, Any]]:
    client, cluster = _client(workers, scheduler)
    futures: list[Any] = []
    try:
        as_completed = _dask().as_completed
        paths = [p.path for p in study.parameters]
        data = dict(study.beam_data)
        options = dict(study.options)
        number_of = {}
        for number, lo, hi in todo:
            future = client.submit(
                evaluate_chunk, data, paths, designs[lo:hi], study.method, study.modes,
                options, study.sensitivities,
                key=f"stepbeam-chunk-{study.study_hash[:16]}-{number}", pure=False,
            )
            number_of[future.key] = number
            futures.append(future)
        for future in as_completed(futures):
            yield number_of[future.key], future.result()
    finally:
        if futures:
            client.cancel(futures)
        client.close()
        if cluster is not None:
            cluster.close()


def sweep(
    study: Study,
    *,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: bool = False,
    overwrite: bool = False,
    chunk_size: int | None = None,
) -> StudyResult:
    """Run a design study: the natural frequencies of every design.

    Parameters
    ----------
    study : Study
        The study (`Study.from_file`). With ``study.output`` set, every chunk is
        written as a part file as soon as it is done, and a rerun of the same study
        skips the chunks already written.
    workers : int, optional
        Run the chunks on an embedded Dask ``LocalCluster`` of this many worker
        processes (one thread each, `LOCAL_CLUSTER_CONFIG`). Needs
        ``pip install 'stepbeam[dask]'``.
    scheduler : str, optional
        Run the chunks on an existing Dask cluster, e.g. ``"tcp://host:8786"``; its
        workers need stepbeam installed. Not with ``workers``.
    progress : bool
        Show designs done, rate and time left on stderr (a tqdm bar if tqdm is
        installed, else a line per chunk).
    overwrite : bool
        Replace an output that holds another study (or start this one afresh).
    chunk_size : int, optional
        Designs per chunk: default ``study.chunk_size``, else the existing output's,
        else `default_chunk_size`.

    Returns
    -------
    StudyResult
        One row per design, in design order (with ``study.sensitivities``, df/dp per
        mode and parameter in ``sensitivity``); ``computed_chunks`` names the chunks this
        call computed. The results do not depend on where the chunks ran.

    Raises
    ------
    BeamError
        Bad arguments (``workers`` < 1, both ``workers`` and ``scheduler``), an output
        that holds another study, an unreachable scheduler.
    ImportError
        ``workers`` or ``scheduler`` without dask.distributed, Parquet output without
        pyarrow.

    Examples
    --------
    >>> from stepbeam import paper_beam
    >>> from stepbeam.beamfile import beam_to_dict
    >>> study = Study.from_dict({"beam": beam_to_dict(paper_beam()), "modes": 1,
    ...     "parameters": [{"path": "segments[0].length", "values": [0.5, -0.1]}]})
    >>> result = sweep(study)
    >>> round(float(result.frequency[0, 0]), 4), result.status
    (9.6503, ('ok', 'failed'))
    """
    if workers is not None and scheduler is not None:
        raise BeamError("give workers or scheduler, not both")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int)
                                or workers < 1):
        raise BeamError(f"workers: must be an integer >= 1, got {workers!r}")
    if scheduler is not None and not isinstance(scheduler, str):
        raise BeamError(f"scheduler: must be an address like 'tcp://host:8786', got {scheduler!r}")
    if chunk_size is not None and (isinstance(chunk_size, bool)
                                   or not isinstance(chunk_size, int) or chunk_size < 1):
        raise BeamError(f"chunk_size: must be an integer >= 1, got {chunk_size!r}")
    if workers is not None or scheduler is not None:
        _dask()
    n = study.n_designs
    requested = chunk_size if chunk_size is not None else study.chunk_size
    store = None
    if study.output is not None:
        manifest = manifest_for(
            study.to_dict(), study_hash=study.study_hash, beam_hash=study.beam_hash,
            names=study.names, modes=study.modes, n_designs=n,
            default_chunk_size=default_chunk_size(n), sensitivities=study.sensitivities,
        )
        store = Store.create(study.output, manifest, chunk_size=requested, overwrite=overwrite)
        size = store.chunk_size
    else:
        size = requested if requested is not None else default_chunk_size(n)
    designs = study.designs()
    chunks = _chunks(n, size)
    done = store.done() if store is not None else set()
    todo = [c for c in chunks if c[0] not in done]
    finished: dict[int, Chunk] = {}
    bar = _Progress(n, sum(hi - lo for c, lo, hi in chunks if c in done), progress)
    bounds = {c: (lo, hi) for c, lo, hi in chunks}
    try:
        runner = (_serial(study, designs, todo) if workers is None and scheduler is None
                  else _distributed(study, designs, todo, workers, scheduler))
        for number, (frequency, failed, messages, sensitivity) in runner:
            lo, hi = bounds[number]
            chunk = Chunk(number, np.arange(lo, hi, dtype=np.int64), designs[lo:hi],
                          frequency, failed, messages, sensitivity)
            if store is not None:
                store.write(chunk)
            else:
                finished[number] = chunk
            bar.update(hi - lo)
    finally:
        bar.close()
    computed = tuple(sorted(c for c, _, _ in todo))
    if store is not None:
        result = StudyResult.from_store(store)
    else:
        result = StudyResult.from_chunks(
            [finished[c] for c, _, _ in chunks], study.names, study.modes,
            study.sampling.kind, title=str(study.beam_data.get("title", "")),
            sensitivities=study.sensitivities,
        )
    return result.with_run(computed, tuple(sorted(done)))
