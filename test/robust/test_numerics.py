"""Impossible trims and oversized runs are one line, never a wrong answer or a traceback.

Each case is an input of the issue that once exited 0 with a wrong answer or ended in a
traceback (trim at 1e12 m printed its initial guess as the trim; modes there: LinAlgError;
gamma 90 deg: scipy's bounds error; mass 1e-300 kg: a scipy ValueError; dt_s 1e-4 over
3600 s: a 39 GiB ArrayMemoryError; x_m 1e300 ran)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from terminal_sim_ros.cli import main
from terminal_sim_ros.core import layout as L
from terminal_sim_ros.core.aircraft import ModelOptions, load_aircraft
from terminal_sim_ros.core.errors import ConfigError
from terminal_sim_ros.core.limits import MAX_HISTORY_BYTES, check_history
from terminal_sim_ros.core.trim import (
    TrimError,
    _blank_sim,
    _largest,
    _newton_flight,
    modes,
    trim_flight,
)

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / 'config' / 'scenarios'
TRIM = ['--aircraft', 'navion', '--airspeed-mps', '40', '--json']


def _error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    try:
        code = main(argv)
    except SystemExit as err:                   # argparse's own errors
        code = int(str(err.code))
    cap = capsys.readouterr()
    assert code == 2, cap
    assert cap.out == ''
    lines = cap.err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith('terminal-sim: error: '), cap.err
    return lines[0]


@pytest.mark.parametrize('command', ['trim', 'modes'])
def test_no_trim_without_air(capsys: pytest.CaptureFixture[str], command: str) -> None:
    line = _error(capsys, [command, *TRIM, '--gamma-deg', '0', '--altitude-m', '1e12'])
    assert line.endswith('no trim at 40 m/s, 1e+12 m: air density 0 kg/m^3 (below 0.001, '
                         'no lift to fly on)')


@pytest.mark.parametrize('command', ['trim', 'modes'])
def test_steep_flight_path_is_one_line(capsys: pytest.CaptureFixture[str],
                                       command: str) -> None:
    line = _error(capsys, [command, *TRIM, '--gamma-deg', '90', '--altitude-m', '100'])
    assert 'flight-path angle 90 deg is beyond the +-30 deg the trim solves' in line


@pytest.mark.parametrize('speed', ['341', '1e308'])
def test_airspeed_beyond_the_trim(capsys: pytest.CaptureFixture[str], speed: str) -> None:
    line = _error(capsys, ['modes', '--aircraft', 'navion', '--airspeed-mps', speed,
                           '--gamma-deg', '0', '--altitude-m', '100'])
    assert line.endswith('m/s, 100 m: airspeed beyond the 340 m/s the trim solves')


@pytest.mark.parametrize('command', ['trim', 'modes'])
def test_flap_outside_its_limits(capsys: pytest.CaptureFixture[str], command: str) -> None:
    line = _error(capsys, [command, *TRIM, '--gamma-deg', '0', '--altitude-m', '100',
                           '--flap-deg', '90'])
    assert 'flap 90 deg is outside its limits [0, 30.02] deg' in line


def test_good_trim_still_trims(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(['trim', *TRIM, '--gamma-deg', '-3', '--altitude-m', '100']) == 0
    out = capsys.readouterr().out
    assert '"throttle"' in out and '0.5,' not in out


def test_largest_residual_counts_nan_as_never_converged() -> None:
    assert _largest(np.array([np.nan, 0.0])) == math.inf
    assert _largest(np.array([0.0, np.nan, 1.0])) == math.inf
    assert _largest(np.array([-3.0, 2.0])) == 3.0
    assert max(0.0, float('nan')) == 0.0          # what the solver did before


def test_newton_on_nan_residuals_reports_inf_not_converged() -> None:
    """Residuals NaN from the start (a NaN height): the compiled Newton returns inf and
    leaves its start; before, max() dropped the NaNs and it 'converged' at once."""
    ac = load_aircraft('navion')
    sim = _blank_sim(ac, ModelOptions())
    base_x = np.zeros(len(sim.x))
    base_x[2] = np.nan
    z = np.array([0.05, 0.0, 0.0, 40.0, -0.05, 0.0, 0.0, 0.5])
    lo = np.array([-0.5, -1.2, -1.2, 0.1, -1.0, -1.0, -1.0, -0.5])
    hi = np.array([0.6, 1.2, 1.2, 170.0, 1.0, 1.0, 1.0, 1.5])
    res = _newton_flight(z, lo, hi, base_x, np.zeros(L.N_ACT), np.zeros(L.N_ENV), sim.p,
                         sim.aero_arrays, 0.0, 40.0, True, 1e-12, 50, np.zeros_like(sim.y))
    assert res == math.inf


@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")
def test_tiny_mass_is_a_trim_error_not_a_scipy_error() -> None:
    """A mass past the loader's bound (made in code) makes the residuals infinite at the
    start: one TrimError, not scipy's ValueError."""
    ac = dataclasses.replace(load_aircraft('navion'), mass_kg=1e-300)
    with pytest.raises(TrimError, match='no trim at 40 m/s, 100 m'):
        trim_flight(ac, ModelOptions(), airspeed_mps=40.0, gamma_rad=0.0, height_m=100.0,
                    flap_rad=0.0)


