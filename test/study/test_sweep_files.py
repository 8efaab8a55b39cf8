"""A sweep's exit code and its files: failed cases exit 1, another study's results are refused
unless --force, one sweep at a time per directory (the lock), the size limit before any case
is made, and Parquet and CSV holding the same table after a sweep, a resumed one and an
interrupted one."""

from __future__ import annotations

import dataclasses
import fcntl
import io
import json
import os
import time
from pathlib import Path

import pandas as pd
import pytest

from terminal_sim_ros import cli
from terminal_sim_ros.core.errors import ConfigError
from terminal_sim_ros.core.limits import MAX_SWEEP_CASES
from terminal_sim_ros.study import load_sweep, run_sweep
from terminal_sim_ros.study.runner import TEXT_COLUMNS, make_table
from terminal_sim_ros.study.spec import fingerprint

pytest.importorskip('pyarrow')

ROOT = Path(__file__).resolve().parents[2]
SHORT = """\
schema_version: 1
name: short
aircraft: navion
runway: {heading_deg: 360.0, elevation_m: 0.0, length_m: 1500.0, width_m: 30.0}
initial: {condition: flight, height_m: 30.0, airspeed_mps: 33.0, gamma_deg: -3.0,
          flap_deg: 30.0, x_m: -396.0}
controls:
  mode: autoland
  pilot:
    approach: {glide_path_deg: 3.0, aim_point_x_m: 150.0}
run: {dt_s: 0.005, control_period_s: 0.02, duration_s: 1.0, stop_hold_s: 2.0}
"""
"""A second of the approach: an ok row in a fraction of a second (no touchdown, so the
touchdown metrics are NaN, which the CSV must carry as the Parquet does)."""
SPEC = """\
schema_version: 1
name: {name}
base_scenario: short.yaml
grid:
  approach_speed_mps: {speeds}
  crosswind_mps: {crosswinds}
"""


def _spec(tmp_path: Path, speeds: str = '[33.0, 36.0]', crosswinds: str = '[0.0]',
          name: str = 'small', file: str = 'small.yaml') -> Path:
    (tmp_path / 'short.yaml').write_text(SHORT)
    path = tmp_path / file
    path.write_text(SPEC.format(name=name, speeds=speeds, crosswinds=crosswinds))
    return path


def _csv_table(out: Path) -> pd.DataFrame:
    """The CSV read back to the results table's dtypes (empty text cells are '')."""
    raw = pd.read_csv(out / 'results.csv', dtype={c: str for c in TEXT_COLUMNS})
    for col in TEXT_COLUMNS:
        if col in raw:
            raw[col] = raw[col].fillna('')
    return make_table(raw.to_dict('records'), tuple(raw.columns))


def _assert_files_agree(out: Path) -> pd.DataFrame:
    parquet = pd.read_parquet(out / 'results.parquet')
    pd.testing.assert_frame_equal(_csv_table(out), parquet, check_exact=True)
    return parquet


