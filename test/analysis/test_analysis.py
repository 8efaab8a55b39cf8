"""The analysis of a bag equals the analysis of the offline run that wrote it."""

from __future__ import annotations

import dataclasses
import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from terminal_sim_ros.analysis import (
    Analysis,
    analyze,
    bag_columns,
    offline_columns,
    write_plots,
)
from terminal_sim_ros.bag.offline import write_run_bag
from terminal_sim_ros.bag.reader import read_bag
from terminal_sim_ros.cli import main
from terminal_sim_ros.core.aircraft import ModelOptions
from terminal_sim_ros.core.metrics import STOP_SPEED_MPS, bounce_indices, stopped_at
from terminal_sim_ros.runner import RunResult, run_scenario
from terminal_sim_ros.scenario import load_scenario

# float64 columns of the bag are recomputed through quaternions and frame flips (~1e-12
# relative); clearances are float32 in the bag and analyze() rounds them to float32 for
# both sources, so those come out bit-identical.
REL = 1e-9


@pytest.fixture(scope='module')
def run() -> RunResult:
    return run_scenario(load_scenario('crosswind_8mps'))


@pytest.fixture(scope='module')
def bag_path(run: RunResult, tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_run_bag(run, tmp_path_factory.mktemp('analysis') / 'b').path


@pytest.fixture(scope='module')
def both(run: RunResult, bag_path: Path) -> tuple[Analysis, Analysis]:
    h = run.history
    offline = analyze(offline_columns(h, run.substeps), h.leg_names, h.point_names)
    cols, legs, points = bag_columns(read_bag(bag_path))
    assert set(legs) == set(h.leg_names) and set(points) == set(h.point_names)
    return offline, analyze(cols, h.leg_names, h.point_names)


def _assert_same(a: Any, b: Any, path: str) -> None:
    if isinstance(a, dict):
        assert set(a) == set(b), path
        for k in a:
            _assert_same(a[k], b[k], f'{path}.{k}')
    elif isinstance(a, (list, tuple)):
        assert len(a) == len(b), path
        for k, (u, v) in enumerate(zip(a, b)):
            _assert_same(u, v, f'{path}[{k}]')
    elif isinstance(a, float):
        assert math.isclose(a, b, rel_tol=REL, abs_tol=1e-9), f'{path}: {a} != {b}'
    else:
        assert a == b, f'{path}: {a!r} != {b!r}'


def test_bag_analysis_equals_offline_analysis_field_by_field(
        both: tuple[Analysis, Analysis]) -> None:
    offline, bag = both
    assert offline.kind == 'landing'
    _assert_same(offline.to_dict(), bag.to_dict(), 'analysis')
    # the sample instants, and the float32 clearance minima, are exact
    assert offline.touchdown is not None and bag.touchdown is not None
    assert offline.touchdown.index == bag.touchdown.index
    for pt, c in offline.clearance.items():
        assert c.min_m == bag.clearance[pt].min_m
        assert c.time_s == pytest.approx(bag.clearance[pt].time_s, abs=1e-12)
        assert np.float32(c.min_m) == c.min_m


def test_touchdown_bounces_and_stop_match_the_core_summary(run: RunResult,
                                                   both: tuple[Analysis, Analysis]) -> None:
    core = run.summary.to_dict()['touchdown']
    for a in both:
        assert a.touchdown is not None
        assert list(a.touchdown.order) == core['order'] == ['left', 'right', 'nose']
        # the first sample with a leg on the ground (one a control period) is the first at
        # or after the event
        assert 0.0 <= a.touchdown.time_s - core['time_s'] < run.control_period_s + 1e-9
        assert len(a.bounces) == run.summary.bounces
        # one definition of stopped: the first sample where the core's stop condition holds,
        # the first sample at or after the core's stop event
        assert a.stopped and run.summary.stopped
        assert a.stop_time_s is not None
        assert 0.0 <= a.stop_time_s - run.summary.stop_time_s < run.control_period_s + 1e-9


def test_main_leg_peaks_match_the_core_within_sampling(run: RunResult,
                                                        both: tuple[Analysis, Analysis]) -> None:
    offline, _ = both
    for leg in ('left', 'right'):
        core, ours = run.summary.to_dict()['gear'][leg], offline.gear[leg]
        assert ours.max_vertical_n <= core['max_vertical_n'] * (1 + 1e-12)
        assert ours.max_abs_longitudinal_n <= core['max_longitudinal_n'] * (1 + 1e-12)
        assert ours.max_abs_lateral_n <= core['max_lateral_n'] * (1 + 1e-12)
        assert ours.max_vertical_n > 0.95 * core['max_vertical_n']


def test_plots_are_written(run: RunResult, tmp_path: Path) -> None:
    h = run.history
    files = write_plots(offline_columns(h), h.leg_names, h.point_names, tmp_path / 'p')
    assert {f.name for f in files} == {'trajectory.png', 'attitude.png',
                                       'gear_vertical.png', 'clearance.png'}
    for f in files:
        assert f.stat().st_size > 1000


def test_cli_analyze_prints_json_and_writes_plots(bag_path: Path, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str],
                                                  both: tuple[Analysis, Analysis]) -> None:
    assert main(['analyze', str(bag_path), '--json', '--plots', str(tmp_path / 'p')]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out['touchdown']['order'] == ['left', 'right', 'nose']
    bag = out.pop('bag')
    assert bag['complete'] and bag['missing'] == [] and bag['cut_at_s'] is None
    assert out == json.loads(json.dumps(both[1].to_dict()))
    assert len(list((tmp_path / 'p').glob('*.png'))) == 4
    assert main(['analyze', str(bag_path)]) == 0
    assert 'touchdown at' in capsys.readouterr().out


@pytest.mark.parametrize('kind', ['missing', 'garbage', 'empty_dir'])
def test_cli_analyze_bad_bag_exits_2_with_one_line(kind: str, tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / 'bag'
    if kind == 'garbage':
        path = tmp_path / 'bag.mcap'
        path.write_bytes(b'not a bag at all' * 10)
    elif kind == 'empty_dir':
        path.mkdir()
    assert main(['analyze', str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count('\n') == 1 and err.startswith('terminal-sim: error: ')


def test_result_is_frozen(both: tuple[Analysis, Analysis]) -> None:
    with pytest.raises(dataclasses.FrozenInstanceError):
        both[0].kind = 'takeoff'  # type: ignore[misc]


def test_stop_condition_needs_every_tire_down_and_the_stop_speed() -> None:
    speed = np.array([0.2, 0.05, 0.05, 0.04, 0.0])
    down = np.array([[True, True, False, True, True],
                     [True, True, True, True, True]])
    np.testing.assert_array_equal(stopped_at(speed, down, 0.05),
                                  [False, True, False, True, True])
    assert not stopped_at(speed, np.zeros((0, 5), dtype=bool), 0.05).any()
    assert STOP_SPEED_MPS == ModelOptions().stop_speed_mps


def test_a_bounce_is_every_main_leaving_after_one_was_down() -> None:
    np.testing.assert_array_equal(bounce_indices([False, True, True, False, True, False]),
                                  [3, 5])
    assert bounce_indices([False, False, True]).size == 0
    assert bounce_indices([]).size == 0
