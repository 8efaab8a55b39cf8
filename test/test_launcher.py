"""`terminal-sim launch` without DDS: what it starts, with which parameters, bad input."""

from __future__ import annotations

from pathlib import Path

import pytest

from terminal_sim_ros.cli import main
from terminal_sim_ros.launcher import LaunchOptions, graph_params, node_command, params_file


def test_start_order_and_discovery_counts_with_recording(tmp_path: Path) -> None:
    nodes = graph_params(LaunchOptions('crosswind_8mps', record=tmp_path / 'b'),
                         tmp_path / 's.json')
    assert [n for n, _ in nodes] == ['recorder_node', 'wind_node', 'autoland_node',
                                     'dynamics_node']
    rec, wind, auto, dyn = (p for _, p in nodes)
    assert rec['contract_scenario'] == 'crosswind_8mps' and rec['use_sim_time'] is True
    assert wind['min_subscribers'] == auto['min_subscribers'] == 2   # dynamics + recorder
    assert dyn['min_subscribers'] == 1 and dyn['min_odom_subscribers'] == 3
    assert dyn['mode'] == 'paced' and dyn['summary_file'] == str(tmp_path / 's.json')


def test_external_autopilot_without_recording(tmp_path: Path) -> None:
    nodes = graph_params(LaunchOptions('crosswind_8mps', autoland=False, lockstep=True,
                                       external_autopilots=1), tmp_path / 's.json')
    assert [n for n, _ in nodes] == ['wind_node', 'dynamics_node']
    dyn = nodes[-1][1]
    assert dyn['mode'] == 'lockstep'
    assert dyn['min_subscribers'] == 0 and dyn['min_odom_subscribers'] == 2


def test_node_command_uses_the_package_parameter_file() -> None:
    for node in ('dynamics_node', 'wind_node', 'autoland_node', 'recorder_node',
                 'replay_node'):
        pf = params_file(node)
        assert pf is not None and pf.is_file(), node
        cmd = node_command(node, {'rate': 2.0, 'loop': False, 'scenario': 'x'})
        assert cmd[1:3] == ['-m', f'terminal_sim_ros.nodes.{node}']
        i = cmd.index('--params-file')
        assert cmd[i + 1] == str(pf)
        assert cmd[-6:] == ['-p', 'rate:=2.0', '-p', 'loop:=false', '-p', 'scenario:=x']


def test_every_parameter_file_names_its_node() -> None:
    import yaml
    for node in ('dynamics_node', 'wind_node', 'autoland_node', 'recorder_node',
                 'replay_node'):
        data = yaml.safe_load(params_file(node).read_text())
        assert len(data) == 1 and list(data)[0] in (node, '/**'), node
        params = next(iter(data.values()))['ros__parameters']
        assert params, node
        # every key is a parameter the node declares
        import importlib
        mod = importlib.import_module(f'terminal_sim_ros.nodes.{node}')
        specs = getattr(mod, 'PARAMETERS', None) or mod.PARAMS
        declared = {s.name for s in specs} | {name for name, *_ in getattr(mod, 'LIST_PARAMS',
                                                                              ())}
        if node == 'replay_node':
            declared.add('topics')
        assert set(params) <= declared | {'use_sim_time'}, (node, set(params) - declared)


@pytest.mark.parametrize('argv, needle', [
    (['launch', 'no_such_scenario'], 'no_such_scenario'),
    (['launch', 'crosswind_8mps', '--rate', '-1'], 'rate'),
])
def test_bad_launch_arguments_are_one_line_errors(argv: list[str], needle: str,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) if '--rate' in argv else _no_raise():
        code = main(argv)
        assert code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err and needle in err[-1] and 'Traceback' not in '\n'.join(err)


def test_existing_bag_directory_is_refused(tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    assert main(['launch', 'crosswind_8mps', '--record', str(tmp_path)]) == 2
    assert 'exists' in capsys.readouterr().err


class _no_raise:
    def __enter__(self) -> None:
        return None

    def __exit__(self, *exc: object) -> bool:
        return False