def test_cli_exits_1_when_a_case_failed_and_0_when_all_are_ok(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    failing = _spec(tmp_path, speeds='[12.0, 33.0]', file='failing.yaml')
    assert cli.main(['sweep', str(failing), '--workers', '1', '--out',
                     str(tmp_path / 'f')]) == 1
    assert 'sweep small: 2 cases, 1 ok, 1 failed;' in capsys.readouterr().out
    ok = _spec(tmp_path, speeds='[33.0]', file='ok.yaml')
    assert cli.main(['sweep', str(ok), '--workers', '1', '--out', str(tmp_path / 'o')]) == 0
    assert 'sweep small: 1 cases, 1 ok, 0 failed;' in capsys.readouterr().out


def test_another_study_is_refused_unless_forced(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / 'out'
    first = _spec(tmp_path, name='first', file='first.yaml')
    assert cli.main(['sweep', str(first), '--workers', '1', '--out', str(out)]) == 0
    record = json.loads((out / 'study.json').read_text())
    assert record['name'] == 'first'
    assert record['fingerprint'] == fingerprint(load_sweep(first))
    assert record['created_utc'].endswith('Z')
    kept = pd.read_parquet(out / 'results.parquet')
    capsys.readouterr()
    second = _spec(tmp_path, crosswinds='[4.0]', name='second', file='second.yaml')
    assert cli.main(['sweep', str(second), '--workers', '1', '--out', str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1
    assert err.startswith(f'terminal-sim: error: {out} holds the results of another study '
                          '(first, created ')
    assert '--force' in err
    pd.testing.assert_frame_equal(pd.read_parquet(out / 'results.parquet'), kept)
    assert json.loads((out / 'study.json').read_text()) == record
    assert cli.main(['sweep', str(second), '--workers', '1', '--force', '--out',
                     str(out)]) == 0
    replaced = _assert_files_agree(out)
    assert list(replaced['case_id']) == ['v33_xw4', 'v36_xw4']
    assert json.loads((out / 'study.json').read_text())['name'] == 'second'


def test_the_same_spec_from_another_file_resumes(tmp_path: Path) -> None:
    """The fingerprint is of the spec's content, not of where its file lies or its
    description."""
    out = tmp_path / 'out'
    first = run_sweep(load_sweep(_spec(tmp_path)), out, workers=1, progress=False)
    copy = tmp_path / 'copy'
    copy.mkdir()
    path = _spec(copy)
    path.write_text(path.read_text() + 'description: the same grid\n')
    again = run_sweep(load_sweep(path), out, workers=1, progress=False)
    assert again.ran == 0 and again.reused == 2
    pd.testing.assert_frame_equal(again.table, first.table)
    other = dataclasses.replace(load_sweep(path), start_technique='wing_low')
    assert fingerprint(other) != fingerprint(load_sweep(path))


def test_a_directory_in_use_is_refused_with_the_holders_pid(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / 'out'
    out.mkdir()
    fd = os.open(out / '.lock', os.O_RDWR | os.O_CREAT)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        os.write(fd, b'4242\n')
        assert cli.main(['sweep', str(_spec(tmp_path)), '--workers', '1', '--out',
                         str(out)]) == 2
        assert capsys.readouterr().err == \
            f'terminal-sim: error: {out} is in use by another sweep (pid 4242)\n'
        assert not (out / 'results.parquet').exists()
    finally:
        os.close(fd)
    # released: the sweep runs, and holds the lock itself while it does
    seen: list[str] = []

    class Probe(io.StringIO):
        def write(self, text: str) -> int:
            probe = os.open(out / '.lock', os.O_RDWR)
            try:
                with pytest.raises(BlockingIOError):
                    fcntl.flock(probe, fcntl.LOCK_EX | fcntl.LOCK_NB)
            finally:
                os.close(probe)
            seen.append((out / '.lock').read_text().strip())
            return super().write(text)

    run_sweep(load_sweep(_spec(tmp_path)), out, workers=1, progress=Probe())
    assert seen and set(seen) == {str(os.getpid())}
    # and lets it go when it ends
    assert run_sweep(load_sweep(_spec(tmp_path)), out, workers=1, progress=False).reused == 2


def _huge_spec(tmp_path: Path) -> Path:
    values = ', '.join(f'{10.0 + 0.1 * i:.1f}' for i in range(1000))
    crosswinds = ', '.join(f'{0.03 * i:.2f}' for i in range(1000))
    return _spec(tmp_path, speeds=f'[{values}]', crosswinds=f'[{crosswinds}]',
                 file='huge.yaml')


def test_a_1000_x_1000_grid_is_refused_at_once(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _huge_spec(tmp_path)
    t0 = time.perf_counter()
    assert cli.main(['sweep', str(path), '--workers', '1', '--out',
                     str(tmp_path / 'out')]) == 2
    took = time.perf_counter() - t0
    err = capsys.readouterr().err
    assert err == (f'terminal-sim: error: {path}: grid: 1,000,000 cases exceed the '
                   f'{MAX_SWEEP_CASES:,} a sweep may have\n')
    assert took < 5.0 and not (tmp_path / 'out').exists()
    # a spec made in code is refused by the runner too, before a case is expanded
    spec = load_sweep(_spec(tmp_path))
    big = dataclasses.replace(spec, approach_speeds_mps=tuple(range(1000)),
                              crosswinds_mps=tuple(range(1000)))
    t0 = time.perf_counter()
    with pytest.raises(ConfigError, match='1,000,000 cases'):
        run_sweep(big, tmp_path / 'out2', workers=1, progress=False)
    assert time.perf_counter() - t0 < 2.0 and not (tmp_path / 'out2').exists()


class _StopAfter(io.StringIO):
    """A progress stream that raises KeyboardInterrupt (as Ctrl-C would) at its n-th line."""

    def __init__(self, lines: int) -> None:
        super().__init__()
        self.lines = lines

    def write(self, text: str) -> int:
        self.lines -= 1
        if self.lines == 0:
            raise KeyboardInterrupt
        return super().write(text)


def test_parquet_and_csv_agree_after_a_sweep_a_resumed_one_and_an_interrupted_one(
        tmp_path: Path) -> None:
    spec = load_sweep(_spec(tmp_path, speeds='[12.0, 33.0, 36.0]', crosswinds='[0.0, 4.0]'))
    out = tmp_path / 'out'
    with pytest.raises(KeyboardInterrupt):
        run_sweep(spec, out, workers=1, progress=_StopAfter(3))
    interrupted = _assert_files_agree(out)
    assert list(interrupted['case_id']) == ['v12_xw0', 'v12_xw4', 'v33_xw0']
    resumed = run_sweep(spec, out, workers=1, progress=False)
    assert resumed.reused == 1 and resumed.ran == 5       # the failed ones are rerun
    table = _assert_files_agree(out)
    pd.testing.assert_frame_equal(table, resumed.table)
    assert list(table['status']) == ['failed', 'failed', 'ok', 'ok', 'ok', 'ok']
    assert table['touchdown_sink_mps'].isna().all()       # carried as NaN by both
    assert (table.loc[:1, 'error'] != '').all() and (table.loc[2:, 'error'] == '').all()
    again = run_sweep(spec, out, workers=1, progress=False)
    assert again.ran == 2 and again.reused == 4
    _assert_files_agree(out)
    assert sorted(p.name for p in out.iterdir()) == \
        ['.lock', 'results.csv', 'results.parquet', 'study.json']
