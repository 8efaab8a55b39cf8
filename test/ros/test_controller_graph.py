"""One controller object, offline and in the node graph over DDS: the same landing.

``examples/glide_controller.py``'s :class:`GlideAndFlare` flies ``calm_no_flare`` offline
(``terminal_sim_ros.simulate``) and, unchanged, in a ``controller_node`` of the lockstep graph
started by ``terminal-sim launch --controller`` (wind, controller and dynamics nodes as
separate processes). The dynamics node's summary equals the offline summary key for key
(wall time and the graph's own figures aside), and so does the built-in autoland's
crosswind landing through the autoland node: names, counts, flags, touchdown order and mode
sequence exactly, every number to 1e-9 relative. Not bit for bit, because the attitude
crosses the graph as nav_msgs/Odometry's quaternion: the Euler angles a node rebuilds from
it differ from the offline ones in the last bit (about 1e-16 rad), and a landing amplifies
that to about 1e-13 of a peak load.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import pytest

from terminal_sim_ros.launcher import LaunchOptions, launch

REPO = Path(__file__).resolve().parents[2]
EXAMPLE = REPO / 'examples' / 'glide_controller.py'


REL = 1e-9


def _comparable(summary: dict[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in summary.items() if k not in ('wall_s', 'graph')}


def _assert_same(a: Any, b: Any, where: str = 'summary') -> None:
    """``a`` equals ``b`` in structure and in every value but floats, which agree to REL."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and list(a) == list(b), where
        for k in a:
            _assert_same(a[k], b[k], f'{where}.{k}')
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _assert_same(x, y, f'{where}.{i}')
    elif isinstance(a, float) and not isinstance(b, bool):
        assert b == pytest.approx(a, rel=REL, abs=REL), where
    else:
        assert type(a) is type(b) and a == b, where


def _live(tmp_path: Path, scenario: str, controller: str = '') -> dict[str, Any]:
    report = launch(LaunchOptions(scenario=scenario, lockstep=True, controller=controller,
                                  log_dir=tmp_path / 'logs', discovery_timeout_s=300.0))
    logs = '\n'.join(f'--- {p.name}\n' + p.read_text(errors='replace')[-3000:]
                     for p in sorted((tmp_path / 'logs').glob('*.log')))
    assert report['exit_codes'].get('dynamics_node') == 0, logs
    assert report['summary'] is not None, logs
    return dict(report['summary'])


def test_python_controller_lands_the_same_offline_and_as_a_node(tmp_path: Path) -> None:
    import terminal_sim_ros as ts
    sys.path.insert(0, str(EXAMPLE.parent))
    try:
        from glide_controller import GlideAndFlare
    finally:
        sys.path.pop(0)
    offline = ts.simulate('calm_no_flare', controller=GlideAndFlare()).summary.to_dict()
    live = _live(tmp_path, 'calm_no_flare', f'{EXAMPLE}:GlideAndFlare')
    _assert_same(_comparable(live), _comparable(offline))
    assert offline['touchdown'] is not None
    assert [m['mode'] for m in live['pilot_modes']][:2] == ['approach', 'flare']


@pytest.mark.parametrize('scenario', ['crosswind_8mps'])
def test_autoland_node_lands_the_same_as_offline(tmp_path: Path, scenario: str) -> None:
    import terminal_sim_ros as ts
    offline = ts.simulate(scenario).summary.to_dict()
    live = _live(tmp_path, scenario)
    _assert_same(_comparable(live), _comparable(offline))
    assert live['stopped'] is True
