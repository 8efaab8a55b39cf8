"""A 2 x 2 grid on a separately started Dask scheduler and worker (loopback only) gives the
same table as the default local cluster."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pandas as pd
import pytest

from terminal_sim_ros.study import load_sweep, run_sweep

pytest.importorskip('distributed')
pytest.importorskip('pyarrow')

BIN = Path(sys.executable).parent
DASK = BIN / 'dask'
SPEC = """\
schema_version: 1
name: small
base_scenario: crosswind_8mps
wind: {from_relative_deg: -90.0}
grid: {approach_speed_mps: [33.0, 40.0], crosswind_mps: [0.0, 8.0]}
"""


def _stop(procs: list[subprocess.Popen[bytes]]) -> None:
    for proc in reversed(procs):
        if proc.poll() is None:
            proc.terminate()
    for proc in reversed(procs):
        try:
            proc.wait(timeout=60)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=60)


@pytest.fixture
def scheduler(tmp_path: Path) -> Iterator[str]:
    """The address of a `dask scheduler` on 127.0.0.1 with one `dask worker`."""
    if not DASK.is_file():
        pytest.skip(f'the dask command line is not installed ({DASK} missing)')
    sched_file = tmp_path / 'scheduler.json'
    procs: list[subprocess.Popen[bytes]] = []
    logs = [open(tmp_path / 'scheduler.log', 'wb'), open(tmp_path / 'worker.log', 'wb')]
    try:
        procs.append(subprocess.Popen(
            [str(DASK), 'scheduler', '--host', '127.0.0.1', '--port', '0',
             '--no-dashboard', '--scheduler-file', str(sched_file)],
            stdout=logs[0], stderr=subprocess.STDOUT, cwd=tmp_path))
        deadline = time.monotonic() + 600.0     # bounds a hang only
        while not sched_file.is_file() or not sched_file.read_text().strip():
            if procs[0].poll() is not None or time.monotonic() > deadline:
                pytest.fail('dask scheduler did not start: '
                            + (tmp_path / 'scheduler.log').read_text()[-2000:])
            time.sleep(0.2)
        address = json.loads(sched_file.read_text())['address']
        assert address.startswith('tcp://127.0.0.1:')
        procs.append(subprocess.Popen(
            [str(DASK), 'worker', address, '--nthreads', '1', '--nworkers', '1',
             '--host', '127.0.0.1', '--no-dashboard', '--death-timeout', '60'],
            stdout=logs[1], stderr=subprocess.STDOUT, cwd=tmp_path))
        from distributed import Client
        with Client(address, timeout='600s') as client:
            client.wait_for_workers(1, timeout=600)
        yield address
    finally:
        _stop(procs)
        for log in logs:
            log.close()


def test_external_scheduler_gives_the_local_cluster_table(tmp_path: Path,
                                                          scheduler: str) -> None:
    path = tmp_path / 'small.yaml'
    path.write_text(SPEC)
    spec = load_sweep(path)
    remote = run_sweep(spec, tmp_path / 'remote', scheduler=scheduler, progress=False)
    local = run_sweep(spec, tmp_path / 'local', workers=2, progress=False)
    assert remote.ran == 4 and (remote.table['status'] == 'ok').all()
    pd.testing.assert_frame_equal(remote.table, local.table, check_exact=True)
