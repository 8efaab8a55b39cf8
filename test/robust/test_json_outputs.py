"""Every JSON the command line writes is valid JSON (RFC 8259): no NaN, no Infinity.

``sim``, ``trim``, ``modes`` and ``analyze`` ``--json`` are parsed here with the
non-finite constants refused; ``analyze`` of damaged bags in test_bag_fuzz.py, ``launch
--json`` in test/ros/test_launch_json.py, a Monte Carlo sweep's ``summary.json`` in
test/study/test_monte_carlo.py and the dynamics node's summary file in
test/ros/test_dynamics_node.py, all with the same strict parse.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from terminal_sim_ros.cli import main
from terminal_sim_ros.jsonout import dumps, finite_or_none, nonfinite_paths


def strict_json(text: str) -> Any:
    """``json.loads`` refusing NaN, Infinity and -Infinity."""
    def refuse(name: str) -> Any:
        raise ValueError(f'not JSON: {name}')
    return json.loads(text, parse_constant=refuse)


TRIM = ['--aircraft', 'navion', '--airspeed-mps', '32', '--gamma-deg', '-1', '--altitude-m',
        '30', '--flap-deg', '30', '--json']


@pytest.mark.parametrize('argv', [['sim', 'crosswind_8mps', '--duration-s', '1', '--json'],
                                  ['trim', *TRIM], ['modes', *TRIM]], ids=['sim', 'trim',
                                                                           'modes'])
def test_cli_json_is_strict_json(argv: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    assert main(argv) == 0
    doc = strict_json(capsys.readouterr().out)
    assert doc


def test_analyze_json_is_strict_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]
                                     ) -> None:
    bag = tmp_path / 'bag'
    assert main(['sim', 'crosswind_8mps', '--duration-s', '1', '--bag', str(bag)]) == 0
    capsys.readouterr()
    assert main(['analyze', str(bag), '--json']) == 0
    doc = strict_json(capsys.readouterr().out)
    assert doc['bag']['complete'] and doc['samples'] == 51


def test_non_finite_values_are_written_as_null() -> None:
    obj = {'a': math.nan, 'b': [1.0, math.inf, np.float64(-np.inf)], 'c': (np.float32(2.5),),
           'd': {'e': np.array([0.0, np.nan])}, 'f': np.int64(3), 'g': True, 'h': None}
    text = dumps(obj)
    assert strict_json(text) == {'a': None, 'b': [1.0, None, None], 'c': [2.5],
                                 'd': {'e': [0.0, None]}, 'f': 3, 'g': True, 'h': None}
    assert nonfinite_paths(obj) == ['a', 'b[1]', 'b[2]', 'd.e[1]']
    assert finite_or_none(1.5) == 1.5 and finite_or_none(math.nan) is None
    with pytest.raises(TypeError):
        dumps({'path': object()})          # not JSON at all: still an error
    assert strict_json(dumps({'p': Path('x'), 'v': math.nan}, default=str)) == \
        {'p': 'x', 'v': None}