def test_modes_of_a_non_finite_trim_is_a_trim_error() -> None:
    ac = load_aircraft('navion')
    tr = trim_flight(ac, ModelOptions(), airspeed_mps=40.0, gamma_rad=0.0, height_m=100.0,
                     flap_rad=0.0)
    assert [m.name for m in modes(ac, ModelOptions(), tr)][:2] == ['short_period', 'phugoid']
    bad = dataclasses.replace(tr, x=tr.x * np.nan)
    with pytest.raises(TrimError, match='the linearized model is not finite'):
        modes(ac, ModelOptions(), bad)


def _aircraft_with(tmp_path: Path, old: str, new: str) -> Path:
    text = (ROOT / 'config' / 'aircraft' / 'navion.yaml').read_text(encoding='utf-8')
    assert old in text
    path = tmp_path / 'navion.yaml'
    path.write_text(text.replace(old, new).replace(
        'aero_database: navion_vlm_aero.yaml',
        f'aero_database: {ROOT / "config" / "aircraft" / "navion_vlm_aero.yaml"}'),
        encoding='utf-8')
    return path


def test_mass_bound_names_the_key(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = (ROOT / 'config' / 'aircraft' / 'navion.yaml').read_text(encoding='utf-8')
    mass = next(ln for ln in text.splitlines() if ln.strip().startswith('mass_kg:'))
    path = _aircraft_with(tmp_path, mass, '  mass_kg: 1e-300')
    line = _error(capsys, ['trim', '--aircraft', str(path), '--airspeed-mps', '40',
                           '--gamma-deg', '0', '--altitude-m', '100'])
    assert line == f'terminal-sim: error: {path}: mass.mass_kg: must be >= 0.1, got 1e-300'


def _scenario(tmp_path: Path, base: str, *, run: str | None = None, **initial: str) -> Path:
    """The shipped scenario ``base`` with its run line replaced and initial keys set."""
    lines = (SCENARIOS / f'{base}.yaml').read_text(encoding='utf-8').splitlines()
    if run is not None:
        k = next(i for i, ln in enumerate(lines) if ln.startswith('run:'))
        lines[k] = f'run: {run}'
    for key, value in initial.items():
        k = next(i for i, ln in enumerate(lines) if ln.strip().startswith(('x_m:', f'{key}:')))
        if lines[k].strip().startswith(f'{key}:'):
            lines[k] = f'  {key}: {value}'
        else:
            lines.insert(k, f'  {key}: {value}')
    text = '\n'.join(lines) + '\n'
    path = tmp_path / f'{base}.yaml'
    path.write_text(text, encoding='utf-8')
    return path


def test_history_limit_within_the_validated_ranges(tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    """dt_s 1e-4 and duration_s 3600 are each in range; their history (3.6e7 rows of the
    Navion's row of float64) is some 38 GiB: refused with the figure before any allocation."""
    from terminal_sim_ros.core import layout as L
    path = _scenario(tmp_path, 'crosswind_8mps',
                     run='{dt_s: 0.0001, control_period_s: 0.02, duration_s: 3600}')
    line = _error(capsys, ['sim', str(path)])
    # time, state, actuators, outputs, wind and commands of 3 legs and 4 structure points
    cols = 1 + L.n_state(3) + L.N_ACT + L.n_outputs(3, 4) + L.N_ENV + L.N_ACT
    gib = 36_000_001 * cols * 8 / 2**30
    assert 30.0 < gib < 45.0
    assert line == (f'terminal-sim: error: {path}: run: a history of 3.6e+07 steps x {cols} '
                    f'columns = {gib:.3g} GiB exceeds the 2 GiB limit: shorten duration_s or '
                    'raise dt_s')


def test_history_limit_arithmetic() -> None:
    rows = MAX_HISTORY_BYTES // (8 * 146)
    check_history('s.yaml', rows, 146)              # exactly at the limit: allowed
    with pytest.raises(ConfigError, match='exceeds the 2 GiB limit'):
        check_history('s.yaml', rows + 1, 146)


@pytest.mark.parametrize('argv, needle', [
    (['sim', 'crosswind_8mps', '--dt-s', '1e-6'], "--dt-s: must be between 0.0001 and 0.05"),
    (['sim', 'crosswind_8mps', '--duration-s', '1e6'],
     "--duration-s: must be between 0.0001 and 3600"),
    (['report', '--dt-s', '1'], "--dt-s: must be between 0.0001 and 0.05"),
    (['sweep', 'wingtip_clearance', '--out', 'x', '--workers', '1000000'],
     '--workers: must be between 1 and 256'),
    (['aero', 'build', 'navion', '--out', 'x.yaml', '--jobs', '0'],
     '--jobs: must be between 1 and 256'),
])
def test_run_size_arguments_are_bounded(capsys: pytest.CaptureFixture[str], argv: list[str],
                                        needle: str) -> None:
    assert needle in _error(capsys, argv)


@pytest.mark.parametrize('key, value', [('x_m', '1e300'), ('y_m', '-2e5'),
                                        ('height_m', '1e9')])
def test_start_position_bounds(tmp_path: Path, capsys: pytest.CaptureFixture[str], key: str,
                               value: str) -> None:
    path = _scenario(tmp_path, 'crosswind_8mps', **{key: value})
    line = _error(capsys, ['sim', str(path)])
    assert f'{path}: initial.{key}: must be ' in line


def test_grid_sweep_size_is_bounded(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    speeds = ', '.join(f'{10 + i * 0.1:.1f}' for i in range(1001))
    winds = ', '.join(f'{i * 0.03:.2f}' for i in range(1001))
    spec = tmp_path / 'big.yaml'
    spec.write_text(f'schema_version: 1\nname: big\nbase_scenario: '
                    f'{SCENARIOS / "crosswind_8mps.yaml"}\ngrid:\n  approach_speed_mps: '
                    f'[{speeds}]\n  crosswind_mps: [{winds}]\n', encoding='utf-8')
    from terminal_sim_ros.core.limits import MAX_SWEEP_CASES
    line = _error(capsys, ['sweep', str(spec), '--out', str(tmp_path / 'out')])
    assert line == (f'terminal-sim: error: {spec}: grid: 1,002,001 cases exceed the '
                    f'{MAX_SWEEP_CASES:,} a sweep may have')
    assert not (tmp_path / 'out').exists()
