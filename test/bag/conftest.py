"""Shared fixtures: one offline run of the shipped calm landing and its bag."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import pytest

from terminal_sim_ros.bag.offline import BagInfo, write_run_bag
from terminal_sim_ros.bag.reader import BagData, read_bag
from terminal_sim_ros.runner import RunResult, run_scenario
from terminal_sim_ros.scenario import load_scenario


@pytest.fixture(scope='session')
def calm_run() -> RunResult:
    """calm_no_flare, the full 60 s (touchdown, strike, rollout), with its control period
    set to the step so the bag holds every step (row for row the history)."""
    scn = load_scenario('calm_no_flare')
    return run_scenario(replace(scn, run=replace(scn.run, control_period_s=None)))


@pytest.fixture(scope='session')
def calm_bag(calm_run: RunResult, tmp_path_factory: pytest.TempPathFactory) -> BagInfo:
    """The run's bag, written once."""
    return write_run_bag(calm_run, tmp_path_factory.mktemp('bags') / 'calm')


@pytest.fixture(scope='session')
def calm_bag_path(calm_bag: BagInfo) -> Path:
    return calm_bag.path


@pytest.fixture(scope='session')
def calm_data(calm_bag: BagInfo) -> BagData:
    """The run's bag read back."""
    return read_bag(calm_bag.path)
