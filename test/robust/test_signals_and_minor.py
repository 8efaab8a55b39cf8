"""Ctrl-C ends the CLI with one line and exit 130, keeping what finished; the launcher's
argument and --record checks; a sweep table with NaN clearances.

SIGINT goes to the child's whole process group, as a terminal's Ctrl-C does (the Dask
workers of a sweep get it too)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from terminal_sim_ros.analysis.report import sweep_worst
from terminal_sim_ros.cli import main
from terminal_sim_ros.launcher import LaunchOptions, record_problem, run_cli

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / 'config' / 'scenarios' / 'crosswind_8mps.yaml'


def _start(args: list[str]) -> subprocess.Popen[str]:
    env = {**os.environ, 'PYTHONPATH': str(ROOT)}
    return subprocess.Popen([sys.executable, '-m', 'terminal_sim_ros.cli', *args], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)


def _interrupt(proc: subprocess.Popen[str], ready: Path | None, wait_s: float
               ) -> tuple[str, str]:
    t0 = time.monotonic()
    while ready is not None and not ready.exists() and time.monotonic() - t0 < 120:
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.1)
    time.sleep(wait_s)
    assert proc.poll() is None, 'the command ended before the interrupt'
    os.killpg(proc.pid, signal.SIGINT)
    return proc.communicate(timeout=60)


BIG_GRID_CASES = 40 * 50      # far more than any machine lands before the interrupt


def _big_grid(tmp_path: Path) -> Path:
    speeds = ', '.join(f'{v:.2f}' for v in np.linspace(30.0, 45.0, 40))
    winds = ', '.join(f'{v:.3f}' for v in np.linspace(0.0, 12.0, 50))
    spec = tmp_path / 'big.yaml'
    spec.write_text(f'schema_version: 1\nname: big\nbase_scenario: {SCENARIO}\n'
                    f'start_technique: crab\ngrid:\n  approach_speed_mps: [{speeds}]\n'
                    f'  crosswind_mps: [{winds}]\n', encoding='utf-8')
    return spec


@pytest.mark.parametrize('workers', ['1', '2'])
def test_ctrl_c_on_a_sweep_keeps_its_finished_rows(tmp_path: Path, workers: str) -> None:
    out = tmp_path / 'out'
    proc = _start(['sweep', str(_big_grid(tmp_path)), '--out', str(out), '--workers', workers])
    _, err = _interrupt(proc, out / 'results.parquet', 1.0)
    assert proc.returncode == 130, err
    lines = [ln for ln in err.splitlines() if not ln.startswith('terminal-sim sweep: [')]
    assert lines == [(f'terminal-sim: interrupted; the cases finished so far are in '
                     f'{out / "results.parquet"}')], err
    table = pd.read_parquet(out / 'results.parquet')
    reported = err.count(' ok, wingtip ')
    assert 0 < len(table) < BIG_GRID_CASES and len(table) == reported
    assert (table['status'] == 'ok').all()
    assert sorted(p.name for p in out.iterdir()) == \
        ['.lock', 'results.csv', 'results.parquet', 'study.json']
    # the next run reuses them
    from terminal_sim_ros.study import read_results
    again = read_results(out)
    assert again is not None and len(again) == len(table)


def test_ctrl_c_on_an_aero_build_is_one_line(tmp_path: Path) -> None:
    """The lattice build (about 15 s) with two spawned workers: they start with SIGINT
    ignored, so only the command answers the Ctrl-C; no database file is left."""
    out = tmp_path / 'db.yaml'
    proc = _start(['aero', 'build', 'navion', '--out', str(out), '--jobs', '2', '--quiet'])
    _, err = _interrupt(proc, None, 3.0)
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == ['terminal-sim: interrupted']
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize('value', ['-3', '17', 'two'])
def test_external_autopilots_is_bounded(capsys: pytest.CaptureFixture[str],
                                        value: str) -> None:
    with pytest.raises(SystemExit) as code:
        main(['launch', 'crosswind_8mps', '--external-autopilots', value])
    assert code.value.code == 2
    assert '--external-autopilots' in capsys.readouterr().err


def test_unwritable_record_is_found_before_any_node_starts(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / 'file'
    blocker.write_text('x')
    problem = record_problem(blocker / 'bag')
    assert problem is not None and 'is not a directory' in problem
    assert record_problem(tmp_path / 'new' / 'bag') is None
    assert sorted(p.name for p in tmp_path.iterdir()) == ['file']     # the probe is gone
    # /proc refuses a directory even to root; run_cli returns before it starts a node
    log_dir = tmp_path / 'logs'
    t0 = time.monotonic()
    code = run_cli(LaunchOptions('crosswind_8mps', record=Path('/proc/bag'), log_dir=log_dir))
    assert code == 2 and time.monotonic() - t0 < 5.0
    assert capsys.readouterr().err.startswith('terminal-sim: error: /proc/bag: cannot create '
                                              'the bag directory in /proc: ')
    assert not log_dir.exists()


def test_sweep_with_nan_clearances_has_no_worst_case() -> None:
    table = pd.DataFrame({'case_id': ['a', 'b'], 'status': ['ok', 'ok'],
                          'approach_speed_mps': [30.0, 33.0], 'crosswind_mps': [0.0, 3.0],
                          'min_wingtip_clearance_m': [np.nan, np.nan],
                          'max_lateral_gear_load_n': [10.0, 20.0]})
    assert sweep_worst(table, 12000.0) is None
    table.loc[1, 'min_wingtip_clearance_m'] = 1.5
    worst = sweep_worst(table, 12000.0)
    assert worst is not None and worst['worst_case'] == 'b' and worst['max_lateral_case'] == 'b'
