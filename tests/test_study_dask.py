"""A study run on a real Dask cluster (a `dask scheduler` and two `dask worker`
processes on 127.0.0.1) and on an embedded local cluster gives the serial results bit
for bit."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from stepbeam.beamfile import beam_to_dict, paper_beam
from stepbeam.study import Study, sweep

distributed = pytest.importorskip("dask.distributed", reason="dask.distributed is not installed")

SRC = str(Path(__file__).resolve().parents[1] / "src")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _study(samples=24, sensitivities=False):
    return Study.from_dict({
        "beam": beam_to_dict(paper_beam()), "modes": 2, "sensitivities": sensitivities,
        "parameters": [
            {"path": "segments[0].section.diameter",
             "distribution": {"kind": "lognormal", "median": 0.03, "sigma": 0.05}},
            {"path": "segments[2].length", "values": [0.4, 0.5, -0.5]},  # some rows fail
        ],
        "sampling": {"kind": "latin-hypercube", "samples": samples, "seed": 2},
    })


@pytest.fixture
def cluster(tmp_path):
    """A scheduler and two single-thread workers that import this checkout."""
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [SRC, *filter(None, [os.environ.get("PYTHONPATH")])])}
    dask = [sys.executable, "-m", "distributed.cli.dask_"]
    common = ["--no-dashboard"]
    procs = [subprocess.Popen(
        [dask[0], dask[1], dask[2] + "scheduler", "--host", "127.0.0.1", "--port", str(port),
         *common], env=env, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    for _ in range(2):
        procs.append(subprocess.Popen(
            [dask[0], dask[1], dask[2] + "worker", address, "--host", "127.0.0.1",
             "--nthreads", "1", "--no-nanny", "--death-timeout", "60", *common],
            env=env, cwd=tmp_path, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    try:
        deadline = time.monotonic() + 60
        while True:
            try:
                with distributed.Client(address, timeout="5s") as client:
                    client.wait_for_workers(2, timeout=max(1.0, deadline - time.monotonic()))
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.2)
        yield address
    finally:
        for p in procs[1:]:  # workers without a nanny: nothing is left behind by a kill
            p.kill()
        procs[0].terminate()
        for p in procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()


def test_a_study_on_a_dask_cluster_equals_the_serial_run(cluster, tmp_path):
    study = _study()
    serial = sweep(study, chunk_size=4)
    out = tmp_path / "out.parquet"
    remote = sweep(study.with_output(out), scheduler=cluster, chunk_size=4)
    assert remote.computed_chunks == tuple(range(6))
    assert np.array_equal(remote.frequency, serial.frequency, equal_nan=True)
    assert remote.messages == serial.messages and remote.status == serial.status
    assert "failed" in remote.status and "ok" in remote.status
    # with sensitivities, their columns too
    study = _study(samples=6, sensitivities=True)
    serial = sweep(study, chunk_size=2)
    remote = sweep(study, scheduler=cluster, chunk_size=2)
    assert serial.sensitivity is not None and remote.sensitivity is not None
    assert np.array_equal(remote.sensitivity, serial.sensitivity, equal_nan=True)
    assert np.array_equal(remote.frequency, serial.frequency, equal_nan=True)
    assert remote.messages == serial.messages
    assert np.isfinite(serial.sensitivity[~serial.failed]).all()


@pytest.mark.slow  # about 3 s: starting two worker processes
def test_an_embedded_local_cluster_equals_the_serial_run():
    study = _study(samples=8)
    serial = sweep(study, chunk_size=3)
    local = sweep(study, workers=2, chunk_size=3)
    assert np.array_equal(local.frequency, serial.frequency, equal_nan=True)
    assert local.messages == serial.messages


def _worker_settings():
    import dask

    return ({k: os.environ.get(k) for k in ("MALLOC_TRIM_THRESHOLD_", "OPENBLAS_NUM_THREADS",
                                            "OMP_NUM_THREADS")},
            dask.config.get("distributed.worker.profile.enabled"))


@pytest.mark.slow  # about 2 s: starting two worker processes
def test_the_local_clusters_workers_have_one_blas_thread_and_glibcs_malloc(monkeypatch):
    """Dask's MALLOC_TRIM_THRESHOLD_=65536 made the workers' chunks 1.3-1.5 times slower
    (docs/studies.md); LOCAL_CLUSTER_CONFIG leaves it out (unless the shell sets it)."""
    from stepbeam.study.design import run

    for name in ("MALLOC_TRIM_THRESHOLD_", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS",
                 "MKL_NUM_THREADS"):  # restored afterwards: Dask's nanny sets them here too
        monkeypatch.setenv(name, "")
        monkeypatch.delenv(name)
    client, cluster = run._client(2, None)
    try:
        found = client.run(_worker_settings)
    finally:
        client.close()
        cluster.close()
    assert len(found) == 2
    for env, profiling in found.values():
        assert env == {"MALLOC_TRIM_THRESHOLD_": None, "OPENBLAS_NUM_THREADS": "1",
                       "OMP_NUM_THREADS": "1"}
        assert profiling is False


def test_ctrl_c_on_a_local_cluster_is_one_line(tmp_path):
    """A Ctrl-C reaches the terminal's whole process group. `stepbeam sweep --workers 2`
    then prints its one line (how to resume) and keeps the chunks written; the workers,
    which ignore SIGINT, print nothing (each printed its KeyboardInterrupt traceback)."""
    import signal

    import tomli_w

    spec = {
        "beam": beam_to_dict(paper_beam()), "modes": 2,
        "parameters": [{"path": "segments[0].section.diameter",
                        "distribution": {"kind": "lognormal", "median": 0.03, "sigma": 0.05}}],
        "sampling": {"kind": "random", "samples": 200000, "seed": 1},
    }
    toml = tmp_path / "study.toml"
    toml.write_text(tomli_w.dumps(spec))
    out = tmp_path / "mc.parquet"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [SRC, *filter(None, [os.environ.get("PYTHONPATH")])])}
    # `python -m stepbeam` as from a terminal, with Python's SIGINT handler: a test run
    # started in the background (a shell's `&` without job control) ignores SIGINT, and
    # a child inherits an ignored signal (it then ran the whole study and exited 0)
    as_from_a_terminal = ("import runpy, signal, sys; "
                          "signal.signal(signal.SIGINT, signal.default_int_handler); "
                          "sys.argv[0] = 'stepbeam'; runpy.run_module('stepbeam', "
                          "run_name='__main__', alter_sys=True)")
    proc = subprocess.Popen(
        [sys.executable, "-c", as_from_a_terminal, "sweep", str(toml), "-o", str(out),
         "--workers", "2"],
        env=env, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        start_new_session=True, text=True)
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and not list(out.glob("part-*")):
            time.sleep(0.2)
        assert list(out.glob("part-*")), "no chunk written in 120 s"
        os.killpg(proc.pid, signal.SIGINT)  # as the terminal does
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
    assert "run the same command again" in err
